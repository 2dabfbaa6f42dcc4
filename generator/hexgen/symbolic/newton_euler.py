"""Recursive Newton-Euler for one leg, after Khalil and Dombre (paper Eq. 6-19).

Forward pass: link angular velocity, angular acceleration and origin acceleration, each in its own
frame. Gravity enters as an upward acceleration of the base (paper Eq. 11). Backward pass: the
force and moment each link receives from its predecessor, about its frame origin.

Sign convention: ``f_env`` is the force the contact point exerts ON the environment (the paper's f
in Eq. 4). The public API uses the ground reaction ``f = -f_env``.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..description.model import LegModel
from .inertias import standard_inertias
from .kinematics import Chain
from .program import Program, cross, dot

Z = sp.Matrix([0, 0, 1])


@dataclass(frozen=True)
class NewtonEulerResult:
    """tau: joint torques (N*m); base_force/base_moment: what the base exerts on link 1, in frame 1, about O_1."""
    tau: sp.Matrix
    base_force: sp.Matrix
    base_moment: sp.Matrix


def forward_pass(prog: Program, chain: Chain, qd, qdd, *, base_omega, base_domega, base_accel):
    """Angular velocity w, angular acceleration dw and origin acceleration dv of every link, in its frame.

    base_omega, base_domega: angular velocity/acceleration of the base, in base coordinates.
    base_accel: acceleration of the base origin minus gravity, in base coordinates.
    """
    w, dw, dv = base_omega, base_domega, base_accel
    ws, dws, dvs = [], [], []
    for i in range(len(chain.rel_R)):
        A, P = chain.rel_R[i].T, chain.rel_p[i]
        dv = prog.let_matrix(A * (dv + cross(dw, P) + cross(w, cross(w, P))))
        w_in = prog.let_matrix(A * w)
        dw = prog.let_matrix(A * dw + qdd[i] * Z + qd[i] * cross(w_in, Z))
        w = prog.let_matrix(w_in + qd[i] * Z)
        ws.append(w)
        dws.append(dw)
        dvs.append(dv)
    return ws, dws, dvs


def body_wrench(body, w, dw, dv) -> tuple[sp.Matrix, sp.Matrix]:
    """Newton-Euler wrench of a rigid body (paper Eq. 16-17): the force m dv + dw x ms + w x (w x ms) and the
    moment about its frame origin J dw + w x (J w) + ms x dv; body: a symbolic/inertias.py LinkInertia
    (inertia J about the origin, first moment ms, mass m), w, dw its angular velocity and acceleration,
    dv its origin's acceleration minus gravity, all in its frame."""
    J, ms, m = body.inertia, body.first_moment, body.mass
    return m * dv + cross(dw, ms) + cross(w, cross(w, ms)), J * dw + cross(w, J * w) + cross(ms, dv)


def newton_euler(prog: Program, model: LegModel, chain: Chain, qd, qdd, *, base_omega, base_domega, base_accel,
                 f_env_last: sp.Matrix, include_rotor: bool = True, inertias=None) -> NewtonEulerResult:
    """Joint torques of a leg; base motion as in :func:`forward_pass`.

    f_env_last: force the contact point exerts on the environment, in the last link frame.
    Rotor inertias add Ia_i qdd_i to tau_i (gyroscopic rotor terms are neglected, as in the paper).
    inertias: the links' parameters (symbolic/inertias.py), the description's standard ones by default;
    the grouped set gives the same tau but not the same base wrench.
    """
    n = model.dof
    inertias = standard_inertias(model) if inertias is None else inertias
    ws, dws, dvs = forward_pass(prog, chain, qd, qdd, base_omega=base_omega, base_domega=base_domega,
                                base_accel=base_accel)
    F, N = [], []
    for i in range(n):
        force, moment = body_wrench(inertias[i], ws[i], dws[i], dvs[i])
        F.append(prog.let_matrix(force))
        N.append(prog.let_matrix(moment))
    f = prog.let_matrix(F[-1] + f_env_last)
    nm = prog.let_matrix(N[-1] + cross(chain.contact_p, f_env_last))
    tau = [None] * n
    tau[n - 1] = nm[2]
    for i in range(n - 2, -1, -1):
        R, P = chain.rel_R[i + 1], chain.rel_p[i + 1]
        f_next = R * f
        nm = prog.let_matrix(N[i] + R * nm + cross(P, f_next))
        f = prog.let_matrix(F[i] + f_next)
        tau[i] = nm[2]
    if include_rotor:
        tau = [t + inertias[i].rotor * qdd[i] for i, t in enumerate(tau)]
    return NewtonEulerResult(sp.Matrix([prog.let(t) for t in tau]), f, nm)


def contact_bias_acceleration(prog: Program, chain: Chain, qd) -> sp.Matrix:
    """Jdot qd: the contact-point acceleration at qdd = 0 with a fixed, gravity-free base, in base coordinates."""
    zero = sp.zeros(3, 1)
    ws, dws, dvs = forward_pass(prog, chain, qd, [0] * len(qd), base_omega=zero, base_domega=zero, base_accel=zero)
    w, dw, dv, pc = ws[-1], dws[-1], dvs[-1], chain.contact_p
    return prog.let_matrix(chain.abs_R[-1] * (dv + cross(dw, pc) + cross(w, cross(w, pc))))


__all__ = ["NewtonEulerResult", "body_wrench", "contact_bias_acceleration", "forward_pass", "newton_euler", "dot"]
