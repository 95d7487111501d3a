r"""Scene description: camera, lights, objects with materials; built-in scenes; scene files.

A :class:`Scene` is plain, immutable data that both renderers read (the GL
renderer in :mod:`cubicbrdf.render.gl`, the numpy ray-caster in
:mod:`cubicbrdf.render.cpu`). World space is right-handed with y up. Each
object is shaded with the paper's illumination model (see
:mod:`cubicbrdf.shading`), summed over the lights:

.. math::

    I = I_a k_a C_d + \sum_l I_l \left( k_d C_d \max(N \cdot L_l, 0)
        + k_s C_s f(x_l) \right),

:math:`x_l = N \cdot H_l` (Blinn) or :math:`R_l \cdot V` (Phong), f the
object's lobe model; the specular term is zero where the light or the viewer
is below the surface. Point lights have no distance fall-off (:math:`I_l` is
constant, as in the paper); directional lights are given by the direction
*towards* the light. There are no shadows and no inter-reflections.

Built-in scenes (:data:`SCENES`): ``default`` -- four spheres of exponents 16
to 1024, a sphere whose gloss varies in stripes (an exponent map), a torus
(Phong cosine) and the Utah teapot on a ground plane under three lights; ``spheres`` -- analytic spheres only, for checking the GL
renderer against the CPU ray-caster.

Scene files (TOML or JSON, :func:`load_scene_file`) are documented in
``docs/rendering.md`` with an example in ``examples/scene.toml``.

Public objects: :class:`Camera`, :class:`Light`, :class:`Material`,
:class:`Sphere`, :class:`SceneObject`, :class:`Scene`, :data:`SCENES`,
:data:`MAX_LIGHTS`, :data:`MAX_SIZE`, :data:`MAX_SCENE_FILE_BYTES`, :func:`builtin_scene`,
:func:`load_scene`, :func:`load_scene_file`, :func:`scene_from_mapping`,
:func:`check_size` and :func:`estimate_frame_bytes` (from :mod:`cubicbrdf.render.limits`).
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from .._checks import as_exponent, check_choice
from ..geometry import COSINES
from ..lobes import parse_model_name, resolve_model
from .exponent_maps import PATTERNS, ExponentMap, load_exponent_map, pattern_map, spherical_projection_uv
from .meshes import Mesh, load_mesh_file, plane_mesh, teapot_mesh, torus_mesh
from .limits import MAX_LIGHT_INTENSITY, MAX_SIZE, check_size, estimate_frame_bytes  # noqa: F401 - re-exported
from .tonemap import DEFAULT_TONEMAP, TONEMAPS, check_exposure

__all__ = [
    "LIGHT_KINDS",
    "MAX_LIGHTS",
    "MAX_SCENE_FILE_BYTES",
    "MAX_SIZE",
    "SCENES",
    "SCENE_FILE_SUFFIXES",
    "SHADINGS",
    "Camera",
    "Light",
    "Material",
    "Scene",
    "SceneObject",
    "Sphere",
    "builtin_scene",
    "check_size",
    "estimate_frame_bytes",
    "load_scene",
    "load_scene_file",
    "scene_from_mapping",
]

MAX_LIGHTS = 64
LIGHT_KINDS = ("point", "directional")
SHADINGS = ("paper", "physical")
"""Shading modes: ``paper``, the paper's illumination model (module docstring); ``physical``, the microfacet
BRDF of :func:`cubicbrdf.brdf` with the lobe normalised as D, rho_d = k_d C_d and F0 = k_s C_s (clipped to
[0, 1]), point lights with inverse-square fall-off (intensity / distance^2), directional lights giving their
intensity as irradiance, no ambient term, linear output. A material with cosine ``phong`` is
:func:`cubicbrdf.physical.phong_brdf` instead (the lobe of R.V, rho_d/pi + rho_s c_n max(f(R.V), 0))."""
SCENES = ("default", "spheres")
SCENE_FILE_SUFFIXES = (".toml", ".json")
#: Largest scene file read (a scene file is a page of text; mesh data lives in mesh files).
MAX_SCENE_FILE_BYTES = 16 * 2**20


# -- small validators ------------------------------------------------------------------------------


def _show(value: Any) -> str:
    """A short repr for messages: huge integers by their length, long reprs cut."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 100:
        return f"a {len(str(abs(value)))}-digit integer"
    if isinstance(value, (list, tuple)) and any(isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > 100
                                                for v in value):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _vec3(value: Any, name: str) -> tuple[float, float, float]:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except OverflowError:
        raise ValueError(f"{name} must be three finite numbers, got {_show(value)}") from None
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be three numbers, got {_show(value)}") from None
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be three finite numbers, got {_show(value)}")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def _colour(value: Any, name: str) -> tuple[float, float, float]:
    """An RGB triple or one grey value, finite and non-negative."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = (value,) * 3
    rgb = _vec3(value, name)
    if min(rgb) < 0:
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return rgb


def _number(value: Any, name: str, low: float = 0.0, high: float = math.inf, low_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {_show(value)}")
    try:
        v = float(value)
    except OverflowError:  # an integer beyond float64
        v = math.inf
    if not math.isfinite(v) or v < low or v > high or (low_open and v == low):
        rng = f"{'>' if low_open else '>='} {low:g}" + (f" and <= {high:g}" if high < math.inf else "")
        raise ValueError(f"{name} must be finite and {rng}, got {_show(value)}")
    return v


def _show_rgb(rgb: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in rgb) + ")"


def _check_radiance(value: float, name: str, shown: str, per_channel: bool = True) -> None:
    """Refuse an intensity above :data:`~cubicbrdf.render.limits.MAX_LIGHT_INTENSITY` (per channel)."""
    if value > MAX_LIGHT_INTENSITY:
        where = " in every channel" if per_channel else ""
        raise ValueError(f"{name} must be <= {MAX_LIGHT_INTENSITY:g}{where} (MAX_LIGHT_INTENSITY: "
                         f"the renderers' float32 radiance stays finite), got {shown}")


def _integer(value: Any, name: str, low: int, high: int) -> int:
    """An integer in [low, high]; floats (2.5 and 2.0 alike) and bools are refused, not truncated."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {_show(value)}")
    if not low <= value <= high:
        raise ValueError(f"{name} must be >= {low} and <= {high}, got {_show(value)}")
    return int(value)


def _unit(v: Sequence[float], name: str) -> np.ndarray:
    arr = np.asarray(v, dtype=np.float64)
    length = float(np.linalg.norm(arr))
    if length == 0:
        raise ValueError(f"{name} must not be the zero vector")
    return arr / length


# -- scene parts -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Material:
    """Surface parameters of the illumination model for one object.

    Attributes
    ----------
    model : str
        Lobe method (:data:`cubicbrdf.LOBE_METHODS`), normalised.
    n : float
        Specular exponent, finite and >= 1.
    cosine : {"blinn", "phong"}
        N.H or R.V.
    k_a, k_d, k_s : float
        Ambient, diffuse and specular coefficients (>= 0).
    diffuse_color, specular_color : tuple of 3 floats
        Linear RGB :math:`C_d`, :math:`C_s`.
    options : dict
        Lobe options as for :func:`cubicbrdf.lobe` (``k``, ``form``).

    Examples
    --------
    >>> Material(model="Schlick", n=25).model
    'schlick'
    >>> Material(model="combined", options={"form": "monomial"}).label
    'combined:monomial'
    """

    model: str = "combined"
    n: float = 32.0
    cosine: str = "blinn"
    k_a: float = 0.1
    k_d: float = 0.6
    k_s: float = 0.4
    diffuse_color: tuple[float, float, float] = (0.8, 0.8, 0.8)
    specular_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    options: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        name, named = parse_model_name(self.model, what="method")  # "combined:monomial" sets the form
        model, _ = resolve_model(self.model, self.options)  # unknown options are errors, here already
        options = {**dict(self.options), **named}
        n = as_exponent(self.n)
        if n.ndim:
            raise TypeError(f"material n must be a single number, got an array of shape {n.shape}")
        set_ = object.__setattr__
        set_(self, "model", model.name)
        set_(self, "n", float(n))
        set_(self, "cosine", check_choice(self.cosine, COSINES, what="cosine"))
        for name in ("k_a", "k_d", "k_s"):
            set_(self, name, _number(getattr(self, name), name))
        set_(self, "diffuse_color", _colour(self.diffuse_color, "diffuse_color"))
        set_(self, "specular_color", _colour(self.specular_color, "specular_color"))
        set_(self, "options", options)

    @property
    def label(self) -> str:
        """``model`` plus ``:form`` for a non-default form, ``(k=..)`` for power_k's k."""
        text = self.model
        if self.options.get("form", "stable") != "stable":
            text += f":{self.options['form']}"
        if "k" in self.options:
            text += f"(k={float(self.options['k']):g})"
        return text


@dataclass(frozen=True)
class Light:
    """A point light (``vector`` = position) or directional light (``vector`` = direction to it).

    Examples
    --------
    >>> Light("directional", (0, 2, 0)).vector
    (0.0, 1.0, 0.0)
    >>> Light("point", (1, 2, 3), color=(1, 0.5, 0.5), intensity=2).radiance
    (2.0, 1.0, 1.0)
    """

    kind: str
    vector: tuple[float, float, float]
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    """Finite, >= 0, and with ``color`` at most :data:`~cubicbrdf.render.limits.MAX_LIGHT_INTENSITY`
    (1e9) in every channel: ValueError naming it beyond."""

    def __post_init__(self) -> None:
        kind = check_choice(self.kind, LIGHT_KINDS, what="light type")
        vec = _vec3(self.vector, "light position" if kind == "point" else "light direction")
        if kind == "directional":
            vec = tuple(float(v) for v in _unit(vec, "light direction"))
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "vector", vec)
        object.__setattr__(self, "color", _colour(self.color, "light color"))
        object.__setattr__(self, "intensity", _number(self.intensity, "light intensity"))
        _check_radiance(self.intensity, "light intensity", f"{self.intensity:g}", per_channel=False)
        _check_radiance(max(self.radiance), "light color x intensity",
                        f"{_show_rgb(self.color)} x {self.intensity:g}")

    @property
    def radiance(self) -> tuple[float, float, float]:
        """:math:`I_l` per channel: colour times intensity."""
        return tuple(c * self.intensity for c in self.color)


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: look-at and vertical field of view.

    Pixel ``(row, col)`` of a ``width x height`` image (row 0 at the top)
    sees along the ray through its centre,

    .. math::

        d = \\mathrm{normalize}(F + a\\,t\\,\\xi R + t\\,\\eta U), \\quad
        \\xi = \\frac{2(col + \\tfrac12)}{w} - 1, \\;
        \\eta = 1 - \\frac{2(row + \\tfrac12)}{h},

    with :math:`t = \\tan(\\mathrm{fov}/2)`, :math:`a = w/h` and the camera
    basis :math:`R, U, F` (right, up, forward); the GL projection matrix
    is the same perspective map.

    Examples
    --------
    >>> cam = Camera(eye=(0, 0, 5), target=(0, 0, 0))
    >>> cam.ray_directions(3, 3)[1, 1].tolist()
    [0.0, 0.0, -1.0]
    """

    eye: tuple[float, float, float] = (0.0, 0.0, 5.0)
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov: float = 40.0
    near: float = 0.05
    far: float = 100.0

    def __post_init__(self) -> None:
        for name in ("eye", "target", "up"):
            object.__setattr__(self, name, _vec3(getattr(self, name), f"camera {name}"))
        object.__setattr__(self, "fov", _number(self.fov, "camera fov", 1.0, 179.0))
        near = _number(self.near, "camera near", 0.0, low_open=True)
        far = _number(self.far, "camera far", near, low_open=True)
        object.__setattr__(self, "near", near)
        object.__setattr__(self, "far", far)
        self.basis()  # eye == target or up parallel to the view direction: errors now

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Right, up and forward unit vectors (float64)."""
        forward = np.subtract(self.target, self.eye)
        if not np.any(forward):
            raise ValueError("camera eye and target must differ")
        forward = forward / np.linalg.norm(forward)
        right = np.cross(forward, _unit(self.up, "camera up"))
        if np.linalg.norm(right) < 1e-9:
            raise ValueError(f"camera up {self.up} must not be parallel to the view direction")
        right /= np.linalg.norm(right)
        return right, np.cross(right, forward), forward

    def view_matrix(self) -> np.ndarray:
        """World -> camera (OpenGL convention: the camera looks down -z), 4x4 float64."""
        r, u, f = self.basis()
        eye = np.asarray(self.eye)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = r, u, -f
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """OpenGL perspective matrix for width/height ``aspect``, 4x4 float64."""
        t = 1.0 / math.tan(math.radians(self.fov) / 2)
        n, f = self.near, self.far
        return np.array([[t / aspect, 0, 0, 0], [0, t, 0, 0], [0, 0, (f + n) / (n - f), 2 * f * n / (n - f)], [0, 0, -1, 0]])

    def ray_directions(self, width: int, height: int) -> np.ndarray:
        """Unit view-ray directions through the pixel centres, shape (height, width, 3), float64."""
        r, u, f = self.basis()
        t = math.tan(math.radians(self.fov) / 2)
        xi = (2 * (np.arange(width) + 0.5) / width - 1) * t * width / height
        eta = (1 - 2 * (np.arange(height) + 0.5) / height) * t
        d = f + xi[None, :, None] * r + eta[:, None, None] * u
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def orbit(self, degrees: float) -> Camera:
        """The camera turned by ``degrees`` about the line through the target along ``up`` (a turntable)."""
        axis = _unit(self.up, "camera up")
        a = math.radians(degrees)
        v = np.subtract(self.eye, self.target)
        rotated = v * math.cos(a) + np.cross(axis, v) * math.sin(a) + axis * np.dot(axis, v) * (1 - math.cos(a))
        return replace(self, eye=tuple(float(c) for c in np.add(self.target, rotated)))


@dataclass(frozen=True)
class Sphere:
    """An analytic sphere (ray-cast exactly by both renderers).

    Examples
    --------
    >>> Sphere((0, 1, 0), 0.5).radius
    0.5
    """

    center: tuple[float, float, float]
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vec3(self.center, "sphere center"))
        object.__setattr__(self, "radius", _number(self.radius, "sphere radius", 0.0, low_open=True))


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One object: an analytic :class:`Sphere` or a world-space :class:`~cubicbrdf.render.meshes.Mesh`, its
    material and, optionally, an exponent map.

    With an ``exponent_map`` (:class:`~cubicbrdf.render.exponent_maps.ExponentMap`)
    the exponent comes from the map at each surface point, and the
    material's ``n`` is not used. A mesh without texture coordinates gets
    the fallback :func:`~cubicbrdf.render.exponent_maps.spherical_projection_uv`
    here.

    Examples
    --------
    >>> from cubicbrdf.render.exponent_maps import pattern_map
    >>> obj = SceneObject("ball", Sphere((0, 0, 0), 1), Material("combined"), pattern_map("checker"))
    >>> obj.mapped
    True
    """

    name: str
    shape: Sphere | Mesh
    material: Material = field(default_factory=Material)
    exponent_map: ExponentMap | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.shape, (Sphere, Mesh)):
            raise TypeError(f"object {self.name!r}: shape must be a Sphere or a Mesh, got {type(self.shape).__name__}")
        if not isinstance(self.material, Material):
            raise TypeError(f"object {self.name!r}: material must be a Material, got {type(self.material).__name__}")
        if self.exponent_map is not None:
            if not isinstance(self.exponent_map, ExponentMap):
                raise TypeError(f"object {self.name!r}: exponent_map must be an ExponentMap, got "
                                f"{type(self.exponent_map).__name__}")
            if isinstance(self.shape, Mesh) and self.shape.uvs is None:
                object.__setattr__(self, "shape", self.shape.with_uvs(spherical_projection_uv(self.shape.positions)))

    @property
    def mapped(self) -> bool:
        """Whether the exponent comes from an exponent map."""
        return self.exponent_map is not None


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything a renderer needs: camera, lights, objects and how to display the result.

    Attributes
    ----------
    camera : Camera
    lights : tuple of Light
        At most :data:`MAX_LIGHTS`.
    objects : tuple of SceneObject
        At least one.
    background : RGB
        Linear colour where no object is hit.
    ambient : RGB
        Ambient intensity :math:`I_a`.
    tonemap, exposure
        How the linear image becomes a PNG (:mod:`cubicbrdf.render.tonemap`).
    shading : {"paper", "physical"}
        The shading mode (:data:`SHADINGS`), ``paper`` by default.
    name : str
    """

    camera: Camera
    lights: tuple[Light, ...]
    objects: tuple[SceneObject, ...]
    background: tuple[float, float, float] = (0.02, 0.02, 0.025)
    ambient: tuple[float, float, float] = (1.0, 1.0, 1.0)
    tonemap: str = DEFAULT_TONEMAP
    exposure: float = 0.0
    name: str = "scene"
    shading: str = "paper"

    def __post_init__(self) -> None:
        if not isinstance(self.camera, Camera):
            raise TypeError(f"camera must be a Camera, got {type(self.camera).__name__}")
        lights, objects = tuple(self.lights), tuple(self.objects)
        if len(lights) > MAX_LIGHTS:
            raise ValueError(f"a scene has at most {MAX_LIGHTS} lights, got {len(lights)}")
        if not objects:
            raise ValueError("a scene needs at least one object")
        for light in lights:
            if not isinstance(light, Light):
                raise TypeError(f"lights must be Light objects, got {type(light).__name__}")
        for obj in objects:
            if not isinstance(obj, SceneObject):
                raise TypeError(f"objects must be SceneObject objects, got {type(obj).__name__}")
        object.__setattr__(self, "lights", lights)
        object.__setattr__(self, "objects", objects)
        object.__setattr__(self, "background", _colour(self.background, "background"))
        object.__setattr__(self, "ambient", _colour(self.ambient, "ambient"))
        _check_radiance(max(self.ambient), "ambient", _show_rgb(self.ambient))
        object.__setattr__(self, "tonemap", check_choice(self.tonemap, TONEMAPS, what="tonemap"))
        object.__setattr__(self, "shading", check_choice(self.shading, SHADINGS, what="shading"))
        object.__setattr__(self, "exposure", check_exposure(self.exposure))

    def with_overrides(self, model: str | None = None, n: float | None = None, **options: Any) -> Scene:
        """This scene with every object's lobe model and/or exponent replaced.

        A new ``model`` drops the objects' own lobe options and takes
        ``options`` instead; ``n`` alone keeps each object's model. ``n``
        replaces the exponent of the objects *without* an exponent map only:
        a mapped object keeps its map (``render --n`` does the same).

        Examples
        --------
        >>> s = builtin_scene("spheres").with_overrides("schlick", 50)
        >>> {(o.material.model, o.material.n) for o in s.objects}
        {('schlick', 50.0)}
        """
        if model is None and n is None and not options:
            return self
        objects = []
        for obj in self.objects:
            changes: dict[str, Any] = {}
            if model is not None:
                changes.update(model=model, options=dict(options))
            elif options:
                raise TypeError("lobe options need a model to override with")
            if n is not None and not obj.mapped:
                changes["n"] = n
            objects.append(replace(obj, material=replace(obj.material, **changes)))
        return replace(self, objects=tuple(objects))

    def with_camera(self, camera: Camera) -> Scene:
        """This scene seen through another camera (lights and objects stay in place)."""
        return replace(self, camera=camera)


# -- built-in scenes ---------------------------------------------------------------------------------


def _rotation(degrees: Sequence[float]) -> np.ndarray:
    """4x4 rotation: about x, then y, then z (degrees), as scene files give ``rotate``."""
    ax, ay, az = (math.radians(float(d)) for d in degrees)
    cx, sx, cy, sy, cz, sz = math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay), math.cos(az), math.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    m = np.eye(4)
    m[:3, :3] = rz @ ry @ rx
    return m


def _transform(translate: Sequence[float] = (0, 0, 0), rotate: Sequence[float] = (0, 0, 0), scale: Any = 1.0) -> np.ndarray:
    """4x4 matrix: scale, then rotate, then translate."""
    s = np.eye(4)
    s[0, 0], s[1, 1], s[2, 2] = np.broadcast_to(np.asarray(scale, dtype=np.float64), (3,))
    t = np.eye(4)
    t[:3, 3] = translate
    return t @ _rotation(rotate) @ s


def _default_scene() -> Scene:
    white = (1.0, 1.0, 1.0)
    spheres = [
        SceneObject(f"sphere n={n:g}", Sphere((x, 0.34, 1.15), 0.34),
                    Material("combined", n, diffuse_color=colour, k_d=0.55, k_s=0.45))
        for x, n, colour in zip((-1.65, -0.55, 0.55, 1.65), (16.0, 64.0, 256.0, 1024.0),
                                ((0.10, 0.25, 0.75), (0.10, 0.55, 0.35), (0.70, 0.55, 0.10), (0.60, 0.10, 0.45)))
    ]
    teapot = teapot_mesh(segments=12, height=1.3).transformed(_transform((-0.25, 0.0, -0.55), (0, 20, 0)))
    torus = torus_mesh(0.5, 0.17, 96).transformed(_transform((2.05, 0.67, -0.75), (70, -35, 0)))
    ground = plane_mesh(40.0, 0.0)
    objects = [
        SceneObject("ground", ground, Material("combined", 24.0, k_a=0.1, k_d=0.5, k_s=0.2, diffuse_color=(0.2, 0.21, 0.23))),
        SceneObject("teapot", teapot, Material("combined", 64.0, k_d=0.6, k_s=0.4, diffuse_color=(0.72, 0.18, 0.12), specular_color=white)),
        SceneObject("torus", torus, Material("combined", 40.0, cosine="phong", k_d=0.55, k_s=0.45, diffuse_color=(0.85, 0.62, 0.2))),
        *spheres,
        # gloss varying across the surface: meridian stripes of gloss 0.2 (n = 6.1) and 0.85 (n = 2120)
        SceneObject("gloss-striped sphere", Sphere((-2.0, 0.55, -0.7), 0.55),
                    Material("combined", k_d=0.55, k_s=0.5, diffuse_color=(0.25, 0.3, 0.4)),
                    pattern_map("stripes", "gloss", low=0.2, high=0.85, count=8, direction="u")),
    ]
    lights = (
        Light("point", (-3.5, 5.0, 4.0), (1.0, 0.96, 0.9), 0.85),
        Light("directional", (0.7, 0.55, 0.9), (0.8, 0.88, 1.0), 0.35),
        Light("point", (3.0, 3.5, -3.5), (1.0, 1.0, 1.0), 0.55),
    )
    camera = Camera(eye=(0.0, 2.7, 5.3), target=(0.05, 0.4, 0.0), fov=34.0, near=0.1, far=60.0)
    return Scene(camera, lights, tuple(objects), background=(0.015, 0.017, 0.022), name="default")


def _spheres_scene() -> Scene:
    spheres = [
        SceneObject(f"sphere n={n:g}", Sphere((x, y, 0.0), r),
                    Material("combined", n, k_d=0.55, k_s=0.45, diffuse_color=colour))
        for (x, y, r), n, colour in zip(
            ((-1.6, 0.0, 0.42), (-0.55, 0.0, 0.42), (0.55, 0.0, 0.42), (1.6, 0.0, 0.42), (0.0, 1.05, 0.5)),
            (8.0, 32.0, 128.0, 512.0, 64.0),
            ((0.10, 0.25, 0.75), (0.10, 0.55, 0.35), (0.70, 0.55, 0.10), (0.60, 0.10, 0.45), (0.5, 0.5, 0.5)),
        )
    ]
    lights = (
        Light("point", (-2.5, 3.0, 4.0), (1.0, 0.97, 0.92), 0.8),
        Light("directional", (0.6, 0.35, 0.7), (0.85, 0.9, 1.0), 0.4),
    )
    camera = Camera(eye=(0.0, 0.45, 6.0), target=(0.0, 0.35, 0.0), fov=32.0, near=0.1, far=50.0)
    return Scene(camera, lights, tuple(spheres), background=(0.015, 0.017, 0.022), name="spheres")


_BUILTIN = {"default": _default_scene, "spheres": _spheres_scene}


def builtin_scene(name: str) -> Scene:
    """A built-in scene by name (:data:`SCENES`).

    Examples
    --------
    >>> [o.name for o in builtin_scene("spheres").objects][:2]
    ['sphere n=8', 'sphere n=32']
    """
    return _BUILTIN[check_choice(name, SCENES, what="scene")]()


# -- scene files ---------------------------------------------------------------------------------------

_TOP_KEYS = {"name", "camera", "lights", "objects", "background", "ambient", "tonemap", "exposure", "shading"}
_CAMERA_KEYS = {"eye", "target", "up", "fov", "near", "far"}
_LIGHT_KEYS = {"type", "position", "direction", "color", "intensity"}
_MATERIAL_KEYS = {"model", "n", "cosine", "k_a", "k_d", "k_s", "diffuse_color", "specular_color", "options"}
_MAP_FILE_KEYS = {"file", "convention", "channel"}
_MAP_PATTERN_KEYS = {"pattern", "convention", "low", "high", "count", "direction", "seed", "resolution"}
_SHAPE_KEYS = {
    "sphere": {"center", "radius"},
    "mesh": {"file", "translate", "rotate", "scale"},
    "teapot": {"height", "segments", "translate", "rotate", "scale"},
    "torus": {"major", "minor", "segments", "translate", "rotate", "scale"},
    "plane": {"size", "translate", "rotate", "scale"},
}


def _check_keys(where: str, table: Any, allowed: set[str], required: Sequence[str] = ()) -> Mapping[str, Any]:
    if not isinstance(table, Mapping):
        raise TypeError(f"{where} must be a table/object, got {type(table).__name__}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; allowed: {', '.join(sorted(allowed))}")
    for key in required:
        if key not in table:
            raise ValueError(f"{where}: missing key {key!r}")
    return table


def _prefixed(where: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    """Call ``fn`` and put ``where`` in front of a ValueError/TypeError message."""
    try:
        return fn(*args, **kwargs)
    except (ValueError, TypeError) as exc:
        raise _in_context(exc, where) from exc
    except OverflowError as exc:  # an integer too large for float64 that a validator did not catch
        raise ValueError(f"{where}: a number is too large ({exc})") from exc


def _in_context(exc: Exception, where: str) -> Exception:
    """``exc`` with ``where: `` in front of its message, of the same type where the type allows it."""
    message = f"{where}: {exc}"
    try:
        new = type(exc)(message)
    except Exception:  # exception types with other constructors (UnicodeDecodeError, ...)
        new = ValueError(message) if isinstance(exc, ValueError) else TypeError(message)
    return new if str(new) == message else ValueError(message)


def _object_from_mapping(where: str, doc: Mapping[str, Any], base_dir: Path,
                         progress: Callable[[str, int, int], None] | None = None) -> SceneObject:
    shape_name = doc.get("shape") if isinstance(doc, Mapping) else None
    if shape_name not in _SHAPE_KEYS:
        raise ValueError(f"{where}: shape must be one of {', '.join(map(repr, _SHAPE_KEYS))}, got {shape_name!r}")
    _check_keys(where, doc, {"name", "shape", "material", "exponent_map"} | _SHAPE_KEYS[shape_name],
                ("center", "radius") if shape_name == "sphere" else ("file",) if shape_name == "mesh" else ())
    name = str(doc.get("name", shape_name))
    mat_doc = _check_keys(f"{where}.material", doc.get("material", {}), _MATERIAL_KEYS)
    material = _prefixed(f"{where}.material", Material, **mat_doc)
    exponent_map = None
    if "exponent_map" in doc:
        if "n" in mat_doc:
            raise ValueError(f"{where}: material.n and exponent_map both give the exponent; keep one")
        exponent_map = _exponent_map_from_mapping(f"{where}.exponent_map", doc["exponent_map"], base_dir)
    if shape_name == "sphere":
        return SceneObject(name, _prefixed(where, Sphere, doc["center"], doc["radius"]), material, exponent_map)
    matrix = _prefixed(where, _transform, _vec3(doc.get("translate", (0, 0, 0)), "translate"),
                       _vec3(doc.get("rotate", (0, 0, 0)), "rotate"), _scale(doc.get("scale", 1.0)))
    if shape_name == "mesh":
        file = doc["file"]
        if not isinstance(file, str):
            raise TypeError(f"{where}.file must be a path string, got {_show(file)}")
        path = Path(file) if Path(file).is_absolute() else base_dir / file
        try:
            mesh = load_mesh_file(path, progress=progress)
        except (ValueError, FileNotFoundError) as exc:  # MeshFileError is a ValueError
            raise _in_context(exc, f"{where}.file") from exc
    elif shape_name == "teapot":
        segments = _prefixed(where, _integer, doc.get("segments", 12), "segments", 1, 512)
        height = _prefixed(where, _number, doc.get("height", 1.0), "height", 0.0, low_open=True)
        mesh = _prefixed(where, teapot_mesh, segments, height)
    elif shape_name == "torus":
        major = _prefixed(where, _number, doc.get("major", 1.0), "major", 0.0, low_open=True)
        minor = _prefixed(where, _number, doc.get("minor", 0.35), "minor", 0.0, low_open=True)
        segments = _prefixed(where, _integer, doc.get("segments", 96), "segments", 3, 4096)
        mesh = _prefixed(where, torus_mesh, major, minor, segments)
    else:
        mesh = _prefixed(where, plane_mesh, _prefixed(where, _number, doc.get("size", 10.0), "size", 0.0, low_open=True))
    return SceneObject(name, mesh.transformed(matrix), material, exponent_map)


def _exponent_map_from_mapping(where: str, doc: Any, base_dir: Path) -> ExponentMap:
    """``exponent_map = { file = "...", convention, channel }`` or ``{ pattern = "...", convention, ... }``."""
    if not isinstance(doc, Mapping):
        raise TypeError(f"{where} must be a table/object with 'file' or 'pattern', got {_show(doc)}")
    if ("file" in doc) == ("pattern" in doc):
        raise ValueError(f"{where}: give exactly one of 'file' (a PNG) and 'pattern' ({', '.join(PATTERNS)})")
    convention = doc.get("convention", "alpha")
    if "file" in doc:
        _check_keys(where, doc, _MAP_FILE_KEYS)
        file = doc["file"]
        if not isinstance(file, str):
            raise TypeError(f"{where}.file must be a path string, got {_show(file)}")
        channel = doc.get("channel")
        if channel is not None and not isinstance(channel, str):
            raise TypeError(f"{where}.channel must be a string, got {_show(channel)}")
        path = Path(file) if Path(file).is_absolute() else base_dir / file
        try:
            return load_exponent_map(path, convention, channel)
        except (ValueError, TypeError, FileNotFoundError) as exc:
            key = "convention" if "convention" in str(exc) else "channel" if "channel" in str(exc) else "file"
            raise _in_context(exc, f"{where}.{key}") from exc
    _check_keys(where, doc, _MAP_PATTERN_KEYS)
    options = {k: doc[k] for k in ("low", "high", "count", "direction", "seed", "resolution") if k in doc}
    try:
        return pattern_map(doc["pattern"], convention, **options)
    except (ValueError, TypeError) as exc:
        text = str(exc)
        key = next((k for k in ("pattern", "convention", "direction", "resolution", "count", "seed", "low", "high")
                    if text.startswith(k) or f"unknown {k}" in text), "pattern")
        raise _in_context(exc, f"{where}.{key}") from exc


def _scale(value: Any) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape not in ((), (3,)) or not np.all(np.isfinite(arr)) or np.any(arr == 0):
        raise ValueError(f"scale must be a non-zero number or three of them, got {value!r}")
    return arr


def scene_from_mapping(doc: Mapping[str, Any], base_dir: str | os.PathLike = ".", *,
                       progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """Build a :class:`Scene` from a parsed TOML/JSON document (see ``docs/rendering.md``).

    Unknown keys are errors; every message names where in the document the
    bad value is (``objects[2].material.n: ...``). Mesh paths are relative
    to ``base_dir``; ``progress`` is handed to
    :func:`~cubicbrdf.render.meshes.load_mesh_file` for each mesh file.

    Examples
    --------
    >>> doc = {"camera": {"eye": [0, 0, 4]}, "lights": [{"type": "directional", "direction": [0, 0, 1]}],
    ...        "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1,
    ...                     "material": {"model": "schlick", "n": 20}}]}
    >>> scene_from_mapping(doc).objects[0].material.model
    'schlick'
    """
    _check_keys("scene", doc, _TOP_KEYS, ("camera", "objects"))
    base = Path(base_dir)
    camera = _prefixed("camera", Camera, **_check_keys("camera", doc["camera"], _CAMERA_KEYS))
    lights = []
    light_docs = doc.get("lights", [])
    if not isinstance(light_docs, list):
        raise TypeError(f"lights must be a list, got {type(light_docs).__name__}")
    for i, ld in enumerate(light_docs):
        where = f"lights[{i}]"
        _check_keys(where, ld, _LIGHT_KEYS, ("type",))
        kind = _prefixed(where, check_choice, ld["type"], LIGHT_KINDS, what="light type")
        key = "position" if kind == "point" else "direction"
        if key not in ld:
            raise ValueError(f"{where}: a {kind} light needs {key!r}")
        other = "direction" if kind == "point" else "position"
        if other in ld:
            raise ValueError(f"{where}: a {kind} light takes {key!r}, not {other!r}")
        lights.append(_prefixed(where, Light, kind, ld[key], ld.get("color", (1.0, 1.0, 1.0)), ld.get("intensity", 1.0)))
    obj_docs = doc["objects"]
    if not isinstance(obj_docs, list):
        raise TypeError(f"objects must be a list, got {type(obj_docs).__name__}")
    objects = [_object_from_mapping(f"objects[{i}]", od, base, progress) for i, od in enumerate(obj_docs)]
    extra = {k: doc[k] for k in ("background", "ambient", "tonemap", "exposure", "shading") if k in doc}
    return _prefixed("scene", Scene, camera, tuple(lights), tuple(objects), name=str(doc.get("name", "scene")), **extra)


def _decode_scene_text(path: Path, data: bytes) -> str:
    """UTF-8 text (a UTF-8 BOM is allowed); UTF-16/32 and binary files are refused by name."""
    name = str(path)
    boms = {b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32", b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16"}
    for bom, encoding in boms.items():
        if data.startswith(bom):
            raise ValueError(f"scene file {name!r} is {encoding} text; scene files must be UTF-8")
    if len(data) >= 2 and (data[0] == 0) != (data[1] == 0) and data[:200].count(0) >= len(data[:200]) // 3:
        raise ValueError(f"scene file {name!r} looks like UTF-16 text without a BOM; scene files must be UTF-8")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"scene file {name!r} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start}); is it a binary file?") from None
    if "\x00" in text:
        raise ValueError(f"scene file {name!r} contains NUL characters; is it a binary file?")
    return text


def _long_integer(text: str) -> tuple[int, str | None] | None:
    """Line and key of the first integer literal longer than Python's int-conversion limit, if any."""
    limit = sys.get_int_max_str_digits() if hasattr(sys, "get_int_max_str_digits") else 4300
    if limit <= 0:
        return None
    found = re.search(r"[0-9_]{%d,}" % (limit + 1), text)
    if found is None:
        return None
    line_no = text.count("\n", 0, found.start()) + 1
    line_start = text.rfind("\n", 0, found.start()) + 1
    before = text[line_start:found.start()]
    key = re.search(r"""(?:"([^"]+)"\s*:|([A-Za-z0-9_.\-"']+)\s*=)\s*[-+]?\s*$""", before)
    if key is None:
        return line_no, None
    return line_no, (key.group(1) or key.group(2)).strip("\"'")


def _parse_scene_text(path: Path, text: str) -> Any:
    name = str(path)
    try:
        return tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except RecursionError:
        raise ValueError(f"scene file {name!r} does not parse: nested too deeply (arrays or tables "
                         f"inside each other beyond Python's recursion limit)") from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"scene file {name!r} does not parse: {' '.join(str(exc).split())}") from exc
    except ValueError as exc:  # int() over sys.get_int_max_str_digits (both parsers), and the like
        where = _long_integer(text)
        if where is None:
            raise ValueError(f"scene file {name!r} does not parse: {' '.join(str(exc).split())}") from exc
        line_no, key = where
        digits = re.search(r"value has (\d+) digits", str(exc))
        size = f"{digits.group(1)} digits" if digits else "too many digits"
        at = f"line {line_no}" + (f", key {key!r}" if key else "")
        raise ValueError(f"scene file {name!r} does not parse: {at}: an integer of {size} (no scene value "
                         f"needs more than a few)") from None


def load_scene_file(path: str | os.PathLike, *, progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """Read a scene file (``.toml`` or ``.json``); mesh paths are relative to the file.

    A scene file is UTF-8 text (a byte-order mark is allowed) of at most
    :data:`MAX_SCENE_FILE_BYTES`. ``progress`` is handed to
    :func:`~cubicbrdf.render.meshes.load_mesh_file` for each mesh file.

    Raises
    ------
    FileNotFoundError
        When the file (or a mesh it names) does not exist.
    ValueError, TypeError
        For a file that is not UTF-8 text, does not parse (nesting beyond
        the recursion limit and integers beyond Python's digit limit
        included), or describes an invalid scene: a ValueError for a bad
        value, a TypeError for a value of the wrong kind, a
        :class:`~cubicbrdf.render.meshes.MeshFileError` for a bad mesh file.
        Every message starts with ``scene file '<path>'`` and says where in
        it (``objects[2].material.n: ...``); each is one line.
    """
    path = Path(path)
    name = str(path)
    suffix = path.suffix.lower()
    if suffix not in SCENE_FILE_SUFFIXES:
        raise ValueError(f"scene file {name!r} must end in .toml or .json")
    if not path.is_file():
        if path.exists():  # a folder, FIFO or device: reading a FIFO would wait for a writer forever
            raise ValueError(f"scene file {name!r} is not a regular file")
        raise FileNotFoundError(f"scene file {name!r} does not exist")
    size = path.stat().st_size
    if size > MAX_SCENE_FILE_BYTES:
        raise ValueError(f"scene file {name!r} is {size} bytes; the limit is {MAX_SCENE_FILE_BYTES} bytes "
                         f"(MAX_SCENE_FILE_BYTES): mesh data belongs in mesh files")
    doc = _parse_scene_text(path, _decode_scene_text(path, path.read_bytes()))
    try:
        scene = scene_from_mapping(doc, path.parent, progress=progress)
    except (ValueError, TypeError, FileNotFoundError) as exc:
        raise _in_context(exc, f"scene file {name!r}") from exc
    except RecursionError:
        raise ValueError(f"scene file {name!r}: nested too deeply") from None
    except OverflowError as exc:
        raise ValueError(f"scene file {name!r}: a number is too large ({exc})") from exc
    return scene if "name" in doc else replace(scene, name=path.stem)


def load_scene(spec: str | os.PathLike, *, progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """A built-in scene by name, or a scene file by path (``progress`` as for :func:`load_scene_file`).

    Examples
    --------
    >>> load_scene("default").name
    'default'
    >>> load_scene("nosuch")
    Traceback (most recent call last):
    ...
    ValueError: unknown scene 'nosuch'; built-in scenes: 'default', 'spheres', or a .toml/.json scene file
    """
    text = os.fspath(spec)
    if text.strip().lower() in SCENES:
        return builtin_scene(text)
    if Path(text).suffix.lower() in SCENE_FILE_SUFFIXES:
        return load_scene_file(text, progress=progress)
    raise ValueError(f"unknown scene {text!r}; built-in scenes: {', '.join(map(repr, SCENES))}, or a .toml/.json scene file")


# -- sizes and memory ------------------------------------------------------------------------------------
