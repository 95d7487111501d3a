r"""Compiled Schlick lobe :math:`x / (1 + (n - 1)(1 - x))` (see :mod:`cubicbrdf.lobes.schlick1994`)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ._common import launch, launch_elements
from ._from_n import cast
from ._loops import element_loops, uniform_loops


@njit(inline="always")
def _schlick(x, nm1):
    one = type(x)(1)
    return x / (one + nm1 * (one - x))


@njit(inline="always")
def _from_n(n, like):
    """n - 1 in float64, then cast, as on the host."""
    return (cast(n - 1.0, like),)


kernel = uniform_loops(_schlick)
element_kernel = element_loops(_schlick, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    if n.ndim:  # n - 1 per element, in float64 then cast, as on the host
        return launch_elements(x, n, element_kernel)
    return launch(x, n, kernel, (n - 1,))
