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

__all__ = ["bench_gl", "light_loop_source"]


def light_loop_source(library: str, declarations: str, prologue: str, call: str, lights: int) -> str:
    """The GL bench's fragment shader: ``call`` (the lobe of ``x``) summed over ``lights`` lights.

    ``library`` and ``declarations`` go before ``main``, ``prologue`` before the light loop.
    """
    template = resources.files("cubicbrdf.glsl").joinpath("templates", "bench_lights.frag.tmpl").read_text()
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights)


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
    from ..glsl import library_source, shader_lobe, shader_uniforms
    from ..render.resources import GLResources

    width, height = config.gl_size
    lights = config.gl_lights
    rng = np.random.default_rng(1)
    to_light = rng.normal(size=(lights, 3))
    to_light[:, 2] = np.abs(to_light[:, 2]) * 2
    to_light /= np.linalg.norm(to_light, axis=1, keepdims=True)
    gl = GLResources(ctx)
    colour = gl.texture((width, height), 4, dtype="f4")
    fbo = gl.framebuffer([colour])  # no depth buffer: nothing can be rejected
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)  # state a renderer may have left on

    def drawer(source: str, uniforms: dict[str, Any]) -> Callable[[], None]:
        prog = gl.fullscreen_program(source)
        vao = gl.vertex_array(prog, [])
        prog["u_to_light"].write(to_light.astype("f4").tobytes())
        prog["u_size"].value = (float(width), float(height))
        for name, value in uniforms.items():
            if name in prog:
                prog[name].value = value

        def draw() -> None:
            fbo.use()
            vao.render(vertices=3)
            ctx.finish()

        return draw

    try:
        baseline = drawer(light_loop_source("", "", "", "x", lights), {})
        out: dict[str, Any] = {"evaluations": width * height * lights}
        baselines = []
        for method in config.methods:
            sl = shader_lobe(method)
            uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms(method, config.n).items()}
            decl = f"uniform {sl.struct} u_lobe;"
            draws = {"baseline": baseline}
            if "load" in variants:
                draws["marginal_ms"] = drawer(light_loop_source(library_source([sl.key]), decl,
                                                         f"{sl.struct} c = {sl.load}(u_lobe);",
                                                         f"{sl.function}(x, c)", lights), uniforms)
            if "uniform" in variants:
                draws["uniform_marginal_ms"] = drawer(light_loop_source(library_source([sl.key]), decl, "",
                                                                 f"{sl.function}(x, u_lobe)", lights), uniforms)
            if "early_out" in variants and sl.support:  # skip the lobe below its support
                draws["early_out_marginal_ms"] = drawer(light_loop_source(
                    library_source([sl.key]), decl, f"{sl.struct} c = {sl.load}(u_lobe); float cut = {sl.support}(c);",
                    f"(x > cut ? {sl.function}(x, c) : 0.0)", lights), uniforms)
            times = paired_times(draws, config.reps)
            baselines.append(times["baseline"])
            out[method] = {key: float(np.median(t - times["baseline"])) * 1e3
                           for key, t in times.items() if key != "baseline"}
        out["baseline_ms"] = float(np.median(np.concatenate(baselines))) * 1e3
        pow_cost = out.get("exact", {})
        for method in config.methods:
            for key in ("marginal_ms", "uniform_marginal_ms", "early_out_marginal_ms"):
                base = "marginal_ms" if key == "early_out_marginal_ms" else key  # pow has no support: its plain cost
                if key in out[method] and pow_cost.get(base, 0) > 0:
                    out[method][key.replace("marginal_ms", "ratio_to_pow")] = out[method][key] / pow_cost[base]
        return out
    finally:
        gl.close()
