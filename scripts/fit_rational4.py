"""Derive the coefficients of the ``rational4`` lobe (docs/beyond.md).

    f(x) = x / P(t)^4,   P(t) = 1 + a t + b t^2 + c t^3,   t = (1 - x) / s,   s = 1 - 0.5^(1/n)

1. For 120 log-spaced n in [1, 1000] (and n = 1e7, the large-n limit where
   x^n -> 2^-t), fit (a, b, c) to x^n by minimising the L12 norm of the
   error envelope  max(|f - x^n| / 0.01, [epicentre] |f - x^n| / x^n / 0.006),
   i.e. both accuracy targets (1 % whole lobe, 0.6 % epicentre) weighted by their bounds (continuation in n,
   Nelder-Mead).
2. Fit each coefficient as (1/2 - s) * (p0 + p1 s + p2 s^2 + p3 s^3): a
   closed form in s that vanishes at n = 1 (s = 1/2), where f = x exactly.
3. Print the 12 constants for cubicbrdf.coefficients.RATIONAL4_POLYNOMIALS
   and the worst envelope over 400 log-spaced n and every integer n <= 256.

Needs scipy (`pip install -e ".[dev]"`). Usage: .venv/bin/python scripts/fit_rational4.py   (about 10 s)
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

LN2 = np.log(2.0)
DEGREE = 4


def _gap(n):
    return -np.expm1(-LN2 / n)


def _data(n):
    s = _gap(n)
    u = np.unique(np.concatenate([np.linspace(0, s, 400), np.linspace(s, min(1, 30 * s), 1200), np.linspace(0, 1, 800)]))
    return u, s, (1 - u) ** n


def _model(c, u, s):
    t = u / s
    p = 1 + t * (c[0] + t * (c[1] + t * c[2]))
    return (1 - u) / p**4


def envelope(c, n):
    u, s, exact = _data(n)
    f = _model(c, u, s)
    e = np.abs(f - exact) / 0.01
    epi = exact >= 0.5
    e[epi] = np.maximum(e[epi], np.abs(f[epi] - exact[epi]) / exact[epi] / 0.006)
    return e


def fit_one(n, start, p=12):
    def objective(c):
        e = envelope(c, n)
        return float(np.sum(e**p) ** (1 / p)) if np.all(np.isfinite(e)) else 1e9

    return minimize(objective, start, method="Nelder-Mead", options={"maxiter": 6000, "xatol": 1e-12, "fatol": 1e-12}).x


def main() -> None:
    c = np.array([0.1734, 0.0143, 0.0012])  # near the large-n optimum; continuation from there
    rows = []
    for n in np.concatenate([[1e7], np.geomspace(1, 1000, 120)[::-1]]):
        c = fit_one(n, c)
        rows.append((_gap(n), *c))
    rows = np.array(rows)
    s = rows[:, 0]
    basis = np.stack([(0.5 - s) * s**j for j in range(DEGREE)], axis=1)
    polys = [np.linalg.lstsq(basis, rows[:, i + 1], rcond=None)[0] for i in range(3)]
    print("RATIONAL4_POLYNOMIALS = (")
    for name, poly in zip("abc", polys):
        print(f"    ({', '.join(repr(float(v)) for v in poly)}),  # {name}")
    print(")")
    worst, at = 0.0, 0.0
    for n in np.unique(np.concatenate([np.geomspace(1, 1000, 400), np.arange(1, 257)])):
        sn = _gap(n)
        coef = [(0.5 - sn) * np.polyval(poly[::-1], sn) for poly in polys]
        w = float(np.max(envelope(coef, n)))
        worst, at = max((worst, at), (w, n))
    print(f"worst envelope {worst:.4f} at n = {at:.4f} (1 = at a bound)")


if __name__ == "__main__":
    main()
