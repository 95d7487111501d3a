r"""Compiled ``poly8`` lobe (see :mod:`cubicbrdf.lobes.poly8`).

.. math:: f(x) = x \max(0, P(t))^8, \quad P(t) = 1 + t (a + t (b + t c)), \quad t = (1 - x) s^{-1}

Three FMAs, a max, three squarings and one multiply per value; no division,
no select: the loop vectorises.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..coefficients import poly8_coefficients
from ._common import JIT, at, clamp, launch


@njit(inline="always")
def _poly8(x, inv_s, a, b, c):
    zero = type(x)(0)
    t = (type(x)(1) - x) * inv_s
    p = type(x)(1) + t * (a + t * (b + t * c))
    p = zero if p <= zero else p  # max(0, P); x NaN -> t NaN -> P NaN stays NaN
    p = p * p
    p = p * p
    return x * (p * p)


@njit(**JIT)
def kernel(x, out, serial, inv_s, a, b, c):
    if serial:
        for i in range(x.size):
            out[i] = _poly8(clamp(x[i]), at(inv_s, i), at(a, i), at(b, i), at(c, i))
    else:
        for i in prange(x.size):
            out[i] = _poly8(clamp(x[i]), at(inv_s, i), at(a, i), at(b, i), at(c, i))


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return launch(x, n, kernel, poly8_coefficients(n))
