"""The closed loop of a dynamic gait on MuJoCo: the generated controller (hexgen.locomotion.controller) against the
plant `hexgen simulate` uses (the original URDF for imported robots, hexgen's MJCF otherwise), torques clamped at
the limits, pushes as sudden changes of the body's velocity. Every control period is logged."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..description.errors import DescriptionError
from ..description.model import Robot
from ..emit.centroidal import centroidal_model
from ..simulate.plant_urdf import lumping_note, make_mujoco_plant
from ..simulate.setup import build_library, gait_groups, stand_pose
from ..simulate.terrain import Terrain
from .controller import MpcController, euler_zyx

FALLEN = 0.5          # the run stops when the CoM is below this share of its stand height above the ground


@dataclass
class DynamicRunResult:
    outcome: str                      # "completed", "fell" or "controller error"
    message: str
    log: dict                         # arrays, one row per control period (see run_dynamic)
    info: dict = field(default_factory=dict)
    frames: list = field(default_factory=list)


def run_dynamic(robot: Robot, scenario, folder: Path, say=lambda m: None, controller_lib=None,
                animate_fps: float = 0.0, record: list | None = None) -> DynamicRunResult:
    """Log rows (per control period): t; com, com_v (world), rpy, omega (world); v_cmd (world), yaw_rate_cmd;
    q, tau; stance (L), f_plan and f_meas (L, 3, world, ON the feet), slide (L, 3) the feet's sliding velocity;
    mpc_status (-1 between plans), mpc_iterations; saturated (mask); ground (the terrain under the CoM).
    record: a list that receives every plan's inputs (MpcController)."""
    folder = Path(folder)
    L, n = robot.num_legs, robot.leg_dof
    if L not in (4, 6) or (L == 6 and scenario.gait != "trot"):
        raise DescriptionError(scenario.source, "gait.kind", f"a {scenario.gait} on {robot.name}'s {L} legs is not "
                               "a gait hexgen's MPC walks (quadrupeds: trot, pace, bound; hexapods: trot, on the "
                               "tripods)", "pick a gait of that list, or a static gait (configs/crawl_*.toml)")
    q_stand = stand_pose(robot, scenario.stand, scenario.source)   # a bad posture is said before minutes of building
    lib = controller_lib or build_library(robot, folder / "controller", say)
    if not getattr(lib, "has_mpc", False):
        raise RuntimeError("the controller library has no hx_mpc_* functions: regenerate it")
    groups = gait_groups(robot, scenario.source) if L == 6 else None
    say("the single-rigid-body model at the stand posture (composite inertia, legs included)")
    srb_model = centroidal_model(robot, q_stand)
    srb = (srb_model.mass, srb_model.com, srb_model.inertia)
    feet_b = np.array([lib.leg_fk(j, q_stand[n * j:n * j + n]) for j in range(L)])
    height = -float(feet_b[:, 2].mean()) + scenario.foot_radius     # body origin above the ground
    # the field along +x as far as the fastest command could carry the robot, plus 1.5 m around
    reach = max([abs(c.vx) + abs(c.vy) for c in scenario.commands] + [0.0]) * scenario.duration
    terrain = Terrain(scenario.terrain, scenario.terrain_amplitude, scenario.terrain_wavelength, scenario.seed,
                      centre=(0.5 * reach, 0.0), direction=(1.0, 0.0), half_length=0.5 * reach + 1.5)
    g = float(robot.gravity)
    tau_max = np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])
    try:
        ctl = MpcController(lib, scenario, srb, feet_b, height, g, terrain, groups, record, tau_max)
    except ValueError as e:       # the feet do not tell front from back and left from right
        raise DescriptionError(scenario.source, "gait.kind", str(e), "stand the robot with two feet in front and "
                               "two on the left ([body] stand), or use a static gait") from None
    say(f"MuJoCo plant ({'original URDF' if robot.urdf is not None else 'hexgen MJCF'}), {scenario.terrain} terrain")
    plant = make_mujoco_plant(robot, terrain, scenario.timestep, scenario.foot_radius)
    plant.reset(q_stand, np.array([0.0, 0.0, height + terrain.height(0.0, 0.0)]))
    renderer, animation = None, "not requested"
    if animate_fps > 0:
        renderer, animation = plant.renderer_or_note(animate_fps)
        if renderer is None:
            say(f"animation {animation}")
    frames, next_frame = [], 0.0
    period = 1.0 / scenario.control_rate
    steps = int(round(scenario.duration / period))
    rows = {k: [] for k in ("t", "com", "com_v", "rpy", "omega", "v_cmd", "yaw_rate_cmd", "q", "tau", "stance", "f_plan",
                            "f_meas", "slide", "mpc_status", "mpc_iterations", "saturated", "ground")}
    pushes = sorted(scenario.pushes, key=lambda p: p.at)
    outcome, message = "completed", f"{scenario.duration:g} s of {scenario.gait}"
    say(f"{scenario.gait} for {scenario.duration:g} s: the MPC re-planned every {scenario.replan * 1000:g} ms over "
        f"{scenario.horizon} x {scenario.mpc_step * 1000:g} ms")
    wall = time.perf_counter()
    for k in range(steps):
        t = k * period
        while pushes and pushes[0].at <= t:
            plant.data.qvel[:3] += np.asarray(pushes.pop(0).dv)      # the free joint's linear velocity (world)
            plant.mj.mj_forward(plant.model, plant.data)
        s = plant.state()
        replanned = ctl.count % ctl.replan_every == 0
        try:
            tau, f_plan, on, legs = ctl.step(t, s)
        except RuntimeError as e:   # a generated function refused the state (a plant gone wild): the run ends here
            outcome, message = "controller error", f"at t = {t:.3f} s: {e}"
            break
        R = s.body_R
        com = s.body_p + R @ srb[1]
        w = R @ s.body_omega
        vx, vy, yaw_rate, _ = scenario.command_at(t)
        rpy = euler_zyx(R)
        c, sn = math.cos(rpy[2]), math.sin(rpy[2])
        ground = terrain.height(com[0], com[1])
        for key, value in (("t", t), ("com", com), ("com_v", s.body_v + np.cross(w, R @ srb[1])), ("rpy", rpy),
                           ("omega", w), ("v_cmd", (c * vx - sn * vy, sn * vx + c * vy, 0.0)), ("yaw_rate_cmd", yaw_rate),
                           ("q", s.q), ("tau", tau), ("stance", on), ("f_plan", f_plan), ("f_meas", s.contact_f),
                           ("slide", s.sliding_v), ("mpc_status", ctl.plan.status if replanned else -1),
                           ("mpc_iterations", ctl.plan.iterations if replanned else 0), ("saturated", legs.saturated_mask),
                           ("ground", ground)):
            rows[key].append(np.array(value, dtype=float) if key not in ("mpc_status", "mpc_iterations", "saturated")
                             else value)
        if renderer is not None and t >= next_frame:
            frames.append(plant.frame(renderer))
            next_frame += 1.0 / animate_fps
        plant.apply(np.clip(tau, -tau_max, tau_max), None, period)
        if com[2] - ground < FALLEN * ctl.com_height:
            outcome, message = "fell", f"the CoM came down to {com[2] - ground:.3f} m above the ground at t = {t:.2f} s"
            break
    plant.close_renderer(renderer)
    seconds = time.perf_counter() - wall
    log = {k: np.array(v) for k, v in rows.items()}
    info = {"robot": robot.name, "gait": ctl.gait.name, "duration": scenario.duration, "period": period,
            "stand_time": scenario.stand_time, "gait_period": scenario.period, "duty_factor": scenario.duty_factor,
            "com_height": ctl.com_height, "tau_max": tau_max.tolist(), "leg_names": [leg.name for leg in robot.legs],
            "plans": ctl.plans, "plan_failures": ctl.failures, "terrain": scenario.terrain, "wall_seconds": seconds,
            "real_time_factor": (len(log["t"]) * period) / seconds if seconds > 0 else 0.0,
            "mass": srb[0], "pushes": [{"at": p.at, "dv": list(p.dv)} for p in scenario.pushes],
            "plant_note": lumping_note(robot), "animation_fps": animate_fps, "animation": animation,
            "commands": [{"at": c.at, "vx": c.vx, "vy": c.vy, "yaw_rate": c.yaw_rate, "ramp": c.ramp, "stand": c.stand}
                         for c in scenario.commands]}
    return DynamicRunResult(outcome, message, log, info, frames)
