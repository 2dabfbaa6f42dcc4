"""An independent NumPy implementation of hx_control_step's control law (hx_control.h).

Built only on hexgen.check.reference (FK, J, Jdot qd and Newton-Euler straight from the MDH rows),
the Python force-distribution formulation solved by quadprog, and numpy.linalg.lstsq for the platform
fit: nothing of the generated C. Used by the tests and the firmware verification vectors.
"""

from __future__ import annotations

import numpy as np

from ..fdp.formulation import build_qp, solve_reference
from .reference import RobotReference

G = np.array([0.0, 0.0, -9.81])
FRICTION_SPEED = 0.05   # rad/s: hx_control.h's HX_CTRL_FRICTION_SPEED


def friction_compensation(robot, qd) -> np.ndarray:
    """The joint friction hx_control.h compensates: FV qd + FC sign(qd), the sign made linear below
    FRICTION_SPEED (N*m, leg-major); zero for a description without friction."""
    joints = [jt for leg in robot.legs for jt in leg.model.joints]
    fv = np.array([float(jt.viscous_friction or 0) for jt in joints])
    fc = np.array([float(jt.coulomb_friction or 0) for jt in joints])
    qd = np.asarray(qd, float)
    return fv * qd + fc * qd / np.maximum(np.abs(qd), FRICTION_SPEED)


def reference_step(robot, q, qd, x_d, xd_d, xdd_d, kp, kv, contact, mu, accel, domega, omega, servo, f_min=0.0, g=G,
                   q_posture=None, posture_kp=0.0, posture_kv=0.0):
    """Returns dict(x, xd, qdd, accel, domega, wrench, f, tau) (tau before clamping), or None when
    quadprog finds the force distribution infeasible. With q_posture, legs of more than 3 joints add
    the null-space term (I - J^+ J) z, z = posture_kp (q_posture - q) - posture_kv qd, J^+ by numpy.linalg.pinv."""
    ref = RobotReference(robot)
    n, L = robot.leg_dof, robot.num_legs
    x, xd, qdd, corr, J = [], [], [], [], []
    for j, leg in enumerate(ref.legs):
        s = slice(n * j, n * j + n)
        Jj = leg.jacobian(q[s])
        p = leg.fk(q[s])
        v = Jj @ qd[s]
        c = kv * (xd_d[3 * j:3 * j + 3] - v) + kp * (x_d[3 * j:3 * j + 3] - p)
        r = xdd_d[3 * j:3 * j + 3] + c - leg.contact_acceleration(q[s], qd[s], np.zeros(n))
        Jp = np.linalg.pinv(Jj)
        qdd_j = Jp @ r
        if q_posture is not None and n > 3:
            z = posture_kp * (np.asarray(q_posture)[s] - q[s]) - posture_kv * qd[s]
            qdd_j = qdd_j + (np.eye(n) - Jp @ Jj) @ z
        qdd.append(qdd_j)
        x.append(p), xd.append(v), corr.append(c), J.append(Jj)
    a, alpha = np.array(accel, float), np.array(domega, float)
    if servo and contact:
        # a + alpha x p_j = -c_j in the least-squares sense: rows [I, -[p_j]x] (a, alpha) = -c_j
        rows = [np.hstack([np.eye(3), -np.array([[0, -x[j][2], x[j][1]], [x[j][2], 0, -x[j][0]], [-x[j][1], x[j][0], 0]])])
                for j in contact]
        sol = np.linalg.lstsq(np.vstack(rows), -np.concatenate([corr[j] for j in contact]), rcond=None)[0]
        a, alpha = a + sol[:3], alpha + sol[3:]
    qdd = np.concatenate(qdd)
    tau0, W0 = ref.inverse_dynamics(q, qd, qdd, np.zeros(3 * L), g, omega, alpha, a)
    tau0 = tau0 + friction_compensation(robot, qd)
    W = -W0
    tau_max = np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])
    qp = build_qp(contact, np.array(x), J, W, mu, tau_max, tau_offset=tau0, f_min=f_min)
    solution = solve_reference(qp, "quadprog")
    if solution is None:
        return None
    f = qp.forces(solution).reshape(-1)
    tau = tau0 - np.concatenate([J[j].T @ f[3 * j:3 * j + 3] for j in range(L)])
    return dict(x=np.concatenate(x), xd=np.concatenate(xd), qdd=qdd, accel=a, domega=alpha, wrench=W, f=f, tau=tau)
