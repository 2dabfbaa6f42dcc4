"""`hexgen verify` rows for an imported robot: the generated C against Pinocchio on the original URDF.

Every leg function at random states (all legs at once, q within the joint limits), the IK round trip
through Pinocchio's own forward kinematics, the platform's inertia as Pinocchio lumps it, and the
full-robot inverse dynamics with foot forces on a moving platform. Tolerance ROUND_OFF (1e-9)
relative to the size of each result (for the bias: of its gravity terms).
"""

from __future__ import annotations

import numpy as np

from ..description.model import Robot
from . import derivative_checks, pinocchio_reference
from .results import ROUND_OFF, Accumulator, CheckResult, State, robot_state

REFERENCE = "Pinocchio (original URDF)"
MUJOCO = "MuJoCo (original URDF)"
LEG_CHECKS = ("fk", "jacobian", "jdot_qd", "mass_matrix", "kinetic_energy", "bias", "inverse_dynamics", "forward_dynamics")
ROWS = LEG_CHECKS + ("ik", "platform_inertia", "robot_inverse_dynamics")
KINEMATIC_ROWS = ("fk", "jacobian", "jdot_qd", "ik")


def skipped_rows(why: str) -> list[CheckResult]:
    return [CheckResult(name, REFERENCE, 0, 0.0, 0.0, ROUND_OFF, skipped=why) for name in ROWS]


def against_mujoco(robot: Robot, lib, samples: int, seed: int) -> list[CheckResult]:
    """The full-robot inverse dynamics against MuJoCo's mj_inverse on the original URDF."""
    if robot.urdf is None:
        return []
    skip = lambda why: [CheckResult("robot_inverse_dynamics", MUJOCO, 0, 0.0, 0.0, ROUND_OFF, skipped=why)]
    from . import mujoco_reference
    if not mujoco_reference.available():
        return skip("MuJoCo not installed (pip install 'hexgen[verify]')")
    problem = pinocchio_reference.source_problem(robot)
    if problem:
        return skip(problem)
    if robot.urdf.frozen:
        return skip("frozen joints: MuJoCo's root body would not include the frozen limbs (Pinocchio's rows do)")
    if robot.urdf.inertials == "identified":
        return skip("the legs' inertial parameters were identified (urdf.inertials): not the URDF's any more")
    from .mujoco_urdf import MujocoUrdf
    try:
        ref = MujocoUrdf(robot)
    except ValueError as e:   # zero-mass links with an inertia, which MuJoCo ignores
        return skip(f"MuJoCo cannot take this URDF as it is: {str(e).splitlines()[0][:150]}")
    st = State(robot, seed)
    acc = Accumulator("robot_inverse_dynamics", MUJOCO, ROUND_OFF)
    for _ in range(samples):
        Q, QD, QDD, F, g, w, dw, a = robot_state(robot, st)
        tau, wrench = ref.inverse_dynamics(Q, QD, QDD, F, g, w, dw, a, body_velocity=st.rng.normal(size=3))
        acc.add(np.concatenate(lib.robot_inverse_dynamics(Q, QD, QDD, F, g, w, dw, a)), np.concatenate([tau, wrench]))
    return [acc.r]


def against_pinocchio(robot: Robot, lib, samples: int, seed: int, bias_floor: float) -> list[CheckResult]:
    if robot.urdf is None:
        return []
    if not pinocchio_reference.available():
        return skipped_rows("Pinocchio not installed (pip install 'hexgen[verify]')")
    problem = pinocchio_reference.source_problem(robot)
    if problem and "changed" in problem:   # the description no longer describes that file: a failure, not a skip
        return [CheckResult("urdf_source", REFERENCE, 1, float("inf"), float("inf"), ROUND_OFF)] + skipped_rows(problem)
    if problem:
        return skipped_rows(problem)
    ref = pinocchio_reference.PinocchioRobot(robot)
    st = State(robot, seed)
    acc = {name: Accumulator(name, REFERENCE, ROUND_OFF) for name in ROWS}
    acc["bias"].floor = bias_floor
    n = robot.leg_dof
    for _ in range(samples):
        legs = [st.leg(leg) for leg in robot.legs]
        Q, QD, QDD = (np.concatenate([s[k] for s in legs]) for k in range(3))
        F, g = np.concatenate([s[4] for s in legs]), legs[0][3]
        for j, want in enumerate(ref.legs(Q, QD, QDD, g, F)):
            q, qd, qdd, f = Q[j * n:(j + 1) * n], QD[j * n:(j + 1) * n], QDD[j * n:(j + 1) * n], F[3 * j:3 * j + 3]
            acc["fk"].add(lib.leg_fk(j, q), want["fk"])
            acc["jacobian"].add(lib.leg_jacobian(j, q), want["jacobian"])
            acc["jdot_qd"].add(lib.leg_jdot_qd(j, q, qd), want["jdot_qd"])
            acc["mass_matrix"].add(lib.leg_mass_matrix(j, q), want["mass_matrix"])
            acc["kinetic_energy"].add(lib.leg_kinetic_energy(j, q, qd), want["kinetic_energy"])
            acc["bias"].add(lib.leg_bias(j, q, qd, g), want["bias"])
            acc["inverse_dynamics"].add(lib.leg_inverse_dynamics(j, q, qd, qdd, g, f), want["inverse_dynamics"])
            tau, qdd_pin = want["forward_dynamics"]
            # qdd = M^-1 (tau + J^T f - H): relative to the size of those terms through M^-1
            terms = np.abs(np.linalg.inv(want["mass_matrix"])) @ (np.abs(tau) + np.abs(want["jacobian"].T @ f) + np.abs(want["bias"]))
            acc["forward_dynamics"].add(lib.leg_forward_dynamics(j, q, qd, tau, g, f), qdd_pin, scale=float(terms.max()))
        _ik_round_trip(robot, lib, ref, Q, acc["ik"])
        Q, QD, QDD, F, g, w, dw, a = robot_state(robot, st)
        tau, wrench = ref.robot_inverse_dynamics(Q, QD, QDD, F, g, w, dw, a, body_velocity=st.rng.normal(size=3))
        acc["robot_inverse_dynamics"].add(np.concatenate(lib.robot_inverse_dynamics(Q, QD, QDD, F, g, w, dw, a)),
                                          np.concatenate([tau, wrench]))
    body = robot.body
    acc["platform_inertia"].add([float(body.mass)] + [float(v) for row in body.inertia for v in row],
                                [ref.body_mass] + list(ref.body_inertia.ravel()))
    if robot.urdf.inertials == "identified":   # the URDF's masses are not the description's any more
        why = ("the legs' inertial parameters were identified (urdf.inertials): the dynamics are the NumPy "
               "reference's rows on the written parameters; the URDF's kinematics are compared here")
        return [a.r if name in KINEMATIC_ROWS + ("platform_inertia",) else
                CheckResult(name, REFERENCE, 0, 0.0, 0.0, ROUND_OFF, skipped=why) for name, a in acc.items()]
    rows = [a.r for a in acc.values()]
    if derivative_checks.available(lib):
        rows += derivative_checks.against_pinocchio(robot, lib, max(3, samples // 10), seed + 1, bias_floor)
    return rows


def _ik_round_trip(robot, lib, ref, Q, acc):
    """FK_pinocchio(IK_hexgen(p)) = p for feet p that Pinocchio puts at random joint angles."""
    n = robot.leg_dof
    targets = ref.foot_positions(Q)
    solved = Q.copy()
    for j, p in enumerate(targets):
        solved[j * n:(j + 1) * n] = lib.leg_ik(j, p)
    for p, back in zip(targets, ref.foot_positions(solved)):
        acc.add(back, p)
