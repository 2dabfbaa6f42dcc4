"""Walking: gait schedule, plan, scenario validation, and closed-loop runs on both plants.

The plan's derivatives are checked by finite differences; the closed loop in MuJoCo (an outside
simulator: contact, friction, floating platform) is the end-to-end check of the generated controller.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest

from hexgen.control import GaitSchedule, cycloid, joint_state
from hexgen.description import DescriptionError
from hexgen.description.scenario import load_scenario
from hexgen.simulate import simulate
from hexgen.simulate.metrics import compute_metrics
from hexgen.simulate.output import write_run
from hexgen.simulate.setup import PlanError, check_reachable, make_plan
from hexgen.simulate.terrain import Terrain

from conftest import CONFIGS, ROOT, hexgen_cli_env, require_system

SCENARIO = CONFIGS / "crawl_paper.toml"


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(SCENARIO)


def short(sc, **changes):
    """One gait cycle in 4 s over a proportionally shorter path: the same walk, quicker to simulate."""
    base = dict(duration=4.0, cycles=1, end=(0.03, 0.09))
    base.update(changes)
    return replace(sc, **base)


def test_schedule_phases_tile_the_run():
    sch = GaitSchedule(((0, 1, 2), (3, 4, 5)), 15.0, 2, 0.25)
    assert sch.phases[0].t0 == 0 and abs(sch.phases[-1].t1 - 15.0) < 1e-12
    for a, b in zip(sch.phases, sch.phases[1:]):
        assert abs(a.t1 - b.t0) < 1e-12
    kinds = [p.kind for p in sch.phases]
    assert kinds == ["six", "swing"] * 4
    first_swing = sch.phases[1]
    assert first_swing.support == (0, 1, 2) and first_swing.swinging == (3, 4, 5)   # tripod A carries first
    assert sch.phases[0].leaving == (3, 4, 5) and sch.phases[0].fixed_mask == 0b111000
    six = sch.phases[2]
    s = [sch.transfer(t, six) for t in np.linspace(six.t0, six.t1, 50)]
    assert s[0] == 1.0 and abs(s[-1]) < 1e-12 and np.all(np.diff(s) <= 0)
    for leg in range(6):
        iv = sch.stance_intervals(leg)
        assert iv[0][0] == 0.0 and iv[-1][1] == 15.0
        assert all(a[1] < b[0] for a, b in zip(iv, iv[1:]))


def test_cycloid_ends_at_rest():
    phi, dphi, ddphi, lift, dlift, _ = cycloid(0.0)
    assert (phi, dphi, ddphi, lift, dlift) == (0.0, 0.0, 0.0, 0.0, 0.0)
    phi, dphi, ddphi, lift, dlift, _ = cycloid(1.0)
    assert abs(phi - 1) < 1e-15 and abs(dphi) < 1e-12 and abs(ddphi) < 1e-12 and abs(lift) < 1e-12
    assert abs(cycloid(0.5)[3] - 1.0) < 1e-15


@pytest.fixture(scope="module")
def plan(paper, scenario):
    robot, _, lib = paper
    terrain = Terrain("uneven", 0.015, 0.3, 0, centre=(0.05, 0.15))
    return make_plan(robot, scenario, lib, terrain), terrain


def test_plan_derivatives_by_finite_differences(plan):
    p, _ = plan
    h = 1e-5
    for t in np.linspace(0.01, 14.99, 97):
        r0, rm, rp = p.at(t), p.at(t - h), p.at(t + h)
        if rm.phase.index != rp.phase.index:
            continue
        np.testing.assert_allclose((rp.foot_p - rm.foot_p) / (2 * h), r0.foot_v, atol=1e-5)
        np.testing.assert_allclose((rp.foot_v - rm.foot_v) / (2 * h), r0.foot_a, atol=1e-3)
        np.testing.assert_allclose((rp.body_p - rm.body_p) / (2 * h), r0.body_v, atol=1e-6)
        np.testing.assert_allclose((rp.body_v - rm.body_v) / (2 * h), r0.body_a, atol=1e-4)


def test_plan_follows_the_line_and_the_terrain(plan, scenario):
    p, terrain = plan
    start, end = p.at(0.0), p.at(p.duration)
    assert np.allclose(start.body_v, 0) and np.allclose(start.body_a, 0)
    assert np.allclose(end.body_v, 0) and np.allclose(end.body_a, 0, atol=1e-12)
    np.testing.assert_allclose(end.body_p[:2], scenario.end, atol=1e-12)
    for t in np.linspace(0, 15, 31):
        x, y = p.at(t).body_p[:2]
        assert abs(y - 3 * x) < 1e-12
    for leg, holds in enumerate(p.footholds):
        for (t0, t1), f in zip(p.stances[leg], holds):
            assert abs(f[2] - terrain.height(f[0], f[1]) - p.foot_radius) < 1e-12
            for t in np.linspace(t0, t1, 7):   # a supporting foot does not move in the world
                np.testing.assert_allclose(p.at(t).foot_p[leg], f, atol=1e-12)


def test_swing_clears_the_ground(plan):
    p, terrain = plan
    for t in np.linspace(0, 15, 1501):
        r = p.at(t)
        for leg in r.phase.swinging:
            x, y, z = r.foot_p[leg]
            assert z >= terrain.height(x, y) + p.foot_radius - 0.016   # never more than a bump below the line


def test_joint_space_trajectory_matches_finite_differences_of_the_ik(paper, plan):
    """qd = J^-1 xd and qdd = J^-1 (xdd - Jdot qd) against central differences of IK(x(t)) in time."""
    _, _, lib = paper
    p, _ = plan
    h = 1e-4
    for t in np.linspace(0.3, 14.7, 41):
        if p.at(t - h).phase.index != p.at(t + h).phase.index:
            continue
        js = joint_state(lib, *p.at(t).in_body())
        assert js.ok, js.status
        qm, q0, qp = (joint_state(lib, *p.at(t + d).in_body()).q for d in (-h, 0.0, h))
        np.testing.assert_allclose((qp - qm) / (2 * h), js.qd, atol=1e-6)
        np.testing.assert_allclose((qp - 2 * q0 + qm) / (h * h), js.qdd, atol=2e-3)


def test_joint_space_statuses(paper):
    _, _, lib = paper
    q = np.tile(np.radians([0.0, -20.0, 110.0]), 6)
    x = np.concatenate([lib.leg_fk(j, q[3 * j:3 * j + 3]) for j in range(6)])
    far = x.copy()
    far[0:3] *= 5                                   # leg 0: out of reach
    straight = lib.leg_fk(1, np.radians([0.0, -30.0, 0.0]))
    far[3:6] = straight                             # leg 1: knee straight, J singular
    js = joint_state(lib, far, np.zeros(18), np.zeros(18))
    assert js.status[0] == "unreachable" and js.status[1] == "singular" and js.status[2] == "ok"
    assert np.all(np.isfinite(js.qd)) and np.all(js.qd[:6] == 0)
    lower, upper = np.full(18, -0.1), np.full(18, 0.1)
    assert joint_state(lib, x, np.zeros(18), np.zeros(18), (lower, upper)).status[0] == "joint limit"


def test_unreachable_plan_is_refused(paper, scenario):
    robot, _, lib = paper
    far = replace(scenario, end=(1.0, 3.0))
    p = make_plan(robot, far, lib, Terrain("flat"))
    with pytest.raises(PlanError, match=r"leg \d .*fix:"):
        check_reachable(robot, p, lib)


@pytest.mark.parametrize("text,field", [
    ('format = 1\n', "path"),
    ('[path]\nstart = { unit = "m", xy = [0, 0] }\n', "format"),
])
def test_scenario_missing_sections(tmp_path, text, field):
    f = tmp_path / "s.toml"
    f.write_text(text)
    with pytest.raises(DescriptionError) as e:
        load_scenario(f)
    assert e.value.field.startswith(field) and str(f) in str(e.value)


@pytest.mark.parametrize("old,new,field", [
    ('timestep = "0.5 ms"', 'timestep = "0.3 ms"', "simulation.timestep"),
    ('timestep = "0.5 ms"', 'timestep = "2 ms"', "simulation.timestep"),
    ('natural_frequency = "30 rad/s"', 'natural_frequency = "900 rad/s"', "control.natural_frequency"),
    ('kind = "uneven"', 'kind = "lava"', "terrain.kind"),
    ('duration = "15 s"', 'duration = "15 kg"', "gait.duration"),
    ('cycles = 2', 'cycles = 2.5', "gait.cycles"),
    ('pyramid_sides = 4', 'pyramid_sides = 4\nmu_typo = 1', "force_distribution.mu_typo"),
])
def test_scenario_bad_fields(tmp_path, old, new, field):
    text = SCENARIO.read_text()
    assert old in text
    f = tmp_path / "s.toml"
    f.write_text(text.replace(old, new, 1))
    with pytest.raises(DescriptionError) as e:
        load_scenario(f)
    assert e.value.field == field and e.value.fix


def test_mujoco_walk_meets_the_figures(paper, scenario, tmp_path):
    robot, _, lib = paper
    sc = short(scenario, terrain="uneven")
    result = simulate(robot, sc, "mujoco", tmp_path, controller_lib=lib, quiet=True)
    assert result.outcome == "completed", result.message
    m = compute_metrics(result.log, result.info)
    assert m["path_cross_track_m"]["rms"] < 0.01
    assert m["body_position_error_m"]["max"] < 0.01
    assert m["foot_slip_max_m"] < 0.002
    assert m["torque_within_limits"]
    assert m["vertical_force_error_rel_rms"] < 0.10
    assert m["friction_margin_min_N"] > 0
    summary = write_run(result, tmp_path, make_plots=True)
    for name in ("summary.json", "log.npz", "log.csv", "joint_errors.png", "joint_torques.png", "ground_reactions.png",
                 "path_top_view.png", "friction_margin.png"):
        assert (tmp_path / name).stat().st_size > 1000, name
    assert all(row["met"] for row in summary["targets"])
    assert json.loads((tmp_path / "summary.json").read_text())["outcome"] == "completed"


def test_model_plant_tracks_despite_mismatch(paper, scenario, tmp_path):
    """Paper-style run: 10 % heavier, 2 % longer plant, 2 deg initial errors; the joint error must shrink."""
    robot, _, lib = paper
    sc = short(scenario)
    result = simulate(robot, sc, "model", tmp_path, controller_lib=lib, quiet=True)
    assert result.outcome == "completed", result.message
    err = np.abs(result.log["q_d"] - result.log["q"])
    assert err[0].max() > np.radians(1.0)            # the initial error is there ...
    late = err[result.log["t"] > 1.0]
    assert late.max() < err[0].max()                  # ... and is corrected
    assert np.all(np.isfinite(result.log["tau"]))


def _weakened(robot, torque):
    """The robot with every joint's torque limit set to ``torque`` N*m (too weak to stand)."""
    models = {m.name: replace(m, joints=tuple(replace(jt, torque_max=Fraction(torque)) for jt in m.joints))
              for m in robot.leg_models}
    return replace(robot, leg_models=tuple(models.values()),
                   legs=tuple(replace(leg, model=models[leg.model.name]) for leg in robot.legs))


def test_a_robot_too_weak_to_stand_stops_cleanly_and_keeps_the_log(paper, scenario, tmp_path):
    robot, _, _ = paper
    weak = _weakened(robot, Fraction(1, 2))
    result = simulate(weak, short(scenario, terrain="flat"), "mujoco", tmp_path, quiet=True)   # builds its own controller
    assert result.outcome in ("fallen", "unbalanced"), result.message
    assert result.stopped_at < 1.0 and "t = " in result.message
    write_run(result, tmp_path, make_plots=False)
    saved = np.load(tmp_path / "log.npz")
    assert len(saved["t"]) == len(result.log["t"]) > 0
    assert np.all(np.isfinite(saved["tau"])) and np.all(np.abs(saved["tau"]) <= 0.5 + 1e-12)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["outcome"] == result.outcome and summary["message"] == result.message


def test_cli_simulate_animates_off_screen(tmp_path):
    require_system("libosmesa6")
    short_scenario = tmp_path / "short.toml"
    short_scenario.write_text(SCENARIO.read_text().replace('duration = "15 s"', 'duration = "2 s"')
                              .replace("cycles = 2", "cycles = 1").replace("xy = [0.1, 0.3]", "xy = [0.01, 0.03]"))
    env = dict(hexgen_cli_env(), MUJOCO_GL="osmesa")
    r = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", "--scenario", str(short_scenario), "--terrain",
                        "flat", "--no-plots", "--animate", "--fps", "5", "-q", "-o", str(tmp_path / "out")],
                       capture_output=True, text=True, env=env, cwd=ROOT)
    assert r.returncode == 0, r.stderr + r.stdout
    from PIL import Image
    gif = Image.open(tmp_path / "out" / "walk.gif")
    assert gif.n_frames == 11   # 2 s at 5 frames per second, both ends included
    frame = np.asarray(gif.convert("RGB"))
    assert frame.shape == (300, 400, 3) and frame.std() > 5   # not a blank image


def test_cli_simulate(tmp_path):
    short_scenario = tmp_path / "short.toml"
    short_scenario.write_text(SCENARIO.read_text().replace('duration = "15 s"', 'duration = "4 s"')
                              .replace("cycles = 2", "cycles = 1").replace("xy = [0.1, 0.3]", "xy = [0.03, 0.09]"))
    r = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", str(CONFIGS / "hexapod_paper.toml"),
                        "--scenario", str(short_scenario), "--plant", "mujoco", "--terrain", "flat", "--no-plots",
                        "-q", "-o", str(tmp_path / "out")], capture_output=True, text=True, env=hexgen_cli_env(), cwd=ROOT)
    assert r.returncode == 0, r.stderr + r.stdout
    assert "outcome: completed" in r.stdout and "[met ]" in r.stdout
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["info"]["terrain"] == "flat"


def test_cli_simulate_names_a_bad_scenario_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENARIO.read_text().replace('kind = "uneven"', 'kind = "lava"'))
    r = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", "--scenario", str(bad), "-q",
                        "-o", str(tmp_path / "out")], capture_output=True, text=True, env=hexgen_cli_env(), cwd=ROOT)
    assert r.returncode == 2
    assert "error in scenario" in r.stderr and "terrain.kind" in r.stderr and "fix:" in r.stderr
    assert not (tmp_path / "out" / "summary.json").exists()
