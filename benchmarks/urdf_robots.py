"""Figures of the URDF import (issue 13), per robot of example-robot-data: import time, generation
time, operation counts per kernel kind (first leg model), and the largest error against Pinocchio
reading the original URDF, per function.

    .venv/bin/python benchmarks/urdf_robots.py [--samples N]

Prints a Markdown table (pasted into docs/description.md) and writes benchmarks/results_urdf.json.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "tests"))

from hexgen.toolchain.host import build_host  # noqa: E402
from hexgen.check.verify import verify  # noqa: E402
from hexgen.description.urdf.importer import import_urdf  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
from hexgen.runtime import HexgenLibrary  # noqa: E402
from test_urdf_import import REAL_ROBOTS, robots_folder  # noqa: E402

KINDS = ("fk", "jacobian", "mass_matrix", "bias", "inverse_dynamics", "forward_dynamics", "model")


def measure(name: str, samples: int) -> dict:
    urdf = robots_folder() / REAL_ROBOTS[name]
    with tempfile.TemporaryDirectory() as tmp:
        toml = Path(tmp) / f"{name}.toml"
        imported = import_urdf(urdf, toml_path=toml)
        toml.write_text(imported.text)
        robot = imported.robot
        t0 = time.perf_counter()
        result = generate(robot)
        seconds_generate = time.perf_counter() - t0
        write_tree(result.files, Path(tmp) / "gen")
        so = build_host(Path(tmp) / "gen", Path(tmp) / "build")
        lib = HexgenLibrary(so, Path(tmp) / "gen" / "hexgen.json")
        rows = [r for r in verify(robot, lib, samples=samples, seed=11) if r.reference.startswith("Pinocchio")]
    first = robot.leg_models[0].name
    ops = {k.kind: k.ops.total for k in result.kernels if k.model == first and k.kind in KINDS}
    robot_ops = next(k.ops.total for k in result.kernels if k.kind == "robot_inverse_dynamics")
    return {"robot": name, "legs": robot.num_legs, "joints": robot.leg_dof, "models": len(robot.leg_models),
            "import_s": imported.seconds, "generate_s": seconds_generate, "ops_leg": ops, "ops_robot_id": robot_ops,
            "max_rel_vs_pinocchio": {r.check: r.max_rel for r in rows}, "all_passed": all(r.passed for r in rows)}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=50)
    args = ap.parse_args()
    results = [measure(name, args.samples) for name in sorted(REAL_ROBOTS)]
    print("| robot | legs x joints | leg models | import (s) | generate (s) | ops FK / J / M / H / ID / FD | ops robot ID | worst rel. error vs Pinocchio (function) | all rows pass |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        o = r["ops_leg"]
        worst = max(r["max_rel_vs_pinocchio"].items(), key=lambda kv: kv[1])
        print(f"| {r['robot']} | {r['legs']} x {r['joints']} | {r['models']} | {r['import_s']:.2f} | {r['generate_s']:.1f} | "
              f"{o['fk']} / {o['jacobian']} / {o['mass_matrix']} / {o['bias']} / {o['inverse_dynamics']} / {o['forward_dynamics']} | "
              f"{r['ops_robot_id']} | {worst[1]:.1e} ({worst[0]}) | {'yes' if r['all_passed'] else 'NO'} |")
    out = ROOT / "benchmarks" / "results_urdf.json"
    out.write_text(json.dumps({"machine": platform.platform(), "python": platform.python_version(), "samples": args.samples,
                               "robots": results}, indent=1) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
