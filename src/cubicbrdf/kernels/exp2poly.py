r"""Compiled ``exp2poly`` lobe (see :mod:`cubicbrdf.lobes.exp2poly`).

.. math:: f(x) = x\,2^{(x - 1) R(x)}, \quad R(x) = c_0 + x (c_1 + x (c_2 + x c_3))

Three FMAs for R, (x - 1) R (exact x - 1 times R: the value of the shader's
one FMA x R - R), one exp2 and one multiply per value; no branch.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..coefficients import exp2poly_coefficients
from ._common import launch, launch_elements
from ._from_n import exp2poly as exp2poly_from_n
from ._loops import element_loops, uniform_loops


FLOAT32_FROM_N = True
"""An array n in float32 gets its coefficients per element from the in-shader forms (kernels/_from_n.py)."""


@njit(inline="always")
def _exp2poly(x, c0, c1, c2, c3):
    r = c0 + x * (c1 + x * (c2 + x * c3))
    return x * np.exp2((x - type(x)(1)) * r)  # x - 1 exact for x >= 1/2: one rounding, as the FMA x r - r


@njit(inline="always")
def _from_n(n, like):
    return exp2poly_from_n(type(like)(n))


kernel = uniform_loops(_exp2poly)
element_kernel = element_loops(_exp2poly, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # an exponent per element: coefficients in the loop
        return launch_elements(x, n, element_kernel, parallel_min=1 << 18)
    return launch(x, n, kernel, exp2poly_coefficients(n), parallel_min=1 << 18)  # exp2: ~3 ns a value
