"""cubicbrdf.sample_half_vector / half_vector_pdf: the pdf is the sampling's, and it follows D(h)(N.H)."""

from __future__ import annotations

import numpy as np
import pytest

import cubicbrdf
from _support import variant_params
from cubicbrdf.physical import distribution, half_vector_pdf, sampling_kind

N_SAMPLES = 200_000
EXPONENTS = (1.0, 3.7, 25.0, 1000.0, 1e4)


@pytest.mark.slow
@pytest.mark.parametrize("method,options", variant_params())
def test_samples_follow_the_pdf_and_the_pdf_follows_d_cos(method, options, rng):
    for n in EXPONENTS:
        h, pdf = cubicbrdf.sample_half_vector(rng.random(N_SAMPLES), rng.random(N_SAMPLES), n, method, **options)
        mu = h[:, 2].astype(np.float64)
        assert np.allclose(np.linalg.norm(h, axis=1), 1) and np.all(mu >= 0)
        np.testing.assert_array_equal(pdf, half_vector_pdf(mu, n, method, **options))
        # the histogram of u = 1 - N.H against the pdf integrated over each bin (fine trapezoid; independent
        # of how the tables are laid out): every bin within 5 binomial sigma
        s = float(cubicbrdf.split_gap(n))
        bins = np.unique(np.concatenate([[0.0], np.geomspace(s / 64, 1, 48)]))
        counts, _ = np.histogram(1 - mu, bins)
        fine = np.unique(np.concatenate([np.linspace(0, 1, 20001), np.geomspace(s / 1e4, 1, 20001), bins]))
        density = 2 * np.pi * half_vector_pdf(1 - fine, n, method, **options)
        cdf = np.concatenate([[0], np.cumsum(np.diff(fine) * (density[1:] + density[:-1]) / 2)])
        assert cdf[-1] == pytest.approx(1, abs=2e-3)
        expected = np.diff(np.interp(bins, fine, cdf)) * N_SAMPLES
        sigma = np.sqrt(np.maximum(expected * (1 - expected / N_SAMPLES), 1))
        assert np.all(np.abs(counts - expected) <= 5 * sigma + 2), (method, n)
        # importance: w = D cos / pdf has mean 1 (unbiased) and almost no variance (the pdf follows D cos)
        w = distribution(mu, n, method, **options) * mu / pdf
        assert np.mean(w) == pytest.approx(1, abs=5 * np.std(w) / np.sqrt(N_SAMPLES) + 1e-12)
        assert np.mean(w * w) < 1.01, (method, n, np.mean(w * w))


def test_exact_is_sampled_in_closed_form(rng):
    assert sampling_kind("exact") == "closed form" and sampling_kind("combined:monomial") == "table"
    u1 = rng.random(1000)
    for n in (1.0, 25.0, 1e6, 1e300):
        h, pdf = cubicbrdf.sample_half_vector(u1, 0.3, n)
        np.testing.assert_allclose(h[:, 2], (1 - u1) ** (1 / (n + 2)), rtol=1e-12)
        with np.errstate(under="ignore"):
            np.testing.assert_allclose(pdf, (n + 2) / (2 * np.pi) * h[:, 2] ** (n + 1), rtol=1e-9)


def test_a_pdf_is_a_function_of_n_and_the_cosine_only(rng):
    # the same (n, N.H) gives the same density whatever else is in the array (mixture of grid tables)
    mu = 1 - rng.exponential(0.01, 50)
    alone = np.array([half_vector_pdf(m, 37.3, "rational4") for m in mu])
    together = half_vector_pdf(mu, np.full(50, 37.3), "rational4")
    mixed = half_vector_pdf(mu, np.where(np.arange(50) % 2, 37.3, 5000.0), "rational4")
    np.testing.assert_array_equal(alone, together)
    np.testing.assert_array_equal(together[1::2], mixed[1::2])


def test_exponent_arrays_and_dtypes(rng):
    n = np.array([[1.0, 10.0], [100.0, 1000.0]])
    h, pdf = cubicbrdf.sample_half_vector(rng.random((2, 2)).astype(np.float32), np.float32(0.5), n, "poly8")
    assert h.shape == (2, 2, 3) and pdf.shape == (2, 2) and h.dtype == pdf.dtype == np.float32
    assert float(half_vector_pdf(-0.5, 25.0, "poly8")) == 0.0


def test_bad_arguments():
    with pytest.raises(ValueError, match=r"u1 must lie in \[0, 1\), got 1.0"):
        cubicbrdf.sample_half_vector(1.0, 0.5, 25.0)
    with pytest.raises(ValueError, match=r"u2 must lie in \[0, 1\), got -0.1"):
        cubicbrdf.sample_half_vector(0.5, -0.1, 25.0)
    with pytest.raises(TypeError, match="u1 must be a real"):
        cubicbrdf.sample_half_vector("a", 0.5, 25.0)
    with pytest.raises(ValueError, match="n must be <= 1e\\+08 for method 'combined'"):
        cubicbrdf.sample_half_vector(0.5, 0.5, 1e9, "combined")
    with pytest.raises(ValueError, match="n must be a finite real number >= 1"):
        cubicbrdf.sample_half_vector(0.5, 0.5, 0.5, "exact")


NEXT_TO_ONE = np.array([np.nextafter(1.0, 0), 1 - 2e-16, 1 - 5e-16, 1 - 1e-15, 0.0, 0.5])


@pytest.mark.parametrize("method,options", variant_params())
def test_u1_next_to_1_gives_a_half_vector_with_its_positive_pdf(method, options):
    """u1 within 1e-15 of 1 once fell into the empty cells past a lobe's support: pdf 0 and a divide warning."""
    import warnings

    for n in (1.0, 25.0, 1000.0, 1e6):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            h, pdf = cubicbrdf.sample_half_vector(NEXT_TO_ONE, 0.3, n, method, **options)
            again = half_vector_pdf(h[..., 2], n, method, **options)
        assert np.all(h[..., 2] > 0) and np.all(np.isfinite(pdf) & (pdf > 0)), (n, h, pdf)
        np.testing.assert_array_equal(pdf, again)


@pytest.mark.parametrize("method,options", variant_params())
def test_a_nan_cosine_has_density_0_for_every_model(method, options):
    """NaN N.H once raised IndexError for every tabulated model; 0 now, as exact gave (documented)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert float(half_vector_pdf(np.nan, 25.0, method, **options)) == 0.0
        got = half_vector_pdf(np.array([np.nan, -np.inf, 0.0, 0.9]), np.array([25.0, 25.0, 25.0, 3.0]), method,
                              **options)
    assert got[:3].tolist() == [0.0, 0.0, 0.0] and got[3] > 0


def test_float16_random_numbers_give_float32_densities_without_warning():
    """float16 u with n = 1e6 once overflowed float16 on the cast: the peak density is 1.6e5 > 65504."""
    import warnings

    u = np.array([0.0, 0.25, 0.5, 0.9995], dtype=np.float16)
    for method in ("exact", "poly8", "combined"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            h, pdf = cubicbrdf.sample_half_vector(u, u, 1e6, method)
            single = half_vector_pdf(np.float16(1.0), 1e6, method)
        assert h.dtype == np.float16 and pdf.dtype == single.dtype == np.float32
        assert np.all(np.isfinite(pdf) & (pdf > 0))
        _, pdf64 = cubicbrdf.sample_half_vector(u.astype(np.float64), u.astype(np.float64), 1e6, method)
        np.testing.assert_array_equal(pdf, pdf64.astype(np.float32))


def test_shapes_that_do_not_broadcast_name_the_arguments():
    with pytest.raises(ValueError) as info:
        cubicbrdf.sample_half_vector(np.full(2, 0.5), np.full(3, 0.5), 25.0)
    assert str(info.value) == "u1, u2 and n must broadcast together, got shapes (2,), (3,) and ()"
    with pytest.raises(ValueError) as info:
        cubicbrdf.sample_half_vector(np.full(2, 0.5), 0.5, np.full(3, 25.0), "combined")
    assert str(info.value) == "u1, u2 and n must broadcast together, got shapes (2,), () and (3,)"
    with pytest.raises(ValueError) as info:
        half_vector_pdf(np.full(2, 0.5), np.full(3, 25.0), "poly8")
    assert str(info.value) == "n_dot_h and n must broadcast together, got shapes (2,) and (3,)"
