r"""Compiled rational tail of the paper, both forms (see :mod:`cubicbrdf.lobes.tail`).

- stable: :math:`x / (\alpha + \beta (1 - x))`
- monomial: :math:`x / (A - B x)`

One division per value, vectorised (the kernels use numba's numpy error
model, so there is no zero check per element).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .._checks import to_dtype_as_written
from ..coefficients import tail_coefficients, tail_stable_coefficients
from ._common import launch, launch_elements
from ._from_n import tail as tail_from_n
from ._loops import element_loops, uniform_loops


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""

@njit(inline="always")
def stable_piece(x, alpha, beta):
    """The stable tail at a clamped x (also inlined by the combined kernel)."""
    return x / (alpha + beta * (type(x)(1) - x))


@njit(inline="always")
def monomial_piece(x, A, B):
    """The paper's tail as written, at a clamped x."""
    return x / (A - B * x)


@njit(inline="always")
def stable_from_n(n, like):
    """The stable coefficients of one element's n (float32: in-shader forms; float64: closed forms)."""
    return tail_from_n(type(like)(n))


stable_kernel = uniform_loops(stable_piece)
monomial_kernel = uniform_loops(monomial_piece)
stable_element_kernel = element_loops(stable_piece, stable_from_n)


def _value(x: np.ndarray, n: np.ndarray, form: str = "stable") -> np.ndarray:
    if form == "monomial":
        return launch(x, n, monomial_kernel, tail_coefficients(n), casts=[to_dtype_as_written] * 2)
    if n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, stable_element_kernel)
    return launch(x, n, stable_kernel, tail_stable_coefficients(n))
