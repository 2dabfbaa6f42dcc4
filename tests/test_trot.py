"""A1 trots on the generated MPC in MuJoCo from its original URDF (issue 26, item 7): a 3 s run of
configs/trot_a1.toml, its metrics computed here from the MuJoCo log (not by hexgen.locomotion.metrics), and
the scenario format's refusals. Nothing here times anything."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hexgen.description.dynamic_scenario import is_dynamic_scenario, load_dynamic_scenario
from hexgen.description.errors import DescriptionError
from hexgen.locomotion.run import run_dynamic
from hexgen.locomotion.schedule import ContactSchedule, gait_intervals
from hexgen.locomotion.gait import Gait

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


@pytest.fixture(scope="module")
def a1_trot(a1, tmp_path_factory):
    robot, _, lib = a1
    scenario = load_dynamic_scenario(CONFIGS / "trot_a1.toml").with_overrides(duration=3.0)
    record: list = []
    result = run_dynamic(robot, scenario, tmp_path_factory.mktemp("trot"), controller_lib=lib, record=record)
    result.record = record
    return robot, scenario, result


def test_a1_trots_at_the_commanded_speed(a1_trot):
    robot, sc, result = a1_trot
    log = result.log
    assert result.outcome == "completed", result.message
    t, period = log["t"], 1.0 / sc.control_rate
    assert t[-1] + period == pytest.approx(3.0)
    # forward speed in the yawed frame over the last two whole strides, against the command there
    yaw = log["rpy"][:, 2]
    forward = np.cos(yaw) * log["com_v"][:, 0] + np.sin(yaw) * log["com_v"][:, 1]
    command = np.cos(yaw) * log["v_cmd"][:, 0] + np.sin(yaw) * log["v_cmd"][:, 1]
    last = t >= 3.0 - 2 * sc.period
    assert command[last].min() == pytest.approx(1.0)
    assert abs(forward[last].mean() - 1.0) <= 0.10, forward[last].mean()
    # no fall: the CoM above 60 % of its stand height; level within 15 deg
    stand = log["com"][0, 2]
    assert log["com"][:, 2].min() >= 0.6 * stand
    tilt = np.degrees(np.arccos(np.cos(log["rpy"][:, 0]) * np.cos(log["rpy"][:, 1])))
    assert tilt.max() <= 15.0
    # the MPC: HX_OK in every plan (>= 99.9 %), re-planned every 10 ms
    plans = log["mpc_status"][log["mpc_status"] >= 0]
    assert len(plans) == round(3.0 / sc.replan) and np.mean(plans == 0) >= 0.999
    # torques within the URDF's efforts
    limits = np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])
    assert np.all(np.abs(log["tau"]) <= limits * (1 + 1e-12))


def test_the_recorded_plans_are_the_optimum_of_the_uncondensed_problem(a1_trot):
    """20 of the trot's 300 plans (standing, in place, accelerating), torque rows included, against clarabel on the
    problem with the states as unknowns (tests/test_mpc.py's rows): the recorded QPs of the issue's item 7."""
    from hexgen.emit.centroidal import centroidal_model
    from hexgen.simulate.setup import stand_pose
    from test_mpc import _uncondensed_forces
    robot, sc, result = a1_trot
    srb = centroidal_model(robot, stand_pose(robot, sc.stand, sc.source))
    plans = result.record
    assert len(plans) == 300 and all(p["status"] == 0 for p in plans) and plans[0]["torque"][0] is not None
    worst = 0.0
    for p in plans[::15]:
        want = _uncondensed_forces(srb, p["x0"], p["x_ref"], p["stance"], p["feet"], sc.mpc_step, np.array(sc.weights),
                                   sc.force_weight, sc.mu_plan, sc.f_min, sc.f_max, sc.pyramid_sides, torque=p["torque"])
        worst = max(worst, float(np.abs(p["f"] - want).max() / np.abs(want).max()))
    assert worst <= 1e-5, worst


def test_the_feet_carry_the_weight_and_do_not_slip(a1_trot):
    """Physics of the log: over whole strides the ground's mean vertical force is the robot's weight plus its
    mean vertical acceleration (here ~0); a loaded foot's contact point slides less than 1 cm while it is down."""
    robot, sc, result = a1_trot
    log = result.log
    t, period = log["t"], 1.0 / sc.control_rate
    mass = result.info["mass"]
    strides = (t >= 1.0) & (t < 1.0 + 6 * sc.period)
    fz = log["f_meas"][strides, :, 2].sum(axis=1)
    vz = log["com_v"][:, 2]
    accel = (vz[strides][-1] - vz[strides][0]) / (strides.sum() * period)
    assert fz.mean() == pytest.approx(mass * (9.81 + accel), rel=0.03)
    slid = 0.0
    for j in range(robot.num_legs):
        run = 0.0
        for k in range(len(t)):
            loaded = log["f_meas"][k, j, 2] > 1e-6
            run = run + np.linalg.norm(log["slide"][k, j, :2]) * period if loaded else 0.0
            slid = max(slid, run)
    assert slid <= 0.01, slid
    # the planned stance feet are the loaded ones (away from touch-down and lift-off instants)
    planned = log["stance"] > 0.5
    loaded = log["f_meas"][:, :, 2] > 1.0
    assert np.mean(planned == loaded) >= 0.9


def test_the_contact_schedule_starts_stops_and_lets_a_swing_finish():
    gait = Gait("trot", 0.3, 0.5, (0.0, 0.5, 0.5, 0.0))
    sc = ContactSchedule(gait, ((0.5, 1.62), (2.0, math.inf)))
    assert sc.stance(0.2).all() and sc.stance(1.9).all()
    assert list(sc.stance(0.5 + 0.01)) == [True, False, False, True]
    # at 1.62 s (gait time 1.12 s, phase 0.733) the pair (0, 3) is 0.07 s into its swing of 0.15 s: it lands
    # 0.08 s later, at 1.70 s, then stands
    assert list(sc.stance(1.65)) == [False, True, True, False]
    assert sc.stance(1.71).all()
    assert sc.swing_progress(1.65)[0] == pytest.approx((1.12 / 0.3 % 1 + 0.03 / 0.3 - 0.5) / 0.5)
    assert list(sc.stance(2.01)) == [True, False, False, True]            # the gait's clock restarts
    steps = sc.plan(1.6, 5, 0.03)
    assert not steps[0, 0] and steps[0, 1] and steps[-1].all()      # leg 0 lands within the horizon


def test_gait_intervals_follow_the_commands():
    from hexgen.description.dynamic_scenario import Command
    cmds = (Command(0, 0, 0, 0, 0, False), Command(3, 1, 0, 0, 1, False), Command(5, 0, 0, 0, 0, True),
            Command(7, 0.5, 0, 0, 0, False))
    assert gait_intervals(0.5, cmds) == ((0.5, 5.0), (7.0, math.inf))


@pytest.mark.parametrize("change, field", [
    ("[gait]\nkind = \"gallop\"", "gait.kind"),
    ("[[command]]\nat = \"0 s\"\nvx = \"1 m\"", "command[0].vx"),
    ("[[command]]\nat = \"2 s\"\n[[command]]\nat = \"1 s\"", "command[1].at"),
    ("[mpc]\nreplan = \"15.5 ms\"", "mpc.replan"),
    ("[mpc]\nweights = [1, 2]", "mpc.weights"),
    ("[mpc]\nf_min = \"300 N\"", "mpc.f_max"),
    ("[swing]\nkp = \"-5 N/m\"", "swing.kp"),
    ("[mpc]\nhorizon = 12", "mpc.horizon"),
    ("[[push]]\nat = \"1 s\"\ndv = { unit = \"m/s\", xyz = [0, 1] }", "push[0].dv.xyz"),
])
def test_bad_dynamic_scenarios_are_refused_naming_file_field_and_fix(tmp_path, change, field):
    base = {"format": "format = 1", "[gait]": "[gait]\nkind = \"trot\"", "[[command]]": "[[command]]\nat = \"0 s\"",
            "[simulation]": "[simulation]\nduration = \"2 s\""}
    head = change.split("\n", 1)[0]
    parts = [v for k, v in base.items() if k != head] + [change]
    path = tmp_path / "bad.toml"
    path.write_text("\n\n".join(parts) + "\n")
    assert is_dynamic_scenario(path) or head == "[gait]"
    with pytest.raises(DescriptionError) as e:
        load_dynamic_scenario(path)
    message = str(e.value)
    assert f"field '{field}'" in message and "fix:" in message and str(path) in message and "Traceback" not in message


def test_a_gait_the_robot_cannot_walk_is_refused_before_anything_is_built(tmp_path):
    """The hexapod paces? No: its dynamic gait is the tripod trot; said in one line, nothing built or written."""
    from hexgen.description import load_robot
    robot = load_robot(CONFIGS / "hexapod_paper.toml")
    scenario = load_dynamic_scenario(CONFIGS / "trot_paper.toml").with_overrides(gait="pace")
    with pytest.raises(DescriptionError) as e:
        run_dynamic(robot, scenario, tmp_path / "out")
    assert "field 'gait.kind'" in str(e.value) and "tripods" in str(e.value)
    assert not (tmp_path / "out").exists()


def test_the_cli_refuses_a_bad_dynamic_run_and_keeps_the_users_files(tmp_path):
    """`hexgen simulate` with a trot scenario it cannot run: exit 2, one line naming the file and field, the
    user's file in the output folder kept and nothing else left there."""
    import subprocess
    import sys
    from conftest import hexgen_cli_env
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    scenario = tmp_path / "pace_hexapod.toml"
    scenario.write_text((CONFIGS / "trot_paper.toml").read_text().replace('kind = "trot"', 'kind = "pace"'))
    for extra, field in (([], "gait.kind"), (["--plant", "model"], "gait.kind")):
        proc = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", str(CONFIGS / "hexapod_paper.toml"),
                               "--scenario", str(scenario if not extra else CONFIGS / "trot_paper.toml"), "-o", str(out),
                               *extra], capture_output=True, text=True, env=hexgen_cli_env())
        assert proc.returncode == 2, proc.stderr
        assert field in proc.stderr and "Traceback" not in proc.stderr and "internal error" not in proc.stderr
        assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
