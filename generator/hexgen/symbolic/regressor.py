"""The inertial-parameter regressor of one leg: tau = Y(q, qd, qdd, g) pi (Khalil & Dombre, Ch. 9).

Standard parameters per link j, in the Khalil-Kleinfinger order, all in the link frame j:
    XX YY ZZ XY XZ YZ -- the inertia matrix about the frame ORIGIN O_j (kg*m^2), as its entries:
                         [[XX, XY, XZ], [XY, YY, YZ], [XZ, YZ, ZZ]] (so XY = -integral of x y dm)
    MX MY MZ          -- the first moment m * c_j (kg*m), c_j the centre of mass
    M                 -- the mass (kg)
    IA                -- the rotor inertia on joint j's axis (kg*m^2), adding IA_j qdd_j to tau_j
named e.g. "XX2" (links numbered from 1, as in the paper). Written in the order XX XY XZ YY YZ ZZ MX MY
MZ M IA per link; when the description gives joint friction, FV1..FVn and FC1..FCn follow all links
(tau_j gains FV_j qd_j + FC_j sign(qd_j); sign(0) = 0). The leg is on a fixed body (no platform motion) under gravity g (the mount frame, m/s^2); the
foot is unloaded (the foot force term -J^T f is known and stays outside the regressor).

Newton-Euler is linear in these parameters: for a unit parameter of link j the link's wrench is
    inertia entry E:  F = 0,                          N = E dw + w x (E w)
    first moment e:   F = dw x e + w x (w x e),       N = e x dv
    mass:             F = dv,                         N = 0
(w, dw, dv: angular velocity, angular acceleration and origin acceleration minus gravity, frame j),
and that wrench reaches joints i <= j through the backward recursion of the torques. The forward pass is
shared by every column.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..description.model import LegModel
from .kinematics import Chain
from .mdh import exact
from .inertias import standard_inertias
from .newton_euler import forward_pass
from .program import Program, cross

KINDS = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA")
FRICTION_KINDS = ("FV", "FC")   # viscous (N*m*s/rad) and Coulomb (N*m) joint friction, after all links' KINDS
_INERTIA_ENTRY = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2), "ZZ": (2, 2)}
_AXIS = {"MX": 0, "MY": 1, "MZ": 2}


@dataclass(frozen=True)
class StandardParameter:
    name: str        # e.g. "ZZ2"
    kind: str        # one of KINDS
    link: int        # 0-based joint / link index
    value: sp.Expr   # the description's value, exact


def standard_parameters(model: LegModel) -> list[StandardParameter]:
    """The leg model's standard parameters with the description's values (exact rationals)."""
    out = []
    for j, link in enumerate(standard_inertias(model)):
        K, ms = link.inertia, link.first_moment
        values = {"MX": ms[0], "MY": ms[1], "MZ": ms[2], "M": link.mass, "IA": link.rotor}
        values.update({k: K[r, c] for k, (r, c) in _INERTIA_ENTRY.items()})
        out += [StandardParameter(f"{k}{j + 1}", k, j, sp.sympify(values[k])) for k in KINDS]
    if model.has_friction:
        for kind, field in zip(FRICTION_KINDS, ("viscous_friction", "coulomb_friction")):
            out += [StandardParameter(f"{kind}{j + 1}", kind, j, exact(getattr(jt, field) or 0))
                    for j, jt in enumerate(model.joints)]
    return out


def friction_columns(model: LegModel, qd) -> list[list]:
    """The joint-torque entries of the FV then FC columns (FRICTION_KINDS order, one per joint): the
    friction torque qd_j FV_j + sign(qd_j) FC_j adds to tau_j only (it acts between link j and its
    predecessor, so a platform's wrench does not see it); [] for a model without friction."""
    if not model.has_friction:
        return []
    n = model.dof
    unit = lambda j, x: [x if i == j else sp.Integer(0) for i in range(n)]
    return [unit(j, qd[j]) for j in range(n)] + [unit(j, sp.sign(qd[j])) for j in range(n)]


def unit_wrench(kind: str, w, dw, dv):
    """Force and moment about the frame origin of a body with one unit standard parameter (module doc)."""
    zero = sp.zeros(3, 1)
    if kind in _INERTIA_ENTRY:
        r, c = _INERTIA_ENTRY[kind]
        E = sp.zeros(3, 3)
        E[r, c] = E[c, r] = 1
        return zero, E * dw + cross(w, E * w)
    if kind in _AXIS:
        e = sp.zeros(3, 1)
        e[_AXIS[kind]] = 1
        return cross(dw, e) + cross(w, cross(w, e)), cross(e, dv)
    return dv, zero   # mass


def link_unit_columns(prog: Program, chain: Chain, j: int, kind: str, w, dw, dv, qdd):
    """One standard parameter of link j (0-based): (tau entries of the chain, force and moment the base
    exerts on link 1 in frame 1 about O_1 per unit parameter). w, dw, dv: link j's forward-pass values."""
    n = len(chain.rel_R)
    tau = [sp.Integer(0)] * n
    zero = sp.zeros(3, 1)
    if kind == "IA":   # the rotor adds IA_j qdd_j to tau_j only (symbolic/newton_euler.py)
        tau[j] = qdd[j]
        return tau, zero, zero
    f, nm = (prog.let_matrix(x) for x in unit_wrench(kind, w, dw, dv))
    tau[j] = nm[2]
    for i in range(j - 1, -1, -1):   # carry the wrench down the chain
        R, P = chain.rel_R[i + 1], chain.rel_p[i + 1]
        f = prog.let_matrix(R * f)
        nm = prog.let_matrix(R * nm + cross(P, f))
        tau[i] = nm[2]
    return tau, f, nm


def regressor_columns(prog: Program, model: LegModel, chain: Chain, qd, qdd, g) -> list[sp.Matrix]:
    """Y's columns (n x 1 each), one per standard parameter in standard_parameters' order.

    Fixed body, gravity g (mount frame); unloaded foot."""
    n = model.dof
    zero = sp.zeros(3, 1)
    ws, dws, dvs = forward_pass(prog, chain, qd, qdd, base_omega=zero, base_domega=zero, base_accel=-g)
    columns = []
    for j in range(n):
        for kind in KINDS:
            tau = link_unit_columns(prog, chain, j, kind, ws[j], dws[j], dvs[j], qdd)[0]
            columns.append(sp.Matrix([prog.let(t) for t in tau]))
    return columns + [sp.Matrix(c) for c in friction_columns(model, qd)]
