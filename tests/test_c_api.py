"""Return codes of the C API: bad input gives a status and zeroed outputs, never NaN."""

from __future__ import annotations

import numpy as np
import pytest

HX_OK, HX_ERR_NULL, HX_ERR_LEG_INDEX, HX_ERR_NONFINITE_INPUT = 0, 1, 2, 3
HX_ERR_UNREACHABLE, HX_ERR_SINGULAR, HX_ERR_NONFINITE_OUTPUT, HX_ERR_UNSUPPORTED = 4, 5, 6, 7
HX_ERR_NOT_CONVERGED = 15

LEG_FUNCTIONS = ["hx_leg_fk", "hx_leg_jacobian", "hx_leg_jdot_qd", "hx_leg_mass_matrix", "hx_leg_kinetic_energy",
                 "hx_leg_bias", "hx_leg_inverse_dynamics", "hx_leg_forward_dynamics", "hx_leg_model"]


def _args(lib, name, value=0.3):
    _, ins, _ = lib._signatures[name]
    return [np.full(n, value) for n in ins]


@pytest.mark.parametrize("name", LEG_FUNCTIONS + ["hx_leg_ik"])
def test_bad_leg_index(paper, name):
    _, _, lib = paper
    for leg in (-1, lib.num_legs, 10**6):
        status, outs = lib.call(name, leg, *_args(lib, name))
        assert status == HX_ERR_LEG_INDEX
        assert all(np.all(o == 0) for o in outs)


@pytest.mark.parametrize("name", LEG_FUNCTIONS + ["hx_leg_ik"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nonfinite_input(paper, name, bad):
    _, _, lib = paper
    args = _args(lib, name)
    for k in range(len(args)):
        a = [x.copy() for x in args]
        a[k][-1] = bad
        status, outs = lib.call(name, 1, *a)
        assert status == HX_ERR_NONFINITE_INPUT, (name, k)
        assert all(np.all(o == 0) for o in outs)


@pytest.mark.parametrize("name", LEG_FUNCTIONS + ["hx_leg_ik"])
def test_null_pointers(paper, name):
    _, _, lib = paper
    args = _args(lib, name)
    _, ins, outs = lib._signatures[name]
    for k in range(len(ins) + len(outs)):
        status, _ = lib.call(name, 0, *args, null=(k,))
        assert status == HX_ERR_NULL, (name, k)


def test_robot_inverse_dynamics_errors(paper):
    _, _, lib = paper
    args = _args(lib, "hx_robot_inverse_dynamics")
    args[3][5] = np.nan
    status, (tau, wrench) = lib.call("hx_robot_inverse_dynamics", *args)
    assert status == HX_ERR_NONFINITE_INPUT and not tau.any() and not wrench.any()
    status, _ = lib.call("hx_robot_inverse_dynamics", *_args(lib, "hx_robot_inverse_dynamics"), null=(9,))
    assert status == HX_ERR_NULL


def test_overflow_is_reported_not_returned(paper):
    _, _, lib = paper
    q = np.array([0.1, 0.2, 0.3])
    huge = np.full(3, 1e200)
    status, (h,) = lib.call("hx_leg_bias", 0, q, huge, np.array([0, 0, -9.81]))
    assert status == HX_ERR_NONFINITE_OUTPUT and not h.any()


def test_ik_unreachable_and_round_trip(paper):
    robot, _, lib = paper
    hip = lib.leg_fk(0, np.zeros(3))
    status, (q,) = lib.call("hx_leg_ik", 0, hip + np.array([5.0, 0, 0]))
    assert status == HX_ERR_UNREACHABLE and not q.any()
    # the standing posture of the description is on the documented branch: IK returns it exactly
    stand = np.array([j.stand.radians for j in robot.legs[0].model.joints])
    for leg in range(lib.num_legs):
        q = lib.leg_ik(leg, lib.leg_fk(leg, stand))
        assert np.allclose(q, stand, atol=1e-12)


def test_ik_of_a_stretched_leg_is_the_boundary_not_out_of_reach(paper):
    """The foot of a fully stretched leg is on the workspace boundary: rounding can put its knee margin
    a few ulps below zero, which must still solve (knee straight); a millimetre further must not."""
    _, _, lib = paper
    worst = 0.0
    for hip in np.radians(np.linspace(-40.0, 40.0, 17)):
        for thigh in np.radians(np.linspace(-60.0, 30.0, 19)):
            for leg in range(lib.num_legs):
                q = lib.leg_ik(leg, lib.leg_fk(leg, np.array([hip, thigh, 0.0])))   # raises unless HX_OK
                worst = max(worst, float(np.max(np.abs(q - [hip, thigh, 0.0]))))
    assert worst < 1e-6   # a straight knee is where IK is ill-conditioned: |dq| ~ sqrt(ulp)
    stretched = lib.leg_fk(0, np.array([0.0, 0.0, 0.0]))
    hip = lib.leg_fk(0, np.array([0.0, 0.0, np.pi]))   # knee folded back: a point near the hip
    beyond = stretched + 1e-3 * (stretched - hip) / np.linalg.norm(stretched - hip)
    status, (q,) = lib.call("hx_leg_ik", 0, beyond)
    assert status == HX_ERR_UNREACHABLE and not q.any()


def test_numerical_ik_for_legs_without_a_closed_form(quadruped):
    """The 4-joint leg has no analytic IK: the bounded damped Newton must hit every reachable point
    (feet from FK at random angles within the limits), and say UNREACHABLE, outputs zeroed, beyond reach."""
    robot, _, lib = quadruped
    rng = np.random.default_rng(7)
    worst = 0.0
    for leg in range(lib.num_legs):
        joints = robot.legs[leg].model.joints
        for _ in range(200):
            p = lib.leg_fk(leg, np.array([rng.uniform(j.lower.radians, j.upper.radians) for j in joints]))
            q = lib.leg_ik(leg, p)                  # raises unless HX_OK
            worst = max(worst, float(np.max(np.abs(lib.leg_fk(leg, q) - p))))
        status, (q,) = lib.call("hx_leg_ik", leg, np.array([3.0, 0.0, -3.0]))
        assert status == HX_ERR_UNREACHABLE and not q.any()
    assert worst < 1e-12


def test_iterative_ik_never_calls_a_reachable_point_unreachable(quadruped):
    """Issue 29: the iterative IK said "unreachable" (whose documented meaning is: out of the leg's reach) for
    points that are FK images, so certainly reachable. Over the whole circle of every joint (the IK does not
    check limits), a point is solved or, where no start converges, HX_ERR_NOT_CONVERGED; never UNREACHABLE."""
    robot, _, lib = quadruped
    rng = np.random.default_rng(29)
    counts = {HX_OK: 0, HX_ERR_NOT_CONVERGED: 0}
    for leg in range(lib.num_legs):
        for _ in range(300):
            p = lib.leg_fk(leg, rng.uniform(-np.pi, np.pi, robot.leg_dof))
            status, (q,) = lib.call("hx_leg_ik", leg, p)
            assert status in counts, (leg, p, status)
            counts[status] += 1
            if status == HX_OK:
                assert np.max(np.abs(lib.leg_fk(leg, q) - p)) < 1e-12
            else:
                assert not q.any()
    assert counts[HX_OK] >= 0.99 * sum(counts.values()), counts
    assert "did not converge" in lib.status_string(HX_ERR_NOT_CONVERGED)


def test_status_strings(paper):
    _, _, lib = paper
    assert lib.status_string(HX_OK) == "ok"
    texts = {lib.status_string(s) for s in range(1, 8)}
    assert len(texts) == 7 and "unknown status" not in texts
    assert lib.status_string(99) == "unknown status"


def test_fused_model_against_the_reference(any_robot):
    """hx_leg_model / hx_robot_model give FK, J, Jdot qd, M and H of the NumPy reference in one call."""
    from hexgen.check.reference import LegReference
    robot, _, lib = any_robot
    rng = np.random.default_rng(8)
    n = robot.leg_dof
    g = np.array([0.3, -0.2, -9.8])
    Q, QD = rng.uniform(-1, 1, n * robot.num_legs), rng.normal(0, 2, n * robot.num_legs)
    fused = lib.robot_model(Q, QD, g)
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        q, qd = Q[j * n:(j + 1) * n], QD[j * n:(j + 1) * n]
        single = lib.leg_model(j, q, qd, g)
        want = {"p": ref.fk(q), "J": ref.jacobian(q), "jdot_qd": ref.contact_acceleration(q, qd, np.zeros(n)),
                "M": ref.mass_matrix(q), "h": ref.bias(q, qd, g)}
        for key, value in want.items():
            assert np.allclose(fused[j][key], value, rtol=1e-12, atol=1e-13), (j, key)
            assert np.array_equal(single[key], fused[j][key]), (j, key)
    Q[4] = np.nan
    status, (out,) = lib.call("hx_robot_model", Q, QD, g)
    assert status == HX_ERR_NONFINITE_INPUT and not out.any()
    status, (out,) = lib.call("hx_leg_model", 99, Q[:n], QD[:n], g)
    assert status == HX_ERR_LEG_INDEX and not out.any()


def test_fused_kinematics_against_the_reference(any_robot):
    """hx_leg_kinematics / hx_robot_kinematics give FK, J and Jdot qd of the NumPy reference in one call."""
    from hexgen.check.reference import LegReference
    robot, _, lib = any_robot
    rng = np.random.default_rng(9)
    n = robot.leg_dof
    Q, QD = rng.uniform(-1, 1, n * robot.num_legs), rng.normal(0, 2, n * robot.num_legs)
    fused = lib.robot_kinematics(Q, QD)
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        q, qd = Q[j * n:(j + 1) * n], QD[j * n:(j + 1) * n]
        single = lib.leg_kinematics(j, q, qd)
        want = {"p": ref.fk(q), "J": ref.jacobian(q), "jdot_qd": ref.contact_acceleration(q, qd, np.zeros(n))}
        assert sorted(single) == sorted(want)
        for key, value in want.items():
            assert np.allclose(fused[j][key], value, rtol=1e-12, atol=1e-13), (j, key)
            assert np.array_equal(single[key], fused[j][key]), (j, key)
    Q[4] = np.inf
    status, (out,) = lib.call("hx_robot_kinematics", Q, QD)
    assert status == HX_ERR_NONFINITE_INPUT and not out.any()
    status, (out,) = lib.call("hx_leg_kinematics", -1, Q[:n], QD[:n])
    assert status == HX_ERR_LEG_INDEX and not out.any()


def test_all_legs_inverse_dynamics_against_the_reference(any_robot):
    """hx_legs_inverse_dynamics (the legs as lanes of one kernel when they share a model) gives every leg's
    NumPy Newton-Euler torques, loaded and unloaded feet mixed, and agrees with hx_leg_inverse_dynamics."""
    from hexgen.check.reference import LegReference
    robot, _, lib = any_robot
    rng = np.random.default_rng(11)
    n, L = robot.leg_dof, robot.num_legs
    g = np.array([0.4, -0.3, -9.81])
    for trial in range(5):
        Q, QD, QDD = rng.uniform(-1, 1, n * L), rng.normal(0, 2, n * L), rng.normal(0, 5, n * L)
        F = rng.normal(0, 20, 3 * L)
        F[3 * (trial % L):3 * (trial % L) + 3] = 0.0          # one swing leg
        status, (tau,) = lib.call("hx_legs_inverse_dynamics", Q, QD, QDD, g, F)
        assert status == HX_OK
        for j, leg in enumerate(robot.legs):
            s = slice(j * n, (j + 1) * n)
            want = LegReference(leg).inverse_dynamics(Q[s], QD[s], QDD[s], g, F[3 * j:3 * j + 3])
            assert np.allclose(tau[s], want, rtol=1e-12, atol=1e-12 * (1 + np.abs(want).max())), (trial, j)
            _, (single,) = lib.call("hx_leg_inverse_dynamics", j, Q[s], QD[s], QDD[s], g, F[3 * j:3 * j + 3])
            assert np.allclose(tau[s], single, rtol=1e-13, atol=1e-13 * (1 + np.abs(single).max())), (trial, j)
    F[0] = np.nan
    status, (tau,) = lib.call("hx_legs_inverse_dynamics", Q, QD, QDD, g, F)
    assert status == HX_ERR_NONFINITE_INPUT and not tau.any()


def test_inverse_dynamics_of_an_unloaded_foot(any_robot):
    """f = 0 (either sign of zero) takes the kernel without the foot-force terms; it must give the
    reference's torques, and a force of one subnormal (the loaded kernel) must agree with it."""
    from hexgen.check.reference import LegReference
    robot, _, lib = any_robot
    rng = np.random.default_rng(10)
    n = robot.leg_dof
    g = np.array([0.4, -0.1, -9.81])
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        for _ in range(5):
            q, qd, qdd = rng.uniform(-1.5, 1.5, n), rng.normal(0, 2, n), rng.normal(0, 5, n)
            want = ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3))
            for f in (np.zeros(3), np.array([-0.0, 0.0, -0.0]), np.array([5e-324, 0.0, 0.0])):
                tau = lib.call("hx_leg_inverse_dynamics", j, q, qd, qdd, g, f)[1][0]
                assert np.allclose(tau, want, rtol=1e-12, atol=1e-13), (j, f)


def test_robot_inverse_dynamics_with_unloaded_feet(any_robot):
    """All f = 0 takes the full-robot kernel without foot forces, in hx_robot_inverse_dynamics and in
    hx_robot_inverse_dynamics_unloaded: both must give the NumPy reference's torques and wrench; one
    subnormal force (the loaded kernel) must agree with them."""
    from hexgen.check.reference import RobotReference
    robot, _, lib = any_robot
    rng = np.random.default_rng(11)
    N, L = robot.leg_dof * robot.num_legs, robot.num_legs
    ref = RobotReference(robot)
    g = np.array([0.2, 0.1, -9.81])
    for _ in range(5):
        Q, QD, QDD = rng.uniform(-1, 1, N), rng.normal(0, 2, N), rng.normal(0, 5, N)
        w, dw, a = rng.normal(0, 1, 3), rng.normal(0, 3, 3), rng.normal(0, 3, 3)
        want = np.concatenate(ref.inverse_dynamics(Q, QD, QDD, np.zeros(3 * L), g, w, dw, a))
        tiny = np.zeros(3 * L)
        tiny[4] = 5e-324
        for F in (np.zeros(3 * L), -np.zeros(3 * L), tiny):
            status, outs = lib.call("hx_robot_inverse_dynamics", Q, QD, QDD, F, g, w, dw, a)
            assert status == 0 and np.allclose(np.concatenate(outs), want, rtol=1e-12, atol=1e-12)
        status, outs = lib.call("hx_robot_inverse_dynamics_unloaded", Q, QD, QDD, g, w, dw, a)
        assert status == 0 and np.allclose(np.concatenate(outs), want, rtol=1e-12, atol=1e-12)
    Q[0] = np.nan
    status, (tau, wrench) = lib.call("hx_robot_inverse_dynamics_unloaded", Q, QD, QDD, g, w, dw, a)
    assert status == HX_ERR_NONFINITE_INPUT and not tau.any() and not wrench.any()


def test_shared_sincos_accuracy_over_wide_angles(paper):
    """The wrappers' own sin/cos (Cody-Waite reduction + polynomials, libm past 1e5 rad) stay at
    round-off against the NumPy reference, including far-wrapped angles and the libm fallback."""
    from hexgen.check.reference import LegReference
    robot, _, lib = paper
    ref = LegReference(robot.legs[0])
    rng = np.random.default_rng(12)
    for scale in (0.1, 3.0, 100.0, 9e4, 3e5):
        for _ in range(20):
            q = rng.uniform(-scale, scale, 3)
            assert np.allclose(lib.leg_fk(0, q), ref.fk(q), rtol=0, atol=1e-12 * max(1.0, scale * 1e-3)), (scale, q)
            assert np.allclose(lib.leg_mass_matrix(0, q), ref.mass_matrix(q), rtol=0, atol=1e-15 * max(1.0, scale * 1e-3))
    for q0 in (np.pi / 4, -np.pi / 4, np.pi / 2, 3 * np.pi / 4, np.pi, -np.pi, 2 * np.pi):   # quadrant edges
        q = np.array([q0, -q0, q0 / 2])
        assert np.allclose(lib.leg_fk(0, q), ref.fk(q), rtol=0, atol=1e-15)
