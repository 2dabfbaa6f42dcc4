"""Full-robot inverse dynamics: every leg's Newton-Euler on a moving platform plus the platform's
Newton-Euler equation (paper Eq. 27-28).

Inputs, all in the body frame (origin at the platform CoG): g (gravity), omega and domega (platform
angular velocity and acceleration), accel (CoG linear acceleration), the joint states of all legs and
the ground reaction f_j ON each foot. Outputs: joint torques of all legs, and the residual wrench

    W = [ m0 (accel - g) - sum_j F_j ;  I0 domega + omega x (I0 omega) - sum_j (C_j + P_j x F_j) ]

where F_j, C_j are the force and moment leg j applies to the platform at its joint 1 (P_j its
position). W is the external wrench (force, and moment about the CoG) that must still act on the
platform for the motion to happen: zero when the foot forces are consistent with the motion.
"""

from __future__ import annotations

import sympy as sp

from ..description.model import Robot
from .inertias import standard_platform
from .kinematics import build_chain, in_last_frame
from .mdh import constant_part
from .newton_euler import body_wrench, newton_euler
from .program import Program, cross


def robot_inverse_dynamics(prog: Program, robot: Robot, cq, sq, qd, qdd, f, g, omega, domega, accel,
                           inertias=None):
    """cq, sq: per-leg cosines and sines of the joint angles; qd, qdd: per-leg joint symbols;
    f: per-leg 3-vectors (body frame). Returns (tau list, W).

    inertias: (platform, per-leg links) as symbolic/base_inertias.py's robot_base_inertias gives them (the
    same tau and W from fewer terms); the description's standard parameters by default."""
    if inertias is None:
        inertias = (standard_platform(robot), [None] * robot.num_legs)
    platform, legs = inertias
    force_sum, moment_sum = sp.zeros(3, 1), sp.zeros(3, 1)
    taus = []
    base_accel = prog.let_matrix(accel - g)
    for j, leg in enumerate(robot.legs):
        m = leg.mount
        chain = build_chain(prog, leg.model, cq[j], sq[j], first_constant=constant_part(m.gamma, m.b, m.alpha, m.d))
        f_env = in_last_frame(prog, chain, -f[j])
        ne = newton_euler(prog, leg.model, chain, qd[j], qdd[j], base_omega=omega, base_domega=domega,
                          base_accel=base_accel, f_env_last=f_env, inertias=legs[j])
        taus.append(ne.tau)
        R1, o1 = chain.abs_R[0], chain.abs_p[0]
        F_on_body = prog.let_matrix(-(R1 * ne.base_force))
        C_on_body = prog.let_matrix(-(R1 * ne.base_moment))
        force_sum += F_on_body
        moment_sum += C_on_body + cross(o1, F_on_body)
    own_force, own_moment = body_wrench(platform, omega, domega, base_accel)   # about the body-frame origin
    wrench_force = own_force - force_sum
    wrench_moment = own_moment - moment_sum
    return taus, sp.Matrix.vstack(wrench_force, wrench_moment).applyfunc(prog.let)
