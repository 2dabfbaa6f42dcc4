"""Kinetic energy of a leg (paper Eq. 20-26) and the inertia matrix from its coefficients (Sec. 3.2.4).

Link velocities are linear in the joint rates, so each is kept as a 3 x n matrix of q-dependent
columns (``omega_j = W_j qd``, ``V_j = U_j qd``, in frame j). The energy is then an explicit
quadratic polynomial in qd, and M_ii is the coefficient of qd_i^2 / 2 and M_ij (i != j) the
coefficient of qd_i qd_j, exactly as the paper reads them off.
"""

from __future__ import annotations

import sympy as sp

from ..description.model import LegModel
from .kinematics import Chain
from .inertias import standard_inertias
from .program import Program, cross, dot


def kinetic_energy(prog: Program, model: LegModel, chain: Chain, qd, inertias=None) -> sp.Expr:
    """E = sum_j 1/2 (w^T K_j w + m_j V^T V + 2 MS_j . (V x w)) + sum_i 1/2 Ia_i qd_i^2 (fixed base).

    K_j is the inertia about the frame origin (Eq. 23), V_j the origin velocity (Eq. 26). inertias: as in
    symbolic/newton_euler.py's newton_euler.
    """
    n = model.dof
    inertias = standard_inertias(model) if inertias is None else inertias
    W = sp.zeros(3, n)   # angular velocity columns, base frame is fixed
    U = sp.zeros(3, n)   # origin linear velocity columns
    energy = 0
    qd_vec = sp.Matrix(qd)
    for j in range(n):
        A, P = chain.rel_R[j].T, chain.rel_p[j]
        cols_u = [prog.let_matrix(A * (U[:, k] + cross(W[:, k], P))) for k in range(n)]
        cols_w = [prog.let_matrix(A * W[:, k]) for k in range(n)]
        cols_w[j] = cols_w[j] + sp.Matrix([0, 0, 1])
        U, W = sp.Matrix.hstack(*cols_u), sp.Matrix.hstack(*cols_w)
        w, v = W * qd_vec, U * qd_vec
        K, ms, m = inertias[j].inertia, inertias[j].first_moment, inertias[j].mass
        energy += sp.Rational(1, 2) * ((w.T * K * w)[0] + m * dot(v, v) + 2 * dot(ms, cross(v, w)))
    for i in range(n):
        energy += sp.Rational(1, 2) * inertias[i].rotor * qd[i] ** 2
    return energy


def mass_matrix_from_energy(energy: sp.Expr, qd) -> sp.Matrix:
    """Read M off the energy polynomial: M_ii = 2 coeff(qd_i^2), M_ij = coeff(qd_i qd_j)."""
    poly = sp.Poly(sp.expand(energy), *qd)
    n = len(qd)
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            exps = [0] * n
            exps[i] += 1
            exps[j] += 1
            c = poly.coeff_monomial(tuple(exps))
            M[i, j] = 2 * c if i == j else c
            M[j, i] = M[i, j]
    return M


def ldl_solve(prog: Program, M: sp.Matrix, b: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
    """Solve M x = b for symmetric positive definite M by LDL^T; returns (x, pivots D).

    Exact zeros of M (e.g. the paper leg's M12 = M13 = 0, found symbolically) stay zeros of L, so a
    block structure costs nothing. (Multiplying by each pivot's reciprocal instead of dividing saves
    nothing here: CasADi folds x * (1/d) back into x / d.)"""
    n = M.shape[0]
    L = sp.eye(n)
    D = [None] * n
    for j in range(n):
        D[j] = prog.let(M[j, j] - sum(L[j, k] ** 2 * D[k] for k in range(j)))
        for i in range(j + 1, n):
            L[i, j] = prog.let((M[i, j] - sum(L[i, k] * L[j, k] * D[k] for k in range(j))) / D[j])
    y = [None] * n
    for i in range(n):
        y[i] = prog.let(b[i] - sum(L[i, k] * y[k] for k in range(i)))
    x = [None] * n
    for i in range(n - 1, -1, -1):
        x[i] = prog.let(y[i] / D[i] - sum(L[k, i] * x[k] for k in range(i + 1, n)))
    return sp.Matrix(x), sp.Matrix(D)
