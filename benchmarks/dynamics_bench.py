"""Dynamics benchmark: the generated C against Pinocchio (C++) and MuJoCo (C), plus the NumPy reference.

    make bench    (or: .venv/bin/python benchmarks/dynamics_bench.py [--states N] [--repeats R])

Needs the benchmark extras (`pip install -e '.[bench]'`: Pinocchio's `pin` wheel with its C++
headers). Leg functions on leg 0 of the default robot (fixed body); the full-robot inverse dynamics on a
free-floating platform at identity orientation and zero linear velocity, foot forces zero. Pinocchio
reads the project's URDF export (armature set to the motor inertias, free-flyer root for the robot);
MuJoCo its MJCF export (contacts off). All C/C++ contenders run in one process, compiled with -O3
-march=native -ffp-contract=fast (g++ contracts a*b+c into fused multiply-adds by default; GCC does not in
ISO C mode, so hexgen's C gets the flag explicitly: like for like. The default c_runtime build keeps
-std=c99's contraction off, which is what makes the firmware builds bit-for-bit equal to the host's);
each result is checked against the NumPy reference before it is timed.
Writes records with "suite": "dynamics" into benchmarks/results.json.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from hexgen.toolchain import build_host  # noqa: E402
from hexgen.check.reference import LegReference, RobotReference  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
from hexgen.export import robot_to_mjcf, robot_to_urdf  # noqa: E402
import pinocchio_casadi  # noqa: E402
import pinocchio_cg  # noqa: E402
from pinocchio_cxx import compile_flags, link_flags  # noqa: E402
from results_file import merge  # noqa: E402

BUILD_ROOT = ROOT / "build" / "bench_dynamics"   # the default robot's folder; other robots get a subfolder


def states(robot, n_leg: int, n_robot: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    leg = robot.legs[0]
    ref = LegReference(leg)
    g = np.array([0.0, 0.0, -9.81])
    lo = np.array([j.lower.radians for j in leg.model.joints])
    hi = np.array([j.upper.radians for j in leg.model.joints])
    legs = []
    for _ in range(n_leg):
        q = rng.uniform(lo, hi)
        qd, qdd, tau = rng.normal(0, 2, q.size), rng.normal(0, 5, q.size), rng.normal(0, 1, q.size)
        f = rng.normal(0, 20, 3)       # a supporting foot's ground reaction (body frame, N)
        legs.append(np.concatenate([q, qd, qdd, tau, ref.fk(q), ref.jacobian(q).reshape(-1), ref.mass_matrix(q).reshape(-1),
                                    ref.bias(q, qd, g), ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3)),
                                    ref.forward_dynamics(q, qd, tau, g, np.zeros(3)), f,
                                    ref.inverse_dynamics(q, qd, qdd, g, f)]))
    rr = RobotReference(robot)
    robots = []
    L, n = robot.num_legs, robot.leg_dof
    for _ in range(n_robot):
        q = np.concatenate([rng.uniform(lo, hi) for _ in range(L)])
        qd, qdd = rng.normal(0, 2, L * n), rng.normal(0, 5, L * n)
        w, dw, a = rng.normal(0, 1, 3), rng.normal(0, 3, 3), rng.normal(0, 3, 3)
        tau, wrench = rr.inverse_dynamics(q, qd, qdd, np.zeros(3 * L), g, w, dw, a)
        fused = []                     # what hx_robot_model returns: per leg p, J, Jdot qd, M, H
        for j, lr in enumerate(rr.legs):
            qj, qdj = q[j * n:(j + 1) * n], qd[j * n:(j + 1) * n]
            fused += [lr.fk(qj), lr.jacobian(qj).reshape(-1), lr.contact_acceleration(qj, qdj, np.zeros(n)),
                      lr.mass_matrix(qj).reshape(-1), lr.bias(qj, qdj, g)]
        robots.append(np.concatenate([q, qd, qdd, w, dw, a, tau, wrench, *fused]))
    return legs, robots, ref


def pinocchio_models(robot, one_leg, build: Path):
    import pinocchio as pin
    build.mkdir(parents=True, exist_ok=True)
    (build / "leg.urdf").write_text(robot_to_urdf(one_leg))
    (build / "robot.urdf").write_text(robot_to_urdf(robot))
    leg = pin.buildModelFromUrdf(str(build / "leg.urdf"))
    rob = pin.buildModelFromUrdf(str(build / "robot.urdf"), pin.JointModelFreeFlyer())
    leg.armature[:] = [float(j.motor_inertia) for j in one_leg.legs[0].model.joints]
    rob.armature[6:] = [float(j.motor_inertia) for lg in robot.legs for j in lg.model.joints]
    leg.gravity.linear[:] = (0.0, 0.0, -9.81)
    rob.gravity.linear[:] = (0.0, 0.0, -9.81)
    leg.saveToText(str(build / "pin_leg.txt"))
    rob.saveToText(str(build / "pin_robot.txt"))
    # Pinocchio orders the URDF's branches by its own rule: map our joint k to its velocity index
    perm = [rob.joints[rob.getJointId(f"{lg.name}_{j.name}")].idx_v - 6 for lg in robot.legs for j in lg.model.joints]
    return np.array(perm, dtype=np.int32)


def numpy_timings(ref, legs, repeats):
    """The NumPy reference itself, for scale (Python per-call overhead included)."""
    n = ref.n
    g, z = np.array([0.0, 0.0, -9.81]), np.zeros(3)
    fns = {"leg_fk": lambda s: ref.fk(s[:n]), "leg_jacobian": lambda s: ref.jacobian(s[:n]),
           "leg_mass_matrix": lambda s: ref.mass_matrix(s[:n]), "leg_bias": lambda s: ref.bias(s[:n], s[n:2 * n], g),
           "leg_inverse_dynamics": lambda s: ref.inverse_dynamics(s[:n], s[n:2 * n], s[2 * n:3 * n], g, z),
           "leg_forward_dynamics": lambda s: ref.forward_dynamics(s[:n], s[n:2 * n], s[3 * n:4 * n], g, z)}
    out = []
    for name, fn in fns.items():
        times = []
        for _ in range(repeats):
            for s in legs[:200]:
                t0 = time.perf_counter_ns()
                fn(s)
                times.append(time.perf_counter_ns() - t0)
        times.sort()
        out.append({"contender": "numpy_reference", "function": name, "median_ns": statistics.median(times),
                    "p99_ns": times[int(0.99 * (len(times) - 1))], "max_abs_err": 0.0, "samples": 200, "repeats": repeats})
    return out


def operation_counts(build: Path, model: str, pcg_objects) -> dict:
    """(contender, function) -> compiled op counts for hexgen's kernels, Pinocchio-CG's (plain and with
    sincos) and Pinocchio<casadi::SX>'s functions (objects: CG, CG with sincos, CasADi)."""
    return (pinocchio_cg.contender_op_counts(build / "lib" / "libhexgen.a", model, pcg_objects[0])
            | pinocchio_casadi.contender_op_counts(pcg_objects[2]))


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--config", type=Path, default=ROOT / "configs" / "hexapod_paper.toml",
                    help="robot description (default: the paper's hexapod; others are recorded as suite dynamics_<robot>)")
    ap.add_argument("--save-run", type=Path, help="also write this run's records there (for dynamics_ranges.py)")
    args = ap.parse_args()
    try:
        import mujoco
        import pinocchio  # noqa: F401
    except ImportError as e:
        print(f"dynamics benchmark needs the bench extras (pip install -e '.[bench]'): {e}", file=sys.stderr)
        return 2
    robot = load_robot(args.config)
    default = args.config.resolve() == (ROOT / "configs" / "hexapod_paper.toml").resolve()
    BUILD = BUILD_ROOT if default else BUILD_ROOT / robot.name
    suite = "dynamics" if default else f"dynamics_{robot.name}"
    one_leg = dataclasses.replace(robot, legs=(robot.legs[0],))
    BUILD.mkdir(parents=True, exist_ok=True)
    print("generating and building the C ...", file=sys.stderr)
    gen = write_tree(generate(robot).files, BUILD / "gen")
    build_host(gen, BUILD / "lib", opt="-O3 -march=native -ffp-contract=fast")
    perm = pinocchio_models(robot, one_leg, BUILD)
    (BUILD / "leg.xml").write_text(robot_to_mjcf(one_leg, fixed_base=True, contacts=False))
    (BUILD / "robot.xml").write_text(robot_to_mjcf(robot, fixed_base=False, contacts=False))
    print("computing reference states ...", file=sys.stderr)
    legs, robots, ref = states(robot, args.states, max(200, args.states // 4))
    with open(BUILD / "states.bin", "wb") as fh:
        np.array([len(legs), len(robots)], dtype=np.int32).tofile(fh)
        np.array(legs, dtype=np.float64).tofile(fh)
        np.array(robots, dtype=np.float64).tofile(fh)
        perm.tofile(fh)
    mj = Path(mujoco.__file__).parent
    mjlib = next(mj.glob("libmujoco.so*"))
    exe = BUILD / "dynamics_bench"
    print("Pinocchio + CppADCodeGen: generating its C (the generator compiles once, ~2.5 min) ...", file=sys.stderr)
    pcg = pinocchio_cg.generate(BUILD, BUILD / "pin_leg.txt", BUILD / "pin_robot.txt", generator_dir=BUILD_ROOT)
    pcg_sc = pinocchio_cg.with_hexgen_sincos(pcg, robot.leg_dof, 7, robot.num_legs * robot.leg_dof)
    print("Pinocchio<casadi::SX>: generating CasADi's C (the generator compiles once, ~2 min) ...", file=sys.stderr)
    pcas, _ = pinocchio_casadi.generate(BUILD, BUILD / "pin_leg.txt", BUILD / "pin_robot.txt", generator_dir=BUILD_ROOT)
    pcg_objects = pinocchio_cg.compile_objects(BUILD, [pcg, pcg_sc, pcas], [gen, ROOT / "c_runtime"])
    print("compiling the C++ harness (Pinocchio templates take a minute) ...", file=sys.stderr)
    subprocess.run([*compile_flags(), f"-I{gen}", f"-I{mj / 'include'}", str(ROOT / "benchmarks" / "dynamics_bench.cpp"),
                    *map(str, pcg_objects), str(BUILD / "lib" / "libhexgen.a"), *link_flags(), str(mjlib), f"-Wl,-rpath,{mj}",
                    "-lm", "-o", str(exe)], check=True)
    records_ops = operation_counts(BUILD, robot.legs[0].model.name, pcg_objects)
    print("timing ...", file=sys.stderr)
    proc = subprocess.run([str(exe), str(BUILD / "states.bin"), str(BUILD / "pin_leg.txt"), str(BUILD / "pin_robot.txt"),
                           str(BUILD / "leg.xml"), str(BUILD / "robot.xml"), str(args.repeats), f"{robot.legs[0].name}_foot"],
                          capture_output=True, text=True, check=True)
    records = [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]
    records += numpy_timings(ref, legs, 3)
    for r in records:   # the compiled operation counts of the kernels behind each (contender, function)
        if (r["contender"], r["function"]) in records_ops:
            r["ops"] = records_ops[(r["contender"], r["function"])]
    out = merge(suite, records)
    if args.save_run:
        args.save_run.parent.mkdir(parents=True, exist_ok=True)
        args.save_run.write_text(json.dumps(records, indent=1) + "\n")
    base = {r["function"]: r["median_ns"] for r in records if r["contender"] == "hexgen"}
    loop = {r["function"]: r.get("loop_mean_ns") for r in records if r["contender"] == "hexgen"}
    print(f"{'function':<24} {'contender':<26} {'median ns':>10} {'p99 ns':>9} {'loop ns':>9} {'max err':>9} "
          f"{'median / hexgen':>16} {'loop / hexgen':>14}")
    for fn in base:
        for r in [r for r in records if r["function"] == fn]:
            lp = r.get("loop_mean_ns")
            print(f"{fn:<24} {r['contender']:<26} {r['median_ns']:>10.1f} {r['p99_ns']:>9.1f} "
                  f"{(lp if lp is not None else float('nan')):>9.1f} {r['max_abs_err']:>9.1e} {r['median_ns'] / base[fn]:>15.1f}x "
                  f"{(lp / loop[fn] if lp is not None else float('nan')):>13.1f}x")
    print(f"timer overhead subtracted: {records[0].get('timer_overhead_ns', 0):.1f} ns per call; wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
