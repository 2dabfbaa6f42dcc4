"""Fit the polynomial tables of hx_rt_sincos (c_runtime/hx_runtime.h) and print them as C.

    python c_runtime/tools/fit_sincos.py          # a few seconds; needs mpmath (a SymPy dependency)

hx_rt_sincos evaluates, for |x| <= HX_TRIG_DIRECT (just past pi, which covers every revolute joint's
range), one polynomial each without any argument reduction:

    sin x = x + x^3 P(x^2),    cos x = 1 + x^2 Q(x^2)

P and Q minimise the largest absolute error of sin and cos on [-R, R]: a weighted least-squares fit on
Chebyshev nodes in 50-digit arithmetic, re-weighted by Lawson's rule until the error levels out
(near-minimax). The printed error is the truncation error of the fit itself; rounding in hx_real adds
a few units of the last place of the largest term (|x^3/6| ~ 5 at pi). tests/test_runtime_trig.py
measures what the C achieves against libm.
"""

from __future__ import annotations

import mpmath as mp

RADIUS = "3.1416"                              # HX_TRIG_DIRECT
TERMS = {"double": (10, 10), "float": (6, 7)}  # coefficients of P and Q per precision


def fit(kind: str, terms: int, radius, nodes: int = 300, rounds: int = 25):
    """Coefficients c_0..c_{terms-1} and the largest absolute error on [-radius, radius]."""
    xs = [radius * mp.cos(mp.pi * (k + mp.mpf(1) / 2) / nodes) for k in range(nodes)]
    xs = [x for x in xs if x > 0]               # both functions are even/odd: half the interval suffices
    power = 3 if kind == "sin" else 2
    exact = [(mp.sin(x) - x) / x**3 if kind == "sin" else (mp.cos(x) - 1) / x**2 for x in xs]
    weights = [mp.mpf(1)] * len(xs)
    for _ in range(rounds):
        a = mp.matrix(len(xs), terms)
        b = mp.matrix(len(xs), 1)
        for i, x in enumerate(xs):
            s = mp.sqrt(weights[i]) * x**power      # error of sin/cos itself, not of P or Q
            for j in range(terms):
                a[i, j] = (x * x) ** j * s
            b[i] = exact[i] * s
        c = mp.lu_solve(a.T * a, a.T * b)
        err = [abs(sum(c[j] * (x * x) ** j for j in range(terms)) - exact[i]) * x**power for i, x in enumerate(xs)]
        total = sum(w * e for w, e in zip(weights, err))
        weights = [w * e / total for w, e in zip(weights, err)]
    return [c[j] for j in range(terms)], max(err)


def main() -> None:
    mp.mp.dps = 50
    radius = mp.mpf(RADIUS)
    for precision, (n_sin, n_cos) in TERMS.items():
        for kind, n in (("sin", n_sin), ("cos", n_cos)):
            coeffs, err = fit(kind, n, radius)
            digits = 17 if precision == "double" else 9
            suffix = "" if precision == "double" else "f"
            text = ", ".join(mp.nstr(c, digits, min_fixed=0, max_fixed=0) + suffix for c in coeffs)
            print(f"/* {precision} {kind}: {n} coefficients, fit error {mp.nstr(err, 3)} on |x| <= {RADIUS} */")
            print(f"{{{text}}}")


if __name__ == "__main__":
    main()
