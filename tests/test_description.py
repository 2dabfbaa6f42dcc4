"""Robot descriptions: the shipped ones load; each kind of bad input names the file, the field and the fix."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from hexgen.description import DescriptionError, load_robot

from conftest import PAPER, QUADRUPED, hexgen_cli_env


def test_paper_robot_matches_the_paper():
    r = load_robot(PAPER)
    assert (r.num_legs, r.leg_dof) == (6, 3)
    m = r.leg_models[0]
    assert [float(j.link.mass) for j in m.joints] == [0.1, 0.07, 0.03]
    # kg*cm^2 -> kg*m^2 conversion, exactly
    assert float(m.joints[0].link.inertia[0][0]) == pytest.approx(1.36e-4, rel=1e-15)
    assert float(m.joints[2].link.inertia[0][0]) == pytest.approx(1e-7, rel=1e-15)
    assert float(m.joints[1].b) == -0.05 and m.joints[1].alpha.degrees == -90
    assert float(m.joints[2].d) == 0.2 and float(m.contact.d) == 0.3
    corner = r.legs[0].mount
    assert float(corner.d) == 0.325 and corner.gamma.radians == pytest.approx(math.atan2(0.125, 0.3))
    assert r.legs[2].mount.gamma.degrees == -90 and float(r.legs[2].mount.d) == 0.125
    assert [leg.gait_group for leg in r.legs] == ["A", "A", "A", "B", "B", "B"]


def test_quadruped_loads_with_full_tensors():
    r = load_robot(QUADRUPED)
    assert (r.num_legs, r.leg_dof) == (4, 4)
    assert float(r.leg_models[0].joints[0].link.inertia[0][1]) != 0


def _mutate(tmp_path: Path, old: str, new: str, count: int = 1) -> Path:
    text = PAPER.read_text()
    assert old in text, old
    path = tmp_path / "robot.toml"
    path.write_text(text.replace(old, new, count))
    return path


CASES = [
    # (old text, new text, field pattern, fix pattern)
    ('mass = "3.9 kg"', '', r"body\.mass", r"add 'mass"),
    ('mass = "3.9 kg"', 'mass = 3.9', r"body\.mass", r'"3\.9 kg"'),
    ('mass = "3.9 kg"', 'mass = "-3.9 kg"', r"body\.mass", r"greater than zero"),
    ('mass = "3.9 kg"', 'mass = "3.9 m"', r"body\.mass", r"kg"),
    ('mass = "3.9 kg"', 'mass = "nan kg"', r"body\.mass", r"e\.g\."),
    ('mass = "3.9 kg"', 'mass = true', r"body\.mass", r"unit"),
    ('friction = 0.6', 'friction = nan', r"contact\.friction", r"finite"),
    ('friction = 0.6', 'friction = -0.1', r"contact\.friction", r"mu > 0"),
    ('xx = 0.021125, yy = 0.117812, zz = 0.137313', 'xx = 0.021125, yy = -0.117812, zz = 0.137313', r"body\.inertia", r"principal moment"),
    ('xx = 0.021125, yy = 0.117812, zz = 0.137313', 'xx = 0.01, yy = 0.02, zz = 0.5', r"body\.inertia", r"triangle|sum of the other"),
    ('xx = 0.021125, yy = 0.117812, zz = 0.137313', 'matrix = [[0.1, 0.01, 0], [0.02, 0.1, 0], [0, 0, 0.1]]', r"body\.inertia", r"symmetric"),
    ('name = "rear_left"', 'name = "front_left"', r"legs\[1\]\.name", r"unique"),
    ('gait_group = "A"', 'gait_group = "A"\ncolour = "red"', r"legs\[0\]\.colour", r"remove it"),
    ('model = "paper_leg"', 'model = "nope"', r"legs\[0\]\.model", r"paper_leg"),
    ('d = "0.20 m"               # paper: l2', 'd = "0.20"', r"joints\[2\]\.d", r"unit"),
    ('stand = "110 deg"', 'stand = "175 deg"', r"joints\[2\]\.stand", r"within the joint limits"),
    ('name = "coxa"', 'name = "coxa"\ngamma = "0 deg"', r"joints\[0\]\.gamma", r"mount"),
    ('format = 1', 'format = 2', r"format", r"format = 1"),
    ('ik_knee = 1', 'ik_knee = 2', r"ik_knee", r"-1"),
    ('name = "coxa"', 'name = "coxa"\nviscous_friction = "0.01 N*m"', r"joints\[0\]\.viscous_friction", r"N\*m\*s/rad"),
    ('name = "coxa"', 'name = "coxa"\ncoulomb_friction = "-0.01 N*m"', r"joints\[0\]\.coulomb_friction", r"zero or more"),
]


@pytest.mark.parametrize("old,new,field,fix", CASES)
def test_bad_description_names_file_field_and_fix(tmp_path, old, new, field, fix):
    path = _mutate(tmp_path, old, new)
    with pytest.raises(DescriptionError) as info:
        load_robot(path)
    err = info.value
    assert err.path == str(path)
    assert re.search(field, err.field), (err.field, str(err))
    assert re.search(fix, err.fix + " " + err.problem), str(err)
    assert str(path) in str(err) and "fix:" in str(err)


def test_toml_syntax_error(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("format = 1\n[robot\n")
    with pytest.raises(DescriptionError, match="not valid TOML"):
        load_robot(path)


def test_cli_bad_description_exits_nonzero_and_writes_nothing(tmp_path):
    path = _mutate(tmp_path, 'mass = "0.07 kg"', 'mass = "0.07"')
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "hexgen.cli", "generate", str(path), "-o", str(out)],
                          capture_output=True, text=True, env=hexgen_cli_env())
    assert proc.returncode == 2
    assert "joints[1].link.mass" in proc.stderr and str(path) in proc.stderr and "fix:" in proc.stderr
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.toml"]   # no temporary folder left behind
