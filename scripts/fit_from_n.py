"""Fit the transcendental-free in-shader coefficients (``from_n``) in u = 1/n(docs/shaders.md).

Every stable coefficient of the paper's cubic and tail, and the gap s of
rational4 and poly8, is an entire function of u = 1/n on [0, 1] (n >= 1):

    n s   = 1/2 + (1 - u) K(u)          (s = u n s; tail alpha = 2 - 2 n s = 1 - 2 (1 - u) K(u))
    1 / s = n / ln 2 + P(u)             (P(u) -> 1/2 as n -> inf: the Bernoulli series of z / (1 - e^-z))
    H1    = (1 - u) G1(u),  H2 = (1 - u) G2(u)

so polynomials converge geometrically and a shader needs one reciprocal
instead of exp, and no further division. The factor (1 - u) makes n = 1
(u = 1, exactly representable) give s = 1/2, alpha = 1, H1 = H2 = 0 exactly,
so each lobe is exactly x there, as with the float64 coefficients.

Method: for each function, the minimax polynomial of the given degree on
3001 Chebyshev points of [0, 1] (a linear programme, scipy's HiGHS, solved
for the correction to the least-squares fit so that its tolerances are
relative to the error), against 40-digit mpmath values. The script prints
the constants for cubicbrdf.coefficients.FROM_N_POLYNOMIALS and each fit's
worst error over 20 001 points, with its constants rounded to float32 (as a
shader stores them) and evaluated in float64.

Needs scipy and mpmath (`pip install -e ".[dev,test]"`).
Usage: .venv/bin/python scripts/fit_from_n.py   (about 5 s)
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
from scipy.optimize import linprog

mp.mp.dps = 40
LN2 = mp.log(2)

# degree of each fitted polynomial (K, P, G1, G2): each fit's error stays below ~1e-8,
# under half an ulp of float32 for every coefficient it feeds (h1 ~ 0.65, ulp 6e-8)
DEGREES = {"gap": 4, "inv_s": 3, "h1": 6, "h2": 6}


def targets(u: float) -> dict[str, mp.mpf]:
    """n s, 1/s - n / ln 2, H1 and H2 at u = 1/n, 40 digits."""
    u = mp.mpf(u)
    if u == 0:
        return {"gap": LN2, "inv_s": mp.mpf(1) / 2, "h1": -(2 - LN2) / 2, "h2": (1 - LN2) / 2}
    n = 1 / u
    s = -mp.expm1(-LN2 * u)
    q = 1 - s
    ns = n * s
    return {"gap": ns, "inv_s": 1 / s - n / LN2,
            "h1": (-2 + ns + 5 * s - 4 * s * s) / (2 * q * q), "h2": (1 - ns - 2 * s + 2 * s * s) / (2 * q * q)}


def basis(u: np.ndarray, name: str, degree: int) -> tuple[np.ndarray, float]:
    """The columns u^j (times 1 - u where the form has that factor) and the form's constant term."""
    v = np.vander(u, degree + 1, increasing=True)
    if name == "inv_s":
        return v, 0.0
    return v * (1 - u)[:, None], (0.5 if name == "gap" else 0.0)


def minimax(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Coefficients c minimising max |a c - b| (least squares, then the LP for its correction)."""
    c0 = np.linalg.lstsq(a, b, rcond=None)[0]
    r = b - a @ c0
    scale = float(np.abs(r).max())
    m, d = a.shape
    ones = np.ones((m, 1))
    res = linprog(np.r_[np.zeros(d), 1.0], A_ub=np.block([[a, -ones], [-a, -ones]]),
                  b_ub=np.r_[r, -r] / scale, bounds=[(None, None)] * (d + 1), method="highs")
    if not res.success:
        raise RuntimeError(res.message)
    return c0 + res.x[:d] * scale


def main() -> None:
    fit_u = (1 - np.cos(np.pi * np.arange(3001) / 3000)) / 2
    check_u = np.linspace(0, 1, 20_001)
    ref_fit = [targets(u) for u in fit_u]
    ref_check = [targets(u) for u in check_u]
    print("FROM_N_POLYNOMIALS = {")
    for name, degree in DEGREES.items():
        a, const = basis(fit_u, name, degree)
        c = minimax(a, np.array([float(r[name]) for r in ref_fit]) - const)
        c32 = c.astype(np.float32).astype(np.float64)
        a2, _ = basis(check_u, name, degree)
        err = np.abs(a2 @ c32 + const - np.array([float(r[name]) for r in ref_check])).max()
        print(f"    {name!r}: ({', '.join(repr(float(v)) for v in c)}),  # max error {err:.2e} (float32 constants)")
    print("}")


if __name__ == "__main__":
    main()
