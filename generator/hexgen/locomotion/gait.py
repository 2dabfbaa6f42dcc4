"""Dynamic gaits: a phase-offset scheduler, the Raibert foothold and the swing trajectory.

A gait is a period T (s), a duty factor D (the share of the period a foot is on the ground) and each
foot's phase offset o_i in [0, 1): foot i is in stance while frac(t / T - o_i) < D, so it touches down at
t = (o_i + k) T. Trot: diagonal pairs half a period apart; pace: lateral pairs; bound: front and rear
pairs; with D < 0.5 a trot or bound has flight phases (no foot down). Foot order is the description's
legs; which is front or left is read from where the feet stand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gait:
    name: str
    period: float              # s
    duty: float                # share of the period in stance, (0, 1]
    offsets: tuple[float, ...]  # per foot, in [0, 1)

    def __post_init__(self):
        if not (self.period > 0 and 0 < self.duty <= 1 and all(0 <= o < 1 for o in self.offsets)):
            raise ValueError(f"gait {self.name!r}: need period > 0, 0 < duty <= 1 and offsets in [0, 1)")

    def phase(self, t: float) -> np.ndarray:
        """Each foot's phase in [0, 1): stance while < duty, then swing."""
        return np.mod(t / self.period - np.asarray(self.offsets), 1.0)

    def stance(self, t: float) -> np.ndarray:
        return self.phase(t) < self.duty - 1e-12

    def schedule(self, t0: float, steps: int, dt: float) -> np.ndarray:
        """(steps, feet) bool: stance at the middle of each of `steps` intervals of dt from t0 (what the
        horizon QP takes: a foot's force is free during step k only if it is down through it)."""
        return np.array([self.stance(t0 + (k + 0.5) * dt) for k in range(steps)])

    def stance_time(self) -> float:
        return self.duty * self.period

    def swing_time(self) -> float:
        return (1 - self.duty) * self.period


def quadruped_gait(name: str, feet_body, period: float = 0.3, duty: float | None = None) -> Gait:
    """stand, trot, pace or bound for a quadruped, its legs told apart by where their feet stand (body
    frame: x > 0 front, y > 0 left), whatever the legs are called."""
    feet = np.asarray(feet_body, float).reshape(-1, 3)
    if len(feet) != 4:
        raise ValueError(f"gait {name!r}: a quadruped's gait needs 4 feet, not {len(feet)}")
    front, left = feet[:, 0] > np.median(feet[:, 0]), feet[:, 1] > np.median(feet[:, 1])
    if front.sum() != 2 or left.sum() != 2:
        raise ValueError(f"gait {name!r}: the feet do not stand two in front and two on the left")
    if name == "stand":
        return Gait("stand", period, 1.0, (0.0,) * 4)
    if name == "trot":
        offsets = tuple(0.0 if f == lft else 0.5 for f, lft in zip(front, left))      # front-left with rear-right
    elif name == "pace":
        offsets = tuple(0.0 if lft else 0.5 for lft in left)
    elif name == "bound":
        offsets = tuple(0.0 if f else 0.5 for f in front)
    else:
        raise ValueError(f"unknown gait {name!r}: use stand, trot, pace or bound")
    return Gait(name, period, 0.5 if duty is None else duty, offsets)


def raibert_foothold(hip_world, v_world, v_command_world, stance_time: float, height: float, gravity: float = 9.81,
                     k_capture: float = 1.0) -> np.ndarray:
    """Where a swing foot lands (world, on the ground z = 0): under its hip at mid-stance (the hip moves
    v * stance_time / 2 ahead), plus the capture-point term sqrt(h / g) (v - v_command) that steps into a
    push (Raibert 1986; the linear inverted pendulum's capture point)."""
    hip, v, vc = (np.asarray(a, float) for a in (hip_world, v_world, v_command_world))
    p = hip[:2] + v[:2] * stance_time / 2 + k_capture * np.sqrt(height / gravity) * (v[:2] - vc[:2])
    return np.array([p[0], p[1], 0.0])


def swing_point(start, end, s: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Foot position and its derivative with respect to s in [0, 1] along a swing from `start` to `end`:
    horizontal by the smooth step 3s^2 - 2s^3 (zero velocity at both ends), vertical a lift of `height`
    as 16 s^2 (1 - s)^2 on top of the straight line (zero vertical velocity at lift-off and touch-down)."""
    s = float(np.clip(s, 0.0, 1.0))
    a, b = np.asarray(start, float), np.asarray(end, float)
    h, dh = 3 * s * s - 2 * s ** 3, 6 * s - 6 * s * s
    lift, dlift = 16 * s * s * (1 - s) ** 2, 32 * s * (1 - s) ** 2 - 32 * s * s * (1 - s)
    p = a + (b - a) * h
    dp = (b - a) * dh
    p[2] = a[2] + (b[2] - a[2]) * s + height * lift
    dp[2] = (b[2] - a[2]) + height * dlift
    return p, dp
