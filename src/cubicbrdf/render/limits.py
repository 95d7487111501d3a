r"""Fixed limits of the renderers and the ``render`` command, in one place (docs/reliability.md).

Each limit is a constant, not a reading of the machine, so that the same
command succeeds or fails the same way everywhere.

- :data:`MAX_RENDER_N`: the largest exponent the renderers take. Both
  evaluate in float32 (the GL shaders) or compare against float32 images;
  beyond :math:`n = 10^{10}` every float32 cosine below 1 (at most
  :math:`1 - 2^{-24}`) gives :math:`x^n < e^{-n 2^{-24}} \approx 0`: the
  lobe is a mirror, and the paper's cubic, evaluated outside its
  epicentre, overflows float32 from about :math:`n = 3 \cdot 10^{19}`.
- :data:`MAX_LIGHT_INTENSITY`: the largest light intensity, per channel
  (``intensity`` times each ``color`` component) and for the ambient
  intensity, so that every renderer's float32 radiance stays finite with
  room to spare: the brightest term the renderers compute, the physical
  :math:`c_n \le 1.6 \cdot 10^9` (n = 10^10) times the V-cavity factor,
  at most ~10^13 at float32's grazing cosines, times 10^9 is 1.6e31, seven
  orders below float32's 3.4e38 (an intensity of 1e39 was inf in
  ``--float-out`` itself, and 1e18 overflowed the tone curve). The tone
  curves themselves take any float32, inf included
  (:func:`cubicbrdf.render.tonemap.tone_curve`).
- :data:`MAX_FRAMES`, :data:`FPS_RANGE`, :data:`MAX_BENCHMARK_FRAMES`:
  turntables and the frame timer.
- :data:`MAX_SIZE` and :data:`MAX_RENDER_BYTES`: an image side, and the
  estimated buffers of one command (:func:`estimate_frame_bytes`,
  :func:`check_size`). The budget is fixed, not the machine's momentary
  free memory; an allocation that fails anyway is a ``MemoryError``, which
  the CLI reports in one line (exit 1).
"""

from __future__ import annotations

from typing import Any

from .._checks import check_positive_int

__all__ = [
    "FPS_RANGE",
    "MAX_BENCHMARK_FRAMES",
    "MAX_FRAMES",
    "MAX_LIGHT_INTENSITY",
    "MAX_RENDER_BYTES",
    "MAX_RENDER_N",
    "MAX_SIZE",
    "check_render_exponents",
    "check_size",
    "estimate_frame_bytes",
]

MAX_RENDER_N = 1e10
MAX_LIGHT_INTENSITY = 1e9  # per channel: colour x intensity of a light, and the ambient intensity
MAX_FRAMES = 3600  # two and a half minutes at 24 fps
FPS_RANGE = (0.1, 240.0)  # GIF stores frame times in centiseconds: above 100 fps they round to 0.01 s
MAX_BENCHMARK_FRAMES = 10_000
MAX_SIZE = 16384  # GL_MAX_RENDERBUFFER_SIZE of llvmpipe and most GPUs
MAX_RENDER_BYTES = 8 * 2**30  # a third of these 24 GiB machines; a 3-panel 4K grid needs about 2 GiB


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


def estimate_frame_bytes(width: int, height: int, samples: int = 4, backend: str = "gl", images: int = 1) -> int:
    """Upper estimate of the memory one render of ``images`` panels needs, in bytes.

    GL: a multisampled RGBA32F colour and 32-bit depth buffer (20 bytes a
    sample), the resolved RGBA32F image and its read-back copy (32 bytes a
    pixel). CPU: about 60 float64 temporaries a pixel. Both: per kept image
    its linear float32 RGB, its 8-bit copy and a difference map (31 bytes a
    pixel), doubled for the grid and for the file encoder.

    Examples
    --------
    >>> estimate_frame_bytes(1280, 720)
    165888000
    """
    pixels = int(width) * int(height)
    render = pixels * (20 * int(samples) + 32) if backend == "gl" else pixels * 60 * 8
    return render + 2 * pixels * 31 * int(images) + 2 * pixels * 3 * int(images)


def check_size(width: Any, height: Any, *, samples: int = 4, backend: str = "gl", images: int = 1,
               extra_bytes: int = 0, budget: int = MAX_RENDER_BYTES) -> tuple[int, int]:
    """Refuse a frame size before anything is allocated: 1..:data:`MAX_SIZE` a side, within ``budget`` bytes.

    Parameters
    ----------
    width, height : int
        Panel size in pixels.
    samples, backend, images
        As for :func:`estimate_frame_bytes`.
    extra_bytes : int
        More memory the caller will hold (e.g. the frames of an animation).
    budget : int, default :data:`MAX_RENDER_BYTES`
        The fixed budget (the same on every machine, whatever is free now).

    Examples
    --------
    >>> check_size(640, 360)
    (640, 360)
    >>> check_size(0, 360)
    Traceback (most recent call last):
    ...
    ValueError: width must be >= 1 and <= 16384, got 0
    >>> check_size(16384, 16384)
    Traceback (most recent call last):
    ...
    ValueError: size 16384x16384 needs about 45.0 GiB of buffers, more than the fixed budget of 8.0 GiB (MAX_RENDER_BYTES); choose a smaller size
    """
    w = check_positive_int(width, "width", 1, MAX_SIZE)
    h = check_positive_int(height, "height", 1, MAX_SIZE)
    need = estimate_frame_bytes(w, h, samples, backend, images) + int(extra_bytes)
    if need > budget:
        raise ValueError(f"size {w}x{h} needs about {need / 2**30:.1f} GiB of buffers, more than the fixed budget "
                         f"of {budget / 2**30:.1f} GiB (MAX_RENDER_BYTES); choose a smaller size")
    return w, h
