"""exp2lin, x exp2(c (x - 1)): its goals from n = 42.8 up (and not below), monotonicity, float32, n = 1,
its cost in the GPU compilers' instruction mix, and the recommendation by n.

Goal grid: 120 log-spaced n in [42.8, 1e5], each on 6001 x uniform in [0, 1]
and 6001 uniform in t = (1 - x)/s over [0, min(1/s, 40)] (scripts/fit_exp2lin.py
reports on 2000 n).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from cubicbrdf import lobe
from cubicbrdf._measured import MEASURED
from cubicbrdf.coefficients import EXP2LIN_ACCURATE_FROM, exp2lin_coefficients
from cubicbrdf.recommend import ACCURACY_GOALS, recommended_method

ABS_GOAL = ACCURACY_GOALS["whole_lobe_abs"]
REL_GOAL = ACCURACY_GOALS["epicentre_rel"]


def _x_grid(n):
    s = -np.expm1(-np.log(2) / n)
    x = np.concatenate([np.linspace(0, 1, 6001), 1 - s * np.linspace(0, min(1 / s, 40.0), 6001)])
    return np.unique(x[(x >= 0) & (x <= 1)])


def _errors(n):
    x = _x_grid(n)
    exact = x**n
    err = np.abs(lobe(x, n, "exp2lin") - exact)
    epi = exact >= 0.5
    return float(err.max()), float((err[epi] / exact[epi]).max())


def test_both_goals_are_met_from_the_documented_n_up():
    worst = [(_errors(n), n) for n in np.geomspace(EXP2LIN_ACCURATE_FROM, 1e5, 120)]
    whole, n_whole = max((w[0], n) for w, n in worst)
    rel, n_rel = max((w[1], n) for w, n in worst)
    assert whole <= ABS_GOAL and rel <= REL_GOAL, (whole, n_whole, rel, n_rel)
    # the bound is where the fit reaches both goals at once: tight at 42.8, not a margin
    assert n_whole == n_rel == EXP2LIN_ACCURATE_FROM
    assert whole > 0.99 * ABS_GOAL and rel > 0.99 * REL_GOAL


@pytest.mark.parametrize("n, whole, rel", [(2.0, 0.0376, 0.0216), (20.0, 0.0082, 0.0042), (40.0, 0.00419, 0.00214)])
def test_below_it_one_coefficient_misses_the_goals_as_documented(n, whole, rel):
    got_whole, got_rel = _errors(n)
    assert got_whole == pytest.approx(whole, rel=0.03) and got_rel == pytest.approx(rel, rel=0.03)
    assert got_whole > ABS_GOAL and got_rel > REL_GOAL


@given(st.floats(1.0, 1e6))
def test_the_rate_is_non_negative_so_the_lobe_rises(n):
    # f' = 2^{c (x - 1)} (1 + c x ln 2) > 0 for c >= 0
    assert float(exp2lin_coefficients(n).c) >= 0.0


@pytest.mark.parametrize("n", [1.0, 1.5, 3.0, 42.8, 1e3, 1e5])
def test_monotone_and_bounded_in_float64(n):
    f = lobe(_x_grid(n), n, "exp2lin")
    assert f.min() >= 0 and f.max() <= 1 and f[-1] == 1.0
    assert np.all(np.diff(f) >= -1e-14 * f[1:])


def test_exactly_x_at_n_one():
    x = np.linspace(0, 1, 1001)
    assert float(exp2lin_coefficients(1.0).c) == 0.0
    assert np.array_equal(lobe(x, 1.0, "exp2lin"), x)
    assert np.array_equal(lobe(x.astype(np.float32), 1.0, "exp2lin", backend="numba"), x.astype(np.float32))


@pytest.mark.parametrize("n", np.geomspace(1, 1e5, 12).tolist())
def test_float32_within_1e6_of_float64(n):
    x = _x_grid(n).astype(np.float32)
    f32 = lobe(x, n, "exp2lin").astype(np.float64)
    f64 = lobe(x.astype(np.float64), n, "exp2lin")
    assert np.max(np.abs(f32 - f64)) <= 1e-6


# ------------------------------------------------------------ the GPU compilers
def test_one_transcendental_and_two_thirds_of_pow_on_rdna():
    from cubicbrdf.bench.isa import measure

    isa = measure(["exp2lin"], archs=["gfx1030", "gfx1100"], lights=(64,), variants=("uniform",),
                  stages=("fragment",))
    for arch in ("gfx1030", "gfx1100"):
        entry = isa[arch]["exp2lin"]["uniform"]["lights"]["64"]
        assert entry["marginal"]["counts"]["transcendental"] == 64  # one v_exp_f32 a light
        assert entry["ratio_to_pow"] <= 0.7, (arch, entry["ratio_to_pow"])  # the goal is <= 0.9


# ------------------------------------------------------------ recommended_method by n
def test_the_measured_accurate_run_agrees_with_the_fit():
    first, last = MEASURED["accuracy"]["exp2lin"]["accurate_over"]
    assert EXP2LIN_ACCURATE_FROM <= first <= EXP2LIN_ACCURATE_FROM * 1.03 and last == 1e5  # the first grid n above
    # on llvmpipe x c - c is not fused: x c rounds first, n 6e-8 relative, over 0.2 % from n ~ 3e4
    first, last = MEASURED["accuracy_on"]["software"]["exp2lin"]["accurate_over"]
    assert first == MEASURED["accuracy"]["exp2lin"]["accurate_over"][0] and 2e4 <= last < 1e5


@pytest.mark.parametrize("target", ["gpu", "cpu", "software"])
@pytest.mark.parametrize("n", [1.0, 2.0, 10.0, 42.0, 50.0, 1e3, 1e5])
def test_the_choice_by_n_is_the_cheapest_model_accurate_at_n(target, n):
    costs = MEASURED["cost"][target]["ratio_to_pow"]
    accuracy = MEASURED["accuracy_on"].get(target, MEASURED["accuracy"])
    accurate = [m for m, a in accuracy.items() if m != "source" and a["accurate_over"] is not None
                and a["accurate_over"][0] <= n <= a["accurate_over"][1] and costs.get(m) is not None]
    name = recommended_method(target, n)
    assert name in accurate and costs[name] == min(costs[m] for m in accurate)


def test_on_a_gpu_exp2lin_is_chosen_for_glossy_materials_only():
    assert recommended_method("gpu", 200) == "exp2lin"
    assert recommended_method("gpu", 10) != "exp2lin"
    assert recommended_method("gpu") != "exp2lin"  # not accurate for every n


@pytest.mark.parametrize("bad", [0.5, 2e5, float("nan"), float("inf"), [10.0, 20.0]])
def test_a_bad_exponent_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match=r"^n must be"):
        recommended_method("gpu", bad)
