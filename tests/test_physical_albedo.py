"""Directional albedo (white furnace) of cubicbrdf.brdf's specular part: <= 1 normalised; exact against brute force."""

from __future__ import annotations

import numpy as np
import pytest

import cubicbrdf
from _support import variant_params
from cubicbrdf.physical import directional_albedo, furnace, normalization


def _brute_force_albedo(n, cos_v, method="exact", size=900):
    """int f_s(L, V) N.L dw_L by the midpoint rule over L in (N.L, phi), with cubicbrdf.brdf (F0 = 1)."""
    mu = (np.arange(size) + 0.5) / size
    phi = (np.arange(2 * size) + 0.5) / (2 * size) * np.pi  # [0, pi]: the integrand is even in phi
    m, p = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1 - m * m)
    light = np.stack([s * np.cos(p), s * np.sin(p), m], axis=-1)
    view = np.array([np.sqrt(1 - cos_v**2), 0.0, cos_v])
    f = cubicbrdf.brdf([0.0, 0.0, 1.0], light, view, n, method, specular=1.0)[..., 0]
    return 2 * np.sum(f * m) * (1 / size) * (np.pi / (2 * size))


@pytest.mark.slow
@pytest.mark.parametrize("method,n,cos_v", [("exact", 5.0, 1.0), ("exact", 25.0, 0.5), ("exact", 100.0, 0.2),
                                            ("combined", 25.0, 0.5)])
def test_albedo_matches_a_brute_force_integral_over_the_light(method, n, cos_v):
    assert directional_albedo(n, method, cos_v) == pytest.approx(_brute_force_albedo(n, cos_v, method), rel=2e-4)


@pytest.mark.parametrize("method,options", variant_params())
def test_normalised_albedo_never_exceeds_1(method, options):
    n = np.array([1.0, 2.6, 10.0, 100.0, 1000.0, 1e4])[:, None]
    cos_v = np.array([1.0, 0.7, 0.3, 0.1, 0.02])[None, :]
    a = directional_albedo(n, method, cos_v, **options)
    assert a.shape == (6, 5)
    assert np.all(a <= 1 + 1e-9) and np.all(a > 0), (method, a.max())


def test_drop_in_scales_by_the_ratio_of_normalisations():
    a = directional_albedo(100.0, "combined", 0.6)
    b = directional_albedo(100.0, "combined", 0.6, drop_in=True)
    assert b == pytest.approx(a * normalization(100.0) / normalization(100.0, "combined"), rel=1e-12)
    assert directional_albedo(30.0, "exact", 0.6, drop_in=True) == directional_albedo(30.0, "exact", 0.6)


def test_furnace_grid_and_gain():
    r = furnace([5.0, 100.0], [1.0, 0.5], ["combined", "poly8"])
    assert set(r.own) == {"exact", "combined", "poly8"} and r.own["combined"].shape == (2, 2)
    np.testing.assert_allclose(r.gain("exact"), 0)
    # the paper's combined lobe as a drop-in adds energy, more with n (its tail falls like 1/(n u), not 2^-t)
    assert np.all(r.gain("combined")[1] > r.gain("combined")[0]) and np.all(r.gain("combined") > 0)
    assert np.all(np.abs(r.gain("poly8")) < 0.01)


def test_bad_cos_theta():
    with pytest.raises(ValueError, match=r"cos_theta must lie in \(0, 1\], got 0.0"):
        directional_albedo(25.0, "exact", 0.0)
    with pytest.raises(ValueError, match="n must be"):
        directional_albedo(0.5, "exact", 1.0)


@pytest.mark.parametrize("form", ["stable", "monomial"])
def test_the_cubic_at_n_2_is_blinn_phongs_x_squared(form):
    """At n = 2 the paper's cubic is x^2 (its H2 is rounding noise, -2.8e-17): the same c_n and albedo as exact.

    A zero of the cubic found by a cancelling quadratic formula once put a spurious panel break at u = 0.879, and
    the albedo at cos 0.1 came out 9.4e-6 relative below exact's."""
    cos_v = np.array([1.0, 0.5, 0.1])
    np.testing.assert_allclose(directional_albedo(2.0, "cubic", cos_v, form=form), directional_albedo(2.0, "exact", cos_v),
                               rtol=1e-12)
    assert float(normalization(2.0, "cubic", form=form)) == pytest.approx(float(normalization(2.0)), rel=1e-14)
