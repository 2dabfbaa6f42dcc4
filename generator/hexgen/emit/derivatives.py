"""Partial derivatives of a leg's dynamics (issue 27, first layer): CasADi's algorithmic differentiation of
the very graphs the dynamics kernels are printed from, emitted as kernels of their own.

Per leg model, in the mount frame like every leg kernel (the wrappers of hexgen.c rotate f into the body
frame's derivative, see hexgen.h):
  inverse_dynamics_derivatives:  (cs, qd, qdd, g, f) -> dtau/dq, dtau/dqd, dtau/df   of tau = M qdd + H - J^T f
  forward_dynamics_derivatives:  (cs, qd, tau, g, f) -> dqdd/dq, dqdd/dqd, dqdd/dtau of qdd = M^-1 (tau + J^T f - H)
The kernels take the joints as (cos q, sin q), as every kernel does; the derivative with respect to q is
the chain rule d/dq_i = -sin q_i d/dcos q_i + cos q_i d/dsin q_i, applied in the graph, so no libm call
enters. dtau/dqdd is M (hx_leg_mass_matrix). Outputs are dense, row-major: entry (i, j) = d out_i / d in_j.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ..symbolic.functions import SymbolicFunction
from .casadi_bridge import to_casadi


@dataclass(frozen=True)
class DerivativeFunction:
    """A derivative kernel as CasADi built it: the function and its ports' (name, size, doc)."""
    kind: str
    doc: str
    function: ca.Function
    inputs: tuple[tuple[str, int, str], ...]
    outputs: tuple[tuple[str, int, str], ...]


def _row_major(m: ca.SX) -> ca.SX:
    """An SX matrix as a column of its entries in row-major order (CasADi stores by columns)."""
    return ca.densify(ca.reshape(m.T, m.numel(), 1))   # structural zeros written as zeros


def _d_dq(out: ca.SX, cs: ca.SX, n: int) -> ca.SX:
    """d out / dq (rows: out's entries, n columns) from the graph in cs = (cos q, sin q)."""
    jc = ca.jacobian(out, cs)
    c, s = cs[:n], cs[n:]
    return ca.horzcat(*[-s[i] * jc[:, i] + c[i] * jc[:, n + i] for i in range(n)])


def leg_derivative_functions(by_name: dict[str, SymbolicFunction], c_prefix: str, n: int) -> list[DerivativeFunction]:
    """The derivative kernels of one leg model from its symbolic inverse and forward dynamics."""
    out = []
    for kind, source, moving, what in (
            ("inverse_dynamics_derivatives", "inverse_dynamics", "qdd", "tau"),
            ("forward_dynamics_derivatives", "forward_dynamics", "tau", "qdd")):
        f = to_casadi(by_name[source], f"{c_prefix}_{source}_for_{kind}")
        cs, qd, third, g, force = (ca.SX.sym(name, size) for name, size in
                                   (("cs", 2 * n), ("qd", n), (moving, n), ("g", 3), ("f", 3)))
        value = f(cs, qd, third, g, force)
        value = value[0] if isinstance(value, (list, tuple)) else value
        results = [_d_dq(value, cs, n), ca.jacobian(value, qd), ca.jacobian(value, force if kind.startswith("inverse")
                                                                              else third)]
        last = ("df", 3, f"d{what}/df (n x 3, mount frame; = -J^T)") if kind.startswith("inverse") else \
            ("dtau", n, "dqdd/dtau (n x n; = M^-1)")
        names = ((f"d{what}_dq", n, f"d{what}/dq (n x n)"), (f"d{what}_dqd", n, f"d{what}/dqd (n x n)"),
                 (f"d{what}_{last[0]}", last[1], last[2]))
        outputs = ca.cse([_row_major(r) for r in results])
        label = f"{c_prefix}_{kind}".replace("__", "_")
        fn = ca.Function(label, [cs, qd, third, g, force], outputs)
        doc = (f"partial derivatives of {what} = " + ("M qdd + H - J^T f" if what == "tau" else "M^-1 (tau + J^T f - H)")
               + " (CasADi's algorithmic differentiation of the dynamics kernel's graph)")
        out.append(DerivativeFunction(kind, doc, fn,
                                      (("cs", 2 * n, "cos(q_i) then sin(q_i)"), ("qd", n, "rad/s"),
                                       (moving, n, "rad/s^2" if moving == "qdd" else "N*m"),
                                       ("g", 3, "gravity, mount frame (m/s^2)"), ("f", 3, "force ON the foot, mount frame (N)")),
                                      tuple((name, n * cols, doc) for name, cols, doc in names)))
    return out
