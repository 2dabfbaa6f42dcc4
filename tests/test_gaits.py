"""Gaits for any robot (issue 14): phase tables against the standard definitions, static stability
checked with geometry written here, bad scenarios, the control step for every support mask against
the NumPy control law, and short closed-loop walks in MuJoCo — imported robots in a model MuJoCo
compiles from their *original* URDF — with the targets computed here from what MuJoCo measured."""

from __future__ import annotations

import math
import subprocess
import sys
from itertools import combinations

import numpy as np
import pytest

from hexgen.check.control_reference import G, reference_step
from hexgen.check.reference import RobotReference
from hexgen.control.gait_table import GaitError, PhaseTableSchedule, custom_table, standard_table
from hexgen.control.stability import convex_hull, least_norm_offset, margin
from hexgen.description import DescriptionError
from hexgen.description.scenario import load_scenario
from hexgen.simulate import simulate
from hexgen.simulate.setup import PlanError, make_plan
from hexgen.simulate.terrain import Terrain

from conftest import CONFIGS, ROOT, hexgen_cli_env, require_system
from walking_helpers import scenario_of, tau_max_of, urdf_efforts, walk_figures

# standing feet (x forward, y left) of a generic hexapod and quadruped, robot order as in a description
HEXAPOD = [(0.2, 0.15), (0.0, 0.2), (-0.2, 0.15), (0.2, -0.15), (0.0, -0.2), (-0.2, -0.15)]   # L1 L2 L3 R1 R2 R3
QUADRUPED = [(0.2, -0.13), (0.2, 0.13), (-0.2, -0.13), (-0.2, 0.13)]                         # FR FL RR RL (A1's order)


def _lift_order(table):
    return sorted(range(len(table.lift)), key=lambda j: table.lift[j])


def test_wave_lifts_one_leg_at_a_time_rear_to_front_left_then_right():
    t = standard_table("wave", HEXAPOD, 0.5)
    assert _lift_order(t) == [2, 1, 0, 5, 4, 3]                     # L3 L2 L1 R3 R2 R1 (McGhee 1968)
    assert sorted(t.lift) == pytest.approx([k / 6 for k in range(6)])
    assert all(s == pytest.approx((1 - 0.5) / 6) for s in t.swing)  # duty factor 1 - (1 - f) / 6


def test_crawl_is_the_quadruped_creeping_sequence():
    t = standard_table("crawl", QUADRUPED, 0.6)
    names = ["FR", "FL", "RR", "RL"]
    assert [names[j] for j in _lift_order(t)] == ["RL", "FL", "RR", "FR"]   # LH, LF, RH, RF (McGhee & Frank 1968)
    assert sorted(t.lift) == pytest.approx([0, 0.25, 0.5, 0.75])


def test_ripple_waves_each_side_half_a_cycle_apart():
    t = standard_table("ripple", HEXAPOD, 0.5)
    lift = dict(zip(["L1", "L2", "L3", "R1", "R2", "R3"], t.lift))
    assert [lift["L3"], lift["L2"], lift["L1"]] == pytest.approx([0, 1 / 3, 2 / 3])   # each side rear to front
    for a, b in (("L3", "R3"), ("L2", "R2"), ("L1", "R1")):
        assert (lift[b] - lift[a]) % 1 == pytest.approx(0.5)                          # contralateral: half a cycle


@pytest.mark.parametrize("kind,feet", [("wave", HEXAPOD), ("ripple", HEXAPOD), ("crawl", QUADRUPED)])
def test_schedule_keeps_three_loaded_feet_and_swings_each_leg_once_a_cycle(kind, feet):
    L = len(feet)
    sch = PhaseTableSchedule(standard_table(kind, feet, 0.5), 20.0, 2, [f"leg{j}" for j in range(L)])
    assert sch.phases[0].t0 == 0 and sch.phases[-1].t1 == pytest.approx(20.0)
    for a, b in zip(sch.phases, sch.phases[1:]):
        assert a.t1 == pytest.approx(b.t0)
    for ph in sch.phases:
        fixed = set(ph.leaving) if ph.kind in ("load", "unload") else set()
        assert len(set(ph.support) - fixed) >= 3, ph
        assert not (fixed and ph.swinging and fixed & set(ph.swinging))
    for j in range(L):
        lifts = [ph for ph, nxt in zip(sch.phases, sch.phases[1:]) if j in ph.support and j in nxt.swinging]
        assert len(lifts) == 2                                           # one swing per cycle
        assert all(ph.kind == "unload" and j in ph.leaving for ph in lifts)   # it unloads right before it lifts
        lands = [nxt for ph, nxt in zip(sch.phases, sch.phases[1:]) if j in ph.swinging and j in nxt.support]
        assert all(ph.kind == "load" and j in ph.leaving for ph in lands)


def test_transfer_weights_are_smooth_and_reach_zero():
    sch = PhaseTableSchedule(standard_table("crawl", QUADRUPED, 0.6), 18.0, 2, ["a", "b", "c", "d"])
    unload = next(p for p in sch.phases if p.kind == "unload")
    load = next(p for p in sch.phases if p.kind == "load")
    ts = np.linspace(unload.t0, unload.t1, 40)
    s = [sch.transfer(t, unload) for t in ts]
    assert s[0] == pytest.approx(1) and s[-1] == pytest.approx(0, abs=1e-12) and np.all(np.diff(s) <= 0)
    w = [sch.transfer(t, load) for t in np.linspace(load.t0, load.t1, 40)]
    assert w[0] == pytest.approx(0, abs=1e-12) and w[-1] == pytest.approx(1) and np.all(np.diff(w) >= 0)


def test_custom_tables_are_checked():
    names = ["FR", "FL", "RR", "RL"]
    with pytest.raises(GaitError, match="gait.phases.XX"):
        custom_table({"FR": 0, "FL": 0.25, "RR": 0.5, "XX": 0.75}, names, 0.75, 0.5)
    with pytest.raises(GaitError, match="gait.phases.RL: missing"):
        custom_table({"FR": 0, "FL": 0.25, "RR": 0.5}, names, 0.75, 0.5)
    trot = custom_table({"FR": 0, "RL": 0, "FL": 0.5, "RR": 0.5}, names, 0.6, 0.5)   # two feet down: not static
    with pytest.raises(GaitError, match="gait.duty_factor"):
        PhaseTableSchedule(trot, 10.0, 2, names)
    ok = custom_table({"FR": 0.75, "FL": 0.25, "RR": 0.5, "RL": 0.0}, names, 0.8, 0.5)
    assert len(PhaseTableSchedule(ok, 20.0, 2, names).phases) > 8


def test_margin_and_least_norm_offset_against_plain_geometry():
    square = convex_hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])
    assert len(square) == 4
    assert margin((0.5, 0.5), square) == pytest.approx(0.5)
    assert margin((0.9, 0.3), square) == pytest.approx(0.1)
    assert margin((1.5, 0.5), square) == pytest.approx(-0.5)
    rng = np.random.default_rng(3)
    grid = np.stack(np.meshgrid(np.linspace(-1, 1, 801), np.linspace(-1, 1, 801)), -1).reshape(-1, 2)
    for _ in range(5):
        A = rng.normal(size=(4, 2))
        b = rng.uniform(-0.3, 0.3, 4)
        d = least_norm_offset(A, b)
        ok = grid[np.all(grid @ A.T >= b[None] - 1e-12, axis=1)]
        if len(ok) == 0:
            continue
        best = ok[np.argmin(np.linalg.norm(ok, axis=1))]
        assert d is not None and np.all(A @ d >= b - 1e-9)
        assert np.linalg.norm(d) <= np.linalg.norm(best) + 1e-9



def _triangle_margin(p, corners):
    """Signed distance of p inside a convex polygon, written from the half-planes (no hull code shared)."""
    c = np.mean(corners, axis=0)
    order = sorted(corners, key=lambda q: math.atan2(q[1] - c[1], q[0] - c[0]))
    out = np.inf
    for a, b in zip(order, order[1:] + order[:1]):
        e = np.subtract(b, a)
        n = np.array([-e[1], e[0]]) / np.linalg.norm(e)
        out = min(out, float(n @ (np.asarray(p) - a)))
    return out


def test_crawl_plan_keeps_the_cog_inside_the_loaded_feet(a1):
    robot, _, lib = a1
    sc = scenario_of("crawl_a1.toml")
    plan = make_plan(robot, sc, lib, Terrain("flat"))
    worst = np.inf
    for t in np.arange(0.0, sc.duration, 0.05):
        ph = plan.schedule.phase_at(t)
        fixed = set(ph.leaving) if ph.kind in ("load", "unload") else set()
        feet = [plan._holding(j, t)[:2] for j in ph.support if j not in fixed]
        worst = min(worst, _triangle_margin(plan.body(t)[0][:2], feet))
    # the platform CoG; the legs (18 % of A1's mass) move the whole robot's, which the plan also keeps inside
    assert worst > 0.02
    c_min = min(plan.stability(float(t))[0] for t in np.arange(0.0, sc.duration, 0.05))
    assert c_min >= sc.stability_margin - 1e-6


def test_bad_gaits_are_refused_before_anything_runs(a1):
    robot, _, lib = a1
    flat = Terrain("flat")
    with pytest.raises(DescriptionError, match="gait.kind"):
        make_plan(robot, scenario_of("crawl_a1.toml", gait="tripod"), lib, flat)
    with pytest.raises(DescriptionError, match="gait.kind.*ripple"):
        make_plan(robot, scenario_of("crawl_a1.toml", gait="ripple"), lib, flat)
    with pytest.raises(DescriptionError, match="gait.phases.L1"):
        make_plan(robot, scenario_of("crawl_a1.toml", gait="custom", duty_factor=0.8,
                                   phases=(("L1", 0.0), ("FL", 0.25), ("RR", 0.5), ("RL", 0.75))), lib, flat)
    with pytest.raises(DescriptionError, match="body.stand.nothing"):
        make_plan(robot, scenario_of("crawl_a1.toml", stand=(("nothing.*", 0.1),)), lib, flat)
    with pytest.raises(PlanError, match="stability_margin"):
        make_plan(robot, scenario_of("crawl_a1.toml", stability_margin=0.2), lib, flat)


def test_scenario_file_gait_fields(tmp_path):
    text = (CONFIGS / "crawl_a1.toml").read_text()
    for old, new, field in (('kind = "crawl"', 'kind = "gallop"', "gait.kind"),
                            ('kind = "crawl"', 'kind = "crawl"\nduty_factor = 0.8', "gait.duty_factor"),
                            ('kind = "crawl"', 'kind = "custom"', "gait.phases"),
                            ('stability_margin = "3 cm"', 'stability_margin = "3 kg"', "gait.stability_margin")):
        p = tmp_path / "s.toml"
        p.write_text(text.replace(old, new, 1))
        with pytest.raises(DescriptionError, match=field.replace(".", r"\.")):
            load_scenario(p)


@pytest.mark.parametrize("which", ["quadruped", "a1"])
def test_control_step_for_every_mask_of_three_or_more_feet(which, request):
    robot, _, lib = request.getfixturevalue(which)
    L, n = robot.num_legs, robot.leg_dof
    rng = np.random.default_rng(11)
    stand = np.array([float(jt.stand.radians) for leg in robot.legs for jt in leg.model.joints])
    if which == "a1":   # a standing posture, feet under the hips
        stand = np.tile([0.0, 0.8, -1.6], L)
    masks = [c for k in range(3, L + 1) for c in combinations(range(L), k)]
    compared = 0
    for contact in masks:
        for trial in range(3):
            q = stand + rng.uniform(-0.1, 0.1, L * n)
            qd = rng.uniform(-0.1, 0.1, L * n)
            x = np.concatenate([lib.leg_fk(j, q[n * j:n * j + n]) for j in range(L)])
            x_d, xd_d, xdd_d = x + rng.uniform(-0.003, 0.003, 3 * L), rng.uniform(-0.03, 0.03, 3 * L), rng.uniform(-0.1, 0.1, 3 * L)
            # every other trial with the null-space posture term (it acts only on legs of more than 3 joints)
            posture = dict(q_posture=stand + rng.uniform(-0.2, 0.2, L * n), posture_kp=100.0, posture_kv=20.0) if trial % 2 else {}
            out = lib.control_step(q, qd, x_d, xd_d, xdd_d, G, 400.0, 40.0, contact, 0.6, **posture)
            want = reference_step(robot, q, qd, x_d, xd_d, xdd_d, 400.0, 40.0, list(contact), 0.6, np.zeros(3),
                                  np.zeros(3), np.zeros(3), True, **posture)
            if want is None:
                assert out.status == 8
                continue
            compared += 1
            assert out.status in (0, 13), lib.status_string(out.status)
            for key, tol in (("x", 1e-12), ("qdd", 1e-7), ("wrench", 1e-8), ("f", 1e-6)):
                np.testing.assert_allclose(getattr(out, key), want[key], atol=tol, err_msg=f"{contact} {key}")
            np.testing.assert_allclose(out.tau, np.clip(want["tau"], -tau_max_of(robot), tau_max_of(robot)), atol=1e-6)
    assert compared >= len(masks)


def test_posture_term_moves_only_the_null_space(quadruped):
    """The 4-joint legs' posture term changes qdd but not the foot accelerations J qdd, pulls the joints
    towards the posture, and a negative gain or a non-finite posture is refused."""
    robot, _, lib = quadruped
    L, n = robot.num_legs, robot.leg_dof
    rng = np.random.default_rng(5)
    stand = np.array([float(jt.stand.radians) for leg in robot.legs for jt in leg.model.joints])
    q, qd = stand + rng.uniform(-0.1, 0.1, L * n), np.zeros(L * n)
    x = np.concatenate([lib.leg_fk(j, q[n * j:n * j + n]) for j in range(L)])
    args = (q, qd, x, np.zeros(3 * L), np.zeros(3 * L), G, 400.0, 40.0, range(L), 0.6)
    plain = lib.control_step(*args)
    pulled = lib.control_step(*args, q_posture=stand, posture_kp=100.0, posture_kv=20.0)
    assert plain.status in (0, 13) and pulled.status in (0, 13)
    ref = RobotReference(robot)
    for j, leg in enumerate(ref.legs):
        s = slice(n * j, n * j + n)
        J = leg.jacobian(q[s])
        dq = pulled.qdd[s] - plain.qdd[s]
        assert np.abs(J @ dq).max() < 1e-9
        assert np.linalg.norm(dq) > 1e-3 and dq @ (stand[s] - q[s]) > 0
    bad = dict(q_posture=stand, posture_kp=-1.0, posture_kv=0.0)
    assert lib.control_step(*args, **bad).status == 9
    assert lib.control_step(*args, q_posture=np.full(L * n, np.nan)).status == 3


def test_two_feet_give_a_status_or_a_balanced_answer(a1):
    robot, _, lib = a1
    L = robot.num_legs
    q = np.tile([0.0, 0.8, -1.6], L)
    x = np.concatenate([lib.leg_fk(j, q[3 * j:3 * j + 3]) for j in range(L)])
    for contact in combinations(range(L), 2):
        out = lib.control_step(q, np.zeros(3 * L), x, np.zeros(3 * L), np.zeros(3 * L), G, 400.0, 40.0, contact, 0.6)
        f = out.f.reshape(L, 3)
        balanced = np.abs(f.sum(0) + out.wrench[:3]).max() < 1e-6 and \
            np.abs(np.cross(out.x.reshape(L, 3), f).sum(0) + out.wrench[3:]).max() < 1e-6
        assert out.status != 0 or balanced, (contact, out.status)
        assert np.all(np.isfinite(out.tau))




@pytest.mark.parametrize("which,config,terrain", [("a1", "crawl_a1.toml", "flat"), ("a1", "crawl_a1.toml", "uneven"),
                                                  ("solo12", "crawl_solo12.toml", "flat")])
def test_imported_quadruped_crawls_in_mujoco_from_its_urdf(which, config, terrain, request, tmp_path):
    robot, _, lib = request.getfixturevalue(which)
    sc = scenario_of(config, duration=18.0, cycles=4, end=(0.25, 0.0), terrain=terrain)   # a quarter of the 1 m crawl
    result = simulate(robot, sc, "mujoco", tmp_path, quiet=True, controller_lib=lib)
    assert result.outcome == "completed", result.message
    xml = (tmp_path / "robot.xml").read_text()
    assert robot.urdf.base_link in xml and "hexgen_foot_" in xml        # MuJoCo's own compile of the URDF
    fig = walk_figures(result, robot, sc)
    assert fig["cross_track"] <= 0.01
    assert fig["slip"] <= 0.002
    assert fig["force"] <= 0.10
    assert np.all(fig["peak"] <= urdf_efforts(robot) * (1 + 1e-9))
    assert fig["tilt"] < 2.0
    x_end = result.log["body_p"][-1, 0]
    assert x_end > 0.2                                                   # it went somewhere: 25 cm planned
    assert min(result.info["planned_stability_margin_m"].values()) >= sc.stability_margin - 1e-6


def test_project_quadruped_with_4_joint_legs_crawls_in_mujoco(quadruped, tmp_path):
    """The 4-joint legs walk with the null-space posture term holding their free joint (targets as the issue's)."""
    robot, _, lib = quadruped
    sc = scenario_of("crawl_quadruped.toml", duration=16.0, cycles=4, end=(0.2, 0.0))
    result = simulate(robot, sc, "mujoco", tmp_path, quiet=True, controller_lib=lib)
    assert result.outcome == "completed", result.message
    fig = walk_figures(result, robot, sc)
    assert fig["cross_track"] <= 0.01 and fig["slip"] <= 0.002 and fig["force"] <= 0.10 and fig["tilt"] < 2.0
    assert np.all(fig["peak"] <= tau_max_of(robot) * (1 + 1e-9))
    lower = np.array([float(jt.lower.radians) for leg in robot.legs for jt in leg.model.joints])
    upper = np.array([float(jt.upper.radians) for leg in robot.legs for jt in leg.model.joints])
    assert np.all(result.log["q"] >= lower - 1e-3) and np.all(result.log["q"] <= upper + 1e-3)
    assert result.log["body_p"][-1, 0] > 0.15


@pytest.mark.parametrize("config", ["wave_paper.toml", "ripple_paper.toml"])
def test_hexapod_walks_with_wave_and_ripple(config, paper, tmp_path):
    robot, _, lib = paper
    sc = scenario_of(config, duration=10.0, cycles=1, end=(0.05, 0.15))
    result = simulate(robot, sc, "mujoco", tmp_path, quiet=True, controller_lib=lib)
    assert result.outcome == "completed", result.message
    fig = walk_figures(result, robot, sc)
    assert fig["cross_track"] <= 0.01 and fig["slip"] <= 0.002 and fig["force"] <= 0.10
    assert np.all(fig["peak"] <= tau_max_of(robot) * (1 + 1e-9))
    swings = {ph.swinging for ph in make_plan(robot, sc, lib, Terrain("flat")).schedule.phases if ph.swinging}
    assert max(len(s) for s in swings) == (1 if config.startswith("wave") else 2)


def test_animate_renders_an_imported_quadruped(a1, tmp_path):
    """--animate on A1 from its URDF: frames of the walking robot (MuJoCo's off-screen renderer, which reads
    MUJOCO_GL when it is imported: hence a fresh process)."""
    require_system("libosmesa6")
    robot, _, _ = a1
    short = tmp_path / "short.toml"
    short.write_text((CONFIGS / "crawl_a1.toml").read_text().replace('duration = "36 s"', 'duration = "4.5 s"')
                     .replace("cycles = 8", "cycles = 1").replace("xy = [1.0, 0]", "xy = [0.03, 0]"))
    r = subprocess.run([sys.executable, "-m", "hexgen.cli", "simulate", robot.source, "--scenario", str(short),
                        "--no-plots", "--animate", "--fps", "2", "-q", "-o", str(tmp_path / "out")],
                       capture_output=True, text=True, env=dict(hexgen_cli_env(), MUJOCO_GL="osmesa"), cwd=ROOT)
    assert r.returncode == 0, r.stderr + r.stdout
    from PIL import Image
    gif = Image.open(tmp_path / "out" / "walk.gif")
    assert gif.n_frames == 10   # 4.5 s at 2 frames per second, t = 0 included
    first = np.asarray(gif.convert("RGB"))
    gif.seek(gif.n_frames - 1)
    last = np.asarray(gif.convert("RGB"))
    assert first.shape == (300, 400, 3) and first.std() > 5 and np.abs(last.astype(int) - first).mean() > 0.5
