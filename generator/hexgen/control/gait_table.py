"""Gaits from a phase table: wave, ripple, crawl and custom, for any number of legs.

A phase table gives, per leg, the fraction of the cycle at which it lifts (phi) and the fraction of
the cycle it spends in the air (1 - duty factor). Around every lift-off and touchdown hexgen adds a
load-transfer window of length w, the generalisation of the paper's three phases (Sec. 4.3):
- unload, [lift - w, lift]: the leg about to lift is *fixed* at s(t) f_latched, s = (1 + cos pi u)/2
  falling 1 -> 0, f_latched its force at the window's start; the other feet take the load over;
- load, [touchdown, touchdown + w]: the leg that landed is fixed at (1 - s(t)) f_target, f_target its
  share in a free solve at the window's start; it takes its load smoothly before it is released.
So the number of loaded feet changes by one foot (or one group lifting together) at a time, and no
foot's force jumps. The tripod keeps the paper's own scheme (control/gait.py).

Standard tables (leg order from the standing foot positions: left side y > 0, rear to front by x):
- wave (McGhee 1968; Song & Waldron, *Machines That Walk*, 1989, Ch. 2): one leg at a time, left rear
  to left front, then right rear to right front; lift phases k/L, the most stable periodic gait.
- crawl (quadrupeds; McGhee & Frank 1968, "On the stability properties of quadruped creeping gaits"):
  the quadruped wave gait, sequence left hind, left fore, right hind, right fore, phases 0, 1/4, 1/2, 3/4.
- ripple (hexapods, any 2n legs; Wilson 1966, "Insect walking"): each side a rear-to-front wave with
  phases i/n, the right side half a cycle behind the left; two legs in the air at a time, duty 2/3 on six.
Each standard cycle has K lift slots of T/K; a slot's time with no foot in the air (the transfer
fraction f of the slot) is split 1/6 : 2/3 : 1/6: the last landed foot loads (w), then all feet are
loaded and the body may shift (control/stability.py; the longest part, since a fast lateral shift moves
the ZMP), then the next leg unloads (w); its swing lasts m slots minus the ground time (m = 1 wave and
crawl, 2 ripple).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .gait import Phase

STANDARD_GAITS = ("wave", "ripple", "crawl")
WINDOW_SHARE = 1 / 6   # of the all-feet-down time: the load window, and the unload window (the rest: shift)


class GaitError(ValueError):
    """A gait that does not fit the robot: names the scenario field and the fix."""

    def __init__(self, field: str, problem: str, fix: str):
        super().__init__(f"{field}: {problem}; fix: {fix}")
        self.field, self.problem, self.fix = field, problem, fix


@dataclass(frozen=True)
class PhaseTable:
    """Per leg (robot order): lift phase in [0, 1) of the cycle and swing length (fraction of the cycle);
    window = load-transfer window w (fraction of the cycle)."""
    lift: tuple[float, ...]
    swing: tuple[float, ...]
    window: float


def side_order(nominal_xy) -> tuple[list[int], list[int]]:
    """(left legs, right legs), each rear to front, from standing foot positions in the body frame."""
    left = sorted((j for j, p in enumerate(nominal_xy) if p[1] > 0), key=lambda j: nominal_xy[j][0])
    right = sorted((j for j, p in enumerate(nominal_xy) if p[1] <= 0), key=lambda j: nominal_xy[j][0])
    return left, right


def standard_table(kind: str, nominal_xy, transfer_fraction: float) -> PhaseTable:
    """The phase table of a standard gait for legs whose standing feet are at nominal_xy (body frame)."""
    L = len(nominal_xy)
    left, right = side_order(nominal_xy)
    if kind == "crawl" and L != 4:
        raise GaitError("gait.kind", f"crawl is the quadruped gait, this robot has {L} legs",
                        "use kind = \"wave\" (one leg at a time, any leg count) or a custom phase table")
    if kind in ("ripple", "crawl", "wave") and len(left) != len(right):
        raise GaitError("gait.kind", f"{kind} needs as many left legs as right legs (found {len(left)} left, "
                        f"{len(right)} right by the standing feet's y)", "use a custom phase table")
    if kind == "ripple" and L < 6:
        raise GaitError("gait.kind", f"ripple needs at least three legs a side, this robot has {L} legs",
                        "use kind = \"crawl\" or \"wave\"")
    slots = [0] * L
    if kind in ("wave", "crawl"):
        for k, j in enumerate(left + right):
            slots[j] = k
        m = 1
    else:   # ripple
        n = len(left)
        for i, (jl, jr) in enumerate(zip(left, right)):
            slots[jl] = (2 * i) % L
            slots[jr] = (2 * i + n) % L
        m = 2
    w = WINDOW_SHARE * transfer_fraction / L
    return PhaseTable(tuple(s / L for s in slots), tuple(m / L - transfer_fraction / L for _ in range(L)), w)


def custom_table(lift_by_leg: dict, leg_names, duty_factor: float, transfer_fraction: float) -> PhaseTable:
    """A user's table: lift fraction per leg name, one duty factor; windows of transfer_fraction / 6 of the
    shortest gap between distinct lift phases."""
    unknown = [k for k in lift_by_leg if k not in leg_names]
    if unknown:
        raise GaitError(f"gait.phases.{unknown[0]}", f"no leg named {unknown[0]!r}",
                        f"use the robot's leg names: {', '.join(leg_names)}")
    missing = [n for n in leg_names if n not in lift_by_leg]
    if missing:
        raise GaitError(f"gait.phases.{missing[0]}", "missing", "give every leg its lift phase (a fraction of the cycle in [0, 1))")
    lift = tuple(float(lift_by_leg[n]) % 1.0 for n in leg_names)
    distinct = sorted(set(lift))
    gaps = [b - a for a, b in zip(distinct, distinct[1:] + [distinct[0] + 1.0])]
    w = WINDOW_SHARE * transfer_fraction * min(gaps)
    return PhaseTable(lift, tuple(1.0 - duty_factor for _ in leg_names), w)


class PhaseTableSchedule:
    """Phases of ``cycles`` cycles of a phase table over ``duration`` s (same interface as GaitSchedule).

    Time: a lead-in of 5w (the body shifts, the first leg unloads), then the cycles; the run ends w after
    the last touchdown.
    Phase kinds: "unload" / "load" (a window: ``leaving`` = the fixed legs), "swing" (some leg in the air,
    nothing fixed) and "support" (all feet down and loaded: the body may shift)."""

    def __init__(self, table: PhaseTable, duration: float, cycles: int, leg_names, transfer: str = "cosine",
                 min_support: int = 3):
        L = len(table.lift)
        self.transfer_shape, self.duration = transfer, duration
        w = table.window
        if min(table.swing) <= 0:
            raise GaitError("gait.transfer_fraction", "the load-transfer windows leave no time to swing",
                            "lower gait.transfer_fraction (or, for a custom table, lower gait.duty_factor)")
        lead = 5 * w
        end_fraction = lead + (cycles - 1) + max(p + s for p, s in zip(table.lift, table.swing)) + w
        T = duration / end_fraction
        swings = [[((lead + c + table.lift[j]) * T, (lead + c + table.lift[j] + table.swing[j]) * T)
                   for c in range(cycles)] for j in range(L)]
        windows = []   # (t0, t1, mode, legs)
        for j in range(L):
            for a, b in swings[j]:
                windows += [(a - w * T, a, "unload", j), (b, b + w * T, "load", j)]
        for j in range(L):   # a leg's own swings must not overlap (duty factor too low for the cycle)
            for (a0, b0), (a1, _) in zip(swings[j], swings[j][1:]):
                if a1 - b0 < 2 * w * T - 1e-12:
                    raise GaitError("gait.duty_factor", f"leg {leg_names[j]} lands too late to load and unload "
                                    "before it lifts again", "raise gait.duty_factor or lower gait.transfer_fraction")
        groups: dict = {}
        for t0, t1, mode, j in windows:
            groups.setdefault((round(t0, 12), round(t1, 12), mode), []).append(j)
        spans = sorted((k[0], k[1], k[2], tuple(sorted(v))) for k, v in groups.items())
        for (a0, a1, m0, l0), (b0, b1, m1, l1) in zip(spans, spans[1:]):
            if b0 < a1 - 1e-12:
                raise GaitError("gait.transfer_fraction",
                                f"the {m0} window of {'/'.join(leg_names[j] for j in l0)} overlaps the {m1} window of "
                                f"{'/'.join(leg_names[j] for j in l1)}",
                                "lower gait.transfer_fraction, or spread the lift phases of a custom table")
        cuts = sorted({0.0, duration} | {round(x, 12) for s in spans for x in s[:2]}
                      | {round(x, 12) for sw in swings for ab in sw for x in ab})
        cuts = [c for c in cuts if 0.0 <= c <= duration]
        phases = []
        for t0, t1 in zip(cuts, cuts[1:]):
            if t1 - t0 < 1e-9:
                continue
            mid = 0.5 * (t0 + t1)
            swinging = tuple(j for j in range(L) if any(a <= mid < b for a, b in swings[j]))
            support = tuple(j for j in range(L) if j not in swinging)
            win = [s for s in spans if s[0] <= mid < s[1]]
            mode, fixed = (win[0][2], win[0][3]) if win else ("", ())
            loaded = len(support) - (len(fixed) if mode == "unload" else 0)
            if loaded < min_support:
                raise GaitError("gait.duty_factor" if not swinging or len(support) < min_support else "gait.transfer_fraction",
                                f"at t = {t0:.2f} s only {loaded} feet carry the body "
                                f"({', '.join(leg_names[j] for j in swinging)} in the air)",
                                f"keep at least {min_support} feet down for a statically stable gait: raise gait.duty_factor "
                                "or spread the lift phases")
            kind = mode or ("swing" if swinging else "support")
            phases.append(Phase(len(phases), kind, t0, t1, support, fixed, swinging))
        self.phases = tuple(phases)
        self.swings = swings
        self.knots = sorted({0.0, duration} | {a - w * T for sw in swings for a, _ in sw})

    def phase_at(self, t: float) -> Phase:
        lo, hi = 0, len(self.phases) - 1
        while lo < hi:   # the last phase whose start is <= t
            mid = (lo + hi + 1) // 2
            if self.phases[mid].t0 <= t:
                lo = mid
            else:
                hi = mid - 1
        return self.phases[lo]

    def transfer(self, t: float, phase: Phase) -> float:
        """Weight of the fixed legs' latched force: s(t) falling 1 -> 0 when unloading, 1 - s(t) when
        loading; 1 in the other phases (nothing fixed)."""
        if phase.kind not in ("unload", "load"):
            return 1.0
        u = min(max((t - phase.t0) / (phase.t1 - phase.t0), 0.0), 1.0)
        s = 0.5 * (1 + math.cos(math.pi * u)) if self.transfer_shape == "cosine" else 1.0 - u
        return s if phase.kind == "unload" else 1.0 - s

    def stance_intervals(self, leg: int) -> list[tuple[float, float]]:
        out, start = [], 0.0
        for a, b in self.swings[leg]:
            out.append((start, a))
            start = b
        out.append((start, self.duration))
        return out
