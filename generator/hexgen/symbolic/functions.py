"""The catalogue of generated functions: plain SymbolicFunction objects handed to the emit stage.

Per leg model (one kernel serves every leg of that model), in the leg's *mount frame* (body frame
followed by the constant part of the leg's first MDH row); the C wrapper rotates in and out:
  fk, jacobian, jdot_qd, mass_matrix, kinetic_energy, bias, inverse_dynamics, forward_dynamics, model
  (the fused p, J, Jdot qd, M, H of one control step), ik.
Per robot, in the body frame: robot_inverse_dynamics. The regressors: base_regressor_function (per leg
model, mount frame) and robot_regressor_function (body frame). The top layer of the package: it builds on
every other module (ports, kinematics, dynamics, regressors, base parameters), none of which imports it.
"""

from __future__ import annotations

import time

import sympy as sp

from ..description.model import LegModel, Robot
from .base_parameters import base_parameters
from .energy import kinetic_energy, ldl_solve, mass_matrix_from_energy
from .ik import inverse_kinematics, supports_analytic_ik
from .kinematics import build_chain, contact_jacobian, contact_position, in_last_frame
from .newton_euler import contact_bias_acceleration, newton_euler
from .platform import robot_inverse_dynamics
from .ports import SymbolicFunction, port, robot_symbols, vec
from .program import Program
from .regressor import regressor_columns
from .robot_regressor import robot_base_parameters, robot_regressor_columns


def leg_model_functions(model: LegModel, inertias=None) -> list[SymbolicFunction]:
    """Derive every per-leg kernel of one leg model (mount frame). inertias: the links' parameters the
    dynamics are derived from (symbolic/inertias.py, symbolic/base_inertias.py; the description's standard ones by default)."""
    t0 = time.perf_counter()
    n = model.dof
    cq, sq, qd, qdd, tau = vec("cq", n), vec("sq", n), vec("qd", n), vec("qdd", n), vec("tau", n)
    g, f, p_in = sp.Matrix(vec("g", 3)), sp.Matrix(vec("f", 3)), sp.Matrix(vec("p", 3))
    prog = Program("x")
    chain = build_chain(prog, model, cq, sq)
    p = contact_position(prog, chain)
    J = contact_jacobian(prog, chain, p)
    jdqd = contact_bias_acceleration(prog, chain, qd)
    energy = kinetic_energy(prog, model, chain, qd, inertias)
    M = mass_matrix_from_energy(energy, qd).applyfunc(prog.let)
    zero = sp.zeros(3, 1)
    neg_g = -g
    f_env_last = in_last_frame(prog, chain, -f)
    bias = newton_euler(prog, model, chain, qd, [0] * n, base_omega=zero, base_domega=zero, base_accel=neg_g,
                        f_env_last=zero, inertias=inertias).tau
    inv = newton_euler(prog, model, chain, qd, qdd, base_omega=zero, base_domega=zero, base_accel=neg_g,
                       f_env_last=f_env_last, inertias=inertias).tau
    inv_free = newton_euler(prog, model, chain, qd, qdd, base_omega=zero, base_domega=zero, base_accel=neg_g,
                            f_env_last=zero, inertias=inertias).tau
    rhs_free = newton_euler(prog, model, chain, qd, [0] * n, base_omega=zero, base_domega=zero, base_accel=neg_g,
                            f_env_last=f_env_last, inertias=inertias).tau        # = H - J^T f
    qdd_out, pivots = ldl_solve(prog, M, sp.Matrix(tau) - rhs_free)
    seconds = time.perf_counter() - t0
    defs = prog.definitions
    Q = port("cs", cq + sq, (2 * n, 1), "cos(q_i) then sin(q_i) of the joint angles (the wrapper evaluates them)")
    QD = port("qd", qd, (n, 1), "joint rates (rad/s)")
    G = port("g", g, (3, 1), "gravity acceleration, mount frame (m/s^2)")
    F = port("f", f, (3, 1), "ground reaction force ON the foot, mount frame (N)")
    out = [
        SymbolicFunction("fk", "contact point position", (Q,), (port("p", p, (3, 1), "contact point, mount frame (m)"),), defs, seconds),
        SymbolicFunction("jacobian", "contact point Jacobian dp/dq", (Q,), (port("J", J, (3, n), "row-major 3 x n, mount frame (m/rad)"),), defs, seconds),
        SymbolicFunction("jdot_qd", "contact point bias acceleration Jdot qd", (Q, QD),
                         (port("a", jdqd, (3, 1), "mount frame (m/s^2)"),), defs, seconds),
        SymbolicFunction("mass_matrix", "joint-space inertia matrix from the kinetic energy, with motor inertias", (Q,),
                         (port("M", M, (n, n), "row-major n x n (kg*m^2)"),), defs, seconds),
        SymbolicFunction("kinetic_energy", "kinetic energy of the leg on a fixed body", (Q, QD),
                         (port("T", (prog.let(energy),), (1, 1), "J"),), defs, seconds),
        SymbolicFunction("bias", "H = C(q, qd) qd + Q(q) by Newton-Euler with qdd = 0, f = 0", (Q, QD, G),
                         (port("h", bias, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("inverse_dynamics", "tau = M qdd + H - J^T f by Newton-Euler",
                         (Q, QD, port("qdd", qdd, (n, 1), "rad/s^2"), G, F), (port("tau", inv, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("inverse_dynamics_free", "tau = M qdd + H by Newton-Euler for an unloaded foot (f = 0, a swing leg)",
                         (Q, QD, port("qdd", qdd, (n, 1), "rad/s^2"), G), (port("tau", inv_free, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("forward_dynamics", "qdd = M^-1 (tau + J^T f - H) by LDL^T",
                         (Q, QD, port("tau", tau, (n, 1), "N*m"), G, F),
                         (port("qdd", qdd_out, (n, 1), "rad/s^2"), port("pivots", pivots, (n, 1), "LDL^T pivots of M; all > 0")), defs, seconds),
    ]
    out.append(SymbolicFunction(
        "kinematics", "the contact point's p, J and Jdot qd sharing one evaluation (what the control step uses)",
        (Q, QD), (port("p", p, (3, 1), "contact point, mount frame (m)"), port("J", J, (3, n), "mount frame (m/rad)"),
                  port("a", jdqd, (3, 1), "Jdot qd, mount frame (m/s^2)")), defs, seconds))
    out.append(SymbolicFunction(
        "model", "everything a control step needs from one leg, sharing one evaluation: p, J, Jdot qd, M, H",
        (Q, QD, G), (port("p", p, (3, 1), "contact point, mount frame (m)"), port("J", J, (3, n), "mount frame (m/rad)"),
                     port("a", jdqd, (3, 1), "Jdot qd, mount frame (m/s^2)"), port("M", M, (n, n), "kg*m^2"),
                     port("h", bias, (n, 1), "H = C qd + Q (N*m)")), defs, seconds))
    if supports_analytic_ik(model) is None:
        q_ik, reach = inverse_kinematics(model, p_in)
        out.append(SymbolicFunction("ik", "analytic inverse kinematics (Paul's method)", (port("p", p_in, (3, 1), "contact point, mount frame (m)"),),
                                    (port("q", q_ik, (n, 1), "rad"), port("reach", reach, (2, 1), ">= 0 when reachable")), {}, seconds))
    return out


def robot_function(robot: Robot, loaded: bool = True, inertias=None) -> SymbolicFunction:
    """Full-robot inverse dynamics (paper Eq. 27-28), body frame. loaded=False: every foot unloaded
    (f = 0, no f input), the form the control step needs for its tau0 and W0. inertias: as in
    symbolic/platform.py (the description's standard parameters by default)."""
    t0 = time.perf_counter()
    L, n = robot.num_legs, robot.leg_dof
    cq, sq, qd, qdd, (g, w, dw, acc) = robot_symbols(L, n)
    f = [sp.Matrix(vec(f"f{j}_", 3)) if loaded else sp.zeros(3, 1) for j in range(L)]
    prog = Program("y")
    taus, wrench = robot_inverse_dynamics(prog, robot, cq, sq, qd, qdd, f, g, w, dw, acc, inertias)
    flat = lambda vs: tuple(x for v in vs for x in v)
    ins = (
        port("cs", flat(cq) + flat(sq), (2 * L * n, 1), "cos(q) of all joints, leg-major, then sin(q)"),
        port("qd", flat(qd), (L * n, 1), "joint rates (rad/s)"),
        port("qdd", flat(qdd), (L * n, 1), "joint accelerations (rad/s^2)"),
        *((port("f", flat(f), (3 * L, 1), "ground reaction ON each foot, body frame (N)"),) if loaded else ()),
        port("g", g, (3, 1), "gravity, body frame (m/s^2)"),
        port("omega", w, (3, 1), "platform angular velocity, body frame (rad/s)"),
        port("domega", dw, (3, 1), "platform angular acceleration, body frame (rad/s^2)"),
        port("accel", acc, (3, 1), "CoG linear acceleration, body frame (m/s^2)"),
    )
    outs = (
        port("tau", flat(taus), (L * n, 1), "joint torques of all legs (N*m)"),
        port("wrench", wrench, (6, 1), "residual external wrench on the platform: force (N), moment about CoG (N*m)"),
    )
    if not loaded:
        return SymbolicFunction("robot_inverse_dynamics_unloaded",
                                "full-robot inverse dynamics with the platform equation (Eq. 27-28), every foot unloaded",
                                ins, outs, prog.definitions, time.perf_counter() - t0)
    return SymbolicFunction("robot_inverse_dynamics", "full-robot inverse dynamics with the platform equation (Eq. 27-28)",
                            ins, outs, prog.definitions, time.perf_counter() - t0)


def robot_functions(robot: Robot) -> tuple[dict[str, list[SymbolicFunction]], SymbolicFunction]:
    """All functions to generate: per leg-model kernels, and the full-robot inverse dynamics."""
    return {m.name: leg_model_functions(m) for m in robot.leg_models}, robot_function(robot)


def base_regressor_function(model: LegModel):
    """(SymbolicFunction "regressor": Y_b(cs, qd, qdd, g), n x nb row-major, mount frame; BaseParameters).
    With friction in the description, tau = Y_b pi_b is the rigid-body torque plus FV qd + FC sign(qd)."""
    t0 = time.perf_counter()
    n = model.dof
    cq, sq, qd, qdd = vec("cq", n), vec("sq", n), vec("qd", n), vec("qdd", n)
    g = sp.Matrix(vec("g", 3))
    prog = Program("r")
    chain = build_chain(prog, model, cq, sq)
    columns = regressor_columns(prog, model, chain, qd, qdd, g)
    base = base_parameters(model)
    Yb = sp.Matrix.hstack(*[columns[b.column] for b in base.base])
    fn = SymbolicFunction(
        "regressor", "base-parameter regressor: tau = Y_b pi_b on a fixed body, unloaded foot",
        (port("cs", cq + sq, (2 * n, 1), "cos(q_i) then sin(q_i) of the joint angles"),
         port("qd", qd, (n, 1), "joint rates (rad/s)"), port("qdd", qdd, (n, 1), "joint accelerations (rad/s^2)"),
         port("g", g, (3, 1), "gravity acceleration, mount frame (m/s^2)")),
        (port("Y", Yb, (n, len(base.base)), "row-major n x nb; tau (N*m) per unit base parameter"),),
        prog.definitions, time.perf_counter() - t0)
    return fn, base


def robot_regressor_function(robot: Robot):
    """(SymbolicFunction "robot_regressor": Y_b, (L n + 6) x nb row-major, body frame; BaseParameters)."""
    t0 = time.perf_counter()
    L, n = robot.num_legs, robot.leg_dof
    cq, sq, qd, qdd, (g, w, dw, acc) = robot_symbols(L, n)
    prog = Program("z")
    columns = robot_regressor_columns(prog, robot, cq, sq, qd, qdd, g, w, dw, acc)
    base = robot_base_parameters(robot)
    Yb = sp.Matrix.hstack(*[columns[b.column] for b in base.base])
    flat = lambda vs: tuple(x for v in vs for x in v)
    fn = SymbolicFunction(
        "robot_regressor", "full-robot base regressor: [tau; W] = Y_b pi_b, every foot unloaded",
        (port("cs", flat(cq) + flat(sq), (2 * L * n, 1), "cos(q) of all joints, leg-major, then sin(q)"),
         port("qd", flat(qd), (L * n, 1), "joint rates (rad/s)"),
         port("qdd", flat(qdd), (L * n, 1), "joint accelerations (rad/s^2)"),
         port("g", g, (3, 1), "gravity, body frame (m/s^2)"),
         port("omega", w, (3, 1), "platform angular velocity, body frame (rad/s)"),
         port("domega", dw, (3, 1), "platform angular acceleration, body frame (rad/s^2)"),
         port("accel", acc, (3, 1), "body-frame origin's linear acceleration, body frame (m/s^2)")),
        (port("Y", Yb, (L * n + 6, len(base.base)), "row-major (L n + 6) x nb: joint torques then the wrench"),),
        prog.definitions, time.perf_counter() - t0)
    return fn, base
