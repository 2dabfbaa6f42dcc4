"""Operational space -> joint space through the generated functions (paper: "the inverse kinematic
model is then used to compute the desired trajectory (positions and velocities) in joint space").

For one leg and a planned foot state (x, xd, xdd) in the body frame:
    q   = IK(x)                         (hx_leg_ik, analytic)
    qd  = J(q)^+ xd                     (hx_leg_jacobian; J^+ = J^-1 for three joints, least-norm rates
    qdd = J(q)^+ (xdd - Jdot(q, qd) qd)  for redundant legs, as hx_control_step's J^T (J J^T)^-1)
with a status per leg: "ok", "unreachable" (IK found no solution), "singular" (J's condition number
above SINGULAR_CONDITION: the velocities would be amplified more than that), "joint limit" (q outside
the description's range) or "unsupported" (no analytic IK for this leg structure).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SINGULAR_CONDITION = 1e4
_STATUS = {4: "unreachable", 7: "unsupported", 15: "not found by the iterative IK (within reach)"}


@dataclass(frozen=True)
class JointState:
    q: np.ndarray        # (N,) rad
    qd: np.ndarray       # (N,) rad/s
    qdd: np.ndarray      # (N,) rad/s^2
    status: tuple[str, ...]   # one per leg

    @property
    def ok(self) -> bool:
        return all(s == "ok" for s in self.status)


def leg_joint_state(lib, leg: int, x, xd, xdd, lower=None, upper=None, accelerations: bool = True):
    """(q, qd, qdd, status) of one leg; NaN-free: a failing leg returns zeros and its status (qdd zeros too
    without ``accelerations``)."""
    n = lib.leg_dof
    zero = np.zeros(n)
    status, (q,) = lib.call("hx_leg_ik", leg, x)
    if status != 0:
        return zero, zero, zero, _STATUS.get(status, f"status {status}")
    if lower is not None and (np.any(q < np.asarray(lower) - 1e-9) or np.any(q > np.asarray(upper) + 1e-9)):
        return q, zero, zero, "joint limit"
    J = lib.leg_jacobian(leg, q)
    U, sigma, Vt = np.linalg.svd(J, full_matrices=False)   # one SVD for the condition number and J^+
    if not sigma[-1] > 0 or sigma[0] / sigma[-1] > SINGULAR_CONDITION:
        return q, zero, zero, "singular"
    J_plus = Vt.T @ (U.T / sigma[:, None])   # = J^-1 for three joints; the least-norm joint rates for redundant legs
    qd = J_plus @ np.asarray(xd, float)
    if not accelerations:
        return q, qd, zero, "ok"
    qdd = J_plus @ (np.asarray(xdd, float) - lib.leg_jdot_qd(leg, q, qd))
    return q, qd, qdd, "ok"


def joint_state(lib, x, xd, xdd, limits=None, accelerations: bool = True) -> JointState:
    """All legs (flat, leg-major arrays as in hexgen.h). limits: (lower, upper) per joint, or None."""
    n, L = lib.leg_dof, lib.num_legs
    qs, qds, qdds, st = [], [], [], []
    for j in range(L):
        s3, sn = slice(3 * j, 3 * j + 3), slice(n * j, n * j + n)
        lo, hi = (None, None) if limits is None else (limits[0][sn], limits[1][sn])
        q, qd, qdd, status = leg_joint_state(lib, j, np.asarray(x)[s3], np.asarray(xd)[s3], np.asarray(xdd)[s3], lo, hi,
                                              accelerations)
        qs.append(q), qds.append(qd), qdds.append(qdd), st.append(status)
    return JointState(np.concatenate(qs), np.concatenate(qds), np.concatenate(qdds), tuple(st))
