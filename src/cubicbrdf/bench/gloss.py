"""Exponents that vary per value: log-uniform white noise, the gloss map of the varying-n benchmarks."""

from __future__ import annotations

import numpy as np

__all__ = ["N_RANGE", "gloss_noise"]

N_RANGE = (1.0, 1e4)


def gloss_noise(size: int | tuple[int, int], seed: int = 11, n_range: tuple[float, float] = N_RANGE) -> np.ndarray:
    """Log-uniform float32 exponents over ``n_range``, independent per value (white noise: neighbours differ).

    Examples
    --------
    >>> n = gloss_noise((4, 8))
    >>> n.shape, n.dtype, bool(n.min() >= 1.0 and n.max() <= 1e4)
    ((4, 8), dtype('float32'), True)
    """
    if not (len(n_range) == 2 and all(np.isfinite(n_range)) and 1 <= n_range[0] <= n_range[1]):
        raise ValueError(f"n_range must be (lo, hi), finite, with 1 <= lo <= hi, got {tuple(n_range)!r}")
    lo, hi = np.log(n_range[0]), np.log(n_range[1])
    n = np.exp(np.random.default_rng(seed).uniform(lo, hi, size)).astype(np.float32)
    return np.clip(n, np.float32(n_range[0]), np.float32(n_range[1]))
