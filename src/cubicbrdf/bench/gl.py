"""``cubicbrdf bench --only gl``: the marginal cost of each lobe in an ALU-bound fragment shader.

Many lights per pixel, the lobe per light, minus a baseline shader that
does everything but the lobe; wall clock around the draw plus
``ctx.finish()`` (timer queries are meaningless on llvmpipe). Variants:
coefficients read from the uniform struct inside the light loop
("uniform"), loaded once per fragment ("load", the library's
``cubicbrdf_load_*``) and, for a model with a support, the lobe skipped
below it ("early_out"). The exponent and coefficients are runtime values
(uniforms). Every figure is a median over interleaved rounds
(:func:`cubicbrdf.bench.timing.paired_times`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from importlib import resources
from string import Template
from typing import Any

import numpy as np

from .config import BenchConfig
from .timing import paired_times

__all__ = ["LightLoopDraws", "bench_gl", "light_directions", "light_loop_source", "marginal_ms"]


def light_loop_source(library: str, declarations: str, prologue: str, call: str, lights: int) -> str:
    """The GL bench's fragment shader: ``call`` (the lobe of ``x``) summed over ``lights`` lights.

    ``library`` and ``declarations`` go before ``main``, ``prologue`` before the light loop.
    """
    template = resources.files("cubicbrdf.glsl").joinpath("templates", "bench_lights.frag.tmpl").read_text()
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights)


def light_directions(count: int, rng: np.random.Generator | None = None) -> np.ndarray:
    """Unit vectors (float64, ``(count, 3)``) to ``count`` lights above the surface, from ``rng`` (seed 1 when None).

    Examples
    --------
    >>> d = light_directions(8)
    >>> d.shape, bool(np.allclose(np.linalg.norm(d, axis=1), 1.0) and (d[:, 2] >= 0).all())
    ((8, 3), True)
    """
    rng = np.random.default_rng(1) if rng is None else rng
    to_light = rng.normal(size=(count, 3))
    to_light[:, 2] = np.abs(to_light[:, 2]) * 2
    return to_light / np.linalg.norm(to_light, axis=1, keepdims=True)


class LightLoopDraws:
    """Full-screen draws of light-loop shaders into one float framebuffer, each finished before it returns.

    The framebuffer has no depth buffer (nothing can be rejected); depth
    test, culling and blending are turned off (state a renderer may have
    left on). ``textures`` are bound to units 0, 1, ... in order, each to
    the sampler of its name where a program has it.
    """

    def __init__(self, ctx: Any, gl: Any, size: tuple[int, int], textures: dict[str, Any] | None = None) -> None:
        self.ctx, self.gl, self.size = ctx, gl, size
        self.textures = dict(textures or {})
        self.fbo = gl.framebuffer([gl.texture(size, 4, dtype="f4")])
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)

    def drawer(self, source: str, to_light: np.ndarray, uniforms: dict[str, Any] | None = None) -> Callable[[], None]:
        """A draw of the fragment shader ``source`` with lights ``to_light`` and the ``uniforms`` it declares."""
        prog = self.gl.fullscreen_program(source)
        vao = self.gl.vertex_array(prog, [])
        prog["u_to_light"].write(to_light.astype("f4").tobytes())
        prog["u_size"].value = (float(self.size[0]), float(self.size[1]))
        for unit, name in enumerate(self.textures):
            if name in prog:
                prog[name].value = unit
        for name, value in (uniforms or {}).items():
            if name in prog:
                prog[name].value = value
        fbo, ctx, textures = self.fbo, self.ctx, list(self.textures.values())

        def draw() -> None:
            fbo.use()
            for unit, texture in enumerate(textures):
                texture.use(unit)
            vao.render(vertices=3)
            ctx.finish()

        return draw


def marginal_ms(times: dict[str, np.ndarray]) -> dict[str, float]:
    """Per draw but ``"baseline"``: the median of its paired differences to the baseline's seconds, in ms.

    Examples
    --------
    >>> marginal_ms({"baseline": np.array([1.0, 2.0, 9.0]), "lobe": np.array([1.5, 2.5, 9.0])})
    {'lobe': 500.0}
    """
    return {key: float(np.median(t - times["baseline"])) * 1e3 for key, t in times.items() if key != "baseline"}


def bench_gl(ctx: Any, config: BenchConfig, variants: Sequence[str] = ("load", "uniform", "early_out")) -> dict[str, Any]:
    """Marginal cost (ms per frame) of each lobe in the ALU-bound light-loop shader.

    For each model the baseline and the lobe's variants are timed in
    interleaved rounds (:func:`paired_times`); the marginal cost is the
    median of the paired differences.

    Returns
    -------
    dict
        ``{"<model>": {"marginal_ms": t, "uniform_marginal_ms": t2, "ratio_to_pow": r, ...},
        "baseline_ms": b, "evaluations": width * height * lights}``; ``marginal_ms`` is
        the "load" variant.
    """
    from ..render.resources import GLResources

    width, height = config.gl_size
    lights = config.gl_lights
    to_light = light_directions(lights)
    gl = GLResources(ctx)
    try:
        draws = LightLoopDraws(ctx, gl, config.gl_size)
        baseline = draws.drawer(light_loop_source("", "", "", "x", lights), to_light)
        out: dict[str, Any] = {"evaluations": width * height * lights}
        baselines = []
        for method in config.methods:
            times = paired_times({"baseline": baseline, **_lobe_draws(draws, method, config, variants, to_light)},
                                 config.reps)
            baselines.append(times["baseline"])
            out[method] = marginal_ms(times)
        out["baseline_ms"] = float(np.median(np.concatenate(baselines))) * 1e3
        _add_ratios_to_pow(out, config.methods)
        return out
    finally:
        gl.close()


def _lobe_draws(draws: LightLoopDraws, method: str, config: BenchConfig, variants: Sequence[str],
                to_light: np.ndarray) -> dict[str, Callable[[], None]]:
    """The draws of ``method``'s ``variants``, keyed by the figure each gives (``marginal_ms``: "load")."""
    from ..glsl import library_source, shader_lobe, shader_uniforms

    sl = shader_lobe(method)
    uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms(method, config.n).items()}
    library, declarations = library_source([sl.key]), f"uniform {sl.struct} u_lobe;"
    load = f"{sl.struct} c = {sl.load}(u_lobe);"
    shaders = {}  # figure -> (prologue, call)
    if "load" in variants:
        shaders["marginal_ms"] = (load, f"{sl.function}(x, c)")
    if "uniform" in variants:
        shaders["uniform_marginal_ms"] = ("", f"{sl.function}(x, u_lobe)")
    if "early_out" in variants and sl.support:  # skip the lobe below its support
        shaders["early_out_marginal_ms"] = (f"{load} float cut = {sl.support}(c);",
                                            f"(x > cut ? {sl.function}(x, c) : 0.0)")
    return {key: draws.drawer(light_loop_source(library, declarations, prologue, call, config.gl_lights), to_light,
                              uniforms)
            for key, (prologue, call) in shaders.items()}


def _add_ratios_to_pow(out: dict[str, Any], methods: Sequence[str]) -> None:
    """Each figure of each model over pow's (``exact``) same figure, as ``*ratio_to_pow``, where pow's is positive."""
    pow_cost = out.get("exact", {})
    for method in methods:
        for key in ("marginal_ms", "uniform_marginal_ms", "early_out_marginal_ms"):
            base = "marginal_ms" if key == "early_out_marginal_ms" else key  # pow has no support: its plain cost
            if key in out[method] and pow_cost.get(base, 0) > 0:
                out[method][key.replace("marginal_ms", "ratio_to_pow")] = out[method][key] / pow_cost[base]
