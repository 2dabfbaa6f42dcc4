"""The inertial data the dynamics kernels are derived from, per link: standard or grouped.

Newton-Euler and the kinetic energy are linear in the link parameters (inertia about the frame origin,
first moment, mass, rotor inertia). For a leg on a fixed body the torques depend on the standard
parameters only through the base parameters (symbolic/base_parameters.py), whose regressor columns are
those of the standard parameters they are named after. So a parameter set with every base parameter
in its standard parameter's place and every other parameter zero gives the same torques, the same
inertia matrix and the same kinetic energy as the description's own, exactly, while the zeros drop
whole terms from the derivation: Khalil's way to a minimum-operation model (Khalil & Dombre 2002,
Sec. 9.7). A zeroed parameter is not physical (e.g. link 1 keeps no mass), so the leg's set
(base_inertias) serves the joint-space quantities of a leg on a fixed body only; the full-robot functions,
whose platform wrench depends on more, take the floating-base grouping of symbolic/robot_regressor.py
(robot_base_inertias), which keeps both the torques and that wrench.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..description.model import LegModel, Robot
from .mdh import exact


@dataclass(frozen=True)
class LinkInertia:
    """One link's parameters in its own frame: inertia about the frame origin (kg*m^2), first moment
    m * c (kg*m), mass (kg), and the rotor inertia on its joint axis (kg*m^2)."""
    inertia: sp.Matrix
    first_moment: sp.Matrix
    mass: sp.Expr
    rotor: sp.Expr


def standard_inertias(model: LegModel) -> tuple[LinkInertia, ...]:
    """The description's parameters (inertia moved from the centre of mass to the frame origin, paper Eq. 23)."""
    out = []
    for joint in model.joints:
        link = joint.link
        m = exact(link.mass)
        c = sp.Matrix([exact(x) for x in link.com])
        ic = sp.Matrix([[exact(x) for x in row] for row in link.inertia])
        out.append(LinkInertia(ic + m * ((c.T * c)[0] * sp.eye(3) - c * c.T), m * c, m, exact(joint.motor_inertia)))
    return tuple(out)


def standard_platform(robot: Robot) -> LinkInertia:
    """The platform's description parameters: inertia about the body-frame origin (its CoG, so no first
    moment), its mass, no rotor."""
    body = robot.body
    return LinkInertia(sp.Matrix([[exact(x) for x in row] for row in body.inertia]), sp.zeros(3, 1), exact(body.mass),
                       sp.Integer(0))


_ENTRY = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2), "ZZ": (2, 2)}


def base_inertias(model: LegModel) -> tuple[LinkInertia, ...]:
    """The base parameters in their standard parameters' places, every other parameter zero (module doc):
    equal joint torques, inertia matrix and energy on a fixed body, with fewer non-zero terms."""
    from .base_parameters import base_parameters
    params = base_parameters(model)
    tables = _grouped_tables(params, [(model.dof, len(params.standard))])
    return tuple(_link(p) for p in tables[0])


def robot_base_inertias(robot: Robot) -> tuple[LinkInertia, tuple[tuple[LinkInertia, ...], ...]]:
    """(platform, per-leg links) of the full robot's base parameters (symbolic/robot_regressor.py) in their
    standard parameters' places, every other parameter zero: the same joint torques and platform wrench
    as the description's parameters. The platform's inertia is about the body-frame origin; grouping
    gives it a first moment (link 1's mass at each mount), so its centre of mass is no longer the origin."""
    from .regressor import standard_parameters
    from .robot_regressor import PLATFORM_KINDS, robot_base_parameters
    parts = [(1, len(PLATFORM_KINDS))] + [(leg.model.dof, len(standard_parameters(leg.model))) for leg in robot.legs]
    tables = _grouped_tables(robot_base_parameters(robot), parts)
    return _link(tables[0][0]), tuple(tuple(_link(p) for p in legs) for legs in tables[1:])


def _grouped_tables(params, parts: list[tuple[int, int]]) -> list[list[dict]]:
    """kind -> value per link, per part, from a BaseParameters whose standard list runs part after part;
    parts: (links, standard parameters) of each (the platform: one link whose parameters have link -1)."""
    from .regressor import KINDS
    values = dict(zip(params.symbols, (p.value for p in params.standard)))
    tables = [[dict.fromkeys(KINDS, sp.Integer(0)) for _ in range(links)] for links, _ in parts]
    owner = [i for i, (_, count) in enumerate(parts) for _ in range(count)]
    for b in params.base:
        std = params.standard[b.column]
        if std.kind in KINDS:          # friction is not an inertial parameter
            tables[owner[b.column]][max(std.link, 0)][std.kind] = sp.expand(b.expression.xreplace(values))
    return tables


def _link(p: dict) -> LinkInertia:
    J = sp.zeros(3, 3)
    for kind, (r, c) in _ENTRY.items():
        J[r, c] = J[c, r] = p[kind]
    return LinkInertia(J, sp.Matrix([p["MX"], p["MY"], p["MZ"]]), p["M"], p["IA"])
