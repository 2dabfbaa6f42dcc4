"""Control-step benchmark: hx_control_step (all six legs, force distribution included) in C.

    make bench        (or: .venv/bin/python benchmarks/control_bench.py [--repeats R])

The states are those of a real closed-loop run: the default scenario (15 s crawl along Y = 3X on
uneven ground) in the MuJoCo plant, recorded every control period (15 001 states: tripod and six-foot
phases, touchdowns, lift-offs). The harness (control_bench.c, -O3 -march=native) replays them through
the generated double and float builds, timing every call. Also reported: the same call through
ctypes from Python as measured during the run (what `hexgen simulate` pays per period).
Target (issue #4): under 20 us median for the whole step. Writes records with "suite": "control".
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "benchmarks"))
warnings.filterwarnings("ignore")

from hexgen.toolchain import runtime_dir  # noqa: E402
from hexgen.toolchain.model import build_model  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.description.scenario import load_scenario  # noqa: E402
from hexgen.simulate import simulate  # noqa: E402
from results_file import merge  # noqa: E402

BUILD = ROOT / "build" / "bench" / "control"
OPT = "-O3 -march=native"
TARGET_NS = 20_000


def record_states(log: dict, mu: float) -> np.ndarray:
    n = len(log["t"])
    cols = [log["q"], log["qd"], log["in_x_d"], log["in_xd_d"], log["in_xdd_d"], log["in_gravity"], log["in_omega"],
            log["in_accel"], log["in_kp"], log["in_kv"], log["in_f_prev"], log["contact"][:, None],
            log["in_fixed"][:, None], log["in_transfer"][:, None], log["in_f_min"][:, None], log["tau"],
            np.full((n, 1), mu)]
    return np.hstack(cols).astype(np.float64)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--save-run", type=Path, help="also write this run's records to this JSON file (for ranges over runs)")
    args = ap.parse_args()
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    scenario = load_scenario(ROOT / "configs" / "crawl_paper.toml")
    libs = {}
    for precision in ("double", "float"):
        gen, lib = build_model(robot, BUILD / precision, precision, opt=OPT)
        libs[precision] = (gen, BUILD / precision / "build" / "libhexgen.a", lib)
    print("recording states: the default 15 s MuJoCo walk", file=sys.stderr)
    result = simulate(robot, scenario, "mujoco", BUILD / "run", controller_lib=libs["double"][2], quiet=True)
    if result.outcome != "completed":
        print(f"the walk did not complete: {result.message}", file=sys.stderr)
        return 1
    states = record_states(result.log, scenario.mu_plan)
    path = BUILD / "states.bin"
    with open(path, "wb") as fh:
        np.array([len(states)], dtype=np.float64).tofile(fh)
        states.tofile(fh)
    records = []
    for precision, (gen, archive, _) in libs.items():
        exe = BUILD / f"control_bench_{precision}"
        subprocess.run(["cc", "-std=c99", *OPT.split(), f"-I{gen}", f"-I{runtime_dir()}",
                        str(ROOT / "benchmarks" / "control_bench.c"), str(archive), "-lm", "-o", str(exe)], check=True)
        proc = subprocess.run([str(exe), str(path), str(args.repeats)], capture_output=True, text=True, check=True)
        for line in proc.stdout.splitlines():
            out = json.loads(line)
            variant = out.pop("variant")
            records.append({"contender": f"hexgen_{precision}" + ("_warm" if variant == "warm" else ""),
                            "function": "control_step", **out})
    step = result.log["step_ns"]
    records.append({"contender": "hexgen_double_ctypes", "function": "control_step", "calls": int(len(step)),
                    "median_ns": float(np.median(step)), "p99_ns": float(np.percentile(step, 99)),
                    "max_ns": float(step.max()), "max_abs_err": 0.0, "note": "Python ctypes call, measured in the run"})
    merge("control", records)
    if args.save_run:
        args.save_run.parent.mkdir(parents=True, exist_ok=True)
        args.save_run.write_text(json.dumps(records, indent=1) + "\n")
    print(f"{'contender':24s} {'median us':>10s} {'p99 us':>9s} {'max us':>9s} {'max |dtau| N*m':>15s}")
    for r in records:
        print(f"{r['contender']:24s} {r['median_ns'] / 1e3:10.2f} {r['p99_ns'] / 1e3:9.2f} {r['max_ns'] / 1e3:9.2f} "
              f"{r['max_abs_err']:15.2e}")
    best = records[0]["median_ns"]
    print(f"target: median under {TARGET_NS / 1e3:.0f} us -> {'met' if best < TARGET_NS else 'MISSED'} "
          f"({best / 1e3:.2f} us, {TARGET_NS / best:.1f}x under)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
