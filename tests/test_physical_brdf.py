"""cubicbrdf.brdf: the microfacet BRDF with any lobe as D (Schlick Fresnel, V-cavity G, Lambertian)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cubicbrdf
from _reference import np_reference
from _support import model_variants, variant_params
from cubicbrdf.physical import brdf_from_cosines, distribution, normalization


def _directions(rng, size, dtype=np.float64):
    v = rng.normal(size=(size, 3))
    v[:, 2] = np.abs(v[:, 2])
    return (v / np.linalg.norm(v, axis=1, keepdims=True)).astype(dtype)


def _reference_brdf(nrm, light, view, n, method, f0, rho, c):
    """Cook-Torrance as printed (Cook & Torrance 1982; Schlick 1994), G as the min of three, in float64."""
    h = light + view
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    nl, nv, nh, vh = (np.sum(a * b, -1) for a, b in ((nrm, light), (nrm, view), (nrm, h), (view, h)))
    name = method if method != "power_k" else "power_k4"
    d = c * np.maximum(np_reference(name, np.clip(nh, 0, 1), n), 0)
    g = np.minimum(1, np.minimum(2 * nh * nv / vh, 2 * nh * nl / vh))
    f = f0 + (1 - f0) * (1 - vh[:, None]) ** 5
    spec = d * g / (4 * nl * nv)
    out = spec[:, None] * f + rho / np.pi
    return np.where(((nl > 0) & (nv > 0))[:, None], out, 0)


@pytest.mark.parametrize("method,options", variant_params(lambda m: not m.forms or True))
def test_matches_cook_torrance_as_printed(method, options, rng):
    nrm = np.broadcast_to([0.0, 0.0, 1.0], (400, 3))
    light, view = _directions(rng, 400), _directions(rng, 400)
    f0, rho = np.array([0.04, 0.5, 1.0]), np.array([0.2, 0.0, 0.7])
    for n in (1.0, 25.0, 300.0):
        got = cubicbrdf.brdf(nrm, light, view, n, method, specular=f0, diffuse=rho, **options)
        want = _reference_brdf(nrm, light, view, n, method, f0, rho, float(normalization(n, method, **options)))
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("method,options", variant_params())
def test_reciprocal_and_zero_below_the_surface(method, options, rng):
    nrm = np.array([0.0, 0.0, 1.0])
    a, b = _directions(rng, 200), _directions(rng, 200)
    ab = cubicbrdf.brdf(nrm, a, b, 40.0, method, specular=0.3, diffuse=0.1, **options)
    ba = cubicbrdf.brdf(nrm, b, a, 40.0, method, specular=0.3, diffuse=0.1, **options)
    np.testing.assert_allclose(ab, ba, rtol=1e-12)
    below = a * [1, 1, -1]
    assert np.all(cubicbrdf.brdf(nrm, below, b, 40.0, method, diffuse=0.5, **options) == 0)
    assert np.all(cubicbrdf.brdf(nrm, b, below, 40.0, method, diffuse=0.5, **options) == 0)


def test_drop_in_uses_blinn_phongs_factor():
    args = ([0, 0, 1], [0.3, 0, 1], [-0.3, 0, 1], 100.0)
    own = cubicbrdf.brdf(*args, "combined")
    drop = cubicbrdf.brdf(*args, "combined", drop_in=True)
    ratio = normalization(100.0) / normalization(100.0, "combined")
    np.testing.assert_allclose(drop, own * ratio, rtol=1e-12)
    np.testing.assert_array_equal(cubicbrdf.brdf(*args, "exact", drop_in=True), cubicbrdf.brdf(*args, "exact"))


@pytest.mark.parametrize("method,options", variant_params())
def test_float32_stays_float32_finite_and_close_at_the_same_cosines(method, options, rng):
    size = 2000
    nl = np.concatenate([rng.uniform(0, 1, size - 4), [1e-30, 1e-7, 1.0, 0.5]]).astype(np.float32)
    nv = np.concatenate([rng.uniform(0, 1, size - 4), [1e-7, 1e-30, 1.0, 1e-38]]).astype(np.float32)
    nh = np.float32(1) - rng.exponential(0.003, size).astype(np.float32)
    vh = rng.uniform(1e-6, 1, size).astype(np.float32)
    for n in (1.0, 100.0, 1e4):
        f32 = brdf_from_cosines(nl, nv, nh, vh, n, method, specular=0.5, diffuse=0.2, **options)
        f64 = brdf_from_cosines(*(c.astype(np.float64) for c in (nl, nv, nh, vh)), n, method,
                                specular=0.5, diffuse=0.2, **options)
        assert f32.dtype == np.float32 and np.all(np.isfinite(f32)) and np.all(f32 >= 0)
        # the lobe in float32 is the package's own float32 evaluation: within ~1e-6 of float64 for the stable
        # forms at n <= 1e4; the paper's monomial forms cancel catastrophically there (docs/accuracy.md)
        if options.get("form") != "monomial":
            np.testing.assert_allclose(f32, f64, rtol=2e-5, atol=1e-30)


@pytest.mark.parametrize("n", [1.0, 5.0, 25.0, 1000.0])
@pytest.mark.parametrize("method,options", variant_params())
def test_distribution_has_unit_projected_area(method, options, n):
    # an independent integration (trapezoid on a fine grid in u = 1 - cos, dense where the lobe lives)
    s = float(cubicbrdf.split_gap(n))
    u = np.unique(np.concatenate([np.linspace(0, 1, 200001), np.geomspace(s * 1e-6, 1, 200001)]))
    x = 1 - u
    d = distribution(x, n, method, **options)
    assert 2 * np.pi * np.trapezoid(d * x, u) == pytest.approx(1.0, rel=2e-5)


def test_bad_reflectances_and_directions_name_the_argument():
    args = ([0, 0, 1], [0, 0, 1], [0, 0, 1], 25.0)
    with pytest.raises(ValueError, match=r"specular must lie in \[0, 1\], got 1.5"):
        cubicbrdf.brdf(*args, specular=1.5)
    with pytest.raises(ValueError, match="diffuse must be a number or an RGB triple"):
        cubicbrdf.brdf(*args, diffuse=[0.1, 0.2])
    with pytest.raises(TypeError, match="diffuse must be a real number"):
        cubicbrdf.brdf(*args, diffuse="red")
    with pytest.raises(ValueError, match="to_light contains a zero-length direction"):
        cubicbrdf.brdf([0, 0, 1], [0, 0, 0], [0, 0, 1], 25.0)
    with pytest.raises(ValueError, match="n must be"):
        cubicbrdf.brdf(*args[:3], 0.5)
    with pytest.raises(ValueError, match="unknown method"):
        cubicbrdf.brdf(*args, "blinn")


@pytest.mark.parametrize("flag", ["no", 2, None, 1.0])
def test_drop_in_must_be_a_bool(flag):
    """A truthy string such as "no" once switched drop_in on."""
    args = ([0, 0, 1], [0.6, 0, 0.8], [-0.6, 0, 0.8], 25.0, "combined")
    with pytest.raises(TypeError, match=f"drop_in must be True or False, got {flag!r}"):
        cubicbrdf.brdf(*args, drop_in=flag)
    with pytest.raises(TypeError, match="drop_in must be True or False"):
        cubicbrdf.physical.phong_brdf(*args, drop_in=flag)
    assert cubicbrdf.brdf(*args, drop_in=np.bool_(True))[0] == cubicbrdf.brdf(*args, drop_in=True)[0]


@settings(max_examples=30, deadline=None)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(1, 1e4), st.sampled_from([m for m, _ in model_variants()]))
def test_nonnegative_and_finite_anywhere(a, b, n, method):
    light = np.array([a, b, 1.0])
    view = np.array([-b, a, 0.2])
    f = cubicbrdf.brdf([0, 0, 1], light, view, n, method, specular=1.0, diffuse=1.0)
    assert np.all(np.isfinite(f)) and np.all(f >= 1 / np.pi - 1e-12)


@pytest.mark.parametrize("method,options", variant_params())
def test_phong_lobe_albedo_is_the_specular_reflectance_at_normal_incidence(method, options):
    from cubicbrdf.physical import phong_brdf

    size = 1200
    mu = (np.arange(size) + 0.5) / size  # midpoint rule over L in (N.L, phi); V = N, so R.V = N.L
    light = np.stack([np.sqrt(1 - mu * mu), np.zeros(size), mu], axis=-1)
    for n in (3.0, 40.0):
        f = phong_brdf([0, 0, 1], light, [0, 0, 1], n, method, specular=0.7, **options)[:, 0]
        assert 2 * np.pi * np.sum(f * mu) / size == pytest.approx(0.7, rel=2e-3)
    # off normal incidence part of the lobe falls below the horizon: less
    view, k = np.array([0.8, 0.0, 0.6]), 300
    m, p = np.meshgrid((np.arange(k) + 0.5) / k, (np.arange(2 * k) + 0.5) / (2 * k) * np.pi, indexing="ij")
    s = np.sqrt(1 - m * m)
    lights = np.stack([s * np.cos(p), s * np.sin(p), m], axis=-1)
    f = phong_brdf([0, 0, 1], lights, view, 40.0, method, specular=0.7, **options)[..., 0]
    assert 2 * np.sum(f * m) / k * np.pi / (2 * k) < 0.7


def _mp_vcavity(nl, nv, nh, vh):
    import mpmath

    nl, nv, nh, vh = (mpmath.mpf(float(c)) for c in (nl, nv, nh, vh))
    return min(1 / (4 * nl * nv), nh / (2 * vh * nl), nh / (2 * vh * nv))


@pytest.mark.parametrize("cosines,dtype", [
    ((2e-191, 0.8, 0.9, 0.5), np.float64),
    ((2e-191, 1e-140, 1.0, 1e-140), np.float64),  # N.L N.V underflowed to 0: a divide by zero
    ((1e-300, 1e-300, 1.0, 0.7), np.float64),
    ((1e-30, 5e-16, 0.6, 0.6), np.float32),  # N.L N.V below float32's smallest: an overflow
    ((1e-38, 0.9, 0.99, 0.95), np.float32),
])
def test_the_shadowing_term_is_finite_and_right_at_grazing_cosines(cosines, dtype):
    import warnings

    from cubicbrdf.physical import vcavity_term

    c = [np.asarray(v, dtype) for v in cosines]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        term = vcavity_term(*c)
        f = brdf_from_cosines(*c, 25.0, "exact", specular=1.0)
    expected = _mp_vcavity(*c)
    assert term.dtype == dtype and np.isfinite(term)
    assert float(term) == pytest.approx(float(expected), rel=4 * float(np.finfo(dtype).eps))
    assert f.dtype == dtype and np.all(np.isfinite(f)) and np.all(f > 0)


def test_brdf_with_a_grazing_light_is_finite_without_warning():
    """N.L = 2e-191 against a grazing viewer once divided by zero inside vcavity_term."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        f = cubicbrdf.brdf([0, 0, 1], [1, 0, 2e-191], [-1, 0, 1e-140], 25.0, specular=0.5)
    # H is the normal: D = 27 / (2 pi), F = 1 at V.H = 1e-140, G / (4 N.L N.V) = 1 / (2 (N.V)^2)
    assert f.tolist() == pytest.approx([27 / (2 * np.pi) / (2 * 1e-140 ** 2)] * 3, rel=1e-12)


def test_a_shadowing_term_beyond_the_dtype_is_inf_and_zero_d_stays_zero():
    """L and V opposite at the horizon: G / (4 N.L N.V) ~ 1 / (4 (V.H)^2) exceeds float32 (documented)."""
    import warnings

    from cubicbrdf.physical import vcavity_term

    c = [np.float32(v) for v in (1e-20, 1e-20, 1.0, 1e-20)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert vcavity_term(*c) == np.inf
        lit = brdf_from_cosines(*c, 25.0, "exact")
        dark = brdf_from_cosines(*c[:2], np.float32(1e-10), c[3], 25.0, "exact")  # D underflows to 0
    assert np.all(lit == np.inf) and dark.tolist() == [0.0, 0.0, 0.0]


def test_bad_cosines_and_shapes_name_the_arguments():
    with pytest.raises(TypeError, match=r"^n_dot_l must be a real number or array of real numbers, got None"):
        brdf_from_cosines(None, 1.0, 1.0, 1.0, 25.0)
    with pytest.raises(TypeError, match=r"^v_dot_h must be a real number .* got 'a'"):
        brdf_from_cosines(1.0, 1.0, 1.0, "a", 25.0)
    with pytest.raises(ValueError) as info:
        brdf_from_cosines(np.ones(2), np.ones(3), 1.0, 1.0, 25.0)
    assert str(info.value) == ("n_dot_l, n_dot_v, n_dot_h, v_dot_h and n must broadcast together, "
                               "got shapes (2,), (3,), (), () and ()")
    with pytest.raises(ValueError) as info:
        cubicbrdf.brdf(np.ones((2, 3)), np.ones((3, 3)), [0, 0, 1], 25.0)
    assert str(info.value) == "normal, to_light and to_viewer must broadcast together, got shapes (2, 3), (3, 3) and (3,)"
    for fn in (cubicbrdf.brdf, cubicbrdf.physical.phong_brdf):
        with pytest.raises(ValueError) as info:
            fn(np.ones((2, 3)), [0, 0, 1], [0, 0, 1], np.full(3, 25.0))
        assert str(info.value) == ("n must broadcast with the directions, got n of shape (3,) and directions of "
                                   "shape (2,) (without their last axis of 3)")
