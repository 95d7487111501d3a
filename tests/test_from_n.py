"""In-shader coefficients (``from_n``), for exponents that vary per pixel.

Every export carries them; none calls a transcendental function (polynomials in u = 1/n,
cubicbrdf.coefficients.FROM_N_POLYNOMIALS). With them each stable lobe stays within 2e-6 of the
float64 lobe for every n in [1, 1e5]: on the GL device (llvmpipe) over a structured grid and 2^18
random (x, n) pairs, and compiled as C with gcc and run. HLSL is compiled to SPIR-V and validated
(tests/test_export.py) but cannot be run here. exact and power-k are held to the precision of their
transcendental functions instead (as their shader functions are in tests/test_export.py); the
monomial forms' from_n (the paper's formulas as written, in float32) is held to their own float32
failure in tests/test_from_n_monomial.py.
"""

from __future__ import annotations

import ctypes
import re
import subprocess

import mpmath
import numpy as np
import pytest

from _support import unfused_mad_error
from cubicbrdf import LOBE_METHODS, lobe
from cubicbrdf.coefficients import FROM_N_POLYNOMIALS
from cubicbrdf.glsl import glsl_source, library_source, shader_lobe
from cubicbrdf.render.evaluator import GLLobeEvaluator
from cubicbrdf.glsl.export import EXPORT_FORMATS, export_source
from cubicbrdf.glsl.in_shader import from_n_call, from_n_library, from_n_operation_counts, from_n_source
from cubicbrdf.glsl.translate import to_dialect

WITH_FROM_N = [name for name, model in LOBE_METHODS.items() if model.shader().from_n]
# n in [1, 1e5]: 1, just above it (u = 1/n near 1, where the (1 - u) factors matter), and beyond
N_GRID = np.unique(np.concatenate([[1.0, 1.0001, 1.5, 2.0, 2.7725887, 3.0], np.geomspace(1, 1e5, 120)]))
BOUND = 2e-6


def _tolerance(name: str, n, x: np.ndarray, ref: np.ndarray):
    """2e-6 (the in-shader coefficients' float32 bound); for exact and power-k the GLSL bound of their transcendental functions,
    as for their shader functions with host coefficients (tests/test_export.py)."""
    from test_export import _tolerance as gl_tolerance

    glsl = LOBE_METHODS[name].glsl  # the shader file: power-k's presets share power_k's
    if glsl in ("exact", "power_k"):
        return gl_tolerance(glsl, None, n, x, ref)
    return BOUND + unfused_mad_error(glsl, x, n, ref)  # exp2lin's unfused MAD on llvmpipe and in C; 0 for the others


def _reference(name: str, x32: np.ndarray, n32: np.ndarray) -> np.ndarray:
    """The float64 lobe (numpy backend) at the same float32 inputs."""
    k = {"k": 4.0} if "k" in LOBE_METHODS[name].options else {}
    return lobe(x32.astype(np.float64), n32.astype(np.float64), name, backend="numpy", **k)


def _kept(name: str, x32: np.ndarray, n32: np.ndarray) -> np.ndarray:
    """The cubic is a lobe only on its epicentre x^n >= 1/2; every other model everywhere."""
    if name == "cubic":
        return x32.astype(np.float64) ** n32.astype(np.float64) >= 0.5
    return np.ones(np.broadcast_shapes(x32.shape, n32.shape), bool)


def _pairs(rng) -> tuple[np.ndarray, np.ndarray]:
    """2^18 random (x, n): n log-uniform on [1, 1e5], x uniform on [0, 1] or 1 - 10^-U(1, 7) (near 1)."""
    size = 1 << 18
    n = np.exp(rng.uniform(0, np.log(1e5), size)).astype(np.float32)
    x = np.where(rng.random(size) < 0.5, rng.random(size), 1 - 10 ** -rng.uniform(1, 7, size)).astype(np.float32)
    return x, n


def _structured() -> tuple[np.ndarray, np.ndarray]:
    x = np.unique(np.concatenate([np.linspace(0, 1, 2001), 1 - np.geomspace(1e-7, 1e-2, 60)])).astype(np.float32)
    xx, nn = np.meshgrid(x, N_GRID.astype(np.float32))
    return xx.ravel(), nn.ravel()


# ------------------------------------------------------------ the fits themselves
def _mp_targets(u: float) -> dict[str, float]:
    """n s, 1/s - n / ln 2, H1, H2 at u = 1/n, from the closed forms at 40 digits."""
    with mpmath.workdps(40):
        ln2 = mpmath.log(2)
        u = mpmath.mpf(u)
        if u == 0:
            return {"gap": float(ln2), "inv_s": 0.5, "h1": float(-(2 - ln2) / 2), "h2": float((1 - ln2) / 2)}
        n, s = 1 / u, -mpmath.expm1(-ln2 * u)
        q = 1 - s
        return {"gap": float(n * s), "inv_s": float(1 / s - n / ln2),
                "h1": float((-2 + n * s + 5 * s - 4 * s * s) / (2 * q * q)),
                "h2": float((1 - n * s - 2 * s + 2 * s * s) / (2 * q * q))}


def test_the_fits_in_one_over_n_meet_their_documented_errors():
    # 2001 points of u in [0, 1] plus n = 1e5 (u = 1e-5), constants rounded to float32 as a shader stores them
    us = np.unique(np.concatenate([np.linspace(0, 1, 2001), [1e-5, 1e-3]]))
    ref = [_mp_targets(u) for u in us]
    bounds = {"gap": 1.3e-8, "inv_s": 1.2e-7, "h1": 1.8e-8, "h2": 1.6e-8}  # docstring of FROM_N_POLYNOMIALS
    for name, poly in FROM_N_POLYNOMIALS.items():
        c32 = np.asarray(poly, np.float32).astype(np.float64)
        value = np.polynomial.polynomial.polyval(us, c32)
        fitted = value if name == "inv_s" else (0.5 if name == "gap" else 0.0) + (1 - us) * value
        err = np.abs(fitted - np.array([r[name] for r in ref]))
        assert err.max() <= bounds[name] * 1.05, (name, float(err.max()))
        assert err.max() > bounds[name] / 4, (name, float(err.max()))  # the documented figure is the real one


def test_the_glsl_holds_the_fitted_constants_and_no_transcendental():
    src = from_n_source()
    assert "${" not in src
    body = src[src.index("float cubicbrdf_from_n_gap"):src.index("float cubicbrdf_from_n_inv_s")]
    assert [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", body)] == list(FROM_N_POLYNOMIALS["gap"])
    for name in WITH_FROM_N:
        code = from_n_library([from_n_call(name)])
        called = set(re.findall(r"\b(exp2?|log2?|pow|sqrt|inversesqrt|atan|asin|acos|cos|sin)\s*\(", code))
        counts = from_n_operation_counts(name)
        assert counts["transcendental"] == len(re.findall(r"\b(?:exp2?|log2?|pow|sqrt|atan|cos|sin)\s*\(", code))
        assert counts["rcp"] == int("1.0 / n" in code), name  # combined: its two callees share it (CSE)
        assert called <= {"sqrt"}, (name, called)  # power-k's sqrt(n / k) only
    assert sum(from_n_operation_counts(name)["transcendental"] for name in WITH_FROM_N) == sum(
        "power_k" in name for name in WITH_FROM_N)


def test_n_one_gives_exact_zero_coefficients_in_float32():
    # the (1 - u) factors: at n = 1, H1 = H2 = 0, alpha = 1 and 1/2 - s = 0 exactly, so each lobe is x
    u = np.float32(1.0)
    w = np.float32(1.0) - u
    k = np.float32(0)
    for c in reversed(FROM_N_POLYNOMIALS["gap"]):
        k = np.float32(c) + u * k
    assert u * (np.float32(0.5) + w * k) == np.float32(0.5)
    assert np.float32(1.0) - np.float32(2.0) * w * k == np.float32(1.0)


# ------------------------------------------------------------ exports
@pytest.mark.parametrize("fmt", [f for f in EXPORT_FORMATS if f in ("glsl", "glsl-es", "hlsl", "c")])
@pytest.mark.parametrize("name", WITH_FROM_N)
def test_every_export_carries_the_from_n_of_its_model(name, fmt):
    spec = LOBE_METHODS[name].shader()
    assert f"{spec.from_n}(" in export_source(name, fmt)


def test_from_n_is_the_only_definition():
    for name in WITH_FROM_N:
        assert from_n_call(name).split("(")[0] not in glsl_source(LOBE_METHODS[name].glsl)


# ------------------------------------------------------------ on the GL device
@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


def _gl_lobe(evaluator, name: str, x: np.ndarray, n: np.ndarray) -> np.ndarray:
    lobe_spec = shader_lobe(name)
    call = from_n_call(name).replace("(n", "(p.y", 1).replace(", k)", ", 4.0)")
    fragment = (
        "#version 330 core\n" + library_source([lobe_spec.key]) + "\n" + from_n_library([from_n_call(name)])
        + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        f"    result = {lobe_spec.function}(p.x, {call});\n}}\n"
    )
    prog = evaluator.program(fragment)
    return evaluator.run(prog, np.stack([x, n], axis=-1), 1, {})[..., 0].astype(np.float64)


def _check(name: str, got: np.ndarray, x: np.ndarray, n: np.ndarray) -> float:
    ref = _reference(name, x, n)
    keep = _kept(name, x, n)
    tol = np.broadcast_to(_tolerance(name, n.astype(np.float64), x, ref), x.shape)
    err = np.abs(got - ref)
    bad = (err > tol) & keep
    assert not bad.any(), (name, float(n[bad][0]), float(x[bad][0]), float(err[bad].max()))
    return float(err[keep].max())


@pytest.mark.parametrize("name", WITH_FROM_N)
def test_gl_lobe_with_in_shader_coefficients_matches_float64(evaluator, gl, name, rng):
    for x, n in (_structured(), _pairs(rng)):
        _check(name, _gl_lobe(evaluator, name, x, n), x, n)


# GL's pow(x, 1.0) is exp2(log2(x)), not exactly x: the models without transcendental functions
@pytest.mark.parametrize("name", [m for m in WITH_FROM_N if LOBE_METHODS[m].exact_at_one
                                  and LOBE_METHODS[m].glsl not in ("exact", "power_k")])
def test_gl_lobe_is_exactly_x_at_n_one(evaluator, gl, name):
    x = np.linspace(0.5 if name == "cubic" else 0, 1, 4097).astype(np.float32)
    assert np.array_equal(_gl_lobe(evaluator, name, x, np.ones_like(x)), x.astype(np.float64))


# ------------------------------------------------------------ C, compiled with gcc and run
@pytest.fixture(scope="module")
def c_library(tool, tmp_path_factory):
    """Every from_n model as ``void eval_<model>(const float *x, const float *n, float *out, int count)``."""
    tmp = tmp_path_factory.mktemp("from_n_c")
    (tmp / "cubicbrdf.h").write_text(export_source("all", "c"))
    funcs = []
    for name in WITH_FROM_N:
        sl = shader_lobe(name)
        call = to_dialect(from_n_call(name).replace(", k)", ", 4.0)"), "c").replace("(n", "(n[i]", 1)
        funcs.append(f"void eval_{name}(const float *x, const float *n, float *out, int count) {{\n"
                     f"    for (int i = 0; i < count; ++i) out[i] = {sl.function}(x[i], {call});\n}}")
    src = tmp / "from_n.c"
    src.write_text('#include "cubicbrdf.h"\n' + "\n".join(funcs) + "\n")
    lib = tmp / "libfrom_n.so"
    # ISO C: no FMA contraction, as written (the GL device may fuse; both are held to the same bound)
    res = subprocess.run([tool("gcc"), "-std=c99", "-O2", "-shared", "-fPIC", "-o", str(lib), str(src), "-lm"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return ctypes.CDLL(str(lib))


@pytest.mark.parametrize("name", WITH_FROM_N)
def test_c_lobe_with_from_n_matches_float64(c_library, name, rng):
    fn = getattr(c_library, f"eval_{name}")
    ptr = ctypes.POINTER(ctypes.c_float)
    for x, n in (_structured(), _pairs(rng)):
        x, n = np.ascontiguousarray(x), np.ascontiguousarray(n)
        out = np.empty_like(x)
        fn(x.ctypes.data_as(ptr), n.ctypes.data_as(ptr), out.ctypes.data_as(ptr), ctypes.c_int(x.size))
        _check(name, out.astype(np.float64), x, n)
    if LOBE_METHODS[name].exact_at_one:
        x = np.linspace(0.5 if name == "cubic" else 0, 1, 4097).astype(np.float32)
        out = np.empty_like(x)
        fn(x.ctypes.data_as(ptr), np.ones_like(x).ctypes.data_as(ptr), out.ctypes.data_as(ptr), ctypes.c_int(x.size))
        assert np.array_equal(out, x)


# ------------------------------------------------------------ HLSL: compiled and validated (no D3D device here to run it)
def test_hlsl_lobes_with_from_n_compile_to_valid_spirv(tool, tmp_path):
    from test_export import _glslang

    library = export_source("all", "hlsl")
    terms = []
    for name in WITH_FROM_N:
        sl = shader_lobe(name)
        call = to_dialect(from_n_call(name).replace(", k)", ", 4.0)"), "hlsl").replace("(n", "(n_in", 1)
        terms.append(f"{sl.function}(x_in, {call})")
    source = (f"{library}\ncbuffer U : register(b0) {{ float x_in; float n_in; }};\n"
              f"float4 main() : SV_Target {{ return float4({' + '.join(terms)}, 0.0, 0.0, 1.0); }}\n")
    _glslang(tool, tmp_path, source, "hlsl")
