"""Ranges over several runs of urdf_speed.py: the imported robots against Pinocchio's generated code
(issue 16) as docs/benchmarks.md shows them.

    .venv/bin/python benchmarks/urdf_ranges.py RUN1.json RUN2.json RUN3.json

Each RUN is a copy of benchmarks/results_urdf_speed.json after one run. For every robot present in all
runs with the generated contenders, and every function: hexgen's median (ns) and compiled ops, then per
contender (interpreted Pinocchio, Pinocchio-CG, Pinocchio-CG with hexgen's sincos, Pinocchio<casadi::SX>;
the faster convention for M and FD) the per-run median ratio contender / hexgen as min-max over the runs,
its target and whether every run met it. Prints Markdown.
"""

from __future__ import annotations

import sys

from run_ranges import main, span

NAMES = {"pinocchio_cg": "Pinocchio-CG", "pinocchio_cg_sincos": "CG + sincos", "pinocchio_casadi": "Pinocchio<casadi::SX>"}


def ranges(runs: list[dict]) -> list[str]:
    robots = [{r["robot"]: r for r in run["robots"] if "generated" in next(iter(r["functions"].values()))} for run in runs]
    names = sorted(set.intersection(*(set(b) for b in robots)))
    lines = [f"{len(runs)} runs; ratio = contender / hexgen (median per run), min-max over the runs; ops = compiled "
             "arithmetic instructions (pinocchio_cg.op_counts), hexgen vs the contender", "",
             "| robot | function | hexgen ns (ops) | Pinocchio | " + " | ".join(NAMES.values()) + " |",
             "|---|---|---:|---:|" + "---:|" * len(NAMES)]
    for name in names:
        for fn in robots[0][name]["functions"]:
            fs = [b[name]["functions"][fn] for b in robots]
            cells = [f"{span([f['ratio_median'] for f in fs], '{:.1f}', '×')} ({'met' if all(f['met'] for f in fs) else 'NO'} "
                     f"{fs[0]['target']:.0f}×)"]
            for c in NAMES:
                gs = [f["generated"][c] for f in fs]
                conv = {"local" if "_local" in g["convention"] else "world" for g in gs}
                met = sum(g["met"] for g in gs)
                cells.append(f"{span([g['ratio_median'] for g in gs], suffix='×')} "
                             f"{'/'.join(sorted(conv)) if fn in ('leg_mass_matrix', 'leg_forward_dynamics') else ''} "
                             f"[{gs[0]['ops']['arith']} ops; {'met' if met == len(gs) else f'met {met}/{len(gs)}' if met else 'NO'}"
                             f" {gs[0]['target']}×]".replace("  ", " "))
            lines.append(f"| {name} | {fn} | {span([f['hexgen_ns'] for f in fs], '{:.1f}')} ({fs[0]['hexgen_ops']['arith']}) | "
                         + " | ".join(cells) + " |")
    return lines


if __name__ == "__main__":
    sys.exit(main(ranges, __doc__))
