"""What a check reports (CheckResult), how samples accumulate into it, and the seeded random states."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..description.model import Robot

ROUND_OFF = 1e-9
FINITE_DIFF = 1e-6
FLOAT_BUDGET = 1e-4


@dataclass
class CheckResult:
    check: str
    reference: str
    samples: int
    max_abs: float
    max_rel: float
    tolerance: float
    skipped: str = ""

    @property
    def passed(self) -> bool:
        return not self.skipped and self.max_rel <= self.tolerance

    def as_dict(self) -> dict:
        d = asdict(self)
        d["passed"] = self.passed
        return d


class Accumulator:
    def __init__(self, check, reference, tolerance, floor=1e-12):
        self.r = CheckResult(check, reference, 0, 0.0, 0.0, tolerance)
        self.floor = floor

    def add(self, got, want, scale: float = 0.0):
        """One sample; relative to max(|want|, floor, scale): ``scale`` is the size of the terms the result
        is computed from, where it can be much smaller than they are (a solve with cancelling terms)."""
        got, want = np.atleast_1d(np.asarray(got, float)), np.atleast_1d(np.asarray(want, float))
        err = float(np.max(np.abs(got - want))) if got.size else 0.0
        if not np.all(np.isfinite(got)):
            err = float("inf")
        scale = max(float(np.max(np.abs(want))) if want.size else 0.0, self.floor, scale)
        self.r.samples += 1
        self.r.max_abs = max(self.r.max_abs, err)
        self.r.max_rel = max(self.r.max_rel, err / scale)


class State:
    """Seeded random leg states: q within the joint limits, moderate rates, loads and gravity directions."""

    def __init__(self, robot: Robot, seed: int):
        self.rng = np.random.default_rng(seed)
        self.robot = robot

    def leg(self, leg):
        joints = leg.model.joints
        q = np.array([self.rng.uniform(j.lower.radians, j.upper.radians) for j in joints])
        n = len(joints)
        qd = self.rng.normal(0, 2.0, n)
        qdd = self.rng.normal(0, 5.0, n)
        g = self.rng.normal(size=3)
        g *= float(self.robot.gravity) / np.linalg.norm(g)
        f = self.rng.normal(0, 20.0, 3)
        return q, qd, qdd, g, f


def robot_state(robot, st):
    legs = [st.leg(leg) for leg in robot.legs]
    Q, QD, QDD = (np.concatenate([s[k] for s in legs]) for k in range(3))
    F = np.concatenate([s[4] for s in legs])
    g = legs[0][3]
    w, dw, a = st.rng.normal(0, 1.0, 3), st.rng.normal(0, 3.0, 3), st.rng.normal(0, 3.0, 3)
    return Q, QD, QDD, F, g, w, dw, a
