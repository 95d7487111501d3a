r"""Compiled :math:`x^n` (see :mod:`cubicbrdf.lobes.exact`).

A library ``pow`` call per value: a runtime exponent cannot be turned into
multiplies, which is what makes it the yardstick for the other lobes.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ._common import JIT, at, clamp, launch


@njit(**JIT)
def kernel(x, out, serial, n):
    if serial:
        for i in range(x.size):
            out[i] = clamp(x[i]) ** at(n, i)
    else:
        for i in prange(x.size):
            out[i] = clamp(x[i]) ** at(n, i)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    # pow costs ~6 ns a value: threads pay off from ~2^15 values.
    return launch(x, n, kernel, (n,), parallel_min=1 << 15)
