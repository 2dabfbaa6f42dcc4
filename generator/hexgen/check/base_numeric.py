"""Numeric check of the base parameters: QR with column pivoting of a regressor that shares no code with
the symbolic one.

The regressor here comes from the NumPy Newton-Euler of check/reference.py: tau is linear in the
standard parameters, so column k is tau(pi0 + e_k) - tau(pi0), the parameters turned back into the
mass, centre of mass and inertia about it that the reference takes. Stacked over random joint states
and random gravity directions (the symbolic grouping holds for any), its rank is the number of base
parameters; the symbolic set passes when (a) its columns are independent and as many as that rank, and
(b) every standard column equals the symbolic base columns times the grouping coefficients, i.e.
W = W_b P, the same combinations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..description.model import Leg, Robot
from ..symbolic.regressor import KINDS
from .reference import LegReference, RobotReference

_ENTRY = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2), "ZZ": (2, 2)}


def _set_parameters(ref: LegReference, pi: np.ndarray) -> None:
    """Write standard parameters (origin inertia, first moment, mass, rotor per link) into the reference."""
    k = len(KINDS)
    for j in range(ref.n):
        p = dict(zip(KINDS, pi[k * j:k * j + k]))
        m = p["M"]
        c = np.array([p["MX"], p["MY"], p["MZ"]]) / m
        J = np.zeros((3, 3))
        for name, (r, s) in _ENTRY.items():
            J[r, s] = J[s, r] = p[name]
        ref.mass[j], ref.com[j] = m, c
        ref.inertia[j] = J - m * (c @ c * np.eye(3) - np.outer(c, c))
        ref.rotor[j] = p["IA"]


def numeric_regressor(leg: Leg, q, qd, qdd, g) -> np.ndarray:
    """n x (11 n) standard regressor of the leg (body frame, fixed body, unloaded foot), numerically."""
    ref = LegReference(leg)
    n, k = ref.n, len(KINDS)
    pi0 = np.array(_unit_point(n))
    _set_parameters(ref, pi0)
    tau0 = ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3))
    cols = []
    for i in range(k * n):
        pi = pi0.copy()
        pi[i] += 1.0
        _set_parameters(ref, pi)
        cols.append(ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3)) - tau0)
    return np.column_stack(cols + friction_columns(leg, qd))


def friction_columns(leg: Leg, qd) -> list[np.ndarray]:
    """The joint friction model tau_f,j = FV_j qd_j + FC_j sign(qd_j): FV columns then FC columns, [] for
    a leg without friction (written here from the model's definition, not from the symbolic code)."""
    if not leg.model.has_friction:
        return []
    qd = np.asarray(qd, float)
    return list(np.diag(qd).T) + list(np.diag(np.sign(qd)).T)


def _unit_point(links: int, kinds=KINDS) -> list[float]:
    """A valid parameter point to difference the regressor from (unit masses and diagonal inertias)."""
    return [1.0 if k in ("M", "XX", "YY", "ZZ") else 0.0 for _ in range(links) for k in kinds]


def _friction_values(leg: Leg) -> tuple[np.ndarray, np.ndarray]:
    """The description's FV_j (N*m*s/rad) and FC_j (N*m) per joint, zeros where not given."""
    joints = leg.model.joints
    return (np.array([float(jt.viscous_friction or 0) for jt in joints]),
            np.array([float(jt.coulomb_friction or 0) for jt in joints]))


def friction_torque(leg: Leg, qd) -> np.ndarray:
    """The description's joint friction torques FV qd + FC sign(qd) (zeros without friction)."""
    qd = np.asarray(qd, float)
    fv, fc = _friction_values(leg)
    return fv * qd + fc * np.sign(qd)


def _leg_size(leg: Leg) -> int:
    return (len(KINDS) + (2 if leg.model.has_friction else 0)) * leg.model.dof


@dataclass(frozen=True)
class BaseCheck:
    rank: int                  # numeric rank of the stacked standard regressor
    symbolic_count: int
    independent: bool          # the symbolic base columns have full column rank
    combination_error: float   # max |W - W_b P| / max |W|
    condition: float           # of W_b (column-scaled)

    @property
    def ok(self) -> bool:
        return self.rank == self.symbolic_count and self.independent and self.combination_error < 1e-9


def check_base_parameters(leg: Leg, base, samples: int = 60, seed: int = 0) -> BaseCheck:
    """QR with column pivoting on a random excitation stack, against the symbolic base set ``base``."""
    rng = np.random.default_rng(seed)
    n = leg.model.dof
    blocks = []
    for _ in range(samples):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, n), rng.uniform(-3, 3, n), rng.uniform(-10, 10, n)
        g = rng.normal(size=3)
        blocks.append(numeric_regressor(leg, q, qd, qdd, 9.81 * g / np.linalg.norm(g)))
    return _compare(np.vstack(blocks), base)


def _compare(W: np.ndarray, base) -> BaseCheck:
    """Rank of W by QR with column pivoting; the symbolic base columns' independence and W = W_b P."""
    scale = np.abs(W).max()
    _, R, _ = scipy.linalg.qr(W / scale, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > 1e-9 * diag[0]))
    cols = [b.column for b in base.base]
    Wb = W[:, cols]
    norms = np.linalg.norm(Wb, axis=0)
    sv = np.linalg.svd(Wb / np.where(norms > 0, norms, 1.0), compute_uv=False)
    independent = bool(sv[-1] > 1e-9 * sv[0])
    P = np.array(base.coefficients())
    err = float(np.abs(W - Wb @ P).max() / scale)
    return BaseCheck(rank, len(cols), independent, err, float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf"))


def description_parameters(leg: Leg) -> np.ndarray:
    """The leg's standard parameters (KINDS order per link) from its description, converted here:
    I_O = I_c + m (|c|^2 1 - c c^T), first moment m c."""
    out = []
    for jt in leg.model.joints:
        m, c = float(jt.link.mass), np.array([float(x) for x in jt.link.com])
        I = np.array([[float(x) for x in r] for r in jt.link.inertia]) + m * (c @ c * np.eye(3) - np.outer(c, c))
        out += [I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2], *(m * c), m, float(jt.motor_inertia)]
    if leg.model.has_friction:
        out += [x for values in _friction_values(leg) for x in values]
    return np.array(out)


def numeric_base_values(leg: Leg, columns, samples: int = 40, seed: int = 0) -> np.ndarray:
    """Base parameters of the leg's description carried by the regressor columns ``columns``, by least
    squares on the numeric regressor (W_b pi_b = W pi): no use of the symbolic grouping."""
    rng = np.random.default_rng(seed)
    n = leg.model.dof
    W = np.vstack([numeric_regressor(leg, rng.uniform(-1, 1, n), rng.uniform(-3, 3, n), rng.uniform(-9, 9, n),
                                     rng.normal(size=3) * 5) for _ in range(samples)])
    return np.linalg.lstsq(W[:, list(columns)], W @ description_parameters(leg), rcond=None)[0]


def _set_robot_parameters(ref: RobotReference, pi: np.ndarray) -> None:
    """The platform's 10 (inertia about the origin, first moment, mass) then every leg's 11 per link."""
    p = dict(zip(KINDS, pi[:10]))
    for name, (r, s) in _ENTRY.items():
        ref.I0[r, s] = ref.I0[s, r] = p[name]
    ref.first_moment0 = np.array([p["MX"], p["MY"], p["MZ"]])
    ref.m0 = p["M"]
    offset = 10
    for leg in ref.legs:
        _set_parameters(leg, pi[offset:offset + len(KINDS) * leg.n])
        offset += _leg_size(leg.leg)


def numeric_robot_regressor(robot: Robot, q, qd, qdd, g, omega, domega, accel) -> np.ndarray:
    """(L n + 6) x (10 + 11 L n, + 2 L n with friction) standard regressor of the robot ([tau; W], unloaded
    feet), numerically: platform first, then every leg's parameters in symbolic/robot_regressor's order."""
    ref = RobotReference(robot)
    pi0 = np.array(_unit_point(1, KINDS[:10]) +
                   [x for leg in robot.legs for x in _unit_point(leg.model.dof)
                    + [0.0] * (_leg_size(leg) - len(KINDS) * leg.model.dof)])
    f, count = np.zeros(3 * robot.num_legs), pi0.size

    def stacked(pi):
        _set_robot_parameters(ref, pi)
        return np.concatenate(ref.inverse_dynamics(q, qd, qdd, f, g, omega, domega, accel))
    y0 = stacked(pi0)
    W = np.column_stack([stacked(pi0 + np.eye(count)[i]) - y0 for i in range(count)])
    offset, n = 10, robot.leg_dof
    for j, leg in enumerate(robot.legs):   # the reference has no friction: its columns come from the model
        for k, column in enumerate(friction_columns(leg, qd[j * n:(j + 1) * n])):
            W[j * n:(j + 1) * n, offset + len(KINDS) * n + k] = column
        offset += _leg_size(leg)
    return W


def robot_description_parameters(robot: Robot) -> np.ndarray:
    """The robot's standard parameters (platform first) from its description."""
    I0 = np.array([[float(x) for x in r] for r in robot.body.inertia])
    platform = [I0[0, 0], I0[0, 1], I0[0, 2], I0[1, 1], I0[1, 2], I0[2, 2], 0.0, 0.0, 0.0, float(robot.body.mass)]
    return np.concatenate([platform, *(description_parameters(leg) for leg in robot.legs)])


def _random_robot_state(rng, robot: Robot):
    N = robot.num_legs * robot.leg_dof
    g = rng.normal(size=3)
    return (rng.uniform(-np.pi, np.pi, N), rng.uniform(-3, 3, N), rng.uniform(-10, 10, N), 9.81 * g / np.linalg.norm(g),
            rng.uniform(-2, 2, 3), rng.uniform(-5, 5, 3), rng.uniform(-5, 5, 3))


def check_robot_base_parameters(robot: Robot, base, samples: int = 12, seed: int = 0) -> BaseCheck:
    """As check_base_parameters, for the full robot's regressor (platform moving in all six directions)."""
    rng = np.random.default_rng(seed)
    W = np.vstack([numeric_robot_regressor(robot, *_random_robot_state(rng, robot)) for _ in range(samples)])
    return _compare(W, base)
