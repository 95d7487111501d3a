r"""Schlick's (1994) rational substitute for :math:`x^n`.

.. math:: f(x) = \frac{x}{n - n x + x} = \frac{x}{1 + (n - 1)(1 - x)}

The right-hand form is what is evaluated: its denominator is a sum of two
non-negative terms (no cancellation near x = 1 in float32), and it is exactly
1 at n = 1, so n = 1 gives exactly x.

References
----------
C. Schlick, "A fast alternative to Phong's specular model", Graphics Gems IV,
1994, pp. 385-387.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cast

__all__ = ["schlick_lobe", "schlick_lobe_derivative"]


def _denominator(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return 1 + to_dtype(n - 1, x.dtype) * (1 - x)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return x / _denominator(x, n)


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    d = _denominator(x, n)
    # (n / d) / d: d * d would overflow in float16 from n ~ 256 (and the slope become 0)
    with np.errstate(under="ignore"):
        return to_dtype(n, x.dtype) / d / d


class Schlick(NamedTuple):
    """The shader struct of ``schlick``: n - 1 (the denominator is n - (n - 1) x)."""

    nm1: np.ndarray


def schlick_coefficients(n: Any, **_: Any) -> Schlick:
    """The host-side coefficients (float64)."""
    return Schlick(np.asarray(n, dtype=np.float64) - 1.0)


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _schlick(x, nm1):
    one = type(x)(1)
    return x / (one + nm1 * (one - x))


def _from_n(n, like):
    """n - 1 in float64, then cast, as on the host."""
    return (cast(n - 1.0, like),)


KERNEL = Kernel(_schlick, lambda n, **_: (n - 1,), from_n=_from_n)


MODEL = LobeModel(
    "schlick", _value, _derivative, "Schlick 1994", "Schlick, Graphics Gems IV, 1994",
    shaders={"": shader_spec("cubicbrdf_schlick", "CubicbrdfSchlick", schlick_coefficients, Schlick, "cubicbrdf_schlick_from_n")},
    glsl="schlick", kernel=KERNEL, tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "tab:red"},
    order=10,
)


@public_function(MODEL)
def schlick_lobe(x: Any, n: Any) -> Any:
    r"""Schlick's lobe :math:`f(x) = x / (n - n x + x)`.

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

    Examples
    --------
    >>> float(schlick_lobe(0.5, 3))
    0.25
    """


@public_function(MODEL, derivative=True)
def schlick_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = n / (n - n x + x)^2` of :func:`schlick_lobe`.

    Examples
    --------
    >>> float(schlick_lobe_derivative(1.0, 7))
    7.0
    """
