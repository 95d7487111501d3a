"""Wall-clock timing of the benchmarks: medians after warm-up, and interleaved rounds for paired differences."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["median_time", "paired_times"]


def median_time(fn: Callable[[], Any], reps: int, warmup: int = 2) -> float:
    """Median wall-clock seconds of ``fn()`` over ``reps`` runs after ``warmup`` untimed runs.

    Examples
    --------
    >>> median_time(lambda: sum(range(100)), reps=3) > 0
    True
    """
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def paired_times(draws: dict[str, Callable[[], None]], reps: int, warmup: int = 2) -> dict[str, np.ndarray]:
    """Seconds of each draw over ``reps`` rounds, each round timing every draw once, in turn.

    Interleaving puts a lobe's timings and the baseline's in the same moments
    of a shared machine's load, so their paired differences drift less than
    two medians taken minutes apart.
    """
    for draw in draws.values():
        for _ in range(warmup):
            draw()
    times: dict[str, list[float]] = {name: [] for name in draws}
    for _ in range(reps):
        for name, draw in draws.items():
            start = time.perf_counter()
            draw()
            times[name].append(time.perf_counter() - start)
    return {name: np.asarray(t) for name, t in times.items()}
