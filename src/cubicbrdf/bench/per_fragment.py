"""``cubicbrdf bench --only per_fragment``: the exponent read per pixel (a gloss map) in a fragment shader.

n is read per pixel from a texture of log-uniform noise over [1, 1e4]
(seeded; neighbouring pixels differ, :func:`~cubicbrdf.bench.gloss.gloss_noise`),
the model's coefficients computed per fragment with its in-shader
``from_n``, then the lobe once per light for 1, 4, 16 and 64 lights.
Marginal cost over the same shader without ``from_n`` and lobe, and the
ratio to pow (``exact``) at the same light count; beside it, in the same
rounds, the uniform-n shader (host coefficients). Every figure is a median
over interleaved rounds (:func:`cubicbrdf.bench.timing.paired_times`).
"""

from __future__ import annotations

from collections.abc import Sequence
from importlib import resources
from string import Template
from typing import Any

import numpy as np

from .config import BenchConfig
from .gl import LightLoopDraws, light_directions, marginal_ms
from .gloss import N_RANGE, gloss_noise
from .timing import paired_times

__all__ = ["PER_FRAGMENT_LIGHTS", "bench_gl_per_fragment", "from_n_shader", "per_fragment_source", "uniform_shader"]

PER_FRAGMENT_LIGHTS = (1, 4, 16, 64)
"""Light counts of the per-fragment GL case."""


def per_fragment_source(library: str, declarations: str, prologue: str, call: str, lights: int) -> str:
    """The per-fragment bench's fragment shader: n read per pixel (``u_n``), ``call`` summed over ``lights`` lights.

    ``library`` and ``declarations`` go before ``main``, ``prologue`` (which
    may read the fragment's ``n``) before the light loop.
    """
    template = resources.files("cubicbrdf.glsl").joinpath("templates", "bench_per_fragment.frag.tmpl").read_text()
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights)


def from_n_shader(method: str) -> tuple[str, str, str]:
    """(library, declarations, prologue) of ``method`` with coefficients from the fragment's n."""
    from ..glsl import library_source, shader_lobe
    from ..glsl.in_shader import from_n_call, from_n_library, from_n_options

    sl = shader_lobe(method)
    call = from_n_call(method)
    # a free option (power-k's k) is a compile-time constant at its default, as a material would fix it
    declarations = "\n".join(f"const float {name} = {value!r};" for name, value in from_n_options(method).items())
    library = library_source([sl.key]) + "\n" + from_n_library([call])
    return library, declarations, f"{sl.struct} c = {call};"


def uniform_shader(method: str) -> tuple[str, str, str]:
    """(library, declarations, prologue) of ``method`` with host coefficients (uniforms), loaded per fragment."""
    from ..glsl import library_source, shader_lobe

    sl = shader_lobe(method)
    return library_source([sl.key]), f"uniform {sl.struct} u_lobe;", f"{sl.struct} c = {sl.load}(u_lobe);"


def _uniform_values(method: str, n: float) -> dict[str, Any]:
    from ..glsl import shader_uniforms

    return {f"u_lobe.{k}": v for k, v in shader_uniforms(method, n).items()}


def bench_gl_per_fragment(ctx: Any, config: BenchConfig,
                          lights: Sequence[int] = PER_FRAGMENT_LIGHTS) -> dict[str, Any]:
    """Marginal cost (ms per frame) of each model with an exponent per pixel, and its ratio to pow.

    Each light count is timed in its own interleaved rounds (``config.reps``
    times 16 / lights of them below 16 lights), the marginal cost is the
    median of the paired differences to the baseline.

    Beside each model, in the same rounds, the same shader with the
    coefficients of one exponent (``config.n``) from the host as uniforms,
    loaded once per fragment (``cubicbrdf_load_*``): the uniform-n case,
    so that what a gloss map adds is a paired difference too.

    Returns
    -------
    dict
        ``{"<model>": {"lights": {"<count>": {"marginal_ms": t, "ratio_to_pow": r,
        "uniform_n_marginal_ms": u, "uniform_n_ratio_to_pow": ru}}},
        "baseline_ms": {"<count>": b}, "size": [w, h], "n_range": [1, 1e4], "uniform_n": n}``.
        The baseline reads n and sums the cosines; ``exact`` (pow) has ratio 1 by definition;
        a ratio is ``None`` where pow's marginal cost is not positive (too small a frame to
        measure); ``uniform_n_ratio_to_pow`` is to pow's uniform-n marginal cost.
    """
    from ..render.resources import GLResources

    width, height = config.gl_size
    rng = np.random.default_rng(1)
    gl = GLResources(ctx)
    try:
        n_tex = gl.texture((width, height), 1, gloss_noise((height, width)).tobytes(), dtype="f4")
        n_tex.filter = (ctx.NEAREST, ctx.NEAREST)
        draws = LightLoopDraws(ctx, gl, config.gl_size, textures={"u_n": n_tex})
        out: dict[str, Any] = {"baseline_ms": {}, "size": [width, height], "n_range": list(N_RANGE),
                               "uniform_n": float(config.n)}
        for method in config.methods:
            out[method] = {"lights": {}}
        for count in lights:
            times = _light_count_times(draws, config, count, light_directions(count, rng))
            out["baseline_ms"][str(count)] = float(np.median(times["baseline"])) * 1e3
            marginal = marginal_ms(times)
            for method in config.methods:
                out[method]["lights"][str(count)] = _figures(marginal, method)
        return out
    finally:
        gl.close()


def _light_count_times(draws: LightLoopDraws, config: BenchConfig, count: int,
                       to_light: np.ndarray) -> dict[str, np.ndarray]:
    """Seconds of the baseline and of each model's shaders (n per fragment; ``:uniform_n``) at ``count`` lights."""
    from ..glsl import shader_lobe

    shaders = {"baseline": draws.drawer(per_fragment_source("", "", "", "x", count), to_light)}
    for method in config.methods:
        library, declarations, prologue = from_n_shader(method)
        call = f"{shader_lobe(method).function}(x, c)"
        shaders[method] = draws.drawer(per_fragment_source(library, declarations, prologue, call, count), to_light)
        shaders[f"{method}:uniform_n"] = draws.drawer(per_fragment_source(*uniform_shader(method), call, count),
                                                      to_light, _uniform_values(method, config.n))
    # few lights make short draws whose paired differences are mostly noise: more rounds there
    return paired_times(shaders, config.reps * max(1, 16 // count))


def _ratio(marginal: dict[str, float], key: str, pow_key: str) -> float | None:
    """``marginal[key]`` over pow's; None where pow's own marginal is not above the noise (a run too small to measure)."""
    pow_ms = marginal.get(pow_key)
    return marginal[key] / pow_ms if pow_ms is not None and pow_ms > 0 else None


def _figures(marginal: dict[str, float], method: str) -> dict[str, float | None]:
    """``method``'s figures at one light count: its marginal ms and ratio to pow, n per fragment and uniform n."""
    return {"marginal_ms": marginal[method], "ratio_to_pow": _ratio(marginal, method, "exact"),
            "uniform_n_marginal_ms": marginal[f"{method}:uniform_n"],
            "uniform_n_ratio_to_pow": _ratio(marginal, f"{method}:uniform_n", "exact:uniform_n")}
