"""Warm-started force distribution (hx_fdp_solve_warm, hx_control_step_warm) against the cold solve and
outside QP solvers.

The warm path may only change the time: along a controller-like sequence of problems its forces must be
the cold solver's and the reference solvers' (quadprog and DAQP on the NumPy formulation), whatever the
memory it starts from (a wrong guess, another problem's, random inputs); and it must actually be taken
(hits) where the active set carries over, or it would prove nothing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from hexgen.fdp import phase_masks
from test_fdp import PAPER_WRENCH, reference, standing

HX_OK = 0


def _scale(*forces):
    return 1.0 + max(np.abs(f).max() for f in forces)


def _sequence(robot, steps=240, phase="tripod_a"):
    """A controller's problems, 1 ms apart: the paper's wrench with a rotating horizontal load large
    enough (mu = 0.4) that friction facets are active at the optimum in 60-75 % of the steps, the active
    set changing as it turns (torque rows are exercised by the property test's random limits)."""
    scene = standing(robot)
    contact = list(range(robot.num_legs)) if phase == "all" else phase_masks(robot, phase)[0]
    out = []
    for k in range(steps):
        t = 1e-3 * k
        a = 2 * math.pi * 2.0 * t     # the load turns twice a second
        W = PAPER_WRENCH + np.array([9 * math.cos(a), 9 * math.sin(a), 0, 1.5 * math.sin(a), 1.5 * math.cos(a), 0.5])
        out.append((scene, contact, W))
    return out


@pytest.mark.parametrize("phase", ["tripod_a", "all"])
def test_warm_equals_cold_and_references_along_a_sequence(paper, phase):
    robot, _, lib = paper
    warm = lib.fdp_warm_start()
    tau_max = standing(robot).tau_max * 0.5
    active_steps = 0
    for i, (scene, contact, W) in enumerate(_sequence(robot, phase=phase)):
        kw = dict(mu=0.4, tau_max=tau_max.reshape(-1))
        cold = lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), W, **kw)
        hot = lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), W, warm=warm, **kw)
        assert hot.status == cold.status == HX_OK, i
        assert np.abs(hot.f - cold.f).max() <= 1e-9 * _scale(cold.f), i
        active_steps += bool(warm.active_rows)
        if i % 40 == 0:   # independent solvers on a subset (they are slow through Python)
            for solver in ("quadprog", "daqp"):
                qp, x = reference(scene, contact, W, mu=0.4, tau_max=tau_max, solver=solver)
                assert x is not None
                assert np.abs(hot.f - qp.forces(x)).max() <= 1e-7 * _scale(hot.f), (i, solver)
    steps = len(_sequence(robot, phase=phase))
    assert active_steps > 0.4 * steps, "the sequence must exercise inequality constraints"
    # the first call has no memory; afterwards the remembered set should nearly always carry over
    assert warm.hits >= 0.9 * steps, (warm.hits, warm.misses)


def test_a_wrong_memory_costs_nothing_but_time(paper):
    robot, _, lib = paper
    seq = _sequence(robot)
    scene, contact = seq[0][0], seq[0][1]
    tau_max = (scene.tau_max * 0.5).reshape(-1)
    solve = lambda W, **kw: lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), W, 0.4, tau_max=tau_max, **kw)
    remembered = []
    for _, _, W in seq:                 # an active set for each of two loads half a turn apart
        probe = lib.fdp_warm_start()
        solve(W, warm=probe)
        remembered.append(probe.active_rows)
    k = next(i for i, rows in enumerate(remembered) if rows and remembered[(i + 125) % len(seq)] not in ([], rows))
    W1, W2 = seq[k][2], seq[(k + 125) % len(seq)][2]
    warm = lib.fdp_warm_start()
    solve(W1, warm=warm)
    misses = warm.misses
    hot, cold = solve(W2, warm=warm), solve(W2)
    assert warm.misses == misses + 1 and warm.active_rows == remembered[(k + 125) % len(seq)]
    assert hot.status == cold.status == HX_OK
    assert np.abs(hot.f - cold.f).max() <= 1e-9 * _scale(cold.f)


_finite = st.floats(-60, 60, allow_nan=False)
_extreme = st.one_of(_finite, st.sampled_from([1e12, -1e12, 1e-300, float("nan"), float("inf")]))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(w_prime=st.lists(_finite, min_size=6, max_size=6), w=st.lists(_extreme, min_size=6, max_size=6),
       mu=st.floats(0.2, 1.2), legs=st.sets(st.integers(0, 5), min_size=3), limit=st.floats(0.2, 1.0))
def test_warm_is_cold_for_any_memory_and_input(paper, w_prime, w, mu, legs, limit):
    """Property: primed with one problem, the warm solve of another (random, extreme or non-finite
    wrench; random feet, friction and limits) returns the cold solve's status and forces."""
    robot, _, lib = paper
    scene = standing(robot)
    contact = sorted(legs)
    tau_max = (scene.tau_max * limit).reshape(-1)
    warm = lib.fdp_warm_start()
    lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), PAPER_WRENCH + np.array(w_prime), mu, tau_max=tau_max, warm=warm)
    W = PAPER_WRENCH + np.array(w)
    hot = lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), W, mu, tau_max=tau_max, warm=warm)
    cold = lib.fdp_solve(contact, scene.foot, scene.q.reshape(-1), W, mu, tau_max=tau_max)
    assert hot.status == cold.status
    assert np.all(np.isfinite(hot.f))
    assert np.abs(hot.f - cold.f).max() <= 1e-9 * _scale(cold.f)


def test_control_step_warm_equals_cold(paper):
    robot, _, lib = paper
    scene = standing(robot)
    q = scene.q.reshape(-1)
    x_d = scene.foot.reshape(-1)
    warm = lib.fdp_warm_start()
    g = np.array([0.0, 0.0, -9.81])
    for k in range(50):
        accel = np.array([1.5 * math.cos(0.1 * k), 1.5 * math.sin(0.1 * k), 0.0])
        args = (q, np.zeros_like(q), x_d, np.zeros_like(x_d), np.zeros_like(x_d), g, 900.0, 60.0, list(range(6)), 0.4)
        cold = lib.control_step(*args, accel=accel, tau_max=(scene.tau_max * 0.5).reshape(-1))
        hot = lib.control_step(*args, accel=accel, tau_max=(scene.tau_max * 0.5).reshape(-1), warm=warm)
        assert hot.status == cold.status, k
        assert np.abs(hot.tau - cold.tau).max() <= 1e-9 * (1 + np.abs(cold.tau).max()), k
    assert warm.hits + warm.misses == 50
