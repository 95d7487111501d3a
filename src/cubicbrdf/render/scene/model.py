r"""The scene model: camera, lights, materials, shapes and the scene, validated when built.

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

Every constructor checks its values and raises a one-line ValueError or
TypeError naming the bad one. The built-in scenes are in
:mod:`cubicbrdf.render.scene.builtin`, the scene-file parser in
:mod:`cubicbrdf.render.scene.files`; :mod:`cubicbrdf.render.scene` gathers
all three.

Public objects: :class:`Camera`, :class:`Light`, :class:`Material`,
:class:`Sphere`, :class:`SceneObject`, :class:`Scene`, :data:`MAX_LIGHTS`,
:data:`LIGHT_KINDS`, :data:`SHADINGS`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..._checks import as_exponent, check_choice
from ...geometry import COSINES
from ...lobes import ResolvedModel, parse_model_name, resolve_model
from ..exponent_maps import ExponentMap, spherical_projection_uv
from ..limits import MAX_LIGHT_INTENSITY
from ..meshes import Mesh
from ..tonemap import DEFAULT_TONEMAP, TONEMAPS, check_exposure

__all__ = [
    "LIGHT_KINDS",
    "MAX_LIGHTS",
    "SHADINGS",
    "Camera",
    "Light",
    "Material",
    "Scene",
    "SceneObject",
    "Sphere",
]

MAX_LIGHTS = 64
LIGHT_KINDS = ("point", "directional")
SHADINGS = ("paper", "physical")
"""Shading modes: ``paper``, the paper's illumination model (module docstring); ``physical``, the microfacet
BRDF of :func:`cubicbrdf.brdf` with the lobe normalised as D, rho_d = k_d C_d and F0 = k_s C_s (clipped to
[0, 1]), point lights with inverse-square fall-off (intensity / distance^2), directional lights giving their
intensity as irradiance, no ambient term, linear output. A material with cosine ``phong`` is
:func:`cubicbrdf.physical.phong_brdf` instead (the lobe of R.V, rho_d/pi + rho_s c_n max(f(R.V), 0))."""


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
    resolved : ResolvedModel
        ``model`` and ``options`` resolved once, when the material is made
        (the model's defaults included): what the renderers shade with.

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
    resolved: ResolvedModel | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        name, named = parse_model_name(self.model, what="method")  # "combined:monomial" sets the form
        model, resolved = resolve_model(self.model, self.options)  # unknown options are errors, here already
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
        set_(self, "resolved", ResolvedModel(model, resolved))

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
        >>> from cubicbrdf.render.scene import builtin_scene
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



# -- placing meshes ----------------------------------------------------------------------------------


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
