"""PNG figures of a run (matplotlib, off-screen): the paper's Fig. 15 (joint errors) and Fig. 16
(torques, ground reactions), plus the top view of the path, planned vs measured contact forces and the
friction margin per foot. Each function takes the log and info of a run and a file path."""

from __future__ import annotations

import math

import numpy as np


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _finish(plt, fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)


def _time_axes(ax, ylabel, legend_cols=1, fontsize=8):
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(ncol=legend_cols, fontsize=fontsize)


def _stance_shading(ax, info, leg):
    for (t0, t1) in info["stances"][leg]:
        ax.axvspan(t0, t1, color="0.92", lw=0)


def _per_joint(log, info, path, values, ylabel, title, limits=False):
    """One panel per joint of a leg, one line per leg (the paper's figure layout)."""
    plt = _plt()
    n = info["leg_dof"]
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.4 * n), sharex=True)
    axes = np.atleast_1d(axes)
    for k, ax in enumerate(axes):
        for j, name in enumerate(info["leg_names"]):
            ax.plot(log["t"], values[:, n * j + k], lw=0.8, label=name)
        if limits:
            for sign in (1, -1):
                ax.axhline(sign * info["tau_max"][k], color="k", ls="--", lw=0.8)
        ax.set_ylabel(ylabel.format(k + 1))
        ax.grid(alpha=0.3)
    axes[0].legend(ncol=3, fontsize=7)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(title)
    _finish(plt, fig, path)


def joint_errors(log, info, path):
    _per_joint(log, info, path, np.degrees(log["q_d"] - log["q"]), "joint {} error (deg)",
               f"Joint errors q_d - q ({info['plant']} plant, {info['terrain']} terrain)  [paper Fig. 15]")


def joint_torques(log, info, path):
    _per_joint(log, info, path, log["tau"], "tau {} (N m)", "Joint torques (dashed: limits)  [paper Fig. 16]",
               limits=True)


def ground_reactions(log, info, path):
    plt = _plt()
    L = len(info["leg_names"])
    cols = 2
    rows = math.ceil(L / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(11, 2.2 * rows), sharex=True, sharey=True)
    measured = not np.all(np.isnan(log["f_meas"]))
    for j, ax in enumerate(np.atleast_1d(axes).reshape(-1)[:L]):
        _stance_shading(ax, info, j)
        ax.plot(log["t"], log["f_plan"][:, j, 2], lw=1.0, label="planned f_z")
        if measured:
            ax.plot(log["t"], log["f_meas"][:, j, 2], lw=0.8, ls="--", label="MuJoCo f_z")
        ax.plot(log["t"], np.linalg.norm(log["f_plan"][:, j, :2], axis=1), lw=0.8, label="planned |f_xy|")
        ax.set_title(info["leg_names"][j], fontsize=9)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes).reshape(-1)[0].legend(fontsize=7)
    fig.supxlabel("t (s)  (grey: stance)")
    fig.supylabel("ground reaction on the foot (N, world)")
    fig.suptitle("Ground reactions: force distribution vs measured  [paper Fig. 16]")
    _finish(plt, fig, path)


def top_view(log, info, path):
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": [1.1, 1]})
    start, end = np.array(info["start"]), np.array(info["end"])
    ax.plot(*np.array([start - 0.3 * (end - start), end + 0.3 * (end - start)]).T, "k:", lw=0.8, label="Y = 3X line")
    ax.plot(log["body_p_d"][:, 0], log["body_p_d"][:, 1], lw=2, alpha=0.5, label="planned body")
    ax.plot(log["body_p"][:, 0], log["body_p"][:, 1], lw=1, label="body")
    for j, name in enumerate(info["leg_names"]):
        fh = np.array(info["footholds"][j])
        ax.plot(log["feet"][:, j, 0], log["feet"][:, j, 1], lw=0.5, color="0.6")
        ax.plot(fh[:, 0], fh[:, 1], "x", ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_title("Top view: body path, foot traces, footholds (x)")
    ax.legend(fontsize=7, loc="upper left")
    d = (end - start) / np.linalg.norm(end - start)
    rel = log["body_p"][:, :2] - start
    ax2.plot(log["t"], 1000 * (rel[:, 0] * d[1] - rel[:, 1] * d[0]), label="cross-track (from the line)")
    ax2.plot(log["t"], 1000 * np.linalg.norm(log["body_p"] - log["body_p_d"], axis=1), label="|body - plan| (3-D)")
    _time_axes(ax2, "mm")
    ax2.set_title("Body path error")
    _finish(plt, fig, path)


def support_polygons(log, info, path):
    """Top view of the loaded feet's polygons at the middle of every phase with the planned and measured
    CoG, and the static-stability margins over time (planned CoG / ZMP, measured platform CoG)."""
    from ..control.stability import convex_hull
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": [1.1, 1]})
    t = log["t"]
    for k, (t0, t1, kind, support) in enumerate(info["phases"]):
        i = min(int(np.searchsorted(t, 0.5 * (t0 + t1))), len(t) - 1)
        if kind in ("swing", "support", "six") and len(support) >= 3:   # no foot fixed: every support foot is loaded
            hull = convex_hull(log["feet"][i, list(support), :2])
            ax.fill(hull[:, 0], hull[:, 1], alpha=0.06, color="C0", lw=0.5, ec="C0")
    ax.plot(log["body_p_d"][:, 0], log["body_p_d"][:, 1], lw=2, alpha=0.5, label="planned platform CoG")
    ax.plot(log["body_p"][:, 0], log["body_p"][:, 1], lw=1, label="measured platform CoG")
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_title(f"Support polygons ({info.get('gait', 'tripod')} gait) and the CoG")
    ax.legend(fontsize=7, loc="upper left")
    plan = np.asarray(log["stability_plan"])
    ax2.plot(t, 1000 * plan[:, 0], label="planned whole-robot CoG")
    ax2.plot(t, 1000 * plan[:, 1], lw=0.8, label="planned ZMP")
    ax2.plot(t, 1000 * np.asarray(log["stability_meas"]), lw=0.6, label="measured platform CoG")
    ax2.axhline(1000 * info.get("stability_margin_required_m", 0.0), color="k", ls="--", lw=0.8, label="required")
    _time_axes(ax2, "margin inside the loaded feet's polygon (mm)")
    ax2.set_title("Static stability margin")
    _finish(plt, fig, path)


def friction_margin(log, info, path):
    plt = _plt()
    fig, ax = plt.subplots(1, 1, figsize=(10, 4))
    measured = not np.all(np.isnan(log["f_meas"]))
    for j, name in enumerate(info["leg_names"]):
        if measured:
            f = log["f_meas"][:, j]
            mu = info["mu_true"]
        else:
            f = log["f_plan"][:, j]
            mu = info["mu_plan"]
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(f[:, 2] >= 1.0, 1 - np.linalg.norm(f[:, :2], axis=1) / (mu * f[:, 2]), np.nan)
        ax.plot(log["t"], ratio, lw=0.8, label=name)
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(("measured (MuJoCo, ground mu)" if measured else "planned (planning mu)") +
                 ": friction-cone margin per loaded foot (0 = on the cone)")
    _time_axes(ax, "1 - |f_xy| / (mu f_z)", legend_cols=6, fontsize=7)
    _finish(plt, fig, path)


ALL = {"joint_errors.png": joint_errors, "joint_torques.png": joint_torques, "ground_reactions.png": ground_reactions,
       "path_top_view.png": top_view, "friction_margin.png": friction_margin,
       "support_polygons.png": support_polygons}
