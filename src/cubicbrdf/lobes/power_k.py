r"""The power-k family: :math:`\cos^k(\sqrt{n/k}\,\delta)` with :math:`\delta = \arccos x`.

.. math::

    f(x) = \begin{cases}
        \cos^k\!\left(\sqrt{n/k}\,\arccos x\right) & \sqrt{n/k}\,\arccos x < \pi/2 \\
        0 & \text{otherwise}
    \end{cases}

Its curvature at x = 1 matches :math:`x^n`'s (both have :math:`f'(1) = n`);
k = 1 is the cosine lobe of a rescaled angle and larger k move it towards the
Gaussian. It needs the angle itself, i.e. an inverse cosine per evaluation,
which is what the paper holds against it. The angle is computed as
:math:`2 \arcsin\sqrt{(1 - x)/2}`, which stays accurate near x = 1 in float32.

The presets ``power_k2``, ``power_k4`` and ``power_k8`` of the method table
fix k = 2, 4, 8.

References
----------
The "power-k" lobe as analysed by Romanyuk et al. (2023), after the
cos^k-of-scaled-angle substitutes used in real-time shading.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import as_exponent, finish, prepare, to_dtype

__all__ = ["DEFAULT_K", "power_k_lobe", "power_k_lobe_derivative"]

DEFAULT_K = 4.0


def _angle_terms(x: np.ndarray, n: np.ndarray, k: float):
    theta = 2 * np.arcsin(np.sqrt((1 - x) * 0.5))
    scale = to_dtype(np.sqrt(n / k), x.dtype)
    with np.errstate(over="ignore"):  # y -> inf only where it is far past the cut-off
        y = scale * theta
    beyond = y >= np.pi / 2  # NaN compares False, so NaN propagates
    return theta, scale, y, beyond


def _value(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    _, _, y, beyond = _angle_terms(x, n, k)
    kd = x.dtype.type(k)
    with np.errstate(invalid="ignore"):  # cos(inf) is NaN only where beyond discards it
        out = np.where(beyond, 0, np.power(np.maximum(np.cos(y), 0), kd))
    return out.astype(x.dtype, copy=False)


def _derivative(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    theta, scale, y, beyond = _angle_terms(x, n, k)
    kd = x.dtype.type(k)
    sin_theta = np.sin(theta)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # d(delta)/dx = -1/sin(delta); sin(c delta)/sin(delta) -> c as delta -> 0.
        ratio = np.where(sin_theta > 0, np.sin(y) / sin_theta, scale)
    out = kd * scale * np.power(np.maximum(np.cos(y), 0), kd - 1) * ratio
    return np.where(beyond, 0, out).astype(x.dtype, copy=False)


def _check_k(k: Any) -> float:
    k = as_exponent(k, name="k")
    if k.ndim:
        raise TypeError(f"k must be a single real number, got an array of shape {k.shape}")
    return float(k)


def power_k_lobe(x: Any, n: Any, k: Any = DEFAULT_K) -> Any:
    r"""Power-k lobe :math:`\cos^k(\sqrt{n/k} \arccos x)`, zero past :math:`\pi/2`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.
    k : float, default 4
        Power of the cosine, finite and >= 1.

    Examples
    --------
    >>> float(power_k_lobe(1.0, 25))
    1.0
    >>> round(float(power_k_lobe(0.99, 25, k=2)), 4)
    0.7698
    """
    k = _check_k(k)
    x, n, scalar = prepare(x, n)
    return finish(_value(x, n, k), scalar)


def power_k_lobe_derivative(x: Any, n: Any, k: Any = DEFAULT_K) -> Any:
    r"""Derivative :math:`k c \cos^{k-1}(c\delta) \sin(c\delta) / \sin\delta`, :math:`c = \sqrt{n/k}`.

    Examples
    --------
    >>> float(power_k_lobe_derivative(1.0, 25))
    25.0
    """
    k = _check_k(k)
    x, n, scalar = prepare(x, n)
    return finish(_derivative(x, n, k), scalar)
