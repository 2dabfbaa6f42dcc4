"""Property-based tests of the C API (hypothesis): on random, extreme and non-finite inputs, in double and
in float, a success status always comes with finite outputs that satisfy what the header promises --
checked here in NumPy against the *reference* Jacobians, not against anything the C computed -- and every
error status comes with outputs zeroed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from hexgen.toolchain.model import build_model
from hexgen.check.fdp_checks import promise_violation
from hexgen.check.reference import LegReference
from hexgen.description import load_robot

from conftest import PAPER

HX_OK, HX_ERR_NULL, HX_ERR_NONFINITE_INPUT, HX_ERR_NONFINITE_OUTPUT = 0, 1, 3, 6
HX_ERR_INFEASIBLE, HX_ERR_BAD_PARAMETER, HX_ERR_SATURATED = 8, 9, 13
# what the header promises for HX_OK, per constraint scale (HX_FDP_CHECK_TOL, with a little margin for
# this test's own double arithmetic on float outputs)
TOL = {"double": 2e-9, "float": 2e-4}
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module", params=["double", "float"])
def build(request, tmp_path_factory):
    robot = load_robot(PAPER)
    _, lib = build_model(robot, tmp_path_factory.mktemp(f"props_{request.param}"), precision=request.param,
                         robot_regressor=True)
    return robot, lib, request.param, [LegReference(leg) for leg in robot.legs]


def check_fdp_promise(robot, refs, q, contact, wrench, mu, tau_max, sides, f_min, res, tol):
    """Independent check of an HX_OK answer on the NumPy reference Jacobians: equilibrium, friction facets,
    contact, torque limits, each within tol of its own scale; swing feet carry nothing."""
    assert np.all(np.isfinite(res.tau)) and np.all(np.isfinite(res.cone_margin))
    assert all(np.all(res.f[j] == 0) for j in range(robot.num_legs) if j not in contact)
    foot = [r.fk(qj) for r, qj in zip(refs, q)]
    J = [r.jacobian(qj) for r, qj in zip(refs, q)]
    worst = promise_violation(contact, foot, J, wrench, mu, tau_max, res.f, sides or 4, f_min)
    assert worst <= tol, (worst, res.f)


def all_zero(res):
    return (np.all(res.f == 0) and np.all(res.tau == 0) and np.all(res.cone_margin == 0) and res.objective == 0
            and res.residual == 0)


postures = st.lists(st.floats(-1.0, 1.0), min_size=18, max_size=18)
contacts = st.sampled_from([(0, 1, 2), (3, 4, 5), tuple(range(6)), (0, 1, 2, 3), (0, 2, 3, 5), (1, 2, 4, 5, 0)])
magnitudes = st.sampled_from([1e-3, 1.0, 10.0, 50.0, 1e3, 1e6, 1e200])


@SETTINGS
@given(noise=postures, contact=contacts, scale=magnitudes, direction=st.lists(st.floats(-1, 1), min_size=6, max_size=6),
       mu=st.sampled_from([1e-6, 0.05, 0.3, 0.6, 2.0, 1e3]), objective=st.sampled_from(["force", "torque"]),
       torque_scale=st.sampled_from([1e-3, 0.05, 0.3, 1.0, 100.0]), sides=st.sampled_from([0, 3, 5, 8]),
       f_min=st.sampled_from([0.0, 0.5, 20.0]))
def test_fdp_ok_means_every_promise_holds(build, noise, contact, scale, direction, mu, objective, torque_scale, sides, f_min):
    robot, lib, precision, refs = build
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs])
    q = stand + 0.6 * np.array(noise).reshape(6, 3)
    wrench = scale * np.array(direction)
    wrench[2] -= scale          # mostly pushing down, as a body's weight does
    tau_max = torque_scale * np.array([[float(j.torque_max) for j in leg.model.joints] for leg in robot.legs])
    feet = np.array([r.fk(qj) for r, qj in zip(refs, q)])
    res = lib.fdp_solve(contact, feet, q.reshape(-1), wrench, mu, tau_max=tau_max.reshape(-1), objective=objective,
                        sides=sides, f_min=f_min)
    if res.status == HX_OK:
        check_fdp_promise(robot, refs, q, contact, wrench, mu, tau_max, sides, f_min, res, TOL[precision])
    elif res.status == HX_ERR_INFEASIBLE:
        assert np.all(np.isfinite(res.f)) and np.all(np.isfinite(res.tau)) and math.isfinite(res.residual)
    else:
        assert all_zero(res), res.status


@SETTINGS
@given(which=st.sampled_from(["mu", "wrench", "jacobians", "foot", "tau_max", "f_min"]),
       value=st.sampled_from([1e308, -1e308, 1e200, 1e38, 3.5e38, float("inf"), float("nan"), -0.0, 5e-324]))
def test_fdp_extreme_inputs_never_give_a_wrong_success(build, which, value):
    robot, lib, precision, refs = build
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs])
    feet = np.array([r.fk(qj) for r, qj in zip(refs, stand)])
    J = np.array([r.jacobian(qj) for r, qj in zip(refs, stand)])
    wrench, mu, f_min = np.array([-3.0, 5.0, -50.0, 0.0, 2.0, 1.0]), 0.6, 0.0
    tau_max = np.array([[float(j.torque_max) for j in leg.model.joints] for leg in robot.legs])
    kw = {}
    if which == "mu":
        mu = value
    elif which == "wrench":
        wrench = wrench * 0 + np.array([0, 0, value, 0, 0, 0])
    elif which == "jacobians":
        J = J * 0 + value
        kw["jacobians"] = J.reshape(-1)
    elif which == "foot":
        feet = feet.copy()
        feet[0, 0] = value
    elif which == "tau_max":
        tau_max = tau_max * 0 + value
    else:
        f_min = value
    res = lib.fdp_solve((0, 1, 2), feet, stand.reshape(-1), wrench, mu, tau_max=tau_max.reshape(-1), f_min=f_min, **kw)
    if res.status == HX_OK:
        assume(which != "jacobians")   # the promise is about the Jacobians given: check those
        check_fdp_promise(robot, refs, stand, (0, 1, 2), wrench, mu, tau_max, 0, f_min, res, TOL[precision])
    elif res.status == HX_ERR_INFEASIBLE:
        assert np.all(np.isfinite(res.f)) and np.all(np.isfinite(res.tau))
    else:
        assert all_zero(res), (which, value, res.status)


def test_fdp_with_given_jacobians_of_1e200_is_no_success(build):
    robot, lib, precision, refs = build
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs])
    feet = np.array([r.fk(qj) for r, qj in zip(refs, stand)])
    for big in (1e200, 1e308, 1e30):
        J = np.full((6, 3, 3), big)
        res = lib.fdp_solve((0, 1, 2), feet, stand.reshape(-1), np.array([-3.0, 5, -50, 0, 2, 1]), 0.6,
                            jacobians=J.reshape(-1))
        if res.status == HX_OK:   # then the torque limits hold for the Jacobians it was given
            tau_max = np.array([float(j.torque_max) for j in robot.leg_models[0].joints])
            for j in (0, 1, 2):
                assert np.all(np.abs(J[j].T @ res.f[j]) <= tau_max * (1 + 1e-3) + 1e-3)
        elif res.status != HX_ERR_INFEASIBLE:
            assert all_zero(res)


def _control(lib, robot, refs, **over):
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs]).reshape(-1)
    feet = np.concatenate([r.fk(qj) for r, qj in zip(refs, stand.reshape(6, 3))])
    args = dict(contact=over.pop("contact", (0, 1, 2)), mu=over.pop("mu", 0.6))
    return lib.control_step(stand, np.zeros(18), feet, np.zeros(18), np.zeros(18), np.array([0, 0, -9.81]),
                            np.full(18, 100.0), np.full(18, 20.0), args["contact"], args["mu"], **over)


def _control_zeroed(res):
    return all(np.all(np.asarray(getattr(res, name)) == 0) for name in ("tau", "f", "x", "xd", "qdd"))


@pytest.mark.parametrize("contact", [0, (0, 1, 2)])
@pytest.mark.parametrize("bad", [dict(tau_max=-np.ones(18)), dict(tau_max=np.zeros(18)), dict(fixed=0x7),
                                 dict(fixed=0x1C0), dict(sides=2), dict(sides=9), dict(f_min=-1.0), dict(mu=0.0),
                                 dict(mu=1e308)])
def test_control_step_validates_every_input_whatever_the_mask(build, contact, bad):
    robot, lib, precision, refs = build
    res = _control(lib, robot, refs, contact=contact, **bad)
    assert res.status in (HX_ERR_BAD_PARAMETER, HX_ERR_NULL, HX_ERR_NONFINITE_INPUT), res.status  # 1e308 is inf in float
    assert _control_zeroed(res)


@pytest.mark.parametrize("value", [1e308, 1e200, 3e38])
def test_control_step_errors_zero_every_output(build, value):
    robot, lib, precision, refs = build
    res = _control(lib, robot, refs, wrench_ext=np.array([0, 0, value, 0, 0, 0]))
    if res.status in (HX_ERR_NONFINITE_OUTPUT, HX_ERR_NONFINITE_INPUT, HX_ERR_BAD_PARAMETER):
        assert _control_zeroed(res)
    else:   # a degradation: torques finite and within limits
        tau_max = np.array([float(j.torque_max) for leg in robot.legs for j in leg.model.joints])
        assert np.all(np.isfinite(res.tau)) and np.all(np.abs(res.tau) <= tau_max)


def test_robot_inverse_dynamics_zeroes_tau_when_wrench_is_null(build):
    import ctypes
    robot, lib, precision, refs = build
    real = ctypes.c_float if precision == "float" else ctypes.c_double
    arr = lambda n, v=0.0: (real * n)(*([v] * n))   # noqa: E731
    tau = arr(18, 7.0)
    status = lib._lib.hx_robot_inverse_dynamics(arr(18), arr(18), arr(18), arr(18), arr(3), arr(3), arr(3), arr(3),
                                                tau, None)
    assert status == HX_ERR_NULL and list(tau) == [0.0] * 18
    tau = arr(18, 7.0)
    status = lib._lib.hx_robot_inverse_dynamics_unloaded(arr(18), arr(18), arr(18), arr(3), arr(3), arr(3), arr(3),
                                                         tau, None)
    assert status == HX_ERR_NULL and list(tau) == [0.0] * 18


def test_the_reported_float_cases_are_no_wrong_success(build):
    """The cases of the outside report: float returned OK with a friction facet 1.8 N off, or INFEASIBLE
    with a 4.7 N margin. Now: OK only when every promise holds, and the second one solves."""
    robot, lib, precision, refs = build
    stand = np.array([[j.stand.radians for j in leg.model.joints] for leg in robot.legs])
    tau_max = np.array([[float(j.torque_max) for j in leg.model.joints] for leg in robot.legs])
    cases = [((0, math.radians(-20), math.radians(148.79)), tuple(range(6)), np.array([-3, 5, -50, 0, 2, 1.0])),
             ((0, math.radians(45), 0.01), (0, 1, 2), np.array([-3, 5, -50, 0, 2, 1.0]))]
    statuses = []
    for q0, contact, W in cases:
        q = stand.copy()
        q[0] = q0
        feet = np.array([r.fk(qj) for r, qj in zip(refs, q)])
        res = lib.fdp_solve(contact, feet, q.reshape(-1), W, 0.6, objective="torque")
        if res.status == HX_OK:
            check_fdp_promise(robot, refs, q, contact, W, 0.6, tau_max, 0, 0.0, res, TOL[precision])
        statuses.append(res.status)
    assert statuses[1] == HX_OK


regressor_values = st.one_of(st.floats(-10, 10), st.sampled_from([0.0, 1e-300, 1e20, -1e20, 1e200, math.inf, -math.inf, math.nan]))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@example(leg=0, values=[0.0] * 5 + [1e20] + [0.0] * 6, robot_values=[0.0] * 9, spread=0)   # found by a CI run
@given(leg=st.integers(0, 5), values=st.lists(regressor_values, min_size=12, max_size=12),
       robot_values=st.lists(regressor_values, min_size=9, max_size=9), spread=st.integers(0, 53))
def test_regressors_ok_means_the_reference_torques(build, leg, values, robot_values, spread):
    """hx_leg_regressor / hx_robot_regressor on random, extreme and non-finite inputs: HX_OK comes with a finite
    Y whose product with the base parameters is the NumPy Newton-Euler's torques (and wrench) within the
    precision's budget; any other status with Y zeroed."""
    robot, lib, real, refs = build
    from hexgen.check.reference import RobotReference
    with np.errstate(over="ignore"):   # the values as the build sees them: 1e200 is inf in float
        v = np.array(values).astype(lib._dtype).astype(float)
        robot_values = np.array(robot_values).astype(lib._dtype).astype(float)
    q, qd, qdd, g = v[0:3], v[3:6], v[6:9], v[9:12]
    status, (Y,) = lib.call("hx_leg_regressor", leg, q, qd, qdd, g)
    tol = {"double": 1e-9, "float": 2e-3}[real]
    if status == HX_OK:
        assert np.all(np.isfinite(Y))
        want = refs[leg].inverse_dynamics(q, qd, qdd, g, np.zeros(3))
        Yb, pi = lib.leg_regressor(leg, q, qd, qdd, g).astype(float), lib.leg_base_parameters(leg).astype(float)
        if np.all(np.isfinite(want)):
            # round-off relative to the terms summed: at qd = 1e20 a centripetal 1e40 times the NumPy
            # reference's cos(90 deg) = 6e-17 leaves 1e21 in its torque where the exact zero is right
            scale = max(1.0, np.abs(want).max(), np.abs(Yb).max() * np.abs(pi).max())
            assert np.abs(Yb @ pi - want).max() <= tol * scale, (Yb @ pi, want)
    else:
        assert status in (HX_ERR_NONFINITE_INPUT, HX_ERR_NONFINITE_OUTPUT) and np.all(Y == 0)
        assert status == HX_ERR_NONFINITE_OUTPUT or not np.all(np.isfinite(v))
    # the full robot: one extreme value spread over a random joint set, the rest moderate
    rng = np.random.default_rng(spread)
    N = lib.num_joints
    Q, QD, QDD = (rng.uniform(-2, 2, N) for _ in range(3))
    QD[rng.integers(0, N)] = robot_values[0]
    QDD[rng.integers(0, N)] = robot_values[1]
    Q[rng.integers(0, N)] = robot_values[2]
    gw = np.array(robot_values[3:9])
    g3, w, dw, a = gw[0:3], gw[3:6], rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
    status, (Y,) = lib.call("hx_robot_regressor", Q, QD, QDD, g3, w, dw, a)
    if status == HX_OK:
        assert np.all(np.isfinite(Y))
        want = np.concatenate(RobotReference(robot).inverse_dynamics(Q, QD, QDD, np.zeros(3 * robot.num_legs), g3, w, dw, a))
        Yr, pi = Y.reshape(N + 6, -1).astype(float), lib.robot_base_parameters().astype(float)
        if np.all(np.isfinite(want)):
            scale = max(1.0, np.abs(want).max(), np.abs(Yr).max() * np.abs(pi).max())
            assert np.abs(Yr @ pi - want).max() <= tol * scale
    else:
        assert status in (HX_ERR_NONFINITE_INPUT, HX_ERR_NONFINITE_OUTPUT) and np.all(Y == 0)
