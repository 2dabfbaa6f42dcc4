"""How much optimality the paper's 18 -> 9 reduction gives up in the six-leg phase.

    .venv/bin/python benchmarks/fdp_reduction.py [--samples N]

Along the six-leg transfer of a tripod gait on the default robot (paper's wrench, standing posture
with the body moving over the feet), the leaving tripod's forces follow s(t) G_prev (cosine s) and
the arriving tripod is optimised (9 unknowns); the full problem optimises all 18. Both are solved by
the generated C. Prints the objective 1/2 sum |f|^2 of both along the transfer and writes
benchmarks/results_fdp_reduction.json.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))

from hexgen.toolchain import build_host  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
from hexgen.fdp import phase_masks, transfer  # noqa: E402
from hexgen.runtime import HexgenLibrary  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=41)
    args = ap.parse_args()
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    build = ROOT / "build" / "reduction"
    gen = write_tree(generate(robot).files, build / "gen")
    lib = HexgenLibrary(build_host(gen, build / "lib"), gen / "hexgen.json")
    stand = np.array([j.stand.radians for j in robot.legs[0].model.joints])
    nominal = np.array([lib.leg_fk(j, stand) for j in range(robot.num_legs)])
    direction = np.array([1.0, 3.0, 0.0]) / math.sqrt(10.0)
    W = np.array([-3.0, 5.0, -50.0, 0.0, 2.0, 1.0])
    tripod_a = phase_masks(robot, "tripod_a")[0]
    contact, leaving = phase_masks(robot, "six_legs", leaving="A")
    rows = []
    prev = None
    for k in range(args.samples):
        u = k / (args.samples - 1)
        foot = nominal - (u - 0.5) * 0.02 * direction          # the body keeps moving during the transfer
        q = np.concatenate([lib.leg_ik(j, foot[j]) for j in range(robot.num_legs)])
        if prev is None:
            prev = lib.fdp_solve(tripod_a, foot, q, W, float(robot.friction)).f
        s = transfer(u, 1.0)
        red = lib.fdp_solve(contact, foot, q, W, float(robot.friction), fixed=leaving, transfer=s, f_prev=prev)
        full = lib.fdp_solve(contact, foot, q, W, float(robot.friction))
        assert full.status == 0, full.status
        jr, jf = 0.5 * float(np.sum(red.f ** 2)), 0.5 * float(np.sum(full.f ** 2))
        rows.append({"u": u, "s": s, "status_reduced": red.status, "residual_reduced": red.residual,
                     "objective_reduced": jr, "objective_full": jf, "ratio": jr / jf,
                     "max_force_reduced": float(np.abs(red.f).max()), "max_force_full": float(np.abs(full.f).max())})
    ok = [r for r in rows if r["status_reduced"] == 0]
    ratios = [r["ratio"] for r in ok]
    summary = {"samples": len(rows), "feasible_reduced": len(ok), "mean_ratio": float(np.mean(ratios)),
               "max_ratio": float(np.max(ratios)), "ratio_at_s_half": rows[len(rows) // 2]["ratio"],
               "max_residual_when_infeasible": max([r["residual_reduced"] for r in rows if r["status_reduced"]] or [0.0]),
               "rows": rows}
    (ROOT / "benchmarks" / "results_fdp_reduction.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"{'u':>5} {'s(u)':>6} {'status':>6} {'J reduced':>10} {'J full':>8} {'ratio':>6}")
    for r in rows[:: max(1, len(rows) // 10)]:
        print(f"{r['u']:>5.2f} {r['s']:>6.3f} {r['status_reduced']:>6} {r['objective_reduced']:>10.2f} "
              f"{r['objective_full']:>8.2f} {r['ratio']:>6.3f}")
    print(f"reduced problem feasible at {len(ok)}/{len(rows)} samples; over those, objective ratio mean "
          f"{summary['mean_ratio']:.3f}, max {summary['max_ratio']:.3f} (1.0 = no loss); worst equilibrium residual "
          f"of the fallback where infeasible {summary['max_residual_when_infeasible']:.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
