"""Evidence for docs/beyond.md: how good can each candidate family of approximants get?

For each family f = x / P(t)^k (P of degree d in t = (1 - x)/s, P(0) = 1),
fit P per exponent n (minimising the L12 norm of the error envelope of both targets,
max(|f - x^n| / 0.01, epicentre |f - x^n| / x^n / 0.006), continuation in n)
and report the worst whole-lobe absolute and epicentre relative errors over
n in a log grid of [1, 1000]. This is the best a family can do with per-n
coefficients; the shipped rational4 (k = 4, d = 3) then replaces the per-n
fit by closed forms in s (scripts/fit_rational4.py), and its own figures
come from `cubicbrdf analyze`.

Needs scipy (`pip install -e ".[dev]"`). Usage: .venv/bin/python scripts/beyond_candidates.py docs/figures/beyond_candidates.json  (~1 min)
"""

from __future__ import annotations

import json
import sys

import numpy as np
from scipy.optimize import minimize

LN2 = np.log(2.0)
FAMILIES = {  # name: (k, degree, GL operations besides clamp)
    "x/P3": (1, 3, "sub, mul, 3 fma, div"),
    "x/P4": (1, 4, "sub, mul, 4 fma, div"),
    "x/P2^2": (2, 2, "sub, 2 mul, 2 fma, div"),
    "x/P3^2": (2, 3, "sub, 2 mul, 3 fma, div"),
    "x/P2^4": (4, 2, "sub, 3 mul, 2 fma, div"),
    "x/P3^4 (rational4)": (4, 3, "sub, 3 mul, 3 fma, div"),
    "x/P2^8": (8, 2, "sub, 4 mul, 2 fma, div"),
}


def _data(n):
    s = -np.expm1(-LN2 / n)
    u = np.unique(np.concatenate([np.linspace(0, s, 400), np.linspace(s, min(1, 30 * s), 1200), np.linspace(0, 1, 800)]))
    return u, s, (1 - u) ** n


def _errors(c, k, data):
    u, s, exact = data
    t = u / s
    p = np.polyval(np.concatenate([np.asarray(c)[::-1], [1.0]]), t)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        f = (1 - u) / p**k
    absolute = np.abs(f - exact)
    epi = exact >= 0.5
    relative = absolute[epi] / exact[epi]
    return f, absolute, relative


def _envelope(c, k, data):
    f, absolute, relative = _errors(c, k, data)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        return np.array([1e9])
    e = absolute / 0.01
    e[data[2] >= 0.5] = np.maximum(e[data[2] >= 0.5], relative / 0.006)
    return e


def family(k, degree, ns):
    z = LN2 / k
    c = np.array([z**i / np.prod(np.arange(1, i + 1)) for i in range(1, degree + 1)])
    worst_abs = worst_rel = 0.0
    monotone = True
    for n in ns:
        data = _data(n)
        objective = lambda cc, data=data: float(np.sum(_envelope(cc, k, data) ** 12) ** (1 / 12))  # noqa: E731
        c = minimize(objective, c, method="Nelder-Mead", options={"maxiter": 8000, "xatol": 1e-12, "fatol": 1e-12}).x
        f, absolute, relative = _errors(c, k, data)
        worst_abs, worst_rel = max(worst_abs, float(absolute.max())), max(worst_rel, float(relative.max()))
        monotone &= bool(np.all(np.diff(f) <= 1e-15))  # u ascending: f must not increase
    return {"worst_abs": worst_abs, "worst_rel_epicentre": worst_rel, "monotone": monotone}


def main(out: str) -> None:
    ns = np.concatenate([[1e7], np.geomspace(1, 1000, 40)[::-1]])
    doc = {}
    for name, (k, degree, ops) in FAMILIES.items():
        doc[name] = {"k": k, "degree": degree, "gl_ops": ops, **family(k, degree, ns)}
        row = doc[name]
        print(f"{name:20s} abs {row['worst_abs']:.4f}  rel {row['worst_rel_epicentre']:.4f}  "
              f"monotone {row['monotone']}  ({ops})", flush=True)
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "beyond_candidates.json")
