r"""Render a :class:`~cubicbrdf.render.scene.Scene` with Mitsuba 3 (``render --backend mitsuba``).

The same camera (a pinhole with the scene's vertical field of view, one
box-filtered pixel each), the same lights (point lights with their intensity
in W/sr, hence inverse-square fall-off; directional lights with their
intensity as irradiance), the same objects (analytic spheres as Mitsuba's
analytic ``sphere``, meshes with their vertex normals and UVs) and every
material as the ``cubicbrdf`` BSDF of :mod:`cubicbrdf.integrations.mitsuba`
with the scene's lobe model, rho_d = k_d C_d and F0 = k_s C_s (clipped to
[0, 1]): the ``physical`` shading mode of the rasteriser
(:data:`~cubicbrdf.render.scene.SHADINGS`), which is the only one Mitsuba
renders. Objects with an exponent map get n per shading point from the map
exactly as the CPU renderer computes it (sphere longitude/latitude of the
world normal, a mesh's own UVs; bilinear in the convention's parameter).

Integrators: ``direct`` (Mitsuba's direct illumination, which with point and
directional lights is light sampling only: no noise from the lights, only
from the pixel filter's sub-pixel positions) and ``path`` (adds
inter-reflections, which the rasteriser does not have). Uncovered pixels get
the scene's background colour (Mitsuba sees black there: no environment
light). The object each pixel shows comes from Mitsuba's own ray
intersection at 2 x 2 points of the pixel: a pixel whose points all hit one
object gets its index, others -1 (the GL renderer's rule, per sample); the
same points cast shadow rays to every light and mark the pixels where one is
occluded (:attr:`MitsubaResult.shadowed`): Mitsuba draws shadows, the
rasteriser does not, and that is where the two differ most
(docs/physically-based.md).

JIT variants need Dr.Jit's wavefront mode (the plugin evaluates through
numpy); :func:`render_mitsuba` switches it on for the render.

Every value the plugin would refuse while Mitsuba loads or renders the scene
(where Mitsuba turns the error into a multi-line RuntimeError of its own) is
checked first, by :func:`check_scene`: the exponents of each object (its n,
or its exponent map's largest n) against what its lobe's normalisation
:math:`c_n` and its sampling table take (n <= 1e8 for every model without a
closed form, :data:`~cubicbrdf.physical.normalization.MAX_QUADRATURE_N`).

Public objects: :class:`MitsubaResult`, :func:`render_mitsuba`, :func:`check_scene`, :func:`scene_dict`,
:data:`INTEGRATORS`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._checks import check_choice
from .._optional import require
from .exponent_maps import sphere_uv
from .limits import check_render_exponents
from .scene import Scene, Sphere, check_size

__all__ = ["INTEGRATORS", "MitsubaResult", "VARIANTS", "check_scene", "render_mitsuba", "scene_dict"]

INTEGRATORS = ("direct", "path")
VARIANTS = ("llvm_ad_rgb", "scalar_rgb")
MAX_SPP = 1 << 16
SAMPLES_PER_PASS = 1 << 20
"""Samples one wavefront pass renders at most (memory: the plugin's numpy arrays hold a whole pass)."""


@dataclass(frozen=True)
class MitsubaResult:
    """A frame from :func:`render_mitsuba`: linear RGB (H, W, 3) float32, coverage alpha (H, W), object index
    (H, W; -1 none or several), where a light is occluded (H, W bool; the rasteriser has no shadows), the
    variant, integrator and samples a pixel it used, and its wall-clock time."""

    linear: np.ndarray
    alpha: np.ndarray
    object_index: np.ndarray
    shadowed: np.ndarray
    variant: str
    integrator: str
    spp: int
    seconds: float


def _mi():
    return require("mitsuba", extra="mitsuba")


def _material_bsdf(material: Any) -> dict[str, Any]:
    label = material.model if material.options.get("form", "stable") == "stable" else \
        f"{material.model}:{material.options['form']}"
    bsdf = {"type": "cubicbrdf", "method": label, "n": float(material.n), "cosine": material.cosine,
            "specular_reflectance": {"type": "rgb", "value": list(np.clip(np.multiply(material.k_s,
                                                                                     material.specular_color), 0, 1))},
            "diffuse_reflectance": {"type": "rgb", "value": list(np.clip(np.multiply(material.k_d,
                                                                                    material.diffuse_color), 0, 1))}}
    if "k" in material.options:
        bsdf["k"] = float(material.options["k"])
    return bsdf


def _mesh(name: str, mesh: Any, bsdf: dict[str, Any]) -> Any:
    mi = _mi()
    positions = np.ascontiguousarray(mesh.positions, dtype=np.float32)
    normals = np.ascontiguousarray(mesh.normals, dtype=np.float32)
    faces = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
    uvs = mesh.uvs
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(bsdf)
    shape = mi.Mesh(name, len(positions), len(faces), props=props, has_vertex_normals=True,
                    has_vertex_texcoords=uvs is not None)
    params = mi.traverse(shape)
    params["vertex_positions"] = mi.Float(positions.ravel())
    params["vertex_normals"] = mi.Float(normals.ravel())
    params["faces"] = mi.UInt32(faces.ravel())
    if uvs is not None:
        params["vertex_texcoords"] = mi.Float(np.ascontiguousarray(uvs, dtype=np.float32).ravel())
    params.update()
    return shape


def scene_dict(scene: Scene, width: int, height: int, spp: int = 64, integrator: str = "direct",
               seed: int = 0) -> dict[str, Any]:
    """The Mitsuba scene description (for ``mi.load_dict``) of ``scene``; the BSDF must be registered."""
    mi = _mi()
    integrator = check_choice(integrator, INTEGRATORS, what="integrator")
    cam = scene.camera
    doc: dict[str, Any] = {
        "type": "scene",
        "integrator": {"type": "direct"} if integrator == "direct" else {"type": "path", "max_depth": 8},
        "sensor": {
            "type": "perspective", "fov": float(cam.fov), "fov_axis": "y",
            "near_clip": float(cam.near), "far_clip": float(cam.far),
            "to_world": mi.ScalarTransform4f().look_at(origin=list(cam.eye), target=list(cam.target), up=list(cam.up)),
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height), "rfilter": {"type": "box"},
                     "pixel_format": "rgba"},
            "sampler": {"type": "independent", "sample_count": int(spp), "seed": int(seed)},
        },
    }
    for i, light in enumerate(scene.lights):
        rgb = {"type": "rgb", "value": list(light.radiance)}
        if light.kind == "point":
            doc[f"light{i}"] = {"type": "point", "position": list(light.vector), "intensity": rgb}
        else:  # Mitsuba's direction is where the light travels: away from the light
            doc[f"light{i}"] = {"type": "directional", "direction": [-v for v in light.vector], "irradiance": rgb}
    for i, obj in enumerate(scene.objects):
        bsdf = _material_bsdf(obj.material)
        if isinstance(obj.shape, Sphere):
            doc[f"object{i}"] = {"type": "sphere", "center": list(obj.shape.center), "radius": float(obj.shape.radius),
                                 "bsdf": bsdf, "id": f"object{i}"}
        else:
            doc[f"object{i}"] = _mesh(f"object{i}", obj.shape, bsdf)
    return doc


class ObjectValueError(ValueError):
    """A value of one object that the Mitsuba plugin refuses; ``index`` is the object's position in the scene."""

    def __init__(self, message: str, index: int) -> None:
        super().__init__(message)
        self.index = index


def check_scene(scene: Scene, *, sampling: bool = True) -> None:
    r"""Refuse, before Mitsuba starts, every object the ``cubicbrdf`` BSDF would fail on while rendering.

    For each object the largest exponent it shades with (its material's n,
    or the largest n of its exponent map) goes through what the plugin
    computes: the normalisation :math:`c_n = 1 / (2\pi \int_0^1 f(x) x\,dx)`
    and the half-vector sampling density. Models without a closed form
    take n <= 1e8 there (their integral and sampling table are computed by
    quadrature in float64).

    Parameters
    ----------
    scene : Scene
    sampling : bool, default True
        Check the sampling density too (Mitsuba samples the lobe; the
        rasteriser's physical shading needs only :math:`c_n`: False).

    Raises
    ------
    ObjectValueError
        A ``ValueError`` naming the object (``objects[i]``), its model and
        the exponent, with ``index`` set.

    Examples
    --------
    >>> from cubicbrdf.render.scene import builtin_scene
    >>> check_scene(builtin_scene("spheres").with_overrides("exact", 1e10))
    >>> check_scene(builtin_scene("spheres").with_overrides("poly8", 2e8))
    Traceback (most recent call last):
    ...
    cubicbrdf.render.mitsuba_backend.ObjectValueError: objects[0] (poly8, n = 2e+08): n must be <= 1e+08 for method 'poly8' (its integral is taken by quadrature in float64), got 200000000.0
    """
    from ..physical.bsdf import LocalBSDF

    for i, obj in enumerate(scene.objects):
        material = obj.material
        bsdf = _material_bsdf(material)
        n = obj.exponent_map.exponent_range()[1] if obj.mapped else float(material.n)
        options = {"k": bsdf["k"]} if "k" in bsdf else {}
        try:
            local = LocalBSDF(bsdf["method"], options, False, material.cosine)
            local.scale(n)
            if sampling:
                local.pdf(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]), n, 0.5, 0.5)
        except ValueError as exc:
            source = "its exponent map's largest n" if obj.mapped else "n"
            raise ObjectValueError(f"objects[{i}] ({bsdf['method']}, {source} = {n:g}): {exc}", i) from None


def _exponent_function(obj: Any):
    """n per shading point of a mapped object, as the CPU renderer computes it."""
    sphere = isinstance(obj.shape, Sphere)

    def n_at(uv: np.ndarray, normal: np.ndarray) -> np.ndarray:
        if sphere:
            uv = sphere_uv(normal)
        return obj.exponent_map.exponents(uv[..., 0], uv[..., 1])

    return n_at


def _object_index(mi: Any, loaded: Any, index_of: dict[int, int], scene: Any, width: int,
                  height: int) -> tuple[np.ndarray, np.ndarray]:
    """The object each pixel shows and whether a light is hidden from it, by Mitsuba's own ray intersection at
    2 x 2 points of the pixel: the object where the points all hit the same one (-1 otherwise: the GL renderer's
    rule, per sample), and True where any point has any light occluded (a shadow ray to a point light, or
    towards a directional one, hits something): the rasteriser draws no shadows."""
    camera = scene.camera
    right, up, forward = camera.basis()
    t = np.tan(np.radians(camera.fov) / 2)
    found, shadowed = None, np.zeros((height, width), bool)
    shapes = list(loaded.shapes())
    for dy in (0.25, 0.75):
        for dx in (0.25, 0.75):
            xi = 2 * (np.arange(width) + dx) / width - 1
            eta = 1 - 2 * (np.arange(height) + dy) / height
            d = (forward + (width / height) * t * xi[None, :, None] * right + t * eta[:, None, None] * up)
            d = (d / np.linalg.norm(d, axis=-1, keepdims=True)).reshape(-1, 3).astype(np.float32)
            ids, dark = _hits(mi, loaded, shapes, index_of, scene, np.asarray(camera.eye, np.float32), d)
            ids = ids.reshape(height, width)
            shadowed |= dark.reshape(height, width)
            found = ids if found is None else np.where(found == ids, found, -1)
    return found, shadowed


def _hits(mi: Any, loaded: Any, shapes: list, index_of: dict[int, int], scene: Any, eye: np.ndarray,
          d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    count = d.shape[0]
    ids = np.full(count, -1)
    dark = np.zeros(count, bool)
    if not dr_jit(mi):  # scalar variants: one ray at a time
        for r, direction in enumerate(d):
            si = loaded.ray_intersect(mi.Ray3f(mi.Point3f(*map(float, eye)), mi.Vector3f(*map(float, direction))))
            if si.is_valid():
                ids[r] = next((index_of[k] for k, sh in enumerate(shapes) if sh == si.shape), -1)
                p = np.array([si.p[0], si.p[1], si.p[2]])
                for light in scene.lights:
                    to = (np.asarray(light.vector) - p) if light.kind == "point" else np.asarray(light.vector)
                    far = float(np.linalg.norm(to)) * (1 - 1e-4) if light.kind == "point" else 1e30
                    ray = si.spawn_ray(mi.Vector3f(*map(float, to / np.linalg.norm(to))))
                    ray.maxt = far
                    dark[r] |= bool(loaded.ray_test(ray))
        return ids, dark
    o = mi.Point3f(*(mi.Float(np.full(count, v, np.float32)) for v in eye))
    si = loaded.ray_intersect(mi.Ray3f(o, mi.Vector3f(*(mi.Float(d[:, k]) for k in range(3)))))
    hit = np.asarray(si.is_valid().numpy(), dtype=bool)
    for k, shape in enumerate(shapes):
        same = np.asarray((si.shape == mi.ShapePtr(shape)).numpy(), dtype=bool)
        ids[hit & same] = index_of[k]
    p = np.stack([np.asarray(si.p[k].numpy()) for k in range(3)], axis=-1).astype(np.float64)
    for light in scene.lights:
        to = (np.asarray(light.vector) - p) if light.kind == "point" else np.broadcast_to(light.vector, p.shape)
        length = np.linalg.norm(to, axis=-1)
        unit = (to / np.maximum(length, 1e-30)[:, None]).astype(np.float32)
        ray = si.spawn_ray(mi.Vector3f(*(mi.Float(unit[:, k]) for k in range(3))))
        ray.maxt = mi.Float((length * (1 - 1e-4) if light.kind == "point" else np.full(count, 1e30)).astype(np.float32))
        dark |= hit & np.asarray(loaded.ray_test(ray).numpy(), dtype=bool)
    return ids, dark


def dr_jit(mi: Any) -> bool:
    dr = require("drjit", extra="mitsuba")

    return bool(dr.is_jit_v(mi.Float))


def render_mitsuba(scene: Scene, width: int, height: int, *, spp: int = 64, integrator: str = "direct",
                   variant: str = "llvm_ad_rgb", seed: int = 0) -> MitsubaResult:
    """Render ``scene`` (its ``physical`` shading) with Mitsuba 3.

    Parameters
    ----------
    scene : Scene
        Shading mode ``physical`` (ValueError otherwise: Mitsuba renders no other).
    width, height : int
    spp : int
        Samples a pixel, 1 .. 65536.
    integrator : {"direct", "path"}
    variant : {"llvm_ad_rgb", "scalar_rgb"}
        The Mitsuba variant (llvm needs a usable libLLVM; see
        :mod:`cubicbrdf.integrations.mitsuba`). It stays selected afterwards.
    seed : int
        The sampler's seed, 0 .. 2^32 - 1 (each pass k renders with seed 1000003 seed + k, mod 2^32).

    Returns
    -------
    MitsubaResult
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if scene.shading != "physical":
        raise ValueError(f"the mitsuba backend renders the physical shading mode only; scene {scene.name!r} is "
                         f"shaded {scene.shading!r} (use shading='physical', render --shading physical)")
    if isinstance(spp, bool) or not isinstance(spp, (int, np.integer)) or not 1 <= spp <= MAX_SPP:
        raise ValueError(f"spp must be an integer within 1..{MAX_SPP}, got {spp!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**32:
        raise ValueError(f"seed must be an integer within 0..{2**32 - 1}, got {seed!r}")
    integrator = check_choice(integrator, INTEGRATORS, what="integrator")
    variant = check_choice(variant, VARIANTS, what="variant")
    width, height = check_size(width, height, samples=1, backend="cpu")
    check_render_exponents(scene)
    check_scene(scene)
    mi = _mi()
    from ..integrations.mitsuba import register, set_exponent_function, wavefront

    mi.set_variant(variant)
    register()
    t0 = time.perf_counter()
    with wavefront():
        loaded = mi.load_dict(scene_dict(scene, width, height, spp, integrator, seed))
        index_of = {}
        for k, shape in enumerate(loaded.shapes()):
            i = int(shape.id().removeprefix("object"))
            index_of[k] = i
            if scene.objects[i].mapped:
                set_exponent_function(shape.bsdf(), _exponent_function(scene.objects[i]))
        # wavefront mode holds every sample of a pass at once: passes of at most SAMPLES_PER_PASS samples, each
        # with its own seed (independent samplers), averaged with their sample counts as weights
        per_pass = max(1, min(int(spp), SAMPLES_PER_PASS // (width * height)))
        image, done, k = 0.0, 0, 0
        while done < spp:
            count = min(per_pass, int(spp) - done)
            frame = np.asarray(mi.render(loaded, spp=count, seed=(int(seed) * 1_000_003 + k) % 2**32), dtype=np.float64)
            image, done, k = image + frame * count, done + count, k + 1
        image = (image / done).astype(np.float32)
        object_index, shadowed = _object_index(mi, loaded, index_of, scene, width, height)
    seconds = time.perf_counter() - t0
    rgb, alpha = image[..., :3], image[..., 3]
    linear = rgb + (1 - alpha)[..., None] * np.asarray(scene.background, dtype=np.float32)
    return MitsubaResult(np.ascontiguousarray(linear, dtype=np.float32), np.ascontiguousarray(alpha), object_index,
                         shadowed, variant, integrator, int(spp), seconds)
