"""The example shader's per-fragment exponent: n from a roughness or gloss map, coefficients from n
in the shader. Compiled in every dialect for every model with in-shader coefficients, and run on the GL device
against numpy's shading with the convention's n."""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.glsl.device import GLLobeEvaluator
from cubicbrdf.glsl.export import export_source
from cubicbrdf.lobes import registry

from cubicbrdf.conventions import EXPONENT_CONVENTIONS as CONVENTIONS
MAPPED = [m.name for m in registry().values() if m.shader().from_n]


def _validate(tool, tmp_path, src: str, dialect: str) -> None:
    if dialect == "hlsl":
        path = tmp_path / "shader.hlsl"
        path.write_text(src)
        spv = tmp_path / "shader.spv"
        run = subprocess.run([tool("glslangValidator"), "-D", "-e", "main", "-S", "frag", "-V", "-o", str(spv),
                              str(path)], capture_output=True, text=True)
        assert run.returncode == 0, run.stdout + run.stderr
        run = subprocess.run([tool("spirv-val"), str(spv)], capture_output=True, text=True)
    else:
        path = tmp_path / "shader.frag"
        path.write_text(src)
        run = subprocess.run([tool("glslangValidator"), str(path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize("dialect", ["glsl", "glsl-es", "hlsl"])
@pytest.mark.parametrize("model", MAPPED)
def test_every_mapped_example_shader_compiles(tool, tmp_path, model, dialect):
    convention = CONVENTIONS[MAPPED.index(model) % len(CONVENTIONS)]  # each convention over the models
    src = export_source(model, dialect, shader=True, exponent_map=convention)
    assert f"cubicbrdf_exponent_from_{convention}(" in src
    assert not re.search(r"^uniform \w+ u_lobe;|^\s+Cubicbrdf\w+ u_lobe;", src, re.M)  # n per fragment
    _validate(tool, tmp_path, src, dialect)


def test_free_options_become_uniforms():
    src = export_source("power_k", "glsl", shader=True, exponent_map="gloss")
    assert "uniform float u_k;" in src and "cubicbrdf_power_k_from_n(n, u_k)" in src
    preset = export_source("power_k4", "glsl", shader=True, exponent_map="gloss")
    assert not re.search(r"\bu_k\b", preset) and re.search(r"cubicbrdf_power_k_from_n\(n, 4\.0\)", preset)


@pytest.mark.parametrize("kwargs, message", [
    ({"model": "combined", "fmt": "glsl", "exponent_map": "gloss"}, "needs --shader"),
    ({"model": "combined", "fmt": "glsl", "shader": True, "exponent_map": "shiny"}, "'shiny'"),
])
def test_bad_exponent_maps_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        export_source(**kwargs)


def test_cli_writes_the_mapped_shader(tmp_path):
    from cubicbrdf.cli import main

    out = tmp_path / "rough.frag"
    assert main(["export", "--model", "rational4", "--format", "glsl", "--shader", "--exponent-map", "perceptual",
                 "-o", str(out)]) == 0
    assert "cubicbrdf_exponent_from_perceptual(texture(u_exponent_map, v_uv).r)" in out.read_text()
    assert main(["export", "--model", "rational4", "--format", "glsl", "--exponent-map", "perceptual",
                 "-o", str(tmp_path / "no.frag")]) == 2
    assert not (tmp_path / "no.frag").exists()


def _on_the_device(shader: str) -> str:
    """The mapped example shader with its inputs from a texel: (L.xyz, r); V = u_view, N = u_n."""
    inputs = "in vec3 v_normal;\nin vec3 v_to_light;\nin vec3 v_to_viewer;\nin vec2 v_uv;\nuniform sampler2D u_exponent_map;\n"
    assert shader.count(inputs) == 1 and shader.count("texture(u_exponent_map, v_uv).r") == 1
    shader = shader.replace(inputs, "vec3 v_normal;\nvec3 v_to_light;\nvec3 v_to_viewer;\nfloat v_r;\n")
    shader = shader.replace("texture(u_exponent_map, v_uv).r", "v_r")
    return shader.replace("void main() {", "void example_main() {") + (
        "uniform sampler2D u_x;\nuniform vec3 u_n;\nuniform vec3 u_view;\nvoid main() {\n"
        "    vec4 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0);\n"
        "    v_normal = u_n;\n    v_to_light = p.xyz;\n    v_to_viewer = u_view;\n    v_r = p.w;\n"
        "    example_main();\n}\n"
    )


@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


@pytest.mark.gl
@pytest.mark.parametrize("model", ["exact", "combined", "rational4", "poly8", "schlick", "sg"])
@pytest.mark.parametrize("convention", CONVENTIONS)
def test_mapped_example_shader_matches_numpy_on_the_device(evaluator, rng, model, convention):
    prog = evaluator.program(_on_the_device(export_source(model, "glsl", shader=True, exponent_map=convention)))
    material = {"k_a": 0.15, "k_d": 0.55, "k_s": 0.7, "ambient": (0.2, 0.3, 0.4), "light": (1.5, 1.0, 0.5),
                "diffuse_color": (0.9, 0.4, 0.2), "specular_color": (1.0, 0.9, 0.8)}
    count = 4096
    normal, view = np.float32((0.1, -0.2, 1.0)), np.float32((0.2, 0.1, 1.0))
    # lights around the mirror direction, so that every exponent's highlight is sampled
    mirror = 2 * np.dot(normal, view) / np.dot(normal, normal) * normal - view
    to_light = (mirror + rng.normal(scale=0.3, size=(count, 3))).astype(np.float32)
    r = rng.uniform(0, 1, size=count).astype(np.float32)
    uniforms = {"u_ka": material["k_a"], "u_kd": material["k_d"], "u_ks": material["k_s"],
                "u_ambient": material["ambient"], "u_light": material["light"],
                "u_diffuse_color": material["diffuse_color"], "u_specular_color": material["specular_color"],
                "u_n": tuple(normal), "u_view": tuple(view)}
    got = evaluator.run(prog, np.concatenate([to_light, r[:, None]], axis=-1), 4, uniforms)[:, :3]
    n = cubicbrdf.exponent_from_roughness(r.astype(np.float64), convention=convention)
    ref = cubicbrdf.shade(normal.astype(np.float64), to_light.astype(np.float64), view.astype(np.float64),
                          n, model, **material)
    err = np.abs(got - ref)
    # float32 directions and cosines move x^n by about n x 1e-7 (GLSL pow for exact): relative to n
    tolerance = 2e-4 + 2e-7 * n[:, None] * np.asarray(material["light"]) * material["k_s"]
    assert np.all(err <= tolerance), (model, convention, float(err.max()), float(n[np.argmax(err.max(1))]))
    assert err.max() > 0  # the device's float32 against float64: the harness compares something
