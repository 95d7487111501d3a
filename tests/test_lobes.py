"""Lobe models: reference values, the paper's conditions, float32, dtype/shape, bad input."""

from __future__ import annotations

import warnings

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _reference import mp_reference
from _support import model_forms, model_names, variant_params
import cubicbrdf
from cubicbrdf import LOBE_METHODS, lobe, lobe_derivative, split_point
from cubicbrdf.lobes import combined_lobe, cubic_lobe, power_k_lobe, tail_lobe

# Every list of models below comes from the registry: a new model gets every test.
ALL = sorted(LOBE_METHODS)
VARIANTS = variant_params()  # every form of every model (the paper's monomial forms too)
# The per-model public functions (cubic_lobe, ...): every model but the presets (power_k8 = power_k, k=8).
# the models with public per-model functions (combined_lobe, ...): optional for a new model
MODEL_FUNCTIONS = model_names(lambda model: not model.fixed and hasattr(cubicbrdf.lobes, f"{model.name}_lobe"))


# ---------------------------------------------------------------- reference values
@pytest.mark.parametrize("method", ALL)
@pytest.mark.parametrize("n", [1, 2.5, 5, 25, 100, 256, 1000])
def test_reference_values(method, n):
    xs = [0.0, 0.1, 0.5, 0.8, 0.9, 0.95, 0.99, 0.999, 0.99999, 1.0]
    got = lobe(np.array(xs), n, method)
    ref = np.array([float(mp_reference(method, x, n)) for x in xs])
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(ref).max()))


@pytest.mark.parametrize("method", ALL)
@pytest.mark.parametrize("n", [1, 3.5, 25, 256])
def test_derivative_matches_numerical_derivative(method, n):
    xs = [0.3, 0.7, 0.95, 0.999]
    for x in xs:
        if method.startswith("power_k") and float(mpmath.sqrt(n / 4) * mpmath.acos(x)) > 1.5:
            continue  # near/after the cut-off the derivative is not smooth
        if method == "combined" and abs(x - float(split_point(n))) < 1e-6:
            continue
        ref = mpmath.diff(lambda t: mp_reference(method, t, n), x)
        got = float(lobe_derivative(x, n, method))
        assert got == pytest.approx(float(ref), rel=1e-9, abs=1e-12), (method, n, x)


def test_power_k_option_and_presets_agree():
    x = np.linspace(0, 1, 101)
    for k in (2, 4, 8):
        assert np.array_equal(lobe(x, 25, "power_k", k=k), lobe(x, 25, f"power_k{k}"))
    assert np.array_equal(lobe(x, 25, "power_k"), lobe(x, 25, "power_k4"))
    assert np.array_equal(power_k_lobe(x, 25, k=2.5), lobe(x, 25, "power_k", k=2.5))


@pytest.mark.parametrize("method", MODEL_FUNCTIONS)
def test_per_model_functions_equal_dispatcher(method):
    fn = getattr(cubicbrdf.lobes, f"{method}_lobe")
    dfn = getattr(cubicbrdf.lobes, f"{method}_lobe_derivative")
    x = np.linspace(0, 1, 57)
    assert np.array_equal(fn(x, 17.0), lobe(x, 17.0, method))
    assert np.array_equal(dfn(x, 17.0), lobe_derivative(x, 17.0, method))


# ---------------------------------------------------------------- the paper's conditions
@pytest.mark.parametrize("n", list(range(1, 257)))
def test_cubic_and_tail_conditions(n):
    q = split_point(n)
    assert cubic_lobe(1.0, n) == 1.0
    assert cubic_lobe(0.0, n) == 0.0
    assert cubic_lobe(q, n) == pytest.approx(0.5, abs=1e-13)
    assert tail_lobe(q, n) == pytest.approx(0.5, abs=1e-13)
    slope = n * q ** (n - 1)
    assert float(lobe_derivative(q, n, "cubic")) == pytest.approx(slope, rel=1e-10)
    assert float(lobe_derivative(q, n, "tail")) == pytest.approx(slope, rel=1e-10)


@pytest.mark.parametrize("n", list(range(1, 257)))
def test_combined_is_a_bounded_monotone_c1_lobe(n):
    q = float(split_point(n))
    x = np.unique(np.concatenate([np.linspace(0, 1, 4001), np.linspace(q - 1e-3, min(1, q + 1e-3), 401)]))
    f = combined_lobe(x, n)
    assert f.min() >= 0 and f.max() <= 1
    assert np.all(np.diff(f) >= 0), "combined must be non-decreasing"
    assert combined_lobe(0.0, n) == 0 and combined_lobe(1.0, n) == 1
    # C1 at q: one-sided values and slopes agree
    hi, lo = np.nextafter(q, 2.0), np.nextafter(q, -1.0)
    assert abs(combined_lobe(hi, n) - combined_lobe(lo, n)) < 1e-13
    assert lobe_derivative(hi, n) == pytest.approx(lobe_derivative(lo, n), rel=1e-9)


@pytest.mark.parametrize("method", [m for m in ALL if LOBE_METHODS[m].exact_at_one])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_n_one_gives_exactly_x(method, dtype):
    x = np.linspace(0, 1, 10001).astype(dtype)
    if method == "cubic":
        x = x[x >= 0.5]  # the cubic is a lobe only on its own zone; elsewhere see below
    assert np.array_equal(lobe(x, 1, method), x)


def test_cubic_at_n_one_is_x_everywhere_in_float64():
    x = np.linspace(0, 1, 10001)
    assert np.array_equal(cubic_lobe(x, 1), x)


@pytest.mark.parametrize("method", model_names(lambda model: not model.exact_at_one))
def test_models_that_cannot_be_x_at_n_one_say_so(method):
    x = np.linspace(0.1, 0.9, 9)
    assert not np.allclose(lobe(x, 1, method), x)


def test_the_paper_comparison_models_are_not_x_at_n_one():
    # the paper's point about its peers (sg and power-k are never x at n = 1): these names are the claim
    assert {"sg", "power_k2", "power_k4", "power_k8"} <= set(model_names(lambda model: not model.exact_at_one))


# ---------------------------------------------------------------- float32
F32_N = np.unique(np.concatenate([np.arange(1, 257), np.geomspace(1, 10_000, 160), [1000.0, 10_000.0]]))


def _float32_grid(n):
    q = float(split_point(n))
    parts = [
        np.linspace(0, 1, 4097, dtype=np.float32),
        np.linspace(max(0, q - 2e-4), min(1, q + 2e-4), 801).astype(np.float32),
        (1 - np.geomspace(1e-7, 1e-1, 400)).astype(np.float32),
    ]
    return np.unique(np.clip(np.concatenate(parts), 0, 1))


def _float32_error(method, n, form):
    x32 = _float32_grid(n)
    x64 = x32.astype(np.float64)
    if method == "cubic":
        keep = x64**n >= 0.5
        x32, x64 = x32[keep], x64[keep]
    options = {"form": form} if model_forms(LOBE_METHODS[method]) else {}
    got = lobe(x32, n, method, **options)
    assert got.dtype == np.float32
    ref = lobe(x64, n, method, **options)
    return float(np.max(np.abs(got.astype(np.float64) - ref)))


@pytest.mark.parametrize("method", ALL)  # each model in its stable (default) form
def test_stable_forms_float32_within_1e6_for_n_up_to_10000(method):
    worst = max(_float32_error(method, n, "stable") for n in F32_N)
    assert worst <= 1e-6, worst


@settings(max_examples=60, deadline=None)
@given(n=st.floats(1, 10_000), x=st.floats(0, 1, width=32))
def test_stable_combined_float32_pointwise(n, x):
    x32 = np.float32(x)
    assert abs(float(combined_lobe(x32, n)) - float(combined_lobe(float(x32), n))) <= 1e-6


@pytest.mark.parametrize("n, at_least", [(256, 1e-5), (10_000, 0.1)])
def test_monomial_form_fails_in_float32(n, at_least):
    # The paper's formulas as written cancel: a, b, c ~ n^2 with alternating
    # signs, and A - B x subtracts two numbers near 2n.
    assert _float32_error("combined", n, "monomial") > at_least
    assert _float32_error("combined", n, "monomial") > 50 * _float32_error("combined", n, "stable")


# The peers (schlick, sg, exact, power-k) are held to the same 1e-6 in float32 by
# test_stable_forms_float32_within_1e6_for_n_up_to_10000, which walks every model.


# ---------------------------------------------------------------- dtype and shape
@pytest.mark.parametrize("method, options", VARIANTS)
def test_dtype_rules(method, options):
    assert lobe(np.float32(0.9), 10, method, **options).dtype == np.float32
    assert lobe(np.array([0.9], np.float32), np.float64(10), method, **options).dtype == np.float32
    assert lobe(np.array([0.9], np.float16), 10, method, **options).dtype == np.float16
    assert lobe(np.array([0, 1]), 10, method, **options).dtype == np.float64
    assert lobe(0.9, 10, method, **options).dtype == np.float64


@pytest.mark.parametrize("method, options", VARIANTS)
def test_shapes_broadcast_and_scalars_stay_scalars(method, options):
    x = np.linspace(0, 1, 6).reshape(2, 3, 1)
    n = np.array([1.0, 5.0, 25.0, 256.0])
    out = lobe(x, n, method, **options)
    assert out.shape == (2, 3, 4)
    for i in range(4):
        assert np.array_equal(out[..., i], lobe(x[..., 0], n[i], method, **options))
    scalar = lobe(0.5, 3, method, **options)
    assert isinstance(scalar, np.floating) and np.ndim(scalar) == 0
    assert lobe(np.empty((0, 3)), 5, method, **options).shape == (0, 3)
    assert isinstance(lobe_derivative(0.5, 3, method, **options), np.floating)


@pytest.mark.parametrize("method, options", VARIANTS)
def test_x_is_clamped_and_nan_propagates(method, options):
    out = lobe(np.array([-0.5, 1.5, np.nan, -np.inf, np.inf]), 25, method, **options)
    assert out[0] == lobe(0.0, 25, method, **options) and out[1] == lobe(1.0, 25, method, **options)
    assert np.isnan(out[2])
    assert out[3] == lobe(0.0, 25, method, **options) and out[4] == lobe(1.0, 25, method, **options)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("bad", [0, 0.999, -1, float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("method, options", VARIANTS)
def test_bad_n_is_a_value_error_naming_n(method, options, bad):
    with pytest.raises(ValueError, match=r"^n must be a finite real number >= 1, got"):
        lobe(0.5, bad, method, **options)
    with pytest.raises(ValueError, match=r"^n must be"):
        lobe_derivative(0.5, np.array([2.0, bad]), method, **options)


@pytest.mark.parametrize("bad", ["5", None, object(), True, np.array(["a"]), 3 + 0j])
def test_non_numeric_n_is_a_type_error(bad):
    with pytest.raises(TypeError, match=r"^n must be a real number"):
        lobe(0.5, bad)


@pytest.mark.parametrize("bad", ["0.5", None, 0.5j])
def test_non_numeric_x_is_a_type_error(bad):
    with pytest.raises(TypeError, match=r"^x must be a real number"):
        lobe(bad, 5)


def test_unknown_method_lists_the_valid_ones():
    with pytest.raises(ValueError, match=r"unknown method 'blinn'; valid methods: 'exact', 'schlick'.*'combined'"):
        lobe(0.5, 5, method="blinn")
    with pytest.raises(TypeError):
        lobe(0.5, 5, method=3)


def test_method_names_are_normalised_once():
    assert lobe(0.9, 5, " Power-K8 ") == lobe(0.9, 5, "power_k8")
    assert lobe(0.9, 5, "COMBINED") == lobe(0.9, 5)


@pytest.mark.parametrize(
    "method, options",
    # named on purpose: another model's option (k, form) and a preset's fixed k are refused too
    [("exact", {"k": 2}), ("combined", {"k": 2}), ("power_k4", {"k": 2}), ("schlick", {"form": "stable"}),
     ("combined", {"fast": True})],
)
def test_unknown_options_are_type_errors(method, options):
    with pytest.raises(TypeError, match="unexpected keyword option"):
        lobe(0.5, 5, method, **options)


@pytest.mark.parametrize("method", ALL)
def test_every_model_refuses_an_unknown_option(method):
    with pytest.raises(TypeError, match="unexpected keyword option"):
        lobe(0.5, 5, method, fast=True)
    with pytest.raises(TypeError, match="unexpected keyword option"):
        lobe_derivative(0.5, 5, method, fast=True)


@pytest.mark.parametrize("bad_k", [0, 0.5, float("nan"), -2])
def test_bad_k(bad_k):
    with pytest.raises(ValueError, match=r"^k must be"):
        lobe(0.5, 5, "power_k", k=bad_k)
    with pytest.raises(ValueError, match=r"^k must be"):
        power_k_lobe(0.5, 5, k=bad_k)


def test_bad_form():
    with pytest.raises(ValueError, match="unknown form 'horner'.*'stable', 'monomial'"):
        lobe(0.5, 5, "cubic", form="horner")


def test_package_exports():
    for name in cubicbrdf.__all__:
        assert hasattr(cubicbrdf, name), name


@settings(max_examples=150, deadline=None)
@given(n=st.floats(1, 1000))
def test_rational4_is_a_bounded_monotone_lobe_for_any_real_n(n):
    x = np.linspace(0, 1, 20001)
    f = lobe(x, n, "rational4")
    assert f[0] == 0 and f[-1] == 1
    assert f.min() >= 0 and f.max() <= 1
    assert np.all(np.diff(f) >= 0)
    assert np.all(lobe_derivative(x, n, "rational4") >= 0)


@pytest.mark.parametrize("n", [1, 1.68, 2, 5, 25, 100, 256, 1000])
def test_rational4_meets_the_issue_targets(n):
    # whole lobe <= 1 % of the peak, epicentre relative <= 0.6 % (docs/beyond.md)
    x = np.unique(np.concatenate([np.linspace(0, 1, 200001), 1 - np.geomspace(1e-9, 1e-2, 2000)]))
    exact = x**n
    err = np.abs(lobe(x, n, "rational4") - exact)
    assert err.max() <= 0.01
    epi = exact >= 0.5
    assert (err[epi] / exact[epi]).max() <= 0.006


def test_rational4_coefficients_prove_monotonicity():
    # a > 0, c > 0 and b^2 < 3ac make P'(t) = a + 2bt + 3ct^2 > 0 for every t
    from cubicbrdf import rational4_coefficients

    r = rational4_coefficients(np.geomspace(1.0000001, 1e6, 20000))
    assert np.all(r.a > 0) and np.all(r.c > 0)
    assert np.all(r.b**2 < 3 * r.a * r.c)


@pytest.mark.parametrize("method", ALL)
@pytest.mark.parametrize(
    "backend, dtype, n",
    [("numpy", np.float16, 7e4)]  # the compiled kernels take float32 and float64 only
    + [(b, d, n) for b in ("numpy", "numba") for d, n in ((np.float32, 1e39), (np.float32, 1e300), (np.float64, 1e300))],
)
def test_exponents_too_large_for_the_dtype_saturate(method, dtype, n, backend):
    # coefficients saturate at the dtype's largest value: no inf * 0 = NaN at x = 1, no overflow warning
    x = np.array([0.0, 0.5, 1.0], dtype=dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = lobe(x, n, method, backend=backend)
    if method == "cubic":  # a lobe only on its zone, here x = 1 alone (outside it may overflow)
        assert out[-1] == 1, out
        return
    assert not np.any(np.isnan(out)), out
    if method != "tail":  # the tail alone is no lobe at x = 1
        assert out[-1] == 1 and np.all(out[:2] <= 1e-3), out


HUGE_N = [(np.float16, n) for n in (457.0, 7e4, 1e5, 1e20, 1e300)] + [
    (np.float32, n) for n in (3.3e19, 1e20, 1e39, 1e300)
] + [(np.float64, n) for n in (1e154, 1e155, 1e300, 1.7976931348623157e308)]


@pytest.mark.parametrize("method", ALL)
@pytest.mark.parametrize("dtype, n", HUGE_N)
def test_every_method_is_exact_at_0_and_1_for_huge_n(method, dtype, n):
    # Issue 14: lobe(0.0, 1e300, "cubic") was NaN (float16 from n = 457, float32 from 3.3e19).
    backends = ("numpy",) if dtype == np.float16 else ("numpy", "numba")
    x = np.array([0.0, 1.0], dtype=dtype)
    for backend in backends:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            out = lobe(x, n, method, backend=backend)
            scalar0 = lobe(dtype(0.0), n, method, backend=backend)
        assert out.dtype == dtype and scalar0.dtype == dtype
        assert out[0] == 0 and not np.signbit(out[0]), (backend, out)
        assert scalar0 == 0 and not np.signbit(scalar0), (backend, scalar0)
        if method != "tail":  # the tail alone is 1/alpha at x = 1
            assert out[1] == 1, (backend, out)
        else:
            assert np.isfinite(out[1]) and out[1] >= 1, (backend, out)


@pytest.mark.parametrize("method", ALL)
def test_lobe_at_the_largest_float64_exponent_warns_nothing(method):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = lobe(np.array([0.0, 0.5, 1.0]), 1.7976931348623157e308, method)
    assert out[0] == 0 and (method == "tail" or out[2] == 1)
    assert 0 <= out[1] <= 1e-300 or method == "cubic"


@pytest.mark.parametrize("method", ALL)
def test_negative_zero_clamps_to_positive_zero(method):
    # lobe(-0.0, 25, "exact") returned -0.0
    for dtype in (np.float16, np.float32, np.float64):
        backends = ("numpy",) if dtype == np.float16 else ("numpy", "numba")
        for backend in backends:
            out = lobe(np.array([-0.0, -1.0, -np.inf], dtype=dtype), 25, method, backend=backend)
            if method in ("sg", "phong_approx"):  # e^-n (Unreal's: e^-(n + 0.775)) at x = 0
                assert np.all(out == out[0]) and not np.any(np.signbit(out)), out
                continue
            assert np.all(out == 0) and not np.any(np.signbit(out)), (backend, dtype, out)
            scalar = lobe(dtype(-0.0), 25, method, backend=backend)
            assert scalar == 0 and not np.signbit(scalar)


def _mp_power_k(x, n, k):
    mpmath.mp.dps = 50
    y = mpmath.sqrt(mpmath.mpf(n) / mpmath.mpf(k)) * mpmath.acos(mpmath.mpf(float(x)))
    return 0.0 if y >= mpmath.pi / 2 else float(mpmath.cos(y) ** mpmath.mpf(k))


@pytest.mark.parametrize("k", [9.0, 100.0, 1e4, 1e6, 1e10, 1e12])
@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64])
def test_power_k_with_large_k_is_evaluated_robustly(k, dtype):
    # Issue 13: lobe(np.float32(0.5), 25, "power_k", k=1e10) returned 1.0 (~1e-6 expected).
    xs = np.array([0.0, 0.5, 0.9, 0.99, 0.999, 1.0])
    backends = ("numpy",) if dtype == np.float16 else ("numpy", "numba")
    for n in (1.0, 25.0, 1000.0):
        ref = np.array([_mp_power_k(x, n, k) for x in xs.astype(dtype)])
        for backend in backends:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                got = lobe(xs.astype(dtype), n, "power_k", backend=backend, k=k)
            assert got.dtype == dtype
            tol = {np.float16: 2e-3, np.float32: 2e-6, np.float64: 1e-13}[dtype]
            assert np.allclose(got, ref, rtol=tol * 10, atol=tol), (n, backend, got, ref)
    got = lobe(np.float32(0.5), 25, "power_k", k=1e10)
    assert got == pytest.approx(_mp_power_k(0.5, 25, 1e10), rel=1e-5)


def test_power_k_above_its_bound_is_a_value_error():
    from cubicbrdf.lobes.power_k import MAX_K

    for bad in (MAX_K * 10, 1e300):
        with pytest.raises(ValueError, match=r"k must be .*<= 1e\+12, got (1e\+300|1e\+13|10000000000000\.0)"):
            lobe(0.5, 25, "power_k", k=bad)


@pytest.mark.parametrize("method", ALL)
def test_derivative_is_zero_outside_0_1_and_one_sided_at_the_ends(method):
    # lobe_derivative(1.5, 25, "exact") returned 25 though the clamped lobe is flat there.
    n = 25.0
    x = np.array([-np.inf, -2.0, -1e-300, -0.0, 0.0, 0.5, 1.0, 1.0 + 1e-15, 1.5, np.inf, np.nan])
    d = lobe_derivative(x, n, method)
    inside = lobe_derivative(np.array([0.0, 0.5, 1.0]), n, method)
    assert np.all(d[[0, 1, 2, 7, 8, 9]] == 0) and not np.any(np.signbit(d[[0, 1, 2, 7, 8, 9]])), d
    assert d[3] == d[4] == inside[0]  # x = 0: the one-sided derivative from inside [0, 1]
    assert d[5] == inside[1] and d[6] == inside[2]  # x = 1 likewise
    assert np.isnan(d[10])
    assert lobe_derivative(1.5, n, method) == 0 and lobe_derivative(-0.5, n, method) == 0
    fn = getattr(cubicbrdf.lobes, f"{method}_lobe_derivative", None)
    if fn is not None:
        assert fn(1.5, n) == 0 and fn(-0.5, n) == 0


@pytest.mark.parametrize("method, options", VARIANTS)
@pytest.mark.parametrize("func", [lobe, lobe_derivative])
def test_masked_arrays_keep_their_mask(method, options, func):
    x = np.ma.masked_array([0.5, 0.9, np.nan, 1.0], mask=[True, False, True, False])
    out = func(x, 25, method, **options)
    assert isinstance(out, np.ma.MaskedArray)
    assert out.mask.tolist() == [True, False, True, False]
    assert np.array_equal(out.compressed(), func(np.array([0.9, 1.0]), 25, method, **options))
    # a masked n (its masked entries may hold anything, even invalid exponents)
    n = np.ma.masked_array([25.0, -1.0, np.nan], mask=[False, True, True])
    out = func(np.float32(0.9), n, method, **options)
    assert isinstance(out, np.ma.MaskedArray) and out.dtype == np.float32
    assert out.mask.tolist() == [False, True, True]
    assert out[0] == func(np.float32(0.9), 25.0, method, **options)
    large = np.ma.masked_array(np.linspace(0, 1, 1 << 17), mask=np.arange(1 << 17) % 3 == 0)
    backend = {} if func is lobe_derivative else {"backend": "numba"}  # derivatives have no kernels
    got = func(large, 25, method, **backend, **options)
    assert np.array_equal(got.mask, large.mask)


@pytest.mark.parametrize("method", MODEL_FUNCTIONS)
@pytest.mark.parametrize("suffix", ["_lobe", "_lobe_derivative"])
def test_masked_arrays_of_the_model_functions_keep_their_mask(method, suffix):
    x = np.ma.masked_array([0.5, 0.9], mask=[True, False])
    fn = getattr(cubicbrdf.lobes, method + suffix)
    out = fn(x, 25)
    assert isinstance(out, np.ma.MaskedArray) and out.mask.tolist() == [True, False], fn
