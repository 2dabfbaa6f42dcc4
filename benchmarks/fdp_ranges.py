"""Ranges over several runs of fdp_bench.py: the warm-start table of docs/benchmarks.md (issue 16 §3).

    .venv/bin/python benchmarks/fdp_ranges.py RUN1.json RUN2.json RUN3.json

Each RUN is one run's records (fdp_bench.py --save-run). For each set (gait, stress), problem (tripod, six
feet) and C contender: its median and p99 (µs), p99 / median, the ratios of DAQP cold and of DAQP
warm-started the same way to it, and the warm hits, as min-max over the runs. Prints Markdown.
"""

from __future__ import annotations

import sys

from run_ranges import main, span

CONTENDERS = ("hexgen_double_J", "hexgen_double_J_warm_prev", "hexgen_double_J_warm_same", "hexgen_double",
              "hexgen_double_warm_prev", "hexgen_double_warm_same", "daqp", "daqp_warm_prev", "daqp_warm_same")


def ranges(runs: list[list[dict]]) -> list[str]:
    by = [{(r["family"], r["problem"], r["contender"]): r for r in run} for run in runs]
    lines = [f"{len(runs)} runs; µs; ratios are DAQP's median over the contender's, in the same run", "",
             "| set | problem | contender | median µs | p99 / median | DAQP cold / it | DAQP same warm start / it | warm hits |",
             "|---|---|---|---:|---:|---:|---:|---:|"]
    for family in ("gait", "stress"):
        for problem in ("tripod", "six_feet"):
            for c in CONTENDERS:
                if not all((family, problem, c) in b for b in by):
                    continue
                rs = [b[(family, problem, c)] for b in by]
                mode = c[c.index("_warm"):] if "_warm" in c else ""
                cold = [b[(family, problem, "daqp")]["median_ns"] / r["median_ns"] for b, r in zip(by, rs)]
                warm = [b[(family, problem, "daqp" + mode)]["median_ns"] / r["median_ns"] for b, r in zip(by, rs)]
                hits = [r.get("warm_hits", -1) for r in rs]
                lines.append(f"| {family} | {problem} | {c} | {span([r['median_ns'] / 1e3 for r in rs])} | "
                             f"{span([r['p99_ns'] / r['median_ns'] for r in rs])} | {span(cold, suffix='×')} | "
                             f"{span(warm, suffix='×') if mode else '—'} | "
                             f"{span(hits, '{:.0f}') + ' / ' + str(rs[0]['instances']) if mode else '—'} |")
    return lines


if __name__ == "__main__":
    sys.exit(main(ranges, __doc__))
