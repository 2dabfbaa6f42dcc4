"""Identification of the inertial parameters from logged motion (docs/identification.md).

excitation: Fourier-series joint trajectories that excite every base parameter; bench: a MuJoCo test
bench (body fixed, the true robot) that logs such a motion; log: reading and checking a log; solve:
filtering, least squares and the statistics; consistency: the physically consistent fit (LMI);
write: the updated description.
"""
