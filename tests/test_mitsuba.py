"""The Mitsuba 3 plugin (cubicbrdf.integrations.mitsuba): chi-square of its sampling for every model, eval against
the numpy BRDF, white furnace by Monte Carlo. Needs the extra cubicbrdf[mitsuba] and, for llvm_ad_rgb, Debian's
libllvm19 (tests/conftest.py points Dr.Jit at it); missing parts skip locally and fail in CI."""

from __future__ import annotations

import numpy as np
import pytest

import cubicbrdf
from _support import model_variants, require, variant_id
from cubicbrdf.physical import brdf_from_cosines, directional_albedo

ANGLES = (0.0, 45.0, 70.0)
EXPONENTS = (5.0, 100.0, 1000.0)
VARIANTS = model_variants()
# every model once: the exponent alternates and the incident angle rotates with the model, so every
# (exponent, angle) pair is met by several models (the sampler is one tabulated inverse CDF for all but
# exact's closed form; tests/test_physical_sampling.py checks each model's samples at more n)
CHI2_CASES = [(method, options, EXPONENTS[i % 3], ANGLES[(i + i // 3) % 3])
              for i, (method, options) in enumerate(VARIANTS)]


def _variant(name):
    try:
        import drjit as dr
        import mitsuba
    except ImportError as exc:
        require("mitsuba", f"cannot import mitsuba ({exc}); pip install 'cubicbrdf[mitsuba]'")
    try:
        mitsuba.set_variant(name)
        if name.startswith("llvm"):
            dr.llvm.Float([1.0]).numpy()  # starts the LLVM backend: fails here if libLLVM is unusable
    except Exception as exc:  # noqa: BLE001 - any failure to start the variant
        require(f"Mitsuba variant {name}", str(exc))
    mitsuba.set_log_level(mitsuba.LogLevel.Warn)
    from cubicbrdf.integrations.mitsuba import register

    register()
    return mitsuba


@pytest.fixture
def llvm():
    return _variant("llvm_ad_rgb")


@pytest.fixture
def scalar():
    return _variant("scalar_rgb")


def _wi(mi, degrees):
    t = np.radians(degrees)
    return mi.Vector3f(float(np.sin(t)), 0.0, float(np.cos(t)))


def _bsdf_dict(method, options, n, **extra):
    return {"type": "cubicbrdf", "method": method if not options.get("form") or options["form"] == "stable"
            else f"{method}:{options['form']}", "n": float(n), **extra}


def _chi2(mi, plugin, spec, degrees, n, sample_count=None):
    import mitsuba.python.chi2 as chi2

    sample_func, pdf_func = chi2.BSDFAdapter(plugin, spec, wi=_wi(mi, degrees))
    # the histogram and the harness's trapezoid integration of the pdf must resolve the lobe (~2/sqrt(n) rad):
    # at n = 100 and 70 deg res = 101, ires = 4 rejected even exact's closed-form pdf (p = 0.005), at 201 / 8 not
    fine = n >= 50
    test = chi2.ChiSquareTest(domain=chi2.SphericalDomain(), sample_func=sample_func, pdf_func=pdf_func,
                              sample_dim=3, sample_count=sample_count or (400_000 if fine else 200_000),
                              res=201 if fine else 101, ires=8 if fine else 4)
    return test


@pytest.mark.slow
@pytest.mark.parametrize("method,options,n,degrees", [
    pytest.param(m, o, n, a, id=f"{variant_id(m, o)}-n{n:g}-{a:g}deg") for m, o, n, a in CHI2_CASES])
def test_chi_square_of_the_sampling_passes(llvm, method, options, n, degrees):
    spec = _bsdf_dict(method, options, n, specular_reflectance=0.5, diffuse_reflectance=0.2)
    test = _chi2(llvm, "cubicbrdf", spec, degrees, n)
    # Sidak over every case of this test, so that the suite as a whole keeps a 1 % false-rejection rate
    assert test.run(significance_level=0.01, test_count=len(CHI2_CASES), quiet=True), test.messages
    print(f"chi2 {variant_id(method, options)} n={n:g} {degrees:g} deg: p = {test.p_value:.4f}")


@pytest.mark.parametrize("n", [100.0])
def test_chi_square_rejects_a_wrong_pdf(llvm, n, tmp_path, monkeypatch):
    """Samples of the paper's combined lobe declared with the density of exact pow's: must be rejected."""
    monkeypatch.chdir(tmp_path)  # a rejecting ChiSquareTest may write chi2_data.py into the working directory
    from cubicbrdf.integrations.mitsuba import register
    from cubicbrdf.physical import LocalBSDF

    cls = register()
    wrong = LocalBSDF("exact")

    class WrongPdf(cls):
        def pdf(self, ctx, si, wo, active=True):
            from cubicbrdf.integrations import mitsuba as plugin

            width = plugin._width(si.wi, wo)
            n_, f0, rho, parts = self._inputs(ctx, si, width, active)
            return plugin._float(wrong.pdf(plugin._vector(si.wi, width), plugin._vector(wo, width), n_, f0, rho, parts))

    llvm.register_bsdf("cubicbrdf_wrong_pdf", lambda props: WrongPdf(props))
    spec = {"type": "cubicbrdf_wrong_pdf", "method": "combined", "n": n, "specular_reflectance": 1.0}
    test = _chi2(llvm, "cubicbrdf_wrong_pdf", spec, 30.0, n)
    assert not test.run(significance_level=0.01, quiet=True)
    # and the right pdf passes on the same samples' settings
    right = _chi2(llvm, "cubicbrdf", {**spec, "type": "cubicbrdf"}, 30.0, n)
    assert right.run(significance_level=0.01, quiet=True), right.messages


def _random_directions(rng, size):
    v = rng.normal(size=(size, 3))
    v[:, 2] = np.abs(v[:, 2]) + 0.05
    return (v / np.linalg.norm(v, axis=1, keepdims=True)).astype(np.float32)


def _numpy_eval(wi, wo, n, method, options, f0, rho):
    """cubicbrdf.brdf_from_cosines at the cosines of the same float32 directions, times N.L."""
    wi64, wo64 = wi.astype(np.float64), wo.astype(np.float64)
    h = wi64 + wo64
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    nl, nv, nh, vh = wo64[:, 2], wi64[:, 2], h[:, 2], np.sum(wi64 * h, axis=1)
    f = brdf_from_cosines(nl, nv, nh, vh, n, method, specular=f0, diffuse=rho, **options)
    return f * nl[:, None]


@pytest.mark.parametrize("method,options", [pytest.param(m, o, id=variant_id(m, o)) for m, o in VARIANTS])
def test_eval_equals_the_numpy_brdf_llvm(llvm, method, options, rng):
    mi = llvm
    wi, wo = _random_directions(rng, 4000), _random_directions(rng, 4000)
    f0, rho = [0.9, 0.5, 0.04], [0.1, 0.3, 0.0]
    for n in (5.0, 100.0, 1000.0):
        bsdf = mi.load_dict(_bsdf_dict(method, options, n, specular_reflectance={"type": "rgb", "value": f0},
                                       diffuse_reflectance={"type": "rgb", "value": rho}))
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*(mi.Float(wi[:, k]) for k in range(3)))
        value, pdf = bsdf.eval_pdf(mi.BSDFContext(), si, mi.Vector3f(*(mi.Float(wo[:, k]) for k in range(3))))
        got = np.stack([np.asarray(value[k].numpy()) for k in range(3)], axis=1)
        want = _numpy_eval(wi, wo, n, method, options, f0, rho)
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-30)
        assert np.all(np.asarray(pdf.numpy()) > 0)


@pytest.mark.parametrize("method", ["exact", "combined", "poly8"])
def test_eval_equals_the_numpy_brdf_scalar(scalar, method, rng):
    mi = scalar
    wi, wo = _random_directions(rng, 20), _random_directions(rng, 20)
    bsdf = mi.load_dict({"type": "cubicbrdf", "method": method, "n": 50.0, "specular_reflectance": 0.7,
                         "diffuse_reflectance": 0.25})
    want = _numpy_eval(wi, wo, 50.0, method, {}, 0.7, 0.25)
    for k in range(20):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*map(float, wi[k]))
        value = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*map(float, wo[k])))
        np.testing.assert_allclose([value[0], value[1], value[2]], want[k], rtol=1e-5)
    # below the surface: nothing
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(0.0, 0.6, 0.8)
    assert bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(0.0, 0.6, -0.8))[0] == 0.0


FURNACE_SAMPLES = 200_000


@pytest.mark.slow
@pytest.mark.parametrize("method,options", [pytest.param(m, o, id=variant_id(m, o)) for m, o in VARIANTS])
def test_white_furnace_by_monte_carlo(llvm, method, options, rng):
    """Mean sample weight with F0 = 1 and no diffuse = the specular albedo: <= 1 within the MC error, and equal
    (within it) to the quadrature of cubicbrdf.physical.directional_albedo."""
    mi = llvm
    for i, n in enumerate((5.0, 100.0, 1000.0)):
        degrees = ANGLES[(i + len(method)) % 3]
        bsdf = mi.load_dict(_bsdf_dict(method, options, n, specular_reflectance=1.0))
        si = mi.SurfaceInteraction3f()
        si.wi = _wi(mi, degrees)
        u = rng.random((3, FURNACE_SAMPLES)).astype(np.float32)
        _, weight = bsdf.sample(mi.BSDFContext(), si, mi.Float(u[0]), mi.Point2f(mi.Float(u[1]), mi.Float(u[2])))
        w = np.asarray(weight[0].numpy(), dtype=np.float64)
        mean, error = w.mean(), w.std() / np.sqrt(w.size)
        quadrature = float(directional_albedo(n, method, np.cos(np.radians(degrees)), **options))
        assert mean <= 1 + 4 * error, (method, n, degrees, mean, error)
        assert abs(mean - quadrature) <= 4 * error + 2e-4, (method, n, degrees, mean, error, quadrature)


def test_a_texture_of_n_gives_what_a_constant_n_does(llvm, rng):
    mi = llvm
    wi, wo = _random_directions(rng, 2000), _random_directions(rng, 2000)
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(*(mi.Float(wi[:, k]) for k in range(3)))
    si.uv = mi.Point2f(mi.Float(rng.random(2000).astype(np.float32)), mi.Float(rng.random(2000).astype(np.float32)))
    wo_mi = mi.Vector3f(*(mi.Float(wo[:, k]) for k in range(3)))
    texture = {"type": "bitmap", "bitmap": mi.Bitmap(np.full((4, 4, 1), 37.0, dtype=np.float32)), "raw": True}
    values = []
    for n in (37.0, texture):
        bsdf = mi.load_dict({"type": "cubicbrdf", "method": "rational4", "n": n, "specular_reflectance": 0.8})
        value, pdf = bsdf.eval_pdf(mi.BSDFContext(), si, wo_mi)
        values.append((np.asarray(value[0].numpy()), np.asarray(pdf.numpy())))
    # c_n per texel is interpolated on the sampling grid (within 3e-8) and the pdf is the same function of (n, N.H);
    # the texture's float32 bilinear filter returns 37 within an ulp, which moves a far-tail value f by up to
    # |ln f| x 1e-7 (2.8e-6 at f = 3.5e-9)
    np.testing.assert_allclose(values[1][0], values[0][0], rtol=1e-5)
    np.testing.assert_allclose(values[1][1], values[0][1], rtol=1e-5)


def test_bad_plugin_parameters_are_errors(llvm):
    mi = llvm
    with pytest.raises(Exception, match="unknown method 'nope'"):
        mi.load_dict({"type": "cubicbrdf", "method": "nope"})
    with pytest.raises(Exception, match="n must be a finite real number >= 1, got 0.5"):
        mi.load_dict({"type": "cubicbrdf", "n": 0.5})
    # a string drop_in is refused (bool("no") is True), and so is a constant reflectance outside [0, 1]
    # (both were once taken: the string as True, 2.0 clipped to 1 without a word)
    with pytest.raises(Exception, match="drop_in must be a boolean, got 'no'"):
        mi.load_dict({"type": "cubicbrdf", "drop_in": "no"})
    with pytest.raises(Exception, match=r"specular_reflectance must lie in \[0, 1\], got 2.0"):
        mi.load_dict({"type": "cubicbrdf", "specular_reflectance": 2.0})
    with pytest.raises(Exception, match=r"diffuse_reflectance must lie in \[0, 1\], got -1.0"):
        mi.load_dict({"type": "cubicbrdf", "diffuse_reflectance": -1.0})
    with pytest.raises(Exception, match=r"specular_reflectance must lie in \[0, 1\], got nan"):
        mi.load_dict({"type": "cubicbrdf", "specular_reflectance": float("nan")})
    assert mi.load_dict({"type": "cubicbrdf", "drop_in": True, "specular_reflectance": 1.0}) is not None


def test_a_texture_of_n_below_one_is_an_error_not_clamped(llvm, rng):
    """A roughness image given as n by mistake (values in [0, 1]) was clamped to n = 1 without a word."""
    mi = llvm
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(mi.Float([0.0, 0.0]), mi.Float([0.0, 0.0]), mi.Float([1.0, 1.0]))
    si.uv = mi.Point2f(mi.Float([0.3, 0.7]), mi.Float([0.5, 0.5]))
    wo = mi.Vector3f(mi.Float([0.0, 0.0]), mi.Float([0.0, 0.0]), mi.Float([1.0, 1.0]))
    for value, ok in ((0.5, False), (1.0, True)):
        texture = {"type": "bitmap", "bitmap": mi.Bitmap(np.full((2, 2, 1), value, dtype=np.float32)), "raw": True}
        bsdf = mi.load_dict({"type": "cubicbrdf", "n": texture})
        if ok:
            expected = cubicbrdf_brdf_at_normal(1.0)
            np.testing.assert_allclose(np.asarray(bsdf.eval(mi.BSDFContext(), si, wo)[0].numpy()), expected, rtol=1e-5)
        else:
            with pytest.raises(Exception, match=r"the n texture gives n = 0.5 at a shading point; n must be >= 1"):
                bsdf.eval(mi.BSDFContext(), si, wo)


def cubicbrdf_brdf_at_normal(n):
    return cubicbrdf.brdf([0, 0, 1], [0, 0, 1], [0, 0, 1], n)[0]  # eval's cosine is 1 here


def test_non_numeric_n_and_k_name_the_parameter(llvm):
    mi = llvm
    with pytest.raises(Exception, match="cubicbrdf BSDF: n must be a number, got 'abc'"):
        mi.load_dict({"type": "cubicbrdf", "n": "abc"})
    with pytest.raises(Exception, match="cubicbrdf BSDF: k must be a number, got 'two'"):
        mi.load_dict({"type": "cubicbrdf", "method": "power_k", "k": "two"})
    assert mi.load_dict({"type": "cubicbrdf", "method": "power_k", "k": 2, "n": 50}) is not None


# -- Phong materials (cosine = "phong"): the lobe of R.V, physical.phong_brdf ----------------------------------
@pytest.mark.parametrize("method", ["exact", "combined", "rational4"])
def test_phong_eval_equals_phong_brdf(llvm, method, rng):
    from cubicbrdf.physical import phong_brdf

    mi = llvm
    wi, wo = _random_directions(rng, 3000), _random_directions(rng, 3000)
    f0, rho = [0.9, 0.5, 0.04], [0.1, 0.3, 0.0]
    for n in (5.0, 100.0):
        bsdf = mi.load_dict({"type": "cubicbrdf", "method": method, "n": n, "cosine": "phong",
                             "specular_reflectance": {"type": "rgb", "value": f0},
                             "diffuse_reflectance": {"type": "rgb", "value": rho}})
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*(mi.Float(wi[:, k]) for k in range(3)))
        value, pdf = bsdf.eval_pdf(mi.BSDFContext(), si, mi.Vector3f(*(mi.Float(wo[:, k]) for k in range(3))))
        got = np.stack([np.asarray(value[k].numpy()) for k in range(3)], axis=1)
        want = phong_brdf([0, 0, 1], wo.astype(np.float64), wi.astype(np.float64), n, method, specular=f0,
                          diffuse=rho) * wo[:, 2:3]  # float64, as the plugin computes
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-30)
        assert np.all(np.asarray(pdf.numpy()) > 0)
    with pytest.raises(Exception, match="cosine must be 'blinn' or 'phong', got 'lambert'"):
        mi.load_dict({"type": "cubicbrdf", "cosine": "lambert"})


@pytest.mark.slow
@pytest.mark.parametrize("method,n,degrees", [("exact", 100.0, 30.0), ("combined", 20.0, 60.0)])
def test_chi_square_of_the_phong_sampling_passes(llvm, method, n, degrees):
    spec = {"type": "cubicbrdf", "method": method, "n": n, "cosine": "phong", "specular_reflectance": 0.5,
            "diffuse_reflectance": 0.2}
    test = _chi2(llvm, "cubicbrdf", spec, degrees, n)
    assert test.run(significance_level=0.01, test_count=2, quiet=True), test.messages
