"""Verification vectors for targets that cannot run Python: inputs and expected outputs as C tables.

Expected outputs come from the independent references (NumPy Newton-Euler from the MDH rows, quadprog
on the Python force-distribution formulation, the NumPy control law), never from the generated C.
Beside them the outputs of the host build of the same precision are embedded too, so that a target
can report whether it is bit-for-bit equal to the host (a difference of exactly 0) or how far off.

The header written (hx_vectors.h) is test data for c_runtime/firmware/fw_vectors.c, not part of the
generated API. Layouts of inputs and outputs per function are those of hexgen.h / hx_fdp.h /
hx_control.h; errors are max |out - ref| / scale with scale = max(|ref|_inf, floor) (floor = 1 for the
force distribution and the control step, whose tolerances are absolute, in N and N*m).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ..description.model import Robot
from ..emit.render import c_literal
from ..fdp.formulation import build_qp, solve_reference
from .control_reference import reference_step
from .reference import LegReference, RobotReference

# function ids shared with fw_vectors.c
FUNCTIONS = ("fk", "jacobian", "jdot_qd", "mass_matrix", "kinetic_energy", "bias", "inverse_dynamics",
             "forward_dynamics", "ik", "leg_model", "robot_inverse_dynamics", "fdp", "control_step",
             "forward_dynamics_loaded", "leg_kinematics", "mpc", "mpc_warm")

# tolerances per precision: relative for the model (issue 5: 1e-4 in float), absolute for forces/torques
TOLERANCE = {
    "double": {"model": 1e-9, "loaded": 1e-9, "fdp": 1e-6, "control_step": 1e-6, "mpc": 1e-8},   # mpc_warm too
    # forward dynamics under a foot load with torques that nearly balance it (tau ~ J^T f, a supporting
    # leg): qdd = M^-1 (tau + J^T f - H) cancels ~300x, which float cannot avoid: its own, looser budget
    # the horizon QP's forces, relative to the largest: float is good to about cond(H) * eps_float, and the
    # force weight that keeps H invertible makes cond(H) ~1e5..1e6 (docs/mpc.md), hence a percent
    "float": {"model": 1e-4, "loaded": 1e-3, "fdp": 1e-3, "control_step": 1e-3, "mpc": 3e-2},
}
# the firmware images' MPC bound (hx_mpc.h's HX_MPC_MAX_BLOCKS): the vectors' horizon of MPC_STEPS steps with
# half the feet (rounded up) in stance at each, a trot or a tripod gait
MPC_STEPS = 10


def mpc_blocks(robot: Robot) -> int:
    return MPC_STEPS * ((robot.num_legs + 1) // 2)


@dataclass
class Vector:
    function: str
    leg: int
    inputs: np.ndarray
    expected: np.ndarray
    host: np.ndarray
    scale: float
    tolerance: float


def _scale(ref: np.ndarray, absolute: bool) -> float:
    return 1.0 if absolute else max(float(np.max(np.abs(ref))), 1e-9)


def build_vectors(robot: Robot, host_lib, per_leg: int = 2, robot_cases: int = 6, seed: int = 0) -> list[Vector]:
    """Seeded states around the standing posture (the firmware's working range) for every function."""
    precision = host_lib.precision
    rng = np.random.default_rng(seed)
    n, L = robot.leg_dof, robot.num_legs
    tol = TOLERANCE[precision]
    cast = np.float32 if precision == "float" else np.float64
    out: list[Vector] = []

    def r32(x):   # the inputs the target sees: rounded to its precision, references computed from those
        return np.asarray(x, float).astype(cast).astype(float)

    def add(fn, leg, inputs, expected, host, absolute=False, kind="model"):
        inputs, expected, host = (np.asarray(a, float).reshape(-1) for a in (inputs, expected, host))
        out.append(Vector(fn, leg, inputs, expected, host, _scale(expected, absolute), tol[kind]))

    stand = np.array([[float(jt.stand.radians) for jt in leg.model.joints] for leg in robot.legs])
    g = r32([0.0, 0.0, -float(robot.gravity)])
    for j, leg in enumerate(robot.legs):
        ref = LegReference(leg)
        for _ in range(per_leg):
            q = r32(stand[j] + rng.uniform(-0.4, 0.4, n))
            qd, qdd = r32(rng.normal(0, 1.5, n)), r32(rng.normal(0, 4.0, n))
            f = r32(rng.normal(0, 10.0, 3))
            tau = r32(ref.inverse_dynamics(q, qd, qdd, g, f))
            M, h = ref.mass_matrix(q), ref.bias(q, qd, g)
            jd = ref.contact_acceleration(q, qd, np.zeros(n))
            call = lambda name, *args: host_lib.call(name, j, *args)[1]   # noqa: E731
            add("fk", j, q, ref.fk(q), call("hx_leg_fk", q)[0])
            add("jacobian", j, q, ref.jacobian(q), call("hx_leg_jacobian", q)[0])
            add("jdot_qd", j, np.r_[q, qd], jd, call("hx_leg_jdot_qd", q, qd)[0])
            add("mass_matrix", j, q, M, call("hx_leg_mass_matrix", q)[0])
            add("kinetic_energy", j, np.r_[q, qd], [ref.kinetic_energy(q, qd)], call("hx_leg_kinetic_energy", q, qd)[0])
            add("bias", j, np.r_[q, qd, g], h, call("hx_leg_bias", q, qd, g)[0])
            add("inverse_dynamics", j, np.r_[q, qd, qdd, g, f], ref.inverse_dynamics(q, qd, qdd, g, f),
                call("hx_leg_inverse_dynamics", q, qd, qdd, g, f)[0])
            zero = np.zeros(3)
            add("inverse_dynamics", j, np.r_[q, qd, qdd, g, zero], ref.inverse_dynamics(q, qd, qdd, g, zero),
                call("hx_leg_inverse_dynamics", q, qd, qdd, g, zero)[0])   # unloaded foot: the kernel without f
            tau_free = r32(ref.inverse_dynamics(q, qd, qdd, g, zero))   # a swing leg: no foot force
            add("forward_dynamics", j, np.r_[q, qd, tau_free, g, zero], ref.forward_dynamics(q, qd, tau_free, g, zero),
                call("hx_leg_forward_dynamics", q, qd, tau_free, g, zero)[0])
            add("forward_dynamics_loaded", j, np.r_[q, qd, tau, g, f], ref.forward_dynamics(q, qd, tau, g, f),
                call("hx_leg_forward_dynamics", q, qd, tau, g, f)[0], kind="loaded")
            p = r32(ref.fk(q))
            status, (q_ik,) = host_lib.call("hx_leg_ik", j, p)
            if status == 0:   # IK's branch: compare the joint angles that reach p (FK(IK(p)) = p below)
                add("ik", j, p, p, host_lib.call("hx_leg_fk", j, q_ik)[1][0])
            model = np.r_[ref.fk(q), ref.jacobian(q).reshape(-1), jd, M.reshape(-1), h]
            add("leg_model", j, np.r_[q, qd, g], model, call("hx_leg_model", q, qd, g)[0])
            add("leg_kinematics", j, np.r_[q, qd], model[:3 + 3 * n + 3], call("hx_leg_kinematics", q, qd)[0])
    rref = RobotReference(robot)
    for case in range(robot_cases):
        Q = r32((stand + rng.uniform(-0.3, 0.3, stand.shape)).reshape(-1))
        QD, QDD = r32(rng.normal(0, 1.0, n * L)), r32(rng.normal(0, 3.0, n * L))
        F = r32(rng.normal(0, 8.0, 3 * L)) if case % 3 else np.zeros(3 * L)   # every third: no foot loaded
        w, dw, a = r32(rng.normal(0, 0.5, 3)), r32(rng.normal(0, 1.0, 3)), r32(rng.normal(0, 1.0, 3))
        want = np.concatenate(rref.inverse_dynamics(Q, QD, QDD, F, g, w, dw, a))
        got = np.concatenate(host_lib.call("hx_robot_inverse_dynamics", Q, QD, QDD, F, g, w, dw, a)[1])
        add("robot_inverse_dynamics", -1, np.r_[Q, QD, QDD, F, g, w, dw, a], want, got)
    if L >= 3:
        _fdp_and_control(robot, host_lib, rng, stand, g, r32, add, robot_cases)
    if L >= 2:
        _mpc(robot, host_lib, rng, stand, r32, add)
    return out


def _fdp_and_control(robot, lib, rng, stand, g, r32, add, cases):
    n, L = robot.leg_dof, robot.num_legs
    refs = [LegReference(leg) for leg in robot.legs]
    tau_max = np.array([[float(jt.torque_max) for jt in leg.model.joints] for leg in robot.legs])
    masks = [tuple(range(L))] + ([(0, 1, 2), (3, 4, 5)] if L == 6 else [])
    made = tries = 0
    while made < 2 * cases and tries < 50 * cases:
        tries += 1
        contact = masks[tries % len(masks)]
        q = r32(stand + rng.uniform(-0.15, 0.15, stand.shape))
        foot = r32(np.array([r.fk(qj) for r, qj in zip(refs, q)]))
        J = [r.jacobian(qj) for r, qj in zip(refs, q)]
        W = r32(np.concatenate([rng.normal(0, 5, 2), [-rng.uniform(30, 60)], rng.normal(0, 1, 3)]))
        mu = 0.6
        if made < cases:
            qp = build_qp(list(contact), foot, J, W, mu, tau_max)
            x = solve_reference(qp, "quadprog")
            res = lib.fdp_solve(contact, foot, q.reshape(-1), W, mu)
            if x is None or res.status != 0:
                continue
            mask = sum(1 << j for j in contact)
            add("fdp", -1, np.r_[mask, foot.reshape(-1), q.reshape(-1), W, mu], qp.forces(x).reshape(-1),
                res.f.reshape(-1), absolute=True, kind="fdp")
        else:
            Q = q.reshape(-1)
            QD = r32(rng.uniform(-0.1, 0.1, n * L))
            x_now = np.concatenate([r.fk(qj) for r, qj in zip(refs, q)])
            x_d = r32(x_now + rng.uniform(-0.004, 0.004, 3 * L))
            xd_d, xdd_d = r32(rng.uniform(-0.05, 0.05, 3 * L)), r32(rng.uniform(-0.2, 0.2, 3 * L))
            w, dw, a = r32(rng.uniform(-0.2, 0.2, 3)), r32(rng.uniform(-0.2, 0.2, 3)), r32(rng.uniform(-0.3, 0.3, 3))
            kp, kv = 400.0, 40.0
            want = reference_step(robot, Q, QD, x_d, xd_d, xdd_d, kp, kv, list(contact), mu, a, dw, w, True, g=g)
            got = lib.control_step(Q, QD, x_d, xd_d, xdd_d, g, kp, kv, contact, mu, omega=w, domega=dw, accel=a)
            if want is None or got.status != 0 or np.any(np.abs(want["tau"]) > tau_max.reshape(-1)):
                continue
            mask = sum(1 << j for j in contact)
            add("control_step", -1, np.r_[Q, QD, x_d, xd_d, xdd_d, g, w, dw, a, kp, kv, mask, mu],
                np.r_[want["tau"], want["f"]], np.r_[got.tau, got.f], absolute=True, kind="control_step")
        made += 1


def vectors_header(vectors: list[Vector], robot: Robot, precision: str) -> str:
    """hx_vectors.h: the tables fw_vectors.c runs (deterministic text)."""
    lit = lambda x: c_literal(x, precision)   # noqa: E731
    ins, refs, hosts, rows = [], [], [], []
    for v in vectors:
        rows.append(f"  {{{FUNCTIONS.index(v.function)}, {v.leg}, {len(ins)}, {len(v.inputs)}, {len(refs)}, "
                    f"{len(v.expected)}, {lit(v.scale)}, {lit(v.tolerance)}}}, /* {v.function} */")
        ins += [lit(x) for x in v.inputs]
        refs += [lit(x) for x in v.expected]
        hosts += [lit(x) for x in v.host]   # exact: the host outputs are values of the same type

    def table(name, values, ctype):
        body = ",\n".join("  " + ", ".join(values[i:i + 6]) for i in range(0, len(values), 6))
        return f"static const {ctype} {name}[{len(values)}] = {{\n{body}\n}};\n"
    names = ",\n".join(f'  "{f}"' for f in FUNCTIONS)
    return (f"/* hx_vectors.h -- verification vectors for robot \"{robot.name}\" ({precision}); written by "
            "hexgen.check.vectors.\n * Expected values: independent references (NumPy Newton-Euler, quadprog, "
            "NumPy control law); host: the host build's outputs. */\n"
            "#ifndef HX_VECTORS_H\n#define HX_VECTORS_H\n\n#include \"hexgen.h\"\n\n"
            "typedef struct { int function, leg, in, n_in, ref, n_ref; hx_real scale, tolerance; } hx_vector;\n\n"
            f"#define HX_NUM_FUNCTIONS {len(FUNCTIONS)}\n#define HX_NUM_VECTORS {len(vectors)}\n"
            f"static const char *const hx_function_names[HX_NUM_FUNCTIONS] = {{\n{names}\n}};\n"
            + table("hx_vec_in", ins, "hx_real") + table("hx_vec_ref", refs, "hx_real")
            + table("hx_vec_host", hosts, "hx_real")
            + "static const hx_vector hx_vectors[HX_NUM_VECTORS] = {\n" + "\n".join(rows) + "\n};\n\n#endif\n")


def _mpc(robot, lib, rng, stand, r32, add, cases: int = 3):
    """Horizon QPs of a trot (tripod on six legs) at 0.3 .. 1 m/s from near the stand state: the feet split in
    two sets alternating around the body, switching mid-horizon; the second case with torque-limit rows at 60 %
    of what the plan without them asks (so that they bind). Expected: the NumPy condensing
    (check.mpc_reference) solved by quadprog. The model constants are the library's hx_mpc_stand_model (an
    input of the QP here; their derivation is checked against Pinocchio's CRBA in the suite). Inputs:
    steps, dt, force_weight, mu, sides, f_min, f_max, torque rows (0/1), x0 (13), weights (13), x_ref (steps x 13),
    stance (steps x L), feet (steps x L x 3) [, J_w (L x 3 x dof), tau_offset, tau_max]; output: every step's forces.
    After the first, an "mpc_warm" vector: the next plan, warm-started (hx_mpc_solve) from the active set the
    first left in the workspace (the target runs the vectors in this order; the host outputs come the same way)."""
    import qpsolvers
    from ..description.dynamic_scenario import WEIGHTS
    from .mpc_reference import Command, horizon_qp, reference_trajectory, with_torque_rows
    n, L, N = robot.leg_dof, robot.num_legs, MPC_STEPS
    mass, com, inertia = lib.mpc_stand_model()
    model = SimpleNamespace(mass=mass, inertia=inertia)   # what horizon_qp reads of a CentroidalModel
    refs = [LegReference(leg) for leg in robot.legs]
    feet0 = np.array([r.fk(q) for r, q in zip(refs, stand)]) - com
    around = np.argsort(np.arctan2(feet0[:, 1], feet0[:, 0]))
    sets = (sorted(around[0::2]), sorted(around[1::2]))
    dt, force_weight, mu, f_min, f_max = (float(r32([v])[0]) for v in (0.03, 1e-5, 0.6, 5.0, 5 * mass * robot.gravity / L))
    sides = 4
    weights = np.array(WEIGHTS)
    for case in range(cases):
        height = float(-feet0[:, 2].min())
        x0 = r32(np.concatenate([rng.uniform(-0.03, 0.03, 3), rng.uniform(-0.01, 0.01, 2), [height + rng.uniform(-0.01, 0.01)],
                                 rng.uniform(-0.2, 0.2, 3), rng.uniform(0.2, 0.8, 1), rng.uniform(-0.1, 0.1, 2),
                                 [-float(robot.gravity)]]))
        cmd = Command(float(rng.uniform(0.3, 1.0)), 0.0, float(rng.uniform(-0.3, 0.3)), height)
        x_ref = r32(reference_trajectory(x0, cmd, N, dt, float(robot.gravity)))
        switch = int(rng.integers(2, 8))
        stance = np.zeros((N, L), bool)
        for k in range(N):
            stance[k, list(sets[(k >= switch) ^ (case % 2)])] = True
        feet = r32(np.array([feet0 + rng.uniform(-0.01, 0.01, (L, 3)) - [cmd.vx * dt * k, 0, 0] for k in range(N)]))
        qp = horizon_qp(model, x0, x_ref, stance, feet, dt, weights, force_weight, mu, f_min, f_max, sides)
        C, d = qp.C, qp.d
        torque = case == 1
        if torque:
            J = r32(np.array([r.jacobian(q) for r, q in zip(refs, stand)]))
            offset = r32(rng.uniform(-1, 1, L * n))
            free = qp.forces(qpsolvers.solve_qp(qp.H, qp.g, -C, -d, solver="quadprog"), L)
            asked = np.zeros(L * n)
            for k, i in qp.blocks:
                asked[n * i:n * i + n] = np.maximum(asked[n * i:n * i + n], np.abs(offset[n * i:n * i + n] - J[i].T @ free[k, i]))
            tau_max = r32(np.maximum(0.6 * asked, 0.5))
            C, d = with_torque_rows(qp, J, offset, tau_max)
        U = qpsolvers.solve_qp(qp.H, qp.g, -C, -d, solver="quadprog")
        if U is None:
            continue
        got = lib.mpc_plan((mass, com, inertia), x0, x_ref, stance, feet, dt, weights, force_weight, mu, f_min, f_max,
                           sides, *((J, offset, tau_max) if torque else ()))
        if got.status != 0:
            continue
        extra = np.r_[J.reshape(-1), offset, tau_max] if torque else np.zeros(0)
        add("mpc", -1, np.r_[N, dt, force_weight, mu, sides, f_min, f_max, float(torque), x0, weights, x_ref.reshape(-1),
                             stance.reshape(-1), feet.reshape(-1), extra],
            qp.forces(U, L).reshape(-1), got.horizon.reshape(-1), kind="mpc")
        if case == 0:   # the next plan (the state and feet drifted), warm-started from this one's active set
            x0_next = r32(x0 + np.r_[rng.normal(0, 0.003, 12), 0.0])
            feet_next = r32(feet + rng.normal(0, 0.002, feet.shape))
            nxt = horizon_qp(model, x0_next, x_ref, stance, feet_next, dt, weights, force_weight, mu, f_min, f_max, sides)
            U_next = qpsolvers.solve_qp(nxt.H, nxt.g, -nxt.C, -nxt.d, solver="quadprog")
            warm = lib.mpc_plan((mass, com, inertia), x0_next, x_ref, stance, feet_next, dt, weights, force_weight, mu,
                                f_min, f_max, sides, warm_start=True)
            if U_next is not None and warm.status == 0:
                add("mpc_warm", -1, np.r_[N, dt, force_weight, mu, sides, f_min, f_max, 0.0, x0_next, weights,
                                          x_ref.reshape(-1), stance.reshape(-1), feet_next.reshape(-1)],
                    nxt.forces(U_next, L).reshape(-1), warm.horizon.reshape(-1), kind="mpc")
