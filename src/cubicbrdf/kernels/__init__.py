r"""Compiled CPU kernels (numba), built from what each model of :mod:`cubicbrdf.lobes` declares.

Each model module declares, for its model (and each ``form`` where the model
has one), the lobe at one value as a scalar piece, a plain function
(:class:`~cubicbrdf.lobes.model.Kernel`); :mod:`cubicbrdf.kernels._build`
compiles it and :mod:`cubicbrdf.kernels._loops` makes from it the fused loops (one thread, and numba's thread pool) that clamp
x to [0, 1] (NaN stays NaN) and evaluate the lobe in one pass, in the input's
dtype (float32 or float64). For a
scalar n the model's coefficients are computed once on the host, in
float64, by :mod:`cubicbrdf.coefficients`, cast to the input dtype and
passed to the kernel as runtime arguments: never per value and never as
compile-time literals. The kernels do the numpy backend's operations in the
same order without fast-math, so the rational lobes (schlick, cubic, tail,
combined, both forms) agree with it bit for bit, exact and sg to an ulp of
``pow``/``exp`` (another libm), and power-k to ~5e-7 in float32 (its scale
and power amplify an ulp of arcsin/cos).

An array n (an exponent per value: gloss maps) takes per-element kernels
that compute each value's coefficients inside the loop
(:mod:`cubicbrdf.kernels._from_n`): in float64 with the host's closed forms
(agreeing with numpy as above), in float32 with the in-shader forms of
``glsl/from_n.glsl`` (one division and polynomials in 1/n, no
transcendental function, so the loop vectorises). Those float32 results are
within 2e-6 of the float64 lobe for every n in [1, 1e5] (measured worst
4.6e-7, combined; the numpy backend's own float32 worst is the same) but no
longer bit for bit the numpy backend's. Measured on 2^20 float32 values with
log-uniform n (``cubicbrdf bench --only per_element``, docs/performance.md):
combined 4.4x, rational4 4.5x, poly8 4.6x faster than the compiled x^n on one
thread (4.9x, 5.1x, 5.1x on two); the paper's monomial forms keep host
coefficients.

Nothing here imports numba until a kernel is first used: ``import cubicbrdf``
stays fast, and :func:`cubicbrdf.lobe` only loads this backend for outputs
of at least :data:`AUTO_MIN_SIZE` values (or when asked with
``backend="numba"``). Compiled code is cached on disk (numba ``cache=True``,
in the ``__pycache__`` beside each model's module, ``lobes/__pycache__``, or numba's user cache directory), so only the
first process to use a kernel pays its compilation (~0.3-0.7 s per model,
form, dtype and scalar/array n); later ones load it in milliseconds. A
corrupt or unreadable cache (truncated ``.nbc`` / ``.nbi`` files) never fails
a call: the kernel is compiled afresh, its cache entry is reset, and one
:class:`KernelCacheWarning` per process says so.

Large inputs run on numba's thread pool (smaller ones on one thread, where
waking the pool would cost more than it saves); :func:`threads` sets how
many threads they use, e.g. one to compare models on one core. A process
forked from one that loaded the kernels runs them on one thread (GNU OpenMP
would kill it otherwise).

On a machine shared with other busy processes, numba's OpenMP threading
layer (its default where an OpenMP runtime is found) makes every parallel
region wait for workers that spin while idle (OpenMP's default wait policy)
and get descheduled when another process competes for the cores. So unless
the process has chosen a threading layer itself (``NUMBA_THREADING_LAYER``,
``numba.config.THREADING_LAYER``) or already started one, the first kernel
sets numba's layer priority (``numba.config.THREADING_LAYER_PRIORITY``, its
configuration API; the library reads and sets no environment variable) to
TBB, then numba's own ``workqueue`` (whose idle workers sleep), then OpenMP:
see :func:`threading_layer`. Measured on a shared 2-core VM beside a
busy-loop process (``cubicbrdf bench --only busy``, docs/performance.md):
the combined lobe on 2^22 float32 values, two threads, took 11.6 ms under
OpenMP with its default wait and 5.8 ms under workqueue, and with 1 ms of
the caller's own work after each call the process used 8.7 ms of CPU per
call under OpenMP (its idle workers spin through the caller's work, taking
the neighbour's core) against 4.2 ms under workqueue. This
priority applies to every numba parallel function of the process. numba's
workqueue layer aborts the process when two threads launch parallel
functions at once; the kernels serialise their own threaded calls (a lock),
so cubicbrdf can be called from many Python threads, but a process that
launches its own numba parallel functions from several threads at once
should choose ``tbb`` or ``omp`` (``numba.config.THREADING_LAYER``) before
its first parallel call: the kernels then keep that choice.

Examples
--------
>>> from cubicbrdf.kernels import BACKENDS, available
>>> BACKENDS
('auto', 'numpy', 'numba')
>>> isinstance(available(), bool)
True
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType

from ..lobes._backends import AUTO_MIN_SIZE, BACKENDS, DTYPES, _numba_state, available, load

__all__ = [
    "AUTO_MIN_SIZE", "BACKENDS", "DTYPES", "KernelCacheWarning", "LAYER_PRIORITY", "available", "load", "num_threads",
    "threading_layer", "threads",
]

LAYER_PRIORITY = ("tbb", "workqueue", "omp")
"""numba threading layers in the order the kernels try them, unless the process chose one (see the module notes)."""


class KernelCacheWarning(UserWarning):
    """numba's disk cache of a kernel could not be read; the kernel was compiled afresh.

    Issued once per process. Results are unaffected; only the compilation
    time (~0.5 s per kernel) is paid again.
    """


def _import_numba() -> ModuleType:
    """Import numba (on first use of a kernel only); on the first call, prefer the layers of :data:`LAYER_PRIORITY`."""
    from .._optional import require

    numba = require("numba", extra="numba", feature="the compiled CPU kernels")

    if "layer" not in _numba_state:
        _numba_state["layer"] = _prefer_sleeping_layers(numba)
    return numba


def _prefer_sleeping_layers(numba: ModuleType) -> bool:
    """Put TBB and workqueue before OpenMP in numba's layer priority, unless the process decided already.

    Returns whether the priority was set. Left alone: a layer chosen by the
    process (``THREADING_LAYER`` is not ``"default"``), or a thread pool
    already started (numba reads its configuration once, at that start).
    """
    from numba.np.ufunc import parallel

    if numba.config.THREADING_LAYER != "default" or getattr(parallel, "_is_initialized", False):
        return False
    numba.config.THREADING_LAYER_PRIORITY = list(LAYER_PRIORITY)
    return True


def threading_layer() -> str:
    """numba's threading layer for the kernels: ``"tbb"``, ``"workqueue"`` or ``"omp"``.

    Starts numba's thread pool if no parallel function has run yet (as the
    first large kernel call would), so the answer is the layer they use.

    Examples
    --------
    >>> threading_layer() in ("tbb", "workqueue", "omp")
    True
    """
    numba = _import_numba()
    numba.get_num_threads()  # starts the pool if nothing has yet
    return str(numba.threading_layer())


def num_threads() -> int:
    """Threads the kernels run on now (numba's ``get_num_threads``)."""
    return int(_import_numba().get_num_threads())


@contextmanager
def threads(count: int | None) -> Iterator[int]:
    """Run the kernels on ``count`` threads inside a ``with`` block (None: all of them).

    Use ``threads(1)`` to compare models on one core ("same backend, same
    threads"). The setting is numba's and is thread-local; the previous
    value is restored on exit.

    Examples
    --------
    >>> import numpy as np, cubicbrdf
    >>> with threads(1) as used:
    ...     y = cubicbrdf.lobe(np.full(4, 0.5), 1.0, backend="numba")
    >>> used, y.tolist()
    (1, [0.5, 0.5, 0.5, 0.5])
    """
    numba = _import_numba()
    previous = numba.get_num_threads()
    wanted = numba.config.NUMBA_NUM_THREADS if count is None else count
    numba.set_num_threads(wanted)
    try:
        yield wanted
    finally:
        numba.set_num_threads(previous)
