r"""Compiled Unreal ``PhongApprox`` lobe :math:`e^{(n + 0.775)(x - 1)}` (see :mod:`cubicbrdf.lobes.karis2014`)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ..lobes.karis2014 import PHONG_APPROX_OFFSET
from ._common import launch, launch_elements
from ._from_n import cast
from ._loops import element_loops, uniform_loops


@njit(inline="always")
def _phong_approx(x, minus_rate):
    return np.exp(minus_rate * (type(x)(1) - x))


@njit(inline="always")
def _from_n(n, like):
    """-(n + 0.775), cast as on the host."""
    return (cast(-(n + PHONG_APPROX_OFFSET), like),)


kernel = uniform_loops(_phong_approx)
element_kernel = element_loops(_phong_approx, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # -(n + 0.775) per element, cast as on the host
        return launch_elements(x, n, element_kernel, parallel_min=1 << 18)
    # -(n + 0.775) rounds once in float64, as on the host, so the product rounds like numpy's
    return launch(x, n, kernel, (-(n + PHONG_APPROX_OFFSET),), parallel_min=1 << 18)
