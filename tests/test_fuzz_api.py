"""Property-based fuzzing of the public API (cubicbrdf.__all__): valid input, backends, bad input.

For every input class:

- valid input gives finite results of the documented dtype, lobes within
  [0, 1] (the pieces ``cubic`` and ``tail`` on their own zones);
- the numpy and numba backends agree (bit for bit for the rational lobes);
- no RuntimeWarning (or any other warning) escapes: warnings are errors here;
- invalid input raises ValueError or TypeError whose message names the
  argument and shows the bad value.

Kept fast (a few seconds): few examples per property, no deadline, scalar n
on the compiled backend (each kernel compiles once per dtype; numba's disk
cache makes later runs load it). In CI the examples are fixed (the ``ci``
profile of tests/conftest.py: a red run reproduces); ``HYPOTHESIS_PROFILE=long``
draws 50 times as many, at random.
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import cubicbrdf
from cubicbrdf import LOBE_METHODS, lobe, lobe_derivative
from cubicbrdf.lobes.power_k import MAX_K
from cubicbrdf.tables import load_table, save_table

# the profile (tests/conftest.py) decides how random; HYPOTHESIS_PROFILE=long also multiplies the counts by 50
SCALE = max(1, settings.default.max_examples // 100)
FUZZ = settings(max_examples=40 * SCALE, deadline=None, suppress_health_check=[HealthCheck.too_slow])
FEW = settings(max_examples=15 * SCALE, deadline=None, suppress_health_check=[HealthCheck.too_slow])

METHODS = sorted(LOBE_METHODS)
PIECES = ("cubic", "tail")
WHOLE = tuple(m for m in METHODS if m not in PIECES)
FORMS = ("stable", "monomial")
BIT_FOR_BIT = {"schlick", "cubic", "tail", "combined", "rational4"}
MODEL_FUNCTIONS = {
    "combined": cubicbrdf.combined_lobe, "cubic": cubicbrdf.cubic_lobe, "exact": cubicbrdf.exact_lobe,
    "power_k": cubicbrdf.power_k_lobe, "rational4": cubicbrdf.rational4_lobe, "poly8": cubicbrdf.poly8_lobe,
    "schlick": cubicbrdf.schlick_lobe, "sg": cubicbrdf.sg_lobe, "tail": cubicbrdf.tail_lobe,
}


class _Strict:
    """Every warning is an error inside the block."""

    def __enter__(self):
        self._ctx = warnings.catch_warnings()
        self._ctx.__enter__()
        warnings.simplefilter("error")

    def __exit__(self, *exc):
        return self._ctx.__exit__(*exc)


STRICT = _Strict()


@st.composite
def method_options(draw, stable_only=False):
    method = draw(st.sampled_from(METHODS))
    options = {}
    if method in ("cubic", "tail", "combined"):
        options["form"] = "stable" if stable_only else draw(st.sampled_from(FORMS))
    if method == "power_k" and draw(st.booleans()):
        options["k"] = draw(st.one_of(st.sampled_from([1.0, 2.0, 8.0, 9.0, MAX_K]), st.floats(1.0, MAX_K)))
    return method, options


exponents = st.one_of(
    st.floats(1.0, 1e4), st.sampled_from([1.0, 2.0, 25.0, 256.0, 1e6, 1e20, 1e154, 1e300, 1.7976931348623157e308])
)
moderate_exponents = st.floats(1.0, 1e4)
_SIZES = st.integers(0, 12)


def cosines(dtype, size=_SIZES):
    info = np.finfo(dtype)
    special = st.sampled_from([0.0, -0.0, 1.0, -1.0, 2.0, float(info.tiny), 1 - float(info.eps), np.inf, -np.inf])
    elements = st.one_of(st.floats(-2, 2, width=info.bits), special)
    return arrays(dtype, size, elements=elements)


def _zone_ok(method, x, n, out):
    """Where the lobe must lie in [0, 1]: everywhere for whole lobes, on their zones for the pieces."""
    q = float(cubicbrdf.split_point(n))
    xc = np.clip(x.astype(np.float64), 0, 1)
    if method == "cubic":
        return xc >= q
    if method == "tail":
        return xc < min(q, 0.5) if out.dtype == np.float16 else xc <= q * (1 - 1e-3)
    return np.ones(x.shape, bool)


# ---------------------------------------------------------------- valid input: lobes
@FUZZ
@given(st.sampled_from([np.float16, np.float32, np.float64]).flatmap(cosines), exponents, method_options(True))
def test_stable_lobes_are_finite_in_0_1_and_keep_the_dtype(x, n, mo):
    method, options = mo
    with STRICT:
        out = lobe(x, n, method, backend="numpy", **options)
        d = lobe_derivative(x, n, method, **options)
    assert out.dtype == x.dtype and out.shape == x.shape and d.dtype == x.dtype
    ok = _zone_ok(method, x, n, out)
    assert np.all(np.isfinite(out[ok])), (method, options, x, n, out)
    assert np.all((out[ok] >= 0) & (out[ok] <= 1)), (method, options, x, n, out)
    assert not np.any(np.signbit(out[ok] if method != "cubic" else out[ok & (out >= 0)]))
    # (the pieces' slopes far outside their zones may overflow, inf - inf = NaN: only their zones count)
    assert not np.any(np.isnan(d[ok])), (method, options, x, n, d)
    outside = (x < 0) | (x > 1)
    assert np.all(d[outside] == 0)
    if method in WHOLE and n <= 1e4:
        assert np.all(d >= 0), (method, options, x, n, d)


@FUZZ
@given(st.floats(-2, 2), exponents, method_options())
def test_python_scalars_give_numpy_float64_scalars(x, n, mo):
    method, options = mo
    with STRICT:
        out = lobe(x, n, method, **options)
    assert isinstance(out, np.float64)
    if options.get("form") != "monomial" and method in WHOLE:
        assert 0 <= out <= 1


@FEW
@given(st.sampled_from([np.float32, np.float64]).flatmap(cosines), exponents, method_options())
def test_numpy_and_numba_backends_agree(x, n, mo):
    method, options = mo
    with STRICT:
        a = lobe(x, n, method, backend="numpy", **options)
        b = lobe(x, n, method, backend="numba", **options)
    assert a.dtype == b.dtype == x.dtype and a.shape == b.shape
    if method in BIT_FOR_BIT:
        np.testing.assert_array_equal(a, b)
    else:
        tol = 2e-6 if x.dtype == np.float32 else 1e-13
        np.testing.assert_allclose(a, b, rtol=tol, atol=tol)


@FEW
@given(arrays(np.float64, st.integers(1, 6), elements=st.floats(0, 1)), st.sampled_from(METHODS))
def test_model_functions_match_the_dispatcher(x, method):
    fn = MODEL_FUNCTIONS.get(method)
    if fn is None and "k" in LOBE_METHODS[method].fixed:  # presets of power_k
        fn = lambda x, n: cubicbrdf.power_k_lobe(x, n, k=LOBE_METHODS[method].fixed["k"])  # noqa: E731
    if fn is None:  # a model without a public function of its own
        return
    with STRICT:
        np.testing.assert_array_equal(fn(x, 25.0), lobe(x, 25.0, method, backend="numpy"))


# ---------------------------------------------------------------- valid input: coefficients, tables
@FUZZ
@given(st.one_of(st.floats(1.0, 1.7976931348623157e308), arrays(np.float64, st.integers(0, 5), elements=st.floats(1.0, 1e300))))
def test_coefficients_are_float64_never_nan_and_silent(n):
    with STRICT:
        groups = [
            cubicbrdf.cubic_coefficients(n), cubicbrdf.cubic_stable_coefficients(n),
            cubicbrdf.tail_coefficients(n), cubicbrdf.tail_stable_coefficients(n),
            cubicbrdf.rational4_coefficients(n),
        ]
        q, s = cubicbrdf.split_point(n), cubicbrdf.split_gap(n)
    for group in groups:
        for value in group:
            assert np.asarray(value).dtype == np.float64 and np.shape(value) == np.shape(n)
            assert not np.any(np.isnan(value))
    assert np.all((q >= 0.5) & (q <= 1)) and np.all((s > 0) & (s <= 0.5))
    inv_s, h1, h2 = groups[1]
    assert np.all(np.isfinite(h1)) and np.all(np.isfinite(h2))


@FEW
@given(st.integers(1, 40), st.sampled_from(["csv", "json", "npy"]))
def test_tables_round_trip(tmp_path_factory, n_max, fmt):
    with STRICT:
        table = cubicbrdf.coefficient_table(n_max)
        path = save_table(table, tmp_path_factory.mktemp("t") / f"table.{fmt}")
        back = load_table(path)
        row = cubicbrdf.table_row(back, n_max)
    assert table.dtype.names == back.dtype.names and len(back) == n_max
    for name in table.dtype.names:
        np.testing.assert_array_equal(table[name], back[name])
    assert row["n"] == n_max


# ---------------------------------------------------------------- valid input: geometry, shading
direction = st.tuples(
    arrays(np.float64, 3, elements=st.floats(-1, 1)).filter(lambda v: np.abs(v).max() > 1e-6),
    st.sampled_from([1e-300, 1e-20, 1.0, 1e20, 1e300]),
).map(lambda t: t[0] * t[1])


@FUZZ
@given(direction, direction, direction, moderate_exponents, method_options(True), st.sampled_from(["blinn", "phong"]))
def test_shading_and_geometry_are_finite_for_any_finite_direction(nrm, light, view, n, mo, cosine):
    method, options = mo
    with STRICT:
        rgb = cubicbrdf.shade(nrm, light, view, n, method, cosine=cosine, **options)
        h = cubicbrdf.half_vector(light, view)
        r = cubicbrdf.mirror_direction(light, nrm)
        cb, cp = cubicbrdf.blinn_cosine(nrm, light, view), cubicbrdf.phong_cosine(nrm, light, view)
    assert rgb.shape == (3,) and rgb.dtype == np.float64 and np.all(np.isfinite(rgb)) and np.all(rgb >= 0)
    assert np.all(np.isfinite(h)) and np.linalg.norm(h) == pytest.approx(1.0) or not np.any(h)
    assert np.linalg.norm(r) == pytest.approx(1.0)
    assert abs(cb) <= 1 + 1e-12 and abs(cp) <= 1 + 1e-12


# ---------------------------------------------------------------- invalid input
def _raises(kinds, name, shown, fn, /, *args, **kwargs):
    with STRICT, pytest.raises(kinds) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert name in message, message
    if shown is not None:
        assert shown in message, message


bad_n = st.one_of(
    st.floats(-1e300, 0.999999, allow_nan=False), st.sampled_from([np.nan, np.inf, -np.inf, 0.0, -0.0, 0.5])
)


@FUZZ
@given(bad_n, method_options())
def test_bad_exponents_are_value_errors_naming_n(n, mo):
    method, options = mo
    shown = repr(float(n)) if not np.isnan(n) else "nan"
    for fn in (lobe, lobe_derivative):
        _raises(ValueError, "n must be", shown, fn, 0.5, n, method, **options)
        _raises(ValueError, "n must be", shown, fn, [0.5, 0.7], [25.0, n], method, **options)
    for coeff in (cubicbrdf.cubic_coefficients, cubicbrdf.tail_coefficients, cubicbrdf.split_point,
                  cubicbrdf.split_gap, cubicbrdf.rational4_coefficients):
        _raises(ValueError, "n must be", shown, coeff, n)
    _raises(ValueError, "n must be", shown, cubicbrdf.shade, [0, 0, 1], [0, 0, 1], [0, 0, 1], n)


not_real = st.sampled_from(["abc", "0.5", b"x", None, 1j, [1, "a"], {"x": 1}, object(), [[0.5], [0.5, 0.7]]])


@FUZZ
@given(not_real, st.sampled_from(METHODS))
def test_non_real_input_is_a_type_error_naming_the_argument(bad, method):
    shown = repr(bad)[:20] if not isinstance(bad, list) else None
    _raises(TypeError, "x must be", shown, lobe, bad, 25.0, method)
    _raises(TypeError, "x must be", shown, lobe_derivative, bad, 25.0, method)
    _raises(TypeError, "n must be", shown, lobe, 0.5, bad, method)
    _raises(TypeError, "n must be", shown, cubicbrdf.cubic_coefficients, bad)
    _raises((TypeError, ValueError), "normal", None, cubicbrdf.shade, bad, [0, 0, 1], [0, 0, 1], 25.0)
    _raises((TypeError, ValueError), "to_light", None, cubicbrdf.half_vector, bad, [0, 0, 1])


@FEW
@given(st.integers(1, 4), st.integers(1, 4))
def test_shapes_that_do_not_broadcast_are_value_errors(a, b):
    if a == b or 1 in (a, b):
        return
    for backend in ("numpy", "numba"):
        _raises(ValueError, "x and n must broadcast", f"({a},) and ({b},)", lobe,
                np.full(a, 0.5), np.full(b, 25.0), backend=backend)
    if a != 3:
        _raises(ValueError, "normal must have shape", f"({a},)", cubicbrdf.shade, np.ones(a), [0, 0, 1], [0, 0, 1], 25)


@FUZZ
@given(st.text(min_size=0, max_size=8))
def test_unknown_method_backend_form_names_are_value_errors(name):
    norm = name.strip().lower().replace("-", "_")
    # "MODEL:FORM" is the variant spelling: test_model_names_parse_or_fail_naming_the_text covers colons
    if norm not in {m.lower() for m in METHODS} and ":" not in name:
        _raises(ValueError, "unknown method", repr(name), lobe, 0.5, 25.0, name)
        _raises(ValueError, "unknown method", repr(name), lobe_derivative, 0.5, 25.0, name)
        _raises(ValueError, "unknown method", repr(name), cubicbrdf.shade, [0, 0, 1], [0, 0, 1], [0, 0, 1], 25, name)
    if norm not in ("auto", "numpy", "numba"):
        _raises(ValueError, "unknown backend", repr(name), lobe, 0.5, 25.0, backend=name)
    if norm not in FORMS:
        _raises(ValueError, "unknown form", repr(name), lobe, 0.5, 25.0, "combined", form=name)
    if norm not in ("blinn", "phong"):
        _raises(ValueError, "unknown cosine", repr(name), cubicbrdf.shade, [0, 0, 1], [0, 0, 1], [0, 0, 1], 25,
                cosine=name)


@FUZZ
@given(st.sampled_from(METHODS), st.text("abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8))
def test_unknown_options_are_type_errors_naming_the_option(method, option):
    allowed = set(LOBE_METHODS[method].options)
    if option in allowed or option in ("x", "n", "method", "backend"):
        return
    _raises(TypeError, f"method {method!r}", option, lobe, 0.5, 25.0, method, **{option: 1})
    _raises(TypeError, f"method {method!r}", option, lobe_derivative, 0.5, 25.0, method, **{option: 1})


@FUZZ
@given(st.one_of(st.floats(-1e300, 0.999), st.floats(MAX_K * 1.0001, 1e300), st.sampled_from([np.nan, np.inf])))
def test_bad_k_is_a_value_error_naming_k(k):
    shown = "nan" if np.isnan(k) else repr(float(k))
    _raises(ValueError, "k must be", shown, lobe, 0.5, 25.0, "power_k", k=k)
    _raises(ValueError, "k must be", shown, cubicbrdf.power_k_lobe, 0.5, 25.0, k=k)


@FUZZ
@given(st.one_of(st.integers(-100, 0), st.sampled_from([1.5, "3", True, None, 2.0, 10**9])))
def test_bad_table_sizes_name_n_max(n_max):
    kinds = ValueError if isinstance(n_max, int) and not isinstance(n_max, bool) else TypeError
    _raises(kinds, "n_max", str(n_max) if kinds is ValueError else repr(n_max), cubicbrdf.coefficient_table, n_max)


@FEW
@given(
    st.sampled_from(["normal", "to_light", "to_viewer"]),
    st.sampled_from([[np.inf, 0, 1], [0, np.nan, 1], [0.0, 0.0, 0.0], [0, 0, -np.inf]]),
)
def test_bad_directions_are_value_errors_naming_the_argument(arg, bad):
    dirs = {"normal": [0, 0, 1], "to_light": [0, 0, 1], "to_viewer": [0, 0, 1], arg: bad}
    shown = None if not np.all(np.isfinite(bad)) else "zero-length"
    if shown is None:
        shown = next(repr(float(v)) for v in bad if not np.isfinite(v))
    _raises(ValueError, arg, shown, cubicbrdf.shade, dirs["normal"], dirs["to_light"], dirs["to_viewer"], 25)
    _raises(ValueError, arg, shown, cubicbrdf.blinn_cosine, dirs["normal"], dirs["to_light"], dirs["to_viewer"])
    _raises(ValueError, arg, shown, cubicbrdf.phong_cosine, dirs["normal"], dirs["to_light"], dirs["to_viewer"])


@FEW
@given(st.sampled_from(["k_a", "k_d", "k_s", "ambient", "light", "diffuse_color", "specular_color"]),
       st.sampled_from([-1.0, np.nan, np.inf]))
def test_bad_shading_coefficients_name_the_argument(arg, bad):
    _raises(ValueError, arg, re.sub(r"\.0$", "", repr(bad)) if np.isfinite(bad) else None,
            cubicbrdf.shade, [0, 0, 1], [0, 0, 1], [0, 0, 1], 25, **{arg: bad})


@FEW
@given(st.one_of(st.text(max_size=12), st.integers(), st.floats(), st.none()))
def test_recommended_method_refuses_any_other_target(target):
    if isinstance(target, str) and target.strip().lower() in ("gpu", "cpu", "software"):
        assert cubicbrdf.recommended_method(target) in LOBE_METHODS
        return
    with pytest.raises(ValueError, match="target must be one of"):
        cubicbrdf.recommended_method(target)


def test_every_public_name_is_fuzzed():
    covered = {
        "LOBE_METHODS", "RECOMMENDED_METHOD", "LobeModel", "__version__", "blinn_cosine", "coefficient_table",
        "combined_lobe", "cubic_coefficients", "cubic_lobe", "cubic_stable_coefficients", "exact_lobe",
        "half_vector", "lobe", "lobe_derivative", "mirror_direction", "phong_cosine", "power_k_lobe",
        "rational4_coefficients", "rational4_lobe", "schlick_lobe", "sg_lobe", "shade", "split_gap",
        "split_point", "table_row", "tail_coefficients", "tail_lobe", "tail_stable_coefficients",
        "models_tagged", "parse_model_name", "register_model", "shader_spec", "poly8_lobe", "poly8_support",
        "exponent_from_roughness", "roughness_from_exponent",
        "normalization", "brdf", "sample_half_vector", "recommended_method",
    }
    assert set(cubicbrdf.__all__) == covered  # a new public name needs a property here
    assert cubicbrdf.RECOMMENDED_METHOD in LOBE_METHODS


@FEW
@given(st.one_of(st.text(max_size=20), st.sampled_from(["combined:monomial", "Exact", "cubic:stable", "tail:",
                                                        ":monomial", "rational4:monomial"])))
def test_model_names_parse_or_fail_naming_the_text(text):
    try:
        name, options = cubicbrdf.parse_model_name(text)
    except ValueError as exc:
        assert "model" in str(exc) or "method" in str(exc) or "form" in str(exc)
        return
    assert name in LOBE_METHODS and set(options) <= {"form"}
    cubicbrdf.lobe(0.5, 25, text)  # and lobe takes the same text


@FEW
@given(st.text(max_size=12))
def test_tags_are_checked(tag):
    from cubicbrdf.lobes.model import TAGS

    if tag.strip().lower() in TAGS:
        assert set(cubicbrdf.models_tagged(tag)) <= set(LOBE_METHODS)
    else:
        with pytest.raises(ValueError, match="unknown tag"):
            cubicbrdf.models_tagged(tag)


@FEW
@given(st.one_of(st.integers(), st.none(), st.text(max_size=8), st.floats()))
def test_register_model_refuses_what_is_not_a_model(source):
    with pytest.raises((TypeError, ValueError)):
        cubicbrdf.register_model(source)


def test_shader_spec_fields_come_from_the_record():
    from typing import NamedTuple

    class Rec(NamedTuple):
        a: float
        b: float

    spec = cubicbrdf.shader_spec("f", "S", lambda n, **_: Rec(n, n), Rec)
    assert spec.fields == ("a", "b") and spec.from_n is None


@FEW
@given(st.floats(1.0, 1e6))
def test_poly8_support_is_where_the_lobe_starts(n):
    with STRICT:
        x0 = float(cubicbrdf.poly8_support(n))
        assert 0.0 <= x0 < 1.0
        assert float(cubicbrdf.poly8_lobe(x0, n)) == 0.0
        above = np.nextafter(x0, 1.0)
        assert float(cubicbrdf.poly8_lobe(above, n)) > 0.0 or above < 1e-300
        assert float(cubicbrdf.poly8_lobe(np.float64(x0 / 2), n)) == 0.0
    with pytest.raises(ValueError, match="n must be"):
        cubicbrdf.poly8_support(0.5)


# ---------------------------------------------------------------- exponent conventions
CONVENTIONS = ("alpha", "perceptual", "gloss")


@FUZZ
@given(st.sampled_from(CONVENTIONS), st.sampled_from([np.float32, np.float64]).flatmap(
    lambda dt: arrays(dt, st.integers(0, 8), elements=st.floats(0, 1, width=np.finfo(dt).bits))))
def test_conventions_give_exponents_in_the_models_domain_and_keep_the_dtype(convention, r):
    from cubicbrdf.conventions import MAX_EXPONENT

    with STRICT:
        n = cubicbrdf.exponent_from_roughness(r, convention)
        back = cubicbrdf.roughness_from_exponent(n, convention)
    assert n.dtype == r.dtype and n.shape == r.shape and back.dtype == r.dtype
    assert np.all((n >= 1) & (n <= MAX_EXPONENT))
    assert np.all((back >= 0) & (back <= 1))


@FUZZ
@given(st.sampled_from(CONVENTIONS), st.one_of(st.floats(-1e300, -1e-300), st.floats(1.0000001, 1e300),
                                               st.sampled_from([np.nan, np.inf, -np.inf])))
def test_conventions_refuse_parameters_outside_0_1_naming_r(convention, r):
    shown = "nan" if np.isnan(r) else repr(float(r))
    _raises(ValueError, "r (", shown, cubicbrdf.exponent_from_roughness, r, convention)
    _raises(ValueError, "r (", shown, cubicbrdf.exponent_from_roughness, [0.5, r], convention)


@FUZZ
@given(st.sampled_from(CONVENTIONS), st.one_of(st.floats(-1e300, 0.999999), st.floats(1.00001e5, 1e300),
                                               st.sampled_from([np.nan, np.inf, 8192.5])))
def test_roughness_from_exponent_refuses_exponents_outside_the_convention_naming_n(convention, n):
    if convention != "gloss" and n == 8192.5:
        return
    shown = "nan" if np.isnan(n) else repr(float(n))
    _raises(ValueError, "n must be within", shown, cubicbrdf.roughness_from_exponent, n, convention)


@FEW
@given(not_real, st.sampled_from(CONVENTIONS))
def test_conventions_refuse_what_is_not_real(bad, convention):
    shown = repr(bad)[:20] if not isinstance(bad, list) else None
    _raises(TypeError, "r must be", shown, cubicbrdf.exponent_from_roughness, bad, convention)
    _raises(TypeError, "n must be", shown, cubicbrdf.roughness_from_exponent, bad, convention)


# ---------------------------------------------------------------- physically based (cubicbrdf.physical)
@FEW
@given(st.one_of(st.floats(1.0, 1e4), arrays(np.float64, st.integers(0, 4), elements=st.floats(1.0, 1e6))),
       method_options())
def test_normalization_is_positive_float64_of_the_shape_of_n(n, mo):
    method, options = mo
    with STRICT:
        c = cubicbrdf.normalization(n, method, **options)
    assert np.shape(c) == np.shape(n) and np.asarray(c).dtype == np.float64
    assert np.all(np.isfinite(c) & (c > 0))


@FEW
@given(st.one_of(st.floats(1.0, 1.7976931348623157e308), st.sampled_from([1e154, 1e300, 1.7976931348623157e308])),
       st.sampled_from(["exact", "sg"]))
def test_closed_form_normalizations_are_silent_for_every_n(n, method):
    with STRICT:  # sg squared n: an overflow warning from 1.3e154
        c = cubicbrdf.normalization(n, method)
    assert np.isfinite(c) and c > 0


@FEW
@given(bad_n, method_options())
def test_normalization_refuses_bad_n_naming_it(n, mo):
    method, options = mo
    _raises(ValueError, "n must be", repr(float(n)) if not np.isnan(n) else "nan", cubicbrdf.normalization,
            n, method, **options)


@FEW
@given(direction, direction, st.floats(1.0, 1e4), method_options(), st.sampled_from([np.float32, np.float64]))
def test_brdf_is_finite_nonnegative_in_the_directions_dtype(light, view, n, mo, dtype):
    method, options = mo
    light, view = (v / np.max(np.abs(v)) for v in (light, view))  # representable in float32
    with STRICT:
        f = cubicbrdf.brdf(np.array([0.0, 0.0, 1.0], dtype), light.astype(dtype), view.astype(dtype), n, method,
                           specular=0.5, diffuse=0.25, **options)
    assert f.shape == (3,) and f.dtype == dtype
    assert np.all(np.isfinite(f)) and np.all(f >= 0)


grazing = st.one_of(st.sampled_from([2e-191, 1e-140, 1e-300, 1e-30, 5e-16, 1.0]), st.floats(1e-300, 1.0))


@FUZZ
@given(grazing, grazing, grazing, grazing, st.sampled_from([np.float32, np.float64]))
def test_the_shadowing_term_is_the_true_value_rounded_without_warning(nl, nv, nh, vh, dtype):
    import mpmath

    from cubicbrdf.physical import vcavity_term

    c = [dtype(v) for v in (nl, nv, nh, vh)]
    if min(c) == 0:  # below the dtype's range: 0, below the surface
        return
    with STRICT:  # N.L = 2e-191 once divided by zero
        term = float(vcavity_term(*c))
    a, b, h, v = (mpmath.mpf(float(x)) for x in c)
    true = min(1 / (4 * a * b), h / (2 * v * a), h / (2 * v * b))
    if true > float(np.finfo(dtype).max) * (1 + 1e-6):
        assert term == np.inf  # documented: the term itself exceeds the dtype
    elif true > float(np.finfo(dtype).tiny) * 8:
        assert term == pytest.approx(float(true), rel=8 * float(np.finfo(dtype).eps))


@FEW
@given(st.sampled_from(["n_dot_l", "n_dot_v", "n_dot_h", "v_dot_h"]), not_real)
def test_brdf_from_cosines_refuses_non_real_cosines_naming_them(arg, bad):
    cosines = {"n_dot_l": 0.5, "n_dot_v": 0.5, "n_dot_h": 0.9, "v_dot_h": 0.7, arg: bad}
    _raises(TypeError, f"{arg} must be a real number", None, cubicbrdf.physical.brdf_from_cosines, *cosines.values(),
            25.0)


@FEW
@given(st.text(max_size=12))
def test_register_model_takes_plain_unreserved_names_only(name):
    from dataclasses import replace

    from cubicbrdf.lobes.model import NAME_PATTERN, RESERVED_NAMES, unregister

    plain = NAME_PATTERN.fullmatch(name) is not None and name not in RESERVED_NAMES
    before = list(LOBE_METHODS.items())
    try:
        cubicbrdf.register_model(replace(LOBE_METHODS["exact"], name=name))
    except ValueError as exc:
        assert not plain or name in LOBE_METHODS, (name, exc)
        assert repr(name) in str(exc) and list(LOBE_METHODS.items()) == before
        return
    unregister(name)
    assert plain and list(LOBE_METHODS.items()) == before


@FEW
@given(st.sampled_from(["specular", "diffuse"]), st.sampled_from([-0.1, 1.5, np.nan, np.inf]))
def test_brdf_refuses_bad_reflectances_naming_them(arg, bad):
    _raises(ValueError, arg, None, cubicbrdf.brdf, [0, 0, 1], [0, 0, 1], [0, 0, 1], 25.0, **{arg: bad})


near_one = st.sampled_from([float(np.nextafter(1.0, 0)), 1 - 2e-16, 1 - 5e-16, 1 - 1e-15, 1 - 1e-12])


@FEW
@given(arrays(np.float64, st.integers(0, 6), elements=st.one_of(st.floats(0, 1, exclude_max=True), near_one)),
       st.floats(0, 0.999), st.one_of(st.floats(1.0, 1e4), st.sampled_from([1e6, 1e8])), method_options())
def test_sample_half_vector_gives_unit_upper_vectors_and_their_pdf(u1, u2, n, mo):
    method, options = mo
    with STRICT:
        h, pdf = cubicbrdf.sample_half_vector(u1, u2, n, method, **options)
        again = cubicbrdf.physical.half_vector_pdf(h[..., 2], n, method, **options)
    assert h.shape == u1.shape + (3,) and pdf.shape == u1.shape
    assert np.all(np.abs(np.linalg.norm(h, axis=-1) - 1) < 1e-12) and np.all(h[..., 2] > 0)
    assert np.all(np.isfinite(pdf) & (pdf > 0)), (u1, pdf)  # u1 next to 1 once gave pdf 0
    np.testing.assert_array_equal(pdf, again)


@FEW
@given(st.sampled_from([np.float16, np.float32]), st.sampled_from([1.0, 25.0, 1e4, 1e6, 1e8]), method_options())
def test_sample_half_vector_in_low_precision_is_silent_with_float32_densities(dtype, n, mo):
    method, options = mo
    u = np.array([0.0, 0.25, 0.5, float(np.nextafter(dtype(1), dtype(0)))], dtype=dtype)
    with STRICT:  # float16 once overflowed on the cast of the density (1.6e5 at n = 1e6)
        h, pdf = cubicbrdf.sample_half_vector(u, u, n, method, **options)
    assert h.dtype == dtype and pdf.dtype == np.float32 and np.all(np.isfinite(pdf) & (pdf > 0))


@FEW
@given(arrays(np.float64, st.integers(1, 6), elements=st.one_of(
           st.sampled_from([np.nan, -np.inf, np.inf, -0.0, 0.0, 1.0, 2.0]), st.floats(allow_nan=True))),
       st.floats(1.0, 1e4), method_options())
def test_half_vector_pdf_is_defined_for_any_cosine(x, n, mo):
    method, options = mo
    with STRICT:  # NaN once raised IndexError for every tabulated model
        pdf = cubicbrdf.physical.half_vector_pdf(x, n, method, **options)
    assert pdf.shape == x.shape and np.all(np.isfinite(pdf) & (pdf >= 0))
    assert np.all(pdf[np.isnan(x) | (x <= 0)] == 0)


@FEW
@given(st.sampled_from(["u1", "u2"]), st.sampled_from([-0.5, 1.0, 2.0, np.nan, np.inf]))
def test_sample_half_vector_refuses_numbers_outside_0_1(arg, bad):
    u = {"u1": 0.5, "u2": 0.5, arg: bad}
    _raises(ValueError, arg, None, cubicbrdf.sample_half_vector, u["u1"], u["u2"], 25.0)
