"""A convex-MPC trot of A1 in MuJoCo from its original URDF, in Python: the prototype the generated
hx_mpc_* C will replace (issue 26). Not a product path and not `hexgen simulate`: it measures whether the
model layer (hexgen.mpc) plans forces a real plant can walk on.

    .venv/bin/python benchmarks/mpc_trot_prototype.py [--speed 0.5] [--seconds 6] [--gait trot]

Loop at 1 kHz on the MuJoCo plant hexgen's simulate uses (hexgen.simulate.plant_urdf): every 30 ms the
horizon QP (10 x 30 ms, hexgen.mpc.horizon, solved by DAQP through Python) gives the stance feet's forces;
stance legs apply the generated leg inverse dynamics under the planned foot force (tau = -J^T f plus the leg's
own gravity and motion, body frame), swing legs a Cartesian PD on the
swing trajectory to the Raibert foothold. Prints the run's figures, measured from the plant's state: mean
and RMS speed error after the start-up second, lowest CoM height, largest tilt.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))

from hexgen.cli import main as hexgen_main  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.emit.centroidal import centroidal_model, stand_angles  # noqa: E402
from hexgen.mpc.gait import quadruped_gait, raibert_foothold, swing_point  # noqa: E402
from hexgen.mpc.horizon import Command, horizon_qp, reference_trajectory  # noqa: E402
from hexgen.simulate.plant_urdf import make_mujoco_plant  # noqa: E402
from hexgen.simulate.terrain import Terrain  # noqa: E402
from hexgen.toolchain.model import build_model  # noqa: E402

BUILD = ROOT / "build" / "mpc_trot"
N, DT_MPC, RATE = 10, 0.03, 1000
REPLAN = 10          # control periods between two MPC solves (every 30 ms: unstable in roll, see docs/mpc.md)
WEIGHTS = np.array([5, 5, 5, 2, 2, 50, 0.5, 0.5, 0.5, 10, 10, 1, 0])
FORCE_WEIGHT = 1e-5
KP, KD, LIFT = 500.0, 12.0, 0.07
VERBOSE = False
INERTIA = "composite"


def euler_zyx(R):
    return np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(max(-1.0, min(1.0, R[2, 0]))), math.atan2(R[1, 0], R[0, 0])])


def solve_qp(qp):
    import daqp
    x, _, flag, _ = daqp.solve(np.ascontiguousarray(qp.H), np.ascontiguousarray(qp.g), np.ascontiguousarray(qp.C),
                               np.full(len(qp.d), 1e30), np.ascontiguousarray(qp.d), np.zeros(len(qp.d), dtype=np.int32))
    return np.asarray(x) if flag == 1 else None


def run(speed: float, seconds: float, gait_name: str, yaw_rate: float = 0.0):
    urdf = Path(importlib.metadata.distribution("example-robot-data").locate_file(
        "cmeel.prefix/share/example-robot-data/robots/a1_description/urdf/a1.urdf"))
    BUILD.mkdir(parents=True, exist_ok=True)
    assert hexgen_main(["import", str(urdf), "-o", str(BUILD / "a1.toml"), "-q"]) == 0
    robot = load_robot(BUILD / "a1.toml")
    _, lib = build_model(robot, BUILD / "lib")
    L, n = robot.num_legs, robot.leg_dof
    q_stand = stand_angles(robot)
    q_stand[1::3], q_stand[2::3] = 0.8, -1.6      # configs/crawl_a1.toml's stand: each foot under its hip
    srb = centroidal_model(robot, q_stand)
    if INERTIA == "platform":
        from dataclasses import replace
        srb = replace(srb, inertia=np.array([[float(x) for x in r] for r in robot.body.inertia]))
    feet_b = np.array([lib.leg_fk(j, q_stand[n * j:n * j + n]) for j in range(L)])
    height = -feet_b[:, 2].mean() + 0.02                      # body CoG above the ground (foot spheres of 2 cm)
    com_height = height + srb.com[2]
    trot = quadruped_gait(gait_name, feet_b, 0.3)
    stand = quadruped_gait("stand", feet_b, 0.3)
    plant = make_mujoco_plant(robot, Terrain("flat"), 0.0005, 0.02)
    plant.reset(q_stand, np.array([0.0, 0.0, height]))
    hips = feet_b.copy()
    hips[:, 2] = 0.0
    period = 1.0 / RATE
    f_world = np.zeros((L, 3))
    liftoff = {j: None for j in range(L)}
    foothold = np.zeros((L, 3))
    log = {"t": [], "v": [], "com_z": [], "tilt": [], "vcmd": [], "yaw_rate": [], "fails": 0, "qps": 0}
    steps = int(seconds * RATE)
    t_start = 0.5                                             # stand, then the gait
    for k in range(steps):
        t = k * period
        s = plant.state()
        R = s.body_R
        rpy = euler_zyx(R)
        com = s.body_p + R @ srb.com
        w = R @ s.body_omega
        v = s.body_v + np.cross(w, R @ srb.com)
        vcmd = 0.0 if t < t_start + 0.3 else speed * min(1.0, (t - t_start - 0.3) / 1.0)
        gait = stand if t < t_start else trot
        tg = max(0.0, t - t_start)
        on = gait.stance(tg)
        if k % REPLAN == 0:
            x0 = np.concatenate([rpy, com, w, v, [-9.81]])
            cmd = Command(vcmd, 0.0, yaw_rate if t >= t_start + 0.3 else 0.0, com_height)
            ref = reference_trajectory(np.concatenate([[0, 0, rpy[2]], com, np.zeros(7)]), cmd, N, DT_MPC)
            sched = gait.schedule(tg, N, DT_MPC) if t >= t_start else np.ones((N, L), bool)
            feet = np.zeros((N, L, 3))
            for kk in range(N):
                for j in range(L):
                    if sched[kk, j]:
                        ground = s.feet[j] - [0, 0, 0.02] if (on[j] and (sched[:kk + 1, j].all())) else foothold[j]
                        if not on[j] and not sched[:kk, j].any():
                            hip_w = com + R @ (hips[j] - srb.com)
                            ground = raibert_foothold(hip_w, v, R @ [vcmd, 0, 0], trot.stance_time(), com_height)
                        feet[kk, j] = ground - ref[kk, 3:6]
            qp = horizon_qp(srb, x0, ref, sched, feet, DT_MPC, WEIGHTS, FORCE_WEIGHT, 0.6, 5.0, 250.0)
            U = solve_qp(qp)
            log["qps"] += 1
            if U is None:
                log["fails"] += 1
            else:
                f_world = qp.forces(U, L)[0]
                if VERBOSE and t < 0.3:
                    if "pred" in log:
                        print(f"  t {t:.3f} predicted rpy {np.round(np.degrees(log['pred'][:3]), 2)} w {np.round(log['pred'][6:9], 2)} "
                              f"actual rpy {np.round(np.degrees(x0[:3]), 2)} w {np.round(x0[6:9], 2)}")
                    log["pred"] = qp.predict(x0, U)[0]
        tau = np.zeros(L * n)
        for j in range(L):
            sl = slice(n * j, n * j + n)
            J = lib.leg_jacobian(j, s.q[sl])
            g_b = R.T @ [0.0, 0.0, -9.81]
            if on[j]:
                liftoff[j] = None     # the leg's own weight and motion, and the foot force (generated inverse dynamics)
                tau[sl] = lib.leg_inverse_dynamics(j, s.q[sl], s.qd[sl], np.zeros(n), g_b, R.T @ f_world[j])
            else:
                ph = gait.phase(tg)[j]
                sw = (ph - gait.duty) / (1 - gait.duty)
                if liftoff[j] is None:
                    liftoff[j] = s.feet[j] - [0, 0, 0.02]
                hip_w = com + R @ (hips[j] - srb.com)
                foothold[j] = raibert_foothold(hip_w, v, R @ [vcmd, 0, 0], trot.stance_time(), com_height)
                p_w, dp_ds = swing_point(liftoff[j], foothold[j], sw, LIFT)
                p_des_b = R.T @ (p_w + [0, 0, 0.02] - s.body_p)
                v_des_b = R.T @ (dp_ds / trot.swing_time() - v)
                p_b = lib.leg_fk(j, s.q[sl])
                v_b = J @ s.qd[sl]
                tau[sl] = J.T @ (KP * (p_des_b - p_b) + KD * (v_des_b - v_b)) + \
                    lib.leg_inverse_dynamics(j, s.q[sl], s.qd[sl], np.zeros(n), g_b, np.zeros(3))
        plant.apply(tau, None, period)
        if k % 10 == 0:
            log["t"].append(t)
            log["v"].append(R.T @ v)
            log["vcmd"].append(vcmd)
            log["com_z"].append(com[2])
            log["tilt"].append(math.degrees(math.acos(max(-1.0, min(1.0, R[2, 2])))))
            log["yaw_rate"].append(w[2])
        if VERBOSE and k % 100 == 0:
            print(f"t {t:.2f} com {np.round(com, 3)} rpy {np.round(np.degrees(rpy), 1)} v {np.round(v, 2)} w {np.round(w, 2)} f_z {np.round(f_world[:, 2], 1)} on {on.astype(int)}")
        if com[2] < 0.5 * com_height:
            print(f"fell at t = {t:.2f} s")
            break
    return robot, log, com_height


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=0.5)
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--gait", default="trot")
    ap.add_argument("--yaw-rate", type=float, default=0.0, help="rad/s, from 0.3 s after the gait starts")
    ap.add_argument("-v", action="store_true", help="print the state every 0.1 s")
    ap.add_argument("--inertia", choices=("composite", "platform"), default="composite",
                    help="the MPC's inertia: the composite rigid body (legs included) or the platform's alone")
    ap.add_argument("--replan", type=int, default=10, help="control periods (1 ms) between two MPC solves")
    args = ap.parse_args(argv)
    global VERBOSE, INERTIA, REPLAN
    VERBOSE, INERTIA, REPLAN = args.v, args.inertia, args.replan
    _, log, h = run(args.speed, args.seconds, args.gait, args.yaw_rate)
    t, v, vc = np.array(log["t"]), np.array(log["v"]), np.array(log["vcmd"])
    late = t > 1.8 + 0.5
    err = v[late, 0] - vc[late]
    print(f"{args.gait} at {args.speed} m/s for {t[-1] + 0.01:.2f} s: mean forward speed {v[late, 0].mean():.3f} m/s "
          f"(RMS error {math.sqrt(np.mean(err ** 2)):.3f} m/s, {100 * math.sqrt(np.mean(err ** 2)) / max(args.speed, 1e-9):.1f} % of the command), "
          f"sideways {np.abs(v[late, 1]).mean():.3f} m/s, lowest CoM {min(log['com_z']):.3f} m of {h:.3f}, "
          f"largest tilt {max(log['tilt']):.1f} deg, mean yaw rate {np.mean(np.array(log['yaw_rate'])[late]):.3f} rad/s, "
          f"QPs {log['qps']} ({log['fails']} failed)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
