"""The paper's monomial forms computed in the shader from n (their formulas as written, in float32), so that an
object with an exponent map can be rendered with them too. No accuracy bound: they keep the paper's float32
failure, which is what they are for; these tests hold them to that failure's own size."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.glsl import library_source, shader_lobe
from cubicbrdf.render.evaluator import GLLobeEvaluator
from cubicbrdf.glsl.in_shader import from_n_call, from_n_library

FORMS = ("cubic", "tail", "combined")


@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


def _in_shader(evaluator, model: str, x: np.ndarray, n: float) -> np.ndarray:
    key = f"{model}:monomial"
    lobe = shader_lobe(model, form="monomial")
    call = from_n_call(key).replace("(n", "(p.y", 1)
    fragment = ("#version 330 core\n" + library_source([lobe.key]) + "\n" + from_n_library([from_n_call(key)])
                + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
                "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
                f"    result = {lobe.function}(p.x, {call});\n}}\n")
    inputs = np.stack([x, np.full_like(x, n)], axis=-1)
    return evaluator.run(evaluator.program(fragment), inputs, 1, {})[..., 0].astype(np.float64)


def test_the_call_names_the_form():
    assert from_n_call("combined:monomial") == "cubicbrdf_combined_monomial_from_n(n)"
    assert from_n_call("combined") == "cubicbrdf_combined_from_n(n)"


@pytest.mark.gl
@pytest.mark.parametrize("model", FORMS)
def test_in_shader_monomial_coefficients_fail_like_the_paper_form_itself(evaluator, gl, model):
    x = np.linspace(0, 1, 4001).astype(np.float32)
    assert np.array_equal(_in_shader(evaluator, model, x, 1.0), x.astype(np.float64))  # n = 1: exactly x
    for n in (2.0, 5.0, 25.0, 64.0, 256.0, 1000.0):
        keep = x >= 0.5 ** (1 / n) if model == "cubic" else np.ones(x.shape, bool)  # the cubic's own zone
        ref = cubicbrdf.lobe(x.astype(np.float64), n, model, form="monomial")
        got = np.abs(_in_shader(evaluator, model, x, n) - ref)[keep].max()
        host = np.abs(evaluator.evaluate(x, n, model, form="monomial") - ref)[keep].max()  # float64 coefficients
        # the same order as the monomial form's own float32 error with the host's coefficients
        assert got <= 10 * host + 1e-6, (model, n, got, host)
    if model != "tail":  # the cubic's n^2 coefficients: the paper's form fails in float32, in the shader too
        assert got > 1e-2, (model, got)


@pytest.mark.gl
def test_a_mapped_object_renders_with_a_monomial_form(gl_context):
    from cubicbrdf.render.gl import Renderer
    from cubicbrdf.render.scene import builtin_scene

    scene = builtin_scene("default")
    mapped = [i for i, o in enumerate(scene.objects) if o.exponent_map is not None]
    assert mapped
    images = {}
    with Renderer(gl_context) as renderer:
        for model in ("combined", "combined:monomial"):
            objects = tuple(dataclasses.replace(o, material=dataclasses.replace(o.material, model=model))
                            for o in scene.objects)
            images[model] = renderer.render(dataclasses.replace(scene, objects=objects), 160, 90).linear
    d = np.abs(images["combined"] - images["combined:monomial"])
    assert 0 < d.max() < 0.1  # the same lobe, apart from the monomial form's float32 error
