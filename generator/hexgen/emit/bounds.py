"""Overflow bounds of a polynomial kernel, proven at generation time.

A kernel made only of +, -, * and negation (``c_printer.is_polynomial``) cannot produce an infinity or
a NaN from finite inputs unless some intermediate value overflows. Propagating magnitude bounds
through its instructions (|a + b| <= |a| + |b|, |a b| = |a| |b|) gives, for inputs below 2^e, a bound
on every intermediate value; the largest e that keeps all of them below 2^limit lets the wrapper
replace the check of the results (after the kernel, on the critical path) by a check of the inputs'
magnitudes (before it, off the critical path, merged with the finiteness test it makes anyway).

Bounds are carried as base-2 logarithms so that no bound itself overflows.
"""

from __future__ import annotations

import math

import casadi as ca

# Largest magnitude any intermediate value may reach, as a power of two: 4 bits below the type's
# largest finite value (2^1024, 2^128), which covers the wrappers' frame rotations of inputs and
# results (each component of R v is at most 3 max|v|) and the rounding of every operation.
LIMIT_LOG2 = {"double": 1020, "float": 124}

# The joints' cos/sin as hx_rt_sincos returns them: |value| <= 1 + 1e-14 (tests/test_runtime_trig.py)
_UNIT_LOG2 = math.log2(1 + 1e-14)


def _log2_sum(a: float, b: float) -> float:
    """log2(2^a + 2^b), exact enough for bounds (a or b may be -inf: a zero)."""
    hi, lo = max(a, b), min(a, b)
    return hi if lo == -math.inf else hi + math.log2(1.0 + 2.0 ** (lo - hi))


def max_log2(f: ca.Function, input_log2: list[float]) -> float:
    """log2 of a bound on every intermediate and output value of the polynomial ``f`` when every entry
    of input k has magnitude at most 2^input_log2[k]."""
    work: dict[int, float] = {}
    worst = -math.inf
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        args = f.instruction_input(k)
        if op == ca.OP_OUTPUT:
            continue
        if op == ca.OP_INPUT:
            value = input_log2[args[0]]
        elif op == ca.OP_CONST:
            c = abs(float(f.instruction_constant(k)))
            value = math.log2(c) if c > 0 else -math.inf
        elif op in (ca.OP_ADD, ca.OP_SUB):
            value = _log2_sum(work[args[0]], work[args[1]])
        elif op == ca.OP_MUL:
            value = work[args[0]] + work[args[1]]
        elif op == ca.OP_SQ:
            value = 2 * work[args[0]]
        elif op == ca.OP_TWICE:
            value = work[args[0]] + 1
        elif op == ca.OP_NEG:
            value = work[args[0]]
        else:
            raise ValueError(f"{f.name()}: instruction {op} is not +, -, * or negation")
        work[f.instruction_output(k)[0]] = value
        worst = max(worst, value)
    return worst


def free_input_exponent(f: ca.Function, unit_inputs: set[int], precision: str) -> int | None:
    """The largest integer e >= 0 such that no value of the polynomial ``f`` exceeds
    2^LIMIT_LOG2[precision] when the inputs in ``unit_inputs`` hold cos/sin values and every entry of
    the others is below 2^e; None when even e = 0 does not (or f has no other input)."""
    others = [k for k in range(f.n_in()) if k not in unit_inputs]
    if not others:
        return None
    limit = LIMIT_LOG2[precision]

    def fits(e: int) -> bool:
        return max_log2(f, [_UNIT_LOG2 if k in unit_inputs else float(e) for k in range(f.n_in())]) <= limit

    if not fits(0):
        return None
    lo, hi = 0, limit                  # fits(lo); the bound grows at least linearly in e, so fits(limit + 1) is false
    while lo < hi:
        mid = (lo + hi + 1) // 2
        lo, hi = (mid, hi) if fits(mid) else (lo, mid - 1)
    return lo
