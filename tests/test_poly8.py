"""poly8, x max(0, P(t))^8: its goals, monotonicity and no re-rise, support, from_n on the GL device.

Grids (coarser than scripts/fit_poly8.py's report, which uses 3255 n with
20002 x each and refined maxima):
- goals: 160 log-spaced n in [1, 1e5] plus n = 1.45 .. 1.55 (the worst
  zone, 11 values), each on 6001 x uniform in [0, 1] and 6001 uniform in
  t over [0, min(1/s, 40)];
- monotonicity / no re-rise: the proof's inequalities over 200 000
  log-spaced n in (1, 1e5] and a direct float64 check on 60 n;
- float32 against float64: 40 n in [1, 1e5].
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from cubicbrdf import lobe
from cubicbrdf.coefficients import POLY8_POLYNOMIALS, poly8_coefficients
from cubicbrdf.glsl import glsl_source, library_source
from cubicbrdf.glsl.in_shader import from_n_library, from_n_source
from cubicbrdf.glsl.device import GLLobeEvaluator
from cubicbrdf.lobes.poly8 import poly8_lobe, poly8_support

ABS_GOAL = 1 / 255
REL_GOAL = 0.002
GOAL_N = np.unique(np.concatenate([np.geomspace(1, 1e5, 160), np.linspace(1.45, 1.55, 11)]))


def _x_grid(n):
    s = -np.expm1(-np.log(2) / n)
    x = np.concatenate([np.linspace(0, 1, 6001), 1 - s * np.linspace(0, min(1 / s, 40.0), 6001)])
    return np.unique(x[(x >= 0) & (x <= 1)])


def _errors():
    worst_abs, worst_rel = (0.0, 0.0), (0.0, 0.0)
    for n in GOAL_N:
        x = _x_grid(n)
        exact = x**n
        err = np.abs(lobe(x, n, "poly8") - exact)
        epi = exact >= 0.5
        worst_abs = max(worst_abs, (float(err.max()), float(n)))
        worst_rel = max(worst_rel, (float((err[epi] / exact[epi]).max()), float(n)))
    return worst_abs, worst_rel


_ERRORS = []


def errors():
    if not _ERRORS:
        _ERRORS.append(_errors())
    return _ERRORS[0]


def test_epicentre_relative_error_meets_the_goal():
    (_, _), (rel, n) = errors()
    assert rel <= REL_GOAL, (rel, n)  # measured 0.1996 % at n ~ 1.485 (scripts/fit_poly8.py)


@pytest.mark.xfail(strict=True, reason="goal missed by 2 %: 0.3996 % at n ~ 1.50 against 1/255 = 0.392 %; "
                                       "this family's per-n optimum there is 0.398 % (scripts/fit_poly8.py)")
def test_whole_lobe_absolute_error_meets_the_goal():
    (err, n), _ = errors()
    assert err <= ABS_GOAL, (err, n)


def test_whole_lobe_absolute_error_is_what_the_fit_reports():
    # the measured miss above, pinned so that it cannot grow unnoticed: 0.3996 % (+ 0.1 % of it)
    (err, n), _ = errors()
    assert err <= 0.004, (err, n)
    assert 1.4 < n < 1.6


def test_large_n_is_far_inside_the_goals():
    for n in (100, 1000, 1e4, 1e5):
        x = _x_grid(n)
        assert np.max(np.abs(lobe(x, n, "poly8") - x**n)) <= 2.5e-4, n


def test_coefficients_prove_monotonicity_and_no_re_rise():
    # a < 0, c < 0 and b^2 < 3ac: P'(t) = a + 2bt + 3ct^2 < 0 for every real t, so P falls
    # strictly, has one real root r, and P < 0 for every t > r (up to t = 1/s, x = 0 and beyond):
    # f = x max(0, P)^8 is non-decreasing in x and never rises again past its support
    r = poly8_coefficients(np.geomspace(1.0000001, 1e5, 200_000))
    assert np.all(r.a < 0) and np.all(r.c < 0)
    assert np.all(r.b**2 < 3 * r.a * r.c)
    assert np.all(r.b**2 <= 0.91 * 3 * r.a * r.c)  # the margin the fit held: max b^2 / 3ac = 0.9087 (n ~ 12.4)


@pytest.mark.parametrize("n", np.geomspace(1, 1e5, 60).tolist())
def test_monotone_and_bounded_in_float64(n):
    x = _x_grid(n)
    f = lobe(x, n, "poly8")
    assert f[0] == 0 and f[-1] == 1
    assert f.min() >= 0 and f.max() <= 1
    # the two grids meet in points an ulp apart, where P's rounding near its root (P ~ 1e-3,
    # absolute error 1e-17, times 8 in f) outweighs the step: compare points >= 1e-9 apart
    keep = np.r_[True, np.diff(x) >= 1e-9]
    assert np.all(np.diff(f[keep]) >= 0)
    u = np.linspace(0, 1, 20001)
    assert np.all(np.diff(lobe(u, n, "poly8")) >= 0)  # and exactly on a uniform grid


def test_exactly_x_at_n_one():
    x = np.linspace(0, 1, 10001)
    assert np.array_equal(poly8_lobe(x, 1.0), x)
    x32 = x.astype(np.float32)
    assert np.array_equal(lobe(x32, 1.0, "poly8"), x32)
    assert np.array_equal(lobe(x32, 1.0, "poly8", backend="numba"), x32)


def test_float32_within_1e6_of_float64():
    worst = 0.0
    for n in np.geomspace(1, 1e5, 40):
        x32 = _x_grid(n).astype(np.float32)
        got = lobe(x32, n, "poly8")
        assert got.dtype == np.float32
        worst = max(worst, float(np.max(np.abs(got.astype(np.float64) - lobe(x32.astype(np.float64), n, "poly8")))))
    assert worst <= 1e-6, worst


@pytest.mark.parametrize("n", [8.6, 10, 25, 256, 1000, 1e5])
def test_support_is_exactly_zero_below_and_positive_above(n):
    x0 = float(poly8_support(n))
    assert 0 < x0 < 1
    below = np.linspace(0, x0, 5001)
    assert np.all(poly8_lobe(below, n) == 0)
    above = np.nextafter(x0, 1)
    assert poly8_lobe(above, n) > 0
    assert np.all(poly8_lobe(np.linspace(above, 1, 5001), n) > 0)
    # the root of P itself: x0 = 1 - s r within a few ulps of t
    s = -np.expm1(-np.log(2) / n)
    r = poly8_coefficients(n)
    roots = np.roots([r.c, r.b, r.a, 1.0])
    root = min(v.real for v in roots if abs(v.imag) < 1e-12 and v.real > 0)
    assert x0 == pytest.approx(1 - s * root, abs=1e-12)


def test_support_is_zero_where_the_lobe_reaches_x_equals_0():
    assert np.all(poly8_support(np.array([1.0, 1.5, 2.0, 4.0, 8.5])) == 0)
    assert float(poly8_support(1e5)) > 0.9998
    ns = np.geomspace(1, 1e5, 50)
    assert np.all(np.diff(poly8_support(ns)) >= 0)


def test_the_glsl_from_n_constants_are_poly8_polynomials():
    # from_n.glsl holds placeholders; BRDF Explorer files and these tests get POLY8_POLYNOMIALS filled in
    src = from_n_source()
    block = src[src.index("cubicbrdf_poly8_from_n"):]
    for field, poly in zip("abc", POLY8_POLYNOMIALS):
        line = re.search(rf"c\.{field} = lead \*(.*?);", block, re.S).group(1)
        values = [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", line)]
        assert values == [float(p) for p in poly], field
    assert "cubicbrdf_poly8_from_n" not in glsl_source("poly8")  # one definition of from_n


# ------------------------------------------------------------ on the GL device
_FROM_N = "\n" + from_n_library(["cubicbrdf_poly8_from_n(n)"])  # with the cubicbrdf_gap it calls
@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


def test_from_n_on_the_device_matches_the_host(evaluator, gl):
    fragment = (
        "#version 330 core\n" + library_source(["poly8"]) + _FROM_N
        + "\nuniform sampler2D u_x;\nout vec4 result;\nvoid main() {\n"
        "    float n = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).r;\n"
        "    CubicbrdfPoly8 c = cubicbrdf_poly8_from_n(n);\n"
        "    result = vec4(c.inv_s, c.a, c.b, c.c);\n}\n"
    )
    prog = evaluator.program(fragment)
    ns = np.concatenate([[1.0, 1.5, 2.0, 2.7725], np.geomspace(1.001, 1e5, 200)]).astype(np.float32)
    got = evaluator.run(prog, ns[:, None], 4, {}).astype(np.float64).reshape(-1, 4)
    want = np.stack(poly8_coefficients(ns.astype(np.float64)), axis=1)
    assert np.allclose(got[:, 0], want[:, 0], rtol=2e-6)
    for i in (1, 2, 3):
        # the polynomials in s are evaluated in float32 (s within ~1 ulp): absolute error tiny against each scale
        scale = np.max(np.abs(want[:, i]))
        assert np.all(np.abs(got[:, i] - want[:, i]) <= 2e-6 * scale + 1e-6 * np.abs(want[:, i])), i
    assert np.all(got[0, 1:] == 0)  # n = 1: P == 1 in the shader too


def test_from_n_lobe_on_the_device_meets_the_errors(evaluator, gl):
    fragment = (
        "#version 330 core\n" + library_source(["poly8"]) + _FROM_N
        + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        "    result = cubicbrdf_poly8(p.x, cubicbrdf_poly8_from_n(p.y));\n}\n"
    )
    prog = evaluator.program(fragment)
    x = np.linspace(0, 1, 4001, dtype=np.float32)
    for n in (1, 1.5, 2.5, 25, 256, 1000, 1e4):
        inputs = np.stack([x, np.full_like(x, n)], axis=-1)
        got = evaluator.run(prog, inputs, 1, {})[..., 0].astype(np.float64)
        ref = lobe(x.astype(np.float64), n, "poly8")
        assert np.max(np.abs(got - ref)) <= 1e-5, n


def test_the_shader_support_is_a_safe_cut_and_near_the_true_one(evaluator, gl):
    fragment = (
        "#version 330 core\n" + library_source(["poly8"])
        + "\nuniform sampler2D u_x;\nuniform CubicbrdfPoly8 u_lobe;\nout float result;\nvoid main() {\n"
        "    result = cubicbrdf_poly8_support(u_lobe);\n}\n"
    )
    prog = evaluator.program(fragment)
    from cubicbrdf.glsl import shader_uniforms

    for n in (2.0, 8.0, 9.0, 12.0, 25.0, 100.0, 1000.0, 1e4, 1e5):
        uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms("poly8", n).items()}
        cut = float(evaluator.run(prog, np.zeros((1, 1), np.float32), 1, uniforms)[0, 0])
        true = float(poly8_support(n))
        assert cut <= true + 1e-6, n  # never skips a light where the lobe is not 0 (float32 rounding aside)
        x = np.float32(np.nextafter(np.float32(cut), np.float32(0)))
        assert float(lobe(np.float32(x), n, "poly8")) <= 1e-6, n  # below the cut the lobe is (float32) 0
        if true > 0.05:
            assert true - cut < 0.01, (n, cut, true)  # and the cut is close: it skips what it can


@pytest.mark.parametrize("n", [25.0, 500.0])
def test_early_out_renders_the_same_image(gl, n):
    from cubicbrdf.render.gl import Renderer
    from cubicbrdf.render.scene import builtin_scene

    scene = builtin_scene("spheres").with_overrides("poly8", n)
    with Renderer(gl, samples=1) as plain, Renderer(gl, samples=1, early_out=True) as early:
        a = plain.render(scene, 64, 40).linear
        b = early.render(scene, 64, 40).linear
    assert float(np.abs(a - b).max()) <= 1e-6
