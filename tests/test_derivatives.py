"""The generated leg derivative kernels (issue 27, first layer): hx_leg_inverse_dynamics_derivatives and
hx_leg_forward_dynamics_derivatives against central finite differences of the NumPy Newton-Euler (no code in
common with the symbolic path) on every leg of the shipped descriptions, in double and float, and against
Pinocchio's analytical derivatives (computeRNEADerivatives, computeABADerivatives) on the ORIGINAL URDF of A1
and Solo12; refusals of bad input."""

from __future__ import annotations

import numpy as np
import pytest

from hexgen.check.derivative_checks import finite_difference_references as _fd_references
from hexgen.check.reference import LegReference
from hexgen.description import load_robot
from hexgen.toolchain.model import build_model

from conftest import PAPER, QUADRUPED

HX_OK, HX_ERR_NULL, HX_ERR_LEG_INDEX, HX_ERR_NONFINITE_INPUT = 0, 1, 2, 3


def _state(rng, n):
    return (rng.uniform(-1.2, 1.2, n), rng.normal(0, 1.5, n), rng.normal(0, 4, n), np.array([0.4, -0.3, -9.81]),
            rng.normal(0, 20, 3))


@pytest.fixture(scope="module")
def float_libs(tmp_path_factory):
    return {name: build_model(load_robot(path), tmp_path_factory.mktemp(f"der_{name}"), precision="float")[1]
            for name, path in (("paper", PAPER), ("quadruped", QUADRUPED))}


@pytest.mark.parametrize("name", ["paper", "quadruped"])
def test_leg_derivatives_against_finite_differences(name, request, float_libs):
    """Every leg, 4 random states each (joints over +-1.2 rad, foot loaded): double within 1e-7 (1 + |d|) of the
    central differences (their own error is ~1e-9 here), float within 2e-3 of the largest entry (relative)."""
    robot, _, lib = request.getfixturevalue(name)
    low = float_libs[name]
    n = robot.leg_dof
    rng = np.random.default_rng(7)
    worst = worst_float = 0.0
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        for _ in range(4):
            q, qd, qdd, g, f = _state(rng, n)
            tau, inverse, forward = _fd_references(ref, q, qd, qdd, g, f)
            for fn, third, want, shapes in (("hx_leg_inverse_dynamics_derivatives", qdd, inverse, ((n, n), (n, n), (n, 3))),
                                            ("hx_leg_forward_dynamics_derivatives", tau, forward, ((n, n),) * 3)):
                status, got = lib.call(fn, j, q, qd, third, g, f)
                assert status == HX_OK, lib.status_string(status)
                for a, b, shape in zip(got, want, shapes):
                    worst = max(worst, np.abs(a.reshape(shape) - b).max() / (1 + np.abs(b).max()))
                status, got32 = low.call(fn, j, q, qd, third, g, f)
                assert status == HX_OK
                for a, b, shape in zip(got32, got, shapes):
                    worst_float = max(worst_float, np.abs(a - b).max() / max(np.abs(b).max(), 1e-6))
    assert worst <= 1e-7, worst
    assert worst_float <= 2e-3, worst_float


@pytest.mark.parametrize("which", ["a1", "solo12"])
def test_leg_derivatives_against_pinocchio_on_the_original_urdf(which, request):
    """Pinocchio's computeRNEADerivatives and computeABADerivatives on the fixed-base model of the robot's own
    URDF (gravity set to the body-frame g, no foot force: Pinocchio's external forces live in joint frames):
    the leg's block of dtau/dq, dtau/dv, ddq/dq, ddq/dv and M^-1, within 1e-9 of the largest entry."""
    pin = pytest.importorskip("pinocchio")
    from hexgen.check.pinocchio_reference import PinocchioRobot
    robot, _, lib = request.getfixturevalue(which)
    p = PinocchioRobot(robot)
    m, d = p.fixed, p.fixed.createData()
    n, L = robot.leg_dof, robot.num_legs
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(3):
        Q, QD, QDD = rng.uniform(-1, 1, n * L), rng.normal(0, 1.5, n * L), rng.normal(0, 4, n * L)
        g = np.array([0.5, -0.4, -9.81])
        m.gravity.linear = g
        q, v, a = p.configuration(m, p.q_fixed, Q), p.velocity(m, p.q_fixed, QD), p.velocity(m, p.q_fixed, QDD)
        pin.computeRNEADerivatives(m, d, q, v, a)
        dtau_dq, dtau_dv = d.dtau_dq.copy(), d.dtau_dv.copy()
        tau = pin.rnea(m, d, q, v, a).copy()
        pin.computeABADerivatives(m, d, q, v, tau)
        ddq_dq, ddq_dv = d.ddq_dq.copy(), d.ddq_dv.copy()
        Minv = np.triu(d.Minv) + np.triu(d.Minv, 1).T
        for j in range(L):
            cols = p._columns(j)
            s = slice(n * j, n * j + n)
            block = np.ix_(cols, cols)
            status, (gq, gv, _) = lib.call("hx_leg_inverse_dynamics_derivatives", j, Q[s], QD[s], QDD[s], g, np.zeros(3))
            assert status == HX_OK
            status, (fq, fv, ft) = lib.call("hx_leg_forward_dynamics_derivatives", j, Q[s], QD[s], tau[cols], g, np.zeros(3))
            assert status == HX_OK
            for got, want in ((gq, dtau_dq[block]), (gv, dtau_dv[block]), (fq, ddq_dq[block]), (fv, ddq_dv[block]),
                              (ft, Minv[block])):
                worst = max(worst, np.abs(got.reshape(n, n) - want).max() / np.abs(want).max())
    assert worst <= 1e-9, worst


def test_leg_derivatives_refuse_bad_input(paper):
    robot, _, lib = paper
    n = robot.leg_dof
    q, qd, qdd, g, f = _state(np.random.default_rng(1), n)
    for fn in ("hx_leg_inverse_dynamics_derivatives", "hx_leg_forward_dynamics_derivatives"):
        status, outs = lib.call(fn, robot.num_legs, q, qd, qdd, g, f)
        assert status == HX_ERR_LEG_INDEX and all(np.all(o == 0) for o in outs)
        status, outs = lib.call(fn, 0, q, np.r_[np.nan, qd[1:]], qdd, g, f)
        assert status == HX_ERR_NONFINITE_INPUT and all(np.all(o == 0) for o in outs)
        status, outs = lib.call(fn, 0, q, qd, qdd, g, f, null=(5,))   # the first output NULL
        assert status == HX_ERR_NULL and all(np.all(o == 0) for o in outs[1:])
        status, outs = lib.call(fn, 0, q, qd, qdd, g, f, null=(2,))   # an input NULL
        assert status == HX_ERR_NULL and all(np.all(o == 0) for o in outs)
