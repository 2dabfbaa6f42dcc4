"""Reading a log for identification, with the checks that keep a bad one from being fitted.

Formats (documented in docs/identification.md):
  NPZ  arrays  t (T,) s;  q (T, N) rad;  tau (T, N) N*m  -- or current (T, N) A with --torque-constant;
       optional qd (T, N) rad/s and joint_names (N,) "LEG.JOINT" in the description's order.
  CSV  a header row, then one row per sample:  t, q:LEG.JOINT ..., tau:LEG.JOINT ... (or current:...),
       optional qd:LEG.JOINT ...; every joint of the description once per quantity.
The leg regressor assumes the body is fixed (a bench): a log with a moving body (hexgen simulate's
walking log has body_p) is refused.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..description import DescriptionError


class LogError(DescriptionError):
    """A log that cannot be identified from: the file, the field, the problem and the fix, on one line."""


@dataclass(frozen=True)
class Log:
    t: np.ndarray          # (T,) s, strictly increasing
    q: np.ndarray          # (T, N) rad
    tau: np.ndarray        # (T, N) N*m
    qd: np.ndarray | None  # (T, N) rad/s, when logged

    @property
    def rate(self) -> float:
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))


def joint_names(robot) -> list[str]:
    return [f"{leg.name}.{jt.name}" for leg in robot.legs for jt in leg.model.joints]


def read_log(path, robot, torque_constant: float | None = None) -> Log:
    path = Path(path)
    names = joint_names(robot)
    if not path.is_file():
        raise LogError(str(path), "log", "no such file", "pass the NPZ or CSV log to identify from")
    arrays = _read_npz(path, names) if path.suffix == ".npz" else _read_csv(path, names)
    src = str(path)
    if "body_p" in arrays and np.ptp(np.asarray(arrays["body_p"], float), axis=0).max() > 1e-3:
        raise LogError(src, "body_p", "the body moves in this log (a walking log)",
                       "record the excitation on a bench: body fixed, legs in the air (see hexgen identify --plan-excitation)")
    t = np.asarray(arrays["t"], float).reshape(-1)
    for key in ("q", "qd", "tau", "current"):
        if key in arrays and np.asarray(arrays[key]).shape != (len(t), len(names)):
            raise LogError(src, key, f"has shape {np.asarray(arrays[key]).shape}, expected ({len(t)}, {len(names)})",
                           f"log one column per joint of the description ({', '.join(names[:3])}, ...)")
    if "tau" not in arrays:
        if "current" not in arrays:
            raise LogError(src, "tau", "missing (no torques and no motor currents)", "log the joint torques as tau")
        if torque_constant is None:
            raise LogError(src, "current", "motor currents without a torque constant",
                           "pass --torque-constant K (N*m/A, at the joint), or log the torques as tau")
        arrays["tau"] = np.asarray(arrays["current"], float) * torque_constant
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        where = int(np.argmax(np.diff(t) <= 0)) if len(t) >= 2 else 0
        raise LogError(src, "t", f"time stamps are not strictly increasing (at sample {where})",
                       "remove repeated or out-of-order samples")
    for key in ("t", "q", "qd", "tau"):
        if key in arrays and not np.all(np.isfinite(np.asarray(arrays[key], float))):
            bad = np.argwhere(~np.isfinite(np.asarray(arrays[key], float)))[0]
            raise LogError(src, key, f"NaN or infinite value at sample {bad[0]}", "drop or repair those samples")
    q = np.asarray(arrays["q"], float)
    lower = np.array([jt.lower.radians for leg in robot.legs for jt in leg.model.joints])
    upper = np.array([jt.upper.radians for leg in robot.legs for jt in leg.model.joints])
    out = (q < lower - 0.02) | (q > upper + 0.02)
    if out.any():
        k, i = np.argwhere(out)[0]
        raise LogError(src, f"q:{names[i]}", f"{np.degrees(q[k, i]):.1f} deg at t = {t[k]:.3f} s is outside the joint's "
                       f"limits [{np.degrees(lower[i]):.0f}, {np.degrees(upper[i]):.0f}] deg",
                       "check the joint order, offsets and units (rad) of the log against the description")
    qd = np.asarray(arrays["qd"], float) if "qd" in arrays else None
    return Log(t, q, np.asarray(arrays["tau"], float), qd)


def _read_npz(path: Path, names) -> dict:
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    for key in ("t", "q"):
        if key not in arrays:
            raise LogError(str(path), key, "missing from the NPZ", "save arrays t (s), q (rad) and tau (N*m)")
    if "joint_names" in arrays and [str(x) for x in arrays["joint_names"]] != names:
        raise LogError(str(path), "joint_names", "do not match the description's joints in order",
                       f"log the joints as {', '.join(names[:4])}, ...")
    return arrays


def _read_csv(path: Path, names) -> dict:
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise LogError(str(path), "header", "the file is empty", "write a header row: t, q:LEG.JOINT ..., tau:LEG.JOINT ...")
    header = [h.strip() for h in rows[0]]
    index = {h: i for i, h in enumerate(header)}
    if "t" not in index:
        raise LogError(str(path), "t", "no 't' column", "name the time column t (s)")
    try:
        data = np.array([[float(x) for x in row] for row in rows[1:] if row], float)
    except ValueError as e:
        raise LogError(str(path), "rows", f"a value is not a number ({e})", "write plain numbers, one row per sample") from None
    arrays = {"t": data[:, index["t"]]} if len(data) else {"t": np.zeros(0)}
    for key in ("q", "qd", "tau", "current"):
        cols = [f"{key}:{n}" for n in names]
        present = [c for c in cols if c in index]
        if not present:
            continue
        missing = [c for c in cols if c not in index]
        if missing:
            raise LogError(str(path), missing[0], "column missing", f"log every joint: {', '.join(cols[:3])}, ...")
        arrays[key] = data[:, [index[c] for c in cols]]
    if "q" not in arrays:
        raise LogError(str(path), f"q:{names[0]}", "no joint angle columns", f"name them q:{names[0]}, q:{names[1 % len(names)]}, ...")
    return arrays
