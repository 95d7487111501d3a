"""What every compiled kernel shares: jit options, clamp, coefficient access and the launchers.

A kernel is a :class:`~cubicbrdf.kernels._loops.Loops` pair made by
:mod:`cubicbrdf.kernels._loops` from a model's scalar piece (declared in its
module, compiled by :mod:`cubicbrdf.kernels._build`):
``loop(x, out, *coefficients)`` over flat arrays, serial or threaded. Each
coefficient is either a scalar (the fast path: a scalar n) or an array as
long as ``x`` (an array n, broadcast on the host); :func:`at` reads either,
so one definition serves both and numba compiles each combination only when
it is first used. :func:`launch` runs the serial loop for small inputs,
where waking the thread pool would cost more than it saves.

An array n takes :func:`launch_elements` instead, with loops
``loop(x, n, out, *uniforms)`` that compute the coefficients of each element
(:func:`~cubicbrdf.kernels._loops.element_loops`, :mod:`cubicbrdf.kernels._from_n`).
Both launchers also accept a single ``@njit`` function that takes the choice
as an argument, ``kernel(x, out, serial, *coefficients)`` (or
``kernel(x, n, out, serial, *uniforms)``), as kernels written before the
factory (outside models) do.

numba's disk cache is keyed on the source file of each loop's piece (the
model's module, ``lobes/<model>.py``): after editing this file, ``_loops.py``,
``_build.py``, ``_from_n.py`` or the constants it reads from
:mod:`cubicbrdf.coefficients` (or ``lobes/cubic.py`` / ``lobes/tail.py``, whose
pieces ``lobes/combined.py`` inlines) delete ``lobes/__pycache__`` so that no
stale machine code is reused. CI starts from a clean tree and so always compiles afresh.
"""
from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._checks import to_dtype

from . import KernelCacheWarning
from ._loops import JIT, at, clamp, map_loops  # noqa: F401  (JIT, at, clamp: for kernels written by hand)
from ._from_n import narrow

PARALLEL_MIN_SIZE = 1 << 21
"""Inputs shorter than this run the serial loop, for the lobes that cost ~0.3 ns a value.

Waking the pool costs ~60 us; a serial rational lobe does 2^20 float32 values
in ~0.3 ms, at memory speed (more threads only help past the caches). The
lobes that call libm (exact, sg, power-k: 3-25 ns a value) pass lower ones.
"""

# GNU OpenMP cannot be used again in a child forked from a process whose pool
# it started: the child is killed ("fork() called from a process already using
# GNU OpenMP"), e.g. in a fork-based multiprocessing pool. So a process that
# did not import this module itself (a fork child of one that did) only ever
# runs the serial loops, which never touch the thread pool.
_PID = os.getpid()

# float32 kernels read their n in float32 (this pass, ``out = narrow(n)``): mixed with float64 loads,
# LLVM vectorises the per-element loops at half width (measured: 4.5 ms instead of 2.0 ms for the
# combined lobe on 2^20 values; this pass costs 0.4 ms).
_NARROW = map_loops(narrow)


def _flat(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).reshape(-1)


def _broadcast_flat(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    # broadcast_to gives a read-only view, which numba types (and compiles)
    # separately: only use it where the shape really changes, then copy.
    return _flat(a if a.shape == shape else np.broadcast_to(a, shape))


def launch(
    x: np.ndarray,
    n: np.ndarray,
    kernel: Callable[..., None],
    coefficients: Sequence[Any],
    uniforms: Sequence[float] = (),
    parallel_min: int = PARALLEL_MIN_SIZE,
    casts: Sequence[Callable[[Any, Any], np.ndarray]] | None = None,
) -> np.ndarray:
    """Run ``kernel`` over ``x`` and return the lobe, shaped ``broadcast(x, n)``.

    ``x`` is validated but not clamped, in float32 or float64; ``n`` is the
    validated float64 exponent; ``coefficients`` are the model's float64
    host-side values (scalars or arrays shaped like ``n``), cast here once to
    ``x.dtype`` and handed to the kernel as runtime arguments, followed by
    the ``uniforms`` (constants that do not depend on n, cast likewise). A
    scalar ``n`` takes the fast path (no copy of a contiguous ``x``); an
    array ``n`` is broadcast on the host, coefficients included.
    ``casts`` gives the cast of each coefficient (default: all
    :func:`~cubicbrdf._checks.to_dtype`, saturating); the paper's monomial
    forms pass :func:`~cubicbrdf._checks.to_dtype_as_written` for theirs, as
    their numpy evaluators do, so that both backends overflow alike.
    """
    dtype = x.dtype
    consts = [to_dtype(u, dtype)[()] for u in uniforms]
    casts = list(casts) if casts is not None else [to_dtype] * len(coefficients)
    if n.ndim == 0:
        out = np.empty(x.shape, dtype)
        xs = _flat(x)
        cs = [cast(c, dtype)[()] for cast, c in zip(casts, coefficients)]
    else:
        shape = np.broadcast_shapes(x.shape, n.shape)
        out = np.empty(shape, dtype)
        if not out.size:
            return out
        xs = _broadcast_flat(x, shape)
        cs = [_broadcast_flat(cast(c, dtype), shape) for cast, c in zip(casts, coefficients)]
    if out.size:
        serial = out.size < parallel_min or os.getpid() != _PID
        run_loops(kernel, serial, (xs, out.reshape(-1)), (*cs, *consts))
    return out


def launch_elements(
    x: np.ndarray,
    n: np.ndarray,
    kernel: Callable[..., None],
    uniforms: Sequence[float] = (),
    parallel_min: int = PARALLEL_MIN_SIZE,
    exact_uniforms: Sequence[float] = (),
) -> np.ndarray:
    """Run per-element loops ``loop(x, n, out, *exact_uniforms, *uniforms)`` over ``broadcast(x, n)``: an array ``n``.

    The kernel computes each element's coefficients from its own n inside
    the loop, so nothing here passes over the data but the broadcast (a copy
    only where a shape really changes). ``n`` is the validated float64
    exponent; for float32 ``x`` it is first rounded to float32 (saturating)
    in one compiled pass, so that the kernel's loads are all float32 and its
    loop vectorises at full width. The ``uniforms`` are cast to ``x.dtype``,
    the ``exact_uniforms`` passed as float64 (for coefficients the kernel
    derives in float64, as the host does).
    """
    dtype = x.dtype
    shape = np.broadcast_shapes(x.shape, n.shape)
    out = np.empty(shape, dtype)
    if out.size:
        consts = [to_dtype(u, dtype)[()] for u in uniforms]
        forked = os.getpid() != _PID
        serial = out.size < parallel_min or forked
        if dtype == np.float32:
            n_flat = _flat(n)
            n32 = np.empty(n_flat.shape, np.float32)
            run_loops(_NARROW, n32.size < PARALLEL_MIN_SIZE or forked, (n_flat, n32), ())
            n = n32.reshape(n.shape)
        run_loops(kernel, serial, (_broadcast_flat(x, shape), _broadcast_flat(n, shape), out.reshape(-1)),
                  (*(float(u) for u in exact_uniforms), *consts))
    return out


def run_loops(kernel: Any, serial: bool, arrays: tuple[Any, ...], scalars: tuple[Any, ...]) -> None:
    """Call ``kernel``'s serial or threaded loop on ``(*arrays, *scalars)``.

    ``kernel`` is a :class:`~cubicbrdf.kernels._loops.Loops` pair, or one
    function ``kernel(*arrays, serial, *scalars)`` holding both loops.
    """
    loops = getattr(kernel, "serial", None), getattr(kernel, "parallel", None)
    if None not in loops:
        call_kernel(loops[0] if serial else loops[1], *arrays, *scalars, parallel=not serial)
    else:
        call_kernel(kernel, *arrays, serial, *scalars, parallel=not serial)


_cache_state = {"warned": False}


def _from_numba_cache(exc: BaseException) -> bool:
    """Whether ``exc`` was raised while numba read or wrote its disk cache."""
    tb = exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_globals.get("__name__") == "numba.core.caching":
            return True
        tb = tb.tb_next
    return False


# One parallel launch at a time, whichever Python thread asks: numba's workqueue threading layer
# (which the kernels prefer to OpenMP, see cubicbrdf.kernels) aborts the whole process when two
# threads launch parallel regions at once; a compiled parallel call does not hold the GIL for that.
# Serial loops never touch the pool and run concurrently.
_LAUNCH_LOCK = threading.Lock()


def call_kernel(kernel: Callable[..., None], *args: Any, parallel: bool = True) -> None:
    """Call a cached kernel; a corrupt or unreadable disk cache recompiles it instead of failing.

    ``parallel``: whether this call runs a threaded loop; such
    calls are serialised across Python threads (:data:`_LAUNCH_LOCK`).

    numba loads a kernel's machine code from its disk cache on the first call
    for each signature. A truncated or otherwise unreadable cache file
    (EOFError, UnpicklingError, ...) is not the caller's problem: the kernel's
    cache index is reset (so that the next process compiles and saves it
    afresh), the kernel is compiled in memory, and one
    :class:`~cubicbrdf.kernels.KernelCacheWarning` per process says so.
    Errors that do not come from the cache propagate unchanged.
    """
    if parallel:
        with _LAUNCH_LOCK:
            _call_cached(kernel, args)
    else:
        _call_cached(kernel, args)


def _call_cached(kernel: Callable[..., None], args: tuple[Any, ...]) -> None:
    try:
        kernel(*args)
        return
    except Exception as exc:
        if not _from_numba_cache(exc):
            raise
        first = exc
    from numba.core.caching import NullCache

    cache = getattr(kernel, "_cache", None)
    try:  # best effort: an empty index makes the next process recompile and re-save
        if cache is not None:
            cache.flush()
    except Exception:
        pass
    kernel._cache = NullCache()  # this process: compile in memory, touch the cache no more
    if not _cache_state["warned"]:
        _cache_state["warned"] = True
        name = getattr(kernel, "__qualname__", repr(kernel))
        module = getattr(getattr(kernel, "py_func", None), "__module__", "cubicbrdf.kernels")
        warnings.warn(
            f"numba's disk cache of kernel {module}.{name} is unreadable "
            f"({type(first).__name__}: {first}); compiling it afresh instead, and resetting its "
            "cache entry so that the next process saves a good one. Later cache problems in this "
            "process are handled the same way without a further warning.",
            KernelCacheWarning,
            stacklevel=3,
        )
    kernel(*args)
