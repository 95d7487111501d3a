"""cubicbrdf.physical.LocalBSDF (what the Mitsuba plugin calls) and scale_interpolated."""

from __future__ import annotations

import numpy as np
import pytest

import cubicbrdf
from _support import model_variants, variant_params
from cubicbrdf.physical import LocalBSDF, normalization, scale_interpolated


@pytest.mark.parametrize("method,options", variant_params())
def test_sample_pdf_eval_agree_and_eval_is_brdf_times_cosine(method, options, rng):
    size = 3000
    bsdf = LocalBSDF(method, options)
    wi = rng.normal(size=(size, 3))
    wi[:, 2] = np.abs(wi[:, 2])
    wi /= np.linalg.norm(wi, axis=1, keepdims=True)
    f0, rho = np.array([0.9, 0.5, 0.1]), np.array([0.2, 0.0, 0.5])
    wo, pdf, weight, specular = bsdf.sample(wi, *rng.random((3, size)), 60.0, f0, rho)
    np.testing.assert_allclose(pdf, bsdf.pdf(wi, wo, 60.0, f0, rho), rtol=1e-12)
    value = bsdf.eval(wi, wo, 60.0, f0, rho)
    ok = pdf > 0
    np.testing.assert_allclose(weight[ok] * pdf[ok, None], value[ok], rtol=1e-10, atol=1e-300)
    assert np.all(weight[~ok] == 0)
    above = wo[:, 2] > 0
    want = cubicbrdf.brdf([0, 0, 1], wo[above], wi[above], 60.0, method, specular=f0, diffuse=rho, **options)
    np.testing.assert_allclose(value[above], want * wo[above, 2:3], rtol=1e-10, atol=1e-300)
    assert 0.2 < specular.mean() < 1  # both lobes are drawn


def test_components_switch_off():
    wi, wo = np.array([0.0, 0.6, 0.8]), np.array([0.0, -0.6, 0.8])
    bsdf = LocalBSDF("poly8")
    both = bsdf.eval(wi, wo, 30.0, 0.5, 0.3)
    glossy = bsdf.eval(wi, wo, 30.0, 0.5, 0.3, parts=(True, False))
    diffuse = bsdf.eval(wi, wo, 30.0, 0.5, 0.3, parts=(False, True))
    np.testing.assert_allclose(both, glossy + diffuse, rtol=1e-14)
    np.testing.assert_allclose(diffuse, 0.3 / np.pi * 0.8)
    assert bsdf.pdf(wi, wo, 30.0, 0.5, 0.3, parts=(False, True)) == pytest.approx(0.8 / np.pi)


@pytest.mark.parametrize("method,options", variant_params())
def test_scale_interpolated_is_close_to_normalization(method, options):
    n = np.geomspace(1, 1e4, 700)
    got = scale_interpolated(n, method, **options)
    want = normalization(n, method, **options)
    err = np.abs(got / want - 1)
    if method == "exp2poly":  # its two coefficient sets meet at n = 2.5: c_n is continuous there, not smooth
        kink = np.abs(np.log2(n / 2.5)) <= 3 / 32  # the 4-point stencil on the 2^(j/32) grid around it
        assert err[kink].max() < 1e-4
        err = err[~kink]
    worst = np.max(err)
    assert worst < (2e-6 if method == "cubic" else 3e-8), worst
    drop = scale_interpolated(n, method, drop_in=True, **options)
    np.testing.assert_allclose(drop, (n + 2) / (2 * np.pi), rtol=1e-12)


def test_an_exponent_per_point_uses_the_interpolated_scale(rng):
    bsdf = LocalBSDF("combined")
    wi = np.tile([0.0, 0.0, 1.0], (5, 1))
    n = np.array([3.0, 30.0, 300.0, 3000.0, 30.0])
    per_point = bsdf.eval(wi, wi, n, 1.0, 0.0)
    for k in range(5):
        np.testing.assert_allclose(per_point[k], bsdf.eval(wi[k], wi[k], n[k], 1.0, 0.0), rtol=3e-8)


def test_bad_model_fails_at_construction():
    with pytest.raises(ValueError, match="unknown method"):
        LocalBSDF("nope")
    with pytest.raises(TypeError, match="unexpected keyword option"):
        LocalBSDF("exact", {"k": 2.0})
    assert [m for m, _ in model_variants()]  # the registry is walked above
