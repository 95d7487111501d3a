"""``cubicbrdf bench --only cpu``: throughput of every lobe on every CPU backend.

Throughput (values per second) of :func:`cubicbrdf.lobe` over float32
cosines on each CPU backend (numpy; numba with all threads and with one),
beside ``np.power(x, n)`` (what users write today) and a plain array copy
(the memory-bandwidth limit). The CLI runs it on two inputs: x uniform in
[0, 1] (most values in the tail) and the N.H values of a rendered frame
(:func:`cubicbrdf.bench.frame.frame_cosines`). Every figure is a median of
repeated runs after warm-up; the exponent is a runtime value.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from .. import kernels
from ..lobes import lobe
from .config import BenchConfig
from .timing import median_time

__all__ = ["bench_cpu"]


def bench_cpu(x: np.ndarray, config: BenchConfig) -> dict[str, Any]:
    """Throughput (values/s) of every lobe on every CPU backend, np.power and a copy, over ``x``.

    Returns
    -------
    dict
        ``{"<model>": {"<backend>": values_per_s}, "np.power": v, "copy": v}``
        with backends ``numpy``, ``numba`` (all threads) and ``numba_1thread``.
    """
    x = np.ascontiguousarray(x, dtype=np.float32)
    size = x.size
    n = float(config.n)
    out: dict[str, Any] = {
        "np.power": size / median_time(lambda: np.power(x, np.float32(n)), config.reps),
        "copy": size / median_time(lambda: x.copy(), config.reps),
    }
    for method in config.methods:
        # partial binds this model now (a lambda would read the loop variable when called)
        row = {"numpy": size / median_time(partial(lobe, x, n, method, backend="numpy"), config.reps)}
        if kernels.available() and config.models[method].kernel is not None:
            row["numba"] = size / median_time(partial(lobe, x, n, method, backend="numba"), config.reps)
            with kernels.threads(1):
                row["numba_1thread"] = size / median_time(partial(lobe, x, n, method, backend="numba"), config.reps)
        row["auto"] = size / median_time(partial(lobe, x, n, method), config.reps)
        out[method] = row
    return out
