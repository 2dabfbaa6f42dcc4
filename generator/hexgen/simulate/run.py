"""The closed loop: plan -> generated control step (ctypes) -> plant, at the scenario's control rate.

Every period: read the plant, build the hx_control_step inputs (planned foot targets in the body frame,
gravity and the platform's planned acceleration in the measured body frame, measured angular velocity,
gait masks and s(t)), call the C step, apply its torques for one period. Faults stop the run cleanly
(reason and time in the summary) and what was logged so far is written as usual.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..control.joint_space import joint_state
from ..control.stability import convex_hull, loaded_legs, margin
from ..description import DescriptionError
from .plant_urdf import lumping_note, make_mujoco_plant
from .plants import ModelPlant
from .rolling import RollingFeet
from .setup import (PlanError, build_library, check_reachable, check_stability, make_plan, mismatched, stand_pose,
                    static_gait_refusal)
from .terrain import Terrain

FATAL = {1: "null pointer", 3: "non-finite input", 6: "non-finite output", 9: "bad parameter"}
INFEASIBLE_LIMIT = 0.1   # s of consecutive infeasible force distributions before the run is stopped


@dataclass
class SimulationResult:
    outcome: str                  # "completed", "fallen", "diverged", "controller error", "unbalanced", "interrupted"
    message: str
    stopped_at: float
    log: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    frames: list = field(default_factory=list)   # rendered RGB frames (MuJoCo plant with animate_fps > 0)


class _Progress:
    def __init__(self, total: float, quiet: bool):
        self.total, self.quiet, self.next, self.t0 = total, quiet, 0.0, time.perf_counter()

    def __call__(self, t: float):
        if self.quiet or t < self.next:
            return
        self.next += self.total / 20
        done = min(t / self.total, 1.0)
        bar = "#" * int(30 * done)
        print(f"\r[sim] |{bar:<30}| {100 * done:5.1f}%  t = {t:5.2f} s  ({time.perf_counter() - self.t0:5.1f} s wall)",
              end="", file=sys.stderr, flush=True)

    def close(self):
        if not self.quiet:
            print(file=sys.stderr)


def simulate(robot, scenario, plant: str, folder: Path, say=lambda m: None, quiet: bool = False,
             controller_lib=None, animate_fps: float = 0.0) -> SimulationResult:
    folder = Path(folder)
    if plant == "model" and scenario.yaw != 0:
        raise DescriptionError(scenario.source, "path.yaw", "the model plant imposes a body that does not turn",
                               'simulate the turn with --plant mujoco, or set path.yaw = "0 deg"')
    refusal = static_gait_refusal(robot, scenario)
    if refusal:
        raise PlanError(refusal)
    stand_pose(robot, scenario.stand, scenario.source)   # a bad posture is said before minutes of building
    lib = controller_lib or build_library(robot, folder / "controller", say)
    terrain = Terrain(scenario.terrain, scenario.terrain_amplitude, scenario.terrain_wavelength, scenario.seed,
                      centre=tuple(0.5 * (np.array(scenario.start) + np.array(scenario.end))),
                      direction=tuple(np.array(scenario.end) - np.array(scenario.start)))
    plan = make_plan(robot, scenario, lib, terrain)
    say("checking that every planned foot position is reachable")
    check_reachable(robot, plan, lib)
    say("checking the planned CoG and ZMP against the support polygons")
    stability = check_stability(plan, scenario.stability_margin)   # rows (t, CoG margin, ZMP margin)
    grid = stability[1, 0] - stability[0, 0] if len(stability) > 1 else 1.0   # its time step: rows looked up by t
    L, n = robot.num_legs, robot.leg_dof
    N = L * n
    g = float(robot.gravity)
    g_world = np.array([0.0, 0.0, -g])
    period = 1.0 / scenario.control_rate
    ref0 = plan.at(0.0)
    x0 = ref0.in_body()[0]
    q0 = np.concatenate([lib.leg_ik(j, x0[3 * j:3 * j + 3]) for j in range(L)])
    if plant == "model":
        say(f"model plant: masses x{1 + scenario.mass_mismatch:g}, lengths x{1 + scenario.length_mismatch:g}")
        plant_lib = lib if scenario.mass_mismatch == 0 and scenario.length_mismatch == 0 else \
            build_library(mismatched(robot, scenario.mass_mismatch, scenario.length_mismatch), folder / "plant", say)
        sim = ModelPlant(plant_lib, plan, g, scenario.timestep)
        rng = np.random.default_rng(scenario.seed)
        sim.reset(q0 + rng.uniform(-1, 1, N) * scenario.initial_joint_error, np.zeros(N))
    elif plant == "mujoco":
        sim = make_mujoco_plant(robot, terrain, scenario.timestep, scenario.foot_radius)
        note = lumping_note(robot)
        if note:
            say(note)
        sim.reset(q0, ref0.body_p)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "robot.xml").write_text(sim.xml)
    else:
        raise ValueError(f"unknown plant {plant!r}: use model or mujoco")

    frames, renderer, animation_note = [], None, "not requested"
    if animate_fps > 0:
        if plant != "mujoco":
            animation_note = "only the MuJoCo plant renders"
        else:
            renderer, animation_note = sim.renderer_or_note(animate_fps)
            if renderer is None:
                say(f"animation {animation_note}")
    frame_every = max(1, int(round(scenario.control_rate / animate_fps))) if renderer else 0

    kp_sw, kv_sw, kp_st, kv_st = scenario.kp_kv
    # legs of more than 3 joints: their null space (joint motion that leaves the foot in place) is pulled to
    # the stand posture, else nothing holds it and the joints drift
    wp = scenario.posture_natural_frequency
    posture = dict(q_posture=stand_pose(robot, scenario.stand, scenario.source), posture_kp=wp * wp,
                   posture_kv=2 * scenario.damping_ratio * wp) if n > 3 and wp > 0 else {}
    servo = plant == "mujoco"   # the model plant imposes the platform motion: legs are controlled on their own
    steps = int(round(scenario.duration / period))
    # MuJoCo's sphere feet roll: the servo holds their contact points (rolling.py); the model plant has no contact
    rolling = RollingFeet(robot, plan.stances, scenario.foot_radius) if plant == "mujoco" else None
    names = ("t", "q", "qd", "tau", "f_plan", "f_meas", "body_p", "body_p_d", "body_R", "feet", "feet_d",
             "cone_margin", "contact", "sliding_v", "stability_plan", "stability_meas", "status", "fdp_status", "step_ns", "wrench", "residual",
             # the hx_control_step inputs of every period, for replays (benchmarks, firmware vectors)
             "in_x_d", "in_xd_d", "in_xdd_d", "in_gravity", "in_omega", "in_accel", "in_kp", "in_kv", "in_fixed",
             "in_transfer", "in_f_prev", "in_f_min", "in_domega", "body_yaw_d")
    log = {k: [] for k in names}
    f_prev = np.zeros(3 * L)
    last_f = None
    phase_index = -1
    infeasible_run = 0
    outcome, message, t = "completed", f"{scenario.duration:g} s simulated", 0.0
    progress = _Progress(scenario.duration, quiet)
    wall0 = time.perf_counter()
    say(f"{plant} plant, {scenario.terrain} terrain, {steps} control steps at {scenario.control_rate:g} Hz")
    try:
        for k in range(steps + 1):
            t = k * period
            st = sim.state()
            ref = plan.at(t)
            if not (np.all(np.isfinite(st.q)) and np.all(np.isfinite(st.qd)) and np.all(np.isfinite(st.body_p))):
                why = getattr(sim, "failure", "")
                outcome, message = "diverged", f"the plant state became non-finite at t = {t:.3f} s" + (f" ({why})" if why else "")
                break
            if rolling is not None:
                dp, dv, da = rolling.offsets(t, st.q, st.body_R)
                ref = replace(ref, foot_p=ref.foot_p + dp, foot_v=ref.foot_v + dv, foot_a=ref.foot_a + da)
            tilt = math.acos(max(-1.0, min(1.0, st.body_R[2, 2])))
            if tilt > scenario.max_tilt or st.body_p[2] < ref.body_p[2] - 0.1:
                outcome, message = "fallen", (f"body tilted {math.degrees(tilt):.1f} deg, {ref.body_p[2] - st.body_p[2]:.3f} m "
                                              f"below plan at t = {t:.3f} s")
                break
            ph = ref.phase
            x_d, xd_d, xdd_d = ref.in_body()
            R = st.body_R
            g_body, a_body = R.T @ g_world, R.T @ ref.body_a   # in the measured body frame
            domega = R.T @ np.array([0.0, 0.0, ref.body_yaw[2]])   # the planned turn's angular acceleration
            kp = np.repeat([kp_st if j in ph.support else kp_sw for j in range(L)], 3)
            kv = np.repeat([kv_st if j in ph.support else kv_sw for j in range(L)], 3)
            # the tripod's arriving feet start unloaded: their least normal force grows as the leaving one's load
            # fades; in the other gaits the free feet are all loaded (a landing foot is fixed while it loads)
            f_min = scenario.f_min * (1.0 - ref.transfer) if ph.kind == "six" else scenario.f_min

            def control(fixed, f_prev):
                return lib.control_step(st.q, st.qd, x_d, xd_d, xdd_d, g_body, kp, kv, ph.contact_mask,
                                        scenario.mu_plan, omega=st.body_omega, domega=domega, accel=a_body, fixed=fixed,
                                        transfer=ref.transfer, f_prev=f_prev, sides=scenario.pyramid_sides,
                                        f_min=f_min, platform_servo=servo, **posture)
            if ph.index != phase_index:   # entering a phase: latch the forces its fixed feet follow
                phase_index = ph.index
                if ph.kind == "load":     # the landing foot's share of a free solve, reached by (1 - s) f
                    f_prev = control(0, None).f.copy()
                elif last_f is not None:  # the leaving feet's current forces, scaled down by s
                    f_prev = last_f.copy()
            if last_f is None and ph.fixed_mask and ph.kind != "load":   # t = 0: a full solve gives the forces to scale
                f_prev = control(0, None).f.copy()
            t0 = time.perf_counter_ns()
            out = control(ph.fixed_mask, f_prev)
            step_ns = time.perf_counter_ns() - t0
            last_f = out.f
            measured_hull = convex_hull(st.feet[list(loaded_legs(ph)), :2])
            for key, value in (("t", t), ("q", st.q), ("qd", st.qd), ("tau", out.tau),
                               ("f_plan", (np.kron(np.eye(L), R) @ out.f).reshape(L, 3)),
                               ("f_meas", np.full((L, 3), np.nan) if st.contact_f is None else st.contact_f),
                               ("body_p", st.body_p), ("body_p_d", ref.body_p), ("body_R", R), ("feet", st.feet),
                               ("feet_d", ref.foot_p), ("cone_margin", out.cone_margin), ("contact", ph.contact_mask),
                               ("sliding_v", np.full((L, 3), np.nan) if st.sliding_v is None else st.sliding_v),
                               ("stability_plan", stability[min(int(round(t / grid)), len(stability) - 1), 1:]),
                               ("stability_meas", margin(st.body_p, measured_hull)),
                               ("status", out.status), ("fdp_status", out.fdp_status), ("step_ns", step_ns),
                               ("wrench", out.wrench), ("residual", out.residual),
                               ("in_x_d", x_d), ("in_xd_d", xd_d), ("in_xdd_d", xdd_d), ("in_gravity", g_body),
                               ("in_omega", st.body_omega), ("in_accel", a_body), ("in_kp", kp), ("in_kv", kv),
                               ("in_fixed", ph.fixed_mask), ("in_transfer", ref.transfer), ("in_f_prev", f_prev.copy()),
                               ("in_f_min", f_min), ("in_domega", domega), ("body_yaw_d", ref.body_yaw[0])):
                log[key].append(value)
            if out.status in FATAL:
                outcome, message = "controller error", (f"hx_control_step returned {out.status} "
                                                         f"({lib.status_string(out.status)}) at t = {t:.3f} s")
                break
            infeasible_run = infeasible_run + 1 if out.fdp_status != 0 else 0
            if infeasible_run * period > INFEASIBLE_LIMIT:
                outcome, message = "unbalanced", (f"the force distribution found no balancing forces for "
                                                  f"{INFEASIBLE_LIMIT:g} s (status {out.fdp_status}: "
                                                  f"{lib.status_string(out.fdp_status)}) at t = {t:.3f} s")
                break
            if renderer is not None and k % frame_every == 0:
                frames.append(sim.frame(renderer))
            if k < steps:
                sim.apply(out.tau, out.f, period)
            progress(t)
    except KeyboardInterrupt:
        outcome, message = "interrupted", f"interrupted at t = {t:.3f} s"
    finally:
        progress.close()
        if renderer is not None:
            sim.close_renderer(renderer)
    wall = time.perf_counter() - wall0
    # the paper's joint-space trajectory (Fig. 15) of the planned foot states, after the loop: only the plots use it
    desired = [joint_state(lib, *args, accelerations=False) for args in zip(log["in_x_d"], log["in_xd_d"], log["in_xdd_d"])]
    log["q_d"], log["qd_d"] = [js.q for js in desired], [js.qd for js in desired]
    arrays = {k: np.array(v) for k, v in log.items()}
    info = {"plant": plant, "terrain": scenario.terrain, "seed": scenario.seed, "control_rate": scenario.control_rate,
            "wall_seconds": wall, "simulated_seconds": float(arrays["t"][-1]) if len(arrays["t"]) else 0.0,
            "mu_true": float(robot.friction), "mu_plan": scenario.mu_plan,
            "tau_max": [float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints],
            "joint_names": [f"{leg.name}.{jt.name}" for leg in robot.legs for jt in leg.model.joints],
            "leg_names": [leg.name for leg in robot.legs], "leg_dof": n,
            "stances": plan.stances, "footholds": [[p.tolist() for p in fh] for fh in plan.footholds],
            "start": list(scenario.start), "end": list(scenario.end), "precision": lib.precision,
            "animation": animation_note, "animation_fps": animate_fps if frames else 0,
            "gait": scenario.gait, "stability_margin_required_m": scenario.stability_margin,
            "planned_stability_margin_m": {"cog": float(stability[:, 1].min()), "zmp": float(stability[:, 2].min())},
            "phases": [(ph.t0, ph.t1, ph.kind, list(ph.support)) for ph in plan.schedule.phases]}
    return SimulationResult(outcome, message, t, arrays, info, frames)
