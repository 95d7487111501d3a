"""Coefficients against the paper's formulas evaluated at 50 digits."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _reference import mp_paper_cubic, mp_paper_tail, mp_split
from cubicbrdf import (
    cubic_coefficients,
    cubic_stable_coefficients,
    split_gap,
    split_point,
    tail_coefficients,
    tail_stable_coefficients,
)

N_VALUES = [1, 1.5, 2, 3, 5, 10, 25, 100, 256, 1000, 10_000, 1e6]


def _rel(value, ref):
    ref = mpmath.mpf(ref)
    if ref == 0:
        return abs(mpmath.mpf(float(value)))
    return abs((mpmath.mpf(float(value)) - ref) / ref)


@pytest.mark.parametrize("n", N_VALUES)
def test_split_point_and_gap_full_precision(n):
    q, s = mp_split(n)
    assert _rel(split_point(n), q) < 1e-15
    assert _rel(split_gap(n), s) < 1e-14  # no cancellation even at n = 1e6


@pytest.mark.parametrize("n", N_VALUES)
def test_cubic_coefficients_match_paper(n):
    ref = mp_paper_cubic(n)
    got = cubic_coefficients(n)
    scale = max(abs(r) for r in ref)
    for value, r in zip(got, ref):
        # relative to the largest coefficient: a, b are O(n^2) and c = 1 - a - b
        # carries the paper formula's own cancellation in its size.
        assert abs(mpmath.mpf(float(value)) - r) / scale < 1e-13, (n, value, r)
    assert got.d == 0


@pytest.mark.parametrize("n", [5, 25, 100, 256, 1000, 10_000])
def test_c_is_accurate_on_its_own(n):
    # c via the cancellation-free closed form is accurate relative to itself,
    # which 1 - a - b in float64 is not for large n.
    _, _, c_ref, _ = mp_paper_cubic(n)
    assert _rel(cubic_coefficients(n).c, c_ref) < 1e-13


@pytest.mark.parametrize("n", N_VALUES)
def test_tail_coefficients_match_paper(n):
    A_ref, B_ref = mp_paper_tail(n)
    A, B = tail_coefficients(n)
    assert _rel(A, A_ref) < 1e-15 and _rel(B, B_ref) < 1e-15
    alpha, beta = tail_stable_coefficients(n)
    assert abs(mpmath.mpf(float(alpha)) - (A_ref - B_ref)) < 1e-14
    assert float(beta) == float(B)
    assert alpha > 0 and beta >= 0


@pytest.mark.parametrize("n", N_VALUES)
def test_stable_cubic_is_the_same_polynomial(n):
    a, b, c, d = mp_paper_cubic(n)
    inv_s, h1, h2 = cubic_stable_coefficients(n)
    _, s = mp_split(n)
    assert _rel(inv_s, 1 / s) < 1e-14
    # H1 = -(2a + b) s, H2 = a s^2
    assert abs(mpmath.mpf(float(h1)) + (2 * a + b) * s) < 1e-13
    assert abs(mpmath.mpf(float(h2)) - a * s**2) < 1e-13


def test_n_one_is_the_identity():
    assert tuple(float(v) for v in cubic_coefficients(1)) == (0.0, 0.0, 1.0, 0.0)
    assert tuple(float(v) for v in cubic_stable_coefficients(1)) == (2.0, 0.0, 0.0)
    assert tuple(float(v) for v in tail_stable_coefficients(1)) == (1.0, 0.0)


def test_vectorised_over_n():
    n = np.array([[1.0, 2.0], [25.0, 256.0]])
    for fn in (cubic_coefficients, cubic_stable_coefficients, tail_coefficients, tail_stable_coefficients):
        for part in fn(n):
            assert np.shape(part) == (2, 2) and np.asarray(part).dtype == np.float64
    for i, row in enumerate(n):
        for j, value in enumerate(row):
            assert cubic_coefficients(n).a[i, j] == cubic_coefficients(value).a


@settings(max_examples=200, deadline=None)
@given(st.floats(min_value=1.0, max_value=1e5))
def test_conditions_hold_for_any_real_n(n):
    a, b, c, d = (float(v) for v in cubic_coefficients(n))
    assert abs(a + b + c + d - 1) <= 1e-9 * max(1.0, abs(a))
    q = float(split_point(n))
    s = float(split_gap(n))
    A = float(tail_coefficients(n).A)
    alpha, beta = (float(v) for v in tail_stable_coefficients(n))
    den = alpha + beta * s  # = A - B q, without its cancellation
    assert q / den == pytest.approx(0.5, rel=1e-12)
    assert A / den**2 == pytest.approx(n * q ** (n - 1), rel=1e-9)


@pytest.mark.parametrize("bad", [0, 0.5, -3, float("nan"), float("inf")])
def test_bad_n_raises_value_error(bad):
    for fn in (split_point, split_gap, cubic_coefficients, tail_coefficients):
        with pytest.raises(ValueError, match=r"\bn\b.*" + ("nan" if bad != bad else "")):
            fn(bad)


@pytest.mark.parametrize("bad", ["25", None, [1, "a"], 1 + 2j])
def test_non_numbers_raise_type_error(bad):
    with pytest.raises(TypeError, match=r"\bn\b"):
        cubic_coefficients(bad)


@pytest.mark.parametrize("n", [1e154, 1e155, 1e300, 1.7976931348623157e308])
def test_coefficients_of_huge_n_warn_nothing_and_are_never_nan(n):
    # numpy RuntimeWarnings (divide by zero, overflow) escaped from cubic_coefficients(1e300).
    import warnings

    from cubicbrdf import rational4_coefficients, split_gap

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = [
            *cubic_coefficients(n), *cubic_stable_coefficients(n), *tail_coefficients(n),
            *tail_stable_coefficients(n), *rational4_coefficients(n), split_gap(n), split_point(n),
        ]
    assert not any(np.isnan(v) for v in values)
    a, b, c, d = cubic_coefficients(n)
    # true values beyond float64's range overflow to inf with their sign
    assert a > 0 and b < 0 and c > 0 and d == 0
    inv_s, h1, h2 = cubic_stable_coefficients(n)
    assert np.isfinite(h1) and np.isfinite(h2) and inv_s > 0
