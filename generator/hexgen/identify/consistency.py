"""The physically consistent fit: standard parameters whose every link can be a rigid body.

A link's parameters (origin inertia I_O, first moment h = m c, mass m) belong to a rigid body exactly
when its pseudo-inertia matrix is positive semidefinite (Wensing, Kim & Slotine, RA-L 2017):
    J = [[Sigma, h], [h^T, m]],   Sigma = tr(I_O)/2 * 1 - I_O  (the second moment of the mass about O)
plus IA >= 0 for the rotor (here J >= a margin a millionth of the prior's size, so that the result is a
strict rigid body, as a description must be), and FV, FC >= 0 for joint friction where the model has it
(its 2 n entries follow the links' 11 each). The fit is the semidefinite program
    min |W P x - y|^2 + lam |D (x - x_prior)|^2   s.t.  J_j(x) >= 0 for every link,  IA_j >= 0
over the standard parameters x (P the base-parameter grouping, W the weighted observation matrix, D a
diagonal scale per kind); the small lam picks, among the standard parameters that fit equally well, the
ones closest to the prior (the base parameters are what the data determine). Solved with clarabel (an
interior-point conic solver, Rust, on the package index); the result is checked here (eigenvalues of
every J, and the solver's status) before anyone uses it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sparse

from ..symbolic.regressor import KINDS

_K = len(KINDS)
# entry (r, c) of the 4 x 4 pseudo-inertia as a linear form of one link's 11 parameters
_INDEX = {k: i for i, k in enumerate(KINDS)}


def pseudo_inertia_map() -> np.ndarray:
    """(4, 4, 11): J[r, c] = sum_k map[r, c, k] * p_k for one link's parameters p (KINDS order)."""
    M = np.zeros((4, 4, _K))
    XX, YY, ZZ = _INDEX["XX"], _INDEX["YY"], _INDEX["ZZ"]
    # Sigma = tr(I)/2 - I: Sigma_xx = (-XX + YY + ZZ)/2, Sigma_xy = -XY, ...
    for r, own in ((0, XX), (1, YY), (2, ZZ)):
        for k in (XX, YY, ZZ):
            M[r, r, k] = 0.5 if k != own else -0.5
    for (r, c), name in (((0, 1), "XY"), ((0, 2), "XZ"), ((1, 2), "YZ")):
        M[r, c, _INDEX[name]] = M[c, r, _INDEX[name]] = -1.0
    for r, name in ((0, "MX"), (1, "MY"), (2, "MZ")):
        M[r, 3, _INDEX[name]] = M[3, r, _INDEX[name]] = 1.0
    M[3, 3, _INDEX["M"]] = 1.0
    return M


def pseudo_inertia(p: np.ndarray) -> np.ndarray:
    return pseudo_inertia_map() @ np.asarray(p, float)


def _svec(S: np.ndarray) -> np.ndarray:
    return np.array([S[r, c] * (1.0 if r == c else np.sqrt(2.0)) for c in range(4) for r in range(c + 1)])


def _svec_rows(n_links: int, width: int):
    """Rows of A (s = -A x in clarabel's A x + s = b) for every link's PSD cone, upper triangle by columns,
    off-diagonals times sqrt 2 (clarabel's PSDTriangleConeT)."""
    M = pseudo_inertia_map()
    rows = []
    for j in range(n_links):
        for c in range(4):
            for r in range(c + 1):
                row = np.zeros(width)
                row[_K * j:_K * j + _K] = M[r, c] * (1.0 if r == c else np.sqrt(2.0))
                rows.append(-row)
    return np.array(rows)


def consistent_fit(W: np.ndarray, y: np.ndarray, P: np.ndarray, x_prior: np.ndarray, n_links: int, lam: float = 1e-6):
    """(x, status): standard parameters (KINDS order per link, then any friction), or (None, why) when no
    consistent fit was found."""
    import clarabel
    ns = P.shape[1]
    friction = ns - _K * n_links
    A = W @ P
    # scale of each standard parameter for the regularisation: the prior's magnitude, floored per kind
    floor = np.array([1e-4 if k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "IA") else 1e-3 if k.startswith("M") and k != "M" else 1e-2
                      for k in KINDS] * n_links + [1e-3] * friction)
    D = 1.0 / np.maximum(np.abs(x_prior), floor)
    weight = lam * float(np.sum(y ** 2)) / ns
    H = 2 * (A.T @ A + weight * np.diag(D ** 2))
    q = -2 * (A.T @ y + weight * D ** 2 * x_prior)
    psd = _svec_rows(n_links, ns)
    ia = np.zeros((n_links + friction, ns))   # IA_j >= 0, FV_j >= 0, FC_j >= 0
    for j in range(n_links):
        ia[j, _K * j + _INDEX["IA"]] = -1.0
    for k in range(friction):
        ia[n_links + k, _K * n_links + k] = -1.0
    A_con = sparse.csc_matrix(np.vstack([ia, psd]))
    # J_j - E_j >= 0 with a margin E_j = diag(e, e, e, e_m) a millionth of the prior's size: the result is then
    # strictly a rigid body (positive mass, principal moments > 0), as a description must be
    margins = []
    for j in range(n_links):
        Jp = pseudo_inertia(x_prior[_K * j:_K * j + _K])
        e = max(1e-6 * float(np.trace(Jp[:3, :3])), 1e-12)
        margins.append(-_svec(np.diag([e, e, e, max(1e-6 * float(Jp[3, 3]), 1e-9)])))
    b = np.concatenate([np.zeros(n_links + friction), *margins])
    cones = [clarabel.NonnegativeConeT(n_links + friction)] + [clarabel.PSDTriangleConeT(4) for _ in range(n_links)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(sparse.csc_matrix(np.triu(H)), q, A_con, b, cones, settings)
    sol = solver.solve()
    status = str(sol.status)
    if "Solved" not in status:
        return None, f"clarabel: {status}"
    x = np.array(sol.x)
    worst = min(float(np.linalg.eigvalsh(pseudo_inertia(x[_K * j:_K * j + _K])).min()) for j in range(n_links))
    scale = max(float(np.abs(x).max()), 1e-12)
    signed = [_K * j + _INDEX["IA"] for j in range(n_links)] + list(range(_K * n_links, ns))
    if worst < -1e-7 * scale or np.any(x[signed] < -1e-9 * scale):
        return None, f"the solver's answer is not consistent (least pseudo-inertia eigenvalue {worst:.2e})"
    return x, status
