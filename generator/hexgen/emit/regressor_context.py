"""hx_regressor.c's data model: per leg model its base parameters (names, formulas, kernel), per leg the
description's values, and the full robot's base regressor."""

from __future__ import annotations

from ..description.model import Robot
from .c_printer import c_literal


def regressor_context(robot: Robot, by_name: dict, bases: dict, robot_base, real: str) -> dict:
    """hx_regressor.c's data: per model its base parameters (names, formulas, kernel), per leg the values."""
    models, index = [], {}
    for m in robot.leg_models:
        base = bases.get(m.name)
        if base is None:
            continue
        kernel = by_name[f"hxk_{m.name}_regressor"]
        index[m.name] = len(models)
        models.append({"name": m.name, "count": len(base.base), "names": [b.name for b in base.base],
                       "formulas": base.formulas(), "kernel": kernel.c_name, "ops": kernel.ops.total, "base": base,
                       "friction": m.has_friction})
    largest = max((m["count"] for m in models), default=1)
    values = []
    for leg in robot.legs:
        v = models[index[leg.model.name]]["base"].values() if leg.model.name in index else []
        values.append([c_literal(x, real) for x in v] + [c_literal(0.0, real)] * (largest - len(v)))
    out = {"regressor_models": models, "max_base": largest, "regressor_values": values,
           "regressor_leg_models": [index.get(leg.model.name, 0) for leg in robot.legs], "robot_regressor": None,
           "friction_models": [m["name"] for m in models if m["friction"]]}
    if robot_base is not None and "hxk_robot_regressor" in by_name:
        kernel = by_name["hxk_robot_regressor"]
        out["robot_regressor"] = {
            "count": len(robot_base.base), "names": [b.name for b in robot_base.base], "kernel": kernel.c_name,
            "ops": kernel.ops.total, "literals": [c_literal(x, real) for x in robot_base.values()],
            "platform_formulas": [f for b, f in zip(robot_base.base, robot_base.formulas()) if "." not in b.name]}
    return out
