r"""Compiled combined lobe gg of the paper, both forms (see :mod:`cubicbrdf.lobes.combined`).

.. math:: gg(x) = \mathrm{select}(x \ge q,\; f(x),\; g(x))

Both pieces are computed and one is selected, as in the numpy backend. With
no data-dependent branch LLVM vectorises the loop, so it runs at the same
speed whatever the distribution of x (uniform, or clustered around q); a
written ``if`` measured the same to 10 % slower (LLVM if-converts it into
the same select where it can).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .._checks import to_dtype, to_dtype_as_written
from ..coefficients import (
    cubic_coefficients,
    cubic_stable_coefficients,
    split_point,
    tail_coefficients,
    tail_stable_coefficients,
)
from . import cubic, tail
from ._common import launch, launch_elements
from ._from_n import cubic as cubic_from_n
from ._from_n import split as split_from_n
from ._from_n import tail as tail_from_n
from ._loops import element_loops, uniform_loops

_cubic_stable = cubic.stable_piece
_cubic_monomial = cubic.monomial_piece
_tail_stable = tail.stable_piece
_tail_monomial = tail.monomial_piece


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""

@njit(inline="always")
def _stable(x, q, inv_s, h1, h2, alpha, beta):
    f = _cubic_stable(x, inv_s, h1, h2)
    g = _tail_stable(x, alpha, beta)
    return f if x >= q else g


@njit(inline="always")
def _monomial(x, q, a, b, c, A, B):
    f = _cubic_monomial(x, a, b, c)
    g = _tail_monomial(x, A, B)
    return f if x >= q else g


@njit(inline="always")
def _stable_from_n(n, like):
    """(q, inv_s, h1, h2, alpha, beta) of one element's n."""
    ni = type(like)(n)
    inv_s, h1, h2 = cubic_from_n(ni)
    alpha, beta = tail_from_n(ni)
    return split_from_n(ni), inv_s, h1, h2, alpha, beta


stable_kernel = uniform_loops(_stable)
monomial_kernel = uniform_loops(_monomial)
stable_element_kernel = element_loops(_stable, _stable_from_n)


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    if form == "stable" and n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, stable_element_kernel)
    q = split_point(n)
    if form == "monomial":
        a, b, c, _ = cubic_coefficients(n)
        # q saturates (it is <= 1); the pieces' coefficients are cast as written, as in numpy
        casts = [to_dtype] + [to_dtype_as_written] * 5
        return launch(x, n, monomial_kernel, (q, a, b, c, *tail_coefficients(n)), casts=casts)
    return launch(x, n, stable_kernel, (q, *cubic_stable_coefficients(n), *tail_stable_coefficients(n)))
