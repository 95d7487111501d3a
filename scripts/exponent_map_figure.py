"""Make docs/figures/render-exponent-maps.png: objects whose exponent comes from an exponent map.

Four panels, each one object rendered by the GL renderer (llvmpipe) with the combined lobe:

1. a sphere lit from the camera with a half-and-half map (alpha 0.05, n = 798, on the left; alpha 0.4,
   n = 10.5, on the right): the highlight is cut in two where the map changes;
2. the default scene's gloss-striped sphere (gloss 0.2 / 0.85 in 8 meridian stripes);
3. the torus with a gloss checker over its two angles (0.3 / 0.7);
4. the Utah teapot with value noise of perceptual roughness (0.15 .. 0.6) on each Bezier patch.

Run from the repository root: .venv/bin/python scripts/exponent_map_figure.py
"""

from pathlib import Path

import numpy as np
from PIL import Image

from cubicbrdf.render.image_diff import compose_grid
from cubicbrdf.render.exponent_maps import pattern_map
from cubicbrdf.render.gl import Renderer
from cubicbrdf.render.meshes import teapot_mesh, torus_mesh
from cubicbrdf.render.scene import Camera, Light, Material, Scene, SceneObject, Sphere, builtin_scene
from cubicbrdf.render.scene.model import _transform
from cubicbrdf.render.tonemap import to_srgb8

OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "render-exponent-maps.png"
SIZE = 360
LIGHTS = (Light("point", (-3.0, 4.0, 5.0), (1.0, 0.96, 0.9), 0.9), Light("directional", (0.8, 0.3, 0.6), (0.8, 0.88, 1.0), 0.35))
CAMERA = Camera(eye=(0.0, 0.9, 4.2), target=(0.0, 0.0, 0.0), fov=30.0)


def panels() -> list[tuple[str, Scene]]:
    halves = pattern_map("stripes", "alpha", count=2, low=0.05, high=0.4, resolution=64)
    half_ball = SceneObject("halves", Sphere((0.0, 0.0, 0.0), 1.0),
                            Material("combined", k_d=0.45, k_s=0.6, diffuse_color=(0.2, 0.3, 0.55)), halves)
    striped = next(o for o in builtin_scene("default").objects if o.mapped)
    striped = SceneObject(striped.name, Sphere((0.0, 0.0, 0.0), 1.0), striped.material, striped.exponent_map)
    torus = SceneObject("torus", torus_mesh(0.75, 0.3, 128).transformed(_transform((0, 0, 0), (60, 0, 0))),
                        Material("combined", k_d=0.55, k_s=0.5, diffuse_color=(0.85, 0.62, 0.2)),
                        pattern_map("checker", "gloss", count=8, low=0.3, high=0.7))
    teapot = SceneObject("teapot", teapot_mesh(16, 1.0).transformed(_transform((0.08, -0.5, 0.0), (0, 25, 0))),
                         Material("combined", k_d=0.6, k_s=0.5, diffuse_color=(0.72, 0.18, 0.12)),
                         pattern_map("noise", "perceptual", count=10, seed=2, low=0.15, high=0.6))
    from_camera = (Light("point", (0.0, 0.9, 4.2)),)
    return [
        ("alpha 0.05 | 0.4 (n 798 | 10.5)", Scene(CAMERA, from_camera, (half_ball,), ambient=(0.3, 0.3, 0.3))),
        ("gloss stripes 0.2 / 0.85", Scene(CAMERA, LIGHTS, (striped,))),
        ("gloss checker 0.3 / 0.7", Scene(CAMERA, LIGHTS, (torus,))),
        ("perceptual noise 0.15-0.6", Scene(CAMERA, LIGHTS, (teapot,))),
    ]


def main() -> None:
    images = []
    with Renderer(samples=4) as renderer:
        for label, scene in panels():
            frame = renderer.render(scene, SIZE, SIZE)
            images.append((label, to_srgb8(frame.linear, scene.tonemap, scene.exposure)))
    grid = compose_grid(images, [None] * len(images), 1.0,
                        title="n from exponent maps: sampled bilinearly in the convention's parameter, per fragment")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.asarray(grid)).save(OUT)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
