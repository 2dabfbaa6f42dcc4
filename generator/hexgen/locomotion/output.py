"""Writing a dynamic-gait run to its folder: summary.json, log.npz, and the figures a person would rather look at
than read -- commanded vs measured velocity, the gait diagram (which feet were planned down and which touched),
planned vs measured normal forces; walk.gif when frames were rendered. Each file is written to a temporary name
and moved into place."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..simulate.output import _atomic, _gif
from ..simulate.plots import _finish, _plt
from .metrics import _moving_mean, _yawed, check_targets, compute_metrics


def velocity_plot(log, info, path):
    plt = _plt()
    t, yaw = log["t"], log["rpy"][:, 2]
    v, vc = _yawed(log["com_v"], yaw), _yawed(log["v_cmd"], yaw)
    window = max(1, int(round(info["gait_period"] / info["period"])))
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    series = ((v[:, 0], vc[:, 0], "forward v_x (m/s)"), (v[:, 1], vc[:, 1], "sideways v_y (m/s)"),
              (log["omega"][:, 2], log["yaw_rate_cmd"], "yaw rate (rad/s)"))
    for ax, (measured, command, name) in zip(axes, series):
        ax.plot(t, measured, color="0.75", lw=0.6, label="measured")
        ax.plot(t, _moving_mean(measured, window), lw=1.2, label="measured, mean over a gait period")
        ax.plot(t, command, "k--", lw=1.0, label="command")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        for p in info.get("pushes", []):
            ax.axvline(p["at"], color="r", lw=0.8, alpha=0.6)
    axes[0].legend(fontsize=8)
    axes[2].set_xlabel("t (s)")
    fig.suptitle(f"{info['robot']}: {info['gait']} on the generated MPC, commanded vs measured (CoM, yawed body frame)")
    _finish(plt, fig, path)


def gait_diagram(log, info, path):
    plt = _plt()
    t = log["t"]
    fig, ax = plt.subplots(figsize=(10, 0.5 + 0.5 * len(info["leg_names"])))
    for j, name in enumerate(info["leg_names"]):
        planned = log["stance"][:, j] > 0.5
        touching = log["f_meas"][:, j, 2] > 1.0
        ax.fill_between(t, j - 0.4, j, where=planned, color="tab:blue", lw=0, step="post",
                        label="planned stance" if j == 0 else None)
        ax.fill_between(t, j, j + 0.4, where=touching, color="tab:green", lw=0, step="post",
                        label="foot loaded (> 1 N)" if j == 0 else None)
    ax.set_yticks(range(len(info["leg_names"])), info["leg_names"])
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=8, loc="upper right", ncol=2)
    ax.set_title(f"gait diagram: {info['gait']}, period {info['gait_period']:g} s, duty {info['duty_factor']:g}")
    _finish(plt, fig, path)


def forces_plot(log, info, path):
    plt = _plt()
    t = log["t"]
    names = info["leg_names"]
    fig, axes = plt.subplots(len(names), 1, figsize=(10, 1.8 * len(names)), sharex=True)
    for j, (ax, name) in enumerate(zip(np.atleast_1d(axes), names)):
        ax.plot(t, log["f_meas"][:, j, 2], lw=0.7, label="measured (MuJoCo)")
        ax.plot(t, log["f_plan"][:, j, 2], lw=1.0, label="planned (MPC, first step)")
        ax.set_ylabel(f"{name} f_z (N)")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].legend(fontsize=8, ncol=2)
    np.atleast_1d(axes)[-1].set_xlabel("t (s)")
    fig.suptitle("normal forces ON the feet: planned vs measured")
    _finish(plt, fig, path)


PLOTS = {"velocity.png": velocity_plot, "gait.png": gait_diagram, "forces.png": forces_plot}


def write_dynamic_run(result, folder: Path, make_plots: bool = True) -> dict:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    metrics = compute_metrics(result.log, result.info)
    summary = {"outcome": result.outcome, "message": result.message, "info": result.info, "metrics": metrics,
               "targets": check_targets(metrics)}
    _atomic(folder / "summary.json", lambda p: p.write_text(json.dumps(summary, indent=2) + "\n"))
    if len(result.log.get("t", [])):
        def npz(p):
            with open(p, "wb") as fh:
                np.savez_compressed(fh, **result.log)
        _atomic(folder / "log.npz", npz)
        if make_plots:
            for name, fn in PLOTS.items():
                _atomic(folder / name, lambda p, fn=fn: fn(result.log, result.info, p))
    if result.frames:
        _atomic(folder / "walk.gif", lambda p: _gif(result.frames, result.info["animation_fps"], p))
    return summary
