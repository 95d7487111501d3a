r"""The paper's combined lobe :math:`gg`: the cubic in the epicentre, the tail below.

.. math::

    gg(x) = \begin{cases} f(x) & x \ge q \quad (x^n \ge 1/2) \\
                           g(x) & x < q \end{cases}

Both pieces meet at :math:`q = 0.5^{1/n}` with value 1/2 and slope
:math:`n q^{n-1}`, so gg is C1 there. It is exactly 0 at x = 0, 1 at x = 1,
and x itself at n = 1 (in the stable form also bit for bit).

The stable form is evaluated as :math:`x \cdot \mathrm{select}(t \le 1,\;
1 + t (H_1 + t H_2),\; 1 / (\alpha + \beta u))` with :math:`u = 1 - x` and
:math:`t = u / s`; see :mod:`cubicbrdf.lobes.cubic` and
:mod:`cubicbrdf.lobes.tail` for the pieces.

References
----------
Romanyuk et al. (2023), the function "gg"; see :mod:`cubicbrdf.coefficients`.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import to_dtype, to_dtype_as_written
from ..coefficients import cubic_coefficients, cubic_stable_coefficients, split_point, tail_coefficients, tail_stable_coefficients
from . import cubic, tail
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cubic as cubic_from_n
from ._pieces import split as split_from_n
from ._pieces import tail as tail_from_n

__all__ = ["combined_lobe", "combined_lobe_derivative"]


def _epicentre(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return x >= to_dtype(split_point(n), x.dtype)


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    # Both pieces are evaluated and one selected (as in the kernels).
    out = np.where(_epicentre(x, n), cubic._value(x, n, form), tail._value(x, n, form))
    return out.astype(x.dtype, copy=False)


def _derivative(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    out = np.where(_epicentre(x, n), cubic._derivative(x, n, form), tail._derivative(x, n, form))
    return out.astype(x.dtype, copy=False)


class CombinedStable(NamedTuple):
    """The shader struct of the combined lobe: the stable cubic's and the stable tail's."""

    inv_s: np.ndarray
    h1: np.ndarray
    h2: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray


class CombinedMonomial(NamedTuple):
    """The shader struct of the paper's combined lobe as written: q, the cubic's a, b, c, the tail's A, B."""

    q: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    A: np.ndarray
    B: np.ndarray


def _stable_shader(n: Any, **_: Any) -> CombinedStable:
    return CombinedStable(*cubic_stable_coefficients(n), *tail_stable_coefficients(n))


def _monomial_shader(n: Any, **_: Any) -> CombinedMonomial:
    a, b, c, _d = cubic_coefficients(n)
    return CombinedMonomial(split_point(n), a, b, c, *tail_coefficients(n))


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

# Both pieces are computed and one is selected, as in the numpy backend: with no data-dependent branch
# LLVM vectorises the loop, at one speed whatever the distribution of x (a written ``if`` measured the
# same to 10 % slower: LLVM if-converts it into the same select where it can).
_cubic_stable = cubic.stable_piece
_cubic_monomial = cubic.monomial_piece
_tail_stable = tail.stable_piece
_tail_monomial = tail.monomial_piece


def _stable(x, q, inv_s, h1, h2, alpha, beta):
    f = _cubic_stable(x, inv_s, h1, h2)
    g = _tail_stable(x, alpha, beta)
    return f if x >= q else g


def _monomial(x, q, a, b, c, A, B):
    f = _cubic_monomial(x, a, b, c)
    g = _tail_monomial(x, A, B)
    return f if x >= q else g


def _stable_from_n(n, like):
    """(q, inv_s, h1, h2, alpha, beta) of one element's n."""
    ni = type(like)(n)
    inv_s, h1, h2 = cubic_from_n(ni)
    alpha, beta = tail_from_n(ni)
    return split_from_n(ni), inv_s, h1, h2, alpha, beta


def _monomial_coefficients(n, **_):
    a, b, c, _ = cubic_coefficients(n)
    return (split_point(n), a, b, c, *tail_coefficients(n))


KERNELS = {
    "stable": Kernel(_stable, lambda n, **_: (split_point(n), *cubic_stable_coefficients(n),
                                              *tail_stable_coefficients(n)),
                     from_n=_stable_from_n, float32_from_n=True),
    # q saturates (it is <= 1); the pieces' coefficients are cast as written, as in numpy
    "monomial": Kernel(_monomial, _monomial_coefficients, casts=(to_dtype, *(to_dtype_as_written,) * 5)),
}


MODEL = LobeModel(
    "combined", _value, _derivative, "combined gg (paper)", "Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43",
    shaders={
        "stable": shader_spec("cubicbrdf_combined", "CubicbrdfCombined", _stable_shader, CombinedStable,
                              "cubicbrdf_combined_from_n"),
        "monomial": shader_spec("cubicbrdf_combined_monomial", "CubicbrdfCombinedMonomial", _monomial_shader,
                                CombinedMonomial, "cubicbrdf_combined_monomial_from_n"),
    },
    glsl="combined", requires=("cubic", "tail"), options={"form": "stable"}, kernel=KERNELS,
    tags=frozenset({"demo", "error_plots", "float16", "float16_monomial", "paper", "whole_lobe"}),
    colours={"": "tab:blue", "monomial": "tab:cyan"},
    order=60,
)


@public_function(MODEL)
def combined_lobe(x: Any, n: Any, form: str = "stable") -> Any:
    r"""The paper's combined lobe: cubic where :math:`x \ge q`, rational tail below.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.
    form : {"stable", "monomial"}
        Evaluation form of both pieces.

    Returns
    -------
    numpy.ndarray or numpy scalar
        In dtype ``numpy.result_type(x, 1.0)``; within [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 0.9, 0.99, 1.0])
    >>> np.round(combined_lobe(x, 25), 4)
    array([0.    , 0.1657, 0.7821, 1.    ])
    >>> np.round(x**25, 4)
    array([0.    , 0.0718, 0.7778, 1.    ])
    """


@public_function(MODEL, derivative=True)
def combined_lobe_derivative(x: Any, n: Any, form: str = "stable") -> Any:
    r"""Derivative of :func:`combined_lobe` (continuous: the pieces' slopes agree at q).

    Examples
    --------
    >>> round(float(combined_lobe_derivative(1.0, 25)), 3)
    23.857
    """
