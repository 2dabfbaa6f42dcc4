"""Plain data model for the templates, and rendering of every output file (one template per file)."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import casadi
import jinja2
import sympy

from .. import __version__
from ..description.errors import DescriptionError
from ..description.model import Robot
from ..description.units import Angle
from .c_printer import OpCount, c_literal
from .regressor_context import regressor_context

KERNEL_ORDER = ("fk", "jacobian", "jdot_qd", "mass_matrix", "kinetic_energy", "bias", "inverse_dynamics",
                "inverse_dynamics_free", "forward_dynamics", "kinematics", "model", "ik",
                "inverse_dynamics_derivatives", "forward_dynamics_derivatives")
# kinds whose kernels one public wrapper calls (its entry and exit checks must hold for all of them)
WRAPPER_KINDS = {"inverse_dynamics": ("inverse_dynamics", "inverse_dynamics_free", "inverse_dynamics_lanes"),
                 "kinematics": ("kinematics", "kinematics_lanes"),
                 "robot_inverse_dynamics": ("robot_inverse_dynamics", "robot_inverse_dynamics_unloaded")}

# file name -> template name; one template per output file
OUTPUTS = {
    "hexgen.h": "hexgen.h.j2",
    "hexgen.c": "hexgen.c.j2",
    "hexgen.hpp": "hexgen.hpp.j2",
    "hx_kernels.h": "hx_kernels.h.j2",
    "hx_kernels.c": "hx_kernels.c.j2",
    "hx_fdp.h": "hx_fdp.h.j2",
    "hx_fdp.c": "hx_fdp.c.j2",
    "hx_control.h": "hx_control.h.j2",
    "hx_control.c": "hx_control.c.j2",
    "hx_regressor.h": "hx_regressor.h.j2",
    "hx_regressor.c": "hx_regressor.c.j2",
    "hx_mpc.h": "hx_mpc.h.j2",
    "hx_mpc.c": "hx_mpc.c.j2",
    "hx_mpc_solve.c": "hx_mpc_solve.c.j2",
    "hx_mpc_legs.h": "hx_mpc_legs.h.j2",
    "hx_mpc_legs.c": "hx_mpc_legs.c.j2",
    "sources.mk": "sources.mk.j2",
    "REPORT.md": "REPORT.md.j2",
}
MANIFEST = "hexgen.json"


@dataclass(frozen=True)
class PortSpec:
    name: str
    size: int
    doc: str


@dataclass(frozen=True)
class KernelSpec:
    """One emitted kernel: its C name, what it computes, its ports, op count and C body."""
    c_name: str
    kind: str
    doc: str
    model: str | None
    inputs: tuple[PortSpec, ...]
    outputs: tuple[PortSpec, ...]
    ops: OpCount
    body: str
    bounded: bool = False   # a polynomial of the joints' cos/sin only: finite for every finite input
    input_limit: int | None = None   # polynomial: inputs other than cos/sin below 2^input_limit cannot overflow it
    joints_read: tuple[int, ...] = ()   # leg kernels: joints whose cos/sin the kernel reads
    lanes: int = 0   # > 0: evaluates that many legs at once (c_printer.lanes_body's layout), else arg/res arrays


def _snap(x: float) -> float:
    """Exact zeros and ones for the facet normals on the axes (cos(pi/2) is 6e-17 in floating point)."""
    return float(round(x)) if abs(x - round(x)) < 1e-15 else x


def _angle_doc(a: Angle) -> str:
    return f"{float(a.degrees):g} deg" if a.degrees is not None else f"{math.degrees(a.radians):.6g} deg"


def _mount_numeric(robot: Robot):
    """Per leg: row-major rotation mount -> body and mount origin, numerically (float)."""
    out = []
    for leg in robot.legs:
        m = leg.mount
        cg, sg = math.cos(m.gamma.radians), math.sin(m.gamma.radians)
        ca_, sa = math.cos(m.alpha.radians), math.sin(m.alpha.radians)
        if m.gamma.degrees is not None and m.gamma.degrees % 90 == 0:
            cg, sg = round(cg), round(sg)
        if m.alpha.degrees is not None and m.alpha.degrees % 90 == 0:
            ca_, sa = round(ca_), round(sa)
        R = [[cg, -sg * ca_, sg * sa], [sg, cg * ca_, -cg * sa], [0.0, sa, ca_]]
        d, b = float(m.d), float(m.b)
        p = [R[0][0] * d, R[1][0] * d, b]
        out.append((R, p))
    return out


# Identifiers the templates define whatever the description says: a leg or model name must not make one again.
BUILT_IN_MACROS = {"HX_LEG_DOF"}
ROBOT_KERNELS = ("hxk_robot_inverse_dynamics", "hxk_robot_inverse_dynamics_unloaded", "hxk_robot_regressor")


def check_identifiers(robot: Robot) -> None:
    """Every C identifier made from a description's names is unique: one clear error naming both fields
    otherwise (leg `dof` would redefine HX_LEG_DOF; model `robot` or `a` + `a_mass` would define a kernel twice)."""
    owner: dict[str, str] = {name: "(built into hexgen)" for name in BUILT_IN_MACROS | set(ROBOT_KERNELS)}

    def claim(identifier: str, field: str, fix: str):
        if identifier in owner:
            raise DescriptionError(robot.source, field, f"makes the C identifier {identifier}, which "
                                   f"{owner[identifier]} makes too", fix)
        owner[identifier] = field

    for i, leg in enumerate(robot.legs):
        claim(f"HX_LEG_{leg.name.upper()}", f"legs[{i}].name", "rename the leg")
    for m in robot.leg_models:
        for kind in (*KERNEL_ORDER, "regressor"):
            claim(f"hxk_{m.name}_{kind}", f"leg_models.{m.name}", "rename the leg model (e.g. add a suffix like _leg)")


def template_context(robot: Robot, kernels: list[KernelSpec], unsupported_ik: list[tuple[str, str]],
                     real: str = "double", base_parameters: dict | None = None, robot_base_parameters=None,
                     grouped: bool = True, centroidal=None) -> dict:
    """centroidal: the single-rigid-body model at the stand posture (emit.centroidal.CentroidalModel) for
    hx_mpc.c; None renders a unit placeholder (for contexts that do not emit the MPC)."""
    source = Path(robot.source)
    mounts = _mount_numeric(robot)
    model_index = {m.name: i for i, m in enumerate(robot.leg_models)}
    legs = []
    for i, (leg, (R, p)) in enumerate(zip(robot.legs, mounts)):
        m = leg.mount
        legs.append({
            "index": i, "name": leg.name, "model": leg.model.name, "model_index": model_index[leg.model.name],
            "R": [c_literal(x, real) for row in R for x in row], "p": [c_literal(x, real) for x in p],
            "torque_max": [c_literal(float(jt.torque_max), real) for jt in leg.model.joints],
            "viscous_friction": [c_literal(float(jt.viscous_friction or 0), real) for jt in leg.model.joints],
            "coulomb_friction": [c_literal(float(jt.coulomb_friction or 0), real) for jt in leg.model.joints],
            "mount_doc": f"gamma = {_angle_doc(m.gamma)}, b = {float(m.b):g} m, alpha = {_angle_doc(m.alpha)}, d = {float(m.d):.6g} m",
        })
    by_name = {k.c_name: k for k in kernels}
    models = []
    for m in robot.leg_models:
        names = [f"hxk_{m.name}_{kind}" for kind in KERNEL_ORDER]
        models.append({"name": m.name, "kernel_names": [n if n in by_name else "NULL" for n in names],
                       "kernels": {kind: (n if n in by_name else None) for kind, n in zip(KERNEL_ORDER, names)}})
    zero = c_literal(0.0, real)
    facets = [{"sides": k, "apothem": c_literal(math.cos(math.pi / k), real),
               "normals": [(c_literal(_snap(math.cos(2 * math.pi * i / k)), real),
                            c_literal(_snap(math.sin(2 * math.pi * i / k)), real)) for i in range(k)] + [(zero, zero)] * (8 - k)}
              for k in range(3, 9)]
    branches = ", ".join(f"{m.name}: {'+' if m.ik_knee > 0 else '-'}1" for m in robot.leg_models)
    regressor = regressor_context(robot, by_name, base_parameters or {}, robot_base_parameters, real)
    return {
        **regressor,
        "versions": {"hexgen": __version__, "sympy": sympy.__version__, "casadi": casadi.__version__},
        "robot": {"name": robot.name, "source_name": source.name, "sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
                  "num_legs": robot.num_legs, "leg_dof": robot.leg_dof, "legs": legs, "ik_branches": branches,
                  "num_models": len(robot.leg_models), "friction": any(m.has_friction for m in robot.leg_models)},
        "ik_seeds": [[[c_literal(x, real) for x in seed] for seed in ik_seeds(leg)] for leg in robot.legs],
        "ik_reach": [c_literal(leg_reach(leg), real) for leg in robot.legs],
        "models": models,
        "kernel_kinds": KERNEL_ORDER,
        "bounded": _bounded_kinds(kernels),
        "input_limit": _input_limits(kernels),
        "sincos_span": _sincos_spans(robot, kernels),
        "mounts_z_up": all(leg.mount.alpha.radians == 0 for leg in robot.legs),
        "facets": facets,
        "kernels": kernels,
        "robot_kernel": next(k for k in kernels if k.kind == "robot_inverse_dynamics"),
        "lanes_kinematics": next((k for k in kernels if k.kind == "kinematics_lanes"), None),
        "lanes_inverse_dynamics": next((k for k in kernels if k.kind == "inverse_dynamics_lanes"), None),
        "robot_kernel_unloaded": next(k for k in kernels if k.kind == "robot_inverse_dynamics_unloaded"),
        "unsupported_ik": unsupported_ik,
        "mpc": _mpc_context(robot, centroidal, real),
        "real": real,
        "grouped": grouped,
        "real_epsilon": {"double": "2.220446049250313e-16", "float": "1.1920929e-07f"}[real],
    }


def _mpc_context(robot: Robot, centroidal, real: str) -> dict:
    """hx_mpc.c's constants: the stand posture's mass, centre of mass and composite inertia, and the size
    of hx_mpc_workspace (hx_mpc.h's arrays at the default bounds: 10 steps, every foot in stance) for its doc."""
    L, steps, sides = robot.num_legs, 10, 8
    n, m = 3 * L * steps, (sides + 2 + 2 * robot.leg_dof) * L * steps
    reals = 3 * n * n + 13 * steps * n + 14 * n + 5 * m + 13 * steps + 8
    ints = 2 * L * steps + m + 2 * n + 4
    size = reals * (8 if real == "double" else 4) + 4 * ints + m
    if centroidal is None:
        mass, com, inertia, doc = 1.0, [0.0] * 3, [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], "not derived (placeholder)"
    else:
        # round-off of the symbolic program's sums (1e-18-ish where the description is symmetric) printed as 0
        mass = float(centroidal.mass)
        com = [0.0 if abs(x) < 1e-12 else float(x) for x in centroidal.com]
        big = float(abs(centroidal.inertia).max())
        inertia = [0.0 if abs(x) < 1e-12 * big else float(x) for x in centroidal.inertia.reshape(-1)]
        doc = (f"{mass:.6g} kg, CoM ({', '.join(f'{x:.4g}' for x in com)}) m from the platform CoG, inertia diagonal "
               f"({', '.join(f'{inertia[k]:.4g}' for k in (0, 4, 8))}) kg*m^2")
    return {"mass": c_literal(mass, real), "com": [c_literal(x, real) for x in com],
            "inertia": [c_literal(x, real) for x in inertia], "doc": doc, "workspace_kib": round(size / 1024)}


IK_SEEDS = 8


def ik_seeds(leg) -> list[list[float]]:
    """Starting postures of the numerical IK: the standing posture, then fixed points spread over the
    joint ranges (a Kronecker sequence: deterministic, no two alike)."""
    joints = leg.model.joints
    seeds = [[j.stand.radians for j in joints]]
    for s in range(1, IK_SEEDS):
        seeds.append([j.lower.radians + ((s * math.sqrt(2 + 3 * i)) % 1.0) * (j.upper.radians - j.lower.radians)
                      for i, j in enumerate(joints)])
    return seeds


def leg_reach(leg) -> float:
    """m: the sum of a leg's link lengths (the scale of its positions)."""
    rows = list(leg.mdh_rows()) + [leg.model.contact]
    return max(sum(abs(float(r.b)) + abs(float(r.d)) + abs(float(r.r)) for r in rows[1:]) + abs(float(rows[0].r)), 1e-3)


def _wrapper_kernels(kernels: list[KernelSpec], kind: str, legs_only: bool = False) -> list[KernelSpec]:
    """The kernels the public wrapper of ``kind`` may call (WRAPPER_KINDS), of every model;
    legs_only: leaving out the full-robot kernels."""
    kinds = WRAPPER_KINDS.get(kind, (kind,))
    return [k for k in kernels if k.kind in kinds and not (legs_only and k.model is None)]


def _bounded_kinds(kernels: list[KernelSpec]) -> dict[str, bool]:
    """Per leg-kernel kind: True when every model's kernel of that kind is bounded (KernelSpec.bounded),
    so that the wrapper may skip its output check."""
    return {kind: all(k.bounded for k in _wrapper_kernels(kernels, kind, legs_only=True)) for kind in KERNEL_ORDER}


def _input_limits(kernels: list[KernelSpec]) -> dict[str, int | None]:
    """Per kernel kind (leg kinds and robot_inverse_dynamics): the exponent below which the wrapper's
    inputs need no output check, i.e. the smallest KernelSpec.input_limit over the models, less 2 bits
    for the wrapper's own frame rotation of its inputs (|R v|_i <= 3 max|v|); None when some model's
    kernel of that kind has no such bound (it is then always checked)."""
    out = {}
    for kind in [*KERNEL_ORDER, "robot_inverse_dynamics", "robot_inverse_dynamics_unloaded"]:
        limits = [k.input_limit for k in _wrapper_kernels(kernels, kind)]
        out[kind] = min(limits) - 2 if limits and None not in limits and min(limits) >= 2 else None
    return out


def _sincos_spans(robot: Robot, kernels: list[KernelSpec]) -> dict[str, tuple[int, int]]:
    """Per leg-kernel kind: (first joint, count), the contiguous joints whose cos/sin some model's
    kernel of that kind reads. The wrapper evaluates only those (the leg mass matrix and kinetic
    energy do not depend on the first joint, whose axis is fixed in the mount frame)."""
    out = {}
    for kind in KERNEL_ORDER:
        read = {j for k in _wrapper_kernels(kernels, kind, legs_only=True) for j in k.joints_read}
        out[kind] = (min(read), max(read) - min(read) + 1) if read else (0, robot.leg_dof)
    return out


def _template_env() -> jinja2.Environment:
    try:
        folder = resources.files("hexgen.templates")
        loader = jinja2.FileSystemLoader(str(folder))
    except ModuleNotFoundError:   # running from a source checkout without installing
        loader = jinja2.FileSystemLoader(str(Path(__file__).resolve().parents[3] / "templates"))
    return jinja2.Environment(loader=loader, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
                              undefined=jinja2.StrictUndefined, autoescape=False)


_WHAT = {
    "hexgen.h": "public C API", "hexgen.c": "public C API: checks, frames, dispatch",
    "hexgen.hpp": "C++ API with Eigen fixed-size types", "hx_kernels.h": "internal kernel declarations",
    "hx_kernels.c": "CasADi-generated kernels", "hx_fdp.h": "force distribution API",
    "hx_fdp.c": "force distribution: QP assembly and fallback",
    "hx_control.h": "control step API (operational-space computed torque)",
    "hx_control.c": "control step: leg kinematics, Eq. 35-36, force distribution, torque limits",
    "hx_regressor.h": "base-parameter regressor API (identification)",
    "hx_regressor.c": "base-parameter regressors: checks, frames, the description's base parameters",
    "hx_mpc.h": "convex MPC on the single-rigid-body model (API, world frame)",
    "hx_mpc.c": "convex MPC: the stand model, the reference, the condensed horizon QP",
    "hx_mpc_solve.c": "convex MPC: the horizon QP's solve and its HX_OK check",
    "hx_mpc_legs.h": "stance and swing legs under the MPC's plan (API)",
    "hx_mpc_legs.c": "stance and swing legs: inverse dynamics under the planned force, swing trajectory, foothold", "sources.mk": "file list for c_runtime/Makefile", "REPORT.md": "report",
}


def render_files(context: dict) -> dict[str, str]:
    """Render every output file; returns {file name: text}, manifest included."""
    env = _template_env()
    files = {}
    for name, template in OUTPUTS.items():
        files[name] = env.get_template(template).render(file=name, what=_WHAT[name], **context)
    manifest = {
        "generator": "hexgen", "version": context["versions"], "robot": context["robot"]["name"],
        "config_sha256": context["robot"]["sha256"], "files": sorted(files),
        "num_legs": context["robot"]["num_legs"], "leg_dof": context["robot"]["leg_dof"],
        "legs": [leg["name"] for leg in context["robot"]["legs"]], "real": context["real"],
        "kernels": {k.c_name: {"ops": k.ops.total} for k in context["kernels"]},
        "max_base_parameters": context["max_base"],
        "robot_base_parameters": context["robot_regressor"]["count"] if context["robot_regressor"] else 0,
    }
    files[MANIFEST] = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
    return files
