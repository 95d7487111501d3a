r"""Compiled :math:`x^n` (see :mod:`cubicbrdf.lobes.exact`).

A library ``pow`` call per value: a runtime exponent cannot be turned into
multiplies, which is what makes it the yardstick for the other lobes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._common import launch, launch_elements
from ._from_n import cast
from ._loops import element_loops, uniform_loops


@njit(inline="always")
def _pow(x, n):
    return x**n


@njit(inline="always")
def _from_n(n, like):
    """n in x's dtype (saturating, as on the host)."""
    return (cast(n, like),)


kernel = uniform_loops(_pow)
element_kernel = element_loops(_pow, _from_n)


def _value(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    # pow costs ~6 ns a value: threads pay off from ~2^15 values.
    if n.ndim:  # n cast per element in the loop (saturating, as on the host)
        return launch_elements(x, n, element_kernel, parallel_min=1 << 15)
    return launch(x, n, kernel, (n,), parallel_min=1 << 15)
