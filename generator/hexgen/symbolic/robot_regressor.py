"""The full robot's inertial-parameter regressor: [tau; W] = Y(q, qd, qdd, g, omega, domega, accel) pi.

tau are all legs' joint torques and W the residual wrench on the platform of symbolic/platform.py (force,
then moment about the body-frame origin, body frame), every foot unloaded: the foot forces add known terms
(-J^T f to tau, minus their resultant to W) that stay outside the regressor, as for one leg.

pi: the platform's 10 standard parameters, link 0 in Khalil-Kleinfinger numbering (XX0 ... ZZ0 the inertia
about the body-frame origin, MX0 MY0 MZ0 its first moment, M0 its mass; the description puts the origin at
the platform's centre of mass, so MX0 = MY0 = MZ0 = 0 there, but a real trunk's may not be), then each
leg's 11 per link as in symbolic/regressor.py, named "<leg>.ZZ2" and so on.

Base parameters (floating base, the wrench rows measured): rule 1 of symbolic/base_parameters.py from each
leg's last link down to link 1, link 1's YY1, MZ1, M1 moving into the PLATFORM through the leg's mount.
Rules 2-4 do not apply: the platform moves in all six directions, so every link's XXR XY XZ YZ ZZ MX MY
and IA stay (8 per revolute link), and the platform keeps all 10 (Khalil & Dombre 2002, Sec. 9.6 for a
tree on a mobile base); joint friction, where the description gives it, adds FV_j and FC_j per joint (on
tau only). check/base_numeric.py checks the count and the combinations numerically.
"""

from __future__ import annotations


import sympy as sp

from ..description.model import Robot
from .base_parameters import BaseParameter, BaseParameters, friction_base, link_parameter_table, symmetric_body_moved
from .inertias import standard_platform
from .kinematics import build_chain
from .mdh import constant_part
from .newton_euler import forward_pass
from .program import Program, cross
from .regressor import (KINDS, StandardParameter, friction_columns, link_unit_columns, standard_parameters,
                        unit_wrench)

PLATFORM_KINDS = KINDS[:10]                     # no rotor on the platform
LEG_KEPT = ("XX", "XY", "XZ", "YZ", "ZZ", "MX", "MY", "IA")


def robot_standard_parameters(robot: Robot) -> list[StandardParameter]:
    """The platform's 10 (link -1 here, "XX0" ...) then every leg's, with the description's values."""
    body = standard_platform(robot)
    J, ms = body.inertia, body.first_moment
    values = {"XX": J[0, 0], "XY": J[0, 1], "XZ": J[0, 2], "YY": J[1, 1], "YZ": J[1, 2], "ZZ": J[2, 2],
              "MX": ms[0], "MY": ms[1], "MZ": ms[2], "M": body.mass}
    out = [StandardParameter(f"{k}0", k, -1, sp.sympify(values[k])) for k in PLATFORM_KINDS]
    for leg in robot.legs:
        out += [StandardParameter(f"{leg.name}.{p.name}", p.kind, p.link, p.value) for p in standard_parameters(leg.model)]
    return out


def robot_base_parameters(robot: Robot) -> BaseParameters:
    """The robot's base parameters (module doc), platform first, then leg by leg."""
    std = robot_standard_parameters(robot)
    symbols = tuple(sp.Symbol(p.name, real=True) for p in std)
    platform = {k: symbols[i] for i, k in enumerate(PLATFORM_KINDS)}
    offset, tables = len(PLATFORM_KINDS), []
    for leg in robot.legs:
        model, m = leg.model, leg.mount
        P = link_parameter_table(model, symbols[offset:offset + len(KINDS) * model.dof])
        P[0], platform = symmetric_body_moved(P[0], platform, constant_part(m.gamma, m.b, m.alpha, m.d),
                                              model.joints[0].r)
        count = len(standard_parameters(model))
        tables.append((leg, offset, P, std[offset:offset + count]))
        offset += count
    base = [_base(f"{k}0", platform[k], i, symbols) for i, k in enumerate(PLATFORM_KINDS)]
    for leg, offset, P, leg_std in tables:
        for j, row in enumerate(P):
            base += [_base(f"{leg.name}.{k}{j + 1}", row[k], offset + len(KINDS) * j + KINDS.index(k), symbols)
                     for k in LEG_KEPT]
        base += friction_base(leg_std, symbols, offset)
    return BaseParameters(tuple(std), symbols, tuple(base))


def _base(name: str, expr, column: int, symbols) -> BaseParameter:
    expr = sp.expand(expr)
    return BaseParameter(name + ("R" if expr != symbols[column] else ""), expr, column)


def robot_regressor_columns(prog: Program, robot: Robot, cq, sq, qd, qdd, g, omega, domega, accel) -> list[sp.Matrix]:
    """Y's columns ((L n + 6) x 1 each) in robot_standard_parameters' order; body frame, unloaded feet."""
    L, n = robot.num_legs, robot.leg_dof
    base_accel = prog.let_matrix(accel - g)
    columns = []
    for kind in PLATFORM_KINDS:   # the platform's own Newton-Euler wrench enters W with a plus sign
        force, moment = unit_wrench(kind, omega, domega, base_accel)
        columns.append(sp.Matrix([0] * (L * n) + [prog.let(x) for x in (*force, *moment)]))
    for j, leg in enumerate(robot.legs):
        m = leg.mount
        chain = build_chain(prog, leg.model, cq[j], sq[j], first_constant=constant_part(m.gamma, m.b, m.alpha, m.d))
        ws, dws, dvs = forward_pass(prog, chain, qd[j], qdd[j], base_omega=omega, base_domega=domega,
                                    base_accel=base_accel)
        R1, o1 = chain.abs_R[0], chain.abs_p[0]
        for i in range(n):
            for kind in KINDS:
                tau, f1, n1 = link_unit_columns(prog, chain, i, kind, ws[i], dws[i], dvs[i], qdd[j])
                # W = ... - sum(force ON the body): the body exerts f1 on link 1, so W gains + R1 f1 and its moment
                force = prog.let_matrix(R1 * f1)
                moment = prog.let_matrix(R1 * n1 + cross(o1, force))
                col = [0] * (L * n)
                col[j * n:(j + 1) * n] = tau
                columns.append(sp.Matrix([prog.let(x) for x in (*col, *force, *moment)]))
        for tau in friction_columns(leg.model, qd[j]):
            col = [sp.Integer(0)] * (L * n + 6)
            col[j * n:(j + 1) * n] = tau
            columns.append(sp.Matrix(col))
    return columns
