"""The built-in scenes (:data:`SCENES`), by name through :func:`builtin_scene`.

``default`` -- four spheres of exponents 16 to 1024, a sphere whose gloss
varies in stripes (an exponent map), a torus (Phong cosine) and the Utah
teapot on a ground plane under three lights; ``spheres`` -- analytic spheres
only, for checking the GL renderer against the CPU ray-caster.

Public objects: :data:`SCENES`, :func:`builtin_scene`.
"""

from __future__ import annotations

from ..._checks import check_choice
from ..exponent_maps import pattern_map
from ..meshes import plane_mesh, teapot_mesh, torus_mesh
from .model import Camera, Light, Material, Scene, SceneObject, Sphere, _transform

__all__ = ["SCENES", "builtin_scene"]

SCENES = ("default", "spheres")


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

