r"""``rational4``: one rational function for the whole lobe, beyond the paper.

.. math::

    f(x) = \frac{x}{P(t)^4}, \qquad P(t) = 1 + a t + b t^2 + c t^3, \qquad
    t = \frac{1 - x}{s}, \quad s = 1 - 0.5^{1/n}

In the variable t (t = 1 where :math:`x^n = 1/2`) the Blinn-Phong lobe
:math:`(1 - s t)^n` tends to :math:`2^{-t}` as n grows, and
:math:`2^{-t} = (2^{t/4})^{-4}` is well approximated by the reciprocal fourth
power of a cubic. The coefficients a, b, c are closed-form functions of s
(:func:`cubicbrdf.coefficients.rational4_coefficients`), fitted once to
minimise both error targets (docs/beyond.md).

Properties: exactly 1 at x = 1 and 0 at x = 0; x itself at n = 1; within
[0, 1] and non-decreasing (P >= 1 increases with t); smooth everywhere (no
pieces, no select); one division. Measured for every real n in [1, 1000]:
whole-lobe absolute error <= 0.515 % of the peak, relative error in the
epicentre <= 0.28 %. Stable in float32: 1 - x is exact near 1 and P's
Horner steps do not cancel (P >= 1); for very large t, P^4 may overflow to
inf and f becomes 0, which is within 1e-30 of x^n there.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import rational4 as rational4_from_n
from ..coefficients import Rational4, rational4_coefficients

__all__ = ["rational4_lobe", "rational4_lobe_derivative"]


def _terms(x: np.ndarray, n: np.ndarray):
    inv_s, a, b, c = (to_dtype(v, x.dtype) for v in rational4_coefficients(n))
    t = (1 - x) * inv_s
    with np.errstate(over="ignore"):  # P -> inf where the lobe is < 1e-30: f = x / inf = 0 there
        p = 1 + t * (a + t * (b + t * c))
    return inv_s, a, b, c, t, p


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    *_, p = _terms(x, n)
    with np.errstate(over="ignore"):  # P^4 -> inf where the lobe is < 1e-30: f = 0 there
        p2 = p * p
        return x / (p2 * p2)


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    inv_s, a, b, c, t, p = _terms(x, n)
    with np.errstate(over="ignore", invalid="ignore"):
        dp_dt = a + t * (2 * b + t * (3 * c))
        p4 = (p * p) ** 2
        # f = x P^-4, dt/dx = -1/s: f' = P^-4 + 4 x P' / (s P^5)
        out = (1 + 4 * x * inv_s * dp_dt / p) / p4
    return np.where(np.isinf(p4), 0, out).astype(x.dtype, copy=False)  # NaN stays NaN


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _rational4(x, inv_s, a, b, c):
    """Three FMAs, two squarings and one division, no select: the loop vectorises like the tail's."""
    t = (type(x)(1) - x) * inv_s
    p = type(x)(1) + t * (a + t * (b + t * c))
    p = p * p
    return x / (p * p)


def _from_n(n, like):
    return rational4_from_n(type(like)(n))


KERNEL = Kernel(_rational4, lambda n, **_: rational4_coefficients(n), from_n=_from_n, float32_from_n=True)


MODEL = LobeModel(
    "rational4", _value, _derivative, "rational4 x/P(t)^4", "cubicbrdf, docs/beyond.md",
    shaders={"": shader_spec("cubicbrdf_rational4", "CubicbrdfRational4", lambda n, **_: rational4_coefficients(n),
                             Rational4, "cubicbrdf_rational4_from_n")},
    glsl="rational4", kernel=KERNEL,
    tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "tab:gray"},
    order=70,
)


@public_function(MODEL)
def rational4_lobe(x: Any, n: Any) -> Any:
    r"""The ``rational4`` lobe :math:`x / (1 + a t + b t^2 + c t^3)^4`, :math:`t = (1 - x)/s`.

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
    cubicbrdf, docs/beyond.md; it replaces the two pieces of Romanyuk et al.
    (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 0.9, 0.99, 1.0])
    >>> np.round(rational4_lobe(x, 25), 4)
    array([0.    , 0.0711, 0.7776, 1.    ])
    >>> np.round(x**25, 4)
    array([0.    , 0.0718, 0.7778, 1.    ])
    """


@public_function(MODEL, derivative=True)
def rational4_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = P^{-4} + 4 x P'(t) / (s P^5)` of :func:`rational4_lobe`.

    Examples
    --------
    >>> round(float(rational4_lobe_derivative(1.0, 25)), 3)
    25.085
    """
