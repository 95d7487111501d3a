r"""Compiled power-k lobe :math:`\cos^k(\sqrt{n/k}\,\arccos x)` (see :mod:`cubicbrdf.lobes.power_k`).

The angle is :math:`2 \arcsin\sqrt{(1 - x)/2}` as in the numpy backend; the
scale :math:`\sqrt{n/k}` is a host-side coefficient and k and :math:`\pi/2`
are uniforms, all cast to the input dtype. Its float32 results differ from
numpy's by up to ~5e-7 (numpy's SIMD arcsin/cos round differently from the
C library's, and the scale and the power amplify it): that is the model's own
float32 conditioning, which is also what separates either from float64.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..lobes.power_k import DEFAULT_K
from ._common import JIT, at, clamp, launch


@njit(inline="always")
def _power_k(x, scale, k, half_pi):
    zero = type(x)(0)
    y = scale * (type(x)(2) * np.arcsin(np.sqrt((type(x)(1) - x) * type(x)(0.5))))
    c = np.cos(y)
    c = zero if c < zero else c  # NaN stays NaN, as with np.maximum
    return zero if y >= half_pi else c**k


@njit(**JIT)
def kernel(x, out, serial, scale, k, half_pi):
    if serial:
        for i in range(x.size):
            out[i] = _power_k(clamp(x[i]), at(scale, i), k, half_pi)
    else:
        for i in prange(x.size):
            out[i] = _power_k(clamp(x[i]), at(scale, i), k, half_pi)


def _value(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    return launch(x, n, kernel, (np.sqrt(n / k),), uniforms=(k, np.pi / 2), parallel_min=1 << 14)
