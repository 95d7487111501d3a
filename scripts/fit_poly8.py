"""Derive the coefficients of the ``poly8`` lobe: no division, no transcendental.

    f(x) = x max(0, P(t))^8,   P(t) = 1 + t (a + t (b + t c)),   t = (1 - x) / s,   s = 1 - 0.5^(1/n)

The error envelope of a coefficient set at exponent n is

    E(x) = max(|f - x^n| / (1/255),  [epicentre x^n >= 1/2] |f - x^n| / x^n / 0.002),

the two goals (1/255 whole lobe, 0.2 % epicentre) weighted by their bounds (E <= 1 everywhere: both met).

1. Per-n minimax: for 90 log-spaced n in [1.01, 1e5] (continuation from the
   large-n end), minimise max E over the fit grid by sequential linear
   programming (the error linearised in (a, b, c), an LP for the minimax
   step inside a trust region, accepted only if the true maximum falls).
   Fit grid in u = 1 - x: 2001 points uniform in x over [0, 1] together with
   2001 points uniform in t over [0, min(1/s, 32)] (the lobe lives at t < 25).
2. Closed form: each coefficient as (1/2 - s) (p0 + p1 s + ... + p5 s^5), so
   that n = 1 (s = 1/2) gives P == 1 and f == x exactly. Started from a least-
   squares fit to the per-n coefficients, then refined by the same LP over all
   90 exponents at once, minimising max_n  max E_closed(n) / max(E_opt(n), 0.05):
   at each n the closed form is held to its own per-n optimum (the 0.05 floor
   lets the large-n exponents, whose optimum is ~1e-3 of the bounds, use up to
   5 % of the bounds).
3. Print POLY8_POLYNOMIALS and the report: worst whole-lobe absolute and
   epicentre relative error of the closed form for every real n in [1, 1e5]
   (3000 log-spaced n plus every integer n <= 256; per n 20002 x points, 10001
   uniform in x and 10001 uniform in t over [0, min(1/s, 40)], each maximum then
   refined on 2001 points between its grid neighbours), the per-n optimum at the
   fit exponents for comparison, the monotonicity / no-re-rise check (exact, from
   the cubic's critical points, over 200 000 log-spaced n) and the large-n limit.

Needs scipy (`pip install -e ".[dev]"`). Usage: .venv/bin/python scripts/fit_poly8.py   (about 5 minutes)
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

LN2 = np.log(2.0)
ABS_BOUND = 1 / 255
REL_BOUND = 0.002
DEGREE = 6  # constants per coefficient: p0 .. p5
FLOOR = 0.05
GAMMA = 0.9  # margin of the monotonicity proof held in the fit: b^2 <= 0.9 * 3ac


def _gap(n):
    return -np.expm1(-LN2 / n)


def fit_grid(n):
    s = _gap(n)
    u = np.unique(np.concatenate([np.linspace(0, 1, 2001), s * np.linspace(0, min(1 / s, 32.0), 2001)]))
    return u[u <= 1], s


def _model(c, u, s):
    """f and df/d(a, b, c) on u = 1 - x."""
    t = u / s
    p = np.maximum(1 + t * (c[0] + t * (c[1] + t * c[2])), 0)
    f = (1 - u) * p**8
    g = 8 * (1 - u) * p**7
    return f, np.stack([g * t, g * t * t, g * t**3], axis=1)


def _weights(u, n):
    exact = (1 - u) ** n
    w = np.full(u.shape, 1 / ABS_BOUND)
    epi = exact >= 0.5
    w[epi] = np.maximum(w[epi], 1 / (REL_BOUND * exact[epi]))
    return exact, w


def envelope(c, n, u=None):
    if u is None:
        u, s = fit_grid(n)
    s = _gap(n)
    exact, w = _weights(u, n)
    return np.abs(_model(c, u, s)[0] - exact) * w


def _lp_step(rows_e, rows_j, radius, one_sided=None, one_sided_j=None):
    """min z s.t. |e + J d| <= z (and h + H d <= z), |d_i| <= radius_i."""
    m, k = rows_j.shape
    ones = -np.ones((m, 1))
    a_ub = np.vstack([np.hstack([rows_j, ones]), np.hstack([-rows_j, ones])])
    b_ub = np.concatenate([-rows_e, rows_e])
    if one_sided is not None:
        a_ub = np.vstack([a_ub, np.hstack([one_sided_j, -np.ones((one_sided.size, 1))])])
        b_ub = np.concatenate([b_ub, -one_sided])
    res = linprog(np.r_[np.zeros(k), 1.0], A_ub=a_ub, b_ub=b_ub,
                  bounds=[(-r, r) for r in radius] + [(0, None)], method="highs")
    return res.x[:k] if res.status == 0 else np.zeros(k)


def fit_one(n, start, iterations=60):
    u, s = fit_grid(n)
    exact, w = _weights(u, n)
    c = np.array(start, dtype=float)
    radius = 0.05 * np.maximum(np.abs(c), 1e-5)
    worst = np.max(envelope(c, n, u))
    for _ in range(iterations):
        f, jac = _model(c, u, s)
        e = (f - exact) * w
        keep = np.abs(e) >= 0.3 * worst
        d = _lp_step(e[keep], (jac * w[:, None])[keep], radius)
        trial = c + d
        w_trial = np.max(envelope(trial, n, u))
        if w_trial < worst:
            c, worst, radius = trial, w_trial, radius * 1.5
        else:
            radius = radius * 0.3
        if radius.max() < 1e-13:
            break
    return c, worst


def closed_form(constants, s):
    """a, b, c = (1/2 - s) * sum_j p_j s^j (constants: 3 rows of DEGREE)."""
    lead = 0.5 - s
    return [lead * np.polyval(row[::-1], s) for row in constants]


def fit_closed_form(ns, per_n, targets, iterations=60):
    s = _gap(ns)
    lead = 0.5 - s
    basis = np.stack([s**j for j in range(DEGREE)], axis=1)
    # start: least squares on coefficient / (1/2 - s) (weighted towards small n, where the error lives)
    constants = np.array([np.linalg.lstsq(basis, per_n[:, i] / lead, rcond=None)[0] for i in range(3)])
    data = []
    for n in ns:
        u, sn = fit_grid(n)
        exact, w = _weights(u, n)
        data.append((u, sn, exact, w))
    scale = 1 / np.maximum(targets, FLOOR)

    def evaluate(consts):
        out = []
        for _n, (u, sn, exact, w), sc in zip(ns, data, scale):
            coef = closed_form(consts, sn)
            f, jac = _model(coef, u, sn)
            e = (f - exact) * w * sc
            # d coef_i / d p_ij = lead s^j
            dp = (0.5 - sn) * sn ** np.arange(DEGREE)
            full = np.concatenate([jac[:, i:i + 1] * dp[None, :] for i in range(3)], axis=1) * (w * sc)[:, None]
            out.append((e, full))
        return out

    # the proof of monotonicity and of no re-rise, b^2 < 3ac at every n (docstring of rerise_check),
    # as soft rows of the same minimax: h = 1 + (b^2 - 3 GAMMA a c) / (1e-5 (1/2 - s)^2) <= worst ~ 1
    # forces b^2 <= GAMMA 3ac (+ a hair) wherever it binds, and is far below 1 elsewhere
    s_c = _gap(np.geomspace(1.0001, 1e5, 400))
    lead_c = 0.5 - s_c
    powers = s_c[:, None] ** np.arange(DEGREE)[None, :]
    scale_c = 1e-5 * lead_c**2

    def proof_rows(consts):
        a, b, c = closed_form(consts, s_c)
        h = 1 + (b * b - 3 * GAMMA * a * c) / scale_c
        grad = np.concatenate([(-3 * GAMMA * c * lead_c / scale_c)[:, None] * powers,
                               (2 * b * lead_c / scale_c)[:, None] * powers,
                               (-3 * GAMMA * a * lead_c / scale_c)[:, None] * powers], axis=1)
        return h, grad

    def worst_of(consts):
        return max(max(float(np.max(np.abs(e))) for e, _ in evaluate(consts)), float(np.max(proof_rows(consts)[0])))

    worst = worst_of(constants)
    radius = 0.05 * np.maximum(np.abs(constants.ravel()), 1e-4)
    for _ in range(iterations):
        pieces = evaluate(constants)
        rows_e = np.concatenate([e[np.abs(e) >= 0.5 * worst] for e, _ in pieces])
        rows_j = np.concatenate([j[np.abs(e) >= 0.5 * worst] for e, j in pieces])
        h, grad = proof_rows(constants)
        d = _lp_step(rows_e, rows_j, radius, h, grad)
        trial = constants + d.reshape(3, DEGREE)
        w_trial = worst_of(trial)
        if w_trial < worst:
            constants, worst, radius = trial, w_trial, radius * 1.5
        else:
            radius = radius * 0.3
        if radius.max() < 1e-14:
            break
    return constants, worst


# ------------------------------------------------------------------------------------ the report
def _poly8(constants, x, n):
    s = _gap(n)
    a, b, c = closed_form(constants, s)
    t = (1 - x) / s
    p = np.maximum(1 + t * (a + t * (b + t * c)), 0)
    return x * p**8


def _refine(constants, n, x, i, kind):
    lo, hi = x[max(i - 1, 0)], x[min(i + 1, x.size - 1)]
    xs = np.linspace(lo, hi, 2001)
    exact = xs**n
    err = np.abs(_poly8(constants, xs, n) - exact)
    if kind == "rel":
        err = np.where(exact >= 0.5, err / np.where(exact > 0, exact, 1), 0)
    j = int(np.argmax(err))
    return float(err[j]), float(xs[j])


def measure(constants, ns):
    worst_abs, worst_rel = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    monotone = True
    for n in ns:
        s = _gap(n)
        x = np.unique(np.concatenate([np.linspace(0, 1, 10001), 1 - s * np.linspace(0, min(1 / s, 40.0), 10001)]))
        x = x[(x >= 0) & (x <= 1)]
        f = _poly8(constants, x, n)
        exact = x**n
        err = np.abs(f - exact)
        monotone &= bool(np.all(np.diff(f) >= 0)) and f.min() >= 0 and f.max() <= 1
        ea = _refine(constants, n, x, int(np.argmax(err)), "abs")
        epi = exact >= 0.5
        rel = np.where(epi, err / np.where(exact > 0, exact, 1), 0)
        er = _refine(constants, n, x, int(np.argmax(rel)), "rel")
        worst_abs = max(worst_abs, (ea[0], float(n), ea[1]))
        worst_rel = max(worst_rel, (er[0], float(n), er[1]))
    return worst_abs, worst_rel, monotone


def rerise_check(constants, ns):
    """Exact, per n: P decreasing on [0, r1] and P <= 0 on [r1, 1/s] (r1 its first positive root).

    With c < 0, P'(t) = a + 2 b t + 3 c t^2 has a negative leading coefficient: where
    b^2 < 3 a c it has no real root and P' < 0 for every t (a < 0). Elsewhere its
    roots t1 < t2 are a local minimum and a local maximum of P; monotone on
    [0, r1] needs t1 >= r1 (or t1 < 0 ... both roots have the sign of b), and no re-rise
    needs P(t2) <= 0 when t2 lies in (r1, 1/s) and P(1/s) <= 0."""
    s = _gap(ns)
    a, b, c = closed_form(constants, s)
    assert np.all(c < 0) and np.all(a < 0), "signs"
    no_critical = b * b < 3 * a * c
    T = 1 / s
    bad_mono, bad_rise, inside = [], [], 0
    for i in np.flatnonzero(~no_critical):
        roots = np.roots([c[i], b[i], a[i], 1.0])
        real = np.sort(roots[np.abs(roots.imag) < 1e-9 * np.abs(roots).max()].real)
        r1 = real[real > 0][0]
        disc = np.sqrt(b[i] ** 2 - 3 * a[i] * c[i])
        t1, t2 = sorted([(-b[i] + disc) / (3 * c[i]), (-b[i] - disc) / (3 * c[i])])
        if r1 >= T[i]:
            continue
        inside += 1

        def P(t, i=i):
            return 1 + t * (a[i] + t * (b[i] + t * c[i]))

        if 0 < t1 < r1:
            bad_mono.append(ns[i])
        if P(T[i]) > 0 or (r1 < t2 < T[i] and P(t2) > 0):
            bad_rise.append(ns[i])
    return int(np.sum(no_critical)), inside, bad_mono, bad_rise


def main() -> None:
    ns = np.geomspace(1.01, 1e5, 90)[::-1]
    c = np.array([-0.0865, 0.00365, -0.0000835])  # near the large-n optimum; continuation from there
    rows, targets = [], []
    for n in ns:
        c, worst = fit_one(n, c)
        rows.append(c)
        targets.append(worst)
    rows, targets = np.array(rows), np.array(targets)
    k = int(np.argmax(targets))
    print(f"per-n minimax: worst envelope {targets[k]:.4f} at n = {ns[k]:.3f} "
          f"(abs/ (1/255), rel / 0.002; 1 = at a bound)")
    for n, row, t in zip(ns[::-1][::8], rows[::-1][::8], targets[::-1][::8]):
        print(f"   n = {n:10.3f}  a, b, c = {row[0]: .6e} {row[1]: .6e} {row[2]: .6e}  envelope {t:.4f}")
    constants, ratio = fit_closed_form(ns, rows, targets)
    print(f"closed form: worst envelope / max(per-n optimum, {FLOOR}) = {ratio:.4f}")
    print("POLY8_POLYNOMIALS = (")
    for name, row in zip("abc", constants):
        print(f"    ({', '.join(repr(float(v)) for v in row)}),  # {name}")
    print(")")
    closed = np.array([np.max(envelope(closed_form(constants, _gap(n)), n)) for n in ns])
    for n, e_opt, e_cf in zip(ns[::-1][::8], targets[::-1][::8], closed[::-1][::8]):
        print(f"   n = {n:10.3f}  envelope per-n {e_opt:.4f}  closed form {e_cf:.4f}")
    dense = np.unique(np.concatenate([np.geomspace(1, 1e5, 3000), np.arange(1, 257)]))
    (ea, na, xa), (er, nr, xr), mono = measure(constants, dense)
    print(f"closed form over {dense.size} n in [1, 1e5]: whole lobe max abs {ea:.6f} ({ea * 100:.4f} %) at n = {na:.4f}, "
          f"x = {xa:.6f}; epicentre max rel {er:.6f} ({er * 100:.4f} %) at n = {nr:.4f}, x = {xr:.6f}; "
          f"monotone and in [0, 1] on every grid: {mono}")
    check_n = np.geomspace(1.000001, 1e5, 200_000)
    none, inside, bad_mono, bad_rise = rerise_check(constants, check_n)
    print(f"no re-rise over {check_n.size} n: b^2 < 3ac (P' < 0 for all t) at {none}; support inside [0, 1] at "
          f"{inside} of the others; monotonicity failures {len(bad_mono)}, re-rise failures {len(bad_rise)}")


if __name__ == "__main__":
    main()
