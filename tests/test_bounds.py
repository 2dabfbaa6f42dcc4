"""Generation-time overflow bounds (hexgen.emit.bounds) and the wrappers that rely on them.

A wrapper whose kernel is a polynomial skips its output check when every input other than the joint
angles is below 2^limit. These tests check the bound on a hand-computed case, then drive the generated
C right up to each limit (results must stay finite: a wrong bound would overflow with status OK) and
far past it (the output check must then catch the overflow).
"""

from __future__ import annotations

import math
import re

import casadi as ca
import numpy as np
import pytest

from hexgen.emit.bounds import free_input_exponent, max_log2

HX_OK, HX_ERR_NONFINITE_OUTPUT = 0, 6
LIMITED = ["hx_leg_jdot_qd", "hx_leg_kinetic_energy", "hx_leg_bias", "hx_leg_inverse_dynamics", "hx_leg_kinematics",
           "hx_robot_kinematics", "hx_leg_model", "hx_robot_model", "hx_robot_inverse_dynamics", "hx_legs_inverse_dynamics",
           "hx_robot_inverse_dynamics_unloaded"]


def test_bound_of_a_small_polynomial():
    c, x = ca.SX.sym("c"), ca.SX.sym("x", 2)
    f = ca.Function("f", [c, x], [x[0] * x[1] * c + 3 - x[0] ** 2])
    # |c| <= 1, |x| <= 2^10: the largest value is |x0 x1 c| + 3 + x0^2 <= 2^21 + 3
    assert math.isclose(max_log2(f, [0.0, 10.0]), math.log2(2**21 + 3))
    # below 2^1020 everywhere: 2 e + 1 <= 1020 (double), 2 e + 1 <= 124 (float)
    assert free_input_exponent(f, {0}, "double") == 509
    assert free_input_exponent(f, {0}, "float") == 61
    with pytest.raises(ValueError):
        max_log2(ca.Function("g", [x], [x[0] / x[1]]), [0.0])


def _limit(gen, name: str) -> int | None:
    body = re.search(r"\nint %s\(.*?\n\}\n" % name, (gen / "hexgen.c").read_text(), re.S).group(0)
    m = re.search(r"HX_RT_POW2_BITS\((\d+)\)", body)
    return int(m.group(1)) if m else None


def _call(lib, name, scale, rng):
    _, sizes, _ = lib._signatures[name]
    q = rng.uniform(-3.0, 3.0, sizes[0])
    others = [rng.choice([-1.0, 1.0], n) * scale * rng.uniform(0.5, 1.0, n) for n in sizes[1:]]
    leg = (0,) if name.startswith("hx_leg_") else ()
    return lib.call(name, *leg, q, *others)


@pytest.mark.parametrize("name", LIMITED)
def test_inputs_up_to_the_limit_stay_finite(paper, name):
    _, gen, lib = paper
    e = _limit(gen, name)
    assert e is not None and e > 400, e            # far above any physical input, in double
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(30):
        status, outs = _call(lib, name, 2.0 ** e, rng)
        assert status == HX_OK, status
        assert all(np.all(np.isfinite(o)) for o in outs)
        worst = max(worst, max(float(np.max(np.abs(o))) for o in outs))
    assert worst > 2.0 ** 900, worst               # the inputs did reach the range where overflow is near


@pytest.mark.parametrize("name", LIMITED)
def test_inputs_past_the_limit_are_checked(paper, name):
    _, gen, lib = paper
    e = _limit(gen, name)
    rng = np.random.default_rng(4)
    seen_overflow = False
    for _ in range(30):
        status, outs = _call(lib, name, 2.0 ** (e + 20), rng)
        if status == HX_OK:
            assert all(np.all(np.isfinite(o)) for o in outs)
        else:
            assert status == HX_ERR_NONFINITE_OUTPUT and not any(o.any() for o in outs), status
            seen_overflow = True
    assert seen_overflow


def test_polynomials_of_cos_sin_have_no_check_and_others_keep_theirs(paper):
    _, gen, _ = paper
    text = (gen / "hexgen.c").read_text()
    for name in ("hx_leg_fk", "hx_leg_jacobian", "hx_leg_mass_matrix"):
        body = re.search(r"\nint %s\(.*?\n\}\n" % name, text, re.S).group(0)
        assert "hx_leave" not in body and "bounded" in body, name
    for name in ("hx_leg_forward_dynamics", "hx_leg_ik"):         # division / square root: always checked
        body = re.search(r"\nint %s\(.*?\n\}\n" % name, text, re.S).group(0)
        assert "HX_RT_POW2_BITS" not in body and "return hx_leave(" in body, name


def test_unloaded_inverse_dynamics_shares_the_limit(paper):
    """f = 0 takes the kernel without foot-force terms; the wrapper's one input limit must hold for it
    too (the generator takes the smaller of the two kernels' limits)."""
    _, gen, lib = paper
    e = _limit(gen, "hx_leg_inverse_dynamics")
    rng = np.random.default_rng(5)
    worst, seen_overflow = 0.0, False
    for _ in range(30):
        q = rng.uniform(-3.0, 3.0, 3)
        big = [rng.choice([-1.0, 1.0], 3) * 2.0 ** e * rng.uniform(0.5, 1.0, 3) for _ in range(3)]
        status, (tau,) = lib.call("hx_leg_inverse_dynamics", 0, q, *big, np.zeros(3))
        assert status == HX_OK and np.all(np.isfinite(tau)), status
        worst = max(worst, float(np.max(np.abs(tau))))
        past = [b * 2.0**20 for b in big]
        status, (tau,) = lib.call("hx_leg_inverse_dynamics", 0, q, *past, np.zeros(3))
        assert status == HX_OK and np.all(np.isfinite(tau)) or status == HX_ERR_NONFINITE_OUTPUT and not tau.any()
        seen_overflow |= status == HX_ERR_NONFINITE_OUTPUT
    assert worst > 2.0 ** 900 and seen_overflow, worst
