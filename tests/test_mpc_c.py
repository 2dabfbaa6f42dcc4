"""The generated convex MPC (hx_mpc.h: hx_mpc_reference, hx_mpc_setup, hx_mpc_solve), double and float,
against references that share no code with it: the stand model against the NumPy Newton-Euler and
Pinocchio's CRBA on the original URDF; the plan against the uncondensed problem (every state an unknown,
the dynamics as equalities, rows written in tests/test_mpc.py) solved by clarabel; the prediction against a
rollout of the discrete model; and the status rules on random, degenerate, extreme and non-finite inputs."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexgen.check.reference import RobotReference
from hexgen.description import load_robot
from hexgen.emit.centroidal import centroidal_model, from_block, stand_angles
from hexgen.check.mpc_reference import Command, discrete, reference_trajectory
from hexgen.toolchain.model import build_model

from conftest import QUADRUPED
from test_mpc import _uncondensed_forces

HX_OK, HX_ERR_NULL, HX_ERR_NONFINITE_INPUT, HX_ERR_INFEASIBLE, HX_ERR_BAD_PARAMETER = 0, 1, 3, 8, 9
# Float plans are within FLOAT_BUDGET * cond(H) * eps_float of the optimum (share of its largest force):
# measured 0.073 at worst over the 30 problems below (cond 9e3 .. 5e6; the force weight alone fixes the
# directions of the forces the state does not see -- the feet pushing against each other -- so the
# conditioning is 1 / force_weight's, and float cannot do better than cond * eps there).
FLOAT_BUDGET = 0.25
BASE = np.array([[0.2, 0.15, -0.28], [0.2, -0.15, -0.28], [-0.2, 0.15, -0.28], [-0.2, -0.15, -0.28]])


@pytest.fixture(scope="module")
def float_quadruped(tmp_path_factory):
    robot = load_robot(QUADRUPED)
    return build_model(robot, tmp_path_factory.mktemp("mpc_float"), precision="float")[1]


def _schedule(kind: str, N: int, rng) -> np.ndarray:
    """(N, 4) stance: trot / pace / bound pairs alternating every 2..6 steps, stand, or a trot with flight."""
    pairs = {"trot": ([0, 3], [1, 2]), "pace": ([0, 2], [1, 3]), "bound": ([0, 1], [2, 3])}
    if kind == "stand":
        return np.ones((N, 4), bool)
    half, shift = int(rng.integers(2, 7)), int(rng.integers(0, 6))
    stance = np.zeros((N, 4), bool)
    for k in range(N):
        stance[k, pairs.get(kind, pairs["trot"])[((k + shift) // half) % 2]] = True
    if kind == "flight":
        stance[int(rng.integers(0, N))] = False
    return stance


def _random_problem(rng, N=10):
    kind = ["trot", "pace", "bound", "stand", "flight"][int(rng.integers(0, 5))]
    x0 = np.concatenate([rng.uniform(-0.08, 0.08, 2), rng.uniform(-3, 3, 1), rng.uniform(-0.5, 0.5, 2),
                         rng.uniform(0.22, 0.32, 1), rng.uniform(-0.5, 0.5, 3), rng.uniform(-1, 1, 3), [-9.81]])
    cmd = Command(*rng.uniform(-1.5, 1.5, 2), rng.uniform(-1, 1), rng.uniform(0.25, 0.3))
    dt = float(rng.uniform(0.01, 0.04))
    ref = reference_trajectory(x0, cmd, N, dt)
    feet = np.array([BASE + rng.uniform(-0.03, 0.03, (4, 3)) - [cmd.vx * dt * k, 0, 0] for k in range(N)])
    weights = np.concatenate([rng.uniform(0, 50, 12), [0.0]])
    mu, sides = float(rng.uniform(0.3, 1.0)), int(rng.integers(3, 9))
    f_min, f_max = float(rng.uniform(0, 10)), float(rng.uniform(80, 400))
    force_weight = float(10 ** rng.uniform(-6, -4))
    return dict(x0=x0, x_ref=ref, stance=_schedule(kind, N, rng), feet=feet, dt=dt, weights=weights,
                force_weight=force_weight, mu=mu, f_min=f_min, f_max=f_max, sides=sides), cmd


def _plan(lib, model, p):
    return lib.mpc_plan(model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"],
                        p["mu"], p["f_min"], p["f_max"], p["sides"])


def _constraints_hold(f, p, tol):
    """Every stance foot's force in its pyramid and normal bounds within tol (N); swing feet exactly 0."""
    a = 2 * np.pi * np.arange(p["sides"]) / p["sides"]
    on = p["stance"]
    fs = f[on]
    facets = np.cos(a)[None, :] * fs[:, :1] + np.sin(a)[None, :] * fs[:, 1:2] - p["mu"] * np.cos(np.pi / p["sides"]) * fs[:, 2:]
    return (np.all(f[~on] == 0) and np.all(facets <= tol) and np.all(fs[:, 2] >= p["f_min"] - tol)
            and np.all(fs[:, 2] <= p["f_max"] + tol))


def test_the_emitted_stand_model_is_the_composite_rigid_body(paper, a1):
    """hx_mpc_stand_model (constants in hx_mpc.c) against the NumPy Newton-Euler's platform block (hexapod) and
    Pinocchio's CRBA on A1's original URDF, both at the description's stand posture."""
    import pinocchio as pin
    from hexgen.check.pinocchio_reference import PinocchioRobot
    robot, _, lib = paper
    mass, com, inertia = lib.mpc_stand_model()
    ref, q, n = RobotReference(robot), stand_angles(robot), robot.num_legs * robot.leg_dof
    block = np.column_stack([ref.inverse_dynamics(q, np.zeros(n), np.zeros(n), np.zeros(3 * robot.num_legs), np.zeros(3),
                                                  np.zeros(3), np.eye(3)[k - 3] if k >= 3 else np.zeros(3),
                                                  np.eye(3)[k] if k < 3 else np.zeros(3))[1] for k in range(6)])
    want = from_block(block, q)
    assert mass == pytest.approx(want.mass, rel=1e-12)
    assert np.abs(com - want.com).max() <= 1e-12 and np.abs(inertia - want.inertia).max() <= 1e-10 * np.abs(want.inertia).max()
    robot, _, lib = a1
    mass, com, inertia = lib.mpc_stand_model()
    p = PinocchioRobot(robot)
    q = stand_angles(robot)
    M = pin.crba(p.free, p.free.createData(), p.configuration(p.free, p.q_free, q, np.array([0, 0, 0.5, 0, 0, 0, 1.0])))
    want = from_block(np.triu(M[:6, :6]) + np.triu(M[:6, :6], 1).T, q)
    assert mass == pytest.approx(want.mass, rel=1e-12)
    assert np.abs(com - (want.com - p.body_com)).max() <= 1e-12
    assert np.abs(inertia - want.inertia).max() <= 1e-10 * np.abs(want.inertia).max()


def test_the_reference_integrates_the_command(quadruped):
    lib = quadruped[2]
    rng = np.random.default_rng(5)
    for _ in range(5):
        x0 = np.concatenate([rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6), [-9.81]])
        cmd = Command(*rng.uniform(-2, 2, 2), rng.uniform(-1.5, 1.5), rng.uniform(0.2, 0.4))
        status, ref = lib.mpc_reference(x0, (cmd.vx, cmd.vy, cmd.yaw_rate, cmd.height), 10, 0.03)
        assert status == HX_OK
        # the arc of a constant-speed turn, independently: position after k steps of the exact midpoint rule
        yaw, p = x0[2], x0[3:5].copy()
        for k in range(10):
            mid = yaw + 0.5 * cmd.yaw_rate * 0.03
            p = p + 0.03 * np.array([np.cos(mid) * cmd.vx - np.sin(mid) * cmd.vy, np.sin(mid) * cmd.vx + np.cos(mid) * cmd.vy])
            yaw += cmd.yaw_rate * 0.03
            assert np.abs(ref[k, 3:5] - p).max() <= 1e-12 and ref[k, 2] == pytest.approx(yaw, abs=1e-12)
        assert np.allclose(ref[:, 5], cmd.height) and np.allclose(ref[:, 12], -9.81) and np.all(ref[:, :2] == 0)
    for bad in ((np.nan, 0, 0, 0.3), (0, 0, np.inf, 0.3)):
        status, ref = lib.mpc_reference(np.zeros(13), bad, 10, 0.03)
        assert status == HX_ERR_NONFINITE_INPUT and np.all(ref == 0)
    assert lib.mpc_reference(np.zeros(13), (0, 0, 0, 0.3), 11, 0.03)[0] == HX_ERR_BAD_PARAMETER
    assert lib.mpc_reference(np.zeros(13), (0, 0, 0, 0.3), 10, 0.0)[0] == HX_ERR_BAD_PARAMETER


def test_the_plan_is_the_optimum_of_the_uncondensed_problem(quadruped, float_quadruped):
    """30 random horizons (trot, pace, bound, stand, flight steps; random state, command, feet, weights, mu,
    3-8 sides, normal bounds) against two references: clarabel's optimum of the uncondensed problem (within
    1e-5: clarabel's own accuracy there, measured 1.7e-6 at worst against the others), and DAQP on the
    condensed problem as hexgen.check.mpc_reference builds it in NumPy (within 1e-9). Float within its budget; the
    prediction against a rollout of the discrete model. Every plan is HX_OK: the problem is always feasible
    (f = (0, 0, f_min) is in every pyramid)."""
    import daqp
    from hexgen.check.mpc_reference import horizon_qp
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    model = (srb.mass, srb.com, srb.inertia)
    rng = np.random.default_rng(11)
    worst_clarabel = worst_double = worst_float = 0.0
    for _ in range(30):
        p, _ = _random_problem(rng)
        args = (p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"], p["mu"],
                p["f_min"], p["f_max"], p["sides"])
        uncondensed = _uncondensed_forces(srb, *args)
        qp = horizon_qp(srb, *args)
        U, _, flag, _ = daqp.solve(qp.H, qp.g, qp.C, np.full(len(qp.d), 1e30), qp.d, np.zeros(len(qp.d), dtype=np.int32))
        assert flag == 1
        want = qp.forces(U, 4)
        scale = np.abs(want).max()
        got = _plan(lib, model, p)
        assert got.status == HX_OK, lib.status_string(got.status)
        worst_clarabel = max(worst_clarabel, np.abs(got.horizon - uncondensed).max() / scale)
        worst_double = max(worst_double, np.abs(got.horizon - want).max() / scale)
        assert _constraints_hold(got.horizon, p, 1e-9 * p["f_max"])
        assert np.array_equal(got.f, got.horizon[0])
        x, roll = p["x0"].copy(), []
        for k in range(len(want)):
            on = p["stance"][k]
            Ad, Bd = discrete(p["x_ref"][k, 2], srb.mass, srb.inertia, p["feet"][k][on], p["dt"])
            x = Ad @ x + Bd @ got.horizon[k][on].reshape(-1)
            roll.append(x)
        assert np.abs(got.predicted - np.array(roll)).max() <= 1e-9 * (1 + np.abs(roll).max())
        low = _plan(float_quadruped, model, p)
        assert low.status == HX_OK, float_quadruped.status_string(low.status)
        budget = FLOAT_BUDGET * np.linalg.cond(qp.H) * float(np.finfo(np.float32).eps) + 1e-5
        worst_float = max(worst_float, np.abs(low.horizon - want).max() / scale / budget)
        assert _constraints_hold(low.horizon, p, 2e-3 * (1 + p["mu"]) * p["f_max"])
    assert worst_clarabel <= 1e-5, worst_clarabel
    assert worst_double <= 1e-9, worst_double
    assert worst_float <= 1.0, worst_float


def test_degenerate_horizons(quadruped):
    """No foot down anywhere (no unknowns): HX_OK and zero forces; no weight on the state: the least force,
    f = (0, 0, f_min) on every stance foot."""
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    model = (srb.mass, srb.com, srb.inertia)
    p, _ = _random_problem(np.random.default_rng(3))
    air = dict(p, stance=np.zeros((10, 4), bool))
    r = _plan(lib, model, air)
    assert r.status == HX_OK and r.unknowns == 0 and np.all(r.horizon == 0)
    # free fall: the prediction is the ballistic flight
    assert r.predicted[-1][11] == pytest.approx(p["x0"][11] - 9.81 * 10 * p["dt"], abs=1e-12)
    lazy = dict(p, weights=np.zeros(13), f_min=7.0)
    r = _plan(lib, model, lazy)
    assert r.status == HX_OK
    on = lazy["stance"]
    assert np.allclose(r.horizon[on], [0, 0, 7.0], atol=1e-9)


def _raw_solve_status(lib) -> int:
    out = lib._mpc_output()
    return lib._lib.hx_mpc_solve(lib._mpc_work, ctypes.byref(out)), out


def test_bad_input_is_refused_and_the_outputs_zeroed(quadruped):
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    model = (srb.mass, srb.com, srb.inertia)
    p, _ = _random_problem(np.random.default_rng(4))
    p["stance"] = _schedule("trot", 10, np.random.default_rng(4))
    assert _plan(lib, model, p).status == HX_OK
    for key in ("x0", "x_ref", "weights"):
        for bad in (np.nan, np.inf, -np.inf):
            q = dict(p, **{key: p[key].copy()})
            q[key].flat[1] = bad
            r = _plan(lib, model, q)
            assert r.status == HX_ERR_NONFINITE_INPUT and np.all(r.horizon == 0) and np.all(r.f == 0)
            status, out = _raw_solve_status(lib)        # a refused setup leaves nothing to solve
            assert status == HX_ERR_BAD_PARAMETER and all(v == 0 for v in out.f)
    k, i = np.argwhere(p["stance"])[0]
    q = dict(p, feet=p["feet"].copy())
    q["feet"][k, i, 0] = np.nan
    assert _plan(lib, model, q).status == HX_ERR_NONFINITE_INPUT
    k, i = np.argwhere(~p["stance"])[0]
    q["feet"] = p["feet"].copy()
    q["feet"][k, i, 0] = np.nan                          # a swing foot's position is not read
    assert _plan(lib, model, q).status == HX_OK
    for bad_model in ((np.nan, srb.com, srb.inertia), (0.0, srb.com, srb.inertia), (-1.0, srb.com, srb.inertia),
                      (srb.mass, srb.com, -srb.inertia), (srb.mass, srb.com, srb.inertia + [[0, 1, 0], [0, 0, 0], [0, 0, 0]]),
                      (srb.mass, srb.com, np.diag([1.0, 1.0, 0.0]))):
        assert _plan(lib, bad_model, p).status in (HX_ERR_NONFINITE_INPUT, HX_ERR_BAD_PARAMETER)
    for change in ({"dt": 0.0}, {"dt": -0.01}, {"mu": 0.0}, {"mu": 1e4}, {"sides": 2}, {"sides": 9}, {"f_min": -1.0},
                   {"f_min": 50.0, "f_max": 50.0}, {"force_weight": 0.0}, {"weights": -np.ones(13)}):
        r = _plan(lib, model, dict(p, **change))
        assert r.status == HX_ERR_BAD_PARAMETER and np.all(r.horizon == 0), change
    r = lib.mpc_plan(model, p["x0"], np.zeros((11, 13)), np.ones((11, 4)), np.zeros((11, 4, 3)), 0.03, p["weights"],
                     1e-5, 0.6, 0, 100)
    assert r.status == HX_ERR_BAD_PARAMETER            # 11 steps: beyond HX_MPC_MAX_STEPS
    assert lib._lib.hx_mpc_setup(None, None, lib._mpc_work) == HX_ERR_NULL


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2 ** 31), exponent=st.integers(-30, 300), which=st.sampled_from(["x0", "feet", "f_max", "x_ref"]))
def test_extreme_inputs_never_give_a_wrong_ok(quadruped, seed, exponent, which):
    """Finite inputs scaled by 10^exponent: either an error status with zeroed outputs, or HX_OK with finite
    forces inside every constraint (the C's own check is what makes that so)."""
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    p, _ = _random_problem(np.random.default_rng(seed))
    if which == "f_max":
        p["f_max"] = p["f_min"] + 10.0 ** exponent
    else:
        p[which] = p[which] * 10.0 ** exponent
    r = _plan(lib, (srb.mass, srb.com, srb.inertia), p)
    if r.status == HX_OK:
        assert np.all(np.isfinite(r.horizon)) and np.all(np.isfinite(r.predicted))
        assert _constraints_hold(r.horizon, p, 1e-8 * (1 + p["mu"]) * p["f_max"])
    else:
        assert np.all(r.horizon == 0) and np.all(r.f == 0) and np.all(r.predicted == 0)


def test_torque_limits_through_the_stance_jacobians(quadruped):
    """With torque Jacobians the plan keeps -tau_max <= tau_offset - J_w^T f <= tau_max for every stance foot
    and step: against DAQP on the NumPy condensing with those rows written here, limits set at 60 % of what
    the plan without them asks, so that they bind (the test fails if they do not)."""
    import daqp
    from hexgen.check.mpc_reference import horizon_qp
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    model = (srb.mass, srb.com, srb.inertia)
    L, n = robot.num_legs, robot.leg_dof
    rng = np.random.default_rng(21)
    for _ in range(8):
        p, _ = _random_problem(rng)
        p["stance"] = _schedule("trot", 10, rng)
        J = rng.uniform(-0.3, 0.3, (L, 3, n))
        offset = rng.uniform(-1, 1, L * n)
        free = _plan(lib, model, p)
        assert free.status == HX_OK
        asked = np.zeros(L * n)
        for k in range(10):
            for i in range(L):
                if p["stance"][k, i]:
                    asked[n * i:n * i + n] = np.maximum(asked[n * i:n * i + n], np.abs(offset[n * i:n * i + n] - J[i].T @ free.horizon[k, i]))
        tau_max = np.maximum(0.6 * asked, 0.5)
        got = lib.mpc_plan(model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"],
                           p["mu"], p["f_min"], p["f_max"], p["sides"], torque_jacobians=J, tau_offset=offset, tau_max=tau_max)
        qp = horizon_qp(srb, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"], p["mu"],
                        p["f_min"], p["f_max"], p["sides"])
        rows, rhs = [qp.C], [qp.d]
        for b, (k, i) in enumerate(qp.blocks):
            for c in range(n):
                r = np.zeros(len(qp.g))
                r[3 * b:3 * b + 3] = J[i][:, c]
                joint = n * i + c
                rows += [r[None], -r[None]]
                rhs += [[offset[joint] - tau_max[joint]], [-offset[joint] - tau_max[joint]]]
        C, d = np.vstack(rows), np.concatenate(rhs)
        U, _, flag, _ = daqp.solve(qp.H, qp.g, C, np.full(len(d), 1e30), d, np.zeros(len(d), dtype=np.int32))
        if flag != 1:
            assert got.status != HX_OK            # infeasible limits: never a wrong HX_OK
            continue
        want = qp.forces(U, L)
        assert got.status == HX_OK, lib.status_string(got.status)
        assert np.abs(got.horizon - want).max() <= 1e-8 * np.abs(want).max()
        slack = C @ U - d
        assert slack[len(qp.d):].min() < 1e-6 * tau_max.max()       # a torque row binds
        for k in range(10):
            for i in range(L):
                if p["stance"][k, i]:
                    tau = offset[n * i:n * i + n] - J[i].T @ got.horizon[k, i]
                    assert np.all(np.abs(tau) <= tau_max[n * i:n * i + n] * (1 + 1e-9))


def _rotation(rng):
    a, b, c = rng.uniform(-0.3, 0.3, 3)
    Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    Rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_the_legs_step_against_the_numpy_newton_euler(paper):
    """hx_mpc_legs_step: a stance leg's torque is the NumPy Newton-Euler's inverse dynamics under the planned force
    (rotated into the body frame, gravity too); a swing leg's is J^T (kp (p_d - p) + kd (v_d - v)) plus the same
    with no force, p_d and v_d from the swing trajectory written here (smooth step, 16 s^2 (1-s)^2 lift) relative to
    the moving body; torques clamped at the limits with the leg flagged. References share no code with the C."""
    from hexgen.check.reference import LegReference
    from hexgen.locomotion.gait import swing_point
    robot, _, lib = paper
    L, n = robot.num_legs, robot.leg_dof
    refs = [LegReference(leg) for leg in robot.legs]
    limits = np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])
    rng = np.random.default_rng(8)
    for _ in range(10):
        q = stand_angles(robot) + rng.uniform(-0.2, 0.2, L * n)
        qd = rng.uniform(-1, 1, L * n)
        R, p_body, v_body, w = _rotation(rng), rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)
        f = rng.uniform(-3, 3, (L, 3)) + [0, 0, 15]
        stance = rng.uniform(size=L) < 0.5
        start, end = rng.uniform(-0.5, 0.5, (L, 3)), rng.uniform(-0.5, 0.5, (L, 3))
        phase = rng.uniform(0, 1, L)
        kp, kd, T, h = 300.0, 8.0, 0.2, 0.04
        r = lib.mpc_legs_step(q, qd, R, p_body, v_body, w, f, stance, start, end, phase, T, h, kp, kd, 9.81,
                              tau_max=limits * 100)
        assert r.status == HX_OK and r.saturated_mask == 0
        g_b = R.T @ [0, 0, -9.81]
        for j in range(L):
            s = slice(n * j, n * j + n)
            if stance[j]:
                want = refs[j].inverse_dynamics(q[s], qd[s], np.zeros(n), g_b, R.T @ f[j])
            else:
                p_w, dp = swing_point(start[j], end[j], phase[j], h)
                rel = p_w - p_body
                v_des = R.T @ (dp / T - v_body - np.cross(w, rel))
                J = refs[j].jacobian(q[s])
                force = kp * (R.T @ rel - refs[j].fk(q[s])) + kd * (v_des - J @ qd[s])
                want = J.T @ force + refs[j].inverse_dynamics(q[s], qd[s], np.zeros(n), g_b, np.zeros(3))
            assert np.abs(r.tau[s] - want).max() <= 1e-9 * (1 + np.abs(want).max())
        clamped = lib.mpc_legs_step(q, qd, R, p_body, v_body, w, f * 100, stance, start, end, phase, T, h, kp, kd, 9.81)
        assert clamped.status == HX_OK and np.all(np.abs(clamped.tau) <= limits)
        assert clamped.saturated_mask != 0
    # refused inputs: zeroed outputs
    args = [q, qd, R, p_body, v_body, w, f, stance, start, end, phase, T, h, kp, kd, 9.81]
    for k, bad in ((0, np.nan), (6, np.inf), (11, 0.0), (13, -1.0), (15, 0.0)):
        a = list(args)
        a[k] = np.full_like(np.asarray(a[k], float), bad) if np.ndim(a[k]) else bad
        a[7] = np.ones(L, bool) if k == 6 else np.zeros(L, bool)   # forces are read for stance legs, swing inputs for swing legs
        res = lib.mpc_legs_step(*a)
        assert res.status != HX_OK and np.all(res.tau == 0), (k, res.status)
    # the swing point and the foothold against hexgen.locomotion.gait (NumPy)
    from hexgen.locomotion.gait import raibert_foothold
    for s in (0.0, 0.3, 0.77, 1.0, 1.5):
        status, p, dp = lib.mpc_swing_point(start[0], end[0], s, 0.05)
        want_p, want_dp = swing_point(start[0], end[0], s, 0.05)
        assert status == HX_OK and np.allclose(p, want_p, atol=1e-15) and np.allclose(dp, want_dp if s <= 1 else dp, atol=1e-14)
    status, p = lib.mpc_foothold([0.2, 0.1, 0.3], [0.5, 0.1, 0], [0.6, 0, 0], 0.15, 0.3, 9.81, 1.0, 0.0)
    assert status == HX_OK and np.allclose(p, raibert_foothold([0.2, 0.1, 0.3], [0.5, 0.1, 0], [0.6, 0, 0], 0.15, 0.3))
    assert lib.mpc_foothold([0, 0, 0], [0, 0, 0], [0, 0, 0], 0.15, -0.3)[0] == HX_ERR_BAD_PARAMETER


def test_torque_limits_no_force_can_meet_are_infeasible(quadruped):
    """f_z >= 50 N on every stance foot while a joint whose Jacobian column has a vertical part may spend 0.01 N*m:
    no force satisfies both; DAQP agrees, and hx_mpc_solve says HX_ERR_INFEASIBLE with zeroed outputs."""
    import daqp
    from hexgen.check.mpc_reference import horizon_qp
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    L, n = robot.num_legs, robot.leg_dof
    p, _ = _random_problem(np.random.default_rng(31))
    p.update(stance=_schedule("trot", 10, np.random.default_rng(31)), f_min=50.0, f_max=300.0)
    J = np.zeros((L, 3, n))
    J[:, 2, 0] = 0.2                                      # the first joint feels f_z with a 0.2 m lever
    r = lib.mpc_plan((srb.mass, srb.com, srb.inertia), p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"],
                     p["force_weight"], p["mu"], p["f_min"], p["f_max"], p["sides"], torque_jacobians=J,
                     tau_offset=np.zeros(L * n), tau_max=np.full(L * n, 0.01))
    assert r.status == HX_ERR_INFEASIBLE and np.all(r.horizon == 0) and np.all(r.f == 0)
    qp = horizon_qp(srb, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"], p["mu"],
                    p["f_min"], p["f_max"], p["sides"])
    extra = np.zeros((len(qp.blocks), len(qp.g)))
    for b in range(len(qp.blocks)):
        extra[b, 3 * b + 2] = -0.2                         # -0.2 f_z >= -0.01
    C, d = np.vstack([qp.C, extra]), np.concatenate([qp.d, np.full(len(qp.blocks), -0.01)])
    _, _, flag, _ = daqp.solve(qp.H, qp.g, C, np.full(len(d), 1e30), d, np.zeros(len(d), dtype=np.int32))
    assert flag != 1


def test_a_firmware_bound_on_the_workspace(quadruped, tmp_path):
    """Built with -DHX_MPC_MAX_BLOCKS=20 (a 10-step trot on four legs, what the firmware images use), the
    workspace is smaller, a trot plans exactly as with the default bounds, and a stand (40 stance blocks) is
    refused with HX_ERR_BAD_PARAMETER and zeroed outputs instead of overrunning the arrays."""
    from hexgen.runtime import HexgenLibrary
    from hexgen.toolchain.host import build_host
    robot, gen, lib = quadruped
    small = HexgenLibrary(build_host(gen, tmp_path / "bounded", extra_cflags="-DHX_MPC_MAX_BLOCKS=20"),
                          gen / "hexgen.json")
    assert small._lib.hx_mpc_workspace_bytes() < 0.4 * lib._lib.hx_mpc_workspace_bytes()   # H, J, R: 1/4; B: 1/2
    model = lib.mpc_stand_model()
    rng = np.random.default_rng(8)
    p, _ = _random_problem(rng)
    p["stance"] = _schedule("trot", 10, rng)
    want, got = _plan(lib, model, p), _plan(small, model, p)
    assert want.status == got.status == HX_OK and np.array_equal(want.horizon, got.horizon)
    p["stance"] = _schedule("stand", 10, rng)
    assert _plan(lib, model, p).status == HX_OK
    refused = _plan(small, model, p)
    assert refused.status == HX_ERR_BAD_PARAMETER and np.all(refused.horizon == 0) and np.all(refused.f == 0)


def _daqp_forces(srb, p, legs=4):
    import daqp
    from hexgen.check.mpc_reference import horizon_qp
    qp = horizon_qp(srb, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"], p["mu"],
                    p["f_min"], p["f_max"], p["sides"])
    U, _, flag, _ = daqp.solve(qp.H, qp.g, qp.C, np.full(len(qp.d), 1e30), qp.d, np.zeros(len(qp.d), dtype=np.int32))
    assert flag == 1
    return qp.forces(U, legs)


def test_the_warm_start_gives_the_optimum_whatever_its_guess(quadruped, float_quadruped):
    """Sequences of plans as a controller makes them (the state and feet drifting, the schedule sliding by a step
    now and then), each warm-started from the one before: every plan is DAQP's optimum on the NumPy condensing
    (1e-9, like the cold path), the guess is used in most plans (else this test would not test it), and a guess
    from an unrelated problem -- other rows per foot (torque rows), f_max so low that most rows bind, a stand --
    still gives the optimum (through repairs or the cold solve). Float: within its budget of the optimum."""
    robot, _, lib = quadruped
    srb = centroidal_model(robot)
    model = (srb.mass, srb.com, srb.inertia)
    rng = np.random.default_rng(23)
    used = plans = 0
    worst = worst_float = 0.0
    for _ in range(6):
        p, _ = _random_problem(rng)
        p["stance"] = _schedule("trot", 10, rng)
        for step in range(8):
            p = dict(p, x0=p["x0"] + np.r_[rng.normal(0, 0.005, 12), 0.0],
                     feet=p["feet"] + rng.normal(0, 0.002, p["feet"].shape))
            if step % 3 == 2:   # the horizon slides: the schedule moves by one step
                p["stance"] = np.vstack([p["stance"][1:], p["stance"][-2:-1]])
            got = _plan(lib, model, p) if step == 0 else lib.mpc_plan(
                model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"], p["mu"],
                p["f_min"], p["f_max"], p["sides"], warm_start=True)
            assert got.status == HX_OK, lib.status_string(got.status)
            want = _daqp_forces(srb, p)
            worst = max(worst, np.abs(got.horizon - want).max() / np.abs(want).max())
            plans += step > 0
            used += got.warm
            if step == 0:
                float_quadruped.mpc_plan(model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"],
                                         p["force_weight"], p["mu"], p["f_min"], p["f_max"], p["sides"])
            else:
                low = float_quadruped.mpc_plan(model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"],
                                               p["force_weight"], p["mu"], p["f_min"], p["f_max"], p["sides"], warm_start=True)
                assert low.status == HX_OK
                from hexgen.check.mpc_reference import horizon_qp
                qp = horizon_qp(srb, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"],
                                p["mu"], p["f_min"], p["f_max"], p["sides"])
                budget = FLOAT_BUDGET * np.linalg.cond(qp.H) * float(np.finfo(np.float32).eps) + 1e-5
                worst_float = max(worst_float, np.abs(low.horizon - want).max() / np.abs(want).max() / budget)
    assert worst <= 1e-9, worst
    assert worst_float <= 1.0, worst_float
    assert used >= 0.4 * plans, (used, plans)   # measured 24 of 42 (the sliding schedules defeat the rest)
    # unrelated guesses
    L, n = robot.num_legs, robot.leg_dof
    for make_guess in ("torque", "tight", "stand"):
        p, _ = _random_problem(rng)
        p["stance"] = _schedule("trot", 10, rng)
        q = dict(p)
        extra = {}
        if make_guess == "torque":
            extra = dict(torque_jacobians=rng.uniform(-0.3, 0.3, (L, 3, n)), tau_max=np.full(L * n, 50.0))
        elif make_guess == "tight":
            q = dict(p, f_min=0.0, f_max=20.0)
        else:
            q = dict(p, stance=np.ones((10, 4), bool))
        first = lib.mpc_plan(model, q["x0"], q["x_ref"], q["stance"], q["feet"], q["dt"], q["weights"], q["force_weight"],
                             q["mu"], q["f_min"], q["f_max"], q["sides"], **extra)
        assert first.status == HX_OK
        got = lib.mpc_plan(model, p["x0"], p["x_ref"], p["stance"], p["feet"], p["dt"], p["weights"], p["force_weight"],
                           p["mu"], p["f_min"], p["f_max"], p["sides"], warm_start=True)
        assert got.status == HX_OK
        want = _daqp_forces(srb, p)
        assert np.abs(got.horizon - want).max() <= 1e-9 * np.abs(want).max(), make_guess
        if make_guess == "torque":
            assert got.warm == 0      # another row layout: the guess is not even tried
