"""The JavaScript translation (cubicbrdf.glsl.javascript): structure, refusals, and values in chromium's V8
against numpy (float64) for every model at sampled x and n in [1, 1e4]."""

from __future__ import annotations

import re

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.glsl import library_source, operation_counts
from cubicbrdf.glsl.in_shader import from_n_call, from_n_library, from_n_operation_counts
from cubicbrdf.glsl.javascript import javascript_module, to_javascript
from cubicbrdf.lobes import registry

from _browser import browser, page, static_server  # noqa: F401  (pytest fixtures)

WITH_FROM_N = [name for name, m in registry().items() if m.shader().from_n]
TOLERANCE = 1e-6
"""Absolute, scaled by max(1, |f|) (the pieces cubic and tail exceed 1 outside their zones)."""


def _glsl_functions(names) -> list[str]:
    src = library_source(names) + "\n" + from_n_library([from_n_call(m) for m in names])
    return re.findall(r"^\w+ (cubicbrdf_\w+)\(", src, re.M)


def test_every_glsl_function_is_exported_once():
    text = javascript_module()
    exported = re.findall(r"^export function (\w+)\(", text, re.M)
    assert sorted(exported) == sorted(_glsl_functions(WITH_FROM_N))
    assert len(exported) == len(set(exported))
    assert "cubicbrdf_combined_from_n" in exported and "cubicbrdf_poly8_support" in exported


def test_models_in_registry_order_with_their_operation_counts():
    text = javascript_module()
    assert re.findall(r"^  (\w+): Object\.freeze\(\{$", text, re.M) == WITH_FROM_N
    assert "exact" in WITH_FROM_N
    for name in WITH_FROM_N:
        block = text[text.index(f"  {name}: Object.freeze({{"):]
        ops = re.search(r"ops: Object\.freeze\((\{.*?\})\)", block).group(1)
        assert eval(ops) == operation_counts(name)  # noqa: S307 - our own JSON literal
        from_n_ops = re.search(r"fromNOps: Object\.freeze\((\{.*?\})\)", block).group(1)
        assert eval(from_n_ops) == from_n_operation_counts(name)  # noqa: S307


def test_one_model_carries_the_reference():
    text = javascript_module("rational4")
    assert re.findall(r"^  (\w+): Object\.freeze\(\{$", text, re.M) == ["exact", "rational4"]
    assert "export function cubicbrdf_rational4_from_n(n)" in text
    assert "cubicbrdf_combined(" not in text


def test_default_export_holds_every_model_and_names_the_recommended_one(tmp_path):
    """`export --format javascript` with no --model: every model, DEFAULT_MODEL the recommended one."""
    from cubicbrdf.cli import main

    out = tmp_path / "cubicbrdf.js"
    assert main(["export", "--format", "javascript", "-o", str(out)]) == 0
    text = out.read_text()
    assert text == javascript_module("all")
    assert re.findall(r"^  (\w+): Object\.freeze\(\{$", text, re.MULTILINE) == WITH_FROM_N
    assert f'export const DEFAULT_MODEL = "{cubicbrdf.RECOMMENDED_METHOD}";' in text
    assert 'export const DEFAULT_MODEL = "rational4";' in javascript_module("rational4")


def test_every_model_has_a_colour_of_its_own():
    """The registry's colours (figures, the explorer's swatches and curves, MODELS[name].colour) are unique
    per model; a form with a colour of its own (combined:monomial) differs from every model's too."""
    from matplotlib.colors import to_hex

    colours = {}
    for name, model in registry().items():
        colours[name] = to_hex(model.colour())
        for form, colour in model.colours.items():
            if form not in ("", "stable"):
                colours[f"{name}:{form}"] = to_hex(colour)
    shared = {c: [k for k, v in colours.items() if v == c] for c in colours.values()}
    assert all(len(keys) == 1 for keys in shared.values()), {c: k for c, k in shared.items() if len(k) > 1}
    text = javascript_module()
    assert sorted(re.findall(r'colour: "(#[0-9a-f]{6})"', text)) == sorted(colours[m] for m in WITH_FROM_N)


def test_bad_model_names_are_errors():
    with pytest.raises(ValueError, match="unknown method 'phong'"):
        javascript_module("phong")


@pytest.mark.parametrize(
    "source, message",
    [
        ("vec3 f(vec3 v) { return v; }", "vector type 'vec3' has no JavaScript translation"),
        ("float f(float x) { return tanh(x); }", "GLSL function 'tanh' has no JavaScript translation"),
        ("void f(out float x) { x = 1.0; }", "out parameters have no JavaScript translation"),
        ("float f(float x) { int k = 7; return x * float(k / 2); }",
         "'int k': integer variables other than loop counters have no faithful JavaScript translation"),
        ("float f(int k) { return 1.0; }", "'int k': integer variables"),
    ],
)
def test_outside_the_subset_is_refused(source, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        to_javascript(source)


def test_translation_of_the_subset():
    code, helpers = to_javascript(
        "struct S {\n    float a;    // the a\n};\n\n"
        "S g(float n) {\n    S c;\n    c.a = exp2(n);\n    return c;\n}\n"
        "float f(float x, S c) {\n    for (int i = 0; i < 2; ++i) { x = mix(x, c.a, 0.5); }\n"
        "    return atan(x, 1.0) + atan(x); // atan(y, x)\n}"
    )
    assert "@property {number} a the a" in code
    assert "export function g(n) {\n    let c = {};\n    c.a = glsl_exp2(n);" in code
    assert "for (let i = 0; i < 2; ++i) { x = glsl_mix(x, c.a, 0.5); }" in code
    assert "return Math.atan2(x, 1.0) + Math.atan(x); // atan(y, x)" in code
    assert helpers == ["mix", "exp2"]


def _sample_points():
    x = np.unique(np.concatenate([np.linspace(0.0, 1.0, 201), 1.0 - np.logspace(-9, 0, 60)]))
    n = np.unique(np.concatenate([np.logspace(0, 4, 25), np.arange(1.0, 11.0), [7.5, 25.0, 500.0]]))
    return x, n


@pytest.mark.slow
def test_values_in_chromium_match_numpy(tmp_path, page):  # noqa: F811
    (tmp_path / "cubicbrdf.js").write_text(javascript_module())
    (tmp_path / "index.html").write_text('<!doctype html><link rel="icon" href="data:,"><title>js</title>')
    x, n = _sample_points()
    with static_server(tmp_path) as url:
        page.goto(url + "index.html")
        result = page.evaluate(
            """async ([xs, ns]) => {
                const {MODELS} = await import('./cubicbrdf.js');
                const out = {};
                for (const [name, m] of Object.entries(MODELS)) out[name] = ns.map(n => xs.map(x => m.evaluate(x, n)));
                out.power_k_k3 = ns.map(n => xs.map(x => MODELS.power_k.evaluate(x, n, {k: 3})));
                const errors = [];
                for (const bad of [[0.9, 0.5], [0.9, NaN], [0.9, Infinity]]) {
                    try { MODELS.combined.evaluate(...bad); } catch (e) { errors.push(e.name + ': ' + e.message); }
                }
                try { MODELS.power_k.evaluate(0.9, 5, {q: 1}); } catch (e) { errors.push(e.name + ': ' + e.message); }
                return {out, errors, keys: Object.keys(MODELS)};
            }""",
            [x.tolist(), n.tolist()],
        )
    assert page.errors == []
    assert result["keys"] == WITH_FROM_N
    worst = {}
    for name in [*WITH_FROM_N, "power_k_k3"]:
        js = np.array(result["out"][name])
        method, options = ("power_k", {"k": 3.0}) if name == "power_k_k3" else (name, {})
        ref = cubicbrdf.lobe(x[None, :], n[:, None], method, **options)
        worst[name] = float(np.max(np.abs(js - ref) / np.maximum(1.0, np.abs(ref))))
    assert max(worst.values()) < TOLERANCE, worst
    assert result["errors"] == [
        "RangeError: n must be a finite real number >= 1, got 0.5",
        "RangeError: n must be a finite real number >= 1, got NaN",
        "RangeError: n must be a finite real number >= 1, got Infinity",
        "TypeError: model 'power_k': unknown option 'q' (options: 'k')",
    ]


@pytest.mark.slow
def test_bad_options_are_refused_as_in_python(tmp_path, page):  # noqa: F811
    # power_k's k = 0 gave 0 and k = -1 NaN (Python refuses both); 'toString' passed as an option (inherited key)
    (tmp_path / "cubicbrdf.js").write_text(javascript_module("power_k"))
    (tmp_path / "index.html").write_text('<!doctype html><link rel="icon" href="data:,"><title>js</title>')
    with static_server(tmp_path) as url:
        page.goto(url + "index.html")
        errors = page.evaluate(
            """async () => {
                const {MODELS} = await import('./cubicbrdf.js');
                const out = [];
                for (const bad of [{k: 0}, {k: -1}, {k: "3"}, {toString: 3}, null]) {
                    try { MODELS.power_k.evaluate(0.9, 25, bad); out.push('accepted'); }
                    catch (e) { out.push(e.name + ': ' + e.message); }
                }
                out.push(MODELS.power_k.evaluate(0.9, 25, {k: 2.5}));
                return out;
            }""")
    assert page.errors == []
    with pytest.raises(ValueError, match="k must be a finite real number >= 1"):
        cubicbrdf.lobe(0.9, 25, "power_k", k=0)
    assert errors[:5] == [
        "RangeError: model 'power_k': option 'k' must be a finite number >= 1, got 0",
        "RangeError: model 'power_k': option 'k' must be a finite number >= 1, got -1",
        "RangeError: model 'power_k': option 'k' must be a finite number >= 1, got 3",
        "TypeError: model 'power_k': unknown option 'toString' (options: 'k')",
        "TypeError: model 'power_k': options must be an object, got null",
    ]
    assert errors[5] == pytest.approx(float(cubicbrdf.lobe(0.9, 25, "power_k", k=2.5)), rel=1e-6)
