r"""Exact Phong / Blinn-Phong lobe :math:`x^n`.

With :math:`x = N \cdot H` it is Blinn's (1977) lobe, with
:math:`x = R \cdot V` Phong's (1975); the function of the cosine is the same.

References
----------
B. T. Phong, "Illumination for computer generated pictures", CACM 18(6), 1975.
J. F. Blinn, "Models of light reflection for computer synthesized pictures",
SIGGRAPH 1977.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import to_dtype
from .model import ClosedFormSampler, Kernel, LobeModel, public_function, shader_spec
from ._pieces import cast

__all__ = ["exact_lobe", "exact_lobe_derivative"]


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return np.power(x, to_dtype(n, x.dtype))


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    nd = to_dtype(n, x.dtype)
    # n x^(n-1), written so that n = 1 gives exactly 1 also at x = 0.
    return nd * np.power(x, nd - 1)


class Exact(NamedTuple):
    """The shader struct of ``exact``: the exponent itself."""

    n: np.ndarray


def exact_coefficients(n: Any, **_: Any) -> Exact:
    """The host-side coefficients (float64)."""
    return Exact(np.asarray(n, dtype=np.float64))


# -- as a microfacet distribution (cubicbrdf.physical): everything in closed form -------------------------

def _moment(n: np.ndarray, **_: Any) -> np.ndarray:
    r""":math:`\int_0^1 x^n\,x\,dx = 1/(n + 2)`."""
    return 1.0 / (n + 2.0)


def _normalization(n: np.ndarray, **_: Any) -> np.ndarray:
    r""":math:`c_n = (n + 2)/(2\pi)`, rounded once (not :math:`1 / (2\pi \cdot 1/(n+2))`, rounded twice)."""
    return (n + 2.0) / (2.0 * np.pi)


def _inverse_cdf(xi: np.ndarray, n: np.ndarray, **_: Any) -> np.ndarray:
    r"""The mass of :math:`N\cdot H > \mu` is :math:`1 - \mu^{n+2}`: :math:`u = 1 - (1 - \xi)^{1/(n+2)}`, via expm1/log1p."""
    with np.errstate(divide="ignore"):
        return -np.expm1(np.log1p(-xi) / (n + 2))


def _half_vector_pdf(mu: np.ndarray, n: np.ndarray, **_: Any) -> np.ndarray:
    r""":math:`D(h)(N\cdot H) = (n + 2)/(2\pi)\,\mu^{n+1}` per solid angle."""
    with np.errstate(under="ignore"):
        return (n + 2) / (2 * np.pi) * mu ** (n + 1)


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _pow(x, n):
    """x^n at a clamped x: a library pow per value (a runtime exponent cannot become multiplies)."""
    return x**n


def _from_n(n, like):
    """n in x's dtype (saturating, as on the host)."""
    return (cast(n, like),)


# pow costs ~6 ns a value: threads pay off from ~2^15 values.
KERNEL = Kernel(_pow, lambda n, **_: (n,), from_n=_from_n, parallel_min=1 << 15)


MODEL = LobeModel(
    "exact", _value, _derivative, "exact x^n", "Phong 1975 / Blinn 1977",
    shaders={"": shader_spec("cubicbrdf_exact", "CubicbrdfExact", exact_coefficients, Exact, "cubicbrdf_exact_from_n")},
    glsl="exact", kernel=KERNEL, tags=frozenset({"demo", "float16", "reference"}),
    colours={"": "black"},
    order=0,
    closed_form_moment=_moment,
    closed_form_normalization=_normalization,
    closed_form_sampler=ClosedFormSampler(_inverse_cdf, _half_vector_pdf),
)


@public_function(MODEL)
def exact_lobe(x: Any, n: Any) -> Any:
    r"""Blinn-Phong / Phong lobe :math:`f(x) = x^n`.

    Parameters
    ----------
    x : array_like
        Cosine (N.H for Blinn-Phong, R.V for Phong), clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1; broadcasts against ``x``.

    Returns
    -------
    numpy.ndarray or numpy scalar
        In dtype ``numpy.result_type(x, 1.0)``.

    Examples
    --------
    >>> float(exact_lobe(0.5, 2))
    0.25
    """


@public_function(MODEL, derivative=True)
def exact_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = n x^{n-1}` of :func:`exact_lobe`.

    Examples
    --------
    >>> float(exact_lobe_derivative(0.5, 2))
    1.0
    """
