"""Operation counts of the generated kernels (SymForce-style op-count tests).

The counts are deterministic: a change to the derivation or the printer that costs operations fails
here and has to be looked at (then the bounds below are updated on purpose, with docs/benchmarks.md's
op-count table). Correctness of the grouped kernels is proven elsewhere against the NumPy Newton-Euler,
MuJoCo and Pinocchio (tests/test_verify.py, tests/test_urdf_import.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hexgen.description import load_robot
from hexgen.emit.generate import generate

ROOT = Path(__file__).resolve().parents[1]

# Upper bounds measured 2026-12-15 (docs/benchmarks.md "Operation counts"); issue-16 targets in comments.
PAPER_LEG = {
    "mass_matrix": 19,             # target <= 25 (textbook 31)
    "inverse_dynamics_free": 108,  # target <= 100 (textbook 137): missed
    "inverse_dynamics": 134,       # target <= 130 (textbook 179): missed
    "forward_dynamics": 151,       # target <= 120 (textbook 197): missed
    "bias": 93,
    "kinetic_energy": 34,
    "model": 180,
}
ROBOT = {"robot_inverse_dynamics": 1616, "robot_inverse_dynamics_unloaded": 1465}


@pytest.fixture(scope="module")
def hexapod_counts():
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    counts = {}
    for grouped in (True, False):
        kernels = generate(robot, grouped=grouped).kernels
        counts[grouped] = {k.kind: k.ops.total for k in kernels}
    return counts


def test_paper_leg_counts_within_bounds(hexapod_counts):
    grouped = hexapod_counts[True]
    over = {k: (grouped[k], bound) for k, bound in {**PAPER_LEG, **ROBOT}.items() if grouped[k] > bound}
    assert not over, f"kernels grew (count, bound): {over}"


def test_base_parameters_never_cost_operations(hexapod_counts):
    grouped, standard = hexapod_counts[True], hexapod_counts[False]
    assert grouped.keys() == standard.keys()
    assert all(grouped[k] <= standard[k] for k in grouped), {k: (grouped[k], standard[k]) for k in grouped}
    # the dynamics kernels gain, the kinematics ones are untouched
    for k in ("mass_matrix", "inverse_dynamics_free", "forward_dynamics", "robot_inverse_dynamics"):
        assert grouped[k] < standard[k]
    for k in ("fk", "jacobian", "kinematics"):
        assert grouped[k] == standard[k]
