"""The full robot's base regressor (issue 15, part 1): the platform's 10 parameters with the legs', the
floating-base grouping against a numeric QR, hx_robot_regressor against the generated full-robot inverse
dynamics and against the NumPy Newton-Euler with parameters the test draws, and the trunk identified from
joint torques plus base wrench."""

from __future__ import annotations

import numpy as np
import pytest

from hexgen.check.base_numeric import (_set_robot_parameters, check_robot_base_parameters, numeric_robot_regressor,
                                       robot_description_parameters)
from hexgen.check.reference import RobotReference
from hexgen.symbolic.regressor import KINDS
from hexgen.symbolic.robot_regressor import robot_base_parameters


def _state(rng, N, scale=1.0):
    g = rng.normal(size=3)
    return (rng.uniform(-np.pi, np.pi, N), scale * rng.uniform(-3, 3, N), scale * rng.uniform(-15, 15, N),
            9.81 * g / np.linalg.norm(g), scale * rng.uniform(-2, 2, 3), scale * rng.uniform(-6, 6, 3),
            scale * rng.uniform(-6, 6, 3))


def _random_standard(rng, robot) -> np.ndarray:
    """Physically plausible random standard parameters (the platform's CoG off the frame origin too)."""
    pi = rng.uniform(-0.02, 0.02, 10 + len(KINDS) * robot.num_legs * robot.leg_dof)
    pi[9] = rng.uniform(2.0, 20.0)
    pi[[0, 3, 5]] = rng.uniform(0.05, 0.5, 3)
    for k in range(robot.num_legs * robot.leg_dof):
        o = 10 + len(KINDS) * k
        pi[o + KINDS.index("M")] = rng.uniform(0.1, 2.0)
        pi[[o + KINDS.index(s) for s in ("XX", "YY", "ZZ")]] = rng.uniform(0.01, 0.05, 3)
    return pi


@pytest.mark.parametrize("which", ["paper", "quadruped", "a1"])
def test_floating_base_grouping_matches_a_numeric_qr(which, request):
    """Rank of the stacked NumPy regressor == the symbolic count; W = W_b P (same combinations); 10 + 8 per link."""
    robot = request.getfixturevalue(which)[0]
    base = robot_base_parameters(robot)
    assert len(base.base) == 10 + 8 * robot.num_legs * robot.leg_dof
    check = check_robot_base_parameters(robot, base, samples=10)
    assert check.rank == len(base.base), check
    assert check.independent and check.combination_error < 1e-9, check


def test_a_leg_first_link_groups_into_the_platform(paper):
    """Rule 1 through the mount: M0R = M0 + the mass of every leg's link 1 (with what links 2, 3 gave it)."""
    robot = paper[0]
    base = {b.name: b.expression for b in robot_base_parameters(robot).base}
    syms = {str(s): s for s in base["M0R"].free_symbols}
    expected = {"M0"} | {f"{leg.name}.M{j}" for leg in robot.legs for j in (1, 2, 3)}
    assert set(syms) == expected and all(base["M0R"].coeff(s) == 1 for s in syms.values())
    assert "front_left.ZZ1R" in base and "front_left.IA1" in base   # a moving platform separates ZZ1 from IA1


@pytest.mark.parametrize("which", ["paper", "quadruped", "a1"])
def test_robot_regressor_times_base_parameters_is_the_generated_inverse_dynamics(which, request):
    robot, _, lib = request.getfixturevalue(which)
    pi_b = lib.robot_base_parameters()
    assert len(pi_b) == len(lib.robot_base_parameter_names()) == 10 + 8 * lib.num_joints
    rng = np.random.default_rng(11)
    for _ in range(20):
        x = _state(rng, lib.num_joints)
        tau, W = lib._checked("hx_robot_inverse_dynamics_unloaded", *x)
        y = np.concatenate([tau, W])
        Y = lib.robot_regressor(*x)
        assert Y.shape == (lib.num_joints + 6, len(pi_b))
        assert np.abs(Y @ pi_b - y).max() <= 1e-12 * max(1.0, np.abs(y).max())


@pytest.mark.parametrize("which", ["paper", "a1"])
def test_robot_regressor_holds_for_parameters_nobody_tuned(which, request):
    """Standard parameters drawn here (the trunk's CoG off the origin), grouped by the symbolic rules,
    against the NumPy full-robot Newton-Euler of check/reference.py."""
    robot, _, lib = request.getfixturevalue(which)
    P = np.array(robot_base_parameters(robot).coefficients())
    ref = RobotReference(robot)
    rng = np.random.default_rng(5)
    for _ in range(4):
        pi = _random_standard(rng, robot)
        _set_robot_parameters(ref, pi)
        x = _state(rng, lib.num_joints)
        y = np.concatenate(ref.inverse_dynamics(x[0], x[1], x[2], np.zeros(3 * robot.num_legs), *x[3:]))
        np.testing.assert_allclose(lib.robot_regressor(*x) @ (P @ pi), y, atol=1e-11 * max(1.0, np.abs(y).max()))


def test_the_trunk_is_identified_from_torques_and_base_wrench(paper):
    """A trunk 30 % heavier with its CoG 2 cm off and inertias changed, legs perturbed too: least squares on the
    generated regressor over logged states recovers every base parameter, the platform's among them; the
    joint torques alone leave the platform's 10 unobserved (rank deficient)."""
    robot, _, lib = paper
    rng = np.random.default_rng(2)
    truth = robot_description_parameters(robot)
    truth[9] *= 1.3
    truth[6:9] = truth[9] * np.array([0.02, -0.01, 0.015])
    truth[[0, 3, 5]] *= [1.2, 0.8, 1.1]
    truth[10:] *= rng.uniform(0.8, 1.2, truth.size - 10)
    ref = RobotReference(robot)
    _set_robot_parameters(ref, truth)
    rows, ys = [], []
    for _ in range(40):
        x = _state(rng, lib.num_joints, scale=0.5)
        rows.append(lib.robot_regressor(*x))
        ys.append(np.concatenate(ref.inverse_dynamics(x[0], x[1], x[2], np.zeros(3 * robot.num_legs), *x[3:])))
    Y, y = np.vstack(rows), np.concatenate(ys)
    pi_b = np.linalg.lstsq(Y, y, rcond=None)[0]
    expected = np.array(robot_base_parameters(robot).coefficients()) @ truth
    names = lib.robot_base_parameter_names()
    big = np.abs(expected) > 1e-6
    rel = np.abs(pi_b - expected)[big] / np.abs(expected)[big]
    assert rel.max() < 1e-8, (np.array(names)[big][np.argmax(rel)], rel.max())
    np.testing.assert_allclose(pi_b[9], truth[9] + sum(truth[10 + 11 * k + KINDS.index("M")]
                                                       for k in range(lib.num_joints)), rtol=1e-9)
    torques_only = Y.reshape(40, lib.num_joints + 6, -1)[:, :lib.num_joints].reshape(-1, Y.shape[1])
    assert np.linalg.matrix_rank(torques_only) < Y.shape[1] - 9


def test_numeric_regressor_is_linear_in_the_parameters(paper):
    """The finite-parameter-difference regressor is exact: the NumPy ID at a random pi equals W pi."""
    robot = paper[0]
    rng = np.random.default_rng(9)
    x = _state(rng, robot.num_legs * robot.leg_dof)
    W = numeric_robot_regressor(robot, *x)
    ref = RobotReference(robot)
    pi = _random_standard(rng, robot)
    _set_robot_parameters(ref, pi)
    y = np.concatenate(ref.inverse_dynamics(x[0], x[1], x[2], np.zeros(3 * robot.num_legs), *x[3:]))
    np.testing.assert_allclose(W @ pi, y, atol=1e-10 * np.abs(y).max())


def test_robot_regressor_bad_input_gives_a_status_and_zeros(paper):
    _, _, lib = paper
    N, z3 = lib.num_joints, np.zeros(3)
    z = np.zeros(N)
    for args, status in (((np.full(N, np.nan), z, z, z3, z3, z3, z3), 3), ((z, z, z, z3, z3, z3, np.array([0, np.inf, 0])), 3),
                         ((z, np.full(N, 1e200), z, z3, z3, z3, z3), 6)):
        code, (Y,) = lib.call("hx_robot_regressor", *args)
        assert code == status and np.all(Y == 0)
    code, (Y,) = lib.call("hx_robot_regressor", z, z, z, z3, z3, z3, z3, null=(4,))
    assert code == 1 and np.all(Y == 0)
    assert lib._lib.hx_robot_base_parameter_name(-1) is None
    assert lib._lib.hx_robot_base_parameter_name(lib.robot_base_parameter_count) is None


def test_joint_friction_columns_in_both_regressors(tmp_path):
    """A description with joint friction: FV_j, FC_j are base parameters of the leg and of the robot, and
    Y pi equals the generated rigid-body ID plus FV qd + FC sign(qd), written out here (0 at rest)."""
    import re
    from hexgen.toolchain.model import build_model
    from hexgen.description import load_robot
    from conftest import PAPER
    path = tmp_path / "friction.toml"
    fv, fc = [0.003, 0.002, 0.001], [0.004, 0.005, 0.006]
    values = iter(zip(fv, fc))

    def with_friction(line):   # the paper file has one leg model: its three joints, in order
        v, c = next(values)
        return f'{line.group(1)}\nviscous_friction = "{v} N*m*s/rad"\ncoulomb_friction = "{c} N*m"'
    path.write_text(re.sub(r'^(motor_inertia = .*)$', with_friction, PAPER.read_text(), flags=re.M))
    robot = load_robot(path)
    _, lib = build_model(robot, tmp_path / "lib", robot_regressor=True)
    names = lib.leg_base_parameter_names(0)
    assert names[-6:] == ["FV1", "FV2", "FV3", "FC1", "FC2", "FC3"]
    np.testing.assert_array_equal(lib.leg_base_parameters(0)[-6:], fv + fc)
    rng = np.random.default_rng(4)
    N, n = lib.num_joints, robot.leg_dof
    for k in range(10):
        x = list(_state(rng, N))
        x[1][::4] = 0.0   # some joints at rest: no Coulomb torque
        friction = np.tile(fv, robot.num_legs) * x[1] + np.tile(fc, robot.num_legs) * np.sign(x[1])
        tau, W = lib._checked("hx_robot_inverse_dynamics_unloaded", *x)
        y = np.concatenate([tau + friction, W])
        assert np.abs(lib.robot_regressor(*x) @ lib.robot_base_parameters() - y).max() <= 1e-12 * np.abs(y).max()
        for j in range(robot.num_legs):
            s = slice(j * n, (j + 1) * n)
            want = lib.leg_inverse_dynamics(j, x[0][s], x[1][s], x[2][s], x[3], np.zeros(3)) + friction[s]
            got = lib.leg_regressor(j, x[0][s], x[1][s], x[2][s], x[3]) @ lib.leg_base_parameters(j)
            assert np.abs(got - want).max() <= 1e-12 * max(1.0, np.abs(want).max())
    assert lib.robot_base_parameter_count == 10 + 8 * N + 2 * N
    check = check_robot_base_parameters(robot, robot_base_parameters(robot), samples=10)
    assert check.rank == lib.robot_base_parameter_count and check.combination_error < 1e-9, check
