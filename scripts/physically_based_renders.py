"""Renders and measurements of docs/physically-based.md: paper vs physical shading, rasteriser vs Mitsuba.

Usage: .venv/bin/python scripts/physically_based_renders.py docs/figures
Writes physical-render-default.png (the default scene: paper shading, physical on GL, physical in Mitsuba, and
|GL - Mitsuba|), physical-render-terminator.png (the n = 5 seam) and physical-mitsuba.json (mean |GL - Mitsuba|
over lit covered pixels, the Monte Carlo noise and the shadowed pixels' difference, per scene, model and spp; render
times of llvm_ad_rgb and scalar_rgb). A few minutes on two cores (scalar_rgb is slow).
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")  # before Dr.Jit starts

from cubicbrdf.render.image_diff import compose_grid, difference_map
from cubicbrdf.render.cpu import render_cpu
from cubicbrdf.render.gl import Renderer
from cubicbrdf.render.mitsuba_backend import render_mitsuba
from cubicbrdf.render.scene import Camera, Light, Material, Scene, SceneObject, Sphere, builtin_scene
from cubicbrdf.render.tonemap import to_srgb8

SIZE, SUPER, SPPS = (160, 90), 8, (4, 16, 64, 256)
EXPOSURE = 3.0  # stops: the built-in scenes' lights were set for the paper's model (no fall-off)


def _box(renderer, scene):
    w, h = SIZE
    centre = renderer.render(scene, w, h)
    big = renderer.render(scene, w * SUPER, h * SUPER).linear
    return centre.object_index, big.reshape(h, SUPER, w, SUPER, 3).mean(axis=(1, 3))


def main(directory: str) -> None:
    out = Path(directory)
    doc: dict = {"size": list(SIZE), "gl_supersampling": SUPER, "measurements": [], "times": []}
    with Renderer(samples=1) as r:
        for name in ("spheres", "default"):
            for model in ("exact", "combined"):
                scene = replace(builtin_scene(name), shading="physical").with_overrides(model)
                index, reference = _box(r, scene)
                for spp in SPPS:
                    a = render_mitsuba(scene, *SIZE, spp=spp, seed=0)
                    b = render_mitsuba(scene, *SIZE, spp=spp, seed=1)
                    covered = (index >= 0) & (a.object_index == index)
                    lit, dark = covered & ~a.shadowed, covered & a.shadowed
                    d = np.abs(reference - a.linear)
                    doc["measurements"].append({
                        "scene": name, "model": model, "spp": spp, "lit_pixels": int(lit.sum()),
                        "shadowed_pixels": int(dark.sum()), "mean_abs_lit": float(d[lit].mean()),
                        "noise": float(np.abs(a.linear - b.linear)[lit].mean() / np.sqrt(2)),
                        "mean_abs_shadowed": float(d[dark].mean()) if dark.any() else None,
                        "mean_abs_covered": float(d[covered].mean()), "seconds": a.seconds})
        default = replace(builtin_scene("default"), shading="physical")
        paper = r.render(builtin_scene("default"), 640, 360).linear
        gl = r.render(default, 640, 360).linear
        mi = render_mitsuba(default, 640, 360, spp=256).linear
    panels = [("paper shading (GL)", to_srgb8(paper)), ("physical (GL)", to_srgb8(gl, exposure=EXPOSURE)),
              ("physical (Mitsuba, direct, 256 spp)", to_srgb8(mi, exposure=EXPOSURE))]
    diffs = [None, None, ("|GL - Mitsuba| (shadows: Mitsuba's)", difference_map(gl, mi))]
    from PIL import Image

    Image.fromarray(compose_grid(panels, diffs, 0.02, title="default scene, combined lobe",
                                 bar_caption="max over RGB of |GL - Mitsuba|, linear")).save(
        out / "physical-render-default.png")
    # the seam at N.L = 0 on a broad lobe, light at 90 degrees to the view
    ball = SceneObject("ball", Sphere((0, 0, 0), 1.0), Material("combined", 5.0, k_a=0.0, k_d=0.2, k_s=0.8))
    light = (Light("directional", (1.0, 0.0, 0.0), intensity=3.0),)
    seam = [(shading, to_srgb8(render_cpu(Scene(Camera(eye=(0, 0, 4.0), fov=35.0), light, (ball,), ambient=(0, 0, 0),
                                                shading=shading), 320, 320).linear))
            for shading in ("paper", "physical")]
    Image.fromarray(compose_grid(seam, [None, None], 1.0, title="n = 5, light from the right")).save(
        out / "physical-render-terminator.png")
    spheres = replace(builtin_scene("spheres"), shading="physical").with_overrides("combined")
    for variant in ("llvm_ad_rgb", "scalar_rgb"):
        t0 = time.perf_counter()
        frame = render_mitsuba(spheres, 64, 36, spp=16, variant=variant)
        doc["times"].append({"variant": variant, "scene": "spheres", "size": [64, 36], "spp": 16,
                             "seconds": time.perf_counter() - t0, "render_seconds": frame.seconds})
    (out / "physical-mitsuba.json").write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:2])
