"""SymPy straight-line program -> CasADi SX graph.

Intermediate symbols are expanded on demand with a memo, so every definition becomes one shared SX
node whatever the number of uses; CasADi's ``cse`` then merges structurally equal subexpressions.
"""

from __future__ import annotations

import re

import casadi as ca
import sympy as sp

from ..symbolic.functions import SymbolicFunction


class _Converter:
    def __init__(self, definitions: dict, env: dict):
        self.definitions = definitions
        self.memo: dict = dict(env)
        # SX node (element_hash) -> (levels of dependent operations behind it, the node); holding the
        # node keeps it alive, so that a hash is never reused by a later node within one conversion
        self.depth: dict = {}

    def __call__(self, expr):
        stack = [expr]
        while stack:                       # iterative post-order: deep programs must not hit the recursion limit
            e = stack[-1]
            if e in self.memo:
                stack.pop()
                continue
            children = self._children(e)
            pending = [c for c in children if c not in self.memo]
            if pending:
                stack.extend(pending)
                continue
            stack.pop()
            self.memo[e] = self._build(e, [self.memo[c] for c in children])
        return self.memo[expr]

    def _children(self, e):
        if e.is_Symbol:
            if e not in self.definitions:
                raise KeyError(f"free symbol {e} is neither an input nor a definition")
            return [self.definitions[e]]
        if e.is_Number or isinstance(e, sp.NumberSymbol):
            return []
        if e.is_Pow:
            return [e.base]
        if e.is_Mul:
            return [b for b, _ in self._mul_factors(e)]
        if e.is_Add:   # the monomials; their coefficients are applied per group (see _sum)
            return [r for _, r in _terms(e)]
        return list(e.args)

    @staticmethod
    def _mul_factors(e):
        """Mul as (base, integer exponent) pairs so that x * y**-1 becomes one division."""
        out = []
        for a in e.args:
            if a.is_Pow and a.exp.is_Integer:
                out.append((a.base, int(a.exp)))
            else:
                out.append((a, 1))
        return out

    def _build(self, e, kids):
        if e.is_Symbol:
            return kids[0]
        if e.is_Number or isinstance(e, sp.NumberSymbol):
            return ca.SX(float(e))
        if e.is_Add:
            return self._sum([c for c, _ in _terms(e)], kids)
        if e.is_Mul:
            # the numeric coefficient multiplies last, so that c1*x*y and c2*x*y share x*y
            num, den, coeff = [], [], ca.SX(1.0)
            for (base, exp), k in zip(self._mul_factors(e), kids):
                if base.is_Number and exp == 1:
                    coeff = k
                    continue
                (num if exp > 0 else den).append(_int_power(k, abs(exp)))
            top = self._balanced(num, lambda a, b: a * b) if num else ca.SX(1.0)
            top = top if not den else top / self._balanced(den, lambda a, b: a * b)
            return top if float(coeff) == 1.0 else coeff * top
        if e.is_Pow:
            x, p = kids[0], e.exp
            if p.is_Integer:
                return _int_power(x, int(p)) if int(p) > 0 else 1.0 / _int_power(x, -int(p))
            if p == sp.Rational(1, 2):
                return ca.sqrt(x)
            if p == sp.Rational(-1, 2):
                return 1.0 / ca.sqrt(x)
            return x ** float(p)
        fn = {sp.sin: ca.sin, sp.cos: ca.cos, sp.atan2: ca.atan2, sp.tan: ca.tan, sp.acos: ca.acos,
              sp.asin: ca.asin, sp.atan: ca.atan, sp.Abs: ca.fabs, sp.sign: ca.sign}.get(type(e))
        if fn is None:
            raise NotImplementedError(f"no CasADi counterpart for {type(e).__name__} in {e}")
        return fn(*kids)


    def _sum(self, coeffs, monomials):
        """sum_k c_k m_k with the terms grouped by |c_k|: c (sum of m_k - sum of m_l) costs one
        multiplication per distinct coefficient instead of one per term (-0.2 x + 0.2 y = 0.2 (y - x))."""
        groups: dict = {}
        constant = ca.SX(0.0)
        for c, m in zip(coeffs, monomials):
            if m.is_constant() and float(m) == 1.0:
                constant = ca.SX(float(c))
                continue
            plus, minus = groups.setdefault(abs(float(c)), ([], []))
            (plus if c > 0 else minus).append(m)
        parts, negative = [], []
        for mag, (plus, minus) in groups.items():
            if plus:
                value = self._balanced(plus, lambda a, b: a + b)
                value = value - self._balanced(minus, lambda a, b: a + b) if minus else value
                parts.append(value if mag == 1.0 else ca.SX(mag) * value)
            else:
                value = self._balanced(minus, lambda a, b: a + b)
                negative.append(value if mag == 1.0 else ca.SX(mag) * value)
        if float(constant) != 0.0:
            parts.append(constant)
        if not parts:
            return -self._balanced(negative, lambda a, b: a + b)
        total = self._balanced(parts, lambda a, b: a + b)
        return total - self._balanced(negative, lambda a, b: a + b) if negative else total

    def _levels(self, x) -> int:
        """Operations on the longest path from an input to x (inputs and constants: 0)."""
        known = self.depth.get(x.element_hash())
        if known is not None:
            return known[0]
        if x.is_leaf():
            return 0
        levels = 1 + max(self._levels(x.dep(i)) for i in range(x.n_dep()))
        self.depth[x.element_hash()] = (levels, x)
        return levels

    def _balanced(self, terms, combine):
        """Combine the terms of an associative sum or product two at a time, always the two that are
        ready first (fewest levels of operations behind them): the result has the least depth, so the
        emitted C's critical path is ~log2(n) operations long instead of the n - 1 of a left fold.
        Ties keep the order SymPy gives (deterministic output)."""
        queue = [(self._levels(t), i, t) for i, t in enumerate(terms)]
        serial = len(queue)
        while len(queue) > 1:
            queue.sort(key=lambda item: (item[0], item[1]))
            (da, _, a), (db, _, b) = queue[0], queue[1]
            node = combine(a, b)
            self.depth[node.element_hash()] = (1 + max(da, db), node)
            queue = queue[2:] + [(1 + max(da, db), serial, node)]
            serial += 1
        return queue[0][2]


def _terms(e):
    """A sum's terms as (numeric coefficient, monomial); a constant term is (value, 1)."""
    return [a.as_coeff_Mul() for a in e.args]


def _int_power(x, n: int):
    if n == 0:
        return ca.SX(1.0)
    acc = x
    for _ in range(n - 1):
        acc = acc * x
    return acc


def to_casadi(fn: SymbolicFunction, c_name: str) -> ca.Function:
    """Build the CasADi Function ``c_name(inputs...) -> (outputs...)`` with CSE applied."""
    sx_inputs, env = [], {}
    for port in fn.inputs:
        sym = ca.SX.sym(port.name, len(port.entries))
        sx_inputs.append(sym)
        for i, s in enumerate(port.entries):
            env[s] = sym[i]
    convert = _Converter(fn.definitions, env)
    outputs = [ca.vertcat(*[convert(sp.sympify(e)) for e in port.entries]) for port in fn.outputs]
    outputs = ca.cse(outputs)
    # CasADi refuses a name with consecutive underscores (a leg model "leg_" makes hxk_leg__fk); the name is
    # only CasADi's label -- the C kernel's name comes from the templates -- so the runs are collapsed for it
    label = re.sub(r"_{2,}", "_", c_name)
    return ca.Function(label, sx_inputs, outputs, [p.name for p in fn.inputs], [p.name for p in fn.outputs])
