"""The updated description: the prior's text with each identified link's mass, centre of mass, inertia
and rotor inertia replaced (everything else, comments included, as it was), a comment block on top
saying what was identified from which log, then read back and compared before it may be written."""

from __future__ import annotations

import re

import numpy as np

from ..description.loader import load_robot_text
from ..description.urdf.write import num
from ..symbolic.regressor import KINDS

_HEADER = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")


def link_values(x: np.ndarray, n_links: int) -> list[dict]:
    """Per link: mass (kg), com (m, link frame), inertia about the com (kg*m^2), motor inertia, and joint
    friction where x has it (its 2 n entries after the links'), from standard parameters."""
    out = []
    k = len(KINDS)
    friction = len(x) > k * n_links
    for j in range(n_links):
        p = dict(zip(KINDS, x[k * j:k * j + k]))
        m = max(float(p["M"]), 0.0)
        h = np.array([p["MX"], p["MY"], p["MZ"]])
        c = h / m if m > 1e-12 else np.zeros(3)
        I_O = np.array([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]], [p["XZ"], p["YZ"], p["ZZ"]]])
        I_c = I_O - m * (c @ c * np.eye(3) - np.outer(c, c))
        out.append({"mass": m, "com": c, "inertia": I_c, "motor_inertia": max(float(p["IA"]), 0.0)})
        if friction:
            out[-1].update(viscous_friction=max(float(x[k * n_links + j]), 0.0),
                           coulomb_friction=max(float(x[k * n_links + n_links + j]), 0.0))
    return out


def _replace_keys(lines: list[str], start: int, end: int, values: dict[str, str]) -> list[str]:
    """lines[start:end] is one table's body: each key in ``values`` is replaced where it stands (a value over
    several lines becomes one), keeping the comment that followed its value; keys the table lacks are appended
    at its end."""
    body, i, pending = [], start, dict(values)
    while i < end:
        line = lines[i]
        key = line.split("=", 1)[0].strip() if "=" in line else None
        if key not in pending:
            body.append(line)
            i += 1
            continue
        depth, last = 0, i
        while True:   # the value's lines: until its brackets and braces close
            code = _code(lines[last])
            depth += code.count("[") + code.count("{") - code.count("]") - code.count("}")
            if depth <= 0 or last + 1 >= end:
                break
            last += 1
        comments = [c for c in (_comment(lines[k]) for k in range(i, last + 1)) if c]
        indent = line[:len(line) - len(line.lstrip())]
        body.append(f"{indent}{key} = {pending.pop(key)}" + (f"   {' '.join(comments)}" if comments else ""))
        i = last + 1
    while body and not body[-1].strip():
        body.pop()
    return body + [f"{k} = {v}" for k, v in pending.items()] + [""]


def _split_comment(line: str) -> tuple[str, str]:
    """(code, comment) of a TOML line: the first # outside a string starts the comment."""
    quote, escaped = None, False
    for k, c in enumerate(line):
        if quote:
            if escaped:
                escaped = False
            elif c == "\\" and quote == '"':
                escaped = True
            elif c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "#":
            return line[:k], line[k:].rstrip()
    return line, ""


def _code(line: str) -> str:
    return _split_comment(line)[0]


def _comment(line: str) -> str:
    return _split_comment(line)[1]


def updated_text(text: str, identified: dict[str, list[dict]], comment: list[str]) -> str:
    """``identified``: leg model name -> link_values of its joints."""
    lines = text.splitlines()
    headers = [(i, m.group(1)) for i, line in enumerate(lines) if (m := _HEADER.match(line))]
    headers.append((len(lines), None))
    out = list(lines[:headers[0][0]])
    joint_of = {}
    for (i, name), (nxt, _) in zip(headers, headers[1:]):
        out.append(lines[i])
        parts = name.split(".")
        model = parts[1] if len(parts) >= 3 and parts[0] == "leg_models" and parts[2] == "joints" else None
        if model in identified and len(parts) == 3:          # [[leg_models.M.joints]]
            joint_of[model] = joint_of.get(model, -1) + 1
            v = identified[model][joint_of[model]]
            keys = {"motor_inertia": f'"{num(v["motor_inertia"])} kg*m^2"'}
            if "viscous_friction" in v:
                keys.update(viscous_friction=f'"{num(v["viscous_friction"])} N*m*s/rad"',
                            coulomb_friction=f'"{num(v["coulomb_friction"])} N*m"')
            out += _replace_keys(lines, i + 1, nxt, keys)
        elif model in identified and parts[3:] == ["link"]:   # [leg_models.M.joints.link]
            v = identified[model][joint_of[model]]
            I = v["inertia"]
            out += _replace_keys(lines, i + 1, nxt, {
                "mass": f'"{num(v["mass"])} kg"',
                "com": '{ unit = "m", xyz = [' + ", ".join(num(c) for c in v["com"]) + "] }",
                "inertia": '{ unit = "kg*m^2", matrix = [' + ", ".join(
                    "[" + ", ".join(num(I[r, c]) for c in range(3)) + "]" for r in range(3)) + "] }"})
        elif name == "urdf" and identified:   # the legs' inertials are no longer the URDF's (hexgen verify reads it)
            out += _replace_keys(lines, i + 1, nxt, {"inertials": '"identified"'})
        else:
            out += lines[i + 1:nxt]
    return "\n".join(["# " + c if c else "#" for c in comment] + [""] + out).rstrip() + "\n"


def check_round_trip(new_text: str, path, identified: dict[str, list[dict]]) -> None:
    """Load the new text as hexgen will; every identified value must read back (else ValueError)."""
    robot = load_robot_text(new_text, path)
    for model in robot.leg_models:
        for joint, v in zip(model.joints, identified.get(model.name, [])):
            got = [float(joint.link.mass), float(joint.motor_inertia), *map(float, joint.link.com),
                   *(float(x) for row in joint.link.inertia for x in row)]
            want = [v["mass"], v["motor_inertia"], *v["com"], *v["inertia"].reshape(-1)]
            if "viscous_friction" in v:
                got += [float(joint.viscous_friction), float(joint.coulomb_friction)]
                want += [v["viscous_friction"], v["coulomb_friction"]]
            if not np.allclose(got, want, rtol=1e-9, atol=1e-15):
                raise ValueError(f"leg model {model.name}, joint {joint.name}: the written values do not read back")
