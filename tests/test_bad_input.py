"""Bad input, the classes of the outside report: every one is a one-line error naming the file, the field or
flag and the fix, exit != 0, no traceback, nothing half-written; and nothing of the user's is lost."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexgen.cli import main
from hexgen.description import DescriptionError, load_robot
from hexgen.emit.generate import generate

from conftest import CONFIGS, PAPER

SCENARIO = CONFIGS / "crawl_paper.toml"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


def mutate(tmp_path: Path, old: str, new: str, count: int = 1, source: Path = PAPER, name="robot.toml") -> Path:
    text = source.read_text()
    assert old in text, old
    path = tmp_path / name
    path.write_text(text.replace(old, new, count))
    return path


@pytest.mark.parametrize("raw, words", [
    (b"\xef\xbb\xbf" + PAPER.read_bytes(), "byte-order mark"),
    (PAPER.read_text().encode("utf-16"), "UTF-16"),
    ("# d\u00e9j\u00e0\n".encode("latin-1") + PAPER.read_bytes(), "not UTF-8"),
    (bytes(range(256)) * 4, "binary"),
])
def test_files_that_are_not_utf8_toml(tmp_path, capsys, raw, words):
    path = tmp_path / "robot.toml"
    path.write_bytes(raw)
    code, _, err = run(capsys, "info", path)
    assert code == 2 and words in err and str(path) in err and "fix:" in err


@pytest.mark.parametrize("old, new, field", [
    ('model = "paper_leg"', 'model = ["paper_leg"]', "legs[0].model"),
    ('model = "paper_leg"', 'model = {x = 1}', "legs[0].model"),
    ('format = 1', 'format = true', "format"),
    ('mass = "3.9 kg"', 'mass = "1e400 kg"', "body.mass"),
    ('mass = "3.9 kg"', 'mass = "1e-400 kg"', "body.mass"),
    ('mass = "3.9 kg"', 'mass = "1e-20 kg"', "body.mass"),
    ('xx = 0.021125', 'xx = "1e400"', "body.inertia.xx"),
    ('friction = 0.6', 'friction = "1e400"', "contact.friction"),
    ('lower = "-60 deg"', 'lower = "-1e400 deg"', "joints[0].lower"),
    ('torque_max = "4 N*m"', 'torque_max = "1e400 N*m"', "joints[0].torque_max"),
    ('d = "0.20 m"', 'd = "1e300 m"', "joints[2].d"),
    ('name = "front_left"', 'name = "stra\u00dfe"', "legs[0].name"),
    ('name = "front_left"', 'name = "leg\u00b2"', "legs[0].name"),
    ('name = "rear_left"', 'name = "FRONT_LEFT"', "legs[1].name"),
])
def test_description_values_out_of_class(tmp_path, capsys, old, new, field):
    path = mutate(tmp_path, old, new)
    code, _, err = run(capsys, "info", path)
    assert code == 2 and field in err and "fix:" in err, err


def test_huge_exponents_are_refused_at_once(tmp_path, capsys, monkeypatch):
    """Refused from the text, before any exact arithmetic (Fraction of 1e-100000000 would take minutes): no
    time is asserted, the number is never turned into a Fraction."""
    import hexgen.description.units as units
    real = units.Fraction

    def guarded(*args):
        assert not any(isinstance(a, str) and "100000000" in a for a in args), "parsed the huge exponent exactly"
        return real(*args)
    monkeypatch.setattr(units, "Fraction", guarded)
    path = mutate(tmp_path, 'mass = "3.9 kg"', 'mass = "1e-100000000 kg"')
    code, _, err = run(capsys, "info", path)
    assert code == 2 and "body.mass" in err


@pytest.mark.parametrize("old, new, field", [
    ('name = "front_left"', 'name = "dof"', "legs[0].name"),
])
def test_names_that_would_collide_in_c(tmp_path, capsys, old, new, field):
    path = mutate(tmp_path, old, new)
    code, _, err = run(capsys, "generate", path, "-o", tmp_path / "out", "-q")
    assert code == 2 and field in err and "HX_LEG_DOF" in err and not (tmp_path / "out").exists()


def test_a_leg_model_named_after_a_robot_kernel(tmp_path):
    text = PAPER.read_text().replace("paper_leg", "robot")
    path = tmp_path / "robot.toml"
    path.write_text(text)
    with pytest.raises(DescriptionError, match="hxk_robot_inverse_dynamics"):
        generate(load_robot(path))


def test_too_many_legs(tmp_path, capsys):
    text = PAPER.read_text()
    leg = text[text.index("[[legs]]"):text.index("[[legs]]", text.index("[[legs]]") + 1)]
    path = tmp_path / "robot.toml"
    path.write_text(text + "".join(leg.replace('"front_left"', f'"extra{i}"') for i in range(27)))
    code, _, err = run(capsys, "info", path)
    assert code == 2 and "at most 31" in err


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(position=st.integers(0, 10_000), junk=st.sampled_from(['"', "[", "]", "=", "nan", "1e999", '"1e-99999 kg"',
                                                              "true", "{}", "\u00e9", "\x00", '"x"', "-", "[[legs]]"]))
def test_random_mutations_give_clear_errors_never_tracebacks(tmp_path, capsys, position, junk):
    text = PAPER.read_text()
    cut = position % len(text)
    path = tmp_path / "robot.toml"
    path.write_text(text[:cut] + junk + text[cut + 1:])
    code, out, err = run(capsys, "info", path)
    assert code in (0, 2), err
    if code == 2:
        assert "fix:" in err or "hexgen:" in err


def test_verify_refuses_zero_samples(capsys):
    with pytest.raises(SystemExit) as e:
        main(["verify", str(PAPER), "--samples", "0"])
    assert e.value.code == 2
    assert "not positive" in capsys.readouterr().err


@pytest.mark.parametrize("flag, value", [("--duration", "nan"), ("--duration", "inf"), ("--seed", "-1"),
                                         ("--seed", str(2**70))])
def test_simulate_flags_are_range_checked(capsys, flag, value):
    with pytest.raises(SystemExit) as e:
        main(["simulate", "--scenario", str(SCENARIO), flag, value, "-o", "/nonexistent/never"])
    assert e.value.code == 2


@pytest.mark.parametrize("old, new, field", [
    ('duration = "15 s"', 'duration = "1e6 s"', "gait.duration"),
    ('wavelength = "0.3 m"', 'wavelength = "0.3 mm"', "terrain.wavelength"),
    # accepted before, then the run stopped with exit 5 (issue 29)
    ('max_tilt = "30 deg"', 'max_tilt = "-1 deg"', "simulation.max_tilt"),
    ('initial_joint_error = "2 deg"', 'initial_joint_error = "1000 deg"', "simulation.initial_joint_error"),
])
def test_scenario_sizes_are_bounded(tmp_path, capsys, old, new, field):
    path = mutate(tmp_path, old, new, source=SCENARIO, name="scenario.toml")
    code, _, err = run(capsys, "simulate", "--scenario", path, "-q", "-o", tmp_path / "out")
    assert code == 2 and field in err
    assert not (tmp_path / "out").exists()   # refused before the controller was built (no time asserted)


def test_scenario_with_start_equal_to_end(tmp_path, capsys):
    path = mutate(tmp_path, 'end = { unit = "m", xy = [0.1, 0.3] }', 'end = { unit = "m", xy = [0, 0] }',
                  source=SCENARIO, name="scenario.toml")
    code, _, err = run(capsys, "simulate", "--scenario", path, "-q", "-o", tmp_path / "out")
    assert code == 2 and "path.end" in err


def test_a_scenario_that_is_a_folder_or_garbage(tmp_path, capsys):
    code, _, err = run(capsys, "simulate", "--scenario", tmp_path, "-q", "-o", tmp_path / "out")
    assert code == 2 and "scenario" in err
    garbage = tmp_path / "g.toml"
    garbage.write_bytes(b"\x00\x01\x02garbage")
    code, _, err = run(capsys, "simulate", "--scenario", garbage, "-q", "-o", tmp_path / "out")
    assert code == 2 and "binary" in err


def test_export_to_a_missing_folder_or_onto_a_folder(tmp_path, capsys):
    code, _, err = run(capsys, "export", PAPER, "--format", "mjcf", "-o", tmp_path / "nodir" / "x.xml")
    assert code == 2 and "does not exist" in err
    code, _, err = run(capsys, "export", PAPER, "--format", "mjcf", "-o", tmp_path)
    assert code == 2 and "is a folder" in err
    assert not [p for p in tmp_path.iterdir() if "hexgen-tmp" in p.name]


def test_simulate_into_a_file(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("mine")
    code, _, err = run(capsys, "simulate", "--scenario", SCENARIO, "-q", "-o", target)
    assert code == 2 and "is a file" in err and target.read_text() == "mine"


def test_generate_below_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    code, _, err = run(capsys, "generate", PAPER, "-o", f / "sub", "-q")
    assert code == 2 and "is a file" in err


def test_verify_with_a_library_that_is_not_one(tmp_path, capsys):
    fake = tmp_path / "libhexgen.so"
    fake.write_text("not a library")
    gen = tmp_path / "gen"
    assert run(capsys, "generate", PAPER, "-o", gen, "-q")[0] == 0
    code, _, err = run(capsys, "verify", PAPER, "--generated", gen, "--library", fake, "-q")
    assert code == 2 and "libhexgen.so" in err


def test_regenerating_keeps_what_the_user_put_there(tmp_path, capsys):
    gen = tmp_path / "gen"
    assert run(capsys, "generate", PAPER, "-o", gen, "-q")[0] == 0
    (gen / "my_notes.c").write_text("/* mine */")
    code, _, err = run(capsys, "generate", PAPER, "-o", gen, "-q")
    assert code == 0 and "my_notes.c" in err and (gen / "my_notes.c").read_text() == "/* mine */"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".gen.hexgen")]


def test_a_run_killed_between_the_renames_loses_nothing(tmp_path, capsys):
    """What a killed write_tree can leave: the old folder renamed aside, the new one never moved in."""
    gen = tmp_path / "gen"
    assert run(capsys, "generate", PAPER, "-o", gen, "-q")[0] == 0
    (gen / "my_notes.c").write_text("/* mine */")
    os.rename(gen, tmp_path / ".gen.hexgen-old-killed")
    (tmp_path / ".gen.hexgen-tmp-killed").mkdir()
    assert run(capsys, "generate", PAPER, "-o", gen, "-q")[0] == 0
    assert (gen / "my_notes.c").read_text() == "/* mine */" and (gen / "hexgen.h").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen"]


def test_an_old_copy_that_resists_removal_is_no_failed_write(tmp_path, capsys, monkeypatch):
    """Replacing a folder whose files cannot be removed at first (a read-only folder of the user's; as root the
    test makes unlink fail once instead): the write succeeded, so it says so, and no hidden copy stays behind
    (it said "nothing was changed" with the folder already replaced, and left .gen.hexgen-tmp-*)."""
    import shutil
    gen = tmp_path / "gen"
    assert run(capsys, "generate", PAPER, "-o", gen, "-q")[0] == 0
    (gen / "hexgen.h").write_text("/* OLD-COPY-MARKER */")
    real_unlink, failed = os.unlink, []

    def unlink_fails_once(path, *args, **kwargs):
        if not failed:   # only the replaced copy is removed in this run (rmtree unlinks by name, relative to a dir fd)
            failed.append(path)
            raise PermissionError(13, "Permission denied", str(path))
        return real_unlink(path, *args, **kwargs)
    monkeypatch.setattr(shutil.os, "unlink", unlink_fails_once)
    code, _, err = run(capsys, "generate", PAPER, "-o", gen, "-q")
    assert code == 0 and failed, err
    assert "OLD-COPY-MARKER" not in (gen / "hexgen.h").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen"]


def test_missing_optional_dependency_names_the_extra(monkeypatch, capsys):
    import builtins
    real_import = builtins.__import__

    def no_mujoco(name, *args, **kwargs):
        if name == "mujoco" or name.startswith("mujoco."):
            raise ModuleNotFoundError("No module named 'mujoco'", name="mujoco")
        return real_import(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    code, _, err = run(capsys, "simulate", "--scenario", SCENARIO, "--duration", "1", "-q", "-o", "/tmp/hexgen-no-mujoco")
    assert code == 2 and "hexgen[sim]" in err


def test_a_one_joint_leg_builds_warning_free_and_verifies(tmp_path):
    """RHex-like legs: one joint each. M is then constant, and its kernel must still compile under -Werror."""
    from hexgen.check.verify import format_table, verify
    from conftest import build_library
    text = PAPER.read_text()
    path = tmp_path / "one_joint.toml"
    path.write_text(text[:text.index("# Joint 2 (femur")] + text[text.index("# Contact point"):])
    robot, _, lib = build_library(path, tmp_path / "build")
    assert robot.leg_dof == 1
    results = verify(robot, lib, samples=5, seed=1)
    assert not [r for r in results if not r.passed and not r.skipped], format_table(results)


def test_build_in_a_path_make_cannot_take(tmp_path):
    """Blanks, ':', '#', '$' and '%' in the output path (make splits or interprets them): the build goes
    through plain symlinks and the library lands where it was asked for."""
    import numpy as np
    from hexgen.toolchain.model import build_model
    folder = tmp_path / "My Robots #1: $x %y"
    robot = load_robot(PAPER)
    gen, lib = build_model(robot, folder)
    assert any(folder.rglob("libhexgen.so"))
    assert np.all(np.isfinite(lib.leg_fk(0, np.zeros(robot.leg_dof))))
    assert not list(Path(tempfile.gettempdir()).glob("hexgen-make-*"))


def test_a_plan_error_leaves_nothing_behind(tmp_path, capsys):
    """exit 4 (the plan cannot be followed: a stability margin no body position meets) and exit 2 (the
    tripod on a robot with one gait group, found once the feet are known): the controller the run built
    is removed again; what the user had in the folder stays."""
    from conftest import QUADRUPED, ROOT
    strict = tmp_path / "strict.toml"
    text = (ROOT / "configs" / "crawl_a1.toml").read_text().replace('stability_margin = "3 cm"', 'stability_margin = "30 cm"')
    strict.write_text("\n".join(line for line in text.splitlines() if not line.startswith("stand =")) + "\n")
    for scenario, code, said in ((None, 2, "gait.kind"), (strict, 4, "nothing written")):
        extra = [] if scenario is None else ["--scenario", str(scenario)]
        fresh = tmp_path / f"run{code}"
        assert main(["simulate", str(QUADRUPED), "--plant", "model", "-o", str(fresh), "--no-plots", "-q", *extra]) == code
        assert said in capsys.readouterr().err and not fresh.exists()
        mine = tmp_path / f"mine{code}"
        mine.mkdir()
        (mine / "notes.txt").write_text("keep me")
        assert main(["simulate", str(QUADRUPED), "--plant", "model", "-o", str(mine), "--no-plots", "-q", *extra]) == code
        assert sorted(os.listdir(mine)) == ["notes.txt"]


def test_an_unsatisfiable_scenario_stops_cleanly(tmp_path):
    """f_min = 1000 N per foot (no robot here weighs that): the model plant runs away; the run ends
    "diverged" with exit 5, a valid summary.json and the reason, not an internal error."""
    import json
    from conftest import ROOT
    scenario = tmp_path / "fmin.toml"
    text = (ROOT / "configs" / "crawl_paper.toml").read_text()
    scenario.write_text("\n".join('f_min = "1000 N"' if line.startswith("f_min") else line for line in text.splitlines()) + "\n")
    out = tmp_path / "run"
    assert main(["simulate", str(PAPER), "--scenario", str(scenario), "--plant", "model", "-o", str(out),
                 "--no-plots", "--duration", "2", "-q"]) == 5
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] in ("diverged", "unbalanced", "controller error") and "t =" in summary["message"]


def test_animate_without_an_off_screen_gl_still_runs(tmp_path):
    """--animate where MuJoCo gets no GL context (here: GLX without a display): the walk runs, the
    output says why there is no walk.gif, and nothing crashes."""
    import subprocess
    import sys
    from conftest import hexgen_cli_env
    env = dict(hexgen_cli_env(), MUJOCO_GL="glx")
    env.pop("DISPLAY", None)
    proc = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", "--plant", "mujoco", "-o", str(tmp_path / "run"),
                           "--no-plots", "--duration", "3", "--animate", "-q"], capture_output=True, text=True, env=env)
    assert proc.returncode in (0, 5), proc.stderr
    assert "animation not rendered" in proc.stdout and "Traceback" not in proc.stderr
    assert not (tmp_path / "run" / "walk.gif").exists()


def test_firmware_output_path_make_cannot_take_is_refused(tmp_path, capsys):
    """The cross builds cannot go through symlinks as the host build does (ld map files, QEMU paths):
    a plain one-line refusal naming -o, before anything is built."""
    out = tmp_path / "fw dir #1"
    assert main(["firmware", "test", str(PAPER), "-o", str(out), "--target", "cortex-m4f", "-q"]) == 2
    err = capsys.readouterr().err
    assert "-o" in err and "pass a plain one" in err and not out.exists()


def test_a_stand_outside_the_joint_limits_is_blamed_on_the_stand(tmp_path, capsys):
    """It was refused as an unreachable foot target, whose advice (path, step height) cannot help."""
    path = mutate(tmp_path, '[body]\n', '[body]\nstand = { "*.*" = "3 rad" }\n', source=SCENARIO, name="scenario.toml")
    code, _, err = run(capsys, "simulate", "--scenario", path, "-q", "-o", tmp_path / "out")
    assert code == 2 and "body.stand.*.*" in err and "outside its limits" in err and "foot target" not in err, err
    assert not (tmp_path / "out").exists()
