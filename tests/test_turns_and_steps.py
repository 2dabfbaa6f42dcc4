"""Turning paths, sphere feet that roll, and footholds clear of step edges (issue 14's planner points).

Every expected value comes from geometry written here (finite differences, the tile boxes of the MJCF,
a sphere rolled by a known angle, the min-jerk yaw profile) or from the MuJoCo log, never from the
planner's own numbers.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from hexgen.description import DescriptionError
from hexgen.simulate import simulate
from hexgen.simulate.rolling import RollingFeet
from hexgen.simulate.setup import FOOTHOLD_CLEARANCE, make_plan
from hexgen.simulate.terrain import Terrain

from walking_helpers import scenario_of, urdf_efforts, walk_figures


def _yaw_of(R):
    return np.arctan2(R[..., 1, 0], R[..., 0, 0])


def test_turning_plan_targets_are_the_derivatives_of_the_body_frame_positions(a1):
    """x_d, xd_d, xdd_d in the turning body frame: xd_d and xdd_d must be the time derivatives of x_d (and xd_d),
    checked by central differences; at the end the feet stand turned by the yaw about the body."""
    robot, _, lib = a1
    sc = scenario_of("crawl_a1.toml", yaw=math.radians(40), end=(0.5, 0.2), duration=24.0, cycles=5)
    plan = make_plan(robot, sc, lib, Terrain("flat"))
    h = 1e-5
    boundaries = np.array([b for leg in plan.stances for stance in leg for b in stance])
    checked = 0
    for t in np.linspace(0.3, sc.duration - 0.3, 97):
        if np.abs(boundaries - t).min() < 10 * h:   # lift-off / touchdown: the acceleration jumps there
            continue
        checked += 1
        x0, v0, a0 = plan.at(t).in_body()
        xp, vp, _ = plan.at(t + h).in_body()
        xm, vm, _ = plan.at(t - h).in_body()
        np.testing.assert_allclose(v0, (xp - xm) / (2 * h), atol=2e-6)
        np.testing.assert_allclose(a0, (vp - vm) / (2 * h), atol=5e-5)
    assert checked > 80
    start, end = plan.at(0.0), plan.at(sc.duration)
    c, s = math.cos(sc.yaw), math.sin(sc.yaw)
    body_start = (start.foot_p - start.body_p)[:, :2]
    body_end = (end.foot_p - end.body_p)[:, :2] @ np.array([[c, -s], [s, c]])   # world -> turned body frame
    np.testing.assert_allclose(body_end, body_start, atol=0.03)   # the feet keep their place about the body


def test_a_rolled_sphere_foot_moves_its_centre_by_radius_times_angle(a1):
    """A foot link turned by theta about world y rolls its sphere's centre by r theta along +x (no slip:
    the contact point stays), whatever the joint angles; in the air the offset fades to 0 at touchdown."""
    robot, _, _ = a1
    L = robot.num_legs
    rng = np.random.default_rng(2)
    q = rng.uniform(-1.0, 1.0, 3 * L)
    r, theta = 0.02, 0.3
    rolling = RollingFeet(robot, [[(0.0, 0.2), (0.4, 1.0)]] * L, r)
    for k in range(201):
        a = theta * k / 200
        Ry = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
        p, v, _ = rolling.offsets(k * 1e-3, q, Ry)
    np.testing.assert_allclose(p, np.tile([r * theta, 0, 0], (L, 1)), atol=1e-7)
    mid, _, _ = rolling.offsets(0.3, q, Ry)               # halfway through the swing
    np.testing.assert_allclose(mid, p * 0.5, atol=1e-9)   # the cycloid's horizontal progress is 1/2 there
    down, dv, _ = rolling.offsets(0.4 - 1e-9, q, Ry)
    assert np.abs(down).max() < 1e-9 and np.abs(dv).max() < 1e-6


def _tile_edges(terrain: Terrain):
    """x and y of every tile edge, read from the box geoms that MuJoCo is given."""
    xs, ys = set(), set()
    for x, y, hx, hy in re.findall(r'name="tile_\d+_\d+" type="box" pos="(\S+) (\S+) \S+" size="(\S+) (\S+) \S+"',
                                   terrain.mjcf_ground()):
        xs.update((round(float(x) - float(hx), 9), round(float(x) + float(hx), 9)))
        ys.update((round(float(y) - float(hy), 9), round(float(y) + float(hy), 9)))
    return np.array(sorted(xs)), np.array(sorted(ys))


def test_footholds_keep_clear_of_step_edges(a1):
    robot, _, lib = a1
    sc = scenario_of("crawl_a1.toml", terrain="steps", terrain_amplitude=0.015)
    terrain = Terrain("steps", 0.015, sc.terrain_wavelength, 0, centre=(0.5, 0.0))
    xs, ys = _tile_edges(terrain)
    assert len(xs) > 5
    clearance = sc.foot_radius + FOOTHOLD_CLEARANCE
    plan = make_plan(robot, sc, lib, terrain)
    holds = np.array([p[:2] for leg in plan.footholds for p in leg])
    assert np.abs(holds[:, :1] - xs[None]).min() >= clearance - 1e-9
    assert np.abs(holds[:, 1:] - ys[None]).min() >= clearance - 1e-9
    one = Terrain("step", 0.03, centre=(0.5, 0.0), direction=(1.0, 0.0))   # one step across the path at x = 0.5
    plan = make_plan(robot, sc, lib, one)
    holds = np.array([p for leg in plan.footholds for p in leg])
    assert np.abs(holds[:, 0] - 0.5).min() >= clearance - 1e-9
    np.testing.assert_allclose(holds[:, 2], np.where(holds[:, 0] > 0.5, 0.03, 0.0) + sc.foot_radius)


def test_the_model_plant_refuses_a_turn(paper, tmp_path):
    robot, _, lib = paper
    sc = scenario_of("wave_paper.toml", yaw=0.3)
    with pytest.raises(DescriptionError, match=r"path\.yaw"):
        simulate(robot, sc, "model", tmp_path, quiet=True, controller_lib=lib)
    assert not any(tmp_path.iterdir())


def _assert_targets(result, robot, sc):
    assert result.outcome == "completed", result.message
    fig = walk_figures(result, robot, sc)
    assert fig["cross_track"] <= 0.01 and fig["slip"] <= 0.002 and fig["force"] <= 0.10 and fig["tilt"] < 2.0
    assert np.all(fig["peak"] <= urdf_efforts(robot) * (1 + 1e-9))


def test_a1_turns_while_it_crawls_in_mujoco(a1, tmp_path):
    robot, _, lib = a1
    yaw = math.radians(30)
    sc = scenario_of("turn_a1.toml", duration=18.0, cycles=4, end=(0.2, 0.05), yaw=yaw)
    result = simulate(robot, sc, "mujoco", tmp_path, quiet=True, controller_lib=lib)
    _assert_targets(result, robot, sc)
    t, R = result.log["t"], result.log["body_R"]
    u = np.clip(t / sc.duration, 0, 1)
    planned = yaw * u ** 3 * (10 - 15 * u + 6 * u * u)          # min-jerk from 0 to the yaw
    assert np.degrees(np.abs(_yaw_of(R) - planned)).max() < 2.0
    assert abs(math.degrees(_yaw_of(R[-1]) - yaw)) < 1.0


@pytest.mark.parametrize("which,config", [("a1", "step_a1.toml"), ("solo12", "step_solo12.toml")])
def test_imported_quadrupeds_climb_a_3_cm_step_in_mujoco(which, config, request, tmp_path):
    robot, _, lib = request.getfixturevalue(which)
    # the step across the path halfway, at x = 0.3 m: every foot starts below it and ends on it
    sc = scenario_of(config, duration=24.0, cycles=5, end=(0.6, 0.0))
    assert (sc.terrain, sc.terrain_amplitude) == ("step", pytest.approx(0.03))
    result = simulate(robot, sc, "mujoco", tmp_path, quiet=True, controller_lib=lib)
    _assert_targets(result, robot, sc)
    feet_z = result.log["feet"][-1, :, 2]
    np.testing.assert_allclose(feet_z, 0.03 + sc.foot_radius, atol=0.003)   # all four feet up on the step
    assert result.log["body_p"][-1, 2] - result.log["body_p"][0, 2] > 0.02
