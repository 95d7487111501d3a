"""What the dispatcher knows of the compiled backend, without importing it.

The backends :func:`cubicbrdf.lobe` offers, the dtypes and the output size
for which ``backend="auto"`` picks the compiled kernels, whether numba is
installed, and :func:`compiled`, which builds a model's compiled value
function from what it declares (``LobeModel.kernel``: a
:class:`~cubicbrdf.lobes.model.Kernel`, or the name of a module written by
hand, :func:`load`). The kernels themselves (:mod:`cubicbrdf.kernels`) sit
above the models: they compile the models' pieces and take their
coefficients and constants, and the dispatcher reaches them only through
:func:`compiled`. :mod:`cubicbrdf.kernels` re-exports these names.

Examples
--------
>>> BACKENDS
('auto', 'numpy', 'numba')
>>> isinstance(available(), bool)
True
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .model import LobeModel

__all__ = ["AUTO_MIN_SIZE", "BACKENDS", "DTYPES", "KERNELS_PACKAGE", "available", "compiled", "load"]

KERNELS_PACKAGE = "cubicbrdf.kernels"
"""The package of the compiled kernels; a model's ``kernel`` names a module in it, or a dotted module."""

BACKENDS = ("auto", "numpy", "numba")
"""Values of the ``backend=`` argument of :func:`cubicbrdf.lobe`."""

DTYPES = (np.dtype(np.float32), np.dtype(np.float64))
"""Working dtypes the kernels are compiled for; others (float16, longdouble) use numpy."""

AUTO_MIN_SIZE = 1 << 16
"""Smallest output size (65536 values) for which ``backend="auto"`` uses the kernels.

Measured on a 2-core Xeon VM, float32, n = 25, numba's disk cache warm:

- Per call, once loaded, a kernel is never slower than the numpy backend
  for the rational lobes (both pay ~30 us of argument checks and
  coefficients; the kernel adds ~2 us): combined 32 vs 38 us at 1 value,
  35 vs 80 us at 16384, 43 vs 219 us at 65536, 0.8-1.4 vs 23 ms at 2^22.
  (One exception: exact x^n in float64, where numpy's SIMD pow is ~2x
  faster than the C library's pow on one thread.)
- Once per process, the first kernel costs ~0.35 s (importing numba 0.11 s,
  starting its thread pool and loading the kernel from the cache 0.25 s),
  every further one ~4 ms; a kernel not yet in the cache compiles in ~0.5 s.

So the per-call crossover is ~1 value, and the threshold is set by the
one-off cost instead: below 65536 values a call saves < 0.2 ms, so scripts
that evaluate a few values never load numba; above it a few thousand calls,
or a few frame-sized ones (2 Mpixel: ~15 ms saved each), repay the start.
"""

_numba_state: dict[str, Any] = {}
"""Per process: whether numba is usable (``"available"``) and whether its layer priority was set (``"layer"``)."""


def available() -> bool:
    """Whether numba can be imported (checked without importing it).

    Examples
    --------
    >>> available() in (True, False)
    True
    """
    if "available" not in _numba_state:
        _numba_state["available"] = importlib.util.find_spec("numba") is not None
    return bool(_numba_state["available"])


def load(name: str) -> ModuleType:
    """Import a hand-written kernel module: ``cubicbrdf.kernels.<name>``, or ``name`` itself when it is dotted or not ours.

    (A model that declares ``kernel=`` a module name; a model registered from
    outside names its own module, with ``_value``.) Imports numba
    on first use. Raises ImportError when numba is missing or broken;
    :func:`available` then turns false, so ``backend="auto"`` falls back to numpy.
    """
    ours = importlib.util.find_spec(f"{KERNELS_PACKAGE}.{name}") if "." not in name else None
    try:
        return importlib.import_module(f"{KERNELS_PACKAGE}.{name}" if ours is not None else name)
    except ImportError:
        _numba_state["available"] = False
        raise


def compiled(model: LobeModel) -> Callable[..., Any]:
    """The compiled ``value(x, n, **resolved_options)`` of ``model``, built from its ``kernel`` declaration.

    A :class:`~cubicbrdf.lobes.model.Kernel` (or a mapping or function giving
    one) is compiled by :mod:`cubicbrdf.kernels` on first use; a module name
    gives that module's ``_value`` (:func:`load`). Imports numba on first
    use; raises ImportError when numba is missing or broken, and
    :func:`available` then turns false.
    """
    if isinstance(model.kernel, str):
        return load(model.kernel)._value
    try:
        build = importlib.import_module(f"{KERNELS_PACKAGE}._build")
    except ImportError:
        _numba_state["available"] = False
        raise
    return build.compiled(model)
