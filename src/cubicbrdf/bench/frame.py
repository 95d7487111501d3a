"""``cubicbrdf bench --only frame``: frame times of the default scene with many lights.

The default scene at 1920x1080 (the quick run: 640x360) with 1, 16 and 64
lights, every object on one lobe model; read-back included. Also the N.H
values of a rendered frame, the CPU part's second input.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from .config import BenchConfig
from .timing import median_time

__all__ = ["bench_frame", "frame_cosines", "frame_scene"]


def _ring_of_lights(count: int) -> tuple[Any, ...]:
    """``count`` lights around and above the default scene, total intensity ~1.2 (timing only)."""
    from ..render.scene import Light

    lights = []
    for i in range(count):
        angle = 2 * np.pi * (i + 0.5) / count
        height = 3.0 + 2.0 * ((i * 0.618) % 1.0)
        kind = "point" if i % 2 == 0 else "directional"
        vec = (4.0 * np.cos(angle), height, 4.0 * np.sin(angle) + 2.0)
        lights.append(Light(kind, vec, (1.0, 1.0, 1.0), 1.2 / count))
    return tuple(lights)


def frame_scene(method: str, lights: int, n: float | None = None) -> Any:
    """The default scene with every object on ``method`` and ``lights`` lights."""
    from dataclasses import replace

    from ..render.scene import builtin_scene

    scene = builtin_scene("default").with_overrides(model=method, n=n)
    return replace(scene, lights=_ring_of_lights(lights))


def frame_cosines(renderer: Any, size: tuple[int, int], count: int) -> np.ndarray:
    """N.H of a rendered frame of the default scene, ``count`` float32 values (tiled).

    Rendered with the ``exact`` lobe at n = 1 (so the lobe is x itself),
    k_s = 1 and no ambient or diffuse term, one white light of intensity 1:
    the linear image is then N.H per pixel. Pixels where the light or the
    viewer is below the surface (no highlight at all) are left out.
    """
    from dataclasses import replace

    from ..render.scene import Light, Material, builtin_scene

    scene = builtin_scene("default")
    probe = Material(model="exact", n=1.0, k_a=0.0, k_d=0.0, k_s=1.0, specular_color=(1.0, 1.0, 1.0))
    # no exponent maps either: a mapped object would shade x^n(uv), not x
    objects = tuple(replace(obj, material=probe, exponent_map=None) for obj in scene.objects)
    light = scene.lights[0]
    scene = replace(scene, objects=objects, lights=(Light(light.kind, light.vector, (1.0, 1.0, 1.0), 1.0),),
                    ambient=(0.0, 0.0, 0.0))
    result = renderer.render(scene, *size)
    x = result.linear[..., 0][(result.alpha >= 1.0) & (result.linear[..., 0] > 0)]
    x = np.clip(x.astype(np.float32), 0, 1)
    if x.size == 0:
        raise RuntimeError("the probe frame has no lit pixels")
    return np.resize(x, count)


def bench_frame(renderer: Any, config: BenchConfig, reps: int | None = None) -> dict[str, dict[str, float]]:
    """Frame time (ms, median after a warm-up frame, read-back included) per model and light count."""
    width, height = config.frame_size
    reps = reps or max(1, min(config.reps, 3))
    out: dict[str, dict[str, float]] = {}
    for method in config.methods:
        out[method] = {}
        for lights in config.frame_lights:
            scene = frame_scene(method, lights, config.n)
            out[method][str(lights)] = median_time(partial(renderer.render, scene, width, height), reps, warmup=1) * 1e3
    return out
