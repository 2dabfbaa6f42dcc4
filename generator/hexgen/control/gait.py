"""The alternating tripod gait with the paper's three phases per step.

Every step has a six-support phase, during which the load moves off the tripod that lifts next
(its forces follow s(t) f_prev, s decreasing 1 -> 0: the paper's 18 -> 9 reduction), then a swing
phase on the other tripod. The tripod whose gait group comes first in the description (paper: legs
1-2-3) carries the body during the first swing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Phase:
    index: int
    kind: str                  # "six" (tripod load transfer), "swing"; phase tables: "unload", "load", "support"
    t0: float
    t1: float
    support: tuple[int, ...]   # legs on the ground
    leaving: tuple[int, ...]   # the fixed feet: six/unload: whose load goes to zero; load: whose load grows
    swinging: tuple[int, ...]  # swing: legs in the air; six: ()

    @property
    def contact_mask(self) -> int:
        return sum(1 << j for j in self.support)

    @property
    def fixed_mask(self) -> int:
        return sum(1 << j for j in self.leaving)


class GaitSchedule:
    """Phases of ``cycles`` tripod cycles over ``duration`` seconds; groups = leg indices per tripod."""

    def __init__(self, groups: tuple[tuple[int, ...], tuple[int, ...]], duration: float, cycles: int,
                 six_support_fraction: float, transfer: str = "cosine"):
        if len(groups) != 2 or not groups[0] or not groups[1]:
            raise ValueError("the tripod gait needs exactly two non-empty gait groups")
        self.groups, self.duration, self.transfer_shape = groups, duration, transfer
        step = duration / (2 * cycles)
        six = six_support_fraction * step
        everyone = tuple(sorted(groups[0] + groups[1]))
        phases = []
        for k in range(2 * cycles):
            stance, lifting = (groups[0], groups[1]) if k % 2 == 0 else (groups[1], groups[0])
            t = k * step
            phases.append(Phase(2 * k, "six", t, t + six, everyone, lifting, ()))
            phases.append(Phase(2 * k + 1, "swing", t + six, t + step, stance, (), lifting))
        self.phases = tuple(phases)
        self.step = step
        self.knots = [k * step for k in range(2 * cycles + 1)]   # body height blends between step boundaries

    def phase_at(self, t: float) -> Phase:
        k = min(max(int(t / self.step * 2) - 1, 0), len(self.phases) - 1)   # close guess, then walk
        while k > 0 and t < self.phases[k].t0:
            k -= 1
        while k < len(self.phases) - 1 and t >= self.phases[k].t1:
            k += 1
        return self.phases[k]

    def transfer(self, t: float, phase: Phase) -> float:
        """s(t) of a six-support phase, 1 at its start -> 0 at its end; 1 outside six-support phases."""
        if phase.kind != "six":
            return 1.0
        u = min(max((t - phase.t0) / (phase.t1 - phase.t0), 0.0), 1.0)
        return 0.5 * (1 + math.cos(math.pi * u)) if self.transfer_shape == "cosine" else 1.0 - u

    def stance_intervals(self, leg: int) -> list[tuple[float, float]]:
        """[(touchdown, lift-off)] of one leg, the first from t = 0, the last to the end."""
        out, start = [], 0.0
        for ph in self.phases:
            if ph.kind == "swing" and leg in ph.swinging:
                out.append((start, ph.t0))
                start = ph.t1
        out.append((start, self.duration))
        return out
