"""Static stability of a plan: support polygons, the CoG and ZMP margins, and the body sway that keeps them.

Ground plane, world frame (x, y). The support polygon of an instant is the convex hull of the feet that
carry load: the supporting feet minus those fixed in a load-transfer window (an unloading foot is on
its way to zero, a loading one starts from zero: neither may be relied on). Its margin for a point is
the signed distance to the nearest edge, positive inside (for two feet or fewer: minus the distance to
the segment or point, i.e. never stable).

ZMP for the commanded accelerations (flat-ground, point-mass approximation; the body's angular
momentum is neglected, the legs' mass is lumped into the CoG):  zmp = c - h a_xy / (g + a_z),
h the CoG height above the feet.

Sway (phase-table gaits): the body follows the nominal path plus an offset d(t) that is constant while
any foot is in the air or fixed ("holds") and moves by minimum jerk while all feet are down and loaded
("support" phases). Each hold's offset is the smallest that keeps CoG and ZMP at least ``margin`` inside
every polygon of the hold (a 2-D least-norm problem under linear inequalities, solved exactly by
enumerating the candidate vertices).
"""

from __future__ import annotations

import itertools

import numpy as np

from .trajectory import min_jerk


def convex_hull(points) -> np.ndarray:
    """Counter-clockwise hull vertices of 2-D points (Andrew's monotone chain)."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(pts) <= 2:
        return np.array(pts)

    def turn(o, a, b):   # z of (a - o) x (b - o): > 0 for a left turn
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and turn(out[-2], out[-1], p) <= 1e-15:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def edges(hull: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(inward unit normals (E, 2), offsets (E,)): inside is normals @ p - offsets >= 0."""
    a, b = hull, np.roll(hull, -1, axis=0)
    d = b - a
    n = np.stack([-d[:, 1], d[:, 0]], axis=1) / np.linalg.norm(d, axis=1, keepdims=True)   # left of a CCW edge
    return n, np.einsum("ij,ij->i", n, a)


def margin(point, hull: np.ndarray) -> float:
    """Signed distance of ``point`` to the polygon's boundary, positive inside."""
    p = np.asarray(point, float)[:2]
    if len(hull) == 0:
        return -np.inf
    if len(hull) == 1:
        return -float(np.linalg.norm(p - hull[0]))
    if len(hull) == 2:
        a, b = hull
        u = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
        return -float(np.linalg.norm(p - (a + u * (b - a))))
    n, c = edges(hull)
    inside = n @ p - c
    if inside.min() >= 0:
        return float(inside.min())
    return -float(min(np.linalg.norm(p - (a + np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1) * (b - a)))
                      for a, b in zip(hull, np.roll(hull, -1, axis=0))))


def least_norm_offset(A: np.ndarray, b: np.ndarray) -> np.ndarray | None:
    """argmin |d| subject to A d >= b (2-D), or None when infeasible. The optimum is 0, the projection of
    0 onto one constraint's line, or the crossing of two lines: all are tried, the feasible shortest wins."""
    tol = 1e-12
    tightest: dict = {}   # constraints sharing a normal (one edge sampled at many times): only the largest b binds
    for a, c in zip(A, b):
        key = (round(float(a[0]), 12), round(float(a[1]), 12))
        tightest[key] = max(tightest.get(key, -np.inf), float(c))
    A = np.array([k for k in tightest])
    b = np.array([tightest[k] for k in tightest])
    candidates = [np.zeros(2)]
    for a, c in zip(A, b):
        candidates.append(a * c / np.dot(a, a))
    for (a1, c1), (a2, c2) in itertools.combinations(zip(A, b), 2):
        M = np.array([a1, a2])
        if abs(np.linalg.det(M)) > 1e-12:
            candidates.append(np.linalg.solve(M, [c1, c2]))
    feasible = [d for d in candidates if np.all(A @ d >= b - tol)]
    return min(feasible, key=lambda d: float(np.dot(d, d))) if feasible else None


def zmp(c_xy, a, height: float, g: float) -> np.ndarray:
    return np.asarray(c_xy, float)[:2] - height * np.asarray(a, float)[:2] / (g + float(a[2]))


def loaded_legs(phase) -> tuple[int, ...]:
    """The feet a polygon may count on in this phase (support minus the fixed ones, tripod excepted:
    its 'six' phase relies on the leaving tripod until the end)."""
    if phase.kind in ("unload", "load"):
        return tuple(j for j in phase.support if j not in phase.leaving)
    return phase.support


PLAN_SLACK = 5e-4   # m planned beyond the margin: the fixed point's last step moves the legs' CoG a little


class Sway:
    """Piecewise offset d(t): holds and minimum-jerk moves; (value, rate, acceleration) in the ground plane."""

    def __init__(self, pieces):
        self.pieces = pieces   # (t0, t1, d0, d1): d0 -> d1 over [t0, t1] (d0 == d1: a hold)

    def __call__(self, t: float):
        last = len(self.pieces) - 1
        for k, (t0, t1, d0, d1) in enumerate(self.pieces):
            if t < t1 or k == last:
                s, ds, dds = min_jerk((t - t0) / (t1 - t0))
                T = t1 - t0
                return d0 + (d1 - d0) * s, (d1 - d0) * ds / T, (d1 - d0) * dds / (T * T)
        return np.zeros(2), np.zeros(2), np.zeros(2)


class StabilityError(ValueError):
    pass


def plan_sway(phases, centre, footholds_at, margin_m: float, height: float, g: float, samples: int = 9,
              iterations: int = 4) -> Sway:
    """centre(t, d) -> (CoG xy without the sway d, acceleration (3,)), the legs placed as under sway d (the
    legs' mass moves the CoG with them: a fixed point, iterated); footholds_at(leg, t) -> world xy."""
    runs, current = [], []
    for ph in phases:
        critical = ph.kind != "support"
        if current and current[0] != critical:
            runs.append(current)
            current = []
        if not current:
            current = [critical]
        current.append(ph)
    runs.append(current)
    offsets = []
    for run in runs:
        if not run[0]:
            offsets.append(None)
            continue
        d = np.zeros(2)
        for _ in range(iterations):
            A, b = [], []
            for ph in run[1:]:
                tm = 0.5 * (ph.t0 + ph.t1)
                hull = convex_hull([footholds_at(j, tm) for j in loaded_legs(ph)])
                if len(hull) < 3:
                    raise StabilityError(f"t = {ph.t0:.2f} s: fewer than three loaded feet")
                n, c = edges(hull)
                for t in np.linspace(ph.t0, ph.t1, samples):
                    p, a = centre(float(t), d)
                    for point in (p, zmp(p, a, height, g)):
                        A.append(n)
                        b.append(c + margin_m + PLAN_SLACK - n @ point)
            d = least_norm_offset(np.concatenate(A), np.concatenate(b))
            if d is None:
                break
        if d is None:
            raise StabilityError(f"between t = {run[1].t0:.2f} s and {run[-1].t1:.2f} s no body position keeps the CoG "
                                 f"and the ZMP {100 * margin_m:g} cm inside the support polygon")
        offsets.append(d)
    pieces, last = [], np.zeros(2)
    for k, run in enumerate(runs):
        t0, t1 = run[1].t0, run[-1].t1
        if offsets[k] is not None:
            pieces.append((t0, t1, offsets[k], offsets[k]))
            last = offsets[k]
        else:
            nxt = next((o for o in offsets[k + 1:] if o is not None), last)
            pieces.append((t0, t1, last, nxt))
            last = nxt
    return Sway(pieces)
