"""Numeric check of the base parameters: QR with column pivoting of a regressor that shares no code with
the symbolic one.

The regressor here comes from the NumPy Newton-Euler of check/reference.py: tau is linear in the
standard parameters, so column k is tau(pi0 + e_k) - tau(pi0), the parameters turned back into the
mass, centre of mass and inertia about it that the reference takes. Stacked over random joint states
and random gravity directions (the symbolic grouping holds for any), its rank is the number of base
parameters; the symbolic set passes when (a) its columns are independent and as many as that rank, and
(b) every standard column equals the symbolic base columns times the grouping coefficients, i.e.
W = W_b P, the same combinations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..description.model import Leg
from ..symbolic.regressor import KINDS
from .reference import LegReference

_ENTRY = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2), "ZZ": (2, 2)}


def _set_parameters(ref: LegReference, pi: np.ndarray) -> None:
    """Write standard parameters (origin inertia, first moment, mass, rotor per link) into the reference."""
    k = len(KINDS)
    for j in range(ref.n):
        p = dict(zip(KINDS, pi[k * j:k * j + k]))
        m = p["M"]
        c = np.array([p["MX"], p["MY"], p["MZ"]]) / m
        J = np.zeros((3, 3))
        for name, (r, s) in _ENTRY.items():
            J[r, s] = J[s, r] = p[name]
        ref.mass[j], ref.com[j] = m, c
        ref.inertia[j] = J - m * (c @ c * np.eye(3) - np.outer(c, c))
        ref.rotor[j] = p["IA"]


def numeric_regressor(leg: Leg, q, qd, qdd, g) -> np.ndarray:
    """n x (11 n) standard regressor of the leg (body frame, fixed body, unloaded foot), numerically."""
    ref = LegReference(leg)
    n, k = ref.n, len(KINDS)
    pi0 = np.zeros(k * n)
    pi0[[k * j + KINDS.index("M") for j in range(n)]] = 1.0   # a valid point to difference from
    pi0[[k * j + KINDS.index(s) for j in range(n) for s in ("XX", "YY", "ZZ")]] = 1.0
    _set_parameters(ref, pi0)
    tau0 = ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3))
    cols = []
    for i in range(k * n):
        pi = pi0.copy()
        pi[i] += 1.0
        _set_parameters(ref, pi)
        cols.append(ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3)) - tau0)
    return np.column_stack(cols)


@dataclass(frozen=True)
class BaseCheck:
    rank: int                  # numeric rank of the stacked standard regressor
    symbolic_count: int
    independent: bool          # the symbolic base columns have full column rank
    combination_error: float   # max |W - W_b P| / max |W|
    condition: float           # of W_b (column-scaled)

    @property
    def ok(self) -> bool:
        return self.rank == self.symbolic_count and self.independent and self.combination_error < 1e-9


def check_base_parameters(leg: Leg, base, samples: int = 60, seed: int = 0) -> BaseCheck:
    """QR with column pivoting on a random excitation stack, against the symbolic base set ``base``."""
    rng = np.random.default_rng(seed)
    n = leg.model.dof
    blocks = []
    for _ in range(samples):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, n), rng.uniform(-3, 3, n), rng.uniform(-10, 10, n)
        g = rng.normal(size=3)
        blocks.append(numeric_regressor(leg, q, qd, qdd, 9.81 * g / np.linalg.norm(g)))
    W = np.vstack(blocks)
    scale = np.abs(W).max()
    _, R, _ = scipy.linalg.qr(W / scale, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > 1e-9 * diag[0]))
    cols = [b.column for b in base.base]
    Wb = W[:, cols]
    norms = np.linalg.norm(Wb, axis=0)
    sv = np.linalg.svd(Wb / np.where(norms > 0, norms, 1.0), compute_uv=False)
    independent = bool(sv[-1] > 1e-9 * sv[0])
    P = np.array(base.coefficients())
    err = float(np.abs(W - Wb @ P).max() / scale)
    return BaseCheck(rank, len(cols), independent, err, float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf"))


def description_parameters(leg: Leg) -> np.ndarray:
    """The leg's standard parameters (KINDS order per link) from its description, converted here:
    I_O = I_c + m (|c|^2 1 - c c^T), first moment m c."""
    out = []
    for jt in leg.model.joints:
        m, c = float(jt.link.mass), np.array([float(x) for x in jt.link.com])
        I = np.array([[float(x) for x in r] for r in jt.link.inertia]) + m * (c @ c * np.eye(3) - np.outer(c, c))
        out += [I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2], *(m * c), m, float(jt.motor_inertia)]
    return np.array(out)


def numeric_base_values(leg: Leg, columns, samples: int = 40, seed: int = 0) -> np.ndarray:
    """Base parameters of the leg's description carried by the regressor columns ``columns``, by least
    squares on the numeric regressor (W_b pi_b = W pi): no use of the symbolic grouping."""
    rng = np.random.default_rng(seed)
    n = leg.model.dof
    W = np.vstack([numeric_regressor(leg, rng.uniform(-1, 1, n), rng.uniform(-3, 3, n), rng.uniform(-9, 9, n),
                                     rng.normal(size=3) * 5) for _ in range(samples)])
    return np.linalg.lstsq(W[:, list(columns)], W @ description_parameters(leg), rcond=None)[0]
