"""The generated C agrees with every independent reference, and the verification can fail."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import numpy as np
import pytest

from hexgen.check.verify import format_table, verify
from hexgen.check.reference import LegReference
from hexgen.description import load_robot

from conftest import PAPER


def test_all_checks_pass(any_robot):
    robot, _, lib = any_robot
    results = verify(robot, lib, samples=25, seed=7)
    table = format_table(results)
    failed = [r for r in results if not r.passed and not r.skipped]
    assert not failed, table
    references = {r.reference for r in results if not r.skipped}
    assert {"NumPy RNEA", "MuJoCo (fixed base)", "MuJoCo mj_inverse (free base)"} <= references
    # round-off agreement, as the issue demands (<= 1e-9 relative), on every non-FD check
    for r in results:
        if not r.skipped and r.tolerance == 1e-9:
            assert r.max_rel <= 1e-9, r


def test_verification_catches_a_wrong_model(tmp_path):
    """Generate C for a robot whose tibia is 10 g heavier and check it against the true description."""
    robot = load_robot(PAPER)
    model = robot.leg_models[0]
    tibia = model.joints[2]
    heavier = dataclasses.replace(tibia, link=dataclasses.replace(tibia.link, mass=tibia.link.mass + Fraction(1, 100)))
    wrong_model = dataclasses.replace(model, joints=model.joints[:2] + (heavier,))
    wrong = dataclasses.replace(robot, leg_models=(wrong_model,),
                                legs=tuple(dataclasses.replace(leg, model=wrong_model) for leg in robot.legs))
    from hexgen.toolchain import build_host
    from hexgen.emit.generate import generate
    from hexgen.emit.writer import write_tree
    from hexgen.runtime import HexgenLibrary
    gen = write_tree(generate(wrong).files, tmp_path / "gen")
    lib = HexgenLibrary(build_host(gen, tmp_path / "build"), gen / "hexgen.json")
    results = {(r.check, r.reference): r for r in verify(robot, lib, samples=5, seed=1)}
    for key in [("mass_matrix", "NumPy RNEA"), ("bias", "NumPy RNEA"), ("mass_matrix", "MuJoCo (fixed base)"),
                ("robot_inverse_dynamics", "MuJoCo mj_inverse (free base)")]:
        assert not results[key].passed, key
    # kinematics does not depend on masses: those still pass
    assert results[("fk", "NumPy RNEA")].passed


def test_reference_matches_a_hand_derivation_of_the_paper_leg():
    """Textbook planar 2R terms of M for the paper's leg (diagonal inertias, CoM on the link axes).

    Independent of both the symbolic path and the NumPy reference: written from the geometry.
    The paper's Sec. 3.2.4 also states M12 = M13 = 0 for this leg.
    """
    robot = load_robot(PAPER)
    leg = robot.legs[0]
    ref = LegReference(leg)
    j = leg.model.joints
    m2, m3 = float(j[1].link.mass), float(j[2].link.mass)
    c2, c3 = float(j[1].link.com[0]), float(j[2].link.com[0])
    l2 = float(j[2].d)
    Izz2, Izz3 = float(j[1].link.inertia[2][2]), float(j[2].link.inertia[2][2])
    Ia = [float(x.motor_inertia) for x in j]
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 3)
        M = ref.mass_matrix(q)
        c = np.cos(q[2])
        assert M[2, 2] == pytest.approx(Izz3 + m3 * c3**2 + Ia[2], rel=1e-12)
        assert M[1, 2] == pytest.approx(Izz3 + m3 * (c3**2 + l2 * c3 * c), rel=1e-12)
        assert M[1, 1] == pytest.approx(Izz2 + m2 * c2**2 + Izz3 + m3 * (l2**2 + c3**2 + 2 * l2 * c3 * c) + Ia[1], rel=1e-12)
        assert abs(M[0, 1]) < 1e-15 and abs(M[0, 2]) < 1e-15


def test_textbook_rnea_count_is_checked_and_larger(tmp_path):
    """benchmarks/textbook_rnea.py checks its RNEA against the reference before counting it."""
    import subprocess
    import sys
    from conftest import ROOT
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "textbook_rnea.py"), "--no-record"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    total = int(words[words.index("operations") - 1])
    assert total > 178
