"""Derive the coefficients of the ``exp2poly`` lobe: one exp2 a light, below 8-bit visibility for every n.

    f(x) = x exp2(-t P(t)),   t = (1 - x) / s,   s = 1 - 0.5^(1/n)

written with u = 1 - x = s t in the form a shader evaluates,

    f(x) = x exp2(y),   y = -(n - 1) / ln 2 * (k1 u + k2 u^2 + k3 u^3 + k4 u^4),

so that P(t) = (n - 1) s / ln 2 * (k1 + k2 s t + k3 s^2 t^2 + k4 s^3 t^3). With
k_j = 1/j this is the Taylor series of x^(n-1) = exp2((n - 1) log2(1 - u)); the
fit corrects it where the truncation shows (small n). Two sides, chosen by n:

- n >= N_SPLIT (2.5): k4 = 0, P a quadratic (three coefficients);
- n < N_SPLIT: four coefficients.

The shader evaluates both as y = (x - 1) R(x), R(x) = (n - 1) / ln 2 * (k1 + k2 u
+ k3 u^2 + k4 u^3) in monomials of x: three FMAs for R and one, x R - R, for y,
then one exp2 and the multiply by x. The set of constants is the host's (or
from_n's) choice; the shader has no branch.

The error envelope of a coefficient set at exponent n is

    E(x) = max(|f - x^n| / (1/255),  [epicentre x^n >= 1/2] |f - x^n| / x^n / 0.002),

the two goals weighted by their bounds (E <= 1 everywhere: both met).

1. Per-n minimax: 36 log-spaced n in [N_SPLIT, 1e5] for the three-coefficient
   side and 24 in [1.005, N_SPLIT] for the four-coefficient side (continuation
   from the large-n end), minimising max E over the fit grid by sequential
   linear programming (the error linearised in k, an LP for the minimax step in
   a trust region, accepted only if the true maximum falls). Fit grid in u:
   1201 points uniform in x over [0, 1] and 1201 uniform in t over
   [0, min(1/s, 40)].
2. Closed form: each k_j as a polynomial in s of degree DEGREE - 1, on each
   side, refined by the same LP over all exponents of that side at once,
   minimising max_n  max E_closed(n) / max(E_opt(n), FLOOR): at each n the
   closed form is held to its own per-n optimum. Monotonicity (f' >= 0, i.e.
   k1 + 2 k2 u + 3 k3 u^2 + 4 k4 u^3 > 0 on [0, 1]) is imposed on a grid of s.
3. Print EXP2POLY_POLYNOMIALS and the report: worst whole-lobe absolute and
   epicentre relative error of the closed form for every real n in [1, 1e5]
   (3000 log-spaced n, every integer n <= 256 and 200 n on each side of
   N_SPLIT; per n 20002 x points, 10001 uniform in x and 10001 uniform in t
   over [0, min(1/s, 40)], each maximum refined on 2001 points between its grid
   neighbours), and the monotonicity check over 200 000 log-spaced n.

Needs scipy (`pip install -e ".[dev]"`). Usage: .venv/bin/python scripts/fit_exp2poly.py   (about 8 CPU
minutes; ``--measure-only`` prints the report of the constants in cubicbrdf.coefficients, about 1 minute;
``--keep-large`` refits only the n < 2.5 side, from the package's constants; ``--continuous`` holds that
side equal to the other at n = 2.5 (the package's constants: the same worst errors as independent fits,
which step by 0.31 % of the peak there; their larger constants, up to 1225, move a float32 evaluation
of the lobe by 6.1e-7, against 4.5e-8).
"""

from __future__ import annotations

import sys

import numpy as np
from scipy.optimize import linprog

LN2 = np.log(2.0)
ABS_BOUND = 1 / 255
REL_BOUND = 0.002
N_SPLIT = 2.5
DEGREE = 4  # constants per k_j: p0 + p1 s + p2 s^2 + p3 s^3
FLOOR = 0.05


def _gap(n):
    return -np.expm1(-LN2 / n)


def fit_grid(n):
    s = _gap(n)
    u = np.unique(np.concatenate([np.linspace(0, 1, 1201), s * np.linspace(0, min(1 / s, 40.0), 1201)]))
    return u[u <= 1], s


def _model(k, u, n):
    """f and df/dk on u = 1 - x (k: 3 or 4 values)."""
    m = (n - 1) / LN2
    powers = np.stack([u ** (j + 1) for j in range(len(k))], axis=1)
    y = -m * (powers @ k)
    f = (1 - u) * np.exp2(y)
    return f, (-LN2 * m) * f[:, None] * powers


def _weights(u, n):
    exact = (1 - u) ** n
    w = np.full(u.shape, 1 / ABS_BOUND)
    epi = exact >= 0.5
    w[epi] = np.maximum(w[epi], 1 / (REL_BOUND * exact[epi]))
    return exact, w


def envelope(k, n, u=None):
    if u is None:
        u, _ = fit_grid(n)
    exact, w = _weights(u, n)
    return np.abs(_model(k, u, n)[0] - exact) * w


def _lp_step(rows_e, rows_j, radius, extra=None, extra_j=None):
    """min z s.t. |e + J d| <= z (and extra + extra_J d <= z), |d_i| <= radius_i."""
    m, k = rows_j.shape
    ones = -np.ones((m, 1))
    a_ub = np.vstack([np.hstack([rows_j, ones]), np.hstack([-rows_j, ones])])
    b_ub = np.concatenate([-rows_e, rows_e])
    if extra is not None:
        a_ub = np.vstack([a_ub, np.hstack([extra_j, -np.ones((extra.size, 1))])])
        b_ub = np.concatenate([b_ub, -extra])
    res = linprog(np.r_[np.zeros(k), 1.0], A_ub=a_ub, b_ub=b_ub,
                  bounds=[(-r, r) for r in radius] + [(0, None)], method="highs")
    return res.x[:k] if res.status == 0 else np.zeros(k)


def fit_one(n, start, iterations=40):
    u, _ = fit_grid(n)
    exact, w = _weights(u, n)
    k = np.array(start, dtype=float)
    radius = 0.05 * np.maximum(np.abs(k), 1e-3)
    worst = np.max(envelope(k, n, u))
    for _ in range(iterations):
        f, jac = _model(k, u, n)
        e = (f - exact) * w
        keep = np.abs(e) >= 0.3 * worst
        trial = k + _lp_step(e[keep], (jac * w[:, None])[keep], radius)
        w_trial = np.max(envelope(trial, n, u))
        if w_trial < worst:
            k, worst, radius = trial, w_trial, radius * 1.5
        else:
            radius = radius * 0.3
        if radius.max() < 1e-13:
            break
    return k, worst


def closed_form(constants, s):
    """k_j = p_j0 + p_j1 s + ... (constants: one row of DEGREE per k_j)."""
    return np.array([np.polyval(row[::-1], s) for row in constants])


def _slope_rows(constants, s_c):
    """Monotonicity as soft rows: 1 - 50 Q(u) <= worst ~ 1 forces Q = k1 + 2 k2 u + ... >= 0.02 - (slack)."""
    u = np.linspace(0, 1, 41)
    nk = constants.shape[0]
    powers = s_c[:, None] ** np.arange(DEGREE)[None, :]
    k = closed_form(constants, s_c)  # (nk, S)
    rows, grads = [], []
    for ui in u:
        weights = np.array([(j + 1) * ui**j for j in range(nk)])
        q = weights @ k
        rows.append(1 - 50 * q)
        grads.append(np.concatenate([-50 * weights[j] * powers for j in range(nk)], axis=1))
    return np.concatenate(rows), np.concatenate(grads)


def fit_closed_form(ns, per_n, targets, anchor=None, start=None, iterations=50):
    """Minimax closed form. ``anchor`` (k_j at s(N_SPLIT)): each k_j is held to it there, so that the lobe
    is continuous in n across the split (k_j = anchor_j + (s - s0) q_j(s), q_j a quadratic); ``start``:
    constants to start from (least squares in the values of k_j over the fit's s)."""
    s = _gap(ns)
    nk = per_n.shape[1]
    if anchor is None:  # constants = v
        offset = np.zeros(nk * DEGREE)
        lift = np.eye(nk * DEGREE)
    else:  # constants = offset + lift @ v, v the coefficients of the q_j
        s0 = _gap(N_SPLIT)
        t = np.zeros((DEGREE, DEGREE - 1))
        for i in range(DEGREE - 1):
            t[i, i], t[i + 1, i] = -s0, 1.0  # (s - s0) s^i in monomials
        offset = np.concatenate([[a] + [0.0] * (DEGREE - 1) for a in anchor])
        lift = np.kron(np.eye(nk), t)
    basis = np.stack([s**j for j in range(DEGREE)], axis=1)
    target = per_n if start is None else closed_form(start, s).T
    free = np.concatenate([np.linalg.lstsq(basis, target[:, i], rcond=None)[0] for i in range(nk)])
    big = np.kron(np.eye(nk), basis)
    v = np.linalg.lstsq(big @ lift, big @ (free - offset), rcond=None)[0]

    def consts_of(v):
        return (offset + lift @ v).reshape(nk, DEGREE)

    data = []
    for n in ns:
        u, _ = fit_grid(n)
        exact, w = _weights(u, n)
        data.append((u, exact, w))
    scale = 1 / np.maximum(targets, FLOOR)
    s_c = np.linspace(s.min(), s.max(), 200)

    def evaluate(consts):
        out = []
        for n, sn, (u, exact, w), sc in zip(ns, s, data, scale):
            f, jac = _model(closed_form(consts, sn), u, n)
            e = (f - exact) * w * sc
            dp = sn ** np.arange(DEGREE)
            full = np.concatenate([jac[:, j:j + 1] * dp[None, :] for j in range(nk)], axis=1) * (w * sc)[:, None]
            out.append((e, full @ lift))
        return out

    def worst_of(consts):
        return max(max(float(np.max(np.abs(e))) for e, _ in evaluate(consts)),
                   float(np.max(_slope_rows(consts, s_c)[0])))

    worst = worst_of(consts_of(v))
    radius = 0.05 * np.maximum(np.abs(v), 1e-4)
    for _ in range(iterations):
        pieces = evaluate(consts_of(v))
        rows_e = np.concatenate([e[np.abs(e) >= 0.5 * worst] for e, _ in pieces])
        rows_j = np.concatenate([j[np.abs(e) >= 0.5 * worst] for e, j in pieces])
        h, grad = _slope_rows(consts_of(v), s_c)
        trial = v + _lp_step(rows_e, rows_j, radius, h, grad @ lift)
        w_trial = worst_of(consts_of(trial))
        if w_trial < worst:
            v, worst, radius = trial, w_trial, radius * 1.5
        else:
            radius = radius * 0.3
        if radius.max() < 1e-14:
            break
    return consts_of(v), worst


# ------------------------------------------------------------------------------------ the report
def lobe(large, small, x, n):
    """The closed form in float64, as cubicbrdf evaluates it (the side chosen by n)."""
    s = _gap(n)
    k = closed_form(large if n >= N_SPLIT else small, s)
    u = 1 - x
    poly = sum(kj * u ** (j + 1) for j, kj in enumerate(k))
    return x * np.exp2(-(n - 1) / LN2 * poly)


def _refine(large, small, n, x, i, kind):
    lo, hi = x[max(i - 1, 0)], x[min(i + 1, x.size - 1)]
    xs = np.linspace(lo, hi, 2001)
    exact = xs**n
    err = np.abs(lobe(large, small, xs, n) - exact)
    if kind == "rel":
        err = np.where(exact >= 0.5, err / np.where(exact > 0, exact, 1), 0)
    j = int(np.argmax(err))
    return float(err[j]), float(xs[j])


def measure(large, small, ns):
    worst_abs, worst_rel = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    monotone = True
    for n in ns:
        s = _gap(n)
        x = np.unique(np.concatenate([np.linspace(0, 1, 10001), 1 - s * np.linspace(0, min(1 / s, 40.0), 10001)]))
        x = x[(x >= 0) & (x <= 1)]
        f = lobe(large, small, x, n)
        exact = x**n
        err = np.abs(f - exact)
        # non-decreasing to within float64 rounding (a few ulp of f: x - 1 rounds below x = 1/2)
        monotone &= bool(np.all(np.diff(f) >= -4e-16 * f[1:])) and f.min() >= 0 and f.max() <= 1
        ea = _refine(large, small, n, x, int(np.argmax(err)), "abs")
        epi = exact >= 0.5
        rel = np.where(epi, err / np.where(exact > 0, exact, 1), 0)
        er = _refine(large, small, n, x, int(np.argmax(rel)), "rel")
        worst_abs = max(worst_abs, (ea[0], float(n), ea[1]))
        worst_rel = max(worst_rel, (er[0], float(n), er[1]))
    return worst_abs, worst_rel, monotone


def slope_check(constants, ns):
    """Smallest Q(u) = k1 + 2 k2 u + 3 k3 u^2 + 4 k4 u^3 over u in [0, 1] (exact: ends and critical points)."""
    k = closed_form(constants, _gap(ns))
    lowest = np.inf
    for col in k.T:
        q = np.polynomial.Polynomial([(j + 1) * kj for j, kj in enumerate(col)])
        pts = [0.0, 1.0] + [r.real for r in q.deriv().roots() if abs(r.imag) < 1e-12 and 0 < r.real < 1]
        lowest = min(lowest, min(q(p) for p in pts))
    return lowest


def _print(name, constants):
    print(f"    (  # {name}")
    for j, row in enumerate(constants):
        print(f"        ({', '.join(repr(float(v)) for v in row)}),  # k{j + 1}")
    print("    ),")


def main() -> None:
    if "--measure-only" in sys.argv[1:]:  # the report of the constants in cubicbrdf.coefficients
        from cubicbrdf.coefficients import EXP2POLY_POLYNOMIALS

        report({"large": np.array(EXP2POLY_POLYNOMIALS[0]), "small": np.array(EXP2POLY_POLYNOMIALS[1])})
        return
    sides, previous = {}, None
    if "--keep-large" in sys.argv[1:]:  # refit the n < 2.5 side only, against the package's constants
        from cubicbrdf.coefficients import EXP2POLY_POLYNOMIALS

        sides["large"] = np.array(EXP2POLY_POLYNOMIALS[0])
        previous = np.array(EXP2POLY_POLYNOMIALS[1])
    for name, ns, start in (("large", np.geomspace(N_SPLIT, 1e5, 36)[::-1], [1.0, 0.5, 1 / 3]),
                            ("small", np.geomspace(1.005, N_SPLIT, 24)[::-1], [1.0, 0.5, 1 / 3, 0.25])):
        if name in sides:
            continue
        k, rows, targets = np.array(start), [], []
        for n in ns:
            k, worst = fit_one(n, k)
            rows.append(k)
            targets.append(worst)
        rows, targets = np.array(rows), np.array(targets)
        i = int(np.argmax(targets))
        print(f"{name} side, per-n minimax: worst envelope {targets[i]:.4f} at n = {ns[i]:.3f} (1 = at a bound)")
        for n, row, t in zip(ns[::-1][::8], rows[::-1][::8], targets[::-1][::8]):
            print(f"   n = {n:10.3f}  k = {np.array2string(row, precision=6)}  envelope {t:.4f}")
        # "--continuous": the n < 2.5 side meets the other at the split (k1..k3 equal there, k4 = 0)
        anchor = ([*closed_form(sides["large"], _gap(N_SPLIT)), 0.0]
                  if name == "small" and "--continuous" in sys.argv[1:] else None)
        constants, ratio = fit_closed_form(ns, rows, targets, anchor, previous if name == "small" else None)
        print(f"   closed form: worst envelope / max(per-n optimum, {FLOOR}) = {ratio:.4f}")
        sides[name] = constants
    print("EXP2POLY_POLYNOMIALS = (")
    _print("n >= 2.5: k1, k2, k3", sides["large"])
    _print("n < 2.5: k1, k2, k3, k4", sides["small"])
    print(")")
    report(sides)


def report(sides) -> None:
    dense = np.unique(np.concatenate([np.geomspace(1, 1e5, 3000), np.arange(1, 257),
                                      np.linspace(N_SPLIT - 0.2, N_SPLIT + 0.2, 400)]))
    (ea, na, xa), (er, nr, xr), mono = measure(sides["large"], sides["small"], dense)
    print(f"closed form over {dense.size} n in [1, 1e5]: whole lobe max abs {ea:.6f} ({ea * 100:.4f} %) at n = {na:.4f}, "
          f"x = {xa:.6f}; epicentre max rel {er:.6f} ({er * 100:.4f} %) at n = {nr:.4f}, x = {xr:.6f}; "
          f"monotone and in [0, 1] on every grid: {mono}")
    lo_large = slope_check(sides["large"], np.geomspace(N_SPLIT, 1e5, 100_000))
    lo_small = slope_check(sides["small"], np.geomspace(1.000001, N_SPLIT, 100_000))
    print(f"monotonicity over 200 000 n: min of k1 + 2 k2 u + 3 k3 u^2 (+ 4 k4 u^3) on [0, 1] is "
          f"{lo_large:.4f} (n >= {N_SPLIT}), {lo_small:.4f} (n < {N_SPLIT}); > 0 means f' > 0 for every x")


if __name__ == "__main__":
    main()
