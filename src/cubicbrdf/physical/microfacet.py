r"""A Blinn-Phong-family microfacet BRDF with any lobe as its distribution: :func:`brdf`.

.. math::

    f_r(L, V) = \frac{\rho_d}{\pi}
        + \frac{D(H)\,F(V \cdot H)\,G(L, V)}{4\,(N \cdot L)(N \cdot V)}

- :math:`D(H) = c_n \max(f(N \cdot H), 0)`, the lobe f normalised by
  :func:`~cubicbrdf.physical.normalization` (``drop_in=False``), or with
  Blinn-Phong's :math:`c_n = (n + 2)/(2\pi)` whatever the lobe
  (``drop_in=True``: what a renderer gets that swaps ``pow`` for an
  approximation inside normalised Blinn-Phong);
- :math:`F = F_0 + (1 - F_0)(1 - V \cdot H)^5`, Schlick's Fresnel, F0 the
  ``specular`` reflectance;
- :math:`G = \min\big(1, \tfrac{2 (N\cdot H)(N\cdot V)}{V\cdot H},
  \tfrac{2 (N\cdot H)(N\cdot L)}{V\cdot H}\big)`, Cook and Torrance's
  V-cavity shadowing-masking. It is defined for every D, and with a
  normalised D the specular albedo stays <= 1 (measured for every model:
  docs/physically-based.md);
- :math:`\rho_d / \pi`, a Lambertian part (``diffuse`` albedo), added as is
  (no energy coupling: the caller keeps ``specular`` and ``diffuse`` sensible).

Conventions (stated once): :math:`f_r` excludes the cosine :math:`N \cdot L`
(as pbrt's f; Mitsuba's ``eval`` multiplies it in); it is 0 where
:math:`N \cdot L \le 0` or :math:`N \cdot V \le 0`; colours are linear RGB.
Evaluated in the directions' dtype (float32 stays float32): the shadowing
factor is computed as :math:`G / (4 (N\cdot L)(N\cdot V)) =
\min\big(\tfrac{1}{4 (N\cdot L)(N\cdot V)}, \tfrac{N\cdot H}{2 (V\cdot H)(N\cdot L)},
\tfrac{N\cdot H}{2 (V\cdot H)(N\cdot V)}\big)`, which stays finite at grazing angles.

References
----------
R. L. Cook and K. E. Torrance, "A reflectance model for computer graphics",
ACM TOG 1(1), 1982. C. Schlick, "An inexpensive BRDF model for
physically-based rendering", Computer Graphics Forum 13(3), 1994.
E. Heitz, "Understanding the masking-shadowing function in
microfacet-based BRDFs", JCGT 3(2), 2014.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import _real_array, as_exponent, check_shapes
from ..geometry import half_vector, normalize
from ..lobes import ResolvedModel, lobe, resolved_model
from .normalization import normalization_of

__all__ = ["brdf", "brdf_from_cosines", "distribution", "fresnel_schlick", "phong_brdf", "reflectance", "scale",
           "vcavity_term"]


def reflectance(value: Any, name: str) -> np.ndarray:
    """A reflectance (scalar or RGB) checked to lie in [0, 1], as float64 of shape (3,)."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real number or RGB triple in [0, 1], got {value!r}")
    arr = arr.astype(np.float64)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (3,)):
        raise ValueError(f"{name} must be a number or an RGB triple, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any((arr < 0) | (arr > 1)):
        raise ValueError(f"{name} must lie in [0, 1], got {value!r}")
    return np.broadcast_to(arr, (3,)).copy()


def fresnel_schlick(cos_theta: Any, f0: Any) -> np.ndarray:
    r"""Schlick's Fresnel :math:`F_0 + (1 - F_0)(1 - \cos\theta)^5` (``cos_theta`` clamped to [0, 1]).

    Examples
    --------
    >>> float(fresnel_schlick(1.0, 0.04)), float(fresnel_schlick(0.0, 0.04))
    (0.04, 1.0)
    """
    c = np.clip(np.asarray(cos_theta), 0, 1)
    m = 1 - c
    m2 = m * m
    return f0 + (1 - f0) * (m2 * m2 * m)


def vcavity_term(n_dot_l: Any, n_dot_v: Any, n_dot_h: Any, v_dot_h: Any) -> np.ndarray:
    r""":math:`G / (4 (N\cdot L)(N\cdot V))` with Cook-Torrance's V-cavity G, finite at grazing angles.

    Equal to :math:`\min\big(\frac{1}{4 (N\cdot L)(N\cdot V)}, \frac{N\cdot H}{2 (V\cdot H)(N\cdot L)},
    \frac{N\cdot H}{2 (V\cdot H)(N\cdot V)}\big)`; 0 where any cosine is <= 0. Computed as
    :math:`\min\big(\frac{1/(4M)}{m}, \frac{N\cdot H}{2 (V\cdot H) M}\big)`, M and m the larger and
    the smaller of N.L and N.V: no product of two cosines that could underflow to 0, so the result
    is the finite value wherever that is representable (N.L = 1e-300 included) and inf, without a
    warning, only where the term itself exceeds the dtype (L and V opposite, both within ~1e-154
    of the horizon in float64, where it grows as :math:`1/(4 (V\cdot H)^2)`).

    Examples
    --------
    >>> float(vcavity_term(1.0, 1.0, 1.0, 1.0))
    0.25
    """
    nl, nv, nh, vh = (np.asarray(c) for c in (n_dot_l, n_dot_v, n_dot_h, v_dot_h))
    ok = (nl > 0) & (nv > 0) & (nh > 0) & (vh > 0)
    one = np.ones((), dtype=np.result_type(nl, nv, nh, vh, 1.0))
    nl, nv, nh, vh = (np.where(ok, c, one) for c in (nl, nv, nh, vh))
    big, small = np.maximum(nl, nv), np.minimum(nl, nv)
    with np.errstate(over="ignore"):  # a quotient beyond the dtype is inf, and the other one decides
        term = np.minimum(1 / (4 * big) / small, nh / (2 * vh) / big)
    return np.where(ok, term, 0)


def scale(n: Any, method: str | ResolvedModel = "exact", *, drop_in: bool = False, **options: Any) -> Any:
    r"""The factor :math:`c_n` of D: the lobe's own (:func:`normalization`) or, ``drop_in``, :math:`(n+2)/(2\pi)`.

    Examples
    --------
    >>> float(scale(25.0, "combined", drop_in=True)) == 27 / (2 * np.pi)
    True
    """
    _check_drop_in(drop_in)
    return scale_of(n, resolved_model(method, options), drop_in)  # the same checks of method and options either way


def _check_drop_in(drop_in: Any) -> None:
    if not isinstance(drop_in, (bool, np.bool_)):  # "no" or 2 would read as True
        raise TypeError(f"drop_in must be True or False, got {drop_in!r}")


def scale_of(n: Any, choice: ResolvedModel, drop_in: bool) -> Any:
    """:func:`scale` of a resolved model (``drop_in`` checked already)."""
    if drop_in:
        out = (as_exponent(n) + 2) / (2 * np.pi)
        return out[()] if out.ndim == 0 else out
    return normalization_of(n, choice)


def distribution(n_dot_h: Any, n: Any, method: str | ResolvedModel = "exact", *, drop_in: bool = False,
                 **options: Any) -> np.ndarray:
    r"""The microfacet distribution :math:`D(h) = c_n \max(f(N\cdot H), 0)` (module docstring).

    Parameters
    ----------
    n_dot_h : array_like
        :math:`N \cdot H`; 0 below the surface. Its dtype is kept.
    n : float or array_like
        Specular exponent(s), finite and >= 1.
    method : str or ResolvedModel
        A registered lobe model.
    drop_in : bool
        False: :math:`c_n` of the lobe itself; True: Blinn-Phong's
        :math:`(n + 2)/(2\pi)` (the lobe as a drop-in for ``pow``).

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.isclose(distribution(1.0, 25.0), 27 / (2 * np.pi)))
    True
    """
    x = np.asarray(n_dot_h)
    dtype = np.result_type(x, 1.0)
    _check_drop_in(drop_in)
    choice = resolved_model(method, options)
    c = scale_of(n, choice, drop_in)
    f = lobe(np.clip(x, 0, 1).astype(dtype), n, choice, backend="numpy")
    return (np.asarray(c).astype(dtype) * np.maximum(f, 0)).astype(dtype, copy=False)


def brdf_from_cosines(
    n_dot_l: Any, n_dot_v: Any, n_dot_h: Any, v_dot_h: Any, n: Any, method: str = "exact", *,
    specular: Any = 0.04, diffuse: Any = 0.0, drop_in: bool = False, **options: Any,
) -> np.ndarray:
    r""":func:`brdf` from the four cosines :math:`N\cdot L, N\cdot V, N\cdot H, V\cdot H` (what a renderer has).

    Parameters
    ----------
    n_dot_l, n_dot_v, n_dot_h, v_dot_h : array_like
        The cosines, real numbers (anything else: TypeError naming the
        argument), broadcast together with ``n`` (ValueError naming every
        argument and its shape if they do not).
    n, method, specular, diffuse, drop_in, **options
        As for :func:`brdf`.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        :math:`f_r` (without the cosine), in the cosines' dtype: finite
        wherever the true value is representable (:func:`vcavity_term`).

    Examples
    --------
    >>> import numpy as np
    >>> f = brdf_from_cosines(1.0, 1.0, 1.0, 1.0, 25.0, specular=1.0)
    >>> bool(np.allclose(f, 27 / (2 * np.pi) / 4))
    True
    """
    f0 = reflectance(specular, "specular")
    rho = reflectance(diffuse, "diffuse")
    named = [(name, _real_array(c, name)) for name, c in
             (("n_dot_l", n_dot_l), ("n_dot_v", n_dot_v), ("n_dot_h", n_dot_h), ("v_dot_h", v_dot_h))]
    check_shapes(*named, ("n", as_exponent(n)))
    nl, nv, nh, vh = np.broadcast_arrays(*(c for _, c in named))
    dtype = np.result_type(nl, nv, nh, vh, 1.0)
    nl, nv, nh, vh = (c.astype(dtype, copy=False) for c in (nl, nv, nh, vh))
    d = distribution(nh, n, method, drop_in=drop_in, **options)
    g = vcavity_term(nl, nv, nh, vh)
    fresnel = fresnel_schlick(vh[..., None], f0.astype(dtype))
    above = ((nl > 0) & (nv > 0))[..., None]
    with np.errstate(over="ignore"):  # inf only where the true value exceeds the dtype (vcavity_term)
        specular_part = np.where(d > 0, d * g, 0)  # D = 0 is 0 even where G/(4 N.L N.V) is inf
    out = specular_part[..., None] * fresnel + (rho / np.pi).astype(dtype)
    return np.where(above, out, 0).astype(dtype, copy=False)


def _directions(normal: Any, to_light: Any, to_viewer: Any, n: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three directions normalised, after checking that they and ``n`` broadcast (errors name them)."""
    nrm = normalize(normal, "normal")
    light = normalize(to_light, "to_light")
    view = normalize(to_viewer, "to_viewer")
    batch = check_shapes(("normal", nrm), ("to_light", light), ("to_viewer", view))[:-1]
    exponent = as_exponent(n)
    try:
        np.broadcast_shapes(batch, exponent.shape)
    except ValueError:
        raise ValueError(f"n must broadcast with the directions, got n of shape {exponent.shape} and directions "
                         f"of shape {batch} (without their last axis of 3)") from None
    return nrm, light, view


def brdf(
    normal: Any, to_light: Any, to_viewer: Any, n: Any, method: str = "exact", *,
    specular: Any = 0.04, diffuse: Any = 0.0, drop_in: bool = False, **options: Any,
) -> np.ndarray:
    r"""The microfacet BRDF :math:`f_r = \rho_d/\pi + D F G / (4 (N\cdot L)(N\cdot V))` with the lobe as D.

    D is the lobe normalised as a microfacet distribution
    (:func:`~cubicbrdf.physical.normalization`), F Schlick's Fresnel, G
    Cook-Torrance's V-cavity term; see :mod:`cubicbrdf.physical.microfacet`
    for the formulas and conventions.

    Parameters
    ----------
    normal, to_light, to_viewer : array_like, shape (..., 3)
        Directions away from the surface, normalised here, broadcast
        together (bad directions: ValueError naming the argument).
    n : float or array_like
        Specular exponent(s), finite and >= 1; broadcasts with the directions.
    method : str, default "exact"
        A registered lobe model (``MODEL`` or ``MODEL:FORM``).
    specular : float or RGB, default 0.04
        Fresnel reflectance at normal incidence F0, in [0, 1].
    diffuse : float or RGB, default 0
        Lambertian albedo, in [0, 1].
    drop_in : bool, default False
        Use Blinn-Phong's :math:`c_n = (n + 2)/(2\pi)` instead of the lobe's own.
    **options
        The lobe's options (``k``, ``form``).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        :math:`f_r` in 1/sr, without the cosine :math:`N\cdot L`; 0 where the
        light or the viewer is below the surface. The directions' dtype
        (float32 stays float32).

    Examples
    --------
    >>> import numpy as np
    >>> f = brdf([0, 0, 1], [0, 0, 1], [0, 0, 1], 25.0, specular=1.0)
    >>> bool(np.allclose(f, 27 / (8 * np.pi)))
    True
    >>> brdf([0, 0, 1], [0, 0, -1], [0, 0, 1], 25.0, diffuse=0.5)  # light below the surface
    array([0., 0., 0.])
    """
    nrm, light, view = _directions(normal, to_light, to_viewer, n)
    h = half_vector(light, view)
    dot = lambda a, b: np.sum(a * b, axis=-1)  # noqa: E731
    return brdf_from_cosines(dot(nrm, light), dot(nrm, view), dot(nrm, h), dot(view, h), n, method,
                             specular=specular, diffuse=diffuse, drop_in=drop_in, **options)


def phong_brdf(
    normal: Any, to_light: Any, to_viewer: Any, n: Any, method: str = "exact", *,
    specular: Any = 0.04, diffuse: Any = 0.0, drop_in: bool = False, **options: Any,
) -> np.ndarray:
    r"""The lobe of R.V as a BRDF lobe: Lafortune's modified Phong, :math:`f_r = \rho_d/\pi + \rho_s c_n \max(f(R\cdot V), 0)`.

    R is the mirror direction of L about N; :math:`c_n` the same normalisation
    as the microfacet D (:func:`~cubicbrdf.physical.normalization`): at
    normal incidence R.V is N.L, so the specular albedo is exactly
    :math:`\rho_s` (``specular``) there and below it elsewhere (part of the
    lobe falls below the horizon). No Fresnel, no shadowing. Conventions as
    :func:`brdf` (no cosine; 0 below the surface; the directions' dtype).

    References
    ----------
    E. P. Lafortune, Y. D. Willems, "Using the modified Phong reflectance
    model for physically based rendering", report CW197, KU Leuven, 1994.

    Examples
    --------
    >>> import numpy as np
    >>> f = phong_brdf([0, 0, 1], [0.6, 0, 0.8], [-0.6, 0, 0.8], 25.0, specular=1.0)  # V on R
    >>> bool(np.allclose(f, 27 / (2 * np.pi)))
    True
    """
    nrm, light, view = _directions(normal, to_light, to_viewer, n)
    rho_s, rho = reflectance(specular, "specular"), reflectance(diffuse, "diffuse")
    nl, nv = np.sum(nrm * light, axis=-1), np.sum(nrm * view, axis=-1)
    rv = np.sum((2 * nl[..., None] * nrm - light) * view, axis=-1)
    dtype = rv.dtype
    d = distribution(rv, n, method, drop_in=drop_in, **options)  # c_n max(f(R.V), 0)
    out = d[..., None] * rho_s.astype(dtype) + (rho / np.pi).astype(dtype)
    return np.where(((nl > 0) & (nv > 0))[..., None], out, 0).astype(dtype, copy=False)
