r"""Fixed limits of the renderers and the ``render`` command, in one place (docs/reliability.md).

Each limit is a constant, not a reading of the machine, so that the same
command succeeds or fails the same way everywhere.

- :data:`MAX_RENDER_N`: the largest exponent the renderers take. Both
  evaluate in float32 (the GL shaders) or compare against float32 images;
  beyond :math:`n = 10^{10}` every float32 cosine below 1 (at most
  :math:`1 - 2^{-24}`) gives :math:`x^n < e^{-n 2^{-24}} \approx 0`: the
  lobe is a mirror, and the paper's cubic, evaluated outside its
  epicentre, overflows float32 from about :math:`n = 3 \cdot 10^{19}`.
- :data:`MAX_FRAMES`, :data:`FPS_RANGE`, :data:`MAX_BENCHMARK_FRAMES`:
  turntables and the frame timer.
"""

from __future__ import annotations

from typing import Any

__all__ = ["FPS_RANGE", "MAX_BENCHMARK_FRAMES", "MAX_FRAMES", "MAX_RENDER_N", "check_render_exponents"]

MAX_RENDER_N = 1e10
MAX_FRAMES = 3600  # two and a half minutes at 24 fps
FPS_RANGE = (0.1, 240.0)  # GIF stores frame times in centiseconds: above 100 fps they round to 0.01 s
MAX_BENCHMARK_FRAMES = 10_000


def check_render_exponents(scene: Any, where: str | None = None) -> None:
    """Raise ``ValueError`` if any material of ``scene`` has ``n > MAX_RENDER_N``.

    Examples
    --------
    >>> from cubicbrdf.render.scene import builtin_scene
    >>> check_render_exponents(builtin_scene("spheres"))
    >>> check_render_exponents(builtin_scene("spheres").with_overrides(None, 1e20))
    Traceback (most recent call last):
    ...
    ValueError: scene 'spheres': objects[0]: n = 1e+20 is above the renderers' limit of 1e+10 (a mirror at float32: every cosine below 1 gives x^n = 0)
    """
    for i, obj in enumerate(scene.objects):
        n = obj.material.n
        if n > MAX_RENDER_N:
            raise ValueError(f"{where or f'scene {scene.name!r}'}: objects[{i}]: n = {n:g} is above the renderers' "
                             f"limit of {MAX_RENDER_N:g} (a mirror at float32: every cosine below 1 gives x^n = 0)")
