"""Ranges over several runs of dynamics_bench.py: the tables of docs/benchmarks.md (issue 16).

    .venv/bin/python benchmarks/dynamics_ranges.py RUN1.json RUN2.json RUN3.json

Each RUN is the list of one run's records (dynamics_bench.py --save-run writes it; or the suite's records
of benchmarks/results.json). For each function and generated-code contender: its median (ns) and its
ratio to hexgen's median of the same run, as min-max over the runs, and the compiled operation counts
(the same in every run). Prints Markdown.
"""

from __future__ import annotations

import sys

from run_ranges import main, span

FUNCTIONS = ("leg_inverse_dynamics", "leg_mass_matrix", "leg_forward_dynamics", "robot_inverse_dynamics",
             "leg_inverse_dynamics_loaded", "legs_inverse_dynamics", "robot_kinematics_fused", "robot_model_fused",
             "leg_inverse_dynamics_derivatives", "leg_forward_dynamics_derivatives")
CONTENDERS = ("pinocchio_cg", "pinocchio_cg_local", "pinocchio_cg_sincos", "pinocchio_cg_local_sincos",
              "pinocchio_casadi", "pinocchio_casadi_local", "pinocchio", "hexgen_leg_by_leg")


def ranges(runs: list[list[dict]]) -> list[str]:
    by = [{(r["contender"], r["function"]): r for r in run} for run in runs]
    lines = [f"{len(runs)} runs; medians in ns; ratio = contender / hexgen in the same run; [compiled arithmetic ops]", "",
             "| function | contender | median ns | ratio | p99 / median | ops |", "|---|---|---:|---:|---:|---:|"]
    for fn in FUNCTIONS:
        if not all(("hexgen", fn) in b for b in by):
            continue
        hx = [b[("hexgen", fn)] for b in by]
        ops = hx[0].get("ops", {})
        lines.append(f"| {fn} | hexgen | {span([r['median_ns'] for r in hx], '{:.0f}')} | 1 | "
                     f"{span([r['p99_ns'] / r['median_ns'] for r in hx], '{:.2f}')} | {ops.get('arith', '')} |")
        for c in CONTENDERS:
            if not all((c, fn) in b for b in by):
                continue
            rs = [b[(c, fn)] for b in by]
            ratio = [r["median_ns"] / h["median_ns"] for r, h in zip(rs, hx)]
            ops = rs[0].get("ops", {})
            lines.append(f"| | {c} | {span([r['median_ns'] for r in rs], '{:.0f}')} | {span(ratio, '{:.2f}', '×')} | "
                         f"{span([r['p99_ns'] / r['median_ns'] for r in rs], '{:.2f}')} | {ops.get('arith', '')} |")
    return lines


if __name__ == "__main__":
    sys.exit(main(ranges, __doc__))
