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
from numba import njit

from ..lobes.power_k import DEFAULT_K, POW_MAX_K, power_k_coefficients
import math

from ._common import launch, launch_elements
from ._from_n import cast
from ._loops import element_loops, uniform_loops


@njit(inline="always")
def _power_k(x, scale, k, half_pi):
    zero = type(x)(0)
    y = scale * (type(x)(2) * np.arcsin(np.sqrt((type(x)(1) - x) * type(x)(0.5))))
    c = np.cos(y)
    c = zero if c < zero else c  # NaN stays NaN, as with np.maximum
    return zero if y >= half_pi else c**k


@njit(inline="always")
def _power_k_log(x, scale, k, half_pi):
    """k > POW_MAX_K: exp(k log1p(-2 sin^2(y/2))), the numpy backend's operations in its order."""
    zero = type(x)(0)
    one = type(x)(1)
    half = type(x)(0.5)
    y = scale * (type(x)(2) * np.arcsin(np.sqrt((one - x) * half)))
    h = np.sin(y * half)
    u = type(x)(2) * h * h
    u = one if u > one else u  # NaN stays NaN, as with np.minimum
    return zero if y >= half_pi else np.exp(k * np.log1p(-u))


@njit(inline="always")
def _from_n(n, like, k64):
    """sqrt(n / k) in float64, then cast, as on the host."""
    return (cast(math.sqrt(n / k64), like),)


kernel = uniform_loops(_power_k)
log_kernel = uniform_loops(_power_k_log)
element_kernel = element_loops(_power_k, _from_n, uniforms=2)
log_element_kernel = element_loops(_power_k_log, _from_n, uniforms=2)


def _value(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    if n.ndim:  # sqrt(n / k) per element, in float64 then cast, as on the host
        chosen = element_kernel if k <= POW_MAX_K else log_element_kernel
        return launch_elements(x, n, chosen, uniforms=(k, np.pi / 2), parallel_min=1 << 14, exact_uniforms=(k,))
    chosen = kernel if k <= POW_MAX_K else log_kernel
    return launch(x, n, chosen, (power_k_coefficients(n, k).scale,), uniforms=(k, np.pi / 2), parallel_min=1 << 14)
