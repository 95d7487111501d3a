r"""Spherical-Gaussian form of the Blinn-Phong lobe.

.. math:: f(x) = e^{-n (1 - x)}

the first-order expansion of :math:`x^n = e^{n \ln x}` about x = 1, popularised
for real-time shading by Lagarde (2012). It is the limit of the exact lobe for
large n, but is not exactly x at n = 1 and is not zero at x = 0 (it is
:math:`e^{-n}`).

References
----------
S. Lagarde, "Spherical Gaussian approximation for Blinn-Phong, Phong and
Fresnel", blog post, 2012.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cast

__all__ = ["sg_lobe", "sg_lobe_derivative"]


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return np.exp(-to_dtype(n, x.dtype) * (1 - x))


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return to_dtype(n, x.dtype) * _value(x, n)


class Sg(NamedTuple):
    """The shader struct of ``sg``: k = n / ln 2, for exp2(k (x - 1)) = exp(-n (1 - x))."""

    k: np.ndarray


def sg_coefficients(n: Any, **_: Any) -> Sg:
    """The host-side coefficients (float64)."""
    return Sg(np.asarray(n, dtype=np.float64) / np.log(2.0))


def _moment(n: np.ndarray, **_: Any) -> np.ndarray:
    r"""Its first moment as a microfacet distribution, in closed form for every n.

    .. math:: \int_0^1 e^{-n(1-x)}\,x\,dx = \frac{1 - e^{-n}}{n} - \frac{1 - (1 + n) e^{-n}}{n^2}
              = \frac{1 - e^{-n}}{n}\Big(1 - \frac1n\Big) + \frac{e^{-n}}{n},

    the last form with ``expm1``: two non-negative terms (no cancellation), and
    no :math:`n^2`, which overflows from n = 1.3e154.
    """
    a = -np.expm1(-n)  # 1 - e^-n
    return a / n * (1 - 1 / n) + np.exp(-n) / n


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _sg(x, minus_n):
    return np.exp(minus_n * (type(x)(1) - x))


def _from_n(n, like):
    """-n, cast as on the host."""
    return (cast(-n, like),)


# -n is exact, so (-n) * (1 - x) rounds like the numpy backend's -n * (1 - x); exp: ~3 ns a value.
KERNEL = Kernel(_sg, lambda n, **_: (-n,), from_n=_from_n, parallel_min=1 << 18)


MODEL = LobeModel(
    "sg", _value, _derivative, "spherical Gaussian", "Lagarde 2012",
    shaders={"": shader_spec("cubicbrdf_sg", "CubicbrdfSg", sg_coefficients, Sg, "cubicbrdf_sg_from_n")},
    glsl="sg", kernel=KERNEL, tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "tab:purple"},
    exact_at_one=False,
    order=30,
    closed_form_moment=_moment,
)


@public_function(MODEL)
def sg_lobe(x: Any, n: Any) -> Any:
    r"""Spherical-Gaussian lobe :math:`f(x) = \exp(-n (1 - x))`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.

    Examples
    --------
    >>> round(float(sg_lobe(0.9, 10)), 6)
    0.367879
    """


@public_function(MODEL, derivative=True)
def sg_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = n \exp(-n (1 - x))` of :func:`sg_lobe`.

    Examples
    --------
    >>> float(sg_lobe_derivative(1.0, 10))
    10.0
    """
