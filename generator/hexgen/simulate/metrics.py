"""Figures of a closed-loop run, computed from its log (what summary.json holds).

Definitions (also in docs/walking.md):
- path error: distance of the body CoG (ground plane) from the planned line through start and end
  (the paper's Y = 3X), RMS and max over the run; plus the 3-D distance from the planned body position.
- joint error: q_d - q, q_d from the analytic IK of the planned foot positions (paper Fig. 15).
- peak torque: max |tau| per joint over the run, and its ratio to the joint's limit.
- foot slip: for every stance of every foot, the largest horizontal distance the foot slid at its
  contact from `settle` seconds after touchdown: the integral of the sliding velocity of the foot's
  material point at the contact (MuJoCo plant only). Rolling of the sphere foot is not sliding; the
  largest horizontal drift of the sphere's centre (rolling + sliding) is reported beside it.
- force tracking: RMS over stance samples (after `settle`) of measured minus planned vertical ground
  reaction, relative to the RMS of the planned one (MuJoCo plant only).
- friction margin: min over stance samples with f_z >= MIN_LOAD of mu f_z - |f_xy| (N) and of
  1 - |f_xy| / (mu f_z), measured forces with the ground's mu (MuJoCo); planned forces with the
  planning mu (hx_fdp's cone margin).
"""

from __future__ import annotations

import math

import numpy as np

SETTLE = 0.05   # s after touchdown before slip and force tracking are measured (the landing transient)
MIN_LOAD = 1.0  # N: below this a foot is unloading; its friction ratio is not meaningful


def _stance_samples(log, info, settle):
    """Per leg: list of index arrays, one per stance interval, from touchdown + settle to lift-off."""
    t = log["t"]
    out = []
    for j, stances in enumerate(info["stances"]):
        runs = []
        for (t0, t1) in stances:
            idx = np.nonzero((t >= t0 + (settle if t0 > 0 else 0.0)) & (t < t1))[0]
            if len(idx):
                runs.append(idx)
        out.append(runs)
    return out


def _stats(x) -> dict:
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return {"rms": None, "max": None}
    return {"rms": float(np.sqrt(np.mean(x ** 2))), "max": float(np.max(np.abs(x)))}


def compute_metrics(log: dict, info: dict, settle: float = SETTLE) -> dict:
    t = log["t"]
    if len(t) == 0:
        return {"samples": 0}
    start, end = np.array(info["start"]), np.array(info["end"])
    direction = (end - start) / np.linalg.norm(end - start)
    rel = log["body_p"][:, :2] - start
    cross = rel[:, 0] * direction[1] - rel[:, 1] * direction[0]
    body_err = np.linalg.norm(log["body_p"] - log["body_p_d"], axis=1)
    tilt = np.degrees(np.arccos(np.clip(log["body_R"][:, 2, 2], -1, 1)))
    q_err = log["q_d"] - log["q"]
    tau_max = np.array(info["tau_max"])
    peak = np.abs(log["tau"]).max(axis=0)
    stance = _stance_samples(log, info, settle)
    planned_rel = log["body_p_d"][:, :2] - start
    lateral = cross - (planned_rel[:, 0] * direction[1] - planned_rel[:, 1] * direction[0])
    m = {
        "samples": int(len(t)),
        "path_cross_track_m": _stats(cross),
        "path_cross_track_vs_plan_m": _stats(lateral),
        "stability_margin_planned_min_m": info.get("planned_stability_margin_m"),
        "stability_margin_required_m": info.get("stability_margin_required_m"),
        "stability_margin_measured_min_m": float(np.min(log["stability_meas"])) if "stability_meas" in log else None,
        "body_position_error_m": _stats(body_err),
        "final_position_error_m": float(body_err[-1]),
        "body_tilt_max_deg": float(tilt.max()),
        # measured heading (about world z) against the plan's turn
        "yaw_error_max_deg": float(np.degrees(np.abs(np.angle(np.exp(1j * (
            np.arctan2(log["body_R"][:, 1, 0], log["body_R"][:, 0, 0]) - log["body_yaw_d"]))))).max())
        if "body_yaw_d" in log else None,
        "joint_error_rad": _stats(q_err),
        "joint_error_rms_per_joint_rad": np.sqrt(np.mean(q_err ** 2, axis=0)).tolist(),
        "peak_torque_Nm": peak.tolist(),
        "peak_torque_over_limit": float((peak / tau_max).max()),
        "torque_within_limits": bool(np.all(peak <= tau_max * (1 + 1e-6))),
        "planned_cone_margin_min_N": None,
        "control_status_counts": {str(int(k)): int(v) for k, v in zip(*np.unique(log["status"], return_counts=True))},
        "fdp_status_counts": {str(int(k)): int(v) for k, v in zip(*np.unique(log["fdp_status"], return_counts=True))},
        "controller_step_us": {"median": float(np.median(log["step_ns"]) / 1e3),
                               "p99": float(np.percentile(log["step_ns"], 99) / 1e3),
                               "note": "wall time of the ctypes call into hx_control_step from Python (includes the "
                                       "ctypes overhead); the C step alone: benchmarks/control_bench"},
        "fdp_fallback_share": float(np.mean(log["fdp_status"] != 0)),
        "real_time_factor": float(info["simulated_seconds"] / max(info["wall_seconds"], 1e-9)),
    }
    # over feet the plan loads with at least MIN_LOAD: a foot fixed at zero (unloaded, or starting to load) sits
    # on the cone's apex, where the margin is 0 whatever the friction
    planned_margin = [log["cone_margin"][idx, j][log["f_plan"][idx, j, 2] >= MIN_LOAD].min() for j, runs in enumerate(stance)
                      for idx in runs if np.any(log["f_plan"][idx, j, 2] >= MIN_LOAD)]
    m["planned_cone_margin_min_N"] = float(min(planned_margin)) if planned_margin else None
    measured = not np.all(np.isnan(log["f_meas"]))
    if not measured:
        m.update({"foot_slip_max_m": None, "vertical_force_error_rel_rms": None, "friction_margin_min_N": None,
                  "friction_margin_min_ratio": None})
        return m
    slips, drifts, dz, ref, margins, ratios, per_foot = [], [], [], [], [], [], []
    mu, period = info["mu_true"], 1.0 / info["control_rate"]
    for j, runs in enumerate(stance):
        worst = 0.0
        for idx in runs:
            slid = np.cumsum(log["sliding_v"][idx, j, :2], axis=0) * period
            s = float(np.linalg.norm(slid, axis=1).max())
            p = log["feet"][idx, j, :2]
            drifts.append(float(np.linalg.norm(p - p[0], axis=1).max()))
            slips.append(s)
            worst = max(worst, s)
            fm, fp = log["f_meas"][idx, j], log["f_plan"][idx, j]
            dz.append(fm[:, 2] - fp[:, 2])
            ref.append(fp[:, 2])
            loaded = fm[:, 2] >= MIN_LOAD
            if loaded.any():
                tangential = np.linalg.norm(fm[loaded, :2], axis=1)
                margins.append(float((mu * fm[loaded, 2] - tangential).min()))
                ratios.append(float((1 - tangential / (mu * fm[loaded, 2])).min()))
        per_foot.append(worst)
    dz, ref = np.concatenate(dz), np.concatenate(ref)
    m.update({
        "foot_slip_max_m": float(max(slips)),
        "foot_slip_max_per_foot_m": per_foot,
        "foot_centre_drift_max_m": float(max(drifts)),
        "vertical_force_error_rel_rms": float(np.sqrt(np.mean(dz ** 2)) / np.sqrt(np.mean(ref ** 2))),
        "vertical_force_error_rms_N": float(np.sqrt(np.mean(dz ** 2))),
        "friction_margin_min_N": float(min(margins)) if margins else None,
        "friction_margin_min_ratio": float(min(ratios)) if ratios else None,
        "settle_s": settle,
    })
    return m


TARGETS = {   # issues #4 and #14, for the MuJoCo plant: metric -> (what, limit, "max" or "min")
    "path_cross_track_vs_plan_m.rms": ("body path within 1 cm RMS across the planned path (the line, plus any sway)",
                                       0.01, "max"),
    "foot_slip_max_m": ("no support foot slips more than 2 mm during a stance", 0.002, "max"),
    "peak_torque_over_limit": ("joint torques within the configured limits", 1.0, "max"),
    "vertical_force_error_rel_rms": ("planned and measured vertical contact forces within 10 % RMS", 0.10, "max"),
    "stability_margin_slack_m": ("planned CoG and ZMP never closer to the support polygon's edge than "
                                 "gait.stability_margin", 0.0, "min"),
    # a walk that completes but leans, falls back on the force distribution's penalty or lags behind its plan
    # is not a success either (issue 29: Go1 before its joint friction was imported: 10.7 % fallback, 6.7 deg, 40 mm)
    # (measured: 0.03-0.5 % on the long crawls, 2-3 % on HyQ's and Laikago's 9 s crawls, at their load windows)
    "fdp_fallback_share": ("the force distribution finds the constrained optimum (its fallback in at most 5 % of "
                           "the periods)", 0.05, "max"),
    "body_tilt_max_deg": ("the body stays level within 2 deg", 2.0, "max"),
    "final_position_error_m": ("the body ends within 3 cm of its planned position", 0.03, "max"),
}
# The loop's speed (real_time_factor) is reported, never a target: it measures the machine, not the walk.


def _get(m: dict, dotted: str):
    v = m
    for part in dotted.split("."):
        v = v.get(part) if isinstance(v, dict) else None
    return v


def check_targets(m: dict) -> list[dict]:
    rows = []
    planned, required = m.get("stability_margin_planned_min_m"), m.get("stability_margin_required_m")
    slack = None if not planned or required is None else min(planned["cog"], planned["zmp"]) - required
    for key, (what, limit, sense) in TARGETS.items():
        v = slack if key == "stability_margin_slack_m" else _get(m, key)
        met = None if v is None else bool(v <= limit if sense == "max" else v >= limit - 1e-9)
        rows.append({"metric": key, "target": what, "limit": limit, "sense": sense, "value": v, "met": met})
    return rows


def format_summary(outcome: str, message: str, m: dict, targets: list[dict]) -> str:
    def mm(x):
        return "n/a" if x is None else f"{1000 * x:.2f} mm"
    lines = [f"outcome: {outcome} ({message})"]
    if m.get("samples", 0) == 0:
        return "\n".join(lines)
    lines += [
        f"  body path: cross-track RMS {mm(m['path_cross_track_vs_plan_m']['rms'])} from the planned path "
        f"({mm(m['path_cross_track_m']['rms'])} from the straight line), max {mm(m['path_cross_track_vs_plan_m']['max'])}; "
        f"vs plan RMS {mm(m['body_position_error_m']['rms'])}, final {mm(m['final_position_error_m'])}; "
        f"max tilt {m['body_tilt_max_deg']:.2f} deg"
        + ("" if m.get("yaw_error_max_deg") is None else f", heading error max {m['yaw_error_max_deg']:.2f} deg"),
        f"  joint error: RMS {math.degrees(m['joint_error_rad']['rms']):.3f} deg, max {math.degrees(m['joint_error_rad']['max']):.3f} deg",
        f"  peak torque: {100 * m['peak_torque_over_limit']:.0f} % of the limit",
        f"  foot slip max: {mm(m['foot_slip_max_m'])}" + ("" if m["foot_slip_max_m"] is None else
                                                           f" (sphere centre drift incl. rolling {mm(m['foot_centre_drift_max_m'])})"),
        "  vertical force error: " + ("n/a" if m["vertical_force_error_rel_rms"] is None else
                                      f"{100 * m['vertical_force_error_rel_rms']:.1f} % RMS ({m['vertical_force_error_rms_N']:.2f} N)"),
        "  friction margin min (loaded feet): " + ("n/a" if m["friction_margin_min_N"] is None else
                                     f"{m['friction_margin_min_N']:.2f} N ({100 * m['friction_margin_min_ratio']:.0f} % of mu f_z)")
        + f"; planned {m['planned_cone_margin_min_N']:.2f} N",
        "  static stability (CoG / ZMP inside the loaded feet's polygon): planned min "
        + ("n/a" if not m.get("stability_margin_planned_min_m") else
           f"{mm(m['stability_margin_planned_min_m']['cog'])} / {mm(m['stability_margin_planned_min_m']['zmp'])}")
        + f" (required {mm(m.get('stability_margin_required_m'))}), measured CoG min {mm(m.get('stability_margin_measured_min_m'))}",
        f"  controller step (ctypes call): median {m['controller_step_us']['median']:.1f} us, p99 {m['controller_step_us']['p99']:.1f} us; "
        f"real-time factor {m['real_time_factor']:.2f}",
        f"  status counts: control {m['control_status_counts']}, force distribution {m['fdp_status_counts']}",
    ]
    for row in targets:
        mark = "n/a " if row["met"] is None else ("met " if row["met"] else "MISS")
        bound = "limit" if row.get("sense", "max") == "max" else "at least"
        lines.append(f"  [{mark}] {row['target']}: {row['value'] if row['value'] is None else round(row['value'], 5)} ({bound} {row['limit']})")
    return "\n".join(lines)
