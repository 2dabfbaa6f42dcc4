"""`hexgen verify` rows of the leg derivative kernels (issue 27): hx_leg_inverse_dynamics_derivatives and
hx_leg_forward_dynamics_derivatives against central differences of the NumPy Newton-Euler (every
description), and against Pinocchio's analytical derivatives (computeRNEADerivatives,
computeABADerivatives) on the original URDF of an imported robot, foot unloaded (Pinocchio's external
forces are joint-frame wrenches; the foot-force columns are checked by the finite differences).

Steps of the differences: 1e-5 rad in q (truncation ~1e-10); 1e-3 in qd, f and tau, in which the dynamics
are quadratic or linear, so that central differences are exact but for round-off."""

from __future__ import annotations

import numpy as np

from ..description.model import Robot
from . import pinocchio_reference
from .reference import LegReference
from .results import FINITE_DIFF, ROUND_OFF, Accumulator, CheckResult, State

INVERSE, FORWARD = "hx_leg_inverse_dynamics_derivatives", "hx_leg_forward_dynamics_derivatives"
ROWS = ("inverse_dynamics_derivatives", "forward_dynamics_derivatives")


def available(lib) -> bool:
    return INVERSE in lib._signatures


def _central(fun, x, h):
    return np.column_stack([(fun(x + h * e) - fun(x - h * e)) / (2 * h) for e in np.eye(len(x))])


def finite_difference_references(ref: LegReference, q, qd, qdd, g, f):
    """Central differences of the NumPy Newton-Euler (steps in the module's docstring): tau = the inverse
    dynamics of (q, qd, qdd), (dtau/dq, dtau/dqd, dtau/df) and, at that tau, (dqdd/dq, dqdd/dqd, dqdd/dtau)."""
    tau = ref.inverse_dynamics(q, qd, qdd, g, f)
    inverse = (_central(lambda x: ref.inverse_dynamics(x, qd, qdd, g, f), q, 1e-5),
               _central(lambda x: ref.inverse_dynamics(q, x, qdd, g, f), qd, 1e-3),
               _central(lambda x: ref.inverse_dynamics(q, qd, qdd, g, x), f, 1e-3))
    forward = (_central(lambda x: ref.forward_dynamics(x, qd, tau, g, f), q, 1e-5),
               _central(lambda x: ref.forward_dynamics(q, x, tau, g, f), qd, 1e-3),
               _central(lambda x: ref.forward_dynamics(q, qd, x, g, f), tau, 1e-3))
    return tau, inverse, forward


def against_finite_differences(robot: Robot, lib, samples: int, seed: int) -> list[CheckResult]:
    st = State(robot, seed)
    acc = {name: Accumulator(name, "central differences of NumPy RNEA", FINITE_DIFF, floor=1.0) for name in ROWS}
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        for _ in range(samples):
            q, qd, qdd, g, f = st.leg(leg)
            tau, want_inv, want_fwd = finite_difference_references(ref, q, qd, qdd, g, f)
            for name, fn, third, want in ((ROWS[0], INVERSE, qdd, want_inv), (ROWS[1], FORWARD, tau, want_fwd)):
                status, got = lib.call(fn, j, q, qd, third, g, f)
                acc[name].add(np.concatenate(got) if status == 0 else np.full(sum(w.size for w in want), np.inf),
                              np.concatenate([w.reshape(-1) for w in want]))
    return [a.r for a in acc.values()]


def against_pinocchio(robot: Robot, lib, samples: int, seed: int, torque_floor: float = 1e-12) -> list[CheckResult]:
    """Rows against Pinocchio on the original URDF (the caller has checked that it loads). torque_floor: the
    legs' gravity-torque scale (N*m), the floor of the inverse-dynamics row's relative error per rad -- a leg
    of a few grams has derivatives near 1e-12, where a relative error says nothing."""
    import pinocchio as pin
    ref = pinocchio_reference.PinocchioRobot(robot)
    m, d = ref.fixed, ref.fixed.createData()
    st = State(robot, seed)
    acc = {name: Accumulator(name, "Pinocchio RNEA/ABA derivatives, original URDF", ROUND_OFF) for name in ROWS}
    acc[ROWS[0]].floor = torque_floor
    n, L = robot.leg_dof, robot.num_legs
    for _ in range(samples):
        legs = [st.leg(leg) for leg in robot.legs]
        Q, QD, QDD = (np.concatenate([s[k] for s in legs]) for k in range(3))
        g = legs[0][3]
        m.gravity.linear = np.asarray(g, float)
        q, v, a = ref.configuration(m, ref.q_fixed, Q), ref.velocity(m, ref.q_fixed, QD), ref.velocity(m, ref.q_fixed, QDD)
        pin.computeRNEADerivatives(m, d, q, v, a)
        dq, dv = d.dtau_dq.copy(), d.dtau_dv.copy()
        tau = pin.rnea(m, d, q, v, a).copy()
        pin.computeABADerivatives(m, d, q, v, tau)
        fq, fv, Minv = d.ddq_dq.copy(), d.ddq_dv.copy(), np.triu(d.Minv) + np.triu(d.Minv, 1).T
        for j in range(L):
            cols, s = ref._columns(j), slice(n * j, n * j + n)
            block = np.ix_(cols, cols)
            status, got = lib.call(INVERSE, j, Q[s], QD[s], QDD[s], g, np.zeros(3))
            acc[ROWS[0]].add(np.concatenate(got[:2]) if status == 0 else np.inf,
                             np.concatenate([dq[block].reshape(-1), dv[block].reshape(-1)]))
            status, got = lib.call(FORWARD, j, Q[s], QD[s], tau[cols], g, np.zeros(3))
            acc[ROWS[1]].add(np.concatenate(got) if status == 0 else np.inf,
                             np.concatenate([fq[block].reshape(-1), fv[block].reshape(-1), Minv[block].reshape(-1)]))
    return [a.r for a in acc.values()]
