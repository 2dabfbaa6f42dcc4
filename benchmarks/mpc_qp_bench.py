"""The MPC's horizon QP (issue 26, item 2): which solver, measured before one is chosen or written.

    .venv/bin/python benchmarks/mpc_qp_bench.py [--qps 200] [--runs 3] [--synthetic]

QPs, recorded (default): every re-plan of a 3 s A1 trot of configs/trot_a1.toml on MuJoCo (the plans of the
product path, hexgen.locomotion, 10 x 30 ms horizons re-planned every 10 ms: standing, trotting in place and
accelerating to 1 m/s), the first --qps of them condensed by hexgen.check.mpc_reference.horizon_qp for the
contenders; the generated hx_mpc_setup + hx_mpc_solve (A1's generated C, -O3 -march=native) on the same
inputs, setup timed apart. --synthetic: the earlier synthetic set -- A1's single-rigid-body model, a trot
at 1 m/s re-planned every 30 ms over a horizon of 10 x 30 ms (diagonal pairs, 150 ms stance), the state
0-2 cm / 0-0.05 rad off the reference, stance feet fixed in the world where a Raibert step put them:
60 unknowns, 120 inequality rows each (hexgen.check.mpc_reference.horizon_qp). Contenders, interleaved per QP in a
rotating order, three runs: hexgen's dense dual active-set solver (c_runtime/hx_qp.c, the force
distribution's, compiled -O3 -march=native with the horizon's sizes and timed in C: cold only, its warm
start needs an identity Hessian); OSQP, DAQP, PIQP and ProxSuite through their Python interfaces (time
around the call, which includes the wrapper; cold = a new solver per QP, warm = one solver updated with
the new H and g and started from the previous solution). Accuracy: max |U - U_ref| / max |U_ref| against
clarabel at 1e-13. Writes benchmarks/results.json (suite "mpc_qp") and prints the table.
"""

from __future__ import annotations

import argparse
import ctypes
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

from hexgen.emit.centroidal import centroidal_model  # noqa: E402
from hexgen.check.mpc_reference import Command, horizon_qp, reference_trajectory  # noqa: E402
from results_file import merge  # noqa: E402

BUILD = ROOT / "build" / "bench" / "mpc_qp"
N, DT, HALF = 10, 0.03, 5
WEIGHTS = np.array([25, 25, 10, 1, 1, 50, 0, 0, 0.3, 0.2, 0.2, 0.1, 0])


def import_a1():
    """A1 imported from example-robot-data's URDF (hexgen import), loaded."""
    import importlib.metadata
    from hexgen.cli import main
    from hexgen.description import load_robot
    urdf = Path(importlib.metadata.distribution("example-robot-data").locate_file(
        "cmeel.prefix/share/example-robot-data/robots/a1_description/urdf/a1.urdf"))
    BUILD.mkdir(parents=True, exist_ok=True)
    assert main(["import", str(urdf), "-o", str(BUILD / "a1.toml"), "-q"]) == 0
    return load_robot(BUILD / "a1.toml")


def a1_model():
    return centroidal_model(import_a1())


def trot_qps(model, count: int, seed: int = 0):
    """The horizon QPs of `count` re-plans along a 1 m/s trot."""
    rng = np.random.default_rng(seed)
    hips = np.array([[0.18, 0.13], [0.18, -0.13], [-0.18, 0.13], [-0.18, -0.13]])
    pairs = ([0, 3], [1, 2])
    cmd, out = Command(1.0, 0.0, 0.0, 0.28), []
    touchdown = {}
    for i in range(count):
        x_nom = np.concatenate([[0, 0, 0], [1.0 * DT * i, 0, 0.28], [0, 0, 0], [1.0, 0, 0], [-9.81]])
        x0 = x_nom + np.concatenate([rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.02, 0.02, 3), rng.uniform(-0.2, 0.2, 3),
                                     rng.uniform(-0.1, 0.1, 3), [0]])
        ref = reference_trajectory(x0, cmd, N, DT)
        stance = np.zeros((N, 4), bool)
        feet = np.zeros((N, 4, 3))
        for k in range(N):
            phase = (i + k) // HALF
            for leg in pairs[phase % 2]:
                stance[k, leg] = True
                key = (leg, phase)
                if key not in touchdown:   # Raibert: under the hip at mid-stance
                    t_mid = (phase * HALF + HALF / 2) * DT
                    touchdown[key] = np.array([hips[leg][0] + 1.0 * t_mid, hips[leg][1], 0.0])
                feet[k, leg] = touchdown[key] - ref[k, 3:6]
        out.append((x0, horizon_qp(model, x0, ref, stance, feet, DT, WEIGHTS, 1e-6, 0.6, 5.0, 250.0)))
    return out


def build_harness(n: int, m: int) -> ctypes.CDLL:
    BUILD.mkdir(parents=True, exist_ok=True)
    (BUILD / "hexgen.h").write_text(f"""/* the sizes of the MPC's horizon QP, for benchmarks/mpc_qp_harness.c */
#ifndef HEXGEN_H
#define HEXGEN_H
#include <math.h>
typedef double hx_real;
#define HX_REAL_IS_FLOAT 0
#define HX_REAL_EPSILON 2.220446049250313e-16
#define hx_sqrt sqrt
#define hx_fabs fabs
#define HX_QP_MAX_N {n}
#define HX_QP_MAX_M {m}
#endif
""")
    so = BUILD / "libmpcqp.so"
    runtime = ROOT / "c_runtime"
    subprocess.run(["cc", "-O3", "-march=native", "-std=c99", "-fPIC", "-shared", "-D_POSIX_C_SOURCE=199309L",
                    f"-I{BUILD}", f"-I{runtime}", f"-I{ROOT / 'benchmarks'}", str(ROOT / "benchmarks" / "mpc_qp_harness.c"),
                    str(runtime / "hx_qp.c"), "-o", str(so), "-lm"], check=True)
    lib = ctypes.CDLL(str(so))
    d = ctypes.POINTER(ctypes.c_double)
    lib.bench_hx_qp.restype = ctypes.c_double
    i = ctypes.POINTER(ctypes.c_int)
    lib.bench_hx_qp.argtypes = [ctypes.c_int, ctypes.c_int, d, d, d, d, i, d, d, i, i, ctypes.c_int]
    return lib


def reference(qp):
    """clarabel on the QP to 1e-13 (its own interface: through qpsolvers the same tolerances left 2e-6)."""
    import clarabel
    import scipy.sparse as sp
    s = clarabel.DefaultSettings()
    s.verbose = False
    for k in ("tol_gap_abs", "tol_gap_rel", "tol_feas"):
        setattr(s, k, 1e-13)
    s.tol_ktratio, s.max_iter, s.static_regularization_constant = 1e-11, 500, 1e-12
    s.iterative_refinement_reltol = s.iterative_refinement_abstol = 1e-15
    s.iterative_refinement_max_iter = 50
    r = clarabel.DefaultSolver(sp.csc_matrix(np.triu(qp.H)), qp.g, sp.csc_matrix(-qp.C), -qp.d,
                               [clarabel.NonnegativeConeT(len(qp.d))], s).solve()
    assert str(r.status) == "Solved", r.status
    return np.array(r.x)


def recorded_qps(count: int):
    """The plans of a 3 s A1 trot (configs/trot_a1.toml): ((inputs, HorizonQP), ...), and the scenario."""
    from hexgen.description.dynamic_scenario import load_dynamic_scenario
    from hexgen.locomotion.run import run_dynamic
    from hexgen.toolchain.model import build_model
    robot = import_a1()
    gen, lib = build_model(robot, BUILD / "a1_lib", opt="-O3")
    sc = load_dynamic_scenario(ROOT / "configs" / "trot_a1.toml").with_overrides(duration=3.0)
    record: list = []
    run_dynamic(robot, sc, BUILD / "trot", controller_lib=lib, record=record)
    from hexgen.simulate.setup import stand_pose
    srb = centroidal_model(robot, stand_pose(robot, sc.stand, sc.source))
    out = []
    for inputs in record[:count]:
        qp = horizon_qp(srb, inputs["x0"], inputs["x_ref"], inputs["stance"], inputs["feet"], sc.mpc_step,
                        np.array(sc.weights), sc.force_weight, sc.mu_plan, sc.f_min, sc.f_max, sc.pyramid_sides)
        out.append((inputs, qp))
    return out, sc, srb, gen


class HexgenMpc:
    """The generated hx_mpc_setup + hx_mpc_solve of A1, timed in C (mpc_harness.c); setup reported apart.
    warm: each plan warm-started from the previous recorded plan's active set (the harness sets up and solves
    the previous plan in the same workspace before each timed call)."""
    needs_inputs = True

    def __init__(self, gen: Path, sc, srb, warm: bool = False):
        self.name = f"hexgen hx_mpc (generated C), {'warm' if warm else 'cold'}"
        self.sc, self.srb, self.setup_times, self.warm, self.prev, self.warm_used = sc, srb, [], warm, None, []
        self.repairs = []   # warm: repairs of each plan whose guess was kept (-1: cold solve)
        runtime = ROOT / "c_runtime"
        so = BUILD / "libmpc_harness.so"
        if not so.exists() or not warm:
            sources = [str(p) for p in sorted(Path(gen).glob("*.c"))] + [str(runtime / f) for f in ("hx_qp.c", "hx_qp_warm.c", "hx_runtime.c")]
            subprocess.run(["cc", "-O3", "-march=native", "-std=c99", "-fPIC", "-shared", "-D_POSIX_C_SOURCE=199309L",
                            f"-I{gen}", f"-I{runtime}", f"-I{ROOT / 'benchmarks'}", str(ROOT / "benchmarks" / "mpc_harness.c"),
                            *sources, "-o", str(so), "-lm"], check=True)
        from hexgen.runtime.mpc import _structs
        self.Model, _, self.Input, _, _ = _structs(4, ctypes.c_double)
        self.lib = ctypes.CDLL(str(so))
        self.lib.bench_hx_mpc.restype = self.lib.bench_hx_mpc_warm.restype = ctypes.c_int

    def _input(self, inputs, warm: bool):
        d = ctypes.POINTER(ctypes.c_double)
        sc = self.sc
        arrays = [np.ascontiguousarray(np.asarray(inputs[k], float).reshape(-1)) for k in ("x0", "x_ref", "feet")]
        weights = np.ascontiguousarray(sc.weights, float)
        on = np.ascontiguousarray(np.asarray(inputs["stance"], np.uint8).reshape(-1))
        keep = (arrays, weights, on)   # the C struct points into these
        inp = self.Input(len(inputs["x_ref"]), sc.mpc_step, arrays[0].ctypes.data_as(d), arrays[1].ctypes.data_as(d),
                         on.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte)), arrays[2].ctypes.data_as(d),
                         weights.ctypes.data_as(d), sc.force_weight, sc.mu_plan, sc.pyramid_sides, sc.f_min, sc.f_max,
                         None, None, None, int(warm))
        return inp, keep

    def solve_inputs(self, inputs, qp):
        d = ctypes.POINTER(ctypes.c_double)
        model = self.Model(self.srb.mass, (ctypes.c_double * 3)(*self.srb.com), (ctypes.c_double * 9)(*self.srb.inertia.reshape(-1)))
        inp, keep = self._input(inputs, self.warm)
        f = np.zeros(3 * 4 * len(inputs["x_ref"]))
        setup, solve, it, used = ctypes.c_double(), ctypes.c_double(), ctypes.c_int(), ctypes.c_int()
        if self.warm and self.prev is not None:
            prev, keep_prev = self._input(self.prev, False)
            status = self.lib.bench_hx_mpc_warm(ctypes.byref(model), ctypes.byref(prev), ctypes.byref(inp), 5,
                                                ctypes.byref(setup), ctypes.byref(solve), f.ctypes.data_as(d),
                                                ctypes.byref(it), ctypes.byref(used))
        else:
            status = self.lib.bench_hx_mpc(ctypes.byref(model), ctypes.byref(inp), 5, ctypes.byref(setup), ctypes.byref(solve),
                                           f.ctypes.data_as(d), ctypes.byref(it))
        self.prev = inputs
        self.warm_used.append(used.value)
        self.repairs.append(it.value if used.value else -1)
        self.setup_times.append(setup.value * 1e-9)
        U = np.concatenate([f.reshape(-1, 4, 3)[k, i] for k, i in qp.blocks]) if qp.blocks else np.zeros(0)
        return (U if status == 0 else None), solve.value * 1e-9


class HexgenCold:
    """compact: every row given as its three non-zeros (one foot's force), as the force distribution does."""

    def __init__(self, lib, compact: bool):
        self.lib, self.compact = lib, compact
        self.name = f"hexgen hx_qp (C), cold, {'compact' if compact else 'dense'} rows"

    def solve(self, qp):
        d, i = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
        H, g, C, dd = (np.ascontiguousarray(a, float) for a in (qp.H, qp.g, qp.C, qp.d))
        first = np.argmax(C != 0, axis=1) // 3 * 3                    # the foot block each row touches
        C3 = np.ascontiguousarray(C[np.arange(len(C))[:, None], first[:, None] + np.arange(3)])
        col = np.ascontiguousarray(first, dtype=np.int32)
        x = np.zeros(len(g))
        status, it = ctypes.c_int(), ctypes.c_int()
        t = self.lib.bench_hx_qp(len(g), len(dd), H.ctypes.data_as(d), g.ctypes.data_as(d), C.ctypes.data_as(d),
                                 C3.ctypes.data_as(d) if self.compact else None, col.ctypes.data_as(i) if self.compact else None,
                                 dd.ctypes.data_as(d), x.ctypes.data_as(d), ctypes.byref(status), ctypes.byref(it), 5)
        return (x if status.value == 0 else None), t * 1e-9


class Osqp:
    def __init__(self, warm: bool):
        self.warm, self.solver, self.name = warm, None, f"OSQP 1e-9, {'warm' if warm else 'cold'}"

    def solve(self, qp):
        import osqp
        import scipy.sparse as sp
        P, A = sp.csc_matrix(np.triu(qp.H)), sp.csc_matrix(qp.C)
        u = np.full(len(qp.d), np.inf)
        t0 = time.perf_counter()
        same = getattr(self, 'shape', None) == (len(qp.g), len(qp.d))   # a new size: set up again
        self.shape = (len(qp.g), len(qp.d))
        if self.warm and self.solver is not None and same:
            self.solver.update(Px=P.data, q=qp.g, l=qp.d)
        else:
            self.solver = osqp.OSQP()
            self.solver.setup(P, qp.g, A, qp.d, u, eps_abs=1e-9, eps_rel=1e-9, polish=True, verbose=False,
                              max_iter=20000, warm_start=self.warm)
        r = self.solver.solve()
        t = time.perf_counter() - t0
        return (r.x if r.info.status_val == 1 else None), t


class Daqp:
    def __init__(self, warm: bool):
        self.warm, self.model, self.name = warm, None, f"DAQP, {'warm' if warm else 'cold'}"

    def solve(self, qp):
        import daqp
        C = np.ascontiguousarray(qp.C)
        up, lo = np.full(len(qp.d), 1e30), np.ascontiguousarray(qp.d)
        sense = np.zeros(len(qp.d), dtype=np.int32)
        t0 = time.perf_counter()
        same = getattr(self, 'shape', None) == (len(qp.g), len(qp.d))   # a new size: set up again
        self.shape = (len(qp.g), len(qp.d))
        if self.warm and self.model is not None and same:
            self.model.update(H=np.ascontiguousarray(qp.H), f=np.ascontiguousarray(qp.g))
            x, _, flag, _ = self.model.solve()
        elif self.warm:
            self.model = daqp.Model()
            self.model.setup(np.ascontiguousarray(qp.H), np.ascontiguousarray(qp.g), C, up, lo, sense)
            x, _, flag, _ = self.model.solve()
        else:
            x, _, flag, _ = daqp.solve(np.ascontiguousarray(qp.H), np.ascontiguousarray(qp.g), C, up, lo, sense)
        t = time.perf_counter() - t0
        return (np.asarray(x) if flag == 1 else None), t


class Piqp:
    def __init__(self, warm: bool):
        self.warm, self.solver, self.name = warm, None, f"PIQP dense, {'warm' if warm else 'cold'}"

    def solve(self, qp):
        import piqp
        H, G, h = np.asfortranarray(qp.H), np.asfortranarray(-qp.C), -qp.d
        t0 = time.perf_counter()
        same = getattr(self, 'shape', None) == (len(qp.g), len(qp.d))   # a new size: set up again
        self.shape = (len(qp.g), len(qp.d))
        if self.warm and self.solver is not None and same:
            self.solver.update(P=H, c=qp.g)
        else:
            self.solver = piqp.DenseSolver()
            self.solver.settings.eps_abs = 1e-9
            self.solver.settings.eps_rel = 1e-9
            self.solver.setup(H, qp.g, None, None, G, None, h)
        status = self.solver.solve()
        t = time.perf_counter() - t0
        return (np.array(self.solver.result.x) if status.name == "PIQP_SOLVED" or int(status) == 1 else None), t


class ProxSuite:
    def __init__(self, warm: bool):
        self.warm, self.qp, self.name = warm, None, f"ProxSuite dense, {'warm' if warm else 'cold'}"

    def solve(self, qp):
        import proxsuite
        n, m = len(qp.g), len(qp.d)
        t0 = time.perf_counter()
        same = getattr(self, 'shape', None) == (len(qp.g), len(qp.d))   # a new size: set up again
        self.shape = (len(qp.g), len(qp.d))
        if self.warm and self.qp is not None and same:
            self.qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self.qp.update(H=qp.H, g=qp.g)
        else:
            self.qp = proxsuite.proxqp.dense.QP(n, 0, m)
            self.qp.settings.eps_abs = 1e-9
            self.qp.settings.eps_rel = 0.0
            self.qp.init(qp.H, qp.g, None, None, qp.C, qp.d, np.full(m, 1e30))
        self.qp.solve()
        t = time.perf_counter() - t0
        ok = self.qp.results.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        return (np.array(self.qp.results.x) if ok else None), t


def run(qps, refs, contenders, rotation: int):
    times = {c.name: [] for c in contenders}
    errors = {c.name: [] for c in contenders}
    fails = {c.name: 0 for c in contenders}
    for i, (inputs, qp) in enumerate(qps):
        order = contenders[(i + rotation) % len(contenders):] + contenders[:(i + rotation) % len(contenders)]
        for c in order:
            x, t = c.solve_inputs(inputs, qp) if getattr(c, "needs_inputs", False) else c.solve(qp)
            times[c.name].append(t)
            if x is None:
                fails[c.name] += 1
            else:
                errors[c.name].append(float(np.abs(x - refs[i]).max() / np.abs(refs[i]).max()))
    return times, errors, fails


class _c_stdout_silenced:
    def __enter__(self):
        import os
        sys.stdout.flush()
        self.saved = os.dup(1)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)

    def __exit__(self, *exc):
        import os
        os.dup2(self.saved, 1)
        os.close(self.saved)
        return False


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--qps", type=int, default=200)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--synthetic", action="store_true", help="the synthetic trot QPs instead of a recorded trot's")
    args = ap.parse_args(argv)
    extra = []
    if args.synthetic:
        qps = trot_qps(a1_model(), args.qps)
        source = "synthetic 1 m/s trot"
    else:
        qps, sc, srb, gen = recorded_qps(args.qps)
        source = "recorded from a 3 s trot of configs/trot_a1.toml"
        extra = [HexgenMpc(gen, sc, srb), HexgenMpc(gen, sc, srb, warm=True)]
    qps = [(i, q) for i, q in qps if len(q.g) > 0]
    n, m = max(len(q.g) for _, q in qps), max(len(q.d) for _, q in qps)
    print(f"A1 trot ({source}): {len(qps)} horizon QPs, up to {n} unknowns and {m} inequality rows")
    refs = [reference(q) for _, q in qps]
    lib = build_harness(n, m)
    contenders = extra + [HexgenCold(lib, False), HexgenCold(lib, True), Osqp(False), Osqp(True), Daqp(False), Daqp(True),
                          Piqp(False), Piqp(True), ProxSuite(False), ProxSuite(True)]
    per_run = []
    with _c_stdout_silenced():          # OSQP's polish prints from C whatever `verbose` says
        for r in range(args.runs):
            per_run.append(run(qps, refs, contenders, r))
    records = []
    # the plans of the gait (some foot swings within the horizon) apart from those standing still (every foot
    # down throughout: 120 unknowns, the largest QPs, 25 % of the first 2 s)
    gait = np.array([bool(np.any(np.asarray(inp["stance"]) == 0)) if isinstance(inp, dict) else True for inp, _ in qps])
    print(f"{'solver':<36} {'median us (3 runs)':>20} {'p99 us':>16} {'gait: median':>16} {'gait: p99':>16} "
          f"{'max rel. err':>12} {'failed':>6}")

    def span(values):
        return f"{min(values):>7.1f}-{max(values):<7.1f}"
    for c in contenders:
        rows = {}
        for label, mask in (("all", np.ones(len(qps), bool)), ("gait", gait)):
            sel = [np.asarray(t[c.name])[mask] for t, _, _ in per_run]
            rows[label] = ([1e6 * float(np.median(s)) for s in sel], [1e6 * float(np.quantile(s, 0.99)) for s in sel])
        err = max((max(e[c.name]) if e[c.name] else float("nan")) for _, e, _ in per_run)
        failed = max(f[c.name] for _, _, f in per_run)
        print(f"{c.name:<36} {span(rows['all'][0]):>20} {span(rows['all'][1]):>16} {span(rows['gait'][0]):>16} "
              f"{span(rows['gait'][1]):>16} {err:>12.2e} {failed:>6}")
        records.append({"solver": c.name, "median_us": rows["all"][0], "p99_us": rows["all"][1],
                        "gait_median_us": rows["gait"][0], "gait_p99_us": rows["gait"][1], "gait_qps": int(gait.sum()),
                        "max_rel_error": err, "failed": failed,
                        "qps": len(qps), "unknowns": n, "rows": m, "source": source, "date": time.strftime("%Y-%m-%d")})
    for c in extra:
        per = len(c.setup_times) // max(args.runs, 1)
        solves = [np.asarray(tm[c.name]) for tm, _, _ in per_run]
        setups = [np.asarray(c.setup_times[r * per:(r + 1) * per]) for r in range(args.runs)]
        med = [1e6 * float(np.median(s)) for s in setups]
        total = [1e6 * float(np.median(s + v)) for s, v in zip(setups, solves)]
        total_p99 = [1e6 * float(np.quantile(s + v, 0.99)) for s, v in zip(setups, solves)]
        gait_total = [1e6 * float(np.median((s + v)[gait])) for s, v in zip(setups, solves)]
        gait_total_p99 = [1e6 * float(np.quantile((s + v)[gait], 0.99)) for s, v in zip(setups, solves)]
        used = float(np.mean(c.warm_used)) if c.warm else 0.0
        print(f"{'  its setup (apart)':<36} {span(med):>20}")
        print(f"{'  setup + solve':<36} {span(total):>20} {span(total_p99):>16} {span(gait_total):>16} "
              f"{span(gait_total_p99):>16}" + (f"   guess kept in {100 * used:.0f} % of plans" if c.warm else ""))
        if c.warm:
            kept = np.array([r for r in c.repairs if r >= 0])
            print(f"{'  repairs of a kept guess':<36} 0: {np.mean(kept == 0):.0%}, 1: {np.mean(kept == 1):.0%}, "
                  f"2+: {np.mean(kept >= 2):.0%}")
        records.append({"solver": c.name.replace("hx_mpc", "hx_mpc_setup"), "median_us": med,
                        "total_median_us": total, "total_p99_us": total_p99, "gait_total_median_us": gait_total,
                        "gait_total_p99_us": gait_total_p99, "warm_guess_kept": used, "qps": len(qps),
                        "warm_repairs_histogram": ([int(np.sum(np.array(c.repairs) == k)) for k in range(-1, 7)]
                                                   if c.warm else None),
                        "source": source, "date": time.strftime("%Y-%m-%d")})
    merge("mpc_qp" if args.synthetic else "mpc_qp_recorded", records)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
