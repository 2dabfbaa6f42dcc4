"""Force-distribution rows of `hexgen verify`: the generated C against outside QP solvers.

The reference QP is assembled by hexgen.fdp.formulation from the NumPy-reference Jacobians and
solved by quadprog and DAQP (active-set, exact) and Clarabel (interior point, ~1e-10).
"""

from __future__ import annotations

import numpy as np

from ..fdp import build_qp, phase_masks, solve_reference
from .reference import LegReference

PAPER_WRENCH = np.array([-3.0, 5.0, -50.0, 0.0, 2.0, 1.0])
HX_ERR_INFEASIBLE = 8


def available() -> str | None:
    try:
        import qpsolvers
    except ImportError:
        return "qpsolvers not installed (pip install 'hexgen[verify]')"
    missing = {"quadprog", "daqp", "clarabel"} - set(qpsolvers.available_solvers)
    return f"QP solvers missing: {', '.join(sorted(missing))}" if missing else None


def fdp_scenes(robot, samples: int, seed: int):
    """Seeded instances: the paper's case in the standing posture, then random postures, wrenches, masks."""
    rng = np.random.default_rng(seed)
    refs = [LegReference(leg) for leg in robot.legs]
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs])
    tau_max = np.array([[float(j.torque_max) for j in leg.model.joints] for leg in robot.legs])
    masks = [list(range(robot.num_legs))]
    try:
        masks = [phase_masks(robot, "tripod_a")[0], phase_masks(robot, "tripod_b")[0]] + masks
    except ValueError:
        pass
    for k in range(samples):
        q = stand if k < len(masks) else stand + rng.uniform(-0.2, 0.2, stand.shape)
        foot = np.array([r.fk(qj) for r, qj in zip(refs, q)])
        J = [r.jacobian(qj) for r, qj in zip(refs, q)]
        W = PAPER_WRENCH if k < len(masks) else np.concatenate([rng.normal(0, 10, 2), [-rng.uniform(20, 80)],
                                                               rng.normal(0, 2, 3)])
        yield masks[k % len(masks)], q, foot, J, W, tau_max, float(robot.friction)


def promise_violation(contact, foot, J, wrench, mu, tau_max, f, sides: int = 4, f_min: float = 0.0) -> float:
    """Largest violation of what hx_fdp.h promises for HX_OK (no fixed feet), each constraint divided by its
    scale as the header states it (so <= HX_FDP_CHECK_TOL means kept): equilibrium, torque limits (with
    -J^T f from the given Jacobians, e.g. the NumPy reference's), friction facets and f_min against the
    problem's force scale 1 + |W force|_1 + sum |f_j|, and finiteness (inf if not)."""
    f = np.asarray(f, float).reshape(-1, 3)
    if not np.all(np.isfinite(f)):
        return float("inf")
    a = 2 * np.pi * np.arange(sides) / sides
    c, sn, ap = np.cos(a), np.sin(a), np.cos(np.pi / sides)
    s = np.asarray(wrench, float).copy()
    fs, ms = 1 + np.abs(s[:3]).sum(), 1 + np.abs(s[3:]).sum()
    worst = 0.0
    for j in contact:
        fn = float(np.linalg.norm(f[j]))
        s[:3] += f[j]
        s[3:] += np.cross(foot[j], f[j])
        fs, ms = fs + fn, ms + float(np.linalg.norm(foot[j])) * fn
        tm = np.asarray(tau_max[j], float)
        excess = np.abs(-np.asarray(J[j]).T @ f[j]) - tm
        worst = max(worst, float(np.max(excess / (1 + tm + np.linalg.norm(J[j], axis=0) * fn))))
    for j in contact:   # fs is complete now
        worst = max(worst, (f_min - f[j][2]) / (fs + f_min))
        worst = max(worst, float(np.max(c * f[j][0] + sn * f[j][1] - mu * ap * f[j][2])) / ((1 + mu) * fs))
    return max(worst, float(np.max(np.abs(s[:3]))) / fs, float(np.max(np.abs(s[3:]))) / ms)


def check_fdp(robot, lib, samples: int, seed: int, make_result, accumulator):
    if lib.num_legs < 3:
        return []
    why = available()
    names = [("quadprog", 1e-8), ("daqp", 1e-8), ("clarabel", 1e-7)]
    if why:
        return [make_result("fdp", f"{s} (same QP)", why, tol) for s, tol in names]
    accs = {s: accumulator("fdp", f"{s} (same QP)", tol) for s, tol in names}
    feas = accumulator("fdp", "infeasible iff quadprog finds none", 0.5)
    # HX_OK's promise, checked on every OK answer with the NumPy Jacobians (the header's tolerance)
    promise = accumulator("fdp", "OK => constraints hold (NumPy J)", 1e-4 if lib.precision == "float" else 1e-9)
    promise.floor = 1.0   # the violation is already relative to each constraint's scale
    for contact, q, foot, J, W, tau_max, mu in fdp_scenes(robot, samples, seed):
        res = lib.fdp_solve(contact, foot, q.reshape(-1), W, mu)
        if res.status == 0:
            promise.add(max(promise_violation(contact, foot, J, W, mu, tau_max, res.f), 0.0), 0.0)
        qp = build_qp(contact, foot, J, W, mu, tau_max)
        for solver, acc in accs.items():
            try:
                x = solve_reference(qp, solver)
            except ValueError:
                x = None
            if solver == "quadprog":
                feas.add(float((x is None) != (res.status == HX_ERR_INFEASIBLE)), 0.0)
            if x is not None and res.status == 0:
                acc.add(res.f, qp.forces(x))
    return [a.r for a in accs.values()] + [feas.r, promise.r]
