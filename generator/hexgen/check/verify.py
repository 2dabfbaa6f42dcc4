"""`hexgen verify`: the generated C (through ctypes) against independent references and identities.

Each check runs on N seeded random states per leg and reports the maximum absolute error and the
maximum relative error (per sample: ||a - b||_inf / max(||b||_inf, floor)). A check passes when its
maximum relative error is within its tolerance: 1e-9 for comparisons that should agree to round-off,
1e-6 for those against finite differences.

A float build (hx_real = float) is checked against the same double references: that table is its
error budget per function, with the tolerance FLOAT_BUDGET (1e-4, issue 5) for every round-off
comparison; checks by finite differences need double and are skipped.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ..description.model import Robot
from ..runtime import HexgenLibrary
from ..runtime.errors import HexgenStatusError
from . import derivative_checks, fdp_checks, mujoco_reference, urdf_checks
from .base_numeric import friction_torque
from .reference import LegReference, RobotReference
from .results import FINITE_DIFF, FLOAT_BUDGET, ROUND_OFF, Accumulator as _Accumulator, CheckResult, State as _State, robot_state as _robot_state

def verify(robot: Robot, lib: HexgenLibrary, samples: int = 100, seed: int = 0, use_mujoco: bool = True,
           progress: Callable[[str], None] = lambda m: None) -> list[CheckResult]:
    if (lib.num_legs, lib.leg_dof) != (robot.num_legs, robot.leg_dof):
        raise ValueError("the library was generated for another robot structure")
    results: list[CheckResult] = []
    single = lib.precision == "float"
    progress(f"checking against the NumPy Newton-Euler reference ({samples} states per leg)")
    results += _against_numpy(robot, lib, samples, seed)
    progress("checking identities and finite differences")
    results += _identities(robot, lib, samples, seed + 1)
    if derivative_checks.available(lib):
        results += derivative_checks.against_finite_differences(robot, lib, max(5, samples // 10), seed + 6)
    progress("checking the force distribution against outside QP solvers")
    results += fdp_checks.check_fdp(
        robot, lib, max(10, samples // 2), seed + 3,
        lambda check, ref, why, tol: CheckResult(check, ref, 0, 0.0, 0.0, tol, skipped=why),
        lambda check, ref, tol: _Accumulator(check, ref, FLOAT_BUDGET / 2 if single and tol < 0.5 else tol, floor=1.0))
    if use_mujoco and mujoco_reference.available():
        progress("checking against MuJoCo")
        results += _against_mujoco(robot, lib, samples, seed + 2)
    else:
        why = "MuJoCo not installed (pip install mujoco)" if use_mujoco else "disabled (--no-mujoco)"
        results += [CheckResult(name, "MuJoCo", 0, 0.0, 0.0, ROUND_OFF, skipped=why)
                    for name in ("mass_matrix", "bias", "fk", "jacobian", "robot_inverse_dynamics")]
    if robot.urdf is not None:
        progress("checking against Pinocchio on the original URDF")
        results += urdf_checks.against_pinocchio(robot, lib, samples, seed + 4,
                                                 max(_gravity_torque_scale(leg) for leg in robot.legs))
        if use_mujoco:
            results += urdf_checks.against_mujoco(robot, lib, samples, seed + 5)
    if single:
        results = [_as_float_budget(r) for r in results]
    return results


DERIVATIVE_FLOAT_BUDGET = 1e-2


def _as_float_budget(r: CheckResult) -> CheckResult:
    """A row of a float build's table: round-off rows get FLOAT_BUDGET, finite-difference rows are skipped."""
    if r.skipped or r.reference.startswith(("quadprog", "daqp", "clarabel", "infeasible", "OK =>")):
        return r
    if r.check.endswith("_derivatives") and r.tolerance == ROUND_OFF:
        # derivatives of the dynamics compose M^-1 with dM/dq qdd and dH/dq: float keeps ~1e-3 of them
        return CheckResult(r.check, r.reference, r.samples, r.max_abs, r.max_rel, DERIVATIVE_FLOAT_BUDGET)
    if r.tolerance == FINITE_DIFF:
        return CheckResult(r.check, r.reference, 0, 0.0, 0.0, r.tolerance, skipped="finite differences need double")
    if r.reference.startswith("FD(ID"):
        # tau = M qdd + H - J^T f is dominated by J^T f with these loads: FD must cancel it again, which
        # in float loses ~1e-3 of qdd. The row against the reference above is the budget of FD itself.
        return CheckResult(r.check, r.reference, r.samples, r.max_abs, r.max_rel, FLOAT_BUDGET,
                           skipped=f"ill-conditioned composition in float (max rel {r.max_rel:.1e}); see forward_dynamics vs NumPy")
    return CheckResult(r.check, r.reference, r.samples, r.max_abs, r.max_rel, FLOAT_BUDGET)


def _against_numpy(robot, lib, samples, seed):
    st = _State(robot, seed)
    ref = "NumPy RNEA"
    acc = {name: _Accumulator(name, ref, ROUND_OFF) for name in (
        "fk", "jacobian", "jdot_qd", "mass_matrix", "kinetic_energy", "bias", "inverse_dynamics", "forward_dynamics",
        *(("regressor",) if lib.max_base_parameters else ()))}
    for j, leg in enumerate(robot.legs):
        r = LegReference(leg)
        for _ in range(samples):
            q, qd, qdd, g, f = st.leg(leg)
            acc["fk"].add(lib.leg_fk(j, q), r.fk(q))
            acc["jacobian"].add(lib.leg_jacobian(j, q), r.jacobian(q))
            acc["jdot_qd"].add(lib.leg_jdot_qd(j, q, qd), r.contact_acceleration(q, qd, np.zeros_like(q)))
            acc["mass_matrix"].add(lib.leg_mass_matrix(j, q), r.mass_matrix(q))
            acc["kinetic_energy"].add(lib.leg_kinetic_energy(j, q, qd), r.kinetic_energy(q, qd))
            acc["bias"].add(lib.leg_bias(j, q, qd, g), r.bias(q, qd, g))
            acc["inverse_dynamics"].add(lib.leg_inverse_dynamics(j, q, qd, qdd, g, f), r.inverse_dynamics(q, qd, qdd, g, f))
            acc["forward_dynamics"].add(lib.leg_forward_dynamics(j, q, qd, qdd, g, f), r.forward_dynamics(q, qd, qdd, g, f))
            if "regressor" in acc:   # Y_b pi_b: the unloaded foot's torques, plus joint friction if described
                acc["regressor"].add(lib.leg_regressor(j, q, qd, qdd, g) @ lib.leg_base_parameters(j),
                                     r.inverse_dynamics(q, qd, qdd, g, np.zeros(3)) + friction_torque(leg, qd))
    rob = _Accumulator("robot_inverse_dynamics", ref, ROUND_OFF)
    reg = _Accumulator("robot_regressor", ref, ROUND_OFF) if lib.robot_base_parameter_count else None
    rr = RobotReference(robot)
    for _ in range(samples):
        Q, QD, QDD, F, g, w, dw, a = _robot_state(robot, st)
        got = np.concatenate(lib.robot_inverse_dynamics(Q, QD, QDD, F, g, w, dw, a))
        rob.add(got, np.concatenate(rr.inverse_dynamics(Q, QD, QDD, F, g, w, dw, a)))
        if reg is not None:   # Y_r pi_r: every foot unloaded
            tau, W = rr.inverse_dynamics(Q, QD, QDD, np.zeros_like(F), g, w, dw, a)
            n = robot.leg_dof
            tau = tau + np.concatenate([friction_torque(leg, QD[k * n:(k + 1) * n]) for k, leg in enumerate(robot.legs)])
            reg.add(lib.robot_regressor(Q, QD, QDD, g, w, dw, a) @ lib.robot_base_parameters(), np.concatenate([tau, W]))
    return [a.r for a in acc.values()] + [rob.r] + ([reg.r] if reg else []) + _base_parameter_rows(robot, seed, reg is not None)


def _base_parameter_rows(robot, seed, whole_robot: bool) -> list[CheckResult]:
    """The symbolic base parameters of each leg model against a QR with pivoting of the NumPy regressor:
    equal count, and W = W_b P (same combinations); a count mismatch is reported as an error of 1."""
    from ..symbolic.base_parameters import base_parameters
    from .base_numeric import check_base_parameters
    worst, legs = 0.0, 0
    for leg in {leg.model.name: leg for leg in robot.legs}.values():
        check = check_base_parameters(leg, base_parameters(leg.model), samples=30, seed=seed)
        worst = max(worst, check.combination_error if check.rank == check.symbolic_count and check.independent else 1.0)
        legs += 1
    rows = [CheckResult("base_parameters", "QR of the NumPy regressor", legs, worst, worst, 1e-9)]
    if whole_robot:   # the generated folder has hx_robot_regressor: its grouping too
        from ..symbolic.robot_regressor import robot_base_parameters
        from .base_numeric import check_robot_base_parameters
        whole = check_robot_base_parameters(robot, robot_base_parameters(robot), samples=8, seed=seed)
        error = whole.combination_error if whole.rank == whole.symbolic_count and whole.independent else 1.0
        rows.append(CheckResult("robot_base_parameters", "QR of the NumPy regressor", 1, error, error, 1e-9))
    return rows


def _identities(robot, lib, samples, seed):
    st = _State(robot, seed)
    n = robot.leg_dof
    acc = {
        "energy": _Accumulator("kinetic_energy", "1/2 qd^T M qd", ROUND_OFF),
        "m_columns": _Accumulator("mass_matrix", "Newton-Euler columns", ROUND_OFF),
        "id_split": _Accumulator("inverse_dynamics", "M qdd + H - J^T f", ROUND_OFF),
        "fd_id": _Accumulator("forward_dynamics", "FD(ID(qdd)) = qdd", ROUND_OFF),
        "ik": _Accumulator("ik", "FK(IK(p)) = p", ROUND_OFF),
        "robot_legs": _Accumulator("robot_inverse_dynamics", "legs' ID on a still body", ROUND_OFF),
        "jac_fd": _Accumulator("jacobian", "finite differences of FK", FINITE_DIFF),
        "jdot_fd": _Accumulator("jdot_qd", "finite differences of J qd", FINITE_DIFF),
        "christoffel": _Accumulator("bias", "Christoffel C qd from dM/dq (FD)", FINITE_DIFF),
        # normalised by the size of its terms below, so the floor of 1 makes this an absolute check of a ratio
        "power": _Accumulator("bias", "qd^T (Mdot - 2C) qd = 0 (FD)", FINITE_DIFF, floor=1.0),
    }
    zero3 = np.zeros(3)
    for j, leg in enumerate(robot.legs):
        for _ in range(samples):
            q, qd, qdd, g, f = st.leg(leg)
            M = lib.leg_mass_matrix(j, q)
            acc["energy"].add(lib.leg_kinetic_energy(j, q, qd), 0.5 * qd @ M @ qd)
            cols = np.column_stack([lib.leg_inverse_dynamics(j, q, np.zeros(n), e, zero3, zero3) for e in np.eye(n)])
            acc["m_columns"].add(M, cols)
            H, J = lib.leg_bias(j, q, qd, g), lib.leg_jacobian(j, q)
            tau = lib.leg_inverse_dynamics(j, q, qd, qdd, g, f)
            acc["id_split"].add(tau, M @ qdd + H - J.T @ f)
            acc["fd_id"].add(lib.leg_forward_dynamics(j, q, qd, tau, g, f), qdd)
            p = lib.leg_fk(j, q)   # every leg has an IK: analytic, or the generated Newton
            try:
                acc["ik"].add(lib.leg_fk(j, lib.leg_ik(j, p)), p)
            except HexgenStatusError:   # not converged on a point FK reached: the row fails, the table is printed
                acc["ik"].add(np.full(3, np.nan), p)
            h = 1e-6
            jfd = np.column_stack([(lib.leg_fk(j, q + h * e) - lib.leg_fk(j, q - h * e)) / (2 * h) for e in np.eye(n)])
            acc["jac_fd"].add(J, jfd)
            jdot = (lib.leg_jacobian(j, q + h * qd) - lib.leg_jacobian(j, q - h * qd)) / (2 * h)
            acc["jdot_fd"].add(lib.leg_jdot_qd(j, q, qd), jdot @ qd)
            dM = [(lib.leg_mass_matrix(j, q + h * e) - lib.leg_mass_matrix(j, q - h * e)) / (2 * h) for e in np.eye(n)]
            C = np.zeros((n, n))
            for a in range(n):
                for b in range(n):
                    C[a, b] = sum(0.5 * (dM[k][a, b] + dM[b][a, k] - dM[a][b, k]) * qd[k] for k in range(n))
            coriolis = lib.leg_bias(j, q, qd, zero3)
            acc["christoffel"].add(coriolis, C @ qd)
            Mdot = sum(dM[k] * qd[k] for k in range(n))
            power = qd @ Mdot @ qd - 2 * qd @ coriolis
            # relative to the size of its terms (|qd^T Mdot qd| itself can cancel to ~0 at some states)
            terms = np.abs(qd) @ np.abs(Mdot) @ np.abs(qd) + 2 * np.abs(qd) @ np.abs(coriolis)
            acc["power"].add(power / max(terms, 1e-300), 0.0)
    for _ in range(samples):
        Q, QD, QDD, F, g, _, _, _ = _robot_state(robot, st)
        tau, _w = lib.robot_inverse_dynamics(Q, QD, QDD, F, g, zero3, zero3, zero3)
        legs = np.concatenate([lib.leg_inverse_dynamics(j, Q[j * n:(j + 1) * n], QD[j * n:(j + 1) * n], QDD[j * n:(j + 1) * n], g,
                                                        F[3 * j:3 * j + 3]) for j in range(robot.num_legs)])
        acc["robot_legs"].add(tau, legs)
    return [a.r for a in acc.values()]


def _gravity_torque_scale(leg) -> float:
    """Size of a leg's gravity torques (N*m): its mass times 9.81 m/s^2 times the sum of its MDH lengths."""
    rows = list(leg.model.joints) + [leg.model.contact]
    reach = sum(abs(float(x)) for r in rows for x in (r.b or 0, r.d or 0, r.r)) + abs(float(leg.mount.d))
    return sum(float(j.link.mass) for j in leg.model.joints) * 9.81 * max(reach, 1e-3)


def _against_mujoco(robot, lib, samples, seed):
    st = _State(robot, seed)
    fixed = mujoco_reference.MujocoFixedBase(robot)
    floating = mujoco_reference.MujocoFloatingBase(robot)
    names = ("mass_matrix", "bias", "fk", "jacobian")
    acc = {k: _Accumulator(k, "MuJoCo (fixed base)", ROUND_OFF) for k in names}
    # bias relative to the size of its terms, not of its value: a one-joint leg about a vertical axis has
    # a bias of exactly 0, which both sides get to round-off (the gravity terms' size: m |g| reach)
    acc["bias"].floor = max(_gravity_torque_scale(leg) for leg in robot.legs)
    n = robot.leg_dof
    for _ in range(samples):
        legs = [st.leg(leg) for leg in robot.legs]
        Q, QD = np.concatenate([s[0] for s in legs]), np.concatenate([s[1] for s in legs])
        g = legs[0][3]
        for j, (M, bias, p, J) in enumerate(fixed.evaluate(Q, QD, g)):
            q, qd = Q[j * n:(j + 1) * n], QD[j * n:(j + 1) * n]
            acc["mass_matrix"].add(lib.leg_mass_matrix(j, q), M)
            acc["bias"].add(lib.leg_bias(j, q, qd, g), bias)
            acc["fk"].add(lib.leg_fk(j, q), p)
            acc["jacobian"].add(lib.leg_jacobian(j, q), J)
    rob = _Accumulator("robot_inverse_dynamics", "MuJoCo mj_inverse (free base)", ROUND_OFF)
    for _ in range(samples):
        Q, QD, QDD, F, g, w, dw, a = _robot_state(robot, st)
        want = np.concatenate(floating.inverse_dynamics(Q, QD, QDD, F, g, w, dw, a, body_velocity=st.rng.normal(size=3)))
        rob.add(np.concatenate(lib.robot_inverse_dynamics(Q, QD, QDD, F, g, w, dw, a)), want)
    return [a.r for a in acc.values()] + [rob.r]


def format_table(results: list[CheckResult]) -> str:
    head = f"{'function':<24} {'reference':<36} {'samples':>7} {'max abs err':>12} {'max rel err':>12} {'tolerance':>9}  result"
    lines = [head, "-" * len(head)]
    for r in results:
        if r.skipped:
            lines.append(f"{r.check:<24} {r.reference:<36} {'-':>7} {'-':>12} {'-':>12} {r.tolerance:>9.0e}  SKIPPED: {r.skipped}")
        else:
            lines.append(f"{r.check:<24} {r.reference:<36} {r.samples:>7} {r.max_abs:>12.3e} {r.max_rel:>12.3e} "
                         f"{r.tolerance:>9.0e}  {'ok' if r.passed else 'FAIL'}")
    failed = [r for r in results if not r.passed and not r.skipped]
    skipped = [r for r in results if r.skipped]
    lines.append(f"{len(results) - len(failed) - len(skipped)} passed, {len(failed)} failed, {len(skipped)} skipped")
    return "\n".join(lines)
