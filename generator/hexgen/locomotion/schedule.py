"""Which feet are down when: a dynamic gait's phase-offset schedule (hexgen.locomotion.gait.Gait) switched on and off
by the scenario's commands. The gait's clock restarts at every start; at a stop a foot in stance stays down and
a foot in swing finishes its swing (lands when its phase would have wrapped), then stays down."""

from __future__ import annotations

import math

import numpy as np

from .gait import Gait


class ContactSchedule:
    """intervals: ((t_on, t_off), ...) when the gait runs (t_off = inf for the last); stands before, between
    and after."""

    def __init__(self, gait: Gait, intervals):
        self.gait = gait
        self.intervals = tuple((float(a), float(b)) for a, b in intervals)
        self.legs = len(gait.offsets)

    def _interval(self, t: float):
        """The last interval that started at or before t, or None."""
        last = None
        for a, b in self.intervals:
            if a <= t:
                last = (a, b)
        return last

    def phase(self, t: float) -> np.ndarray:
        """Each foot's gait phase in [0, 1) (stance while < duty), or -1 where the foot stands down outside
        the gait; a foot finishing its swing after a stop keeps its phase."""
        iv = self._interval(t)
        out = np.full(self.legs, -1.0)
        if iv is None:
            return out
        a, b = iv
        if t < b:
            return self.gait.phase(t - a)
        at_stop = self.gait.phase(b - a)
        for j in range(self.legs):
            if at_stop[j] >= self.gait.duty:       # in swing at the stop: continues until its phase wraps
                ph = at_stop[j] + (t - b) / self.gait.period
                if ph < 1.0:
                    out[j] = ph
        return out

    def stance(self, t: float) -> np.ndarray:
        ph = self.phase(t)
        return (ph < 0) | (ph < self.gait.duty - 1e-12)

    def swing_progress(self, t: float) -> np.ndarray:
        """s in [0, 1] of each swinging foot along its swing (0 for stance feet)."""
        ph = self.phase(t)
        s = (ph - self.gait.duty) / (1.0 - self.gait.duty)
        return np.where(self.stance(t), 0.0, np.clip(s, 0.0, 1.0))

    def plan(self, t0: float, steps: int, dt: float) -> np.ndarray:
        """(steps, legs) bool: stance at the middle of each of `steps` intervals of dt from t0 (a foot's force is
        an unknown of step k only if the foot is down through it)."""
        return np.array([self.stance(t0 + (k + 0.5) * dt) for k in range(steps)])


def gait_intervals(stand_time: float, commands) -> tuple[tuple[float, float], ...]:
    """The times the gait runs: from stand_time while the commands do not say stand."""
    out, start = [], None
    moments = [(max(c.at, stand_time), c.stand) for c in commands]
    if not moments or moments[0][0] > stand_time:
        moments.insert(0, (stand_time, True))
    for at, stand in moments:
        if not stand and start is None:
            start = at
        elif stand and start is not None:
            if at > start:
                out.append((start, at))
            start = None
    if start is not None:
        out.append((start, math.inf))
    return tuple(out)
