"""What the symbolic stage hands to the emit stage: a function's ports (name, flat entries, shape, meaning)
and the SymbolicFunction that holds them, with the input symbols the kernels share. The foundation of the
package's function builders (functions.py); it imports nothing of hexgen's."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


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


def vec(prefix: str, n: int):
    return tuple(sp.Symbol(f"{prefix}{i}", real=True) for i in range(n))


def port(name, entries, shape, doc) -> Port:
    if isinstance(entries, sp.MatrixBase):
        entries = tuple(entries.reshape(entries.shape[0] * entries.shape[1], 1)) if entries.shape[1] == 1 \
            else tuple(entries[i, j] for i in range(entries.shape[0]) for j in range(entries.shape[1]))
    return Port(name, tuple(entries), shape, doc)


def robot_symbols(L: int, n: int):
    """The full-robot functions' input symbols: per leg cos q, sin q, qd, qdd; then g, omega, domega, accel."""
    per_leg = ([vec(f"{name}{j}_", n) for j in range(L)] for name in ("cq", "sq", "qd", "qdd"))
    return (*per_leg, tuple(sp.Matrix(vec(s, 3)) for s in ("g", "w", "dw", "acc")))
