"""The base parameters in their standard parameters' places, every other parameter zero: what the dynamics
kernels are derived from by default (symbolic/inertias.py's module docstring says why that gives the same
torques, inertia matrix and energy with fewer terms). A layer above the base parameters: it reads the
grouping of symbolic/base_parameters.py (a leg on a fixed body) and symbolic/robot_regressor.py (the
floating base)."""

from __future__ import annotations

import sympy as sp

from ..description.model import LegModel, Robot
from .base_parameters import base_parameters
from .inertias import LinkInertia
from .regressor import KINDS, standard_parameters
from .robot_regressor import PLATFORM_KINDS, robot_base_parameters

_ENTRY = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2), "ZZ": (2, 2)}


def base_inertias(model: LegModel) -> tuple[LinkInertia, ...]:
    """The base parameters in their standard parameters' places, every other parameter zero (module doc):
    equal joint torques, inertia matrix and energy on a fixed body, with fewer non-zero terms."""
    params = base_parameters(model)
    tables = _grouped_tables(params, [(model.dof, len(params.standard))])
    return tuple(_link(p) for p in tables[0])


def robot_base_inertias(robot: Robot) -> tuple[LinkInertia, tuple[tuple[LinkInertia, ...], ...]]:
    """(platform, per-leg links) of the full robot's base parameters (symbolic/robot_regressor.py) in their
    standard parameters' places, every other parameter zero: the same joint torques and platform wrench
    as the description's parameters. The platform's inertia is about the body-frame origin; grouping
    gives it a first moment (link 1's mass at each mount), so its centre of mass is no longer the origin."""
    parts = [(1, len(PLATFORM_KINDS))] + [(leg.model.dof, len(standard_parameters(leg.model))) for leg in robot.legs]
    tables = _grouped_tables(robot_base_parameters(robot), parts)
    return _link(tables[0][0]), tuple(tuple(_link(p) for p in legs) for legs in tables[1:])


def _grouped_tables(params, parts: list[tuple[int, int]]) -> list[list[dict]]:
    """kind -> value per link, per part, from a BaseParameters whose standard list runs part after part;
    parts: (links, standard parameters) of each (the platform: one link whose parameters have link -1)."""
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
