"""Shader export: every dialect compiles (each function called), GL and C agree with numpy."""

from __future__ import annotations

import re
import subprocess
from importlib import resources

import numpy as np
import pytest

from _support import require, unfused_mad_error
from cubicbrdf import lobe, shade, split_point
from cubicbrdf.cli import main
from cubicbrdf.glsl import SHADER_LOBES, glsl_source, library_source, operation_counts, shader_lobe, shader_uniforms
from cubicbrdf.glsl.brdf_explorer import BRDF_EXPLORER_MODELS, RESERVED_NAMES, brdf_file, parse_brdf
from cubicbrdf.render.evaluator import GLLobeEvaluator
from cubicbrdf.glsl.export import (
    EXPORT_FORMATS,
    ILLUMINATION_DIALECTS,
    export_source,
    illumination_source,
    table_source,
)
from cubicbrdf.glsl.translate import _C_NAMES, to_dialect
from cubicbrdf.lobes import resolved_model
from cubicbrdf.render.gl import _fragment_source

N_VALUES = (1, 2, 5, 25, 100, 256, 1000)
SIGNATURE = re.compile(r"^(?:static inline )?(\w+) (cubicbrdf_\w+)\(([^)]*)\)\s*\{", re.M)


def _method_form(key):
    method, _, form = key.partition(":")
    return method, ({"form": form} if form else {})


# ------------------------------------------------------------ compile every function
def _caller(library: str, dialect: str) -> str:
    """A fragment shader that calls every cubicbrdf_* function of ``library`` and uses each result."""
    structs = sorted(set(re.findall(r"^struct (\w+)", library, re.M)))
    uniforms = [f"uniform {s} u_{s};" for s in structs] + ["uniform float u_v;", "uniform int u_n;"]
    terms = []
    for ret, name, params in SIGNATURE.findall(library):
        args = []
        for param in filter(None, (p.strip() for p in params.split(","))):
            ptype = param.split()[0]
            args.append({"float": "u_v", "int": "u_n"}.get(ptype, f"u_{ptype}"))
        call = f"{name}({', '.join(args)})"
        if ret != "float":  # a struct: use its first field
            field = re.search(rf"struct {ret} \{{\s*float (\w+);", library).group(1)
            call = f"{call}.{field}"
        terms.append(call)
    assert terms, "no functions found"
    body = " + ".join(terms)
    if dialect == "hlsl":
        cbuffer = "cbuffer U : register(b0) {\n" + "\n".join(u.replace("uniform ", "") for u in uniforms) + "\n};"
        return f"{library}\n{cbuffer}\nfloat4 main() : SV_Target {{ return float4({body}, 0.0, 0.0, 1.0); }}\n"
    version = "#version 300 es\nprecision highp float;\nprecision highp int;" if dialect == "glsl-es" else "#version 330 core"
    return f"{version}\n{library}\n" + "\n".join(uniforms) + f"\nout vec4 o;\nvoid main() {{ o = vec4({body}); }}\n"


def _glslang(tool, tmp_path, source: str, dialect: str, stage="frag"):
    if dialect == "hlsl":
        src = tmp_path / "test.hlsl"
        src.write_text(source)
        spv = tmp_path / "test.spv"
        cmd = [tool("glslangValidator"), "-D", "-e", "main", "-S", stage, "-V", "-o", str(spv), str(src)]
        res = subprocess.run(cmd, capture_output=True, text=True)
        assert res.returncode == 0, res.stdout + res.stderr
        res = subprocess.run([tool("spirv-val"), str(spv)], capture_output=True, text=True)
        assert res.returncode == 0, res.stdout + res.stderr
        return
    src = tmp_path / f"test.{stage}"
    src.write_text(source)
    res = subprocess.run([tool("glslangValidator"), str(src)], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.parametrize("dialect", ["glsl", "glsl-es", "hlsl"])
def test_every_function_of_every_model_compiles(tool, tmp_path, dialect):
    library = export_source("all", dialect, table=True)
    source = _caller(library, dialect)
    names = {name for _, name, _ in SIGNATURE.findall(library)}
    # every lobe function and every table lookup is in the caller
    assert {lobe.function for lobe in SHADER_LOBES.values()} <= names
    assert {"cubicbrdf_combined_table", "cubicbrdf_cubic_table", "cubicbrdf_tail_table"} <= names
    _glslang(tool, tmp_path, source, dialect)


def test_a_broken_function_is_caught(tool, tmp_path):
    # the harness itself must be able to fail: an undefined identifier in one function
    good = export_source("tail", "glsl")
    library = good.replace("return alpha + beta * u;", "return alpha + beta * w;")
    assert library != good
    with pytest.raises(AssertionError):
        _glslang(tool, tmp_path, _caller(library, "glsl"), "glsl")


@pytest.mark.parametrize("dialect", ["glsl", "glsl-es", "hlsl"])
@pytest.mark.parametrize(
    "model, cosine",
    [(m, "blinn") for m in sorted(BRDF_EXPLORER_MODELS)] + [("combined", "phong"), ("exact", "phong")],
)
def test_example_fragment_shaders_compile(tool, tmp_path, dialect, model, cosine):
    _glslang(tool, tmp_path, export_source(model, dialect, shader=True, cosine=cosine), dialect)


def test_library_has_no_preprocessor_lines_and_one_copy_per_file():
    src = library_source(list(SHADER_LOBES))
    assert not [line for line in src.splitlines() if line.lstrip().startswith("#")]
    assert src.count("struct CubicbrdfCombined {") == 1


def test_hlsl_and_c_are_translations_of_the_glsl():
    glsl = library_source(["power_k8", "combined"])
    hlsl_code = "\n".join(line.partition("//")[0] for line in to_dialect(glsl, "hlsl").splitlines())
    assert "atan2(" in hlsl_code and "atan(" not in hlsl_code.replace("atan2(", "")
    c = to_dialect(glsl, "c")
    assert "typedef struct CubicbrdfCombined {" in c and "} CubicbrdfCombined;" in c
    assert "1.0f - x" in c and "atan2f(" in c
    # the dialects differ only by the documented token mapping
    inverse = {v: k for k, v in _C_NAMES.items()} | {"atan2f": "atan", "atanf": "atan"}
    back = re.sub(r"\b[A-Za-z_]\w*\b", lambda m: inverse.get(m.group(0), m.group(0)), c)
    back = re.sub(r"(\d)f\b", r"\1", back).replace("static inline ", "")
    back = re.sub(r"typedef struct (\w+) \{(.*?)\} \1;", r"struct \1 {\2};", back, flags=re.S)
    assert back == glsl


# ------------------------------------------------------------ the illumination model: one GLSL source
SHADER_SUFFIXES = (".glsl", ".tmpl", ".frag", ".vert", ".hlsl", ".hlsli")
# The illumination model's distinctive expressions, as any of its former copies wrote them:
# the diffuse cosine max(N.L, 0) and the ambient product Ia ka.
ILLUMINATION_PATTERNS = (
    re.compile(r"\bmax\(\s*(?:dot\(\s*N\s*,\s*L\s*\)|(?i:n_?(?:dot_?|d)?l))\s*,\s*0(?:\.0*)?f?\s*\)"),
    re.compile(r"(?i)\b(?:u_)?(?:ambient|i_?a)\s*\*\s*(?:u_)?k_?a\b"),
)


def _shader_code(text: str) -> str:
    """Shader text without its comments (the model's formula may be quoted in a comment)."""
    return re.sub(r"//[^\n]*", "", re.sub(r"/\*.*?\*/", "", text, flags=re.S))


def _package_shader_files() -> dict[str, str]:
    """Every GLSL/HLSL source of the package: relative path -> text."""
    found, stack = {}, [(resources.files("cubicbrdf"), "")]
    while stack:
        folder, prefix = stack.pop()
        for entry in folder.iterdir():
            if entry.is_dir():
                stack.append((entry, f"{prefix}{entry.name}/"))
            elif entry.name.endswith(SHADER_SUFFIXES):
                found[prefix + entry.name] = entry.read_text()
    return found


def test_illumination_patterns_catch_the_former_copies():
    # the harness itself must be able to fail: each way the model was written before
    for code in ("u_light * (u_kd * max(ndl, 0.0) * u_diffuse_color + u_ks * spec * u_specular_color)",
                 "colour += u_light_rgb[i].rgb * (kd_cd * max(NL, 0.0) + ks_cs * f);",
                 "float d = max(dot(N, L), 0.0);", "float d = max(n_dot_l, 0);"):
        assert ILLUMINATION_PATTERNS[0].search(code), code
    for code in ("vec3 c = u_ambient * u_ka * u_diffuse_color", "m.ambient = ambient * k_a * diffuse_color;"):
        assert ILLUMINATION_PATTERNS[1].search(code), code
    assert not ILLUMINATION_PATTERNS[0].search("float t = -b - sqrt(max(b * b - c, 0.0)); max(dot(N, H), 0.0)")
    assert not ILLUMINATION_PATTERNS[0].search(_shader_code("// I = Ia ka + Il kd max(N.L, 0) ... max(NL, 0.0)"))


def test_illumination_formula_has_one_source():
    files = _package_shader_files()
    assert {"glsl/illumination.glsl", "render/shaders/scene.frag", "glsl/templates/fragment.hlsl.tmpl"} <= set(files)
    for pattern in ILLUMINATION_PATTERNS:
        holders = {path: len(pattern.findall(_shader_code(text))) for path, text in files.items()}
        holders = {path: count for path, count in holders.items() if count}
        assert holders == {"glsl/illumination.glsl": 1}, (pattern.pattern, holders)


def test_every_shader_that_shades_includes_the_one_illumination_source():
    glsl = glsl_source("illumination")
    assert illumination_source() == glsl
    for key in ("combined", "exact", "cubic:monomial"):
        for sphere in (False, True):
            src = _fragment_source(resolved_model(key), sphere)
            assert glsl in src and "$" not in src
            assert f"float f = {SHADER_LOBES[key].function}(x, lobe);" in src
            assert "cubicbrdf_illumination(N, L, V, u_light_rgb[i].rgb, m, f)" in src
            assert f"{SHADER_LOBES[key].load}(u_lobe)" in src  # coefficients loaded once, before the light loop
    for dialect in ILLUMINATION_DIALECTS:
        for cosine in ("blinn", "phong"):
            src = export_source("combined", dialect, shader=True, cosine=cosine)
            assert src.count(illumination_source(dialect)) == 1 and "$" not in src
            assert src.count("struct CubicbrdfShading {") == 1
            assert "cubicbrdf_illumination(N, L, V, u_light, m, cubicbrdf_combined(x, lobe))" in src
            assert "lobe = cubicbrdf_load_combined(u_lobe);" in src
            assert ("0.0 /* blinn" if cosine == "blinn" else "1.0 /* phong") in src
    # the libraries (no shading) stay lobe-only, and C, which has no vectors, gets no model
    assert "CubicbrdfShading" not in export_source("all", "glsl") + export_source("all", "c")
    with pytest.raises(ValueError, match="no C translation"):
        illumination_source("c")


def test_exported_hlsl_illumination_is_the_translation_of_the_glsl():
    glsl = glsl_source("illumination")
    hlsl = to_dialect(glsl, "hlsl")
    assert illumination_source("hlsl") == hlsl
    code = _shader_code(hlsl)
    assert "float3 cubicbrdf_illumination(float3 N, float3 L, float3 V, float3 radiance" in code
    assert "lerp(" in code and not re.search(r"\b(?:vec[234]|mix)\b", code)
    for model in ("combined", "exact"):
        src = export_source(model, "hlsl", shader=True)
        assert hlsl in src
        # the template is only the entry point: the model's functions come from the translation alone
        template = src.replace(hlsl, "")
        assert not re.search(r"\b(?:float3|float|CubicbrdfShading) cubicbrdf_(?:shading|specular_cosine|illumination)\(",
                             template)
    assert illumination_source("glsl-es") == glsl


# ------------------------------------------------------------ numeric equivalence on the GL device
@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


@pytest.fixture(autouse=True)
def _no_gl_errors(request):
    """Device tests here go through the ``gl`` fixture's error checks."""
    if "evaluator" in request.fixturenames:
        request.getfixturevalue("gl")
    yield


def _grid():
    x = np.linspace(0, 1, 20001, dtype=np.float32)
    return np.unique(np.concatenate([x, (1 - np.geomspace(1e-7, 1e-2, 300)).astype(np.float32)]))


def _takes_a_logarithm(method: str) -> bool:
    """Whether the model's shader function computes x^n through a logarithm of x (``pow``, ``log2``)."""
    from cubicbrdf import LOBE_METHODS

    model = LOBE_METHODS.get(method)
    if model is None:
        return False
    body = re.search(rf"^float {model.shader().function}\(.*?^\}}", glsl_source(model.glsl), re.M | re.S)
    return bool(body) and re.search(r"\b(?:pow|log2)\(", body.group(0)) is not None


def _tolerance(method: str, form: str | None, n: float, x: np.ndarray, ref: np.ndarray):
    if method.startswith("power_k"):
        # GLSL leaves atan/cos precision to the implementation; the angle's error
        # is multiplied by sqrt(n/k). Measured on llvmpipe: <= 1.6e-5.
        return 5e-5
    if _takes_a_logarithm(method):  # exact's pow, and any model written as exp2(n log2 x)
        # GLSL: pow(x, y) = exp2(y log2 x), exp2 within (3 + 2|y log2 x|) ulp and
        # log2 within 2^-21 absolute on [0.5, 2], 3 ulp elsewhere.
        with np.errstate(divide="ignore"):
            arg = np.abs(n * np.log2(x.astype(np.float64)))
        arg = np.where(np.isfinite(arg), arg, 0)
        return ref * (np.log(2) * n * 2.0**-21 + (3 + 2 * arg) * 2.0**-23) + 1e-7
    return 1e-5 + unfused_mad_error(method, x, n, ref)  # llvmpipe does not fuse exp2lin's x c - c


@pytest.mark.parametrize("key", sorted(k for k in SHADER_LOBES if ":" not in k))
def test_gl_matches_numpy(evaluator, key):
    method, options = _method_form(key)
    x = _grid()
    worst = 0.0
    for n in N_VALUES:
        got = evaluator.evaluate(x, n, method, **options).astype(np.float64)
        ref = lobe(x.astype(np.float64), n, method, **options)
        keep = (x.astype(np.float64) ** n >= 0.5) if method == "cubic" else np.ones(x.shape, bool)
        err = np.abs(got - ref)[keep]
        tol = _tolerance(method, None, n, x, ref)
        tol = tol[keep] if np.ndim(tol) else tol
        assert np.all(err <= tol), (key, n, float(err.max()))
        worst = max(worst, float(err.max()))
    if method in ("cubic", "tail", "combined", "schlick", "sg"):
        assert worst <= 1e-6  # these really are float32-accurate on the device


def test_monomial_form_fails_on_the_device_at_large_n(evaluator):
    x = _grid()
    errors = {}
    for n in (25, 256, 1000):
        for form in ("stable", "monomial"):
            got = evaluator.evaluate(x, n, "combined", form=form).astype(np.float64)
            errors[n, form] = float(np.max(np.abs(got - lobe(x.astype(np.float64), n, "combined"))))
    assert errors[1000, "monomial"] > 1e-2 and errors[256, "monomial"] > 1e-3
    assert errors[1000, "stable"] < 1e-6 and errors[256, "stable"] < 1e-6


def test_table_lookup_on_the_device(evaluator):
    fragment = (
        "#version 330 core\n" + library_source(["combined"]) + table_source("glsl", ("CubicbrdfCombined",))
        + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        "    result = cubicbrdf_combined(p.x, cubicbrdf_combined_table(int(p.y)));\n}\n"
    )
    prog = evaluator.program(fragment)
    x = _grid()[::7]
    for n in (1, 2, 25, 100, 256):
        inputs = np.stack([x, np.full_like(x, n)], axis=-1)
        got = evaluator.run(prog, inputs, 1, {})[..., 0].astype(np.float64)
        assert np.max(np.abs(got - lobe(x.astype(np.float64), n))) <= 1e-6


def _example_on_the_device(shader: str) -> str:
    """The exported example shader with its inputs from a texel: (L.xyz, V.x), V = (V.x, u_view_yz), N = u_n."""
    inputs = "in vec3 v_normal;\nin vec3 v_to_light;\nin vec3 v_to_viewer;\n"
    assert shader.count(inputs) == 1 and shader.count("void main() {") == 1
    shader = shader.replace(inputs, "vec3 v_normal;\nvec3 v_to_light;\nvec3 v_to_viewer;\n")
    return shader.replace("void main() {", "void example_main() {") + (
        "uniform sampler2D u_x;\nuniform vec3 u_n;\nuniform vec2 u_view_yz;\nvoid main() {\n"
        "    vec4 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0);\n"
        "    v_normal = u_n;\n    v_to_light = p.xyz;\n    v_to_viewer = vec3(p.w, u_view_yz);\n"
        "    example_main();\n}\n"
    )


@pytest.mark.parametrize("model, cosine", [("combined", "blinn"), ("combined", "phong"), ("exact", "blinn"),
                                           ("exact", "phong"), ("sg", "blinn")])
def test_example_shader_matches_numpy_shading_on_the_device(evaluator, rng, model, cosine):
    prog = evaluator.program(_example_on_the_device(export_source(model, "glsl", shader=True, cosine=cosine)))
    material = {"k_a": 0.15, "k_d": 0.55, "k_s": 0.7, "ambient": (0.2, 0.3, 0.4), "light": (1.5, 1.0, 0.5),
                "diffuse_color": (0.9, 0.4, 0.2), "specular_color": (1.0, 0.9, 0.8)}
    to_light = rng.normal(size=(4000, 3)).astype(np.float32)
    view_x = rng.uniform(-1.5, 1.5, size=4000).astype(np.float32)
    worst = 0.0
    for normal, view_yz in (((0.0, 0.0, 1.0), (0.2, 1.0)), ((0.0, 0.0, 1.0), (0.1, -0.6)),
                            ((0.3, -0.2, 1.0), (0.2, 1.0))):
        to_viewer = np.stack([view_x, *np.broadcast_to(np.float32(view_yz)[:, None], (2, view_x.size))], axis=-1)
        for n in (5.0, 25.0, 256.0):
            uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms(model, n).items()}
            uniforms |= {"u_ka": material["k_a"], "u_kd": material["k_d"], "u_ks": material["k_s"],
                         "u_ambient": material["ambient"], "u_light": material["light"],
                         "u_diffuse_color": material["diffuse_color"], "u_specular_color": material["specular_color"],
                         "u_n": normal, "u_view_yz": view_yz}
            got = evaluator.run(prog, np.concatenate([to_light, view_x[:, None]], axis=-1), 4, uniforms)
            ref = shade(np.float32(normal), to_light, to_viewer, n, model, cosine=cosine, **material)
            err = float(np.max(np.abs(got[:, :3] - ref)))
            assert err <= 2e-4, (model, cosine, normal, view_yz, n, err)
            assert np.all(got[:, 3] == 1.0)
            worst = max(worst, err)
    assert worst > 0  # float32 on the device, float64 on the host: the harness compares something


# ------------------------------------------------------------ BRDF Explorer
def _brdf_wrapper(text: str, stage: str, directions: bool) -> str:
    """Wrap a .brdf shader the way BRDF Explorer does: #version 410 core, parameters as uniforms."""
    params, shader = parse_brdf(text)
    decl = {"float": "float", "bool": "bool", "color": "vec3"}
    uniforms = "\n".join(f"uniform {decl[kind]} {name};" for kind, name, _ in params)
    head = f"#version 410 core\n{uniforms}\n{shader}\n"
    if stage == "vert":
        return head + "in vec3 p;\nout vec3 c;\nvoid main() { c = BRDF(p, vec3(0,0,1), vec3(0,0,1), vec3(1,0,0), vec3(0,1,0)); gl_Position = vec4(p, 1.0); }\n"
    if not directions:
        return head + "out vec4 o;\nvoid main() { o = vec4(BRDF(vec3(0,0,1), vec3(0,0,1), vec3(0,0,1), vec3(1,0,0), vec3(0,1,0)), 1.0); }\n"
    # each texel: (theta_h, beta); H at theta_h from N, L and V symmetric about H
    return head + (
        "uniform sampler2D u_x;\nout vec2 result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        "    vec3 N = vec3(0.0, 0.0, 1.0);\n"
        "    vec3 H = vec3(sin(p.x), 0.0, cos(p.x));\n"
        "    vec3 T = vec3(0.0, 1.0, 0.0);\n"
        "    vec3 V = H * cos(p.y) + T * sin(p.y);\n"
        "    vec3 L = H * cos(p.y) - T * sin(p.y);\n"
        "    result = vec2(max(dot(N, normalize(L + V)), 0.0), BRDF(L, V, N, vec3(1, 0, 0), T).g);\n}\n"
    )


@pytest.mark.parametrize("model", ["combined", "all", "exact", "power_k"])
def test_brdf_file_format(model):
    text = brdf_file(model)
    assert text.startswith("analytic\n")
    params, shader = parse_brdf(text)
    names = {name for _, name, _ in params}
    assert {"n", "useApproximation", "specColor"} <= names and not names & RESERVED_NAMES
    assert ("float", "n", ["1", "1000", "100"]) in params
    assert "vec3 BRDF( vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y )" in shader
    assert not [line for line in text.splitlines() if line.lstrip().startswith("#")]
    declared = set(re.findall(r"\b(?:float|bool|vec3|int) (\w+)\b", shader))
    assert not declared & RESERVED_NAMES
    if model == "all":
        assert ("float", "model", ["0", str(len(BRDF_EXPLORER_MODELS) - 1), str(BRDF_EXPLORER_MODELS.index("combined"))]) in params


@pytest.mark.parametrize("model", ["combined", "all"])
@pytest.mark.parametrize("stage", ["vert", "frag"])
def test_brdf_file_compiles_in_a_410_template(tool, tmp_path, model, stage):
    _glslang(tool, tmp_path, _brdf_wrapper(brdf_file(model), stage, directions=False), "glsl", stage=stage)


@pytest.mark.parametrize("model", ["combined", "all"])
def test_brdf_file_matches_numpy_on_the_device(gl, evaluator, model):
    if gl.version_code < 410:
        require("OpenGL 4.1", f"BRDF Explorer's templates are #version 410 core; this context is {gl.version_code}")
    prog = evaluator.program(_brdf_wrapper(brdf_file(model), "frag", directions=True))
    theta = np.linspace(0, 1.55, 3001)
    beta = np.full_like(theta, 0.3)
    inputs = np.stack([theta, beta], axis=-1).astype(np.float32)
    methods = BRDF_EXPLORER_MODELS if model == "all" else (model,)
    for index, method in enumerate(methods):
        for n in (1, 5, 25, 100, 256, 1000):
            for approx in (True, False):
                uniforms = {"n": float(n), "useApproximation": approx, "specColor": (1.0, 1.0, 1.0),
                            "model": float(index), "k": 4.0}
                out = evaluator.run(prog, inputs, 2, uniforms).astype(np.float64)
                x, f = out[:, 0], out[:, 1]
                ref = lobe(x, n, method if approx else "exact")
                if method == "cubic" and approx:
                    keep = x**n >= 0.5
                    f, ref = f[keep], ref[keep]
                tol = 1e-4 if approx else _tolerance("exact", None, n, x, ref)
                assert np.all(np.abs(f - ref) <= tol), (method, n, approx, float(np.max(np.abs(f - ref))))


# ------------------------------------------------------------ C header
def test_c_header_compiles_and_agrees(tool, tmp_path):
    header = tmp_path / "cubicbrdf.h"
    header.write_text(export_source("all", "c"))
    x = _grid()[::13]
    xs = ", ".join(f"{v!r}f" for v in x.astype(float).tolist())
    blocks, expected = [], []
    for key, sl in SHADER_LOBES.items():
        method, options = _method_form(key)
        for n in (1, 5, 25, 256, 1000):
            fields = ", ".join(f".{k} = {v!r}f" for k, v in shader_uniforms(method, n, **options).items())
            blocks.append(f'{{ {sl.struct} c = {{{fields}}}; for (int i = 0; i < NX; ++i) printf("%.9g\\n", {sl.function}(xs[i], c)); }}')
            ref = lobe(x.astype(np.float64), n, method, **options)
            expected.append((key, n, ref, (x.astype(np.float64) ** n >= 0.5) if method == "cubic" else np.ones(x.shape, bool)))
    # table lookups too
    blocks.append('for (int n = 1; n <= 256; n += 51) for (int i = 0; i < NX; ++i) printf("%.9g\\n", cubicbrdf_combined(xs[i], cubicbrdf_combined_table(n)));')
    for n in range(1, 257, 51):
        expected.append(("table", n, lobe(x.astype(np.float64), n), np.ones(x.shape, bool)))
    program = tmp_path / "t.c"
    program.write_text(
        f'#include <stdio.h>\n#include "cubicbrdf.h"\n#define NX {x.size}\nstatic const float xs[NX] = {{{xs}}};\n'
        "int main(void) {\n" + "\n".join(blocks) + "\nreturn 0;\n}\n"
    )
    exe = tmp_path / "t"
    res = subprocess.run([tool("cc"), "-std=c99", "-O2", "-Wall", "-Werror", "-o", str(exe), str(program), "-lm"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    values = np.array(subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split(), float)
    values = values.reshape(len(expected), x.size)
    for row, (key, n, ref, keep) in zip(values, expected):
        method = key.partition(":")[0]
        monomial = key.endswith(":monomial")
        err = float(np.max(np.abs(row - ref)[keep]))
        if monomial and n >= 256:
            assert err > 2e-5, (key, n, err)  # float32 cancellation, as on the GPU
        elif not monomial:  # cc for x86-64 has no FMA: exp2lin's x c - c rounds twice
            bound = (1e-6 if method != "exact" else 2e-6) + unfused_mad_error(method, x, n, ref)
            assert np.all((np.abs(row - ref) <= bound)[keep]), (key, n, err)


# ------------------------------------------------------------ operation counts and CLI
def test_operation_counts_are_computed_for_every_function():
    for key in SHADER_LOBES:
        method, options = _method_form(key)
        counts = operation_counts(method, **options)
        assert set(counts) == {"add", "mul", "fma", "div", "rcp", "transcendental", "compare", "select"}
    assert operation_counts("exact")["transcendental"] == 2
    assert operation_counts("combined")["transcendental"] == 0


def test_uniforms_are_the_float64_closed_forms():
    from cubicbrdf import cubic_stable_coefficients, tail_stable_coefficients

    u = shader_uniforms("combined", 25.0)
    assert u == {**{k: float(v) for k, v in cubic_stable_coefficients(25.0)._asdict().items()},
                 **{k: float(v) for k, v in tail_stable_coefficients(25.0)._asdict().items()}}
    assert list(u) == list(shader_lobe("combined").fields)
    with pytest.raises(ValueError, match="^n must be"):
        shader_uniforms("combined", 0.5)


@pytest.mark.parametrize("fmt", EXPORT_FORMATS)
def test_cli_export_to_file(tmp_path, fmt, capsys):
    out = tmp_path / f"lib.{fmt}"
    assert main(["export", "--model", "all", "--format", fmt, "-o", str(out)]) == 0
    assert out.stat().st_size > 1000
    assert not list(tmp_path.glob("*.part*"))


@pytest.mark.parametrize(
    "argv, message",
    [
        (["export", "--format", "c", "--shader"], "--shader is only for glsl"),
        (["export", "--format", "glsl", "--shader", "--model", "all"], "--shader needs one model"),
        (["export", "--format", "glsl", "--model", "phong"], "unknown method 'phong'"),
        (["export", "--format", "msl"], "invalid choice: 'msl'"),
        (["export", "--format", "brdf-explorer", "--table"], "takes no table"),
    ],
)
def test_cli_export_errors(tmp_path, capsys, argv, message):
    out = tmp_path / "x.out"
    assert main([*argv, "-o", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_cli_export_stdout(capsys):
    assert main(["export", "--format", "glsl-es", "--model", "schlick"]) == 0
    text = capsys.readouterr().out
    assert "precision highp float;" in text and "cubicbrdf_schlick" in text


def test_split_point_in_table_matches():
    # the table's inv_s is 1/s for every integer n, s = 1 - q
    src = table_source("glsl", ("CubicbrdfCubic",), n_max=3)
    values = re.search(r"CUBICBRDF_TABLE_INV_S\[3\] = float\[3\]\(([^)]*)\)", src).group(1).split(", ")
    assert [float(v) for v in values] == [float(np.float32(1 / (1 - split_point(n)))) for n in (1, 2, 3)]
