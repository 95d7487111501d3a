"""cubicbrdf.physical.normalization: c_n for every registered model against independent 50-digit integrals."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

import cubicbrdf
from _reference import mp_reference, mp_split
from _support import model_variants, variant_params
from cubicbrdf.physical import MAX_QUADRATURE_N, hemisphere_moment, normalization

EXPONENTS = (1.0, 2.6, 25.0, 1000.0, 1e4)


def _mp_moment(method, options, n):
    """int_0^1 max(f(x), 0) x dx with mpmath (20 digits) from tests/_reference.py's formulas.

    Break points: the split point q, the lobe's scale 1 - s 2^j (tanh-sinh resolves the peak), power-k's
    cut-off and the zeros of the cubic; they only help the quadrature converge, the integrand is the oracle's."""
    with mpmath.workdps(20):
        k = options.get("k", cubicbrdf.LOBE_METHODS[method].fixed.get("k", 4.0))
        q, s = mp_split(n)
        pts = {mpmath.mpf(0), mpmath.mpf(1), q}
        pts |= {1 - s * 2**j for j in range(-6, 40) if s * 2**j < 1}
        if method.startswith("power_k") and n > k:
            pts.add(mpmath.cos(mpmath.pi / (2 * mpmath.sqrt(mpmath.mpf(n) / k))))
        if method == "poly8":
            pts.add(mpmath.mpf(float(cubicbrdf.poly8_support(n))))
        if method == "cubic":
            poly = _mp_cubic_poly(n)
            for root in (mpmath.polyroots(poly, maxsteps=200, extraprec=60, asc=True) if len(poly) > 1 else []):
                if abs(mpmath.im(root)) < 1e-30 and 0 < mpmath.re(root) < 1:
                    pts.add(mpmath.re(root))
        pts = sorted(pts)
        name = method if not method.startswith("power_k") else f"power_k{k:g}"
        return mpmath.quad(lambda x: max(mp_reference(name, x, n, k=k), 0) * x, pts)


def _mp_cubic_poly(n):
    from _reference import mp_paper_cubic

    a, b, c, _ = mp_paper_cubic(n)
    coefficients = [c, b, a]  # f(x)/x = c + b x + a x^2
    while coefficients and abs(coefficients[-1]) < mpmath.mpf(10) ** -30:  # n = 1: a = b = 0
        coefficients.pop()
    return coefficients


@pytest.mark.slow
@pytest.mark.parametrize("method,options", variant_params())
def test_every_model_is_normalised_to_1e_9(method, options):
    n = np.array(EXPONENTS)
    got = hemisphere_moment(n, method, **options)
    for ni, g in zip(EXPONENTS, got):
        want = float(_mp_moment(method, options, ni))
        assert g == pytest.approx(want, rel=1e-9), (method, options, ni)
    np.testing.assert_allclose(normalization(n, method, **options), 1 / (2 * np.pi * got), rtol=1e-15)


def test_exact_is_the_closed_form_for_every_n():
    n = np.array([1.0, 25.0, 1e6, 1e300, 1.7976931348623157e308])
    assert np.all(normalization(n) == (n + 2) / (2 * np.pi))


@pytest.mark.parametrize("k", [1.0, 1.5, 3.3, 16.0])
def test_power_k_option_k_is_used(k):
    n = 200.0
    assert hemisphere_moment(n, "power_k", k=k) == pytest.approx(
        float(_mp_moment("power_k", {"k": k}, n)), rel=1e-9)


def test_quadrature_agrees_with_the_closed_forms_where_both_exist():
    from cubicbrdf.lobes import resolve_model
    from cubicbrdf.physical.normalization import _quadrature_moment

    n = np.geomspace(1, 1e6, 40)
    for method in ("exact", "sg"):
        model, options = resolve_model(method)
        np.testing.assert_allclose(_quadrature_moment(model, n, options), hemisphere_moment(n, method), rtol=1e-10)


def test_vectorised_over_n_with_its_shape():
    n = np.array([[1.0, 5.0, 25.0], [100.0, 1000.0, 7.5]])
    for method, options in model_variants():
        out = normalization(n, method, **options)
        assert out.shape == n.shape and out.dtype == np.float64
        each = [float(normalization(v, method, **options)) for v in n.flat]
        np.testing.assert_allclose(out.reshape(-1), each, rtol=1e-14)
        assert np.all(out > 0)


def test_n_1_of_a_lobe_exact_at_one_is_blinn_phongs():
    for method, options in model_variants(lambda m: m.exact_at_one):
        assert float(normalization(1.0, method, **options)) == pytest.approx(3 / (2 * np.pi), rel=1e-12)


def test_bad_arguments():
    with pytest.raises(ValueError, match="n must be a finite real number >= 1, got 0.5"):
        normalization(0.5)
    with pytest.raises(ValueError, match=r"n must be <= 1e\+08 for method 'combined'.*200000000.0"):
        normalization([10.0, 2e8], "combined")
    assert math.isfinite(float(normalization(MAX_QUADRATURE_N, "combined")))
    with pytest.raises(ValueError, match="unknown method 'nope'"):
        normalization(25.0, "nope")
    with pytest.raises(TypeError, match="unexpected keyword option"):
        normalization(25.0, "exact", k=2)


@pytest.mark.parametrize("n", [1e154, 1e300, 1.7976931348623157e308])
def test_sg_normalization_is_silent_up_to_float64s_largest_n(n):
    """Its closed form once squared n: an overflow warning from n = 1.3e154."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = float(normalization(n, "sg"))
    mpmath.mp.dps = 50
    m = mpmath.mpf(n)
    moment = (1 - mpmath.exp(-m)) / m - (1 - (1 + m) * mpmath.exp(-m)) / m**2
    assert got == pytest.approx(float(1 / (2 * mpmath.pi * moment)), rel=1e-15)
