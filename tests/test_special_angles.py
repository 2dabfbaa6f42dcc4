"""Every exact special angle (0, +-90, +-180, 270 deg, written in deg or in rad) through every MDH angle
(mount gamma, joint gamma, alpha and theta offset, contact gamma, alpha and theta) gives C that agrees
with the NumPy reference, which builds each transform from the angle's radians and shares nothing with
the symbolic chain. (An exact 180 deg offset was once dropped: sin = 0 was taken for "no offset".)"""

from __future__ import annotations

import math
import re

import pytest

from hexgen.check.verify import format_table, verify
from hexgen.description import load_robot

from conftest import PAPER, build_library

SPECIAL = [0, 90, -90, 180, -180, 270]


def _angle(deg: int, unit: str) -> str:
    return f"{deg} deg" if unit == "deg" else f"{repr(math.radians(deg))} rad"


def _special_robot(unit: str) -> str:
    text = PAPER.read_text()
    start, end = text.index("[leg_models.paper_leg]"), text.index("# ASSUMPTION (Fig. 10")
    block, head = text[start:end], text[:start]
    models = []
    # model k puts the special angles into a different group of MDH angles (rotated through the set)
    for k in range(6):
        s = [SPECIAL[(k + i) % 6] for i in range(6)]
        b = block.replace("leg_models.paper_leg", f"leg_models.m{k}")
        femur, tibia = b.index('name = "femur"'), b.index('name = "tibia"')
        contact = b.index("contact]")
        parts = [b[:femur], b[femur:tibia], b[tibia:contact], b[contact:]]
        parts[0] = parts[0].replace('theta_offset = "0 deg"', f'theta_offset = "{_angle(s[0], unit)}"')
        if k % 2 == 0:
            parts[1] = parts[1].replace('theta_offset = "0 deg"', f'theta_offset = "{_angle(s[1], unit)}"')
            parts[2] = parts[2].replace('gamma = "0 deg"', f'gamma = "{_angle(s[2], unit)}"')
            parts[3] = parts[3].replace('theta = "0 deg"', f'theta = "{_angle(s[3], unit)}"')
        else:
            parts[1] = parts[1].replace('alpha = "-90 deg"', f'alpha = "{_angle(s[1], unit)}"')
            parts[2] = parts[2].replace('theta_offset = "0 deg"', f'theta_offset = "{_angle(s[2], unit)}"')
            parts[2] = parts[2].replace('alpha = "0 deg"', f'alpha = "{_angle(s[4], unit)}"')
            parts[3] = parts[3].replace('gamma = "0 deg"', f'gamma = "{_angle(s[3], unit)}"')
            parts[3] = parts[3].replace('alpha = "0 deg"', f'alpha = "{_angle(s[5], unit)}"')
        models.append("".join(parts))
    legs = []
    # stand on the paper's corners, each leg with its own model and a special mount yaw
    for k, (x, y) in enumerate([(0.3, 0.125), (-0.3, 0.125), (0, -0.125), (0.3, -0.125), (-0.3, -0.125), (0, 0.125)]):
        legs.append(f'[[legs]]\nname = "leg{k}"\nmodel = "m{k}"\ngait_group = "{"AB"[k // 3]}"\n'
                    f'mount = {{ gamma = "{_angle(SPECIAL[k], unit)}", d = "{math.hypot(x, y)} m" }}\n')
    return head + "".join(models) + "\n".join(legs)


@pytest.mark.parametrize("unit", ["deg", "rad"])
def test_special_angles_agree_with_the_reference(tmp_path, unit):
    path = tmp_path / f"special_{unit}.toml"
    path.write_text(_special_robot(unit))
    robot, _, lib = build_library(path, tmp_path / "build")
    # the radian spellings are read as the exact right angles they stand for
    assert all(j.theta_offset.degrees is not None for m in robot.leg_models for j in m.joints)
    results = verify(robot, lib, samples=8, seed=3, use_mujoco=False)
    failed = [r for r in results if not r.passed and not r.skipped]
    assert not failed, format_table(results)
    assert len([r for r in results if not r.skipped]) >= 10, format_table(results)


def test_radians_near_a_right_angle_are_that_angle(tmp_path):
    from hexgen.description.units import parse_angle
    assert parse_angle("3.141592653589793 rad").degrees == 180
    assert parse_angle("-1.5707963267948966 rad").degrees == -90
    assert parse_angle("0 rad").degrees == 0
    assert parse_angle("4.71238898038469 rad").degrees == 270
    assert parse_angle("3.1415 rad").degrees is None        # not within the snap: stays a float angle
    assert parse_angle("0.7853981633974483 rad").degrees is None


def test_ik_structure_is_read_from_values_not_spelling(tmp_path):
    """The paper leg with femur gamma "0 rad" and alpha "-1.5707963267948966 rad" keeps its analytic IK."""
    text = PAPER.read_text()
    femur = text.index('name = "femur"')
    text = text[:femur] + re.sub(r'gamma = "0 deg"', 'gamma = "0 rad"', text[femur:], count=1)
    text = text.replace('alpha = "-90 deg"', 'alpha = "-1.5707963267948966 rad"')
    path = tmp_path / "rad.toml"
    path.write_text(text)
    robot = load_robot(path)
    from hexgen.symbolic.ik import supports_analytic_ik
    assert supports_analytic_ik(robot.leg_models[0]) is None
