r"""Mitsuba 3 BSDF plugin ``"cubicbrdf"``: every lobe model as a microfacet BRDF (optional extra ``cubicbrdf[mitsuba]``).

After ``mi.set_variant(...)`` call :func:`register` once (again after
switching variants); then::

    {"type": "cubicbrdf", "method": "combined", "n": 100.0,
     "specular_reflectance": {"type": "rgb", "value": [0.9, 0.9, 0.9]},
     "diffuse_reflectance": 0.2}

==========================  ===================  ===================================================
parameter                   type                 meaning
==========================  ===================  ===================================================
``method``                  string               a registered lobe model, ``MODEL`` or ``MODEL:FORM``
                                                 (default ``"exact"``)
``k``                       float                power_k's option (only for ``power_k``)
``n``                       float or texture     specular exponent, >= 1 (default 100); a texture
                                                 (``bitmap`` with ``raw``) gives n per point (a value
                                                 below 1 there is an error when it is evaluated)
``specular_reflectance``    float/rgb/texture    Schlick's F0 (default 0.04)
``diffuse_reflectance``     float/rgb/texture    Lambertian albedo (default 0)
``drop_in``                 boolean              Blinn-Phong's c_n = (n + 2)/(2 pi) instead of the lobe's own
``cosine``                  string               ``"blinn"`` (default): the microfacet BRDF of N.H;
                                                 ``"phong"``: the lobe of R.V (``physical.phong_brdf``)
==========================  ===================  ===================================================

A float reflectance outside [0, 1] (or NaN) is an error when the scene
loads; rgb values and textures are clipped to [0, 1] where they are
evaluated (per point).

The BSDF is :class:`cubicbrdf.physical.LocalBSDF` (the BRDF of
:func:`cubicbrdf.brdf`; sampling with
:func:`cubicbrdf.sample_half_vector`): component 0 the glossy lobe,
component 1 the diffuse one, front side only. ``eval`` includes the cosine
(Mitsuba's convention), ``sample`` returns eval / pdf.

How it runs: the plugin hands Mitsuba's directions to the package's numpy
functions -- the one definition of every lobe -- and the results back. In
``scalar_rgb`` that is one call per sample (slow: Python per sample). In the
JIT variants (``llvm_ad_rgb``) a call takes a whole wavefront, which needs
Dr.Jit's symbolic calls and loops off: render inside :func:`wavefront`
(``with wavefront(): mi.render(scene)``); in symbolic mode the plugin raises
a RuntimeError saying so. Not differentiable (the values cross numpy).

Dr.Jit's LLVM backend needs a libLLVM it can use: on Debian 12 with AVX-512
CPUs, libllvm19 (``apt install libllvm19``) named by the environment
variable ``DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1``
before the backend starts; this module reads no environment variable (the
``cubicbrdf`` CLI and the test suite set it; see :data:`LIBLLVM_HINT`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

import numpy as np

from .._optional import require
from ..lobes import resolve_model
from ..physical.bsdf import LocalBSDF

mi = require("mitsuba", extra="mitsuba", feature="cubicbrdf.integrations.mitsuba")
dr = require("drjit", extra="mitsuba", feature="cubicbrdf.integrations.mitsuba")

__all__ = ["LIBLLVM_HINT", "PLUGIN", "register", "set_exponent_function", "wavefront"]

PLUGIN = "cubicbrdf"
"""The name the BSDF is registered under."""

LIBLLVM_HINT = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
"""Debian 12's libllvm19, the libLLVM Dr.Jit's LLVM backend works with on these CPUs."""

_SYMBOLIC = ("SymbolicCalls", "SymbolicLoops", "SymbolicConditionals")


@contextlib.contextmanager
def wavefront() -> Iterator[None]:
    """Run Dr.Jit in wavefront mode (symbolic calls, loops, conditionals off) inside the block.

    The plugin needs it in JIT variants; the flags are restored afterwards.
    A no-op in scalar variants.

    Examples
    --------
    >>> with wavefront():
    ...     pass
    """
    with contextlib.ExitStack() as stack:
        for name in _SYMBOLIC:
            stack.enter_context(dr.scoped_set_flag(getattr(dr.JitFlag, name), False))
        yield


def _jit() -> bool:
    return bool(dr.is_jit_v(mi.Float))


def _to_numpy(value: Any, width: int) -> np.ndarray:
    """A Mitsuba scalar or JIT array as float64 numpy, broadcast to ``width`` samples."""
    if _jit():
        try:
            arr = np.asarray(value.numpy(), dtype=np.float64) if hasattr(value, "numpy") else np.asarray(value)
        except RuntimeError as exc:
            raise RuntimeError(
                "the cubicbrdf BSDF evaluates through numpy and needs Dr.Jit's wavefront mode in JIT variants: "
                "render inside cubicbrdf.integrations.mitsuba.wavefront()") from exc
        return np.broadcast_to(arr.astype(np.float64), (width,)) if arr.size in (1, width) else arr
    return np.asarray(float(value), dtype=np.float64)


def _vector(v: Any, width: int) -> np.ndarray:
    return np.stack([_to_numpy(v.x, width), _to_numpy(v.y, width), _to_numpy(v.z, width)], axis=-1)


def _width(*values: Any) -> int:
    return max(dr.width(v) for v in values) if _jit() else 1


def _float(arr: np.ndarray) -> Any:
    arr = np.nan_to_num(np.asarray(arr, dtype=np.float64), nan=0.0, posinf=0.0)
    return mi.Float(arr.astype(np.float32)) if _jit() else float(arr)


def _colour(arr: np.ndarray) -> Any:
    return mi.Color3f(_float(arr[..., 0]), _float(arr[..., 1]), _float(arr[..., 2]))


def _mask(active: Any, width: int) -> np.ndarray:
    if _jit():
        return np.broadcast_to(np.asarray(mi.Bool(active).numpy(), dtype=bool), (width,))
    return np.asarray(bool(active))


_CLASSES: dict[str, type] = {}


def _number(value: Any, name: str) -> float:
    """A float property, or an error naming it (float("abc") alone names nothing)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"cubicbrdf BSDF: {name} must be a number, got {value!r}")
    return float(value)


def _check_properties(props: Any) -> tuple[str, dict[str, float], bool, str]:
    """``(method, options, drop_in, cosine)`` of the plugin's properties; a bad one is an error naming it.

    Also checks a constant reflectance lies in [0, 1] (textures are clipped
    per point where they are evaluated).
    """
    method = props.get("method", "exact")
    options = {"k": _number(props["k"], "k")} if "k" in props.keys() else {}
    resolve_model(method, options)  # errors name the method and options
    drop_in = props.get("drop_in", False)
    if not isinstance(drop_in, bool):  # bool("no") is True
        raise TypeError(f"cubicbrdf BSDF: drop_in must be a boolean, got {drop_in!r}")
    for name in ("specular_reflectance", "diffuse_reflectance"):
        value = props.get(name, 0.0)
        if isinstance(value, (int, float)) and not 0 <= value <= 1:  # NaN fails too
            raise ValueError(f"cubicbrdf BSDF: {name} must lie in [0, 1], got {value!r}")
    cosine = props.get("cosine", "blinn")
    if cosine not in ("blinn", "phong"):
        raise ValueError(f"cubicbrdf BSDF: cosine must be 'blinn' or 'phong', got {cosine!r}")
    return method, options, drop_in, cosine


def _constant_exponent(value: Any, local: LocalBSDF) -> float:
    """A constant ``n`` property, checked (finite, >= 1), with ``local``'s c_n computed once, at load time."""
    n = _number(value, "n")
    if not (np.isfinite(n) and n >= 1):
        raise ValueError(f"cubicbrdf BSDF: n must be a finite real number >= 1, got {n!r}")
    local.scale(n)  # raises here, while the scene loads, for an n the lobe's c_n cannot take
    return n


def _component_flags(spatially_varying: bool) -> list[Any]:
    """Mitsuba's flags of the two components: 0 the glossy lobe, 1 the diffuse one, front side only."""
    glossy = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide
    diffuse = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
    if spatially_varying:
        glossy = glossy | mi.BSDFFlags.SpatiallyVarying
    return [glossy, diffuse]


def _exponents(bsdf: Any, si: Any, width: int, active: Any) -> Any:
    """n at the shading points ``si``: from :func:`set_exponent_function`'s function, the constant or the texture.

    A texture value below 1 at an active point is an error (a texture of n
    is not clamped); the function's non-finite or < 1 values are points
    that are no surface (inactive lanes) and become 1.
    """
    function = getattr(bsdf, "n_function", None)
    if function is not None:
        uv = np.stack([_to_numpy(si.uv.x, width), _to_numpy(si.uv.y, width)], axis=-1)
        n = np.asarray(function(uv, _vector(si.n, width)), dtype=np.float64)
        return np.where(np.isfinite(n) & (n >= 1), n, 1.0)
    if bsdf.n_texture is None:
        return bsdf.n_value
    raw = _to_numpy(bsdf.n_texture.eval_1(si, active), width)
    bad = _mask(active, width) & ~(raw >= 1 - 1e-6)  # NaN too; inactive lanes may hold anything
    if np.any(bad):
        raise ValueError(f"cubicbrdf BSDF: the n texture gives n = {float(raw[bad].flat[0])!r} at a "
                         f"shading point; n must be >= 1 (a texture of n is not clamped)")
    return np.maximum(raw, 1.0)  # the texture filter's float32 rounding just below n = 1


def _sample_record(wo: np.ndarray, pdf: np.ndarray, specular: np.ndarray, width: int) -> Any:
    """Mitsuba's ``BSDFSample3f`` for ``width`` sampled directions, with the component each one chose."""
    bs = dr.zeros(mi.BSDFSample3f, width) if _jit() else mi.BSDFSample3f()
    bs.wo = mi.Vector3f(_float(wo[..., 0]), _float(wo[..., 1]), _float(wo[..., 2]))
    bs.pdf = _float(pdf)
    bs.eta = 1.0
    glossy, diffuse = int(mi.BSDFFlags.GlossyReflection), int(mi.BSDFFlags.DiffuseReflection)
    kinds = np.where(specular, glossy, diffuse).astype(np.uint32)
    component = np.where(specular, 0, 1).astype(np.uint32)
    if _jit():
        bs.sampled_type, bs.sampled_component = mi.UInt32(kinds), mi.UInt32(component)
    else:
        bs.sampled_type, bs.sampled_component = int(kinds), int(component)
    return bs


def _bsdf_class() -> type:
    """The plugin class for the current variant (mi.BSDF is per variant)."""
    variant = mi.variant()
    if variant in _CLASSES:
        return _CLASSES[variant]

    class CubicbrdfBSDF(mi.BSDF):
        """Mitsuba BSDF around :class:`cubicbrdf.physical.LocalBSDF` (module docstring)."""

        def __init__(self, props: Any) -> None:
            mi.BSDF.__init__(self, props)
            self.method, options, drop_in, cosine = _check_properties(props)
            self.local = LocalBSDF(self.method, options, drop_in, cosine)
            n = props.get("n", 100.0)
            if isinstance(n, mi.Texture):
                self.n_texture, self.n_value = n, None
            else:
                self.n_texture, self.n_value = None, _constant_exponent(n, self.local)
            self.specular = props.get_texture("specular_reflectance", 0.04)
            self.diffuse = props.get_texture("diffuse_reflectance", 0.0)
            self.m_components = _component_flags(self.n_texture is not None
                                                 or not isinstance(self.specular, mi.Texture))
            self.m_flags = self.m_components[0] | self.m_components[1]

        # -- helpers ------------------------------------------------------------------------------
        def _inputs(self, ctx, si, width, active):
            n = _exponents(self, si, width, active)
            spec = self.specular.eval(si, active)
            diff = self.diffuse.eval(si, active)
            f0 = np.clip(_vector(_as_xyz(spec), width), 0, 1)
            rho = np.clip(_vector(_as_xyz(diff), width), 0, 1)
            parts = (bool(ctx.is_enabled(mi.BSDFFlags.GlossyReflection, 0)),
                     bool(ctx.is_enabled(mi.BSDFFlags.DiffuseReflection, 1)))
            return n, f0, rho, parts

        # -- the interface ------------------------------------------------------------------------
        def eval(self, ctx, si, wo, active=True):
            width = _width(si.wi, wo)
            n, f0, rho, parts = self._inputs(ctx, si, width, active)
            value = self.local.eval(_vector(si.wi, width), _vector(wo, width), n, f0, rho, parts)
            return _colour(value * _mask(active, width)[..., None])

        def pdf(self, ctx, si, wo, active=True):
            width = _width(si.wi, wo)
            n, f0, rho, parts = self._inputs(ctx, si, width, active)
            value = self.local.pdf(_vector(si.wi, width), _vector(wo, width), n, f0, rho, parts)
            return _float(value * _mask(active, width))

        def eval_pdf(self, ctx, si, wo, active=True):
            width = _width(si.wi, wo)
            n, f0, rho, parts = self._inputs(ctx, si, width, active)
            wi, wo_np, mask = _vector(si.wi, width), _vector(wo, width), _mask(active, width)
            value = self.local.eval(wi, wo_np, n, f0, rho, parts) * mask[..., None]
            pdf = self.local.pdf(wi, wo_np, n, f0, rho, parts) * mask
            return _colour(value), _float(pdf)

        def sample(self, ctx, si, sample1, sample2, active=True):
            width = _width(si.wi, sample1, sample2)
            n, f0, rho, parts = self._inputs(ctx, si, width, active)
            u = [np.clip(_to_numpy(s, width), 0, np.nextafter(1.0, 0)) for s in (sample1, sample2.x, sample2.y)]
            wo, pdf, weight, specular = self.local.sample(_vector(si.wi, width), *u, n, f0, rho, parts)
            mask = _mask(active, width) & (pdf > 0)
            return _sample_record(wo, pdf * mask, specular, width), _colour(weight * mask[..., None])

        def traverse(self, callback):
            pass

        def to_string(self):
            n = "texture" if self.n_texture is not None else f"{self.n_value:g}"
            return (f"CubicbrdfBSDF[method={self.method!r}, n={n}, drop_in={self.local.drop_in}, "
                    f"cosine={self.local.cosine!r}]")

    _CLASSES[variant] = CubicbrdfBSDF
    return CubicbrdfBSDF


class _XYZ:
    """A colour's three channels as .x/.y/.z (Mitsuba's Color3f indexes them by [0], [1], [2])."""

    def __init__(self, colour: Any) -> None:
        self.x, self.y, self.z = colour[0], colour[1], colour[2]


def _as_xyz(colour: Any) -> _XYZ:
    return _XYZ(colour)


def set_exponent_function(bsdf: Any, function: Any) -> None:
    """Give a loaded ``cubicbrdf`` BSDF its exponent per shading point from ``function(uv, normal) -> n``.

    ``uv`` (..., 2) are the surface's texture coordinates and ``normal`` (..., 3)
    its world-space normal, as numpy arrays; the result must be >= 1. This is
    how :func:`cubicbrdf.render.mitsuba_backend.render_mitsuba` follows an exponent
    map exactly as the package's renderers sample it (c_n per point from
    :func:`cubicbrdf.physical.scale_interpolated`).
    """
    if not hasattr(bsdf, "local") or not isinstance(bsdf.local, LocalBSDF):
        raise TypeError(f"bsdf must be a loaded cubicbrdf BSDF, got {type(bsdf).__name__}")
    if not callable(function):
        raise TypeError(f"function must be callable, got {type(function).__name__}")
    bsdf.n_function = function


def register() -> type:
    """Register the ``"cubicbrdf"`` BSDF for the current Mitsuba variant; returns its class.

    Examples
    --------
    >>> import mitsuba as mi
    >>> mi.set_variant("scalar_rgb")
    >>> _ = register()
    >>> bsdf = mi.load_dict({"type": "cubicbrdf", "method": "combined", "n": 25.0})
    >>> si = mi.SurfaceInteraction3f(); si.wi = mi.Vector3f(0, 0, 1)
    >>> value = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(0, 0, 1))
    >>> import cubicbrdf, numpy as np
    >>> bool(np.isclose(value[0], cubicbrdf.brdf([0, 0, 1], [0, 0, 1], [0, 0, 1], 25.0, "combined")[0], rtol=1e-5))
    True
    """
    cls = _bsdf_class()
    mi.register_bsdf(PLUGIN, lambda props: cls(props))
    return cls
