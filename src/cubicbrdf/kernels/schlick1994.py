r"""Compiled Schlick lobe :math:`x / (1 + (n - 1)(1 - x))` (see :mod:`cubicbrdf.lobes.schlick1994`)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ._common import JIT, at, clamp, launch


@njit(inline="always")
def _schlick(x, nm1):
    one = type(x)(1)
    return x / (one + nm1 * (one - x))


@njit(**JIT)
def kernel(x, out, serial, nm1):
    if serial:
        for i in range(x.size):
            out[i] = _schlick(clamp(x[i]), at(nm1, i))
    else:
        for i in prange(x.size):
            out[i] = _schlick(clamp(x[i]), at(nm1, i))


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    return launch(x, n, kernel, (n - 1,))
