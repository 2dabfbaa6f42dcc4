"""The base-parameter regressor (issue 15, part 1): symbolic grouping against a numeric QR, the generated
hx_leg_regressor against the generated inverse dynamics and against the NumPy Newton-Euler with
parameters the test draws at random."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from hexgen.check.base_numeric import _set_parameters, check_base_parameters
from hexgen.check.reference import LegReference
from hexgen.symbolic.base_parameters import base_parameters
from hexgen.symbolic.regressor import KINDS

from conftest import PAPER, ROOT, hexgen_cli_env


@pytest.mark.parametrize("which", ["paper", "quadruped", "a1", "solo12"])
def test_symbolic_base_parameters_match_a_numeric_qr(which, request):
    """Same count and same combinations: W = W_b P on an independent numeric regressor stack."""
    robot = request.getfixturevalue(which)[0]
    for leg in robot.legs:
        base = base_parameters(leg.model)
        check = check_base_parameters(leg, base, samples=30)
        assert check.rank == len(base.base), (leg.name, check)
        assert check.independent and check.combination_error < 1e-9, (leg.name, check)


def test_textbook_grouping_on_the_paper_leg():
    """Khalil's closed forms for gamma = b = 0, written out here: e.g. MX2R = MX2 + d3 M3, ZZ2R = ZZ2 + IA2 + d3^2 M3."""
    from hexgen.description import load_robot
    model = load_robot(PAPER).leg_models[0]
    base = {b.name: b.expression for b in base_parameters(model).base}
    d3 = sp.Rational(model.joints[2].d.numerator, model.joints[2].d.denominator)
    S = {name: sp.Symbol(name, real=True) for name in ("MX2", "M3", "ZZ2", "IA2", "XX2", "YY2", "XX3", "YY3")}
    assert sp.simplify(base["MX2R"] - (S["MX2"] + d3 * S["M3"])) == 0
    assert sp.simplify(base["ZZ2R"] - (S["ZZ2"] + S["IA2"] + d3 ** 2 * S["M3"])) == 0
    assert sp.simplify(base["XX3R"] - (S["XX3"] - S["YY3"])) == 0
    # YY_j, MZ_j and M_j are grouped away for every link; link 1 keeps ZZ1R, MX1 and MY1R only
    assert len(base) == 18 and not any(re.fullmatch(r"(YY|MZ|M)\d+R?", name) for name in base)
    assert [name for name in base if name.endswith("1") or name.endswith("1R")] == ["ZZ1R", "MX1", "MY1R"]


@pytest.mark.parametrize("which", ["paper", "quadruped", "a1"])
def test_generated_regressor_times_base_parameters_is_the_generated_inverse_dynamics(which, request):
    robot, _, lib = request.getfixturevalue(which)
    n = robot.leg_dof
    rng = np.random.default_rng(7)
    for leg in range(robot.num_legs):
        pi_b = lib.leg_base_parameters(leg)
        assert len(pi_b) == len(base_parameters(robot.legs[leg].model).base)
        for _ in range(20):
            q, qd, qdd = rng.uniform(-np.pi, np.pi, n), rng.uniform(-4, 4, n), rng.uniform(-20, 20, n)
            g = rng.normal(size=3) * 5
            tau = lib.leg_inverse_dynamics(leg, q, qd, qdd, g, np.zeros(3))
            Y = lib.leg_regressor(leg, q, qd, qdd, g)
            assert np.abs(Y @ pi_b - tau).max() <= 1e-12 * max(1.0, np.abs(tau).max())


@pytest.mark.parametrize("which", ["paper", "a1"])
def test_generated_regressor_holds_for_parameters_nobody_tuned(which, request):
    """Random standard parameters (chosen here), grouped by the symbolic rules, against the NumPy Newton-Euler."""
    robot, _, lib = request.getfixturevalue(which)
    n, k = robot.leg_dof, len(KINDS)
    rng = np.random.default_rng(3)
    for leg_index, leg in enumerate(robot.legs[:2]):
        base = base_parameters(leg.model)
        P = np.array(base.coefficients())
        ref = LegReference(leg)
        for _ in range(5):
            pi = rng.uniform(-0.05, 0.05, k * n)
            pi[[k * j + KINDS.index("M") for j in range(n)]] = rng.uniform(0.2, 2.0, n)
            _set_parameters(ref, pi)
            q, qd, qdd = rng.uniform(-np.pi, np.pi, n), rng.uniform(-4, 4, n), rng.uniform(-20, 20, n)
            g = np.array([0.0, 0.0, -9.81])
            tau = ref.inverse_dynamics(q, qd, qdd, g, np.zeros(3))
            Y = lib.leg_regressor(leg_index, q, qd, qdd, g)
            np.testing.assert_allclose(Y @ (P @ pi), tau, atol=1e-11 * max(1.0, np.abs(tau).max()))


def test_regressor_bad_input_gives_a_status_and_zeros(paper):
    robot, _, lib = paper
    n, nb = robot.leg_dof, lib.max_base_parameters
    z = np.zeros(n)
    for args, status in (((9, z, z, z, np.zeros(3)), 2), ((0, np.full(n, np.nan), z, z, np.zeros(3)), 3),
                         ((0, z, z, z, np.array([0, 0, np.inf])), 3), ((0, z, np.full(n, 1e200), z, np.zeros(3)), 6)):
        code, (Y,) = lib.call("hx_leg_regressor", *args)
        assert code == status and np.all(Y == 0)
    code, (Y,) = lib.call("hx_leg_regressor", 0, z, z, z, np.zeros(3), null=(1,))
    assert code == 1 and np.all(Y == 0) and Y.size == n * nb
    assert lib._lib.hx_leg_base_parameter_count(6) == -2 and lib._lib.hx_leg_base_parameter_name(0, 99) is None


def test_info_prints_the_base_parameters():
    r = subprocess.run([sys.executable, "-m", "hexgen.cli", "info", str(PAPER), "--base-parameters"],
                       capture_output=True, text=True, env=hexgen_cli_env(), cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "18 base parameters of 33 standard ones" in r.stdout
    assert "ZZ1R = ZZ1 + IA1 + YY2 + YY3 + 0.04*M3" in r.stdout
    assert "full robot: 154 base parameters of 208 standard ones" in r.stdout
    assert "M0R = M0 + front_left.M1 + front_left.M2 + front_left.M3 + rear_left.M1" in r.stdout
