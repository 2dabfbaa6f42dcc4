"""Random valid descriptions generate, build and agree with the NumPy reference (issue 12, section 4).

Hypothesis draws whole robots: 1-6 legs of 1-4 joints, special and arbitrary angles in every MDH
parameter, offsets of either sign, physical link inertias, and names that may collide with C or with
hexgen's own identifiers. Each one either loads and then generates, compiles warning-free (-Werror) and
matches the NumPy Newton-Euler at random joint angles (and its base parameters the numeric QR), or is refused with a one-line DescriptionError.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexgen.toolchain.model import build_model
from hexgen.check.base_numeric import check_base_parameters
from hexgen.check.reference import LegReference
from hexgen.description import DescriptionError
from hexgen.description.loader import load_robot_text
from hexgen.symbolic.base_parameters import base_parameters

NAMES = st.one_of(st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,10}", fullmatch=True),
                  st.sampled_from(["dof", "robot", "leg", "int", "main", "HX", "hx_leg", "num_legs", "kernel", "q"]))
def _plain(x: float) -> float:
    """Descriptions write plain numbers: exponents beyond +-60 are refused by design (issue 12)."""
    return 0.0 if abs(x) < 1e-9 else x


ANGLES = st.one_of(st.sampled_from(["0 deg", "90 deg", "-90 deg", "180 deg", "-180 deg", "270 deg", "45 deg",
                                    "3.141592653589793 rad", "0 rad"]),
                   st.floats(-180, 180, allow_nan=False).map(lambda a: f"{_plain(a)!r} deg"))
LENGTHS = st.floats(-0.2, 0.2, allow_nan=False).map(lambda x: f"{_plain(x)!r} m")


@st.composite
def link(draw):
    a, b = draw(st.floats(1e-4, 1e-2)), draw(st.floats(1e-4, 1e-2))
    c = abs(a - b) + draw(st.floats(0.05, 0.95)) * 2 * min(a, b)   # strictly between |a - b| and a + b
    com = [_plain(draw(st.floats(-0.1, 0.1))) for _ in range(3)]
    return (f'mass = "{draw(st.floats(0.01, 2.0))!r} kg"\n'
            f'com = {{ unit = "m", xyz = [{com[0]!r}, {com[1]!r}, {com[2]!r}] }}\n'
            f'inertia = {{ unit = "kg*m^2", xx = {a!r}, yy = {b!r}, zz = {c!r} }}\n')


@st.composite
def robot_text(draw):
    dof, legs = draw(st.integers(1, 4)), draw(st.integers(1, 6))
    model = draw(NAMES)
    out = ['format = 1', '[robot]', f'name = "{draw(NAMES)}"', 'gravity = "9.81 m/s^2"',
           '[body]', 'mass = "2 kg"', 'inertia = { unit = "kg*m^2", xx = 0.02, yy = 0.03, zz = 0.04 }',
           '[contact]', 'friction = 0.6', f'[leg_models.{model}]']
    for k in range(dof):
        out.append(f"[[leg_models.{model}.joints]]")
        out.append(f'name = "{draw(NAMES)}{k}"')
        if k:
            out += [f'gamma = "{draw(ANGLES)}"', f'b = "{draw(LENGTHS)}"', f'alpha = "{draw(ANGLES)}"', f'd = "{draw(LENGTHS)}"']
        out += [f'theta_offset = "{draw(ANGLES)}"', f'r = "{draw(LENGTHS)}"', 'lower = "-2 rad"', 'upper = "2 rad"',
                'torque_max = "10 N*m"', 'motor_inertia = "0 kg*m^2"', 'stand = "0 rad"', f"[leg_models.{model}.joints.link]", draw(link())]
    out += [f"[leg_models.{model}.contact]", f'gamma = "{draw(ANGLES)}"', 'b = "0 m"', f'alpha = "{draw(ANGLES)}"',
            f'd = "{draw(st.floats(0.05, 0.3))!r} m"', 'theta = "0 deg"', 'r = "0 m"']
    for i in range(legs):
        out += ["[[legs]]", f'name = "{draw(NAMES)}{i}"', f'model = "{model}"',
                f'mount = {{ gamma = "{draw(ANGLES)}", d = "{_plain(draw(st.floats(0.0, 0.3)))!r} m", alpha = "{draw(ANGLES)}" }}']
    return "\n".join(out) + "\n"


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(text=robot_text(), seed=st.integers(0, 2**31 - 1))
def test_random_valid_descriptions_generate_build_and_match_numpy(tmp_path_factory, text, seed):
    folder = tmp_path_factory.mktemp("random")
    path = folder / "robot.toml"
    path.write_text(text)
    try:
        robot = load_robot_text(text, path)
        _, lib = build_model(robot, folder / "out")   # -Werror builds: a warning is a failure here
    except DescriptionError as e:      # a name that makes a C identifier twice (checked when generating): refused, says how
        assert "fix:" in str(e) and str(e).count("\n") == 1, str(e)
        return
    rng = np.random.default_rng(seed)
    for j, leg in enumerate(robot.legs):
        # the symbolic base parameters against a numeric QR of an independent regressor; the generated
        # regressor against the generated inverse dynamics
        base = base_parameters(leg.model)
        check = check_base_parameters(leg, base, samples=12, seed=seed % 1000)
        # the combinations hold for every geometry; the count too, unless two axes are within 1e-3 rad of
        # parallel or perpendicular without being so: a parameter identifiable in exact arithmetic then moves
        # the torques by ~1e-7 of the others and a QR at double precision sees a lower rank
        near = any(0 < abs(v) < 1e-3 for jt in leg.model.joints[1:]
                   for v in (math.sin(jt.alpha.radians), math.cos(jt.alpha.radians)))
        assert check.combination_error < 1e-9 and (check.ok or near), (leg.name, check)
        q, qd, qdd = rng.uniform(-2, 2, (3, leg.model.dof))
        tau = lib.leg_inverse_dynamics(j, q, qd, qdd, np.array([0.0, 0.0, -9.81]), np.zeros(3))
        Y = lib.leg_regressor(j, q, qd, qdd, np.array([0.0, 0.0, -9.81]))
        pi_b = lib.leg_base_parameters(j)
        # relative to the terms summed; measured up to 3e-10 on random geometries with axes 0.001 deg off
        # parallel (the real robots of tests/test_regressor.py hold 1e-12): not yet explained, see docs/identification.md
        assert np.abs(Y @ pi_b - tau).max() <= 1e-9 * max((np.abs(Y) @ np.abs(pi_b)).max(), 1.0)
        ref = LegReference(leg)
        for _ in range(3):
            q = rng.uniform(-2, 2, leg.model.dof)
            for got, want in ((lib.leg_fk(j, q), ref.fk(q)), (lib.leg_mass_matrix(j, q), ref.mass_matrix(q))):
                assert np.max(np.abs(got - want)) <= 1e-9 * max(np.max(np.abs(want)), 1e-3)
