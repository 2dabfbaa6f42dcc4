"""Force-distribution benchmark: the generated C solver against DAQP, CasADi qrqp, quadprog and OSQP.

    make bench        (or: .venv/bin/python benchmarks/fdp_bench.py [--instances N] [--repeats R])

Instances follow a tripod gait cycle of the default robot along Y = 3X: stance feet fixed in the
world while the body moves, joint angles from the generated IK, and the paper's body wrench with an
inertial variation. Each instance gives a tripod problem (the supporting tripod) and a six-foot
problem (all six feet, 18 unknowns). The QP for the outside solvers is assembled by
hexgen.fdp.formulation (the same QP); the reference solution is quadprog's.

Timed in C (-O3 -march=native, each call on its own, interleaved repeats): hexgen double and float,
each from joint angles (the whole call: Jacobians, assembly, solve, torques, margins) and with the
Jacobians given ("_J": like for like, since the outside solvers get the assembled QP), DAQP (its C API,
daqp_quadprog, from the copy CasADi ships), CasADi qrqp (its C code generation). Timed through Python (call overhead included, say so when comparing): quadprog, OSQP.
Warm starts (hx_fdp_solve_warm; DAQP's working-set flags), from the previous instance of the same kind or
from the instance itself: fdp_bench.c's header. Writes benchmarks/results.json (records with "suite": "fdp")
and prints the ratios.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "benchmarks"))
warnings.filterwarnings("ignore")

from hexgen.toolchain import build_host, runtime_dir  # noqa: E402
from hexgen.check.reference import LegReference  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
from hexgen.fdp import build_qp, phase_masks, solve_reference  # noqa: E402
from hexgen.runtime import HexgenLibrary  # noqa: E402
from results_file import merge  # noqa: E402

BUILD = ROOT / "build" / "bench"
RECORD = 1810
OPT = "-O3 -march=native"


def gait_instances(robot, lib, count: int, seed: int = 0, stress: bool = False):
    """(contact legs, foot (6,3), q (18,), W (6,), mu) along one tripod cycle, half tripod and half six feet.

    stress: larger horizontal loads and moments with mu = 0.4, so that friction (and often torque)
    constraints are active at the optimum -- the active-set iterations, not just the equalities.
    """
    rng = np.random.default_rng(seed)
    stand = np.array([jt.stand.radians for jt in robot.legs[0].model.joints])
    nominal = np.array([lib.leg_fk(j, stand) for j in range(robot.num_legs)])
    direction = np.array([1.0, 3.0, 0.0]) / math.sqrt(10.0)
    tripod_a, tripod_b = phase_masks(robot, "tripod_a")[0], phase_masks(robot, "tripod_b")[0]
    step = 0.06
    out = []
    for k in range(count):
        phase = (k / count) % 1.0
        support = tripod_a if phase < 0.5 else tripod_b
        u = (phase % 0.5) / 0.5 - 0.5                   # stance progress in [-0.5, 0.5)
        foot = nominal.copy()
        for j in range(robot.num_legs):
            shift = -u * step if j in support else u * step
            foot[j] = nominal[j] + shift * direction
        q = []
        for j in range(robot.num_legs):
            status, (qj,) = lib.call("hx_leg_ik", j, foot[j])
            if status != 0:
                raise RuntimeError(f"benchmark foothold unreachable (leg {j})")
            q.append(qj)
        q = np.concatenate(q)
        foot = np.array([lib.leg_fk(j, q[3 * j:3 * j + 3]) for j in range(robot.num_legs)])
        a = 0.5 * np.array([math.sin(2 * math.pi * phase), math.cos(2 * math.pi * phase), 0.3 * rng.normal()])
        W = np.array([-3.0, 5.0, -50.0, 0.0, 2.0, 1.0]) + np.concatenate([-5.1 * a, 0.3 * rng.normal(size=3)])
        mu = float(robot.friction)
        if stress:
            W[:2] += rng.normal(0, 9.0, 2)
            W[3:] += rng.normal(0, 2.0, 3)
            mu = 0.4
        out.append((support, foot, q, W, mu))
        out.append((list(range(robot.num_legs)), foot, q, W, mu))
    return out


def write_instances(robot, instances, path: Path):
    refs = [LegReference(leg) for leg in robot.legs]
    tau_max = np.array([[float(j.torque_max) for j in leg.model.joints] for leg in robot.legs])
    records, problems = [], []
    for contact, foot, q, W, mu in instances:
        J = [r.jacobian(q[3 * j:3 * j + 3]) for j, r in enumerate(refs)]
        qp = build_qp(contact, foot, J, W, mu, tau_max)
        try:
            x = solve_reference(qp, "quadprog")
        except ValueError:
            x = None
        if x is None:
            continue                    # infeasible instance: not part of the timing set
        n, mi = qp.H.shape[0], qp.C.shape[0]
        rec = np.zeros(RECORD)
        rec[0], rec[1], rec[2] = sum(1 << j for j in contact), n, mi
        o = 3
        for arr, size in ((foot.reshape(-1), 18), (q, 18), (W, 6), (np.array([mu]), 1),
                          (qp.H.reshape(-1), 324), (qp.E.reshape(-1), 108), (qp.e, 6), (qp.C.reshape(-1), 1188),
                          (qp.d, 66), (qp.forces(x).reshape(-1), 18), (np.concatenate([j.reshape(-1) for j in J]), 54)):
            rec[o:o + arr.size] = arr
            o += size
        records.append(rec)
        problems.append((qp, qp.forces(x)))
    with open(path, "wb") as fh:
        np.array([len(records)], dtype=np.float64).tofile(fh)
        np.array(records).tofile(fh)
    return problems


def build_harnesses(robot, opt: str = OPT) -> dict[str, Path]:
    """Every contender compiled with the same flags ``opt``."""
    import casadi as ca
    BUILD.mkdir(parents=True, exist_ok=True)
    exes = {}
    for precision in ("double", "float"):
        gen = write_tree(generate(robot, precision=precision).files, BUILD / f"gen_{precision}")
        build_host(gen, BUILD / f"lib_{precision}", opt=opt)
        exe = BUILD / f"fdp_bench_hexgen_{precision}"
        subprocess.run(["cc", "-std=c99", *opt.split(), "-DBENCH_HEXGEN", f"-I{gen}", f"-I{runtime_dir()}",
                        str(ROOT / "benchmarks" / "fdp_bench.c"), str(BUILD / f"lib_{precision}" / "libhexgen.a"),
                        "-lm", "-o", str(exe)], check=True)
        exes[f"hexgen_{precision}"] = exe
    casadi_dir = Path(ca.__file__).parent
    exe = BUILD / "fdp_bench_daqp"
    subprocess.run(["cc", "-std=c99", *opt.split(), "-DBENCH_DAQP", f"-I{casadi_dir / 'include' / 'daqp'}",
                    str(ROOT / "benchmarks" / "fdp_bench.c"), str(casadi_dir / "libdaqpstat.a"), "-lm", "-o", str(exe)],
                   check=True)
    exes["daqp"] = exe
    cg = ca.CodeGenerator("qrqp_fdp.c", {"with_header": True})
    for name, n, m in (("qrqp_tripod", 9, 39), ("qrqp_six", 18, 72)):
        cg.add(ca.conic(name, "qrqp", {"h": ca.Sparsity.dense(n, n), "a": ca.Sparsity.dense(m, n)},
                        {"print_iter": False, "print_header": False, "print_info": False, "error_on_fail": False}))
    cwd = os.getcwd()
    os.chdir(BUILD)
    try:
        cg.generate()
    finally:
        os.chdir(cwd)
    exe = BUILD / "fdp_bench_qrqp"
    subprocess.run(["cc", "-std=c99", *opt.split(), "-DBENCH_QRQP", f"-I{BUILD}", str(ROOT / "benchmarks" / "fdp_bench.c"),
                    str(BUILD / "qrqp_fdp.c"), "-lm", "-o", str(exe)], check=True)
    exes["casadi_qrqp"] = exe
    return exes


def python_timings(problems, repeats: int):
    """quadprog and OSQP through their Python APIs (per-call overhead included)."""
    import osqp
    import quadprog
    import scipy.sparse as sps
    out = []
    for name in ("quadprog_python", "osqp_python"):
        by_kind = {"tripod": ([], [], 0), "six_feet": ([], [], 0)}
        for qp, fref in problems:
            kind = "six_feet" if qp.H.shape[0] == 18 else "tripod"
            times, errs, fails = by_kind[kind]
            for r in range(repeats):
                if name == "quadprog_python":
                    Cq, bq = np.vstack([qp.E, qp.C]).T, np.concatenate([qp.e, qp.d])
                    t0 = time.perf_counter_ns()
                    x = quadprog.solve_qp(qp.H, -qp.c, Cq, bq, 6)[0]
                    t1 = time.perf_counter_ns()
                else:
                    A = sps.csc_matrix(np.vstack([qp.E, qp.C]))
                    lo = np.concatenate([qp.e, qp.d])
                    hi = np.concatenate([qp.e, np.full(qp.d.size, np.inf)])
                    solver = osqp.OSQP()
                    solver.setup(sps.csc_matrix(qp.H), qp.c, A, lo, hi, verbose=False, eps_abs=1e-9, eps_rel=1e-9,
                                 polishing=True, max_iter=20000)
                    t0 = time.perf_counter_ns()
                    res = solver.solve()
                    t1 = time.perf_counter_ns()
                    x = res.x
                times.append(t1 - t0)
                if r == 0:
                    if x is None or not np.all(np.isfinite(x)):
                        by_kind[kind] = (times, errs, fails + 1)
                    else:
                        errs.append(np.abs(qp.forces(x) - fref).max())
        for kind, (times, errs, fails) in by_kind.items():
            times = sorted(times)
            out.append({"contender": name, "problem": kind, "median_ns": statistics.median(times),
                        "p99_ns": times[int(0.99 * (len(times) - 1))], "max_ns": times[-1],
                        "max_abs_err": max(errs) if errs else float("nan"), "failures": fails,
                        "instances": len(times) // repeats, "repeats": repeats})
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--instances", type=int, default=1000, help="gait-cycle samples (each gives a tripod and a six-foot problem)")
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--opt", default=OPT, help=f"compiler flags of every contender (default {OPT}); other flags are "
                                               "recorded as the suite fdp_<flags>, e.g. fdp_-O2")
    ap.add_argument("--save-run", type=Path, help="also write this run's records there")
    args = ap.parse_args()
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    print(f"building the contenders ({args.opt}) ...", file=sys.stderr)
    exes = build_harnesses(robot, args.opt)
    lib = HexgenLibrary(BUILD / "lib_double" / "libhexgen.so", BUILD / "gen_double" / "hexgen.json")
    records = []
    for family in ("gait", "stress"):
        instances = gait_instances(robot, lib, args.instances, stress=family == "stress")
        path = BUILD / f"fdp_instances_{family}.bin"
        problems = write_instances(robot, instances, path)
        runs = [(name, exe, []) for name, exe in exes.items()]
        runs += [(name + "_J", exe, ["given-jacobians"]) for name, exe in exes.items() if name.startswith("hexgen")]
        for mode in ("warm-prev", "warm-same"):   # warm starts (fdp_bench.c's header), hexgen and DAQP alike
            runs += [("hexgen_double" + m, exes["hexgen_double"], [*extra, mode]) for m, extra in (("", []), ("_J", ["given-jacobians"]))]
            runs += [("daqp", exes["daqp"], [mode])]
        for name, exe, extra in runs:
            print(f"timing {name} on the {family} set ...", file=sys.stderr)
            proc = subprocess.run([str(exe), str(path), str(args.repeats), *extra], capture_output=True, text=True, check=True)
            records += [dict(json.loads(line), family=family) for line in proc.stdout.splitlines() if line.strip()]
        print(f"timing quadprog and OSQP through Python on the {family} set ...", file=sys.stderr)
        records += [dict(r, family=family) for r in python_timings(problems, max(2, args.repeats // 10))]
    for r in records:
        r["precision"] = "float" if r["contender"].startswith("hexgen_float") else "double"
    out = merge("fdp" if args.opt == OPT else "fdp_" + args.opt.replace(" ", ""), records)
    if args.save_run:
        args.save_run.parent.mkdir(parents=True, exist_ok=True)
        args.save_run.write_text(json.dumps(records, indent=1) + "\n")
    print(f"{'set':<7} {'contender':<26} {'problem':<9} {'median us':>10} {'p99 us':>8} {'max us':>8} {'max err N':>10} "
          f"{'fail':>5} {'n':>5} {'median / hexgen':>16} {'warm hits':>9}")
    base = {(r["family"], r["problem"]): r["median_ns"] for r in records if r["contender"] == "hexgen_double"}
    for r in records:
        print(f"{r['family']:<7} {r['contender']:<26} {r['problem']:<9} {r['median_ns'] / 1e3:>10.2f} {r['p99_ns'] / 1e3:>8.2f} "
              f"{r['max_ns'] / 1e3:>8.2f} {r['max_abs_err']:>10.1e} {r['failures']:>5} {r['instances']:>5} "
              f"{r['median_ns'] / base[(r['family'], r['problem'])]:>15.1f}x "
              f"{(str(r['warm_hits']) if r.get('warm_hits', -1) >= 0 else ''):>9}")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
