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
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..description import DescriptionError


MIN_RATE, MAX_RATE = 50.0, 1e5   # Hz: what a bench log of joint torques is sampled at
MAX_TORQUE = 1e5                 # N*m: beyond any joint a description can have (its torque_max range)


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
    for key in ("t", "q", "qd", "tau", "current"):
        if key in arrays and np.asarray(arrays[key]).dtype.kind not in "fiu":
            raise LogError(src, key, f"holds {np.asarray(arrays[key]).dtype} values, not real numbers",
                           "save real floating-point arrays (t in s, q in rad, tau in N*m)")
    t = np.asarray(arrays["t"], float).reshape(-1)
    if len(t) < 2:
        raise LogError(src, "t", f"only {len(t)} sample{'s' if len(t) != 1 else ''}",
                       "log the whole excitation (a few thousand samples: --plan-excitation's period is 10 s)")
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
    for key in ("t", "q", "qd", "tau"):   # before the order check: a NaN time stamp is not "out of order"
        if key in arrays and not np.all(np.isfinite(np.asarray(arrays[key], float))):
            bad = np.argwhere(~np.isfinite(np.asarray(arrays[key], float)))[0]
            raise LogError(src, key, f"NaN or infinite value at sample {bad[0]}", "drop or repair those samples")
    biggest = float(np.abs(np.asarray(arrays["tau"], float)).max())
    if biggest > MAX_TORQUE:
        raise LogError(src, "tau", f"torques up to {biggest:.3g} N*m: no robot joint of hexgen's range has those",
                       "log the torques in N*m (or the currents with --torque-constant)")
    if not np.all(np.diff(t) > 0):
        where = int(np.argmax(np.diff(t) <= 0))
        raise LogError(src, "t", f"time stamps are not strictly increasing (at sample {where})",
                       "remove repeated or out-of-order samples")
    rate = (len(t) - 1) / (t[-1] - t[0])
    if not MIN_RATE <= rate <= MAX_RATE:
        raise LogError(src, "t", f"{rate:.3g} samples per second: no joint-torque log is sampled at that rate"
                       + (" (time stamps in ms or us? t must be in seconds)" if rate < MIN_RATE else
                          " (time stamps in ks? t must be in seconds)"),
                       f"write t in seconds (a bench log is {MIN_RATE:g} Hz .. {MAX_RATE:g} Hz)")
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
    try:
        with np.load(path, allow_pickle=False) as z:
            if not hasattr(z, "files"):   # a lone .npy array, not an archive of named arrays
                raise ValueError("a single array, not named arrays")
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
        what = "is empty" if path.stat().st_size == 0 else f"is not an NPZ archive of arrays ({e})"
        raise LogError(str(path), "(file)", what, "save the log with numpy.savez(path, t=..., q=..., tau=...) "
                       "(object and pickled arrays are refused)") from None
    for key in ("t", "q"):
        if key not in arrays:
            raise LogError(str(path), key, "missing from the NPZ", "save arrays t (s), q (rad) and tau (N*m)")
    if "joint_names" in arrays and [str(x) for x in arrays["joint_names"]] != names:
        raise LogError(str(path), "joint_names", "do not match the description's joints in order",
                       f"log the joints as {', '.join(names[:4])}, ...")
    return arrays


def _read_csv(path: Path, names) -> dict:
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except UnicodeDecodeError as e:
        binary = b"\0" in path.read_bytes()[:4096]
        raise LogError(str(path), "(file)", "is binary, not a CSV text (an NPZ named .csv?)" if binary else
                       f"is not UTF-8 text (byte {e.start})", "name an NPZ log .npz; save a CSV as UTF-8") from None
    except csv.Error as e:
        raise LogError(str(path), "(file)", f"is not a CSV table ({e})", "write comma-separated numbers, one row per sample") from None
    if not rows:
        raise LogError(str(path), "header", "the file is empty", "write a header row: t, q:LEG.JOINT ..., tau:LEG.JOINT ...")
    header = [h.strip() for h in rows[0]]
    index = {h: i for i, h in enumerate(header)}
    if "t" not in index:
        raise LogError(str(path), "t", "no 't' column", "name the time column t (s)")
    body = [(k + 2, row) for k, row in enumerate(rows[1:]) if row]
    for line, row in body:
        if len(row) != len(header):
            raise LogError(str(path), f"line {line}", f"{len(row)} values under a header of {len(header)} columns",
                           "write one value per column on every row")
    if not body:
        raise LogError(str(path), "rows", "only a header, no samples", "log the whole excitation, one row per sample")
    try:
        data = np.array([[float(x) for x in row] for _, row in body], float)
    except ValueError as e:
        raise LogError(str(path), "rows", f"a value is not a number ({e})", "write plain numbers, one row per sample") from None
    arrays = {"t": data[:, index["t"]]}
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
