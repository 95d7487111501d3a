"""Derive the coefficient of the ``exp2lin`` lobe, x exp2(c (x - 1)): one MAD and one exp2 a light.

    f(x) = x exp2(y),   y = -(n - 1) / ln 2 * k1 * u,   u = 1 - x,   k1 = 1 + s (a0 + s (a1 + s a2)),

with s = 1 - 0.5^(1/n): the one-coefficient member of the exp2poly family
(``scripts/fit_exp2poly.py``). k1 = 1 is the first term of the Taylor series of
x^(n-1); the fit widens the Gaussian a little where the series' next term,
(n - 1) u^2 / 2, shows. One coefficient cannot follow x^n at small n, so the
fit holds only from the n where its per-n optimum meets both goals (whole-lobe
absolute error <= 1/255, epicentre relative error <= 0.2 %): about 43.

1. Per-n minimax of k1 (``fit_exp2poly.fit_one``) on 48 log-spaced n in [30, 1e5].
2. (k1 - 1) / s as a quadratic in s: least squares over those n, then the
   three constants refined by Nelder-Mead on the largest ratio of the closed
   form's envelope to the per-n optimum's over n >= 40.
3. Report: EXP2LIN_POLYNOMIAL; the smallest n from which the closed form meets
   both goals at every n (bisection, with a check on 2000 log-spaced n above
   it); the worst errors above it; the errors at n = 1, 2, 5, 10, 20.

Needs scipy. Usage: .venv/bin/python scripts/fit_exp2lin.py   (about 1 minute)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fit_exp2poly import ABS_BOUND, REL_BOUND, _gap, envelope, fit_one  # noqa: E402

NS = np.geomspace(30, 1e5, 48)


def closed_k1(p, s):
    return 1 + s * (p[0] + s * (p[1] + s * p[2]))


def worst_closed(p, n):
    return float(np.max(envelope(np.array([closed_k1(p, _gap(n))]), n)))


def errors(p, n):
    """(whole-lobe absolute, epicentre relative) error of the closed form at n on a dense grid."""
    s = _gap(n)
    u = np.unique(np.concatenate([np.linspace(0, 1, 20001), s * np.linspace(0, min(1 / s, 40.0), 20001)]))
    u = u[u <= 1]
    exact = (1 - u) ** n
    f = (1 - u) * np.exp2(-(n - 1) / np.log(2) * closed_k1(p, s) * u)
    err = np.abs(f - exact)
    epi = exact >= 0.5
    return float(err.max()), float((err[epi] / exact[epi]).max())


def main() -> None:
    k, per_n = [1.05], []
    for n in NS:
        k, w = fit_one(n, k, iterations=80)
        per_n.append((float(k[0]), w))
    k1 = np.array([v for v, _ in per_n])
    opt = np.array([w for _, w in per_n])
    s = _gap(NS)
    p0 = np.polyfit(s, (k1 - 1) / s, 2)[::-1]
    keep = NS >= 40

    def objective(p):
        return max(worst_closed(p, n) / max(o, 0.05) for n, o in zip(NS[keep], opt[keep]))

    p = minimize(objective, p0, method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-9, "maxiter": 3000}).x
    print(f"EXP2LIN_POLYNOMIAL = ({p[0]!r}, {p[1]!r}, {p[2]!r})")
    print(f"closed form / per-n optimum, worst over n >= 40: {objective(p):.4f}")
    lo, hi = 20.0, 60.0
    for _ in range(40):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if worst_closed(p, mid) > 1 else (lo, mid)
    dense = np.geomspace(hi, 1e5, 2000)
    env = [worst_closed(p, n) for n in dense]
    print(f"meets both goals from n = {hi:.3f}: worst envelope {max(env):.4f} over 2000 n in [{hi:.3f}, 1e5]")
    worst = [(errors(p, n), n) for n in dense[::20]]
    (whole, _), n_whole = max(worst, key=lambda t: t[0][0])
    (_, epi), n_epi = max(worst, key=lambda t: t[0][1])
    print(f"above it: whole-lobe {whole:.4%} (n = {n_whole:.1f}; bound {ABS_BOUND:.4%}), "
          f"epicentre {epi:.4%} (n = {n_epi:.1f}; bound {REL_BOUND:.2%})")
    for n in (1, 2, 5, 10, 20, hi):
        whole, epi = errors(p, n)
        print(f"  n = {n:8.3f}: whole-lobe {whole:.4%}, epicentre {epi:.4%}")


if __name__ == "__main__":
    main()
