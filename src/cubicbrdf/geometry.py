"""Directions and the two cosines a specular lobe is a function of.

All functions take direction arrays of shape ``(..., 3)``, broadcast them
like numpy, and normalise them first (:func:`normalize`: a zero-length,
NaN or inf direction is a ValueError naming the argument; any finite
non-zero length works).
Directions point *away* from the surface: ``to_light`` from the point to the
light, ``to_viewer`` from the point to the eye.

- Blinn: :math:`x = N \\cdot H`, :math:`H = \\mathrm{normalize}(L + V)`.
- Phong: :math:`x = R \\cdot V`, :math:`R = 2 (N \\cdot L) N - L`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import check_choice

__all__ = ["COSINES", "blinn_cosine", "half_vector", "mirror_direction", "normalize", "phong_cosine", "specular_cosine"]

COSINES = ("blinn", "phong")


def normalize(v: Any, name: str = "v") -> np.ndarray:
    """Unit vectors along ``v`` (shape ``(..., 3)``).

    Each vector is first divided by its largest absolute component, so any
    finite non-zero vector normalises, however long or short (1e-300 or
    1e300 components: no overflow or underflow in the squares).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Real directions (int or float; the dtype follows
        ``numpy.result_type(v, 1.0)``). Non-real dtypes, masked arrays:
        TypeError naming the argument; a last axis other than 3: ValueError;
        NaN or inf components: ValueError naming the argument and the bad
        value; an all-zero vector: ValueError ("zero-length direction").
    name : str
        Argument name used in the error messages.

    Examples
    --------
    >>> normalize([3.0, 0.0, 4.0])
    array([0.6, 0. , 0.8])
    >>> normalize([1e200, 0.0, 1e200]).round(6)
    array([0.707107, 0.      , 0.707107])
    """
    if isinstance(v, np.ma.MaskedArray):
        raise TypeError(f"{name} must not be a masked array (its mask would be lost), got {v!r}")
    try:
        arr = np.asarray(v)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name} must be a real array of shape (..., 3), got {v!r}") from exc
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real array of shape (..., 3), got dtype {arr.dtype}")
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got {arr.shape}")
    arr = arr.astype(np.result_type(arr, 1.0), copy=False)
    finite = np.isfinite(arr)
    if not finite.all():
        bad = arr[~finite].flat[0]
        raise ValueError(f"{name} must be finite, got {float(bad)!r} in a direction of {name}")
    big = np.max(np.abs(arr), axis=-1, keepdims=True)
    if np.any(big == 0):
        raise ValueError(f"{name} contains a zero-length direction")
    scaled = arr / big
    return scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def half_vector(to_light: Any, to_viewer: Any) -> np.ndarray:
    """Blinn's half vector :math:`H = (L + V) / |L + V|`.

    Where the light is exactly opposite the viewer (L = -V) there is no half
    vector; the result is the zero vector there, so N.H = 0 and no highlight.

    Examples
    --------
    >>> half_vector([1.0, 0.0, 1.0], [-1.0, 0.0, 1.0])
    array([0., 0., 1.])
    """
    total = normalize(to_light, "to_light") + normalize(to_viewer, "to_viewer")
    length = np.linalg.norm(total, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(length > 0, total / length, 0.0)


def mirror_direction(to_light: Any, normal: Any) -> np.ndarray:
    """Mirror direction :math:`R = 2 (N \\cdot L) N - L` of the light about the normal.

    Examples
    --------
    >>> np.round(mirror_direction([1.0, 0.0, 1.0], [0.0, 0.0, 1.0]), 6)
    array([-0.707107,  0.      ,  0.707107])
    """
    light = normalize(to_light, "to_light")
    nrm = normalize(normal, "normal")
    return 2 * _dot(nrm, light)[..., None] * nrm - light


def blinn_cosine(normal: Any, to_light: Any, to_viewer: Any) -> np.ndarray:
    """:math:`N \\cdot H`, the Blinn-Phong lobe's cosine (not clamped).

    Examples
    --------
    >>> float(blinn_cosine([0, 0, 1], [1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]))
    1.0
    """
    return _dot(normalize(normal, "normal"), half_vector(to_light, to_viewer))


def phong_cosine(normal: Any, to_light: Any, to_viewer: Any) -> np.ndarray:
    """:math:`R \\cdot V`, the Phong lobe's cosine (not clamped).

    Examples
    --------
    >>> round(float(phong_cosine([0, 0, 1], [1.0, 0.0, 1.0], [-1.0, 0.0, 1.0])), 12)
    1.0
    """
    return _dot(mirror_direction(to_light, normal), normalize(to_viewer, "to_viewer"))


def specular_cosine(normal: Any, to_light: Any, to_viewer: Any, cosine: str = "blinn") -> np.ndarray:
    """The lobe's cosine by name: ``"blinn"`` (N.H) or ``"phong"`` (R.V)."""
    kind = check_choice(cosine, COSINES, what="cosine")
    fn = blinn_cosine if kind == "blinn" else phong_cosine
    return fn(normal, to_light, to_viewer)
