"""What a dynamic-gait run achieved, recomputed from its log alone (the tests use the same log; nothing here reads
the controller). The targets are issue 26's.

- velocity tracking: the CoM velocity in the yawed body frame, averaged over one gait period (a trot's speed
  swings within every stride), against the command, RMS over the samples from the start-up second on
  (t >= gait start + 1 s) and 0.3 s after each push, as a share of the largest commanded speed;
- yaw rate: the same for the yaw rate (rad/s), when a turn is commanded;
- height: the lowest CoM height above the terrain as a share of the stand height;
- slip: the longest horizontal distance a foot slid (its contact point's sliding velocity integrated) within
  one period of contact;
- torques: the largest |tau| / limit the controller asked for (the plant clamps beyond 1);
- MPC: the share of re-plans whose hx_mpc_solve returned HX_OK.
"""

from __future__ import annotations

import math

import numpy as np

TARGETS = {"velocity_rms_share": 0.10, "min_height_share": 0.60, "max_slip_m": 0.01, "torque_share": 1.0,
           "mpc_ok_share": 0.999}


def _yawed(v, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1]])


def _moving_mean(x, window: int):
    """Centred mean over `window` samples; NaN where the window does not fit (the first and last half window)."""
    x = np.asarray(x, float)
    if window <= 1 or len(x) < window:
        return x
    c = np.cumsum(np.concatenate([np.zeros((1,) + x.shape[1:]), x]), axis=0)
    out = np.full(x.shape, np.nan)
    half = window // 2
    out[half:half + len(x) - window + 1] = (c[window:] - c[:-window]) / window
    return out


def tracking_window(log, info) -> np.ndarray:
    """The samples velocity tracking is judged on: from the start-up second on, half a gait period away from the
    end (the moving mean's edge), without the 0.3 s after each push."""
    t = log["t"]
    keep = (t >= info["stand_time"] + 1.0) & (t <= t[-1] - info["gait_period"])
    for p in info.get("pushes", []):
        keep &= ~((t >= p["at"]) & (t < p["at"] + 0.3 + info["gait_period"]))
    return keep


def compute_metrics(log, info) -> dict:
    t = log["t"]
    if len(t) == 0:
        return {}
    period = info["period"]
    window = max(1, int(round(info["gait_period"] / period)))
    yaw = log["rpy"][:, 2]
    v = _moving_mean(_yawed(log["com_v"], yaw), window)
    v_cmd = _yawed(log["v_cmd"], yaw)
    keep = tracking_window(log, info)
    speed = float(np.abs(v_cmd[keep]).max()) if keep.any() else 0.0
    err = v[keep] - v_cmd[keep]
    rms = float(np.sqrt(np.mean(np.sum(err ** 2, axis=1)))) if keep.any() else float("nan")
    yaw_rate = _moving_mean(log["omega"][:, 2], window)
    yaw_cmd = log["yaw_rate_cmd"]
    turning = keep.any() and float(np.abs(yaw_cmd[keep]).max()) > 0
    slip = 0.0
    slide = np.linalg.norm(log["slide"][:, :, :2], axis=2)           # (T, L) horizontal sliding speed
    loaded = log["f_meas"][:, :, 2] > 1e-6
    for j in range(slide.shape[1]):
        run = 0.0
        for k in range(len(t)):
            run = run + slide[k, j] * period if loaded[k, j] else 0.0
            slip = max(slip, run)
    height = (log["com"][:, 2] - log["ground"]) / info["com_height"]
    plans = log["mpc_status"][log["mpc_status"] >= 0]
    torque = float(np.max(np.abs(log["tau"]) / np.asarray(info["tau_max"])[None, :]))
    m = {"duration_s": float(t[-1] + period), "commanded_speed_m_s": speed,
         "mean_forward_speed_m_s": float(v[keep, 0].mean()) if keep.any() else float("nan"),
         "velocity_rms_m_s": rms, "velocity_rms_share": rms / speed if speed > 0 else float("nan"),
         "min_height_share": float(height.min()), "max_slip_m": float(slip), "torque_share": torque,
         "mpc_plans": int(len(plans)), "mpc_ok_share": float(np.mean(plans == 0)) if len(plans) else float("nan"),
         "mpc_iterations_max": int(log["mpc_iterations"].max()), "max_tilt_deg": float(np.degrees(np.max(
             np.arccos(np.clip(np.cos(log["rpy"][:, 0]) * np.cos(log["rpy"][:, 1]), -1, 1)))))}
    if turning:
        e = yaw_rate[keep] - yaw_cmd[keep]
        m["yaw_rate_rms_rad_s"] = float(np.sqrt(np.mean(e ** 2)))
        m["mean_yaw_rate_rad_s"] = float(yaw_rate[keep].mean())
    return m


def check_targets(metrics: dict) -> list[dict]:
    rows = []
    for key, goal in TARGETS.items():
        value = metrics.get(key)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            rows.append({"target": key, "goal": goal, "value": value, "met": None})
            continue
        met = value >= goal if key in ("min_height_share", "mpc_ok_share") else value <= goal
        rows.append({"target": key, "goal": goal, "value": value, "met": bool(met)})
    return rows


def format_summary(outcome: str, message: str, metrics: dict, targets: list[dict]) -> str:
    lines = [f"{outcome}: {message}"]
    if metrics:
        lines.append(f"  speed {metrics['mean_forward_speed_m_s']:.3f} m/s of {metrics['commanded_speed_m_s']:.3f} "
                     f"(RMS error {100 * metrics['velocity_rms_share']:.1f} % of the command), lowest CoM "
                     f"{100 * metrics['min_height_share']:.0f} % of the stand height, slip {100 * metrics['max_slip_m']:.2f} cm, "
                     f"torques up to {100 * metrics['torque_share']:.0f} % of the limits, MPC HX_OK in "
                     f"{100 * metrics['mpc_ok_share']:.2f} % of {metrics['mpc_plans']} plans")
        if "mean_yaw_rate_rad_s" in metrics:
            lines.append(f"  yaw rate {metrics['mean_yaw_rate_rad_s']:.3f} rad/s (RMS error {metrics['yaw_rate_rms_rad_s']:.3f})")
    for row in targets:
        mark = {True: "ok  ", False: "MISS", None: "n/a "}[row["met"]]
        value = "n/a" if row["value"] is None else f"{row['value']:.4g}"
        lines.append(f"  [{mark}] {row['target']}: {value} (goal {'>=' if row['target'] in ('min_height_share', 'mpc_ok_share') else '<='} {row['goal']:g})")
    return "\n".join(lines)
