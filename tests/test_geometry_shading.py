"""Directions, cosines and the illumination model."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from cubicbrdf import blinn_cosine, half_vector, lobe, mirror_direction, phong_cosine, shade
from cubicbrdf.geometry import normalize

unit = arrays(np.float64, 3, elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 1e-3)


@settings(max_examples=100, deadline=None)
@given(unit, unit, unit)
def test_cosines_are_cosines(nrm, light, view):
    h = half_vector(light, view)
    if np.linalg.norm(h) > 0:
        assert np.linalg.norm(h) == pytest.approx(1.0)
        assert blinn_cosine(nrm, light, view) == pytest.approx(np.dot(normalize(nrm), h))
    r = mirror_direction(light, nrm)
    assert np.linalg.norm(r) == pytest.approx(1.0)
    # mirror keeps the angle to the normal
    assert np.dot(r, normalize(nrm)) == pytest.approx(np.dot(normalize(light), normalize(nrm)))
    assert -1 - 1e-12 <= phong_cosine(nrm, light, view) <= 1 + 1e-12


def test_known_geometry_and_broadcasting():
    n = np.array([0.0, 0.0, 1.0])
    theta = np.radians([0, 10, 30, 60])
    light = np.stack([np.sin(theta), 0 * theta, np.cos(theta)], axis=-1)
    view = np.array([0.0, 0.0, 2.0])  # not normalised on purpose
    assert np.allclose(blinn_cosine(n, light, view), np.cos(theta / 2))
    assert np.allclose(phong_cosine(n, light, view), np.cos(theta))
    assert blinn_cosine(n, light, view).shape == (4,)


def test_light_opposite_viewer_has_no_half_vector():
    assert np.array_equal(half_vector([1.0, 0, 0], [-1.0, 0, 0]), np.zeros(3))


@pytest.mark.parametrize("bad, exc", [([0, 0, 0], ValueError), ([1, 0], ValueError), (["a", "b", "c"], TypeError)])
def test_bad_directions(bad, exc):
    with pytest.raises(exc, match="normal"):
        blinn_cosine(bad, [0, 0, 1], [0, 0, 1])


def test_shade_is_the_paper_model():
    nrm = [0.0, 0.0, 1.0]
    light = normalize([0.3, 0.1, 1.0])
    view = normalize([-0.2, 0.0, 1.0])
    x = blinn_cosine(nrm, light, view)
    got = shade(nrm, light, view, 25, "exact", k_a=0.2, k_d=0.5, k_s=0.3, ambient=0.5, light=[1.0, 0.5, 0.25],
                diffuse_color=[1.0, 0.0, 0.5], specular_color=1.0)
    ndl = light[2]
    expected = 0.5 * 0.2 * np.array([1.0, 0.0, 0.5]) + np.array([1.0, 0.5, 0.25]) * (
        0.5 * ndl * np.array([1.0, 0.0, 0.5]) + 0.3 * x**25)
    assert np.allclose(got, expected)


def test_phong_cosine_and_lobe_options_pass_through():
    nrm, light, view = [0, 0, 1.0], normalize([0.2, 0, 1.0]), normalize([-0.1, 0, 1.0])
    spec = shade(nrm, light, view, 10, "power_k", cosine="phong", k_a=0, k_d=0, k_s=1, k=2)
    assert np.allclose(spec, lobe(phong_cosine(nrm, light, view), 10, "power_k", k=2))
    with pytest.raises(TypeError, match="unexpected keyword option"):
        shade(nrm, light, view, 10, "exact", k=2)
    with pytest.raises(ValueError, match="unknown cosine"):
        shade(nrm, light, view, 10, cosine="torrance")


@pytest.mark.parametrize("below", ["light", "viewer"])
def test_no_specular_below_the_surface(below):
    nrm = [0, 0, 1.0]
    light, view = [0.1, 0, 1.0], [-0.1, 0, 1.0]
    if below == "light":
        light = [0.1, 0, -1.0]
    else:
        view = [-0.1, 0, -1.0]
    out = shade(nrm, light, view, 5, "exact", k_a=0, k_d=0, k_s=1)
    assert np.array_equal(out, np.zeros(3))


@pytest.mark.parametrize("kw", [{"k_s": -1}, {"k_d": float("nan")}, {"light": [1, 1]}, {"ambient": -0.5}])
def test_bad_shading_parameters(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        shade([0, 0, 1], [0, 0, 1], [0, 0, 1], 5, **kw)


@pytest.mark.parametrize("kw", [{"k_a": "x"}, {"light": "red"}, {"diffuse_color": [1, "g", 0]}])
def test_non_numeric_shading_parameters_are_type_errors_naming_them(kw):
    with pytest.raises(TypeError, match=next(iter(kw))):
        shade([0, 0, 1], [0, 0, 1], [0, 0, 1], 5, **kw)


@pytest.mark.parametrize("bad", [[np.inf, 0, 1], [np.nan, 0, 1], [0, -np.inf, 1]])
@pytest.mark.parametrize("arg", ["normal", "to_light", "to_viewer"])
def test_non_finite_directions_are_value_errors_naming_the_argument(bad, arg):
    # shade([inf, 0, 1], ...) returned NaN with a RuntimeWarning
    import warnings

    dirs = {"normal": [0, 0, 1], "to_light": [0, 0, 1], "to_viewer": [0, 0, 1], arg: bad}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=rf"{arg} must be finite.*(inf|nan)"):
            shade(dirs["normal"], dirs["to_light"], dirs["to_viewer"], 25)
        with pytest.raises(ValueError, match=rf"{arg} must be finite"):
            blinn_cosine(dirs["normal"], dirs["to_light"], dirs["to_viewer"])


@pytest.mark.parametrize("scale", [1e200, 1e-200, 1e308, 5e-324])
def test_very_long_and_very_short_directions_normalise(scale):
    # shade rejected normals [1e200, 0, 1e200] and [1e-200, 0, 1e-200] as zero-length
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = normalize([scale, 0.0, scale])
        assert np.allclose(v, [2**-0.5, 0, 2**-0.5], rtol=1e-15)
        assert np.allclose(half_vector([scale, 0, scale], [0, 0, 1]), normalize([1, 0, 1 + 2**0.5]))
        want = shade([1, 0, 1], [0, 0, 1], [0, 0, 1], 25)
        assert np.allclose(shade([scale, 0, scale], [0, 0, scale], [0, 0, 1], 25), want)
    with pytest.raises(ValueError, match="zero-length"):
        normalize([0.0, 0.0, 0.0], "normal")


def test_masked_directions_are_type_errors():
    with pytest.raises(TypeError, match="normal must not be a masked array"):
        shade(np.ma.masked_array([0, 0, 1], mask=[0, 1, 0]), [0, 0, 1], [0, 0, 1], 25)
