"""The model unit: every registered model has every artefact, and a model from outside the package works everywhere.

Later issues (per-pixel exponents, the explorer, physically based, CUDA, new
models) each add an artefact per model: this walk is where they add it.
"""

from __future__ import annotations

import re
import subprocess
import textwrap
import warnings

import numpy as np
import pytest

import cubicbrdf
from _reference import mp_reference
from _support import variant_params
from cubicbrdf.glsl import SHADER_LOBES, glsl_source, library_source, operation_counts, shader_uniforms
from cubicbrdf.lobes import LOBE_METHODS, model_key, models_tagged, parse_model_name, variants
from cubicbrdf.lobes.model import TAGS, Kernel, unregister

BUILT_IN = tuple(LOBE_METHODS)


@pytest.mark.parametrize("name", BUILT_IN)
def test_every_model_has_every_artefact(name):
    model = LOBE_METHODS[name]
    # a kernel, or a stated reason
    assert model.kernel is not None or model.kernel_reason
    source = glsl_source(model.glsl)
    for form, spec in model.shaders.items():
        key = model_key(name, {"form": form})
        if model.kernel is not None:  # its declaration: plain functions, compiled by cubicbrdf.kernels
            kernel = model.compiled_kernel(model.resolve_options({"form": form} if form else {}))
            assert isinstance(kernel, Kernel) and not hasattr(kernel.piece, "py_func"), (key, kernel)
        # the shader struct has exactly the coefficient record's fields, in order
        struct = re.search(rf"^struct {spec.struct} \{{(.*?)^\}};", source, re.M | re.S)
        assert struct, (key, spec.struct)
        assert tuple(re.findall(r"^\s*float (\w+);", struct.group(1), re.M)) == spec.fields
        assert re.search(rf"^float {spec.function}\(float x, {spec.struct} \w+\)", source, re.M), key
        assert set(operation_counts(name, **({"form": form} if form else {}))) >= {"add", "mul", "fma"}
        record = model.coefficients(25.0, **({"form": form} if form else {}))
        assert record._fields == spec.fields and all(np.isfinite(v) for v in record)
        assert list(shader_uniforms(name, 25.0, **({"form": form} if form else {}))) == list(spec.fields)
        assert SHADER_LOBES[key].function == spec.function
    # an in-shader from_n for the default form (BRDF Explorer, per-pixel exponents)
    from_n = model.shader().from_n
    assert from_n and re.search(rf"\b{from_n}\(float n", glsl_source("from_n") + source)
    # an independent oracle (tests/_reference.py) agrees with the numpy model
    for x in (0.5, 0.97):
        assert float(mp_reference(name, x, 25.0, k=model.options.get("k", 4))) == pytest.approx(
            float(cubicbrdf.lobe(x, 25.0, name)), rel=1e-9, abs=1e-12)
    # where it belongs: the analysis and the demo table (a family with a free option is shown by its presets)
    assert model.tags <= set(TAGS)
    if not (set(model.options) - {"form"}):
        assert model.tags & {"reference", "epicentre", "tail", "whole_lobe"}, name
        assert "demo" in model.tags, name
    from matplotlib.colors import is_color_like

    assert is_color_like(model.colour())


def test_models_drawn_together_have_distinct_colours():
    from cubicbrdf import analysis
    from cubicbrdf.plotting import COLOURS

    for drawn in (models_tagged("error_plots"), analysis.FLOAT16_MODELS, models_tagged("whole_lobe")):
        colours = [COLOURS[m] for m in drawn]
        assert len(set(colours)) == len(colours), dict(zip(drawn, colours))


def test_derived_tables_follow_the_registry():
    from cubicbrdf import analysis
    from cubicbrdf.glsl.brdf_explorer import brdf_explorer_models

    assert set(SHADER_LOBES) == set(variants())
    assert brdf_explorer_models() == BUILT_IN
    assert analysis.EPICENTRE_MODELS == models_tagged("epicentre")
    assert "combined:monomial" in analysis.FLOAT16_MODELS
    assert cubicbrdf.RECOMMENDED_METHOD == models_tagged("recommended")[0] == "exp2poly"
    # the CPU choice by measured cost among the models that meet the accuracy goals
    assert cubicbrdf.RECOMMENDED_METHOD == cubicbrdf.recommended_method("cpu")


def test_one_spelling_of_a_variant_everywhere():
    from cubicbrdf.analysis import float16_errors
    from cubicbrdf.render.scene import Material

    assert parse_model_name("combined:monomial") == ("combined", {"form": "monomial"})
    assert float(cubicbrdf.lobe(0.9, 25, "combined:monomial")) == float(cubicbrdf.lobe(0.9, 25, "combined", form="monomial"))
    assert Material(model="combined:monomial").label == "combined:monomial"
    assert shader_uniforms("combined:monomial", 25.0) == shader_uniforms("combined", 25.0, form="monomial")
    with pytest.raises(ValueError, match="contradicts"):
        cubicbrdf.lobe(0.9, 25, "combined:monomial", form="stable")
    with pytest.raises(ValueError, match="has no forms"):
        cubicbrdf.lobe(0.9, 25, "exact:monomial")
    # the old spelling of the analysis JSON keys and plot labels is still read, with a warning
    with pytest.warns(DeprecationWarning, match="write 'combined:monomial'"):
        got = float16_errors([100.0], models=["combined_monomial"])
    assert list(got) == ["combined:monomial"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        float16_errors([100.0], models=["combined:monomial"])


# -- a model from outside the package, with no other edit -------------------------------------------------

MODEL_PY = '''
"""x^n written as exp2(n log2 x): a throw-away model for the registry test."""
from typing import NamedTuple

import numpy as np

from cubicbrdf.lobes import Kernel, LobeModel, shader_spec


class Mypow(NamedTuple):
    n: np.ndarray


def coefficients(n, **_):
    return Mypow(np.asarray(n, dtype=np.float64))


def value(x, n):
    with np.errstate(divide="ignore"):
        return np.where(x > 0, np.exp2(n * np.log2(x)), 0).astype(x.dtype)


def derivative(x, n):
    return (n * np.power(x, n - 1)).astype(x.dtype)


def piece(x, n):  # compiled by cubicbrdf.kernels on first use: no numba import here
    return np.exp2(n * np.log2(x)) if x > 0 else x * 0


MODEL = LobeModel(
    "mypow", value, derivative, "x^n via exp2", "the registry test",
    shaders={"": shader_spec("mypow_lobe", "MypowLobe", coefficients, Mypow, "mypow_from_n")},
    glsl="GLSL_PATH", kernel=Kernel(piece), tags={"whole_lobe", "demo"}, colours={"": "tab:cyan"},
)
'''

MODEL_GLSL = '''
// x^n as exp2(n log2 x), for the registry test.
struct MypowLobe {
    float n;
};

// ops: add=0 mul=1 fma=0 div=0 rcp=0 transcendental=2 compare=1 select=1 (+ clamp)
float mypow_lobe(float x, MypowLobe c) {
    x = clamp(x, 0.0, 1.0);
    return x > 0.0 ? exp2(c.n * log2(x)) : 0.0;
}

MypowLobe mypow_from_n(float n) {
    MypowLobe c;
    c.n = n;
    return c;
}
'''


@pytest.fixture
def mypow(tmp_path):
    glsl = tmp_path / "mypow.glsl"
    glsl.write_text(textwrap.dedent(MODEL_GLSL))
    py = tmp_path / "mypow.py"
    py.write_text(MODEL_PY.replace("GLSL_PATH", str(glsl)))
    (model,) = cubicbrdf.register_model(py)
    yield model
    unregister("mypow")
    import sys

    for name in [m for m in sys.modules if m.startswith("cubicbrdf.lobes._outside_mypow_")]:
        sys.modules.pop(name)


def test_a_model_from_outside_works_everywhere(mypow, tmp_path, tool, gl_context):
    from cubicbrdf.analysis import whole_lobe_errors
    from cubicbrdf.glsl.export import export_source
    from cubicbrdf.render.gl import Renderer
    from cubicbrdf.render.scene import builtin_scene

    x = np.linspace(0, 1, 1 << 17, dtype=np.float32)
    # evaluated by lobe, on numpy and on its compiled kernel
    expected = cubicbrdf.lobe(x, 25.0, "exact")
    np.testing.assert_allclose(cubicbrdf.lobe(x, 25.0, "mypow", backend="numpy"), expected, atol=2e-6)
    np.testing.assert_allclose(cubicbrdf.lobe(x, 25.0, "mypow", backend="numba"), expected, atol=2e-6)
    # exported and compiled by glslangValidator (a fragment shader that calls it)
    library = export_source("mypow", "glsl")
    assert "float mypow_lobe(float x, MypowLobe c)" in library and "mypow" in library_source(["mypow"])
    frag = tmp_path / "use.frag"
    frag.write_text("#version 330 core\n" + library + "\nuniform MypowLobe u;\nout vec4 o;\n"
                    "void main() { o = vec4(mypow_lobe(0.5, cubicbrdf_load_mypow_lobe(u))); }\n")
    res = subprocess.run([tool("glslangValidator"), str(frag)], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    # in the analysis, by its tag
    errors = whole_lobe_errors([5.0, 25.0])
    assert "mypow" in errors and float(np.nanmax(errors["mypow"].value)) < 1e-6
    # rendered like exact
    scene = builtin_scene("spheres")
    with Renderer(gl_context, samples=1) as r:
        mine = r.render(scene.with_overrides("mypow", 25.0), 48, 32).linear
        ref = r.render(scene.with_overrides("exact", 25.0), 48, 32).linear
    assert float(np.abs(mine - ref).max()) < 1e-4
    # and it is in the demo table and BRDF Explorer's model list
    from cubicbrdf.cli.core import _demo_table
    from cubicbrdf.glsl.brdf_explorer import brdf_explorer_models, brdf_file

    assert "mypow" in _demo_table().splitlines()[0]
    assert "mypow" in brdf_explorer_models() and "mypow_lobe(x, mypow_from_n(n))" in brdf_file("mypow")


def test_register_model_refuses_bad_models(tmp_path):
    from dataclasses import replace

    with pytest.raises(ValueError, match="already registered"):
        cubicbrdf.register_model(LOBE_METHODS["exact"])
    with pytest.raises(ValueError, match="unknown tags"):
        replace(LOBE_METHODS["exact"], name="x2", tags={"shiny"})
    with pytest.raises(ValueError, match="kernel_reason"):
        replace(LOBE_METHODS["exact"], name="x2", kernel=None)
    empty = tmp_path / "empty.py"
    empty.write_text("x = 1\n")
    with pytest.raises(ValueError, match="declares neither MODEL nor MODELS"):
        cubicbrdf.register_model(empty)
    with pytest.raises(ValueError, match="a LobeModel or a .py file"):
        cubicbrdf.register_model(tmp_path / "missing.py")


def _outside_modules():
    import sys

    return {name for name in sys.modules if name.startswith("cubicbrdf.lobes._outside_")}


def test_register_model_leaves_nothing_behind_when_it_fails(tmp_path):
    import sys

    import json as json_module

    before = _outside_modules()
    clash = tmp_path / "json.py"
    clash.write_text("x = 1\n")
    with pytest.raises(ValueError, match="declares neither MODEL nor MODELS"):
        cubicbrdf.register_model(clash)
    assert sys.modules["json"] is json_module and hasattr(json_module, "dumps")
    empty = tmp_path / "nomodel_here.py"
    empty.write_text("x = 1\n")
    with pytest.raises(ValueError, match="declares neither"):
        cubicbrdf.register_model(empty)
    assert "nomodel_here" not in sys.modules
    two = tmp_path / "two_models.py"
    two.write_text("from dataclasses import replace\nfrom cubicbrdf import LOBE_METHODS\n"
                   "MODELS = (replace(LOBE_METHODS['exact'], name='fresh_one'), LOBE_METHODS['schlick'])\n")
    with pytest.raises(ValueError, match="'schlick' is already registered"):
        cubicbrdf.register_model(two)
    assert "fresh_one" not in LOBE_METHODS and "two_models" not in sys.modules
    assert _outside_modules() == before


def test_a_failed_replace_restores_the_registry_exactly(tmp_path):
    """A file that replaces a built-in and then fails puts the built-in back, in its place."""
    before = list(LOBE_METHODS.items())
    bad = tmp_path / "bad_replace.py"
    bad.write_text("from dataclasses import replace\nfrom cubicbrdf import LOBE_METHODS\n"
                   "MODELS = (replace(LOBE_METHODS['exact'], name='combined', label='mine'), 'not a model')\n")
    with pytest.raises(TypeError, match="model must be a LobeModel, got str"):
        cubicbrdf.register_model(bad, replace=True)
    assert list(LOBE_METHODS.items()) == before
    assert float(cubicbrdf.lobe(0.5, 25)) == float(cubicbrdf.combined_lobe(0.5, 25))
    raises = tmp_path / "raises_late.py"  # the file's own code fails after a replacing registration
    raises.write_text("from dataclasses import replace\nimport cubicbrdf\n"
                      "cubicbrdf.register_model(replace(cubicbrdf.LOBE_METHODS['exact'], name='schlick'), replace=True)\n"
                      "raise TypeError('broken model file')\n")
    with pytest.raises(TypeError, match="broken model file"):
        cubicbrdf.register_model(raises, replace=True)
    assert list(LOBE_METHODS.items()) == before


@pytest.mark.parametrize("stem", ["tomllib", "moderngl", "trimesh", "mitsuba", "cubicbrdf_shadow"])
def test_a_model_file_shadows_no_module(tmp_path, stem):
    """An outside model file is loaded under a private name: its stem never becomes a module."""
    import sys

    before = set(sys.modules)
    path = tmp_path / f"{stem}.py"
    path.write_text("from dataclasses import replace\nfrom cubicbrdf import LOBE_METHODS\n"
                    f"MODEL = replace(LOBE_METHODS['exact'], name='shadow_test_{stem}')\nSEEN_AS = __name__\n")
    (model,) = cubicbrdf.register_model(path)
    (private,) = set(sys.modules) - before
    try:
        assert private.startswith(f"cubicbrdf.lobes._outside_{stem}_") and sys.modules[private].SEEN_AS == private
        assert stem not in set(sys.modules) - before
        assert not {m for m in set(sys.modules) - before if "." not in m}  # no new top-level module at all
        if stem == "tomllib":  # what a shadowing file used to break
            from cubicbrdf.render.scene import load_scene

            scene_file = tmp_path / "s.toml"
            scene_file.write_text('[camera]\neye = [0, 0, 4]\n[[objects]]\nshape = "sphere"\n'
                                  'center = [0, 0, 0]\nradius = 1\n')
            assert load_scene(scene_file).objects[0].shape.radius == 1.0
    finally:
        unregister(model.name)
        sys.modules.pop(private, None)


def test_a_kernel_named_by_the_file_stem_still_loads(tmp_path):
    """A kernel written by hand: ``kernel`` names a module with ``_value``; the file's stem names the file itself."""
    import sys

    py = tmp_path / "byhand.py"
    py.write_text("from dataclasses import replace\nimport numpy as np\nfrom cubicbrdf import LOBE_METHODS\n"
                  "def _value(x, n):\n    return np.clip(x, 0, 1) ** n * 0.5\n"
                  "MODEL = replace(LOBE_METHODS['exact'], name='byhand', kernel='byhand')\n")
    (model,) = cubicbrdf.register_model(py)
    try:
        assert model.kernel.startswith("cubicbrdf.lobes._outside_byhand_")
        x = np.linspace(0, 1, 64)
        np.testing.assert_array_equal(cubicbrdf.lobe(x, 25.0, "byhand", backend="numba"), x ** 25 * 0.5)
    finally:
        unregister("byhand")
        sys.modules.pop(model.kernel, None)


RESERVED = ["all", "constructor", "prototype", "__proto__", "toString", "hasOwnProperty", "_private", "two__words",
            "trailing_", "9lives", "caf\u00e9", "with-dash", "with space", ""]


@pytest.mark.parametrize("name", RESERVED)
def test_reserved_and_non_plain_names_are_refused(name):
    from dataclasses import replace

    before = list(LOBE_METHODS.items())
    if name in ("all", "constructor", "prototype"):
        message = f"model name {name!r} is reserved (reserved: all, constructor, prototype)"
    else:
        message = ("model name must be lower-case ASCII letters, digits and single underscores between them, "
                   f"starting with a letter (as 'my_pow2'), got {name!r}")
    with pytest.raises(ValueError) as info:
        cubicbrdf.register_model(replace(LOBE_METHODS["exact"], name=name))
    assert str(info.value) == message
    assert list(LOBE_METHODS.items()) == before


def test_variant_spellings_normalise_to_one():
    assert parse_model_name("combined:MONOMIAL") == parse_model_name(" combined : monomial ") == ("combined", {"form": "monomial"})
    assert parse_model_name("combined:stable") == parse_model_name("combined") == ("combined", {})
    assert float(cubicbrdf.lobe(0.9, 25, "combined:MONOMIAL", form="monomial")) == float(
        cubicbrdf.lobe(0.9, 25, "combined", form="monomial"))


# -- what a model declares to cubicbrdf.physical holds ------------------------------------------------------


CAPABILITY_N = np.array([1.0, 1.5, 2.0, 2.3, 2.6, 3.0, 4.0, 6.0, 9.0, 25.0, 300.0, 1e4])


def _lobe_at_gap(model, resolved, u, n):
    """max(f(1 - u), 0) in float64 on a grid of u, for one n."""
    return np.maximum(model.value(1 - u, np.asarray(n, dtype=np.float64), **resolved), 0)


@pytest.mark.parametrize("method,options", variant_params() + [pytest.param("power_k", {"k": 1.5}, id="power_k-k1.5")])
def test_declared_kinks_are_where_the_lobe_starts_or_stops(method, options):
    """Every declared kink is where max(f, 0) turns to 0 (or a derivative jumps), and there is no other such point.

    The lobe is sampled on a dense geometric grid of u = 1 - x, up to where x^n would underflow (an underflow to 0 is
    no end of the lobe): every change between f > 0 and f <= 0 on the grid must be bracketed by a declared kink, and
    across every declared kink (u (1 -+ 1e-6)) either that change happens or the derivative jumps by > 1e-3 relative.
    """
    from cubicbrdf.lobes import resolve_model

    model, resolved = resolve_model(method, options)
    for n in CAPABILITY_N:
        kinks = np.array([]) if model.kinks is None else np.asarray(model.kinks(np.array([n]), **resolved))
        assert kinks.ndim == (1 if model.kinks is None else 2), kinks.shape
        kinks = kinks[np.isfinite(kinks)].reshape(-1)
        assert np.all((kinks > 0) & (kinks < 1)), (n, kinks)
        top = min(1 - 1e-3, -np.expm1(-200 * np.log(10) / n))
        u = np.geomspace(1e-12, top, 20001)
        positive = _lobe_at_gap(model, resolved, u, n) > 0
        for i in np.flatnonzero(positive[1:] != positive[:-1]):
            assert np.any((kinks >= u[i] * (1 - 1e-9)) & (kinks <= u[i + 1] * (1 + 1e-9))), (
                f"{method} {options} n={n}: the lobe starts or stops in u in [{u[i]}, {u[i + 1]}], no kink declared")
        for k in kinks:
            if k > top:
                continue
            side = k * np.array([1 - 1e-6, 1 + 1e-6])
            starts_or_stops = len(set((_lobe_at_gap(model, resolved, side, n) > 0).tolist())) == 2
            slope = model.derivative(1 - side, np.asarray(n), **resolved) * (_lobe_at_gap(model, resolved, side, n) > 0)
            jumps = abs(slope[1] - slope[0]) > 1e-3 * max(abs(slope).max(), 1e-300)
            assert starts_or_stops or jumps, f"{method} {options} n={n}: declared kink u={k} is smooth"


@pytest.mark.parametrize("method,options", variant_params())
def test_declared_closed_forms_equal_quadrature_and_sample_their_own_pdf(method, options):
    """A declared closed-form moment or c_n equals the quadrature to 1e-10, a declared sampler draws its pdf, which
    is c_n max(f, 0) N.H (its CDF at the drawn u, by 64-point Gauss-Legendre, is xi to 1e-10)."""
    from cubicbrdf.lobes import resolve_model
    from cubicbrdf.physical import half_vector_pdf, normalization, sample_half_vector, sampling_kind
    from cubicbrdf.physical.normalization import _quadrature_moment

    model, resolved = resolve_model(method, options)
    n = np.geomspace(1, 1e6, 25)
    if model.closed_form_moment is not None or model.closed_form_normalization is not None:
        quadrature = _quadrature_moment(model, n, resolved)
    if model.closed_form_moment is not None:
        np.testing.assert_allclose(model.closed_form_moment(n, **resolved), quadrature, rtol=1e-10)
    if model.closed_form_normalization is not None:
        np.testing.assert_allclose(model.closed_form_normalization(n, **resolved), 1 / (2 * np.pi * quadrature),
                                   rtol=1e-10)
        assert np.array_equal(normalization(n, method, **options), model.closed_form_normalization(n, **resolved))
    sampler = model.closed_form_sampler
    assert sampling_kind(method, **options) == ("table" if sampler is None else "closed form")
    if sampler is None:
        return
    mu = np.linspace(0, 1, 101)[:, None]
    for nj in (1.0, 3.7, 25.0, 1e4):
        want = normalization(nj, method, **options) * _lobe_at_gap(model, resolved, 1 - mu, nj) * mu
        np.testing.assert_allclose(sampler.pdf(mu, np.float64(nj), **resolved), want, rtol=1e-12, atol=1e-300)
        xi = np.array([0.01, 0.1, 0.5, 0.9, 0.99])
        gap = sampler.inverse_cdf(xi, np.float64(nj), **resolved)
        nodes, weights = np.polynomial.legendre.leggauss(64)
        up = gap[:, None] * (1 + nodes) / 2
        cdf = 2 * np.pi * np.sum(sampler.pdf(1 - up, np.float64(nj), **resolved) * weights, axis=1) * gap / 2
        np.testing.assert_allclose(cdf, xi, rtol=1e-10)
        h, pdf = sample_half_vector(xi, 0.25, nj, method, **options)
        np.testing.assert_array_equal(pdf, half_vector_pdf(h[:, 2], nj, method, **options))


def test_physical_asks_the_model_not_its_functions():
    """A model with exact's capabilities but its own value function is normalised and sampled in closed form (every
    n); one with exact's very value function but no declared capability is integrated and tabulated."""
    from dataclasses import replace

    from cubicbrdf.lobes import exact as exact_module
    from cubicbrdf.physical import hemisphere_moment, normalization, sampling_kind

    exact = LOBE_METHODS["exact"]

    def wrapped(x, n):
        return exact_module._value(x, n)

    declared = replace(exact, name="declared_pow", value=wrapped)
    bare = replace(exact, name="bare_pow", closed_form_moment=None, closed_form_normalization=None,
                   closed_form_sampler=None)
    cubicbrdf.register_model(declared)
    cubicbrdf.register_model(bare)
    try:
        big = np.array([25.0, 1e300])
        assert np.array_equal(normalization(big, "declared_pow"), (big + 2) / (2 * np.pi))
        assert sampling_kind("declared_pow") == "closed form" and sampling_kind("bare_pow") == "table"
        with pytest.raises(ValueError, match=r"n must be <= 1e\+08 for method 'bare_pow'"):
            normalization(big, "bare_pow")
        assert float(hemisphere_moment(25.0, "bare_pow")) == pytest.approx(1 / 27, rel=1e-10)
    finally:
        unregister("declared_pow")
        unregister("bare_pow")


def test_capability_fields_are_checked():
    from dataclasses import replace

    from cubicbrdf.lobes.model import ClosedFormSampler

    with pytest.raises(TypeError, match="model 'x2': kinks must be callable or None, got float"):
        replace(LOBE_METHODS["exact"], name="x2", kinks=0.5)
    with pytest.raises(TypeError, match="closed_form_sampler must be a ClosedFormSampler or None, got tuple"):
        replace(LOBE_METHODS["exact"], name="x2", closed_form_sampler=(abs, abs))
    assert isinstance(LOBE_METHODS["exact"].closed_form_sampler, ClosedFormSampler)


@pytest.mark.parametrize("key", variants())
def test_a_resolved_model_stands_for_its_name_everywhere(key):
    from cubicbrdf.glsl import shader_lobe
    from cubicbrdf.glsl.in_shader import from_n_options
    from cubicbrdf.lobes import ResolvedModel, resolve_model, resolved_model
    from cubicbrdf.physical import normalization

    choice = resolved_model(key)
    model, options = resolve_model(key)
    assert isinstance(choice, ResolvedModel) and choice.model is model and dict(choice.options) == options
    assert choice.key == key and resolved_model(choice) is choice and resolve_model(choice) == (model, options)
    assert choice == resolved_model(key.upper()) and hash(choice) == hash(resolved_model(key))
    with pytest.raises(TypeError):
        choice.options["form"] = "stable"  # read-only
    with pytest.raises(TypeError, match="go with a method name"):
        resolved_model(choice, {"k": 2.0})
    x = np.linspace(0, 1, 9)
    assert np.array_equal(cubicbrdf.lobe(x, 25.0, choice, backend="numpy"), cubicbrdf.lobe(x, 25.0, key, backend="numpy"))
    assert shader_uniforms(choice, 30.0) == shader_uniforms(key, 30.0) and shader_lobe(choice) == shader_lobe(key)
    assert from_n_options(choice) == from_n_options(key)
    assert normalization(30.0, choice) == normalization(30.0, key)


def test_bare_names_only_where_forms_are_not_taken():
    from cubicbrdf.lobes import ResolvedModel, get_model, resolved_model

    with pytest.raises(ValueError) as bare:
        resolved_model("combined:monomial", forms=False)
    with pytest.raises(ValueError) as looked_up:
        get_model("combined:monomial")
    assert str(bare.value) == str(looked_up.value)
    assert resolved_model("power_k", {"k": 2}) == ResolvedModel.of(LOBE_METHODS["power_k"], {"k": 2})
    assert get_model(resolved_model("combined:monomial")) is LOBE_METHODS["combined"]
