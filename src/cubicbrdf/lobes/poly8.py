r"""``poly8``: the whole lobe with no division and no transcendental function.

.. math::

    f(x) = x \max(0, P(t))^8, \qquad P(t) = 1 + a t + b t^2 + c t^3, \qquad
    t = \frac{1 - x}{s}, \quad s = 1 - 0.5^{1/n}

In the variable t the Blinn-Phong lobe :math:`(1 - s t)^n` tends to
:math:`2^{-t} = (2^{-t/8})^8`, and :math:`2^{-t/8}` is close to a cubic that
falls from 1 to 0: three squarings of it make the lobe, and its root ends the
support (t ~ 21.5 for large n, where :math:`x^n \approx 3 \cdot 10^{-7}`). The
coefficients a, b, c are closed-form functions of s
(:func:`cubicbrdf.coefficients.poly8_coefficients`, ``scripts/fit_poly8.py``).

Properties: exactly 1 at x = 1 and 0 at x = 0; x itself at n = 1; a < 0,
c < 0 and :math:`b^2 < 3ac` for every n > 1, so
:math:`P'(t) = a + 2bt + 3ct^2 < 0` for every t: P has exactly one real
root, f is non-decreasing in x, within [0, 1], exactly 0 below
:func:`poly8_support` and never rises again there. C1 at the support's end
(f ~ P^8). Measured for every real n in [1, 1e5] (scripts/fit_poly8.py):
whole-lobe absolute error <= 0.3996 % of the peak (n ~ 1.50; the goal 1/255
= 0.392 % is missed by 2 %: the per-n optimum of this family is 0.398 %
there), epicentre relative error <= 0.1996 %.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import as_exponent, to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import poly8 as poly8_from_n
from ..coefficients import Poly8, poly8_coefficients

__all__ = ["poly8_lobe", "poly8_lobe_derivative", "poly8_support"]


def _terms(x: np.ndarray, n: np.ndarray, coefficients: Poly8 | None = None):
    record = poly8_coefficients(n) if coefficients is None else coefficients
    inv_s, a, b, c = (to_dtype(v, x.dtype) for v in record)
    t = (1 - x) * inv_s
    with np.errstate(over="ignore"):  # P -> -inf far past the support: max(0, P) = 0 there
        p = np.maximum(1 + t * (a + t * (b + t * c)), 0)  # NaN stays NaN
    return inv_s, a, b, c, t, p


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    *_, p = _terms(x, n)
    p = p * p
    p = p * p
    return x * (p * p)


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    inv_s, a, b, c, t, p = _terms(x, n)
    with np.errstate(over="ignore", invalid="ignore"):
        dp_dt = a + t * (2 * b + t * (3 * c))
        p2 = p * p
        p7 = (p2 * p2) * p2 * p  # products, not **: numpy's scalar and array powers round differently
        # f = x P^8, dt/dx = -1/s: f' = P^8 - 8 x P^7 P' / s
        out = p7 * p - 8 * x * p7 * dp_dt * inv_s
    return np.where(p == 0, 0, out).astype(x.dtype, copy=False)  # NaN stays NaN


def poly8_support(n: Any) -> Any:
    r"""The cosine :math:`x_0` below which the ``poly8`` lobe is exactly 0, in float64.

    :math:`x_0 = \max(0, 1 - s r)`, r the one real root of P (P is strictly
    decreasing). Found by bisection on the lobe's own float64 ``max(0, P)``,
    down to adjacent doubles, so that ``poly8_lobe(x, n) == 0`` for every
    ``x <= x_0`` and ``> 0`` for ``x > x_0`` (P > 0 there; only where x P^8
    underflows, x < 1e-300, may it round to 0); 0.0 where P > 0 on all of
    (0, 1] (n below ~8.57, where r > 1/s).

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1.

    Returns
    -------
    numpy.float64 or numpy.ndarray

    Examples
    --------
    >>> float(poly8_support(1.0))
    0.0
    >>> x0 = float(poly8_support(25.0))
    >>> round(x0, 4), float(poly8_lobe(x0, 25.0)), bool(poly8_lobe(np.nextafter(x0, 1), 25.0) > 0)
    (0.4647, 0.0, True)
    """
    n = as_exponent(n)
    coefficients = poly8_coefficients(n)  # once: the bisection only moves x
    lo = np.zeros(n.shape)
    hi = np.ones(n.shape)
    for _ in range(1100):  # halving, then ulp steps near 0: at most ~1075 to meet in adjacent doubles
        mid = lo + (hi - lo) / 2
        done = (mid <= lo) | (mid >= hi)
        if np.all(done):
            break
        zero = _terms(mid, n, coefficients)[-1] == 0  # max(0, P) == 0, the lobe's own float64 P
        lo = np.where(zero & ~done, mid, lo)
        hi = np.where(~zero & ~done, mid, hi)
    return lo[()] if lo.ndim == 0 else lo


def _kinks(n: np.ndarray, **_: Any) -> np.ndarray:
    """Where the lobe ends: u = 1 - :func:`poly8_support` (NaN where it is > 0 on all of (0, 1])."""
    x0 = np.asarray(poly8_support(n), dtype=np.float64)
    return np.where(x0 > 0, 1 - x0, np.nan)[..., None]


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _poly8(x, inv_s, a, b, c):
    """Three FMAs, a max, three squarings and one multiply; no division, no select: the loop vectorises."""
    zero = type(x)(0)
    t = (type(x)(1) - x) * inv_s
    p = type(x)(1) + t * (a + t * (b + t * c))
    p = zero if p <= zero else p  # max(0, P); x NaN -> t NaN -> P NaN stays NaN
    p = p * p
    p = p * p
    return x * (p * p)


def _from_n(n, like):
    return poly8_from_n(type(like)(n))


KERNEL = Kernel(_poly8, lambda n, **_: poly8_coefficients(n), from_n=_from_n, float32_from_n=True)


MODEL = LobeModel(
    "poly8", _value, _derivative, "x max(0,P(t))^8, division-free", "cubicbrdf (scripts/fit_poly8.py)",
    shaders={"": shader_spec("cubicbrdf_poly8", "CubicbrdfPoly8", lambda n, **_: poly8_coefficients(n),
                             Poly8, "cubicbrdf_poly8_from_n", support="cubicbrdf_poly8_support")},
    glsl="poly8", kernel=KERNEL,
    tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "darkcyan"},
    order=75,
    kinks=_kinks,
)


@public_function(MODEL)
def poly8_lobe(x: Any, n: Any) -> Any:
    r"""The ``poly8`` lobe :math:`x \max(0, 1 + a t + b t^2 + c t^3)^8`, :math:`t = (1 - x)/s`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.

    Returns
    -------
    numpy.ndarray or numpy scalar
        In dtype ``numpy.result_type(x, 1.0)``.

    References
    ----------
    cubicbrdf, scripts/fit_poly8.py; like rational4 it
    replaces the two pieces of Romanyuk et al. (2023),
    doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 0.9, 0.99, 1.0])
    >>> np.round(poly8_lobe(x, 25), 4)
    array([0.    , 0.0718, 0.7777, 1.    ])
    >>> np.round(x**25, 4)
    array([0.    , 0.0718, 0.7778, 1.    ])
    """


@public_function(MODEL, derivative=True)
def poly8_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = P^8 - 8 x P^7 P'(t) / s` of :func:`poly8_lobe` (0 past the support).

    Examples
    --------
    >>> round(float(poly8_lobe_derivative(1.0, 25)), 3)
    25.017
    """
