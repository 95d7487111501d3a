r"""Compiled cubic of the paper, both forms (see :mod:`cubicbrdf.lobes.cubic`).

- stable: :math:`x (1 + t (H_1 + t H_2))`, :math:`t = (1 - x)\,s^{-1}`
- monomial: :math:`x (c + x (b + a x))`

A subtraction and three multiply-add pairs per value, no library call.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .._checks import to_dtype_as_written
from ..coefficients import cubic_coefficients, cubic_stable_coefficients
from ._common import launch, launch_elements
from ._from_n import cubic as cubic_from_n
from ._loops import element_loops, uniform_loops


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""

@njit(inline="always")
def stable_piece(x, inv_s, h1, h2):
    """The stable cubic at a clamped x (also inlined by the combined kernel)."""
    one = type(x)(1)
    t = (one - x) * inv_s
    f = x * (one + t * (h1 + t * h2))
    return x if x == type(x)(0) else f  # exactly 0 at x = 0, also where t*t overflows


@njit(inline="always")
def monomial_piece(x, a, b, c):
    """The paper's Horner form at a clamped x."""
    return x * (c + x * (b + x * a))


@njit(inline="always")
def stable_from_n(n, like):
    """The stable coefficients of one element's n (float32: in-shader forms; float64: closed forms)."""
    return cubic_from_n(type(like)(n))


stable_kernel = uniform_loops(stable_piece)
monomial_kernel = uniform_loops(monomial_piece)
stable_element_kernel = element_loops(stable_piece, stable_from_n)


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    if form == "monomial":
        a, b, c, _ = cubic_coefficients(n)
        return launch(x, n, monomial_kernel, (a, b, c), casts=[to_dtype_as_written] * 3)
    if n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, stable_element_kernel)
    return launch(x, n, stable_kernel, cubic_stable_coefficients(n))
