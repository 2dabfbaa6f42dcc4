"""Plot the "dynamics" records of benchmarks/results.json (written by dynamics_bench.py) to
docs/dynamics_bench.png: median ns per call of every contender, and the medians of Pinocchio and of
Pinocchio's generated code over hexgen's against the targets of docs/benchmarks.md."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from pinocchio_cg import GENERATED_TARGETS, local_twin  # noqa: E402
FUNCTIONS = [("leg_fk", "leg FK"), ("leg_jacobian", "leg J"), ("leg_mass_matrix", "leg M"), ("leg_bias", "leg H"),
             ("leg_inverse_dynamics", "leg ID"), ("leg_inverse_dynamics_loaded", "leg ID, foot\nforce"),
             ("leg_forward_dynamics", "leg FD"),
             ("robot_inverse_dynamics", "robot ID")]
CONTENDERS = [("hexgen", "hexgen (generated C)"), ("pinocchio", "Pinocchio"), ("pinocchio_cg", "Pinocchio-CG (CppADCodeGen)"),
              ("pinocchio_cg_sincos", "Pinocchio-CG, hexgen's sincos"), ("pinocchio_casadi", "Pinocchio<casadi::SX>"),
              ("mujoco", "MuJoCo")]
TARGETS = {"leg_mass_matrix": 8, "leg_inverse_dynamics": 8, "leg_forward_dynamics": 8, "robot_inverse_dynamics": 5}


def best(median: dict, who: str, f: str) -> float:
    """A contender's median, for generated Pinocchio the faster of its world and local conventions (M, FD)."""
    values = [median.get((who, f), np.nan)]
    if who in GENERATED_TARGETS:
        values.append(median.get((local_twin(who), f), np.nan))
    return float(np.nanmin(values)) if np.any(np.isfinite(values)) else np.nan


def main() -> int:
    records = [r for r in json.loads((ROOT / "benchmarks" / "results.json").read_text()) if r.get("suite") == "dynamics"]
    median = {(r["contender"], r["function"]): r["median_ns"] for r in records}
    x = np.arange(len(FUNCTIONS))
    fig, ax = plt.subplots(1, 2, figsize=(15, 4.8))
    width = 0.8 / len(CONTENDERS)
    for k, (who, label) in enumerate(CONTENDERS):
        ax[0].bar(x + (k - (len(CONTENDERS) - 1) / 2) * width, [best(median, who, f) for f, _ in FUNCTIONS], width, label=label)
    ax[0].set(xticks=x, xticklabels=[name for _, name in FUNCTIONS], yscale="log", ylabel="median ns per call (log)",
              title="Per call, timed alone (same process, interleaved)")
    ax[0].legend(fontsize=7)
    pairs = [("pinocchio", "Pinocchio / hexgen"), ("pinocchio_cg", "Pinocchio-CG / hexgen"),
             ("pinocchio_cg_sincos", "Pinocchio-CG with hexgen's sincos / hexgen"),
             ("pinocchio_casadi", "Pinocchio<casadi::SX> / hexgen")]
    width = 0.8 / len(pairs)
    for k, (who, label) in enumerate(pairs):
        ratio = [best(median, who, f) / median[("hexgen", f)] for f, _ in FUNCTIONS]
        xs = x + (k - (len(pairs) - 1) / 2) * width
        ax[1].bar(xs, ratio, width, label=label)
        for i, (f, _) in enumerate(FUNCTIONS):
            if np.isfinite(ratio[i]):
                ax[1].text(xs[i], ratio[i], f"{ratio[i]:.1f}", ha="center", va="bottom", fontsize=6)
            target = TARGETS.get(f) if who == "pinocchio" else GENERATED_TARGETS[who] if f in TARGETS else None
            if target:
                ax[1].plot([xs[i] - width / 2, xs[i] + width / 2], [target] * 2, "k-", lw=2,
                           label="target" if (f, who) == ("leg_mass_matrix", "pinocchio") else None)
    ax[1].set(xticks=x, xticklabels=[name for _, name in FUNCTIONS], ylabel="speed-up (log)", yscale="log",
              title="Ratio of medians (black: the issues' targets; Pinocchio-CG: its faster convention)")
    ax[1].set_ylim(top=60)
    ax[1].legend(fontsize=7, ncol=2, loc="upper left")
    fig.tight_layout()
    out = ROOT / "docs" / "dynamics_bench.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
