r"""Compiled ``rational4`` lobe (see :mod:`cubicbrdf.lobes.rational4`).

.. math:: f(x) = x / P(t)^4, \quad P(t) = 1 + t (a + t (b + t c)), \quad t = (1 - x) s^{-1}

Three FMAs, two squarings and one division per value, no select: the
loop vectorises like the tail's.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..coefficients import rational4_coefficients
from ._common import launch, launch_elements
from ._from_n import rational4 as rational4_from_n
from ._loops import element_loops, uniform_loops


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""

@njit(inline="always")
def _rational4(x, inv_s, a, b, c):
    t = (type(x)(1) - x) * inv_s
    p = type(x)(1) + t * (a + t * (b + t * c))
    p = p * p
    return x / (p * p)


@njit(inline="always")
def _from_n(n, like):
    return rational4_from_n(type(like)(n))


kernel = uniform_loops(_rational4)
element_kernel = element_loops(_rational4, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, element_kernel)
    return launch(x, n, kernel, rational4_coefficients(n))
