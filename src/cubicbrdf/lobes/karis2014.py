r"""Unreal Engine's mobile approximation of the Phong lobe (``PhongApprox``).

.. math:: f(x) = e^{(n + 0.775)(x - 1)}

Lagarde's spherical Gaussian :math:`e^{n(x - 1)}` (:mod:`.lagarde2012`) with
the exponent raised by 0.775, which moves the Gaussian's width towards that of
:math:`x^n` at moderate n. Unreal Engine 4's mobile renderer evaluates it as
``exp2(c * RoL - c)`` with ``c = (n + 0.775) / ln 2`` (one MAD and one exp2),
from its roughness through :math:`n = 0.5 / a^2 - 0.5`; here it is a lobe of n,
like every other model. It is not x at n = 1 (it is :math:`e^{1.775 (x - 1)}`)
and not 0 at x = 0.

References
----------
B. Karis, "Physically based shading on mobile", Unreal Engine blog, 2014
(``PhongApprox`` in Unreal Engine 4's mobile base-pass shader).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .lagarde2012 import _derivative as _sg_derivative
from .lagarde2012 import _moment as _sg_moment
from .lagarde2012 import _value as _sg_value
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cast

__all__ = ["PHONG_APPROX_OFFSET", "phong_approx_lobe", "phong_approx_lobe_derivative"]

PHONG_APPROX_OFFSET = 0.775
"""The 0.775 added to n in Unreal's ``PhongApprox`` (Karis 2014)."""


def _rate(n: np.ndarray) -> np.ndarray:
    """n + 0.775 in float64: one rounding, as on the host; the spherical Gaussian's n."""
    return np.asarray(n, dtype=np.float64) + PHONG_APPROX_OFFSET


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return _sg_value(x, _rate(n))  # exp(-(n + 0.775)(1 - x)): the spherical Gaussian at n + 0.775


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return _sg_derivative(x, _rate(n))


class PhongApprox(NamedTuple):
    """The shader struct of ``phong_approx``: k = (n + 0.775) / ln 2, for exp2(k (x - 1))."""

    k: np.ndarray


def phong_approx_coefficients(n: Any, **_: Any) -> PhongApprox:
    """The host-side coefficient (float64)."""
    return PhongApprox((np.asarray(n, dtype=np.float64) + PHONG_APPROX_OFFSET) / np.log(2.0))


def _moment(n: np.ndarray, **_: Any) -> np.ndarray:
    r"""Its first moment as a microfacet distribution, in closed form for every n: the spherical
    Gaussian's (:mod:`cubicbrdf.lobes.lagarde2012`) at :math:`n + 0.775`,
    :math:`\int_0^1 e^{-(n + 0.775)(1-x)}\,x\,dx`."""
    return _sg_moment(_rate(n))


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def _phong_approx(x, minus_rate):
    return np.exp(minus_rate * (type(x)(1) - x))


def _from_n(n, like):
    """-(n + 0.775), cast as on the host."""
    return (cast(-(n + PHONG_APPROX_OFFSET), like),)


# -(n + 0.775) rounds once in float64, as on the host, so the product rounds like numpy's
KERNEL = Kernel(_phong_approx, lambda n, **_: (-(n + PHONG_APPROX_OFFSET),), from_n=_from_n, parallel_min=1 << 18)


MODEL = LobeModel(
    "phong_approx", _value, _derivative, "Unreal PhongApprox", "Karis 2014 (Unreal Engine 4 mobile)",
    shaders={"": shader_spec("cubicbrdf_phong_approx", "CubicbrdfPhongApprox", phong_approx_coefficients,
                             PhongApprox, "cubicbrdf_phong_approx_from_n")},
    glsl="phong_approx", kernel=KERNEL,
    tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "chocolate"},
    exact_at_one=False,
    closed_form_moment=_moment,
    order=31,
)


@public_function(MODEL)
def phong_approx_lobe(x: Any, n: Any) -> Any:
    r"""Unreal's mobile lobe :math:`f(x) = \exp((n + 0.775)(x - 1))` (Karis 2014).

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
    >>> round(float(phong_approx_lobe(0.9, 10)), 6)
    0.340446
    >>> round(float(phong_approx_lobe(1.0, 25)), 6)
    1.0
    """


@public_function(MODEL, derivative=True)
def phong_approx_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = (n + 0.775) \exp((n + 0.775)(x - 1))` of :func:`phong_approx_lobe`.

    Examples
    --------
    >>> round(float(phong_approx_lobe_derivative(1.0, 10)), 6)
    10.775
    """
