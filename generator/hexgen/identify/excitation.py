"""Exciting trajectories: a finite Fourier series per joint (Swevers et al. 1997), periodic, within the
joint limits and a rate limit, with coefficients that minimise the condition number of the observation
matrix of the base regressor (columns scaled to unit norm, so that the units do not weigh in; columns that
no motion excites under the given gravity, e.g. MX1 and MY1 of a leg whose first axis is vertical, left out)
while keeping its smallest singular value with the columns weighted by the prior's parameter sizes large:
a well-conditioned but tiny motion would drown in sensor noise.

    q_i(t) = c_i + sum_{l=1..H} ( a_il sin(l w t) - b_il cos(l w t) ) / (l w),   w = 2 pi / period
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

HARMONICS = 4
LIMIT_MARGIN = 0.1   # rad kept inside each joint limit
DEFAULT_RATE = 6.0   # rad/s when the description gives no joint velocity limit


@dataclass(frozen=True)
class Excitation:
    period: float        # s
    centre: np.ndarray   # (n,) rad
    a: np.ndarray        # (n, H) rad/s
    b: np.ndarray        # (n, H) rad/s

    def at(self, t):
        """(q, qd, qdd), each (len(t), n), at the times t (s)."""
        t = np.atleast_1d(np.asarray(t, float))[:, None, None]
        w = 2 * np.pi / self.period
        lw = w * np.arange(1, self.a.shape[1] + 1)[None, None, :]
        s, c = np.sin(lw * t), np.cos(lw * t)
        q = self.centre[None, :] + ((self.a * s - self.b * c) / lw).sum(-1)
        qd = (self.a * c + self.b * s).sum(-1)
        qdd = (lw * (-self.a * s + self.b * c)).sum(-1)
        return q, qd, qdd


def _unpack(x, n, centre, period):
    a, b = x.reshape(2, n, -1)
    return Excitation(period, centre, a, b)


def plan_excitation(regressor, lower, upper, rate_max=None, period: float = 10.0, samples: int = 80,
                    seed: int = 0, restarts: int = 2, g=(0.0, 0.0, -9.81), maxiter: int = 1500,
                    sizes=None) -> tuple[Excitation, float]:
    """(trajectory, condition number) for one leg.

    regressor(q, qd, qdd, g) -> Y_b (n x nb); lower, upper: joint limits (rad); rate_max: per joint (rad/s).
    sizes: the prior's base parameters' magnitudes (weights of the excitation term), or None.
    The limits are kept by a penalty on a dense time grid; the result is checked on a finer one."""
    lower, upper = np.asarray(lower, float) + LIMIT_MARGIN, np.asarray(upper, float) - LIMIT_MARGIN
    n = len(lower)
    rate = np.full(n, DEFAULT_RATE) if rate_max is None else np.minimum(np.asarray(rate_max, float), DEFAULT_RATE)
    centre = 0.5 * (lower + upper)
    t = np.linspace(0, period, samples, endpoint=False)
    g = np.asarray(g, float)
    # columns no motion can excite under this gravity (e.g. MX1, MY1 when joint 1's axis is vertical)
    rng = np.random.default_rng(seed)
    probe = np.vstack([regressor(rng.uniform(lower, upper), rng.uniform(-1, 1, n), rng.uniform(-5, 5, n), g)
                       for _ in range(20)])
    norms = np.linalg.norm(probe, axis=0)
    observable = norms > 1e-9 * norms.max()

    weight = np.ones(norms.size) if sizes is None else np.maximum(np.abs(np.asarray(sizes, float)), 1e-6 * np.abs(sizes).max())

    def strength(W):
        """smallest singular value of W diag(sizes), observable columns: the torque (N*m) of the least excited
        relative parameter change, per row"""
        sv = np.linalg.svd((W * weight)[:, observable], compute_uv=False)
        return sv[-1] / np.sqrt(len(W))

    def condition(W):
        W = W[:, observable]
        nrm = np.linalg.norm(W, axis=0)
        if np.any(nrm < 1e-12):
            return np.inf
        sv = np.linalg.svd(W / nrm, compute_uv=False)
        return sv[0] / max(sv[-1], 1e-300)

    def cost(x):
        traj = _unpack(x, n, centre, period)
        q, qd, qdd = traj.at(t)
        over = np.maximum(q - upper, 0).sum() + np.maximum(lower - q, 0).sum() + np.maximum(np.abs(qd) - rate, 0).sum()
        W = np.vstack([regressor(q[k], qd[k], qdd[k], g) for k in range(0, samples, 2)])
        c = condition(W)
        return float((np.log(c) if np.isfinite(c) else 50.0) - 0.5 * np.log(max(strength(W), 1e-300)) + 1e3 * over)

    span = 0.5 * (upper - lower)
    best = None
    for _ in range(restarts):
        x0 = rng.normal(size=(2, n, HARMONICS)) * (0.3 * np.minimum(span, rate / 2))[None, :, None] / np.sqrt(HARMONICS)
        res = scipy.optimize.minimize(cost, x0.reshape(-1), method="Powell", options={"maxiter": maxiter, "xtol": 1e-3})
        if best is None or res.fun < best.fun:
            best = res
    traj = _unpack(best.x, n, centre, period)
    q, qd, _ = traj.at(np.linspace(0, period, 20 * samples))
    scale = 1.0
    excess = max(np.max((q - centre) / (upper - centre)), np.max((centre - q) / (centre - lower)), np.max(np.abs(qd) / rate))
    if excess > 1.0:   # the penalty left a small violation: shrink the motion about the centre
        scale = 1.0 / excess
        traj = Excitation(period, centre, traj.a * scale, traj.b * scale)
    qs, qds, qdds = traj.at(t)
    W = np.vstack([regressor(qs[k], qds[k], qdds[k], g) for k in range(samples)])
    return traj, float(condition(W))
