r"""Compiled ``poly8`` lobe (see :mod:`cubicbrdf.lobes.poly8`).

.. math:: f(x) = x \max(0, P(t))^8, \quad P(t) = 1 + t (a + t (b + t c)), \quad t = (1 - x) s^{-1}

Three FMAs, a max, three squarings and one multiply per value; no division,
no select: the loop vectorises.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..coefficients import poly8_coefficients
from ._common import launch, launch_elements
from ._from_n import poly8 as poly8_from_n
from ._loops import element_loops, uniform_loops


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""

@njit(inline="always")
def _poly8(x, inv_s, a, b, c):
    zero = type(x)(0)
    t = (type(x)(1) - x) * inv_s
    p = type(x)(1) + t * (a + t * (b + t * c))
    p = zero if p <= zero else p  # max(0, P); x NaN -> t NaN -> P NaN stays NaN
    p = p * p
    p = p * p
    return x * (p * p)


@njit(inline="always")
def _from_n(n, like):
    return poly8_from_n(type(like)(n))


kernel = uniform_loops(_poly8)
element_kernel = element_loops(_poly8, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, element_kernel)
    return launch(x, n, kernel, poly8_coefficients(n))
