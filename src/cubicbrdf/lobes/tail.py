r"""The paper's rational tail for the attenuation zone (:math:`x^n < 1/2`).

.. math:: g(x) = \frac{x}{A - B x}, \qquad A = 2 n q, \quad B = 2n - 2

matched to :math:`x^n` in value (1/2) and slope at :math:`q = 0.5^{1/n}`.

- ``form="stable"`` (default): :math:`x / (\alpha + \beta (1 - x))` with
  :math:`\alpha = A - B = 2 - 2ns > 0`, :math:`\beta = B \ge 0`: a sum of two
  non-negative terms, so no cancellation; exactly x at n = 1.
- ``form="monomial"``: the paper's :math:`x / (A - B x)`, a difference of two
  numbers near 2n, which loses :math:`\log_{10} n` digits in float32 near
  x = 1. A and B are cast as written: once they overflow the dtype (float16
  from n ~ 32752, float32 from n ~ 1.7e38) it gives NaN, on both backends
  identically and without a RuntimeWarning.

Its derivative is :math:`g'(x) = A / (A - Bx)^2`.

References
----------
Romanyuk et al. (2023); see :mod:`cubicbrdf.coefficients`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import to_dtype, to_dtype_as_written
from ..coefficients import TailMonomial, TailStable, tail_coefficients, tail_stable_coefficients
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import tail as tail_from_n

__all__ = ["tail_lobe", "tail_lobe_derivative"]


def _denominator(x: np.ndarray, n: np.ndarray, form: str) -> np.ndarray:
    if form == "monomial":
        A, B = (to_dtype_as_written(v, x.dtype) for v in tail_coefficients(n))
        return A - B * x
    alpha, beta = (to_dtype(v, x.dtype) for v in tail_stable_coefficients(n))
    return alpha + beta * (1 - x)


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    # The monomial form's overflowed coefficients give inf - inf = NaN, as written (no warning).
    with np.errstate(all="ignore") if form == "monomial" else np.errstate():
        return x / _denominator(x, n, form)


def _derivative(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    A = to_dtype(tail_coefficients(n).A, x.dtype)
    with np.errstate(all="ignore") if form == "monomial" else np.errstate(over="ignore", under="ignore"):
        d = _denominator(x, n, form)
        return A / d / d  # not A / (d * d): d * d overflows in float16 for moderate n


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def stable_piece(x, alpha, beta):
    """The stable tail at a clamped x (also inlined by the combined kernel): one division, vectorised."""
    return x / (alpha + beta * (type(x)(1) - x))


def monomial_piece(x, A, B):
    """The paper's tail as written, at a clamped x."""
    return x / (A - B * x)


def stable_from_n(n, like):
    """The stable coefficients of one element's n (float32: in-shader forms; float64: closed forms)."""
    return tail_from_n(type(like)(n))


KERNELS = {
    "stable": Kernel(stable_piece, lambda n, **_: tail_stable_coefficients(n), from_n=stable_from_n,
                     float32_from_n=True),
    "monomial": Kernel(monomial_piece, lambda n, **_: tail_coefficients(n), casts=(to_dtype_as_written,) * 2),
}


MODEL = LobeModel(
    "tail", _value, _derivative, "rational tail (paper)", "Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43",
    shaders={
        "stable": shader_spec("cubicbrdf_tail", "CubicbrdfTail", lambda n, **_: tail_stable_coefficients(n),
                              TailStable, "cubicbrdf_tail_from_n"),
        "monomial": shader_spec("cubicbrdf_tail_monomial", "CubicbrdfTailMonomial", lambda n, **_: tail_coefficients(n),
                                TailMonomial, "cubicbrdf_tail_monomial_from_n"),
    },
    glsl="tail", options={"form": "stable"}, kernel=KERNELS,
    tags=frozenset({"demo", "float16", "paper", "tail"}), colours={"": "tab:green"},
    order=50,
)


@public_function(MODEL)
def tail_lobe(x: Any, n: Any, form: str = "stable") -> Any:
    r"""The paper's rational tail :math:`g(x) = x / (A - B x)`, meant for :math:`x < q`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.
    form : {"stable", "monomial"}
        Evaluation form (same function): see the module docstring.

    Examples
    --------
    >>> from cubicbrdf.coefficients import split_point
    >>> round(float(tail_lobe(split_point(25), 25)), 12)
    0.5
    >>> float(tail_lobe(0.3, 1))
    0.3
    """


@public_function(MODEL, derivative=True)
def tail_lobe_derivative(x: Any, n: Any, form: str = "stable") -> Any:
    r"""Derivative :math:`g'(x) = A / (A - B x)^2` of :func:`tail_lobe`.

    Examples
    --------
    >>> float(tail_lobe_derivative(0.0, 1))
    1.0
    """
