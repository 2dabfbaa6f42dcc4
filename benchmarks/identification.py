"""Closed-loop identification figures (docs/identification.md): the paper's hexapod as the truth, a prior
perturbed as far as CAD data are off, the planned excitation logged on a MuJoCo bench built from the truth,
`hexgen identify` from the prior, with and without sensor noise.

    .venv/bin/python benchmarks/identification.py                        # the hexapod: results_identification.json
    .venv/bin/python benchmarks/identification.py build/robots/a1.toml   # an imported robot (make import-examples)
    .venv/bin/python benchmarks/identification.py --friction             # the hexapod with joint friction
                                                   # (FV 0.003 N*m*s/rad, FC 0.004 N*m on every joint)
(~2 min each; the plot goes to docs/identification/<robot>_base_parameters.png)
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))

from hexgen.toolchain.model import build_model  # noqa: E402
from hexgen.check.base_numeric import numeric_base_values  # noqa: E402
from hexgen.check.reference import LegReference  # noqa: E402
from hexgen.cli import main  # noqa: E402
from hexgen.description import load_robot  # noqa: E402
from hexgen.identify.bench import bench_log, perturbed_description  # noqa: E402
from hexgen.identify.excitation import Excitation  # noqa: E402
from hexgen.symbolic.base_parameters import base_parameters  # noqa: E402

PAPER = ROOT / "configs" / "hexapod_paper.toml"
NOISE = [(0.0, 0.0), (1e-4, 0.002), (5e-4, 0.01)]   # (joint angle std rad, torque std N*m)
G = np.array([0.0, 0.0, -9.81])


def main_figures(config: Path = PAPER) -> dict:
    truth = load_robot(config)
    out = {"date": time.strftime("%Y-%m-%d"), "robot": truth.name, "runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "prior.toml").write_text(perturbed_description(config.read_text(), truth, seed=42))
        prior = load_robot(tmp / "prior.toml")
        t0 = time.perf_counter()
        assert main(["identify", str(tmp / "prior.toml"), "--plan-excitation", "-o", str(tmp / "exc.npz"), "-q"]) == 0
        out["plan_seconds"] = time.perf_counter() - t0
        z = np.load(tmp / "exc.npz")
        trajs = [Excitation(float(z["period"]), z["centre"][j], z["a"][j], z["b"][j]) for j in range(truth.num_legs)]
        _, prior_lib = build_model(prior, tmp / "prior_lib")
        t0 = time.perf_counter()
        clean = bench_log(truth, lambda j, q, qd, qdd, g: prior_lib.leg_inverse_dynamics(j, q, qd, qdd, g, np.zeros(3)),
                          trajs, duration=30.0)
        out["bench_seconds"] = time.perf_counter() - t0
        base = base_parameters(truth.leg_models[0])
        names, cols = [b.name for b in base.base], [b.column for b in base.base]
        want = numeric_base_values(truth.legs[0], cols)
        out["names"], out["true"], out["prior"] = names, want.tolist(), numeric_base_values(prior.legs[0], cols).tolist()
        rng = np.random.default_rng(1)
        for q_std, tau_std in NOISE:
            log = dict(clean)
            log["q"] = clean["q"] + rng.normal(scale=q_std, size=clean["q"].shape) if q_std else clean["q"]
            log["tau"] = clean["tau"] + rng.normal(scale=tau_std, size=clean["tau"].shape) if tau_std else clean["tau"]
            np.savez(tmp / "log.npz", **log)
            t0 = time.perf_counter()
            code = main(["identify", str(tmp / "prior.toml"), str(tmp / "log.npz"), "-o", str(tmp / "id.toml"), "-q"])
            seconds = time.perf_counter() - t0
            run = {"q_noise_rad": q_std, "tau_noise_Nm": tau_std, "exit": code, "identify_seconds": seconds}
            if code == 0:
                ident = load_robot(tmp / "id.toml")
                got = numeric_base_values(ident.legs[0], cols)
                run["identified"] = got.tolist()
                ref_t, ref_i, ref_p = (LegReference(r.legs[0]) for r in (truth, ident, prior))
                states = [(rng.uniform(-1, 1, 3), rng.uniform(-2, 2, 3), rng.uniform(-8, 8, 3)) for _ in range(300)]
                tt = np.array([ref_t.inverse_dynamics(*s, G, np.zeros(3)) for s in states])
                for key, ref in (("identified", ref_i), ("prior", ref_p)):
                    pred = np.array([ref.inverse_dynamics(*s, G, np.zeros(3)) for s in states])
                    run[f"torque_error_{key}"] = float(np.sqrt(np.mean((pred - tt) ** 2)) / np.ptp(tt))
            out["runs"].append(run)
            print(json.dumps({k: v for k, v in run.items() if k != "identified"}))
    return out


def plot(res: dict, folder: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names, true, prior = res["names"], np.array(res["true"]), np.array(res["prior"])
    scale = np.abs(true).max()
    keep = [k for k, v in enumerate(true) if abs(v) > 0.01 * scale]
    x = np.arange(len(keep))
    fig, ax = plt.subplots(figsize=(9, 3.8))
    ax.bar(x - 0.3, 100 * (prior[keep] - true[keep]) / np.abs(true[keep]), 0.15, label="prior (perturbed)")
    for i, run in enumerate(r for r in res["runs"] if "identified" in r):
        got = np.array(run["identified"])
        ax.bar(x - 0.15 + 0.15 * i, 100 * (got[keep] - true[keep]) / np.abs(true[keep]), 0.15,
               label=f"identified, noise q {run['q_noise_rad']:g} rad, tau {run['tau_noise_Nm']:g} N·m")
    ax.set_xticks(x, [names[k] for k in keep])
    ax.axhline(2, color="k", lw=0.5, ls="--")
    ax.axhline(-2, color="k", lw=0.5, ls="--")
    ax.set_ylabel("error vs truth (%)")
    ax.set_ylim(-60, 60)
    ax.legend(fontsize=7)
    ax.set_title(f"{res['robot']}: base parameters of leg 0 (|true| > 1 % of the largest), ±2 % dashed")
    fig.tight_layout()
    folder.mkdir(parents=True, exist_ok=True)
    fig.savefig(folder / ("base_parameters.png" if res["robot"] == "hexapod_paper" else f"{res['robot']}_base_parameters.png"), dpi=110)


def friction_truth() -> Path:
    """The paper's hexapod with FV = 0.003 N*m*s/rad and FC = 0.004 N*m on every joint, as build/hexapod_paper_friction.toml."""
    import re
    text = re.sub(r'^(motor_inertia = .*)$', r'\1\nviscous_friction = "0.003 N*m*s/rad"\ncoulomb_friction = "0.004 N*m"',
                  PAPER.read_text(), flags=re.M).replace('name = "hexapod_paper"', 'name = "hexapod_paper_friction"', 1)
    path = ROOT / "build" / "hexapod_paper_friction.toml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(text)
    return path


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--friction"]
    config = friction_truth() if "--friction" in sys.argv else Path(args[0]).resolve() if args else PAPER
    res = main_figures(config)
    name = "results_identification.json" if config == PAPER else f"results_identification_{res['robot']}.json"
    (ROOT / "benchmarks" / name).write_text(json.dumps(res, indent=1) + "\n")
    plot(res, ROOT / "docs" / "identification")
