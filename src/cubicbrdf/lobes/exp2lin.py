r"""``exp2lin``: x times a spherical Gaussian, one MAD and one exp2 a light; accurate for n >= 42.8.

.. math::

    f(x) = x\,2^{c (x - 1)}, \qquad c = \frac{n - 1}{\ln 2}\, k_1(s), \quad s = 1 - 0.5^{1/n}

The one-coefficient member of the family :math:`x\,2^{-t P(t)}`
(:mod:`.exp2poly`): :math:`x^n = x \cdot x^{n-1}` with
:math:`(n - 1)\log_2 x \approx -(n - 1) u / \ln 2`, u = 1 - x, and
:math:`k_1 = 1 + s (a_0 + s (a_1 + s a_2))` widening the Gaussian where the
next term of the series, :math:`(n - 1) u^2 / 2`, shows
(:func:`cubicbrdf.coefficients.exp2lin_coefficients`, ``scripts/fit_exp2lin.py``).

Why it exists: on GPUs pow is two transcendental instructions and a multiply,
three issue slots a light; an accurate lobe must fit in two to be cheaper
where the shader is bound by instruction issue (AMD RDNA, by ACO's estimate).
This is the only such form found accurate: the shader computes ``x * c - c``
(one MAD), exp2, and its multiply by x joins the light loop's accumulation.
It meets both accuracy goals (whole-lobe absolute error <= 1/255, epicentre
relative error <= 0.2 %) from n = :data:`~cubicbrdf.coefficients.EXP2LIN_ACCURATE_FROM`
= 42.8 up; below, one coefficient cannot follow x^n (3.8 % at n = 2, 0.82 %
at n = 20), so it is for glossy materials, and
``cubicbrdf.recommended_method("gpu", n)`` names it only where it is accurate.

Properties: exactly x at n = 1 (c = 0), 1 at x = 1 and 0 at x = 0;
increasing in x (:math:`f' = 2^{c(x-1)} (1 + c x \ln 2) > 0`).
Float32: the exponent is :math:`c (x - 1)` with x - 1 exact for x >= 1/2,
one rounding, which is also the value of the shader's fused ``x * c - c``. A
compiler that does not fuse it (GLSL and WGSL do not promise fusion;
SwiftShader does not fuse) rounds ``x * c`` first and loses about
:math:`n \cdot 6 \times 10^{-8}` of relative accuracy near x = 1
(0.06 % at n = 1e4; measured on llvmpipe, the goals hold up to n = 4.5e4).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import to_dtype
from ..coefficients import Exp2lin, exp2lin_coefficients
from ._pieces import exp2lin as exp2lin_from_n
from .model import Kernel, LobeModel, public_function, shader_spec

__all__ = ["exp2lin_lobe", "exp2lin_lobe_derivative"]


def _rate(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return to_dtype(exp2lin_coefficients(n).c, x.dtype)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    c = _rate(x, n)
    with np.errstate(over="ignore", invalid="ignore"):  # saturated c: the exponent -> -inf, f -> 0
        return x * np.exp2((x - 1) * c)  # x - 1 exact for x >= 1/2: the value of the shader's fused x c - c


def _derivative(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    c = _rate(x, n)
    with np.errstate(over="ignore", invalid="ignore"):
        e = np.exp2((x - 1) * c)
        out = e * (1 + c * x * np.log(2).astype(x.dtype))
    return np.where(e == 0, 0, out).astype(x.dtype, copy=False)  # NaN stays NaN


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------
def _exp2lin(x, c):
    """x - 1 (exact for x >= 1/2), one multiply (the value of the shader's fused x c - c), exp2, times x."""
    return x * np.exp2((x - type(x)(1)) * c)


def _from_n(n, like):
    return (exp2lin_from_n(type(like)(n)),)


KERNEL = Kernel(_exp2lin, lambda n, **_: exp2lin_coefficients(n), from_n=_from_n, parallel_min=1 << 18,
                float32_from_n=True)


MODEL = LobeModel(
    "exp2lin", _value, _derivative, "x exp2(c (x - 1)), one MAD + exp2", "cubicbrdf, docs/beyond.md",
    shaders={"": shader_spec("cubicbrdf_exp2lin", "CubicbrdfExp2lin", lambda n, **_: exp2lin_coefficients(n),
                             Exp2lin, "cubicbrdf_exp2lin_from_n")},
    glsl="exp2lin", kernel=KERNEL,
    tags=frozenset({"demo", "epicentre", "error_plots", "float16", "tail", "whole_lobe"}),
    colours={"": "olivedrab"},
    order=78,
)


@public_function(MODEL)
def exp2lin_lobe(x: Any, n: Any) -> Any:
    r"""The ``exp2lin`` lobe :math:`x\,2^{c (x - 1)}`, one MAD and one exp2 a value.

    Meets the accuracy goals (1/255 whole lobe, 0.2 % epicentre) for
    n >= 42.8 only (module docstring).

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
    cubicbrdf, docs/beyond.md and scripts/fit_exp2lin.py; the first-order
    member of the family x exp2(-t P(t)) of ``exp2poly``.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 0.99, 0.999, 1.0])
    >>> np.round(exp2lin_lobe(x, 500), 4)
    array([0.    , 0.0067, 0.6063, 1.    ])
    >>> np.round(x**500, 4)
    array([0.    , 0.0066, 0.6064, 1.    ])
    """


@public_function(MODEL, derivative=True)
def exp2lin_lobe_derivative(x: Any, n: Any) -> Any:
    r"""Derivative :math:`f'(x) = 2^{c(x-1)} (1 + c x \ln 2)` of :func:`exp2lin_lobe`.

    Examples
    --------
    >>> round(float(exp2lin_lobe_derivative(1.0, 1)), 6)
    1.0
    """
