r"""The paper's illumination model for one point light or directional light.

.. math::

    I = I_a k_a C_d + I_l \left( k_d C_d \max(N \cdot L, 0)
        + k_s C_s f(x) \right)

with :math:`x = N \cdot H` (Blinn) or :math:`R \cdot V` (Phong) and f any lobe
method. Conventions, stated once for the whole package (the renderer and
the shaders follow them):

- f excludes the cosine factor :math:`N \cdot L` (as in pbrt), exactly as the
  paper writes the model; f is not normalised (peak 1 at x = 1).
- The specular term is zero when the light or the viewer is below the
  surface (:math:`N \cdot L \le 0` or :math:`N \cdot V \le 0`).
- Colours are linear RGB; nothing is tone mapped here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .geometry import normalize, specular_cosine
from .lobes import ResolvedModel, lobe

__all__ = ["shade"]


def _real(value: Any, name: str) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real number or RGB triple, got {value!r}")
    return arr.astype(np.float64)


def _colour(value: Any, name: str) -> np.ndarray:
    arr = _real(value, name)
    if arr.shape[-1:] != (3,) and arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar or an RGB triple, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"{name} must be finite and non-negative, got {value!r}")
    return np.broadcast_to(arr, arr.shape[:-1] + (3,)) if arr.ndim else np.full(3, float(arr))


def shade(
    normal: Any,
    to_light: Any,
    to_viewer: Any,
    n: Any,
    method: str | ResolvedModel = "combined",
    *,
    cosine: str = "blinn",
    k_a: float = 0.1,
    k_d: float = 0.6,
    k_s: float = 0.4,
    ambient: Any = 1.0,
    light: Any = 1.0,
    diffuse_color: Any = 1.0,
    specular_color: Any = 1.0,
    **options: Any,
) -> np.ndarray:
    r"""Shade points with :math:`I = I_a k_a C_d + I_l (k_d C_d \max(N\cdot L, 0) + k_s C_s f(x))`.

    Parameters
    ----------
    normal, to_light, to_viewer : array_like, shape (..., 3)
        Surface normal, direction to the light, direction to the viewer;
        normalised here (any finite non-zero length), broadcast together.
        NaN/inf components, zero-length vectors, a last axis other than 3:
        ValueError naming the argument; non-real or masked arrays: TypeError.
    n : float or array_like
        Specular exponent, finite and >= 1.
    method : str or ResolvedModel, default "combined"
        Any lobe method of :data:`cubicbrdf.LOBE_METHODS` (or one resolved, without ``options``).
    cosine : {"blinn", "phong"}
        Which cosine the lobe takes: N.H or R.V.
    k_a, k_d, k_s : float
        Ambient, diffuse and specular coefficients, finite and >= 0
        (ValueError naming the argument otherwise).
    ambient, light : float or RGB
        Ambient intensity :math:`I_a` and light intensity :math:`I_l`.
    diffuse_color, specular_color : float or RGB
        Surface colours :math:`C_d`, :math:`C_s`.
    **options
        Passed to the lobe (``k``, ``form``); unknown ones raise TypeError.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Linear RGB radiance, float64.

    References
    ----------
    Romanyuk et al. (2023), the illumination model their lobe plugs into.

    Examples
    --------
    >>> shade([0, 0, 1], [0, 0, 1], [0, 0, 1], 25, k_a=0.1, k_d=0.5, k_s=0.4)
    array([1., 1., 1.])
    >>> shade([0, 0, 1], [0, 0, -1], [0, 0, 1], 25)  # light below: ambient only
    array([0.1, 0.1, 0.1])
    """
    for value, name in ((k_a, "k_a"), (k_d, "k_d"), (k_s, "k_s")):
        coefficient = _real(value, name)
        if coefficient.ndim or not np.isfinite(coefficient) or coefficient < 0:
            raise ValueError(f"{name} must be a finite, non-negative number, got {value!r}")
    nrm = normalize(normal, "normal")
    l_dir = normalize(to_light, "to_light")
    v_dir = normalize(to_viewer, "to_viewer")
    n_dot_l = np.sum(nrm * l_dir, axis=-1)
    n_dot_v = np.sum(nrm * v_dir, axis=-1)
    x = specular_cosine(nrm, l_dir, v_dir, cosine)
    spec = np.where((n_dot_l > 0) & (n_dot_v > 0), lobe(np.clip(x, 0, 1), n, method, **options), 0.0)
    c_a, c_l = _colour(ambient, "ambient"), _colour(light, "light")
    c_d, c_s = _colour(diffuse_color, "diffuse_color"), _colour(specular_color, "specular_color")
    diffuse = k_d * np.maximum(n_dot_l, 0)[..., None] * c_d
    specular = k_s * np.asarray(spec, dtype=np.float64)[..., None] * c_s
    return c_a * k_a * c_d + c_l * (diffuse + specular)
