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

For k <= :data:`POW_MAX_K` (8: the presets and the default) the power is
evaluated as written, :math:`\cos(y)^k`. Above it, :math:`\cos y`'s rounding
raised to the k-th power would dominate (k = 1e10 in float32 gave 1 for a
lobe of 1e-6: cos y rounds to 1), so it is evaluated as
:math:`\exp(k\,\mathrm{log1p}(-2\sin^2(y/2)))`, which has no cancellation and
tends to the Gaussian limit :math:`e^{-n\delta^2/2}` as it should; float16
input is then evaluated in float32 and rounded once. k is bounded by
:data:`MAX_K` (1e12), which keeps :math:`2\sin^2(y/2)` clear of float32's
subnormal range; beyond k ~ 1e8 (float32) or 1e16 (float64) the lobe equals
its Gaussian limit to working precision anyway.

The presets ``power_k2``, ``power_k4`` and ``power_k8`` of the method table
fix k = 2, 4, 8.

References
----------
The "power-k" lobe as analysed by Romanyuk et al. (2023), after the
cos^k-of-scaled-angle substitutes used in real-time shading.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .._checks import as_exponent, to_dtype
from .model import Kernel, LobeModel, public_function, shader_spec
from ._pieces import cast

__all__ = ["DEFAULT_K", "MAX_K", "MODELS", "POW_MAX_K", "PowerK", "power_k_coefficients", "power_k_lobe", "power_k_lobe_derivative"]

DEFAULT_K = 4.0

POW_MAX_K = 8.0
"""Largest k evaluated as ``cos(y) ** k``; larger k use the exp-log1p form."""

MAX_K = 1e12
"""Largest k accepted (ValueError above it)."""


class PowerK(NamedTuple):
    r"""Coefficients of the power-k lobe: the angle's scale :math:`\sqrt{n/k}` and the power k."""

    scale: np.ndarray
    k: float


def power_k_coefficients(n: Any, k: float = DEFAULT_K, **_: Any) -> PowerK:
    """The host-side coefficients (float64), the one place sqrt(n / k) is computed."""
    return PowerK(np.sqrt(np.asarray(n, dtype=np.float64) / k), float(k))


def _work(x: np.ndarray, k: float) -> np.ndarray:
    """x in the dtype power-k is evaluated in: its own, or float32 for float16 with large k."""
    return x if k <= POW_MAX_K else x.astype(np.result_type(x.dtype, np.float32), copy=False)


def _angle_terms(x: np.ndarray, n: np.ndarray, k: float):
    theta = 2 * np.arcsin(np.sqrt((1 - x) * 0.5))
    scale = to_dtype(power_k_coefficients(n, k).scale, x.dtype)
    with np.errstate(over="ignore"):  # y -> inf only where it is far past the cut-off
        y = scale * theta
    beyond = y >= np.pi / 2  # NaN compares False, so NaN propagates
    return theta, scale, y, beyond


def _log_cos(y: np.ndarray) -> np.ndarray:
    """log(cos y) as log1p(-2 sin^2(y/2)), for 0 <= y < pi/2 (-inf at pi/2; NaN stays NaN)."""
    with np.errstate(invalid="ignore", divide="ignore"):  # sin(inf), log1p(-1): only past the cut-off
        h = np.sin(y * 0.5)
        u = np.minimum(2 * h * h, 1)
        return np.log1p(-u)


def _cos_power(y: np.ndarray, k: float, power: float) -> np.ndarray:
    """cos(y)**power (power = k or k - 1), in the form k calls for."""
    pd = y.dtype.type(power)
    with np.errstate(invalid="ignore", under="ignore"):  # cos(inf): only where beyond discards it
        if k <= POW_MAX_K:
            return np.power(np.maximum(np.cos(y), 0), pd)
        return np.exp(pd * _log_cos(y))


def _value(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    xw = _work(x, k)
    _, _, y, beyond = _angle_terms(xw, n, k)
    out = np.where(beyond, 0, _cos_power(y, k, k))
    return out.astype(x.dtype, copy=False)


def _derivative(x: np.ndarray, n: np.ndarray, k: float = DEFAULT_K) -> np.ndarray:
    xw = _work(x, k)
    theta, scale, y, beyond = _angle_terms(xw, n, k)
    kd = xw.dtype.type(k)
    sin_theta = np.sin(theta)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # d(delta)/dx = -1/sin(delta); sin(c delta)/sin(delta) -> c as delta -> 0.
        ratio = np.where(sin_theta > 0, np.sin(y) / sin_theta, scale)
        out = kd * scale * _cos_power(y, k, k - 1) * ratio
        return np.where(beyond, 0, out).astype(x.dtype, copy=False)


def _check_k(k: Any) -> float:
    k = as_exponent(k, name="k")
    if k.ndim:
        raise TypeError(f"k must be a single real number, got an array of shape {k.shape}")
    if k > MAX_K:
        raise ValueError(f"k must be a finite real number >= 1 and <= {MAX_K:g}, got {float(k)!r}")
    return float(k)


def _kinks(n: np.ndarray, k: float = DEFAULT_K, **_: Any) -> np.ndarray:
    r"""Where the lobe ends: :math:`\cos^k(c\theta)` reaches 0 at :math:`c\theta = \pi/2`, and is 0 beyond.

    :math:`u = 1 - \cos(\pi / 2c) = 2\sin^2(\pi / 4c)`, inside (0, 1) for c > 1; NaN (no end) otherwise.
    """
    c = np.sqrt(n / k)
    with np.errstate(divide="ignore"):
        u = 2 * np.sin(np.pi / (4 * c)) ** 2
    return np.where(c > 1, u, np.nan)[..., None]


# -- the compiled kernel (cubicbrdf.kernels compiles these on first use; no numba here) ------------------------

# The angle is 2 arcsin sqrt((1 - x)/2) as in the numpy backend; the scale sqrt(n/k) comes from the host, k and
# pi/2 are uniforms, all cast to x's dtype. Float32 results differ from numpy's by up to ~5e-7 (numpy's SIMD
# arcsin/cos round differently from the C library's, and the scale and the power amplify it): the model's own
# float32 conditioning, which is also what separates either from float64.
def _power_k(x, scale, k, half_pi):
    zero = type(x)(0)
    y = scale * (type(x)(2) * np.arcsin(np.sqrt((type(x)(1) - x) * type(x)(0.5))))
    c = np.cos(y)
    c = zero if c < zero else c  # NaN stays NaN, as with np.maximum
    return zero if y >= half_pi else c**k


def _power_k_log(x, scale, k, half_pi):
    """k > POW_MAX_K: exp(k log1p(-2 sin^2(y/2))), the numpy backend's operations in its order."""
    zero = type(x)(0)
    one = type(x)(1)
    half = type(x)(0.5)
    y = scale * (type(x)(2) * np.arcsin(np.sqrt((one - x) * half)))
    h = np.sin(y * half)
    u = type(x)(2) * h * h
    u = one if u > one else u  # NaN stays NaN, as with np.minimum
    return zero if y >= half_pi else np.exp(k * np.log1p(-u))


def _from_n(n, like, k64):
    """sqrt(n / k) in float64, then cast, as on the host."""
    return (cast(math.sqrt(n / k64), like),)


def _power_k_kernel(piece):
    # libm calls (~25 ns a value): threads pay off from 2^14 values
    return Kernel(piece, lambda n, k, **_: (power_k_coefficients(n, k).scale,), from_n=_from_n,
                  uniforms=lambda k, **_: (k, np.pi / 2), from_n_constants=lambda k, **_: (k,), parallel_min=1 << 14)


_KERNEL = _power_k_kernel(_power_k)
_LOG_KERNEL = _power_k_kernel(_power_k_log)


def _kernel(k: float = DEFAULT_K, **_: Any) -> Kernel:
    """The compiled kernel for k: cos(y)^k up to POW_MAX_K, the exp-log1p form above."""
    return _KERNEL if k <= POW_MAX_K else _LOG_KERNEL


def _model(name: str, label: str, function: str, fixed: dict, tags: frozenset, colour: str, order: float) -> LobeModel:
    return LobeModel(
        name, _value, _derivative, label, "cos^k of a scaled angle, as analysed by Romanyuk et al. 2023",
        shaders={"": shader_spec(function, "CubicbrdfPowerK", power_k_coefficients, PowerK, "cubicbrdf_power_k_from_n")},
        glsl="power_k", options={} if fixed else {"k": DEFAULT_K}, fixed=fixed, option_checks={"k": _check_k},
        exact_at_one=False, kernel=_kernel, tags=tags, colours={"": colour}, order=order, kinks=_kinks,
    )


_PRESET_TAGS = frozenset({"epicentre", "whole_lobe", "float16", "error_plots", "demo"})
MODELS = (
    _model("power_k", "power-k", "cubicbrdf_power_k", {}, frozenset(), "goldenrod", 20),
    *(_model(f"power_k{k}", f"power-k (k={k})", f"cubicbrdf_power_k{k}", {"k": float(k)}, _PRESET_TAGS, colour, 20 + i)
      for i, (k, colour) in enumerate(((2, "tab:brown"), (4, "tab:pink"), (8, "tab:olive")), start=1)),
)
"""power_k (option ``k``) and its presets power_k2, power_k4, power_k8."""


@public_function(MODELS[0])
def power_k_lobe(x: Any, n: Any, k: Any = DEFAULT_K) -> Any:
    r"""Power-k lobe :math:`\cos^k(\sqrt{n/k} \arccos x)`, zero past :math:`\pi/2`.

    Parameters
    ----------
    x : array_like
        Cosine, clamped to [0, 1].
    n : float or array_like
        Specular exponent, finite and >= 1.
    k : float, default 4
        Power of the cosine, a single finite real in [1, :data:`MAX_K`] (1e12);
        outside it ValueError naming ``k``, an array TypeError. Large k are
        evaluated robustly (see the module docstring).

    Examples
    --------
    >>> float(power_k_lobe(1.0, 25))
    1.0
    >>> round(float(power_k_lobe(0.99, 25, k=2)), 4)
    0.7698
    """


@public_function(MODELS[0], derivative=True)
def power_k_lobe_derivative(x: Any, n: Any, k: Any = DEFAULT_K) -> Any:
    r"""Derivative :math:`k c \cos^{k-1}(c\delta) \sin(c\delta) / \sin\delta`, :math:`c = \sqrt{n/k}`.

    Examples
    --------
    >>> float(power_k_lobe_derivative(1.0, 25))
    25.0
    """
