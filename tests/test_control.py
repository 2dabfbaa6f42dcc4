"""hx_control_step against a NumPy control law built on the independent references.

The reference shares no code with the generated C: FK, J, Jdot qd and the full-robot Newton-Euler come
from hexgen.check.reference (NumPy, straight from the MDH rows), the force distribution from quadprog
on the Python formulation, the platform fit from numpy.linalg.lstsq.
"""

from __future__ import annotations

import numpy as np
import pytest

from hexgen.check.control_reference import G, reference_step
from hexgen.check.reference import RobotReference


def _state(robot, rng, spread=0.15, rate=0.1):
    n = robot.leg_dof
    stand = np.array([float(jt.stand.radians) for leg in robot.legs for jt in leg.model.joints])
    q = stand + rng.uniform(-spread, spread, robot.num_legs * n)
    qd = rng.uniform(-rate, rate, robot.num_legs * n)
    return q, qd


@pytest.mark.parametrize("servo", [True, False])
@pytest.mark.parametrize("contact", [(0, 1, 2), (3, 4, 5), (0, 1, 2, 3, 4, 5)])
def test_control_step_matches_the_numpy_control_law(paper, contact, servo):
    robot, _, lib = paper
    rng = np.random.default_rng(7 + len(contact) + servo)
    L = robot.num_legs
    compared = 0
    for _ in range(8):
        q, qd = _state(robot, rng)
        x_now = np.concatenate([lib.leg_fk(j, q[3 * j:3 * j + 3]) for j in range(L)])
        x_d = x_now + rng.uniform(-0.005, 0.005, 3 * L)
        xd_d, xdd_d = rng.uniform(-0.05, 0.05, 3 * L), rng.uniform(-0.2, 0.2, 3 * L)
        accel, domega, omega = rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.2, 0.2, 3)
        out = lib.control_step(q, qd, x_d, xd_d, xdd_d, G, 400.0, 40.0, contact, 0.6, omega=omega, domega=domega,
                               accel=accel, platform_servo=servo)
        want = reference_step(robot, q, qd, x_d, xd_d, xdd_d, 400.0, 40.0, list(contact), 0.6, accel, domega, omega, servo)
        if want is None:   # quadprog finds the QP infeasible: the C must say so too
            assert out.fdp_status == 8 and out.status == 8
            continue
        compared += 1
        assert out.status in (0, 13), lib.status_string(out.status)
        for key, tol in (("x", 1e-12), ("xd", 1e-12), ("qdd", 1e-8), ("wrench", 1e-9), ("f", 1e-6)):
            np.testing.assert_allclose(getattr(out, key), want[key], atol=tol, err_msg=key)
        np.testing.assert_allclose(out.platform_accel, want["accel"], atol=1e-9)
        np.testing.assert_allclose(out.platform_domega, want["domega"], atol=1e-9)
        tau_max = np.tile([4.0, 8.0, 6.0], L)
        np.testing.assert_allclose(out.tau, np.clip(want["tau"], -tau_max, tau_max), atol=1e-6)
        # equilibrium of the planned forces with the wrench handed to the force distribution
        feet = out.x.reshape(L, 3)
        f = out.f.reshape(L, 3)
        assert np.abs(f.sum(0) + out.wrench[:3]).max() < 1e-8
        assert np.abs(np.cross(feet, f).sum(0) + out.wrench[3:]).max() < 1e-8
        swing = [j for j in range(L) if j not in contact]
        assert np.all(f[swing] == 0)
    assert compared >= 5


def test_swing_only_is_computed_torque(any_robot):
    """No contact, platform at rest: tau = M qdd* + H exactly (Eq. 35 with f = 0), against the reference;
    for 4-joint legs qdd* is the minimum-norm J^+ solution."""
    robot, _, lib = any_robot
    rng = np.random.default_rng(3)
    ref = RobotReference(robot)
    n, L = robot.leg_dof, robot.num_legs
    q, qd = _state(robot, rng, rate=1.0)
    x_d = np.concatenate([lib.leg_fk(j, q[n * j:n * j + n]) for j in range(L)]) + 0.01
    out = lib.control_step(q, qd, x_d, np.zeros(3 * L), np.zeros(3 * L), G, 100.0, 20.0, (), 0.6, tau_max=np.full(n * L, 1e3))
    assert out.status == 0
    for j, leg in enumerate(ref.legs):
        s = slice(n * j, n * j + n)
        want = leg.inverse_dynamics(q[s], qd[s], out.qdd[s], G, np.zeros(3))
        np.testing.assert_allclose(out.tau[s], want, atol=1e-10)
        # qdd* realises Eq. 36 in operational space: J qdd + Jdot qd = xdd*, with the least joint acceleration
        c = 20.0 * (0 - leg.jacobian(q[s]) @ qd[s]) + 100.0 * (x_d[3 * j:3 * j + 3] - leg.fk(q[s]))
        np.testing.assert_allclose(leg.contact_acceleration(q[s], qd[s], out.qdd[s]), c, atol=1e-9)
        Jj = leg.jacobian(q[s])
        np.testing.assert_allclose(out.qdd[s], np.linalg.pinv(Jj) @ (c - leg.contact_acceleration(q[s], qd[s], np.zeros(n))),
                                   atol=1e-8)


def _base(paper):
    robot, _, lib = paper
    q = np.tile(np.radians([0.0, -20.0, 110.0]), 6)
    x = np.concatenate([lib.leg_fk(j, q[3 * j:3 * j + 3]) for j in range(6)])
    return lib, dict(q=q, qd=np.zeros(18), x_d=x, xd_d=np.zeros(18), xdd_d=np.zeros(18), gravity=G, kp=100.0, kv=20.0,
                     contact=range(6), mu=0.6)


def test_standing_robot_carries_its_weight(paper):
    robot, _, _ = paper
    lib, a = _base(paper)
    out = lib.control_step(**a)
    weight = 9.81 * (float(robot.body.mass) + sum(float(jt.link.mass) for leg in robot.legs for jt in leg.model.joints))
    assert out.status == 0 and out.fdp_status == 0
    assert abs(out.f.reshape(6, 3)[:, 2].sum() - weight) < 1e-9
    assert out.saturated_mask == 0 and out.singular_mask == 0


@pytest.mark.parametrize("field,value,status", [
    ("q", np.full(18, np.nan), 3), ("kp", -1.0, 9), ("mu", 0.0, 9), ("transfer", 1.5, 9), ("damping", -1.0, 9),
    ("platform_servo", 2, 9)])
def test_bad_inputs_zero_the_outputs(paper, field, value, status):
    lib, a = _base(paper)
    a[field] = value
    out = lib.control_step(**a)
    assert out.status == status
    assert np.all(out.tau == 0) and np.all(out.f == 0)


def test_bad_masks_are_refused(paper):
    lib, a = _base(paper)
    a["contact"] = 0b1000111                         # a seventh leg that does not exist
    assert lib.control_step(**a).status == 9
    a["contact"], a["fixed"], a["f_prev"] = 0b111, 0b1000, np.zeros(18)   # a fixed foot that does not support
    assert lib.control_step(**a).status == 9


def test_null_pointers(paper):
    lib, a = _base(paper)
    a["fixed"], a["f_prev"] = (0, 1, 2), None
    assert lib.control_step(**a).status == 1   # fixed feet need f_prev


def test_saturation_is_clamped_and_reported(paper):
    lib, a = _base(paper)
    a["contact"] = ()
    a["x_d"] = a["x_d"] + np.tile([0.0, 0.0, 0.2], 6)    # a huge upward pull on every swing foot
    a["kp"] = 1e5
    out = lib.control_step(**a)
    assert out.status == 13 and out.saturated_mask == 0b111111
    assert np.all(np.abs(out.tau) <= np.tile([4.0, 8.0, 6.0], 6) + 1e-12)


def test_singular_leg_is_damped_and_reported(paper):
    lib, a = _base(paper)
    a["q"] = a["q"].copy()
    a["q"][3:6] = [0.0, 0.0, 0.0]          # leg 1 stretched straight: J J^T singular
    a["contact"] = (0, 2, 3, 4, 5)
    out = lib.control_step(**a)
    assert out.status == 5 and out.singular_mask == 0b10
    assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.qdd))


def test_unbalanceable_wrench_falls_back_with_a_status(paper):
    lib, a = _base(paper)
    a["contact"] = (0, 1, 2)
    out = lib.control_step(**a, wrench_ext=np.array([0.0, 0.0, 5000.0, 0.0, 0.0, 0.0]))   # lift the robot off
    assert out.status == 8 and out.fdp_status == 8
    assert np.all(np.isfinite(out.tau)) and np.all(np.abs(out.tau) <= np.tile([4.0, 8.0, 6.0], 6) + 1e-12)
    assert out.residual > 1.0


def test_control_step_compensates_the_joint_friction_of_the_description(tmp_path):
    """A description with joint friction (as `hexgen import` writes a URDF's <dynamics damping friction>): the
    step's torques against the NumPy control law plus FV qd + FC sign(qd) (linear below 0.05 rad/s), joints
    both above and below that speed, with and without feet on the ground."""
    import re
    from hexgen.toolchain.model import build_model
    from hexgen.check.control_reference import friction_compensation
    from hexgen.description import load_robot
    from conftest import PAPER
    text = re.sub(r'^(motor_inertia = .*)$', r'\1\nviscous_friction = "0.03 N*m*s/rad"\ncoulomb_friction = "0.2 N*m"',
                  PAPER.read_text(), flags=re.M)
    (tmp_path / "friction.toml").write_text(text)
    robot = load_robot(tmp_path / "friction.toml")
    _, lib = build_model(robot, tmp_path / "lib")
    rng = np.random.default_rng(11)
    L, n = robot.num_legs, robot.leg_dof
    compared = 0
    for contact in ((), (0, 2, 4), (0, 1, 2, 3, 4, 5)):
        for _ in range(6):
            q, _ = _state(robot, rng)
            qd = rng.choice([-1, 1], n * L) * rng.choice([0.01, 0.04, 0.3, 1.0], n * L)   # below and above 0.05 rad/s
            x_d = np.concatenate([lib.leg_fk(j, q[n * j:n * j + n]) for j in range(L)]) + rng.uniform(-0.004, 0.004, 3 * L)
            out = lib.control_step(q, qd, x_d, np.zeros(3 * L), np.zeros(3 * L), G, 400.0, 40.0, contact, 0.6,
                                   platform_servo=False)
            want = reference_step(robot, q, qd, x_d, np.zeros(3 * L), np.zeros(3 * L), 400.0, 40.0, list(contact), 0.6,
                                  np.zeros(3), np.zeros(3), np.zeros(3), False)
            if want is None:
                continue
            compared += bool(contact)
            assert out.status in (0, 13), lib.status_string(out.status)
            tau_max = np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])
            np.testing.assert_allclose(out.tau, np.clip(want["tau"], -tau_max, tau_max), atol=1e-6)
            friction = friction_compensation(robot, qd)
            assert np.all(np.abs(friction) > 0) and np.abs(friction).max() <= 0.2 + 0.03 * 1.0 + 1e-12
    assert compared >= 3   # with feet on the ground (the swing-only states always compare)
    # a joint slower than the threshold gets a proportional Coulomb term, a faster one the full FC
    np.testing.assert_allclose(friction_compensation(robot, np.full(n * L, 0.025)), np.full(n * L, 0.03 * 0.025 + 0.1))
    np.testing.assert_allclose(friction_compensation(robot, np.full(n * L, -2.0)), np.full(n * L, -0.03 * 2 - 0.2))
