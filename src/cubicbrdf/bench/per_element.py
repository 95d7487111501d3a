"""``cubicbrdf bench --only per_element``: :func:`cubicbrdf.lobe` with an array of exponents on the CPU.

float32 x and an array n (log-uniform over [1, 1e4],
:func:`~cubicbrdf.bench.gloss.gloss_noise`) on the compiled kernels, which
compute each value's coefficients in their loop; ratio to the compiled
x^n at the same thread count, and ``np.power`` beside them. Every figure is
a median over interleaved rounds (:func:`cubicbrdf.bench.timing.paired_times`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .. import kernels
from ..lobes import lobe
from .config import BenchConfig
from .gloss import gloss_noise
from .timing import paired_times

__all__ = ["bench_cpu_per_element"]


def bench_cpu_per_element(config: BenchConfig, size: int | None = None) -> dict[str, Any]:
    """Milliseconds of ``lobe(x, n)`` with float32 x and an array n on the compiled kernels, and ratios.

    Returns
    -------
    dict
        ``{"size": N, "threads": T, "np.power_ms": t, "np.power_float64_n_ms": t,
        "<model>": {"numba_ms": t, "numba_1thread_ms": t1, "speedup_vs_exact": r, "speedup_vs_exact_1thread": r1}}``;
        a speedup is the compiled x^n's time over the model's, paired round by round at the same thread count.
    """
    size = size or min(config.size, 1 << 20)
    rng = np.random.default_rng(2023)
    x = rng.random(size, dtype=np.float32)
    n = gloss_noise(size, seed=5)
    n64 = n.astype(np.float64)
    methods = [m for m in config.methods if config.models[m].kernel is not None]
    if "exact" not in methods:
        methods.insert(0, "exact")
    out: dict[str, Any] = {"size": size, "threads": kernels.num_threads()}

    def draws() -> dict[str, Callable[[], Any]]:
        return {m: (lambda m=m: lobe(x, n, m, backend="numba")) for m in methods}

    times = paired_times({**draws(), "np.power": lambda: np.power(x, n), "np.power_f64": lambda: np.power(x, n64)},
                          config.reps)
    with kernels.threads(1):
        times1 = paired_times(draws(), config.reps)
    out["np.power_ms"] = float(np.median(times["np.power"])) * 1e3
    out["np.power_float64_n_ms"] = float(np.median(times["np.power_f64"])) * 1e3
    for m in methods:
        out[m] = {"numba_ms": float(np.median(times[m])) * 1e3,
                  "numba_1thread_ms": float(np.median(times1[m])) * 1e3,
                  "speedup_vs_exact": float(np.median(times["exact"] / times[m])),
                  "speedup_vs_exact_1thread": float(np.median(times1["exact"] / times1[m]))}
    return out

