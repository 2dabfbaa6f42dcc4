"""generate(): description -> symbolic -> C files, with progress and timings."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Callable

from ..description.model import Robot
from ..symbolic.base_inertias import base_inertias, robot_base_inertias
from ..symbolic.functions import (SymbolicFunction, base_regressor_function, leg_model_functions, robot_function,
                                  robot_regressor_function)
from ..symbolic.ik import supports_analytic_ik
from .bounds import free_input_exponent
from .c_printer import is_polynomial, kernel_body, lanes_body, op_count
from .casadi_bridge import to_casadi
from .centroidal import centroidal_model
from .derivatives import DerivativeFunction, leg_derivative_functions
from .render import KernelSpec, PortSpec, check_identifiers, render_files, template_context


@dataclass(frozen=True)
class GenerationResult:
    files: dict[str, str]
    kernels: list[KernelSpec]
    seconds_symbolic: float
    seconds_emit: float


def _overflow_bounds(f, names: list[str], real: str) -> tuple[bool, int | None]:
    """(bounded, input_limit) of a kernel, for its wrapper's output check.

    bounded: its only input is the joints' (cos, sin), every entry of which the wrapper computes within
    [-1 - 1e-15, 1 + 1e-15], and it is a polynomial of them with finite coefficients (e.g. FK, Jacobian,
    mass matrix): its results need no check. input_limit: for a polynomial with other inputs, the
    exponent e such that those inputs below 2^e provably cannot make it overflow (hexgen.emit.bounds).
    """
    if not is_polynomial(f):
        return False, None
    unit = {k for k, name in enumerate(names) if name == "cs"}
    if unit and len(unit) == len(names):
        return True, None
    return False, free_input_exponent(f, unit, real)


def _joints_read(f, names: list[str]) -> tuple[int, ...]:
    """Joints whose (cos, sin) entries of the "cs" input some output depends on, from the structural
    sparsity of CasADi's Jacobian (e.g. the mass matrix does not depend on the first joint); () for a
    kernel without that input."""
    if not names or names[0] != "cs":
        return ()
    n = f.size1_in(0) // 2
    read = set()
    for k in range(f.n_out()):
        sp = f.jac_sparsity(k, 0)
        col = sp.colind()
        read |= {c % n for c in range(sp.size2()) if col[c + 1] > col[c]}
    return tuple(sorted(read))


def _spec(fn: SymbolicFunction, c_name: str, model: str | None, real: str) -> KernelSpec:
    f = to_casadi(fn, c_name)
    return KernelSpec(c_name, fn.name, fn.doc, model,
                      tuple(PortSpec(p.name, len(p.entries), p.doc) for p in fn.inputs),
                      tuple(PortSpec(p.name, len(p.entries), p.doc) for p in fn.outputs),
                      op_count(f), kernel_body(f, real), *_overflow_bounds(f, [p.name for p in fn.inputs], real),
                      joints_read=_joints_read(f, [p.name for p in fn.inputs]))


def _derivative_spec(d: DerivativeFunction, c_name: str, model: str, real: str) -> KernelSpec:
    f, names = d.function, [name for name, _, _ in d.inputs]
    return KernelSpec(c_name, d.kind, d.doc, model, tuple(PortSpec(*p) for p in d.inputs),
                      tuple(PortSpec(*p) for p in d.outputs), op_count(f), kernel_body(f, real),
                      *_overflow_bounds(f, names, real), joints_read=_joints_read(f, names))


def _lanes_spec(one: KernelSpec, lanes: int) -> KernelSpec:
    """The kernel ``one`` for ``lanes`` legs at once: its statements, ports, counts and bounds as they are."""
    return replace(one, c_name=f"{one.c_name}_lanes", kind=f"{one.kind}_lanes",
                   body=lanes_body(one.body, lanes), lanes=lanes)


def generate(robot: Robot, progress: Callable[[str], None] = lambda msg: None, precision: str = "double",
             robot_regressor: bool = False, grouped: bool = True) -> GenerationResult:
    """Derive and emit every function of ``robot``; returns the rendered files (nothing written).

    precision: "double" (default) or "float": the type hx_real, literals and math functions.
    robot_regressor: also the full robot's base regressor (hx_robot_regressor; for identifying the trunk):
    a kernel of thousands of operations (3339 on the hexapod) that quintuples hx_kernels.c's compile time,
    so only on request (hexgen generate --robot-regressor).
    grouped: derive the dynamics kernels from the base parameters (symbolic/base_inertias.py: the same
    results from fewer operations); False derives them from the description's standard parameters
    (hexgen generate --standard-parameters: the textbook model, for comparison).
    """
    if precision not in ("double", "float"):
        raise ValueError(f"unknown precision {precision!r}: use double or float")
    check_identifiers(robot)
    t_sym = t_emit = 0.0
    kernels, unsupported, bases = [], [], {}
    for model in robot.leg_models:
        t0 = time.perf_counter()
        progress(f"deriving leg model '{model.name}' ({model.dof} joints)")
        fns = leg_model_functions(model, base_inertias(model) if grouped else None)
        regressor, bases[model.name] = base_regressor_function(model)
        fns.append(regressor)
        t1 = time.perf_counter()
        progress(f"emitting {len(fns)} kernels of '{model.name}'")
        specs = [_spec(fn, f"hxk_{model.name}_{fn.name}", model.name, precision) for fn in fns]
        specs += [_derivative_spec(d, f"hxk_{model.name}_{d.kind}", model.name, precision)
                  for d in leg_derivative_functions({fn.name: fn for fn in fns}, f"hxk_{model.name}", model.dof)]
        kernels.extend(specs)
        if len(robot.leg_models) == 1 and robot.num_legs > 1:
            # every leg has this model: the fused kinematics and the inverse dynamics of all legs at once,
            # vectorised across legs (hx_robot_kinematics, hx_legs_inverse_dynamics)
            kernels.extend(_lanes_spec(next(k for k in specs if k.kind == kind), robot.num_legs)
                           for kind in ("kinematics", "inverse_dynamics"))
        t2 = time.perf_counter()
        t_sym, t_emit = t_sym + t1 - t0, t_emit + t2 - t1
        why = supports_analytic_ik(model)
        if why:
            unsupported.append((model.name, why))
    robot_inertias = robot_base_inertias(robot) if grouped else None
    stand_model = None
    for loaded in (True, False):
        what = "full-robot inverse dynamics" + ("" if loaded else ", unloaded feet")
        t0 = time.perf_counter()
        progress(f"deriving {what} ({robot.num_legs} legs)")
        rfn = robot_function(robot, loaded, robot_inertias)
        t1 = time.perf_counter()
        progress(f"emitting {what}")
        kernels.append(_spec(rfn, f"hxk_{rfn.name}", None, precision))
        if not loaded:
            progress("evaluating the single-rigid-body model at the stand posture (for hx_mpc.c)")
            stand_model = centroidal_model(robot, fn=to_casadi(rfn, "robot_inverse_dynamics_unloaded"))
        t2 = time.perf_counter()
        t_sym, t_emit = t_sym + t1 - t0, t_emit + t2 - t1
    robot_base = None
    if robot_regressor:
        t0 = time.perf_counter()
        progress(f"deriving the full-robot base regressor ({robot.num_legs} legs)")
        rfn, robot_base = robot_regressor_function(robot)
        t1 = time.perf_counter()
        progress(f"emitting the full-robot base regressor ({len(robot_base.base)} base parameters)")
        kernels.append(_spec(rfn, "hxk_robot_regressor", None, precision))
        t_sym, t_emit = t_sym + t1 - t0, t_emit + time.perf_counter() - t1
    progress("rendering templates")
    files = render_files(template_context(robot, kernels, unsupported, real=precision, base_parameters=bases,
                                          robot_base_parameters=robot_base, grouped=grouped,
                                          centroidal=stand_model))
    return GenerationResult(files, kernels, t_sym, t_emit)
