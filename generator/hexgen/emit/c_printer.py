"""CasADi Function -> the body of one C99 kernel, plus its operation count.

CasADi's generated file carries boilerplate (exported helpers, unused parameters) that is not
warning-free under -Wextra; we keep only the straight-line body of the function and print it into
our own file. If CasADi's output ever changes shape, :func:`kernel_body` fails loudly.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import casadi as ca

_OP_CLASSES = {
    "add": ("OP_ADD", "OP_SUB"),
    "mul": ("OP_MUL", "OP_TWICE", "OP_SQ"),
    "div": ("OP_DIV", "OP_INV"),
    "neg": ("OP_NEG", "OP_FABS", "OP_SIGN"),   # sign changes: negation, absolute value, sign (Coulomb friction)
    "trig": ("OP_SIN", "OP_COS", "OP_TAN", "OP_ATAN2", "OP_ACOS", "OP_ASIN", "OP_ATAN"),
    "sqrt": ("OP_SQRT",),
}


@dataclass(frozen=True)
class OpCount:
    """Floating-point operations of one kernel evaluation, by class."""
    add: int
    mul: int
    div: int
    neg: int
    trig: int
    sqrt: int

    @property
    def total(self) -> int:
        return self.add + self.mul + self.div + self.neg + self.trig + self.sqrt

    def summary(self) -> str:
        return (f"{self.total} ops: {self.add} add/sub, {self.mul} mul, {self.div} div, {self.neg} neg, "
                f"{self.trig} trig, {self.sqrt} sqrt")


def op_count(f: ca.Function) -> OpCount:
    """Count the instructions of ``f`` by class (inputs, outputs, constants and copies are free)."""
    by_code = {getattr(ca, op): name for name, ops in _OP_CLASSES.items() for op in ops if hasattr(ca, op)}
    counts = dict.fromkeys(_OP_CLASSES, 0)
    for k in range(f.n_instructions()):
        cls = by_code.get(f.instruction_id(k))
        if cls is not None:
            counts[cls] += 1
    return OpCount(**counts)


_POLYNOMIAL_OPS = ("OP_INPUT", "OP_OUTPUT", "OP_CONST", "OP_ADD", "OP_SUB", "OP_MUL", "OP_TWICE", "OP_SQ", "OP_NEG")


def is_polynomial(f: ca.Function) -> bool:
    """True when every instruction of ``f`` is an input, output, constant, +, -, * or negation: its
    outputs are then polynomials of its inputs with finite coefficients (no division, root or libm)."""
    allowed = {getattr(ca, op) for op in _POLYNOMIAL_OPS}
    return all(f.instruction_id(k) in allowed for k in range(f.n_instructions()))


_ARG = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")
_RES = re.compile(r"if \(res\[(\d+)\]!=0\) res\[\1\]\[(\d+)\]=")


_LITERAL = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][+-]?\d+)?)(?![\w.])")
_MATH = re.compile(r"\b(sin|cos|tan|atan2|acos|asin|atan|sqrt|fabs)\(")


def kernel_body(f: ca.Function, real: str = "double") -> str:
    """The C statements of ``f`` (declarations included), with ``arg``/``res`` indexed directly.

    The wrappers always pass every argument and result, so CasADi's null checks are dropped. For
    ``real = "float"`` every literal gets an ``f`` suffix and every math call its float variant, so
    the kernel never promotes to double (Cortex-M4F has no double FPU).
    """
    if f.sz_iw() != 0:
        raise RuntimeError(f"{f.name()}: integer workspace is not supported by the kernel printer")
    cg = ca.CodeGenerator(f"{f.name()}.c", {"casadi_real": "hx_real", "casadi_int": "int", "with_mem": False})
    cg.add(f)
    code = cg.dump()
    m = re.search(r"static int casadi_f0\([^)]*\) \{\n(.*?)\n  return 0;\n\}\n", code, re.S)
    if not m:
        raise RuntimeError(f"{f.name()}: CasADi's generated code has an unexpected shape; update c_printer.py")
    body = m.group(1)
    body = _ARG.sub(r"arg[\1][\2]", body)
    body = _RES.sub(r"res[\1][\2]=", body)
    body = body.replace("casadi_real", "hx_real").replace("casadi_sq(", "hx_sq(").replace("casadi_fabs(", "fabs(").replace("casadi_sign(", "hx_sign(")
    if "casadi_" in body or re.search(r"\bw\[|\biw\b", body):
        raise RuntimeError(f"{f.name()}: kernel uses a CasADi helper or workspace the printer does not map")
    if real == "float":
        body = _MATH.sub(r"\1f(", _LITERAL.sub(r"\1f", body))
    elif real != "double":
        raise ValueError(f"unknown precision {real!r} (double or float)")
    return body


_LANE_ARG = re.compile(r"arg\[(\d+)\]\[(\d+)\]")
_LANE_RES = re.compile(r"res\[(\d+)\]\[(\d+)\]=")


def lanes_body(body: str, lanes: int) -> str:
    """A kernel body (kernel_body) for ``lanes`` evaluations at once, lane l's entry i of port k at
    in<k>[i * lanes + l] (inputs) and out<k>[...] (outputs; CasADi's locals are a0, a1, ..., so the
    ports cannot be named a<k>): the statements unchanged, so that every lane
    computes bit for bit what the one-lane kernel computes; the caller wraps them in a loop over l, which
    the compiler vectorises across lanes (the statements have no control flow)."""
    body = _LANE_ARG.sub(lambda m: f"in{m.group(1)}[{m.group(2)} * {lanes} + l]", body)
    return _LANE_RES.sub(lambda m: f"out{m.group(1)}[{m.group(2)} * {lanes} + l]=", body)


def c_literal(x: float, real: str = "double") -> str:
    """Shortest round-trip decimal of a double, always with a '.' or exponent; 'f'-suffixed for float."""
    x = float(x) + 0.0   # turns -0.0 into 0.0
    if not math.isfinite(x):
        raise ValueError(f"non-finite constant {x}")
    s = repr(x)
    s = s if any(ch in s for ch in ".en") else s + ".0"
    return s + "f" if real == "float" else s
