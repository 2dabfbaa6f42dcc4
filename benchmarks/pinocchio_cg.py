"""Pinocchio's own generated code as a benchmark contender (issue 16): build the generator
(pinocchio_cg_gen.cpp, Pinocchio + CppADCodeGen from the package index: cmeel-cppad, cmeel-cppadcodegen),
write its C, make the variant with hexgen's inline sincos, and count the operations of every
contender's compiled code the same way.

Operation count: the floating-point arithmetic instructions of the function as compiled for the benchmark
(-O3 -march=native -ffp-contract=fast; objdump): add, sub, mul, div, sqrt, fused multiply-add (one each,
scalar or packed), and negations, plus calls to sin / cos / sincos (libm; hexgen's inline hx_rt_sincos,
one per call for all joints, is not a call and its polynomial is not counted, for hexgen as for the
Pinocchio-CG variant that uses it, whose algebra is the plain variant's). The compiler has folded constants and
contracted a*b+c on every contender alike, so this is what each one executes; the counts hexgen's REPORT.md
gives (CasADi's instructions before the compiler) are printed beside them.
"""

from __future__ import annotations

import hashlib
import re
import subprocess
from pathlib import Path

from pinocchio_cxx import DEFINES, cmeel_prefix

ROOT = Path(__file__).resolve().parents[1]
GENERATOR = ROOT / "benchmarks" / "pinocchio_cg_gen.cpp"
C_FLAGS = ["-std=c99", "-O3", "-march=native", "-ffp-contract=fast", "-DNDEBUG"]
LEG_FUNCTIONS = {"leg_inverse_dynamics": "pcg_leg_rnea", "leg_mass_matrix": "pcg_leg_crba_world",
                 "leg_mass_matrix_local": "pcg_leg_crba_local", "leg_forward_dynamics": "pcg_leg_aba_world",
                 "leg_forward_dynamics_local": "pcg_leg_aba_local", "robot_inverse_dynamics": "pcg_robot_rnea"}


# issue 16's targets against the generated contenders (ratio contender / hexgen, every leg function and the
# robot ID; Pinocchio<casadi::SX> has none of its own and is held to plain Pinocchio-CG's)
GENERATED_TARGETS = {"pinocchio_cg": 2.5, "pinocchio_cg_sincos": 1.5, "pinocchio_casadi": 2.5}


def local_twin(contender: str) -> str:
    """The name of a generated contender's local-convention variant (M and FD are generated in both of
    Pinocchio's conventions): pinocchio_cg -> pinocchio_cg_local, pinocchio_cg_sincos ->
    pinocchio_cg_local_sincos, pinocchio_casadi -> pinocchio_casadi_local."""
    for code in ("pinocchio_cg", "pinocchio_casadi"):
        if contender.startswith(code):
            return contender.replace(code, code + "_local", 1)
    raise ValueError(f"{contender} is not a generated contender")


def generator(build: Path) -> Path:
    """The compiled generator, rebuilt only when its source changes (Pinocchio's templates on the AD scalar
    take ~2.5 min to compile)."""
    digest = hashlib.sha256(GENERATOR.read_bytes()).hexdigest()[:12]
    exe = build / f"pinocchio_cg_gen_{digest}"
    if not exe.exists():
        cmeel = cmeel_prefix()
        subprocess.run(["g++", "-std=c++17", "-O1", "-DNDEBUG", "-w", *DEFINES, f"-I{cmeel / 'include'}",
                        f"-I{cmeel / 'include' / 'eigen3'}", str(GENERATOR), f"-L{cmeel / 'lib'}", "-lpinocchio_default",
                        "-lboost_serialization", f"-Wl,-rpath,{cmeel / 'lib'}", "-ldl", "-o", str(exe)], check=True)
    return exe


def generate(build: Path, pin_leg: Path, pin_robot: Path, generator_dir: Path | None = None) -> Path:
    """Pinocchio-CG's C for the leg and robot functions (pinocchio_cg_gen.cpp's header comment); the
    generator is built in (and reused from) generator_dir, by default ``build``."""
    out = build / "pcg_kernels.c"
    subprocess.run([str(generator(generator_dir or build)), str(pin_leg), str(pin_robot), str(out)], check=True)
    return out


def with_hexgen_sincos(source: Path, leg_dof: int, robot_offset: int, robot_joints: int) -> Path:
    """The same code with every sin(x[k]) / cos(x[k]) of a joint angle taken from one call of hexgen's
    inline hx_rt_sincos at the top of the function (functions renamed pcg_sc_*): the algebra compared
    apart from the trigonometry. Every trig call of Pinocchio-CG's code here is of an input angle."""
    text = source.read_text()
    out = ['/* Pinocchio-CG code with hexgen\'s sincos, written by benchmarks/pinocchio_cg.py. */\n#include <math.h>\n'
           '#include "hexgen.h"\n#include "hx_runtime.h"\n']
    for m in re.finditer(r"void (pcg_\w+)\(const double \*x, double \*y\) \{\n(.*?)\n\}\n", text, re.S):
        name, body = m.group(1), m.group(2)
        first, count = (robot_offset, robot_joints) if name == "pcg_robot_rnea" else (0, leg_dof)

        def trig(match, first=first, count=count):
            k = int(match.group(2)) - first
            if not 0 <= k < count:
                raise ValueError(f"{name}: {match.group(0)} is not of a joint angle")
            return f"hx_cs[{k + (count if match.group(1) == 'sin' else 0)}]"
        body = re.sub(r"\b(sin|cos)\(x\[(\d+)\]\)", trig, body)
        if re.search(r"\b(sin|cos)\(", body):
            raise ValueError(f"{name}: a trig call of something other than an input angle")
        out.append(f"void {name.replace('pcg_', 'pcg_sc_')}(const double *x, double *y) {{\n"
                   f"  double hx_cs[{2 * count}];\n  hx_rt_sincos(x + {first}, {count}, hx_cs);\n{body}\n}}\n")
    path = source.with_name("pcg_kernels_sincos.c")
    path.write_text("\n".join(out))
    return path


def compile_objects(build: Path, sources: list[Path], include: list[Path]) -> list[Path]:
    objs = []
    for src in sources:
        obj = build / (src.stem + ".o")
        subprocess.run(["gcc", *C_FLAGS, *(f"-I{p}" for p in include), "-c", str(src), "-o", str(obj)], check=True)
        objs.append(obj)
    return objs


_ARITH = re.compile(r"\bv?(add|sub|mul|div|sqrt)[sp][sd]\b|\bv?fn?m(add|sub)\d{3}[sp][sd]\b")
_NEG = re.compile(r"\bv?xorp[sd]\b")           # x -> -x is a sign-bit flip
# a libm call: in a linked binary "call ... <sincos@plt>", in an object file its relocation line
_TRIG = re.compile(r"call\s+\S*<(sin|cos|sincos)f?(@plt)?>|R_X86_64_PLT32\s+(sin|cos|sincos)f?-0x4")


_CALL = re.compile(r"(?:call|jmp)\s+[0-9a-f]+\s+<([\w.]+?)(?:\+0x[0-9a-f]+)?>")


def op_counts(binary: Path, functions: list[str]) -> dict[str, dict[str, int]]:
    """{function: {"arith": n, "neg": n, "trig": n}} from the disassembly of ``binary`` (module doc); calls
    to other functions of the same binary (CasADi's C keeps its body in a static function the compiler
    may or may not inline) are counted into the caller, once per call site."""
    text = subprocess.run(["objdump", "-dr", "--no-show-raw-insn", str(binary)], capture_output=True, text=True, check=True).stdout
    bodies = {m.group(1): m.group(2) for m in re.finditer(r"^[0-9a-f]+ <([\w.]+)>:\n(.*?)(?=\n[0-9a-f]+ <|\Z)", text, re.S | re.M)}

    def count(fn: str, seen: tuple = ()) -> dict[str, int]:
        body = bodies[fn]
        out = {"arith": len(_ARITH.findall(body)), "neg": len(_NEG.findall(body)), "trig": len(_TRIG.findall(body))}
        for callee in _CALL.findall(body):
            if callee in bodies and callee != fn and callee not in seen:
                for k, v in count(callee, seen + (fn,)).items():
                    out[k] += v
        return out

    missing = [fn for fn in functions if fn not in bodies]
    if missing:
        raise ValueError(f"{', '.join(missing)} not found in {binary}")
    return {fn: count(fn) for fn in functions}


def contender_op_counts(hexgen_lib: Path, model: str, pcg_object: Path) -> dict[tuple[str, str], dict[str, int]]:
    """(contender, function) -> op counts (op_counts) of hexgen's kernels for leg model ``model`` in
    ``hexgen_lib`` and of Pinocchio-CG's functions in ``pcg_object``, as the benchmarks name them. hexgen's
    kernels exclude the wrapper's one inline sincos, counted as one trig; the sincos variant of
    Pinocchio-CG has the plain variant's algebra and one inline sincos likewise."""
    hexgen_kernels = {"leg_inverse_dynamics": f"hxk_{model}_inverse_dynamics_free", "leg_mass_matrix": f"hxk_{model}_mass_matrix",
                      "leg_forward_dynamics": f"hxk_{model}_forward_dynamics", "robot_inverse_dynamics": "hxk_robot_inverse_dynamics_unloaded"}
    counts = op_counts(hexgen_lib, list(hexgen_kernels.values()))
    out = {("hexgen", f): {**counts[k], "trig": 1} for f, k in hexgen_kernels.items()}
    plain = op_counts(pcg_object, list(LEG_FUNCTIONS.values()))
    for function, k in LEG_FUNCTIONS.items():
        local = function.endswith("_local")
        base = function.removesuffix("_local")
        out[("pinocchio_cg_local" if local else "pinocchio_cg", base)] = plain[k]
        out[("pinocchio_cg_local_sincos" if local else "pinocchio_cg_sincos", base)] = {**plain[k], "trig": 1}
    return out
