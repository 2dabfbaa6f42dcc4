"""The convex MPC in NumPy: the independent reference the generated hx_mpc C (hx_mpc.h) is checked against,
in the test suite and in the firmware vectors (hexgen.check.vectors).

The model -- Di Carlo, Wensing, Katz, Bledt and Kim (IROS 2018), exactly discretised:
State x (13): roll, pitch, yaw (rad); CoM position p (m, world); angular velocity omega (rad/s, world);
CoM velocity v (m/s, world); and the constant -g (m/s^2) as the last state, so gravity enters linearly.
Input u: the ground reaction ON each stance foot, world frame (N), three per foot in foot order.

Linearised about roll = pitch = 0 at the reference yaw psi: the Euler rates are Rz(psi)^T omega, the
world inertia Rz I Rz^T (I the central inertia, body axes), and omega x (I omega) is dropped:

    d(theta)/dt = Rz^T omega      dp/dt = v
    d(omega)/dt = I_w^-1 sum_i r_i x f_i          dv/dt = sum_i f_i / m - g e_z

with r_i the foot's position relative to the CoM (world axes). A^3 = 0 (omega -> theta, -g -> v -> p),
so the zero-order hold is exact in closed form: A_d = I + A dt + A^2 dt^2 / 2, B_d = B dt + A B dt^2 / 2
(A^2 B = 0).

The horizon QP: a reference trajectory from a velocity command, and the condensed problem over the stance
feet's forces.

Condensed (Di Carlo et al. 2018): the states are eliminated through the dynamics, X = A_qp x0 + B_qp U,
so the only unknowns are the forces of the feet in stance at each step (a swing foot's force is zero and
has no variable at all). With L = diag(Q) over the horizon and alpha the force weight,

    minimise   1/2 U^T H U + g^T U,   H = 2 (B_qp^T L B_qp + alpha I),   g = 2 B_qp^T L (A_qp x0 - X_ref)
    subject to C U >= d

where each stance foot's rows are, as in the force distribution (hx_fdp.h), the inscribed k-sided friction
pyramid  -cos(a_i) f_x - sin(a_i) f_y + mu cos(pi/k) f_z >= 0  (a_i = 2 pi i / k), and
f_min <= f_z <= f_max. World frame, flat ground (normal +z), forces in N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..emit.centroidal import CentroidalModel

STATE = 13
GRAVITY_STATE = 12


def rot_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _skew(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def continuous(yaw: float, mass: float, inertia: np.ndarray, feet) -> tuple[np.ndarray, np.ndarray]:
    """(A (13 x 13), B (13 x 3k)) of the linearised model; feet (k, 3): r_i, stance feet only (m)."""
    feet = np.asarray(feet, float).reshape(-1, 3)
    R = rot_z(yaw)
    A = np.zeros((STATE, STATE))
    A[0:3, 6:9] = R.T
    A[3:6, 9:12] = np.eye(3)
    A[11, GRAVITY_STATE] = 1.0
    Iw_inv = np.linalg.inv(R @ np.asarray(inertia, float) @ R.T)
    B = np.zeros((STATE, 3 * len(feet)))
    for i, r in enumerate(feet):
        B[6:9, 3 * i:3 * i + 3] = Iw_inv @ _skew(r)
        B[9:12, 3 * i:3 * i + 3] = np.eye(3) / mass
    return A, B


def discrete(yaw: float, mass: float, inertia: np.ndarray, feet, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(A_d, B_d): the exact zero-order hold of ``continuous`` over dt (s)."""
    A, B = continuous(yaw, mass, inertia, feet)
    A2 = A @ A
    return np.eye(STATE) + A * dt + A2 * (dt * dt / 2), B * dt + A @ B * (dt * dt / 2)


@dataclass(frozen=True)
class Command:
    """A joystick command, held over the horizon: forward and sideways speed in the yawed body frame (m/s),
    yaw rate (rad/s), and the CoM height to hold (m)."""
    vx: float = 0.0
    vy: float = 0.0
    yaw_rate: float = 0.0
    height: float = 0.3


@dataclass(frozen=True)
class HorizonQP:
    H: np.ndarray            # (n, n) symmetric positive definite
    g: np.ndarray            # (n,)
    C: np.ndarray            # (m, n) rows of C U >= d
    d: np.ndarray            # (m,)
    blocks: tuple            # (step, foot) of each 3-column block of U, in order
    A_qp: np.ndarray         # (13 N, 13): X = A_qp x0 + B_qp U predicts x_1 .. x_N
    B_qp: np.ndarray         # (13 N, n)
    x_ref: np.ndarray        # (N, 13)

    def forces(self, U, legs: int) -> np.ndarray:
        """(N, legs, 3): the forces of every foot at every step, zero for swing feet."""
        out = np.zeros((len(self.x_ref), legs, 3))
        for b, (k, i) in enumerate(self.blocks):
            out[k, i] = U[3 * b:3 * b + 3]
        return out

    def predict(self, x0, U) -> np.ndarray:
        """(N, 13): the states the model predicts under U."""
        return (self.A_qp @ np.asarray(x0, float) + self.B_qp @ np.asarray(U, float)).reshape(-1, STATE)


def reference_trajectory(x0, command: Command, steps: int, dt: float, gravity: float = 9.81) -> np.ndarray:
    """(steps, 13): x_1 .. x_N following the command from x0's position and yaw, level (roll = pitch = 0) at
    the commanded height; the yaw rate integrated exactly, the position at the mid-step yaw."""
    x0 = np.asarray(x0, float)
    out = np.zeros((steps, STATE))
    yaw, p = x0[2], x0[3:6].copy()
    body_v = np.array([command.vx, command.vy, 0.0])
    for k in range(steps):
        p = p + rot_z(yaw + 0.5 * command.yaw_rate * dt) @ body_v * dt
        yaw = yaw + command.yaw_rate * dt
        out[k, 2] = yaw
        out[k, 3:5] = p[:2]
        out[k, 5] = command.height
        out[k, 8] = command.yaw_rate
        out[k, 9:12] = rot_z(yaw) @ body_v
        out[k, GRAVITY_STATE] = -gravity
    return out


def pyramid_rows(mu: float, sides: int) -> np.ndarray:
    """(sides, 3): rows a with a . f >= 0 inside the inscribed pyramid (hx_fdp.h's facets)."""
    a = 2 * np.pi * np.arange(sides) / sides
    return np.column_stack([-np.cos(a), -np.sin(a), np.full(sides, mu * np.cos(np.pi / sides))])


def horizon_qp(model: CentroidalModel, x0, x_ref, stance, feet, dt: float, weights, force_weight: float,
               mu: float, f_min: float, f_max: float, sides: int = 4) -> HorizonQP:
    """The condensed QP. x0 (13,), x_ref (N, 13); stance (N, L) bool: foot i supports during step k;
    feet (N, L, 3): foot positions relative to the CoM (world axes, m) during step k; weights (13,) >= 0
    on the state error; force_weight > 0 (1/N^2)."""
    x_ref, stance, feet = np.asarray(x_ref, float), np.asarray(stance, bool), np.asarray(feet, float)
    N, L = stance.shape
    if x_ref.shape != (N, STATE) or feet.shape != (N, L, 3):
        raise ValueError(f"horizon_qp: x_ref must be ({N}, {STATE}) and feet ({N}, {L}, 3)")
    if not (dt > 0 and force_weight > 0 and mu > 0 and 0 <= f_min < f_max and 3 <= sides <= 8):
        raise ValueError("horizon_qp: need dt > 0, force_weight > 0, mu > 0, 0 <= f_min < f_max, 3 <= sides <= 8")
    weights, x0 = np.asarray(weights, float), np.asarray(x0, float)
    if weights.shape != (STATE,) or np.any(weights < 0) or x0.shape != (STATE,):
        raise ValueError(f"horizon_qp: weights must be {STATE} values >= 0 and x0 {STATE} values")
    for name, v in (("x0", x0), ("x_ref", x_ref), ("feet", feet), ("weights", weights),
                    ("dt, force_weight, mu, f_min, f_max", np.array([dt, force_weight, mu, f_min, f_max], float))):
        if not np.all(np.isfinite(v)):
            raise ValueError(f"horizon_qp: {name} must be finite")
    blocks = tuple((k, i) for k in range(N) for i in range(L) if stance[k, i])
    n = 3 * len(blocks)
    A_qp, B_qp = np.zeros((STATE * N, STATE)), np.zeros((STATE * N, n))
    Phi = np.eye(STATE)                                        # A_{k-1} ... A_0
    first = {k: sum(1 for kk, _ in blocks if kk < k) for k in range(N + 1)}
    for k in range(N):
        yaw = x_ref[k, 2]
        on = stance[k]
        A_k, B_k = discrete(yaw, model.mass, model.inertia, feet[k][on], dt)
        rows = slice(STATE * k, STATE * (k + 1))
        if k > 0:
            B_qp[rows] = A_k @ B_qp[STATE * (k - 1):STATE * k]
        B_qp[rows, 3 * first[k]:3 * first[k + 1]] = B_k
        Phi = A_k @ Phi
        A_qp[rows] = Phi
    Lw = np.tile(weights, N)
    H = 2 * (B_qp.T @ (Lw[:, None] * B_qp) + force_weight * np.eye(n))
    g = 2 * B_qp.T @ (Lw * (A_qp @ x0 - x_ref.reshape(-1)))
    facets = pyramid_rows(mu, sides)
    per_foot = np.vstack([facets, [0, 0, 1], [0, 0, -1]])
    rhs = np.concatenate([np.zeros(sides), [f_min, -f_max]])
    C = np.zeros((len(per_foot) * len(blocks), n))
    for b in range(len(blocks)):
        C[len(per_foot) * b:len(per_foot) * (b + 1), 3 * b:3 * b + 3] = per_foot
    d = np.tile(rhs, len(blocks))
    return HorizonQP(0.5 * (H + H.T), g, C, d, blocks, A_qp, B_qp, x_ref)


def with_torque_rows(qp: HorizonQP, jacobians, tau_offset, tau_max) -> tuple[np.ndarray, np.ndarray]:
    """(C, d) of qp plus, per stance foot and step, the joint torque limits of hx_mpc.h:
    -tau_max <= tau_offset - J_w^T f <= tau_max, J_w = jacobians[foot] (3 x dof, world axes, m/rad) held over
    the horizon; tau_offset, tau_max (L * dof) in N*m, leg-major."""
    jacobians = np.asarray(jacobians, float)
    tau_offset, tau_max = np.asarray(tau_offset, float).reshape(-1), np.asarray(tau_max, float).reshape(-1)
    dof = jacobians.shape[2]
    rows, rhs = [qp.C], [qp.d]
    for b, (_, foot) in enumerate(qp.blocks):
        for c in range(dof):
            r = np.zeros(len(qp.g))
            r[3 * b:3 * b + 3] = jacobians[foot][:, c]
            joint = dof * foot + c
            rows += [r[None], -r[None]]
            rhs += [[tau_offset[joint] - tau_max[joint]], [-tau_offset[joint] - tau_max[joint]]]
    return np.vstack(rows), np.concatenate(rhs)
