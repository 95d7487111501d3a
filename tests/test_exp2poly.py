"""exp2poly, x exp2((x - 1) R(x)): its goals, monotonicity, float32, n = 1, the GL shader's FMA form;
PhongApprox's errors; recommended_method.

Grids (coarser than scripts/fit_exp2poly.py's report, which uses 3655 n with
20002 x each and refined maxima):
- goals: 160 log-spaced n in [1, 1e5] plus n = 2.3 .. 2.7 (the worst zone,
  around the split, 21 values), each on 6001 x uniform in [0, 1] and 6001
  uniform in t over [0, min(1/s, 40)];
- monotonicity: the slope polynomial's minimum over 20 000 log-spaced n and a
  direct float64 check on 60 n; float32 against float64: 40 n in [1, 1e5].
"""

from __future__ import annotations

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf import lobe
from cubicbrdf.coefficients import EXP2POLY_SPLIT, exp2poly_coefficients, exp2poly_k
from cubicbrdf.glsl import library_source
from cubicbrdf.render.evaluator import GLLobeEvaluator
from cubicbrdf.glsl.in_shader import from_n_library
from cubicbrdf.recommend import ACCURACY_GOALS, TARGETS, recommended_method
from cubicbrdf._measured import MEASURED

ABS_GOAL = 1 / 255
REL_GOAL = 0.002
GOAL_N = np.unique(np.concatenate([np.geomspace(1, 1e5, 160), np.linspace(2.3, 2.7, 21)]))


def _x_grid(n):
    s = -np.expm1(-np.log(2) / n)
    x = np.concatenate([np.linspace(0, 1, 6001), 1 - s * np.linspace(0, min(1 / s, 40.0), 6001)])
    return np.unique(x[(x >= 0) & (x <= 1)])


_ERRORS = {}


def errors(method):
    if method not in _ERRORS:
        worst_abs, worst_rel = (0.0, 0.0), (0.0, 0.0)
        for n in GOAL_N:
            x = _x_grid(n)
            exact = x**n
            err = np.abs(lobe(x, n, method) - exact)
            epi = exact >= 0.5
            worst_abs = max(worst_abs, (float(err.max()), float(n)))
            worst_rel = max(worst_rel, (float((err[epi] / exact[epi]).max()), float(n)))
        _ERRORS[method] = worst_abs, worst_rel
    return _ERRORS[method]


def test_both_goals_are_met_for_every_n():
    (whole, n_abs), (rel, n_rel) = errors("exp2poly")
    assert whole <= ABS_GOAL, (whole, n_abs)
    assert rel <= REL_GOAL, (rel, n_rel)
    # what scripts/fit_exp2poly.py reports (0.2775 % and 0.1417 %, both at n = 2.5005): the grid finds them
    assert whole == pytest.approx(0.002775, rel=0.02) and 2.45 <= n_abs <= 2.55
    assert rel == pytest.approx(0.001417, rel=0.02) and 2.45 <= n_rel <= 2.55


def test_large_n_is_far_inside_the_goals():
    for n in (100.0, 1e4, 1e5):
        x = _x_grid(n)
        assert np.max(np.abs(lobe(x, n, "exp2poly") - x**n)) < 0.1 * ABS_GOAL, n


def test_phong_approx_misses_both_goals_where_documented():
    (whole, n_abs), (rel, n_rel) = errors("phong_approx")
    assert n_abs == 1.0 and whole == pytest.approx(0.1695, abs=0.001)  # e^-1.775 at x = 0, n = 1
    assert whole > ABS_GOAL and rel > REL_GOAL
    x = _x_grid(16.0)
    assert np.max(np.abs(lobe(x, 16.0, "phong_approx") - x**16)) == pytest.approx(0.0097, abs=0.0005)


def test_slope_polynomial_is_positive_so_the_lobe_rises():
    # f' = 2^y (1 + x ln 2 dy/dx), dy/dx = (n - 1)/ln 2 (k1 + 2 k2 u + 3 k3 u^2 + 4 k4 u^3) > 0 on [0, 1]
    ns = np.geomspace(1.000001, 1e5, 20_000)
    k = np.array(exp2poly_k(ns))
    u = np.linspace(0, 1, 201)[:, None]
    q = k[0] + 2 * k[1] * u + 3 * k[2] * u**2 + 4 * k[3] * u**3
    assert q.min() > 0.7


@pytest.mark.parametrize("n", np.geomspace(1, 1e5, 60).tolist())
def test_monotone_and_bounded_in_float64(n):
    x = _x_grid(n)
    f = lobe(x, n, "exp2poly")
    assert f.min() >= 0 and f.max() <= 1
    # non-decreasing to float64 rounding (the two grids hold cosines an ulp apart, below 1/2 where x - 1 rounds)
    assert np.all(np.diff(f) >= -1e-14 * f[1:])


def test_exactly_x_at_n_one_and_the_coefficients_vanish():
    x = np.linspace(0, 1, 1001)
    assert np.array_equal(lobe(x, 1.0, "exp2poly"), x)
    assert np.array_equal(lobe(x.astype(np.float32), 1.0, "exp2poly", backend="numba"), x.astype(np.float32))
    assert [float(c) for c in exp2poly_coefficients(1.0)] == [0.0, 0.0, 0.0, 0.0]


def test_three_coefficients_from_the_split_up():
    assert float(exp2poly_coefficients(EXP2POLY_SPLIT).c3) == 0.0
    assert float(exp2poly_coefficients(np.nextafter(EXP2POLY_SPLIT, 0)).c3) != 0.0


def test_float32_within_1e6_of_float64():
    for n in np.geomspace(1, 1e5, 40):
        x = _x_grid(n)
        f32 = lobe(x.astype(np.float32), n, "exp2poly").astype(np.float64)
        f64 = lobe(x.astype(np.float32).astype(np.float64), n, "exp2poly")
        assert np.max(np.abs(f32 - f64)) <= 1e-6, n


# ------------------------------------------------------------ recommended_method
def test_recommendations_are_accurate_and_cheapest_on_the_measurements():
    for target in TARGETS:
        name = recommended_method(target)
        accuracy = MEASURED["accuracy_on"].get(target, MEASURED["accuracy"])
        acc = accuracy[name]
        assert acc["whole_lobe_abs"] <= ACCURACY_GOALS["whole_lobe_abs"]
        assert acc["epicentre_rel"] <= ACCURACY_GOALS["epicentre_rel"]
        costs = MEASURED["cost"][target]["ratio_to_pow"]
        accurate = [m for m, a in accuracy.items() if m != "source" and a["whole_lobe_abs"] <= ABS_GOAL
                    and a["epicentre_rel"] <= REL_GOAL and m in costs]
        assert costs[name] == min(costs[m] for m in accurate), target
        assert MEASURED["cost"][target]["source"]


def test_the_accurate_run_agrees_with_the_worst_errors():
    # a model meets both goals at every measured n exactly when its run is the whole range
    for accuracy in (MEASURED["accuracy"], MEASURED["accuracy_on"]["software"]):
        for m, a in accuracy.items():
            everywhere = a["whole_lobe_abs"] <= ABS_GOAL and a["epicentre_rel"] <= REL_GOAL
            assert everywhere == (a["accurate_over"] == [1.0, 1e5]), m


def test_the_measured_accuracy_agrees_with_the_lobes():
    (whole, _), (rel, _) = errors("exp2poly")
    assert MEASURED["accuracy"]["exp2poly"]["whole_lobe_abs"] == pytest.approx(whole, rel=0.05)
    assert MEASURED["accuracy"]["exp2poly"]["epicentre_rel"] == pytest.approx(rel, rel=0.05)


@pytest.mark.parametrize("bad", ["GPU!", "", "vulkan", 3, None])
def test_a_bad_target_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match=r"target must be one of 'gpu', 'cpu', 'software', got"):
        recommended_method(bad)


def test_targets_are_case_insensitive_and_exported():
    assert cubicbrdf.recommended_method(" GPU ") == recommended_method("gpu")


# ------------------------------------------------------------ on the GL device
@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


def test_from_n_lobe_on_the_device_matches_float64(evaluator, gl):
    fragment = (
        "#version 330 core\n" + library_source(["exp2poly"]) + "\n"
        + from_n_library(["cubicbrdf_exp2poly_from_n(n)"])
        + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        "    result = cubicbrdf_exp2poly(p.x, cubicbrdf_exp2poly_from_n(p.y));\n}\n"
    )
    prog = evaluator.program(fragment)
    s = -np.expm1(-np.log(2) / 1e5)
    x = np.unique(np.concatenate([np.linspace(0, 1, 2001), 1 - s * np.linspace(0, 40, 2001)])).astype(np.float32)
    for n in (1, 1.5, 2.4999, 2.5, 25, 1000, 1e5):
        inputs = np.stack([x, np.full_like(x, n)], axis=-1)
        got = evaluator.run(prog, inputs, 1, {})[..., 0].astype(np.float64)
        ref = lobe(x.astype(np.float64), n, "exp2poly")
        # mix(-R, 0, x) rounds once on llvmpipe too; written x * R - R it missed by ~6e-8 n here
        assert np.max(np.abs(got - ref)) <= 2e-6, (n, float(np.max(np.abs(got - ref))))
