"""The catalogue of generated functions: plain SymbolicFunction objects handed to the emit stage.

Per leg model (one kernel serves every leg of that model), in the leg's *mount frame* (body frame
followed by the constant part of the leg's first MDH row); the C wrapper rotates in and out:
  fk, jacobian, jdot_qd, mass_matrix, kinetic_energy, bias, inverse_dynamics, forward_dynamics, model
  (the fused p, J, Jdot qd, M, H of one control step), ik.
Per robot, in the body frame: robot_inverse_dynamics.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import sympy as sp

from ..description.model import LegModel, Robot
from .energy import kinetic_energy, ldl_solve, mass_matrix_from_energy
from .ik import inverse_kinematics, supports_analytic_ik
from .kinematics import build_chain, contact_jacobian, contact_position, in_last_frame
from .newton_euler import contact_bias_acceleration, newton_euler
from .platform import robot_inverse_dynamics
from .program import Program


@dataclass(frozen=True)
class Port:
    """One input or output: a name, its flat row-major entries, its (rows, cols) and its meaning."""
    name: str
    entries: tuple
    shape: tuple[int, int]
    doc: str


@dataclass(frozen=True)
class SymbolicFunction:
    """A function to generate: ``outputs = f(inputs)``, expressions over ``definitions`` (see Program)."""
    name: str
    doc: str
    inputs: tuple[Port, ...]
    outputs: tuple[Port, ...]
    definitions: dict
    derivation_seconds: float


def _vec(prefix: str, n: int):
    return tuple(sp.Symbol(f"{prefix}{i}", real=True) for i in range(n))


def _port(name, entries, shape, doc) -> Port:
    if isinstance(entries, sp.MatrixBase):
        entries = tuple(entries.reshape(entries.shape[0] * entries.shape[1], 1)) if entries.shape[1] == 1 \
            else tuple(entries[i, j] for i in range(entries.shape[0]) for j in range(entries.shape[1]))
    return Port(name, tuple(entries), shape, doc)


def leg_model_functions(model: LegModel, inertias=None) -> list[SymbolicFunction]:
    """Derive every per-leg kernel of one leg model (mount frame). inertias: the links' parameters the
    dynamics are derived from (symbolic/inertias.py; the description's standard ones by default)."""
    t0 = time.perf_counter()
    n = model.dof
    cq, sq, qd, qdd, tau = _vec("cq", n), _vec("sq", n), _vec("qd", n), _vec("qdd", n), _vec("tau", n)
    g, f, p_in = sp.Matrix(_vec("g", 3)), sp.Matrix(_vec("f", 3)), sp.Matrix(_vec("p", 3))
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
    Q = _port("cs", cq + sq, (2 * n, 1), "cos(q_i) then sin(q_i) of the joint angles (the wrapper evaluates them)")
    QD = _port("qd", qd, (n, 1), "joint rates (rad/s)")
    G = _port("g", g, (3, 1), "gravity acceleration, mount frame (m/s^2)")
    F = _port("f", f, (3, 1), "ground reaction force ON the foot, mount frame (N)")
    out = [
        SymbolicFunction("fk", "contact point position", (Q,), (_port("p", p, (3, 1), "contact point, mount frame (m)"),), defs, seconds),
        SymbolicFunction("jacobian", "contact point Jacobian dp/dq", (Q,), (_port("J", J, (3, n), "row-major 3 x n, mount frame (m/rad)"),), defs, seconds),
        SymbolicFunction("jdot_qd", "contact point bias acceleration Jdot qd", (Q, QD),
                         (_port("a", jdqd, (3, 1), "mount frame (m/s^2)"),), defs, seconds),
        SymbolicFunction("mass_matrix", "joint-space inertia matrix from the kinetic energy, with motor inertias", (Q,),
                         (_port("M", M, (n, n), "row-major n x n (kg*m^2)"),), defs, seconds),
        SymbolicFunction("kinetic_energy", "kinetic energy of the leg on a fixed body", (Q, QD),
                         (_port("T", (prog.let(energy),), (1, 1), "J"),), defs, seconds),
        SymbolicFunction("bias", "H = C(q, qd) qd + Q(q) by Newton-Euler with qdd = 0, f = 0", (Q, QD, G),
                         (_port("h", bias, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("inverse_dynamics", "tau = M qdd + H - J^T f by Newton-Euler",
                         (Q, QD, _port("qdd", qdd, (n, 1), "rad/s^2"), G, F), (_port("tau", inv, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("inverse_dynamics_free", "tau = M qdd + H by Newton-Euler for an unloaded foot (f = 0, a swing leg)",
                         (Q, QD, _port("qdd", qdd, (n, 1), "rad/s^2"), G), (_port("tau", inv_free, (n, 1), "N*m"),), defs, seconds),
        SymbolicFunction("forward_dynamics", "qdd = M^-1 (tau + J^T f - H) by LDL^T",
                         (Q, QD, _port("tau", tau, (n, 1), "N*m"), G, F),
                         (_port("qdd", qdd_out, (n, 1), "rad/s^2"), _port("pivots", pivots, (n, 1), "LDL^T pivots of M; all > 0")), defs, seconds),
    ]
    out.append(SymbolicFunction(
        "kinematics", "the contact point's p, J and Jdot qd sharing one evaluation (what the control step uses)",
        (Q, QD), (_port("p", p, (3, 1), "contact point, mount frame (m)"), _port("J", J, (3, n), "mount frame (m/rad)"),
                  _port("a", jdqd, (3, 1), "Jdot qd, mount frame (m/s^2)")), defs, seconds))
    out.append(SymbolicFunction(
        "model", "everything a control step needs from one leg, sharing one evaluation: p, J, Jdot qd, M, H",
        (Q, QD, G), (_port("p", p, (3, 1), "contact point, mount frame (m)"), _port("J", J, (3, n), "mount frame (m/rad)"),
                     _port("a", jdqd, (3, 1), "Jdot qd, mount frame (m/s^2)"), _port("M", M, (n, n), "kg*m^2"),
                     _port("h", bias, (n, 1), "H = C qd + Q (N*m)")), defs, seconds))
    if supports_analytic_ik(model) is None:
        q_ik, reach = inverse_kinematics(model, p_in)
        out.append(SymbolicFunction("ik", "analytic inverse kinematics (Paul's method)", (_port("p", p_in, (3, 1), "contact point, mount frame (m)"),),
                                    (_port("q", q_ik, (n, 1), "rad"), _port("reach", reach, (2, 1), ">= 0 when reachable")), {}, seconds))
    return out


def robot_symbols(L: int, n: int):
    """The full-robot functions' input symbols: per leg cos q, sin q, qd, qdd; then g, omega, domega, accel."""
    per_leg = ([_vec(f"{name}{j}_", n) for j in range(L)] for name in ("cq", "sq", "qd", "qdd"))
    return (*per_leg, tuple(sp.Matrix(_vec(s, 3)) for s in ("g", "w", "dw", "acc")))


def robot_function(robot: Robot, loaded: bool = True, inertias=None) -> SymbolicFunction:
    """Full-robot inverse dynamics (paper Eq. 27-28), body frame. loaded=False: every foot unloaded
    (f = 0, no f input), the form the control step needs for its tau0 and W0. inertias: as in
    symbolic/platform.py (the description's standard parameters by default)."""
    t0 = time.perf_counter()
    L, n = robot.num_legs, robot.leg_dof
    cq, sq, qd, qdd, (g, w, dw, acc) = robot_symbols(L, n)
    f = [sp.Matrix(_vec(f"f{j}_", 3)) if loaded else sp.zeros(3, 1) for j in range(L)]
    prog = Program("y")
    taus, wrench = robot_inverse_dynamics(prog, robot, cq, sq, qd, qdd, f, g, w, dw, acc, inertias)
    flat = lambda vs: tuple(x for v in vs for x in v)
    ins = (
        _port("cs", flat(cq) + flat(sq), (2 * L * n, 1), "cos(q) of all joints, leg-major, then sin(q)"),
        _port("qd", flat(qd), (L * n, 1), "joint rates (rad/s)"),
        _port("qdd", flat(qdd), (L * n, 1), "joint accelerations (rad/s^2)"),
        *((_port("f", flat(f), (3 * L, 1), "ground reaction ON each foot, body frame (N)"),) if loaded else ()),
        _port("g", g, (3, 1), "gravity, body frame (m/s^2)"),
        _port("omega", w, (3, 1), "platform angular velocity, body frame (rad/s)"),
        _port("domega", dw, (3, 1), "platform angular acceleration, body frame (rad/s^2)"),
        _port("accel", acc, (3, 1), "CoG linear acceleration, body frame (m/s^2)"),
    )
    outs = (
        _port("tau", flat(taus), (L * n, 1), "joint torques of all legs (N*m)"),
        _port("wrench", wrench, (6, 1), "residual external wrench on the platform: force (N), moment about CoG (N*m)"),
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
