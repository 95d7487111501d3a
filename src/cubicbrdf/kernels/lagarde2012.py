r"""Compiled spherical-Gaussian lobe :math:`e^{-n(1 - x)}` (see :mod:`cubicbrdf.lobes.lagarde2012`)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ._common import launch, launch_elements
from ._from_n import cast
from ._loops import element_loops, uniform_loops


@njit(inline="always")
def _sg(x, minus_n):
    return np.exp(minus_n * (type(x)(1) - x))


@njit(inline="always")
def _from_n(n, like):
    """-n, cast as on the host."""
    return (cast(-n, like),)


kernel = uniform_loops(_sg)
element_kernel = element_loops(_sg, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # -n per element, cast as on the host
        return launch_elements(x, n, element_kernel, parallel_min=1 << 18)
    # -n is exact, so (-n) * (1 - x) rounds like the numpy backend's -n * (1 - x).
    return launch(x, n, kernel, (-n,), parallel_min=1 << 18)  # exp: ~3 ns a value
