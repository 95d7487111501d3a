r"""Compiled Unreal ``PhongApprox`` lobe :math:`e^{(n + 0.775)(x - 1)}` (see :mod:`cubicbrdf.lobes.karis2014`)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..lobes.karis2014 import PHONG_APPROX_OFFSET
from ._common import JIT, at, clamp, launch, launch_elements
from ._from_n import cast


@njit(inline="always")
def _phong_approx(x, minus_rate):
    return np.exp(minus_rate * (type(x)(1) - x))


@njit(**JIT)
def kernel(x, out, serial, minus_rate):
    if serial:
        for i in range(x.size):
            out[i] = _phong_approx(clamp(x[i]), at(minus_rate, i))
    else:
        for i in prange(x.size):
            out[i] = _phong_approx(clamp(x[i]), at(minus_rate, i))


@njit(**JIT)
def element_kernel(x, n, out, serial):
    if serial:
        for i in range(x.size):
            xi = clamp(x[i])
            out[i] = _phong_approx(xi, cast(-(n[i] + PHONG_APPROX_OFFSET), xi))
    else:
        for i in prange(x.size):
            xi = clamp(x[i])
            out[i] = _phong_approx(xi, cast(-(n[i] + PHONG_APPROX_OFFSET), xi))


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # -(n + 0.775) per element, cast as on the host
        return launch_elements(x, n, element_kernel, parallel_min=1 << 18)
    # -(n + 0.775) rounds once in float64, as on the host, so the product rounds like numpy's
    return launch(x, n, kernel, (-(n + PHONG_APPROX_OFFSET),), parallel_min=1 << 18)
