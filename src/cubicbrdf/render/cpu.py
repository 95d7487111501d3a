r"""The CPU reference renderer: a numpy ray-caster for scenes of analytic spheres.

It sees through the same :class:`~cubicbrdf.render.scene.Camera` (one ray
through each pixel's centre), shades with :func:`cubicbrdf.shade` -- the
library's illumination model, which evaluates the lobe through
:func:`cubicbrdf.lobe` -- once per light (or, in the scene's ``physical``
shading mode, with :func:`cubicbrdf.brdf`, or for a Phong material
:func:`cubicbrdf.physical.phong_brdf`, times the light's irradiance and
N.L), and leaves tone mapping to
:mod:`cubicbrdf.render.tonemap`, so its images can be held against the GL
renderer's pixel for pixel. Intersection of the ray :math:`e + t d` with a
sphere of centre :math:`c` and radius :math:`r`:

.. math::

    t = -b - \sqrt{b^2 - (|e - c|^2 - r^2)}, \qquad b = (e - c) \cdot d,

the nearest positive root over all spheres; :math:`N = (e + t d - c) / r`,
:math:`V = -d`. One sample a pixel (no anti-aliasing); everything in float64.
The camera must be outside every sphere. A sphere with an exponent map gets
n per pixel as on GL: longitude/latitude (u, v) of N
(:func:`~cubicbrdf.render.exponent_maps.sphere_uv`), the map sampled
bilinearly in its convention's parameter, then the convention's n
(:meth:`~cubicbrdf.render.exponent_maps.ExponentMap.exponents`), and the lobe
evaluated with that n (float64 coefficients; the GL shader computes them in
float32 with the model's ``from_n``).

Public objects: :class:`CpuRenderResult`, :func:`cpu_unsupported`,
:func:`render_cpu`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lobes import resolved_model
from ..physical import brdf, phong_brdf
from ..shading import shade
from .exponent_maps import sphere_uv
from .limits import check_render_exponents, check_size
from .scene.model import Scene, Sphere

__all__ = ["CpuRenderResult", "cpu_unsupported", "render_cpu"]


@dataclass(frozen=True)
class CpuRenderResult:
    r"""A frame from :func:`render_cpu`.

    Attributes
    ----------
    linear : numpy.ndarray, (H, W, 3) float32
        Linear RGB, row 0 at the top (as :class:`cubicbrdf.render.gl.RenderResult`).
    alpha : numpy.ndarray, (H, W) float32
        1 where the pixel's centre ray hits a sphere, else 0.
    exact_specular : numpy.ndarray, (H, W) float64
        The specular term with the exact lobe :math:`x^n`,
        :math:`\max_{RGB} \sum_l k_s I_l C_s x_l^n`, whatever the scene's
        models (it says where the highlights are).
    object_index : numpy.ndarray, (H, W) int
        Index into ``scene.objects`` of the sphere hit, -1 for none.
    """

    linear: np.ndarray
    alpha: np.ndarray
    exact_specular: np.ndarray
    object_index: np.ndarray


def cpu_unsupported(scene: Scene) -> list[str]:
    """Names of the objects of ``scene`` the CPU renderer cannot draw (everything but analytic spheres).

    Examples
    --------
    >>> from cubicbrdf.render.scene import builtin_scene
    >>> cpu_unsupported(builtin_scene("spheres"))
    []
    >>> cpu_unsupported(builtin_scene("default"))[:2]
    ['ground', 'teapot']
    """
    return [obj.name for obj in scene.objects if not isinstance(obj.shape, Sphere)]


def render_cpu(scene: Scene, width: int, height: int) -> CpuRenderResult:
    """Ray-cast a scene of analytic spheres at ``width`` x ``height``.

    Raises
    ------
    ValueError
        When the scene holds anything but spheres (the message names the
        objects), or the size is out of range (checked before allocating).

    Examples
    --------
    >>> from cubicbrdf.render.scene import builtin_scene
    >>> frame = render_cpu(builtin_scene("spheres"), 32, 24)
    >>> frame.linear.shape, frame.linear.dtype, bool(frame.alpha.any())
    ((24, 32, 3), dtype('float32'), True)
    """
    unsupported = cpu_unsupported(scene)
    if unsupported:
        raise ValueError(f"the CPU renderer draws analytic spheres only; scene {scene.name!r} also has "
                         f"{', '.join(map(repr, unsupported))} (use the GL backend)")
    width, height = check_size(width, height, samples=1, backend="cpu")
    check_render_exponents(scene)
    cam = scene.camera
    eye = np.asarray(cam.eye)
    d = cam.ray_directions(width, height)
    t_hit = np.full((height, width), np.inf)
    index = np.full((height, width), -1)
    for i, obj in enumerate(scene.objects):
        oc = eye - np.asarray(obj.shape.center)
        b = d @ oc
        disc = b * b - (oc @ oc - obj.shape.radius**2)
        with np.errstate(invalid="ignore"):
            t = -b - np.sqrt(disc)
        hit = (disc >= 0) & (t > 0) & (t < t_hit)
        t_hit[hit] = t[hit]
        index[hit] = i

    linear = np.empty((height, width, 3))
    linear[:] = scene.background
    spec = np.zeros((height, width))
    exact_model = resolved_model("exact")  # the reference of the specular maximum, resolved once a frame
    for i, obj in enumerate(scene.objects):
        mask = index == i
        if not mask.any():
            continue
        m = obj.material
        dirs = d[mask]
        points = eye + t_hit[mask][:, None] * dirs
        normals = (points - np.asarray(obj.shape.center)) / obj.shape.radius
        to_viewer = -dirs
        n = m.n
        if obj.mapped:
            uv = sphere_uv(normals)
            n = obj.exponent_map.exponents(uv[:, 0], uv[:, 1])
        common = dict(cosine=m.cosine, k_d=m.k_d, k_s=m.k_s, diffuse_color=m.diffuse_color,
                      specular_color=m.specular_color)
        if scene.shading == "physical":
            linear[mask] = _physical(scene, m, points, normals, to_viewer, n)
            continue
        if not scene.lights:  # ambient only: any light direction with zero intensity
            colour = shade(normals, normals, to_viewer, n, m.resolved, k_a=m.k_a, ambient=scene.ambient, light=0.0, **common)
        else:
            colour = np.zeros((points.shape[0], 3))
            exact = np.zeros((points.shape[0], 3))
            for j, light in enumerate(scene.lights):
                to_light = np.asarray(light.vector) - points if light.kind == "point" else np.asarray(light.vector)
                to_light = np.broadcast_to(to_light, points.shape)
                # the ambient term once, with the first light
                colour += shade(normals, to_light, to_viewer, n, m.resolved, k_a=m.k_a if j == 0 else 0.0,
                                ambient=scene.ambient, light=light.radiance, **common)
                exact += shade(normals, to_light, to_viewer, n, exact_model, cosine=m.cosine, k_a=0.0, k_d=0.0,
                               k_s=m.k_s, light=light.radiance, specular_color=m.specular_color)
            spec[mask] = exact.max(axis=1)
        linear[mask] = colour
    return CpuRenderResult(linear.astype(np.float32), (index >= 0).astype(np.float32), spec, index)


def _physical(scene: Scene, m, points: np.ndarray, normals: np.ndarray, to_viewer: np.ndarray, n) -> np.ndarray:
    """Physical shading (:data:`~cubicbrdf.render.scene.SHADINGS`): sum over lights of f_r E max(N.L, 0)."""
    rho = np.clip(np.multiply(m.k_d, m.diffuse_color), 0, 1)
    f0 = np.clip(np.multiply(m.k_s, m.specular_color), 0, 1)
    colour = np.zeros((points.shape[0], 3))
    for light in scene.lights:
        if light.kind == "point":
            to_light = np.asarray(light.vector) - points
            irradiance = np.asarray(light.radiance) / np.sum(to_light * to_light, axis=1, keepdims=True)
        else:
            to_light = np.broadcast_to(np.asarray(light.vector), points.shape)
            irradiance = np.asarray(light.radiance)[None, :]
        model = phong_brdf if m.cosine == "phong" else brdf  # Phong: the lobe of R.V as a BRDF lobe
        f = model(normals, to_light, to_viewer, n, m.resolved, specular=f0, diffuse=rho)
        n_dot_l = np.sum(normals * to_light, axis=1) / np.linalg.norm(to_light, axis=1)
        colour += f * irradiance * np.maximum(n_dot_l, 0)[:, None]
    return colour
