r"""A model's compiled kernel, built from what its module declares (:class:`~cubicbrdf.lobes.model.Kernel`).

A model declares its lobe at one value as a plain function (the *piece*),
and the loop's inputs: the host coefficients, the per-element ``from_n``,
the uniforms, the casts, the size from which threads pay off. This module
compiles the piece (``numba.njit(inline="always")``, on first use only),
takes its loops from :mod:`cubicbrdf.kernels._loops` and runs them with
:func:`~cubicbrdf.kernels._common.launch` (one n: coefficients from the
host, cast once) or :func:`~cubicbrdf.kernels._common.launch_elements` (an
n per value, where the model has a ``from_n``).

Plain functions a piece calls (another model's piece: combined calls
cubic's and tail's) are compiled the same way, and the piece sees them
compiled; the helpers of :mod:`cubicbrdf.lobes._pieces` are left to their
numba overloads (:mod:`cubicbrdf.kernels._from_n`). Each function is compiled
once per process (:func:`functools.cache`), so a piece has one pair of loops
and one disk-cache entry per loop, under its own source file.

Examples
--------
>>> import numpy as np
>>> from cubicbrdf.lobes import LOBE_METHODS, resolve_model
>>> model, options = resolve_model("tail")
>>> value = compiled(model)
>>> value(np.array([-1.0, 0.5, 2.0]), np.asarray(1.0), **options).tolist()  # n = 1: x, clamped
[0.0, 0.5, 1.0]
"""

from __future__ import annotations

import functools
import types
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..lobes.model import Kernel, LobeModel
from ._common import PARALLEL_MIN_SIZE, launch, launch_elements
from ._loops import Loops, element_loops, uniform_loops
from . import _from_n  # noqa: F401,I001  (registers the compiled forms of lobes._pieces)

from numba import njit  # noqa: E402  (after _loops, which sets numba's threading-layer priority first)

__all__ = ["compiled", "jit_piece", "loops_of"]


def _overloaded(value: Any) -> bool:
    return getattr(value, "__cubicbrdf_overloaded__", False)


@functools.cache
def jit_piece(func: Callable[..., Any]) -> Any:
    """``func`` compiled to be inlined into a loop; the plain functions it calls are compiled likewise.

    A numba dispatcher is returned as it is. Otherwise the plain functions
    among ``func``'s globals (other pieces) are replaced, in a copy of its
    globals, by their compiled versions, because compiled code calls only
    compiled functions; the copy keeps ``func``'s code, name, file and line
    (so its loops keep their disk-cache entry).
    """
    if hasattr(func, "py_func"):
        return func
    swap = {name: jit_piece(value) for name in func.__code__.co_names
            if isinstance(value := func.__globals__.get(name), types.FunctionType) and not _overloaded(value)}
    if swap:
        copy = types.FunctionType(func.__code__, {**func.__globals__, **swap}, func.__name__, func.__defaults__,
                                  func.__closure__)
        copy.__qualname__, copy.__module__, copy.__doc__ = func.__qualname__, func.__module__, func.__doc__
        func = copy
    return njit(inline="always")(func)


def loops_of(spec: Kernel, per_element: bool = False, uniforms: int = 0) -> Loops:
    """The loops of ``spec``: over its piece with host coefficients, or with its ``from_n`` per element."""
    piece = jit_piece(spec.piece)
    if per_element:
        return element_loops(piece, jit_piece(spec.from_n), uniforms=uniforms)
    return uniform_loops(piece)


def _run(model: LobeModel, x: np.ndarray, n: np.ndarray, **options: Any) -> np.ndarray:
    spec = model.compiled_kernel(options)
    uniforms = tuple(spec.uniforms(**options)) if spec.uniforms is not None else ()
    parallel_min = PARALLEL_MIN_SIZE if spec.parallel_min is None else spec.parallel_min
    if n.ndim and spec.from_n is not None:  # an exponent per element: coefficients in the loop
        constants = tuple(spec.from_n_constants(**options)) if spec.from_n_constants is not None else ()
        return launch_elements(x, n, loops_of(spec, True, len(uniforms)), uniforms=uniforms,
                               parallel_min=parallel_min, exact_uniforms=constants)
    if spec.coefficients is None:
        coefficients = tuple(model.shaders[options.get("form", "")].coefficients(n, **options))
    else:
        coefficients = tuple(spec.coefficients(n, **options))
    return launch(x, n, loops_of(spec), coefficients, uniforms=uniforms, parallel_min=parallel_min,
                  casts=spec.casts)


def compiled(model: LobeModel) -> Callable[..., np.ndarray]:
    """The compiled ``value(x, n, **resolved_options)`` of ``model`` (x validated, not clamped; n float64).

    Its loops are compiled (or loaded from numba's disk cache) on first use.
    """
    if not isinstance(model.kernel, (Kernel, Mapping)) and not callable(model.kernel):
        raise TypeError(f"model {model.name!r} declares no Kernel (kernel={model.kernel!r})")
    return functools.partial(_run, model)
