r"""The paper's cubic for the glare's epicentre (:math:`x^n \ge 1/2`).

.. math:: f(x) = a x^3 + b x^2 + c x + d \approx x^n

with :math:`f(0) = 0`, :math:`f(1) = 1`, :math:`f(q) = 1/2` and
:math:`f'(q) = n q^{n-1}` at the split point :math:`q = 0.5^{1/n}`
(coefficients in :mod:`cubicbrdf.coefficients`). Only meant for
:math:`x \ge q`: below it the cubic is no lobe at all (it overshoots, dips
below zero and grows like :math:`n^2`), which is why the paper adds a tail.

Two forms of the same polynomial:

- ``form="stable"`` (default): :math:`x (1 + t (H_1 + t H_2))` with
  :math:`t = (1 - x)/s`, :math:`s = 1 - q`. On [q, 1], 1 - x is exact in
  float32 and every term is O(1), so float32 stays within ~2e-7 of float64.
  Exactly 0 at x = 0 (also where t*t overflows: n >= 457 in float16,
  3.3e19 in float32), 1 at x = 1, and x itself at n = 1, for every n.
- ``form="monomial"``: the paper's Horner form :math:`x (c + x (b + a x))`;
  a, b, c are O(n^2) with alternating signs, so in float32 it cancels
  catastrophically for large n (errors ~1e-3 at n = 256, O(1) at n = 10^4).
  Its coefficients are cast as a shader would, so once one overflows the
  dtype (float16 from n ~ 322, float32 from n ~ 2.3e19, float64 from
  n ~ 1.7e154) the form gives inf or NaN -- on both backends identically,
  bit for bit, and without a RuntimeWarning.

References
----------
Romanyuk et al. (2023), eqs. (1)-(7); see :mod:`cubicbrdf.coefficients`.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import to_dtype, to_dtype_as_written
from ..coefficients import CubicStable, cubic_coefficients, cubic_stable_coefficients
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cubic as cubic_from_n

__all__ = ["cubic_lobe", "cubic_lobe_derivative"]


def _cast(values, dtype, form="stable"):
    cast = to_dtype if form == "stable" else to_dtype_as_written
    return [cast(v, dtype) for v in values]


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    if form == "monomial":
        a, b, c, _ = _cast(cubic_coefficients(n), x.dtype, form)
        with np.errstate(all="ignore"):  # overflowed coefficients give inf/NaN, as written
            return x * (c + x * (b + x * a))
    inv_s, h1, h2 = _cast(cubic_stable_coefficients(n), x.dtype)
    t = (1 - x) * inv_s
    # Far outside its zone (t >> 1) the cubic is no lobe and may overflow to
    # inf: the combined lobe never selects it there. At x = 0 (where t*t may
    # overflow, and 0 * inf is NaN) it is x itself, 0, exactly.
    with np.errstate(over="ignore", invalid="ignore"):
        return np.where(x == 0, x, x * (1 + t * (h1 + t * h2)))


def _derivative(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    if form == "monomial":
        a, b, c, _ = _cast(cubic_coefficients(n), x.dtype, form)
        with np.errstate(all="ignore"):
            return c + x * (2 * b + x * (3 * a))
    inv_s, h1, h2 = _cast(cubic_stable_coefficients(n), x.dtype)
    t = (1 - x) * inv_s
    # f = x h(t), h = 1 + t (H1 + t H2), dt/dx = -1/s.
    with np.errstate(over="ignore", invalid="ignore"):
        return (1 + t * (h1 + t * h2)) - x * inv_s * (h1 + 2 * t * h2)


class CubicMonomialShader(NamedTuple):
    """The shader struct of the monomial cubic: a, b, c (d = 0 is left out)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray


def _monomial_shader(n: Any, **_: Any) -> CubicMonomialShader:
    a, b, c, _d = cubic_coefficients(n)
    return CubicMonomialShader(a, b, c)


def _kinks(n: np.ndarray, **_: Any) -> np.ndarray:
    r"""The zeros in (0, 1) of the cubic, where :math:`\max(f, 0)` has a corner (NaN where there is none).

    :math:`f = x (1 + t (H_1 + t H_2))`, :math:`t = u/s`, is 0 where
    :math:`H_2 t^2 + H_1 t + 1 = 0`: the dip below zero for n near 2.6. The
    roots are :math:`q / H_2` and :math:`1 / q`,
    :math:`q = -(H_1 + \operatorname{sign}(H_1)\sqrt{H_1^2 - 4 H_2})/2`, which never
    subtracts nearly equal numbers: the textbook formula did where
    :math:`H_2` is rounding noise (n = 2, where the cubic is :math:`x^2`) and
    found a zero that is not there.
    """
    inv_s, h1, h2 = cubic_stable_coefficients(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -(h1 + np.copysign(np.sqrt(h1 * h1 - 4 * h2), h1)) / 2
        roots = np.stack([q / h2, 1 / q], axis=-1) / inv_s[..., None]
    return np.where((roots > 0) & (roots < 1), roots, np.nan)


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

def stable_piece(x, inv_s, h1, h2):
    """The stable cubic at a clamped x (also inlined by the combined kernel): a subtraction, three FMA pairs."""
    one = type(x)(1)
    t = (one - x) * inv_s
    f = x * (one + t * (h1 + t * h2))
    return x if x == type(x)(0) else f  # exactly 0 at x = 0, also where t*t overflows


def monomial_piece(x, a, b, c):
    """The paper's Horner form at a clamped x."""
    return x * (c + x * (b + x * a))


def stable_from_n(n, like):
    """The stable coefficients of one element's n (float32: in-shader forms; float64: closed forms)."""
    return cubic_from_n(type(like)(n))


KERNELS = {
    "stable": Kernel(stable_piece, lambda n, **_: cubic_stable_coefficients(n), from_n=stable_from_n,
                     float32_from_n=True),
    "monomial": Kernel(monomial_piece, lambda n, **_: cubic_coefficients(n)[:3], casts=(to_dtype_as_written,) * 3),
}


MODEL = LobeModel(
    "cubic", _value, _derivative, "cubic (paper)", "Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43",
    shaders={
        "stable": shader_spec("cubicbrdf_cubic", "CubicbrdfCubic", lambda n, **_: cubic_stable_coefficients(n),
                              CubicStable, "cubicbrdf_cubic_from_n"),
        "monomial": shader_spec("cubicbrdf_cubic_monomial", "CubicbrdfCubicMonomial", _monomial_shader,
                                CubicMonomialShader, "cubicbrdf_cubic_monomial_from_n"),
    },
    glsl="cubic", options={"form": "stable"}, kernel=KERNELS,
    tags=frozenset({"demo", "epicentre", "float16", "paper", "whole_lobe"}), colours={"": "tab:orange"},
    order=40,
    kinks=_kinks,
)


@public_function(MODEL)
def cubic_lobe(x: Any, n: Any, form: str = "stable") -> Any:
    r"""The paper's cubic :math:`f(x) = a x^3 + b x^2 + c x + d`, meant for :math:`x \ge q`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.
    form : {"stable", "monomial"}
        Evaluation form (same polynomial): see the module docstring.

    Returns
    -------
    numpy.ndarray or numpy scalar
        In dtype ``numpy.result_type(x, 1.0)``.

    Examples
    --------
    >>> from cubicbrdf.coefficients import split_point
    >>> q = split_point(25)
    >>> float(cubic_lobe(1.0, 25)), round(float(cubic_lobe(q, 25)), 12)
    (1.0, 0.5)
    """


@public_function(MODEL, derivative=True)
def cubic_lobe_derivative(x: Any, n: Any, form: str = "stable") -> Any:
    r"""Derivative :math:`f'(x) = 3 a x^2 + 2 b x + c` of :func:`cubic_lobe`.

    Examples
    --------
    >>> from cubicbrdf.coefficients import split_point
    >>> q = split_point(25)
    >>> bool(abs(cubic_lobe_derivative(q, 25) - 25 * q**24) < 1e-12)
    True
    """
