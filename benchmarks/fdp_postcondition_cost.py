"""What the force distribution's post-condition check costs (issue 12): hx_fdp_solve with and without it.

    .venv/bin/python benchmarks/fdp_postcondition_cost.py [--instances N] [--repeats R] [--rounds K]

The same generated hx_fdp.c is built twice per precision, once as shipped and once with
HX_FDP_BENCHMARK_WITHOUT_POSTCONDITION (the check compiled out: a benchmark-only switch, never for
firmware). Both run fdp_bench.c on the same gait instances (fdp_bench.py's tripod and six-foot
problems from joint angles), in separate processes alternated K rounds (A B A B ...), so that VM noise
falls on both. Reported: median time per call with and without, and the cost as a fraction, with its
range over the rounds. Writes benchmarks/results_fdp_postcondition.json.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from fdp_bench import OPT, gait_instances, write_instances  # noqa: E402
from hexgen.toolchain import build_host, runtime_dir  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
from hexgen.runtime import HexgenLibrary  # noqa: E402

BUILD = ROOT / "build" / "bench_postcondition"


def build(robot, precision: str, checked: bool) -> Path:
    tag = f"{precision}_{'checked' if checked else 'unchecked'}"
    gen = write_tree(generate(robot, precision=precision).files, BUILD / f"gen_{precision}")
    flags = "" if checked else "-DHX_FDP_BENCHMARK_WITHOUT_POSTCONDITION"
    build_host(gen, BUILD / f"lib_{tag}", opt=OPT, extra_cflags=flags)
    exe = BUILD / f"fdp_bench_{tag}"
    subprocess.run(["cc", "-std=c99", *OPT.split(), "-DBENCH_HEXGEN", f"-I{gen}", f"-I{runtime_dir()}",
                    str(ROOT / "benchmarks" / "fdp_bench.c"), str(BUILD / f"lib_{tag}" / "libhexgen.a"), "-lm", "-o", str(exe)],
                   check=True)
    return exe


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--instances", type=int, default=500)
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    BUILD.mkdir(parents=True, exist_ok=True)
    exes = {(p, c): build(robot, p, c) for p in ("double", "float") for c in (True, False)}
    lib = HexgenLibrary(BUILD / "lib_double_checked" / "libhexgen.so", BUILD / "gen_double" / "hexgen.json")
    path = BUILD / "instances.bin"
    write_instances(robot, gait_instances(robot, lib, args.instances), path)
    times: dict = {}
    for _ in range(args.rounds):
        for key, exe in exes.items():
            proc = subprocess.run([str(exe), str(path), str(args.repeats)], capture_output=True, text=True, check=True)
            for line in proc.stdout.splitlines():
                r = json.loads(line)
                times.setdefault((*key, r["problem"]), []).append(r["median_ns"])
    rows = []
    print(f"{'precision':<9} {'problem':<9} {'with check (us)':>16} {'without (us)':>13} {'cost':>8} {'range':>16}")
    for precision in ("double", "float"):
        for problem in sorted({k[2] for k in times}):
            with_, without = np.array(times[(precision, True, problem)]), np.array(times[(precision, False, problem)])
            cost = with_ / without - 1
            rows.append({"precision": precision, "problem": problem, "with_ns": float(np.median(with_)),
                         "without_ns": float(np.median(without)), "cost_median": float(np.median(cost)),
                         "cost_min": float(cost.min()), "cost_max": float(cost.max()), "rounds": args.rounds})
            print(f"{precision:<9} {problem:<9} {np.median(with_) / 1e3:>16.2f} {np.median(without) / 1e3:>13.2f} "
                  f"{np.median(cost):>+7.1%} {cost.min():>+7.1%}..{cost.max():>+7.1%}")
    out = ROOT / "benchmarks" / "results_fdp_postcondition.json"
    out.write_text(json.dumps({"instances": args.instances, "repeats": args.repeats, "rows": rows}, indent=1) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
