"""Plot the "dynamics" records of benchmarks/results.json (written by dynamics_bench.py) to
docs/dynamics_bench.png: median ns per call of every contender, and Pinocchio's median over hexgen's
against the targets of docs/benchmarks.md."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FUNCTIONS = [("leg_fk", "leg FK"), ("leg_jacobian", "leg J"), ("leg_mass_matrix", "leg M"), ("leg_bias", "leg H"),
             ("leg_inverse_dynamics", "leg ID"), ("leg_inverse_dynamics_loaded", "leg ID, foot\nforce"),
             ("leg_forward_dynamics", "leg FD"),
             ("robot_inverse_dynamics", "robot ID")]
CONTENDERS = [("hexgen", "hexgen (generated C)"), ("pinocchio", "Pinocchio"), ("mujoco", "MuJoCo")]
TARGETS = {"leg_mass_matrix": 8, "leg_inverse_dynamics": 8, "leg_forward_dynamics": 8, "robot_inverse_dynamics": 5}


def main() -> int:
    records = [r for r in json.loads((ROOT / "benchmarks" / "results.json").read_text()) if r.get("suite") == "dynamics"]
    median = {(r["contender"], r["function"]): r["median_ns"] for r in records}
    x = np.arange(len(FUNCTIONS))
    fig, ax = plt.subplots(1, 2, figsize=(14, 4.5))
    width = 0.8 / len(CONTENDERS)
    for k, (who, label) in enumerate(CONTENDERS):
        ax[0].bar(x + (k - 1) * width, [median.get((who, f), np.nan) for f, _ in FUNCTIONS], width, label=label)
    ax[0].set(xticks=x, xticklabels=[name for _, name in FUNCTIONS], yscale="log", ylabel="median ns per call (log)",
              title="Per call, timed alone (same process, interleaved)")
    ax[0].legend()
    ratio = [median.get(("pinocchio", f), np.nan) / median[("hexgen", f)] for f, _ in FUNCTIONS]
    ax[1].bar(x, ratio, 0.6, color="tab:orange", label="Pinocchio / hexgen, median")
    for i, (f, _) in enumerate(FUNCTIONS):
        if f in TARGETS:
            ax[1].plot([i - 0.35, i + 0.35], [TARGETS[f]] * 2, "k-", lw=2, label="target" if f == "leg_mass_matrix" else None)
        if np.isfinite(ratio[i]):
            ax[1].text(i, ratio[i], f"{ratio[i]:.1f}x", ha="center", va="bottom")
    ax[1].set(xticks=x, xticklabels=[name for _, name in FUNCTIONS], ylabel="speed-up over Pinocchio",
              title="Ratio of medians (black: the issue's targets)")
    ax[1].legend()
    fig.tight_layout()
    out = ROOT / "docs" / "dynamics_bench.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
