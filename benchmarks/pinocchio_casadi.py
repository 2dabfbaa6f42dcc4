"""Pinocchio templated on CasADi's SX as a benchmark contender (issue 16): build the generator
(pinocchio_casadi_gen.cpp: Pinocchio's algorithms on casadi::SX, against the CasADi the project already
installs), then write CasADi's own C for its functions, as a Pinocchio + CasADi user would ship them.

The SX graphs go through casadi.cse (one call a user would make; it can only help the contender) and
CasADi's CodeGenerator; each function gets a plain `void pcas_NAME(const double *x, double *y)` entry
(the CasADi calling convention's argument arrays filled in: a few stores, like hexgen's own wrappers),
so that the harness calls it like Pinocchio-CG's (pinocchio_cg.py). CasADi's C calls libm's sin and cos
where Pinocchio takes them, so there is no "with hexgen's sincos" variant of this contender.
"""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path

from pinocchio_cxx import DEFINES, cmeel_prefix

ROOT = Path(__file__).resolve().parents[1]
GENERATOR = ROOT / "benchmarks" / "pinocchio_casadi_gen.cpp"
FUNCTIONS = ("leg_rnea", "leg_crba_world", "leg_crba_local", "leg_aba_world", "leg_aba_local", "robot_rnea")


def _casadi_dir() -> Path:
    import casadi
    return Path(casadi.__file__).resolve().parent


def generator(build: Path) -> Path:
    """The compiled generator, rebuilt only when its source changes (~2 min: Pinocchio's templates on SX)."""
    digest = hashlib.sha256(GENERATOR.read_bytes()).hexdigest()[:12]
    exe = build / f"pinocchio_casadi_gen_{digest}"
    if not exe.exists():
        cmeel, cas = cmeel_prefix(), _casadi_dir()
        subprocess.run(["g++", "-std=c++17", "-O1", "-DNDEBUG", "-w", *DEFINES, f"-I{cmeel / 'include'}",
                        f"-I{cmeel / 'include' / 'eigen3'}", f"-I{cas / 'include'}", str(GENERATOR),
                        f"-L{cmeel / 'lib'}", "-lpinocchio_default", "-lboost_serialization", f"-Wl,-rpath,{cmeel / 'lib'}",
                        f"-L{cas}", "-lcasadi", f"-Wl,-rpath,{cas}", "-o", str(exe)], check=True)
    return exe


def generate(build: Path, pin_leg: Path, pin_robot: Path, generator_dir: Path | None = None) -> tuple[Path, dict]:
    """(pcas_kernels.c, {name: CasADi instruction count after cse}) for the functions of FUNCTIONS."""
    import casadi as ca
    folder = build / "pcas"
    folder.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(generator(generator_dir or build)), str(pin_leg), str(pin_robot), str(folder)], check=True)
    cg = ca.CodeGenerator("pcas_kernels.c", {"with_header": False, "casadi_real": "double"})
    entries, counts = [], {}
    for name in FUNCTIONS:
        f = ca.Function.load(str(folder / f"pcas_{name}.casadi"))
        x = ca.SX.sym("x", f.size1_in(0))
        g = ca.Function(f"pcas_{name}_casadi", [x], [ca.cse(f(x))])
        counts[name] = g
        cg.add(g)
        entries.append(
            f"void pcas_{name}(const double *x, double *y) {{\n"
            f"  const double *arg[{max(g.sz_arg(), 1)}] = {{x}};\n  double *res[{max(g.sz_res(), 1)}] = {{y}};\n"
            f"  casadi_int iw[{max(g.sz_iw(), 1)}];\n  double w[{max(g.sz_w(), 1)}];\n"
            f"  pcas_{name}_casadi(arg, res, iw, w, 0);\n}}\n")
    out = build / "pcas_kernels.c"
    out.write_text(cg.dump() + "\n/* plain entries, written by benchmarks/pinocchio_casadi.py */\n" + "\n".join(entries))
    return out, counts


def contender_op_counts(pcas_object: Path) -> dict[tuple[str, str], dict[str, int]]:
    """(contender, function) -> compiled op counts of this contender's functions in ``pcas_object``,
    counted as pinocchio_cg.op_counts counts every contender (libm sin/cos calls as trig)."""
    import pinocchio_cg
    names = {f: k.replace("pcg_", "pcas_") for f, k in pinocchio_cg.LEG_FUNCTIONS.items()}
    counts = pinocchio_cg.op_counts(pcas_object, list(names.values()))
    return {("pinocchio_casadi_local" if f.endswith("_local") else "pinocchio_casadi", f.removesuffix("_local")): counts[k]
            for f, k in names.items()}
