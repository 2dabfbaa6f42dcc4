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
