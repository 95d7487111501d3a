"""Exponent conventions (cubicbrdf.conventions and glsl/conventions.glsl): known values from each source,
round trips, monotonicity, the two boundaries, errors; the shader functions compiled in every dialect, run
in C and on the GL device against numpy."""

from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cubicbrdf import exponent_from_roughness, roughness_from_exponent
from cubicbrdf.conventions import CONVENTION_FUNCTIONS, EXPONENT_CONVENTIONS, MAX_EXPONENT
from cubicbrdf.glsl import glsl_source
from cubicbrdf.glsl.export import export_source
from cubicbrdf.glsl.translate import to_dialect

PROPS = settings(max_examples=60, deadline=None)


# ------------------------------------------------------------ known values
@pytest.mark.parametrize("alpha, n", [
    (1.0 / math.sqrt(26.0), 50.0),     # Walter et al.'s eq. 33: 2 / alpha^2 - 2 = 52 - 2
    (0.5, 6.0), (0.25, 30.0), (0.1, 198.0),
    (math.sqrt(2.0 / 3.0), 1.0),       # the domain boundary, n = 1 exactly
    (math.sqrt(2.0 / 10002.0), 1e4),
])
def test_walter_beckmann_equivalent_exponent(alpha, n):
    assert float(exponent_from_roughness(alpha)) == pytest.approx(n, rel=1e-12)
    assert float(roughness_from_exponent(n)) == pytest.approx(alpha, rel=1e-12)


@pytest.mark.parametrize("r, n", [(0.5, 2.0 / 0.0625 - 2.0), (0.3, 2.0 / 0.3**4 - 2.0), ((2.0 / 3.0) ** 0.25, 1.0)])
def test_perceptual_roughness_squares_first(r, n):
    # Burley/Filament/glTF: alpha = r^2, then Walter
    assert float(exponent_from_roughness(r, "perceptual")) == pytest.approx(n, rel=1e-12)
    assert float(exponent_from_roughness(r, "perceptual")) == pytest.approx(float(exponent_from_roughness(r * r)),
                                                                           rel=1e-12)


@pytest.mark.parametrize("g, n", [(0.0, 1.0), (0.5, math.sqrt(8192.0)), (1.0, 8192.0), (10 / 13, 1024.0),
                                  (1 / 13, 2.0)])
def test_lazarov_gloss_is_8192_to_the_gloss(g, n):
    assert float(exponent_from_roughness(g, "gloss")) == pytest.approx(n, rel=1e-12)
    assert float(exponent_from_roughness(g, "gloss")) == pytest.approx(2.0 ** (13 * g), rel=1e-12)  # one and the same
    assert float(roughness_from_exponent(n, "gloss")) == pytest.approx(g, abs=1e-15)


def test_a_mirror_maps_to_the_maximum_exponent():
    for convention in ("alpha", "perceptual"):
        assert float(exponent_from_roughness(0.0, convention)) == MAX_EXPONENT
        # and everything rougher than the cap's r stays below it
        r_cap = float(roughness_from_exponent(MAX_EXPONENT, convention))
        assert float(exponent_from_roughness(r_cap * 0.5, convention)) == MAX_EXPONENT
        assert float(exponent_from_roughness(r_cap * 1.01, convention)) < MAX_EXPONENT
    assert float(roughness_from_exponent(MAX_EXPONENT)) == pytest.approx(math.sqrt(2 / (1e5 + 2)))


def test_below_one_clamps_by_default_and_raises_on_request():
    r = np.array([0.8, 0.82, 0.9, 1.0])
    n = exponent_from_roughness(r)
    assert n[0] > 1 and np.all(n[1:] == 1.0)
    with pytest.raises(ValueError, match=r"r \(alpha of the 'alpha' convention\) = 0.82 gives n = 0.974 below 1"):
        exponent_from_roughness(r, below_one="raise")
    with pytest.raises(ValueError, match=r"perceptual roughness must be <= \(2/3\)\^\(1/4\)"):
        exponent_from_roughness(0.95, "perceptual", below_one="raise")
    assert float(exponent_from_roughness(1.0, "gloss", below_one="raise")) == 8192.0
    assert float(exponent_from_roughness(0.8, below_one="raise")) == pytest.approx(2 / 0.64 - 2)


# ------------------------------------------------------------ properties
@PROPS
@given(st.sampled_from(EXPONENT_CONVENTIONS), st.floats(1.0, 8192.0))
def test_round_trip_from_the_exponent(convention, n):
    back = exponent_from_roughness(roughness_from_exponent(n, convention), convention)
    assert float(back) == pytest.approx(n, rel=1e-10)


@PROPS
@given(st.sampled_from(EXPONENT_CONVENTIONS), st.floats(0.0, 1.0))
def test_round_trip_from_the_parameter_where_nothing_clamps(convention, r):
    n = float(exponent_from_roughness(r, convention))
    if 1.0 < n < MAX_EXPONENT:
        assert float(roughness_from_exponent(n, convention)) == pytest.approx(r, rel=1e-10)


@PROPS
@given(st.sampled_from(EXPONENT_CONVENTIONS), st.lists(st.floats(0.0, 1.0), min_size=2, max_size=20))
def test_monotone_gloss_up_roughness_down(convention, values):
    r = np.sort(np.asarray(values))
    n = exponent_from_roughness(r, convention)
    steps = np.diff(n)
    assert np.all(steps >= 0) if convention == "gloss" else np.all(steps <= 0)


@PROPS
@given(st.sampled_from(EXPONENT_CONVENTIONS), st.floats(0.0, 1.0, width=32))
def test_float32_in_float32_out_rounded_once(convention, r):
    r32 = np.float32(r)
    got = exponent_from_roughness(np.array([r32]), convention)
    assert got.dtype == np.float32
    assert got[0] == np.float32(exponent_from_roughness(float(r32), convention))


def test_float16_roughness_gives_float32_exponents():
    # n = 1e5 (r = 0) was cast to float16: inf, outside the promised [1, MAX_EXPONENT] (and a RuntimeWarning)
    got = exponent_from_roughness(np.array([0.0, 0.001, 0.5], np.float16))
    assert got.dtype == np.float32 and got.tolist() == [1e5, 1e5, 6.0]
    assert exponent_from_roughness(np.float16(0.0), "perceptual").dtype == np.float32
    assert roughness_from_exponent(np.float16(6.0)).dtype == np.float16  # r in [0, 1] fits float16


def test_shapes_and_scalars():
    assert isinstance(exponent_from_roughness(0.5), np.float64)
    assert exponent_from_roughness(np.zeros((2, 3))).shape == (2, 3)
    assert exponent_from_roughness([]).shape == (0,)
    assert roughness_from_exponent(np.full((4, 1), 25.0), "gloss").shape == (4, 1)
    assert exponent_from_roughness(np.array([0, 1], np.uint8), "gloss").dtype == np.float64  # integers: float64


@pytest.mark.parametrize("call, message", [
    (lambda: exponent_from_roughness(1.5), r"r \(alpha of the 'alpha' convention\) must be within \[0, 1\], got 1.5"),
    (lambda: exponent_from_roughness([0.2, -0.1], "gloss"), r"r \(gloss of the 'gloss' convention\) .* got -0.1"),
    (lambda: exponent_from_roughness(np.nan, "perceptual"), r"r \(perceptual roughness .* got nan"),
    (lambda: exponent_from_roughness(0.5, "ggx"), r"unknown convention 'ggx'; valid conventions: 'alpha'"),
    (lambda: exponent_from_roughness(0.5, below_one="ignore"), r"unknown below_one 'ignore'"),
    (lambda: roughness_from_exponent(0.5), r"n must be within \[1, 100000\] for the 'alpha' convention"),
    (lambda: roughness_from_exponent(2e5, "perceptual"), r"n must be within \[1, 100000\] .* got 200000.0"),
    (lambda: roughness_from_exponent(9000, "gloss"), r"n must be within \[1, 8192\] for the 'gloss' .* got 9000.0"),
])
def test_errors_name_the_argument_and_value(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_non_real_is_a_type_error():
    with pytest.raises(TypeError, match="r must be a real number"):
        exponent_from_roughness("0.5")
    with pytest.raises(TypeError, match="n must be a real number"):
        roughness_from_exponent(None)


# ------------------------------------------------------------ shader functions
R_GRID = np.unique(np.concatenate([np.linspace(0, 1, 1025), [1e-4, 0.004, 0.0045, 0.8164, 0.8166, 0.9036, 0.9037]]))


def test_every_library_export_carries_the_conventions():
    for fmt in ("glsl", "glsl-es", "hlsl", "c"):
        text = export_source("combined", fmt)
        for function in CONVENTION_FUNCTIONS.values():
            assert f"float {function}(float" in text, (fmt, function)
    assert set(CONVENTION_FUNCTIONS) == set(EXPONENT_CONVENTIONS)


@pytest.mark.parametrize("dialect", ["glsl", "glsl-es", "hlsl"])
def test_conventions_compile_in_every_dialect(tool, tmp_path, dialect):
    from test_export import _caller, _glslang

    library = to_dialect(glsl_source("conventions"), dialect)
    _glslang(tool, tmp_path, _caller(library, dialect), dialect)


def test_conventions_in_c_agree_with_numpy(tool, tmp_path):
    header = tmp_path / "conventions.h"
    header.write_text("#include <math.h>\nstatic inline float cubicbrdf_clampf(float x, float lo, float hi) "
                      "{ return x < lo ? lo : (x > hi ? hi : x); }\n" + to_dialect(glsl_source("conventions"), "c"))
    r = R_GRID.astype(np.float32)
    values = ", ".join(f"{v!r}f" for v in r.astype(float).tolist())
    calls = "\n".join(f'for (int i = 0; i < NR; ++i) printf("%.9g\\n", {fn}(rs[i]));'
                      for fn in CONVENTION_FUNCTIONS.values())
    program = tmp_path / "t.c"
    program.write_text(f'#include <stdio.h>\n#include "conventions.h"\n#define NR {r.size}\n'
                       f"static const float rs[NR] = {{{values}}};\nint main(void) {{\n{calls}\nreturn 0;\n}}\n")
    exe = tmp_path / "t"
    res = subprocess.run([tool("cc"), "-std=c99", "-O2", "-Wall", "-Werror", "-o", str(exe), str(program), "-lm"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    got = np.array(subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split(), float)
    for row, convention in zip(got.reshape(len(CONVENTION_FUNCTIONS), r.size), CONVENTION_FUNCTIONS):
        ref = exponent_from_roughness(r.astype(np.float64), convention)
        np.testing.assert_allclose(row, ref, rtol=2e-6, err_msg=convention)


@pytest.mark.gl
def test_conventions_on_the_gl_device_agree_with_numpy(gl):
    from cubicbrdf.render.evaluator import GLLobeEvaluator

    body = "\n".join(f"    result[{i}] = {fn}(r);" for i, fn in enumerate(CONVENTION_FUNCTIONS.values()))
    fragment = ("#version 330 core\n" + glsl_source("conventions")
                + "\nuniform sampler2D u_x;\nout vec3 result;\nvoid main() {\n"
                "    float r = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).r;\n" + body + "\n}\n")
    r = R_GRID.astype(np.float32)
    with GLLobeEvaluator(gl) as ev:
        got = ev.run(ev.program(fragment), r[:, None], 3, {}).astype(np.float64)
    worst = {}
    for i, convention in enumerate(CONVENTION_FUNCTIONS):
        ref = exponent_from_roughness(r.astype(np.float64), convention)
        rel = np.abs(got[:, i] - ref) / ref
        worst[convention] = float(rel.max())
        assert np.all(rel <= 1e-5), (convention, float(rel.max()), float(r[np.argmax(rel)]))
    assert got[0, 0] == MAX_EXPONENT and got[-1, 2] == 8192.0  # r = 0 (a mirror) and gloss 1, exactly
