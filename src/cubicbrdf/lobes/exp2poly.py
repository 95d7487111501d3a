r"""``exp2poly``: the whole lobe with one exp2 a light and five full-rate instructions.

.. math::

    f(x) = x\,2^{-t P(t)}, \qquad t = \frac{1 - x}{s}, \quad s = 1 - 0.5^{1/n}

:math:`x^n = x \cdot x^{n-1}` and :math:`(n - 1)\log_2 x` is smooth in t once
the factor x has taken out the singularity at x = 0, so a short polynomial in
the exponent follows it. Written in :math:`u = 1 - x = s t`, as evaluated,

.. math:: f(x) = x\,2^{y}, \qquad y = -\frac{n - 1}{\ln 2} \sum_j k_j u^j

(:math:`k_j = 1/j` is the Taylor series of :math:`x^{n-1}`), with the
:math:`k_j` closed-form cubics in s (:func:`cubicbrdf.coefficients.exp2poly_k`,
``scripts/fit_exp2poly.py``). The degree is chosen by n: three coefficients
for n >= 2.5, where :math:`y = u (c_0 + u (c_1 + u c_2))`, four below, where
:math:`y = (x - 1) R(x)` with R a cubic in x. The shader evaluates both as
:math:`(x - 1) R(x)` with the host's (or ``from_n``'s) set of constants, no
branch: three FMAs, a subtraction and a multiply, one exp2 and the product
with x.

Properties: exactly 1 at x = 1 and 0 at x = 0; x itself at n = 1 (y = 0);
within [0, 1] and increasing in x (:math:`f' = 2^y (1 + x \ln 2\, dy/dx)` and
:math:`dy/dx = \frac{n-1}{\ln 2}(k_1 + 2k_2 u + 3k_3 u^2 + 4k_4 u^3) > 0`,
checked exactly over 200 000 n). Measured for every real n in [1, 1e5]
(scripts/fit_exp2poly.py; docs/beyond.md): whole-lobe absolute error and
epicentre relative error both below the goals (1/255 and 0.2 %).
Float32: x - 1 is exact for x >= 1/2, so (x - 1) R rounds once, and R's
monomials sum to less than 4 |R(1)| (no cancellation to speak of).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import exp2poly as exp2poly_from_n
from ..coefficients import Exp2poly, exp2poly_coefficients

__all__ = ["exp2poly_lobe", "exp2poly_lobe_derivative"]


def _terms(x: np.ndarray, n: np.ndarray):
    c0, c1, c2, c3 = (to_dtype(v, x.dtype) for v in exp2poly_coefficients(n))
    with np.errstate(over="ignore", invalid="ignore"):  # saturated coefficients: y -> -inf, f -> 0
        r = c0 + x * (c1 + x * (c2 + x * c3))
        y = (x - 1) * r  # x - 1 is exact for x >= 1/2: one rounding, the value of the shader's FMA x r - r
    return c0, c1, c2, c3, r, y


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    y = _terms(x, n)[-1]
    return x * np.exp2(y)


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    c0, c1, c2, c3, r, y = _terms(x, n)
    with np.errstate(over="ignore", invalid="ignore"):
        dy = r + (x - 1) * (c1 + x * (2 * c2 + x * (3 * c3)))
        e = np.exp2(y)
        # f = x 2^y: f' = 2^y (1 + x ln 2 dy/dx)
        out = e * (1 + x * np.log(2).astype(x.dtype) * dy)
    return np.where(e == 0, 0, out).astype(x.dtype, copy=False)  # NaN stays NaN


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _exp2poly(x, c0, c1, c2, c3):
    """Three FMAs for R, (x - 1) R, one exp2 and one multiply; no branch."""
    r = c0 + x * (c1 + x * (c2 + x * c3))
    return x * np.exp2((x - type(x)(1)) * r)  # x - 1 exact for x >= 1/2: one rounding, as the FMA x r - r


def _from_n(n, like):
    return exp2poly_from_n(type(like)(n))


# exp2: ~3 ns a value
KERNEL = Kernel(_exp2poly, lambda n, **_: exp2poly_coefficients(n), from_n=_from_n, parallel_min=1 << 18,
                float32_from_n=True)


MODEL = LobeModel(
    "exp2poly", _value, _derivative, "x exp2(-t P(t)), one exp2", "cubicbrdf, docs/beyond.md",
    shaders={"": shader_spec("cubicbrdf_exp2poly", "CubicbrdfExp2poly", lambda n, **_: exp2poly_coefficients(n),
                             Exp2poly, "cubicbrdf_exp2poly_from_n")},
    glsl="exp2poly", kernel=KERNEL,
    tags=frozenset({"demo", "epicentre", "error_plots", "float16", "recommended", "tail", "whole_lobe"}),
    colours={"": "mediumvioletred"},
    order=77,
)


@public_function(MODEL)
def exp2poly_lobe(x: Any, n: Any) -> Any:
    r"""The ``exp2poly`` lobe :math:`x\,2^{-t P(t)}`, :math:`t = (1 - x)/s`, one exp2 a value.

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
    cubicbrdf, docs/beyond.md and scripts/fit_exp2poly.py; the family
    x exp2(-t P(t)) replaces the two pieces of Romanyuk et al. (2023),
    doi:10.31649/1681-7893-2023-46-2-37-43, with one transcendental call.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 0.9, 0.99, 1.0])
    >>> np.round(exp2poly_lobe(x, 25), 4)
    array([0.    , 0.0718, 0.7778, 1.    ])
    >>> np.round(x**25, 4)
    array([0.    , 0.0718, 0.7778, 1.    ])
    """


@public_function(MODEL, derivative=True)
def exp2poly_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = 2^y (1 + x \ln 2\, dy/dx)` of :func:`exp2poly_lobe`.

    Examples
    --------
    >>> round(float(exp2poly_lobe_derivative(1.0, 25)), 2)
    25.0
    """
