"""The compiled CPU backend: agreement with numpy, shapes, dtypes, the backend switch, lazy import.

No timings here (machines are noisy): speed is measured by the benchmark.
Compilation is cached on disk, so only the first run on a machine pays it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cubicbrdf
from cubicbrdf import LOBE_METHODS, kernels, lobe, lobe_derivative, split_point

from _support import model_forms, model_names, model_variants, variant_id, variant_params
import numba  # a hard dependency: a broken numba must fail, not skip
from cubicbrdf.kernels import _build, _common  # noqa: E402  (needs numba)
from cubicbrdf.lobes import resolve_model

# Every form of every registered model (presets such as power_k8 included): a new
# model gets the whole matrix below without editing this file.
CASES = variant_params()
DTYPES = [np.float32, np.float64]

# Largest |numba - numpy| allowed in float32. The rational lobes do the same
# operations in the same order (they agree bit for bit, a stronger result than
# asserted); exact and sg differ by an ulp of pow/exp. power-k amplifies one
# ulp of numpy's SIMD arcsin/cos by the scale sqrt(n/k) and by k: ~5e-7, the
# model's own float32 conditioning (numpy's float32 vs float64: < 1e-6 too).
# Keyed by kernel declaration, so every preset of power-k (and any model sharing its kernel) gets it.
F32_TOL = [(LOBE_METHODS["power_k"].kernel, 1e-6)]
F32_STABLE_TOL = 2e-7


def _f32_tol(method):
    return next((tol for kernel, tol in F32_TOL if LOBE_METHODS[method].kernel is kernel), F32_STABLE_TOL)


def _assert_close(got, want, method, dtype):
    assert got.dtype == want.dtype == dtype
    assert got.shape == want.shape
    assert np.array_equal(np.isnan(got), np.isnan(want))
    ok = ~np.isnan(want)
    diff = np.abs(got[ok].astype(np.float64) - want[ok].astype(np.float64))
    if dtype == np.float32:
        assert diff.max(initial=0.0) <= _f32_tol(method), (method, float(diff.max()))
    else:  # a few ulp of a value <= 1 (power-k near its cut-off: an absolute few ulp)
        assert np.all(diff <= 1e-15 * np.abs(want[ok]) + 2e-15), (method, float(diff.max()))


def _grid(n, dtype):
    """x in [0, 1], dense around the split point q and near 1 (as in test_lobes)."""
    q = float(split_point(n))
    parts = [
        np.linspace(0, 1, 2049),
        np.linspace(max(0, q - 2e-4), min(1, q + 2e-4), 401),
        1 - np.geomspace(1e-7, 1e-1, 200),
    ]
    return np.clip(np.concatenate(parts), 0, 1).astype(dtype)


GRID_N = np.unique(np.concatenate([np.arange(1, 33), np.geomspace(1, 10_000, 40), [256.0, 10_000.0]]))


# ---------------------------------------------------------------- agreement with numpy
# An array n takes the per-element kernels (coefficients computed in the loop, kernels/_from_n.py):
# in float64 the host's closed forms, so they agree with numpy as the scalar path does; in float32
# the in-shader forms (polynomials in 1/n), held to the 2e-6 bound against float64 instead
# (test_per_element_n_in_float32_stays_within_2e6_of_float64). The paper's monomial forms keep
# host coefficients (broadcast), bit for bit as numpy, in both dtypes.
PER_ELEMENT_F32_BOUND = 2e-6


def _per_element_float32(method, options):
    """Whether an array n in float32 takes the in-shader coefficient forms (not the host's values)."""
    model, resolved = resolve_model(method, options)
    return options.get("form") != "monomial" and getattr(model.compiled_kernel(resolved), "float32_from_n", False)


def _zone(method, x, n):
    """The cubic piece is a lobe only on its zone x^n >= 1/2 (outside it, 1 + t h1 + t^2 h2 cancels)."""
    x64 = np.asarray(x, np.float64)
    return x64 ** np.asarray(n, np.float64) >= 0.5 if method == "cubic" else np.ones(np.shape(x64), bool)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", CASES)
def test_agrees_with_numpy_over_grids_and_n_up_to_10000(method, options, dtype):
    # Each column is the grid of its own n: x (G, K) against n (K,) runs the
    # broadcast (array-n) kernel over every n at once.
    x = np.stack([_grid(n, dtype) for n in GRID_N], axis=1)
    got = lobe(x, GRID_N, method, backend="numba", **options)
    want = lobe(x, GRID_N, method, backend="numpy", **options)
    if dtype == np.float32 and _per_element_float32(method, options):
        keep = np.broadcast_to(_zone(method, x, GRID_N), x.shape)
        ref = lobe(x.astype(np.float64), GRID_N, method, backend="numpy", **options)
        assert got.dtype == np.float32 and got.shape == want.shape
        assert np.abs(got - ref)[keep].max() <= PER_ELEMENT_F32_BOUND, method
        # and within float32 rounding of the numpy backend's float32 lobe (measured <= 6.6e-7)
        assert np.abs(got.astype(np.float64) - want)[keep].max() <= 1e-6, method
        return
    if options.get("form") != "monomial" and method == "cubic":
        keep = np.broadcast_to(_zone(method, x, GRID_N), x.shape)
        got, want = got[keep], want[keep]
    _assert_close(got, want, method, dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", CASES)
@pytest.mark.parametrize("n", [1.0, 2.5, 25.0, 1000.0, 10_000.0])
def test_scalar_n_fast_path_agrees_with_numpy(method, options, dtype, n):
    x = _grid(n, dtype)
    got = lobe(x, n, method, backend="numba", **options)
    _assert_close(got, lobe(x, n, method, backend="numpy", **options), method, dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", CASES)
def test_parallel_loop_agrees_with_serial_loop(method, options, dtype, rng):
    # 2^21 values take the threaded loop of every kernel, slices of 2^13 the serial one.
    assert _common.PARALLEL_MIN_SIZE <= 1 << 21
    x = rng.uniform(-0.1, 1.1, (1 << 21) + 3).astype(dtype)
    x[::97] = np.nan
    big = lobe(x, 25.0, method, backend="numba", **options)
    small = np.concatenate([lobe(x[i:i + 8192], 25.0, method, backend="numba", **options)
                            for i in range(0, x.size, 8192)])
    assert np.array_equal(big, small, equal_nan=True)
    _assert_close(big, lobe(x, 25.0, method, backend="numpy", **options), method, dtype)


# ---------------------------------------------------------------- an exponent per element
def _pairs(rng, size=1 << 18):
    """(x, n) float32 pairs: n log-uniform on [1, 1e5], x uniform or 1 - 10^-U(1, 7) (near 1)."""
    n = np.exp(rng.uniform(0, np.log(1e5), size)).astype(np.float32)
    x = np.where(rng.random(size) < 0.5, rng.random(size), 1 - 10 ** -rng.uniform(1, 7, size)).astype(np.float32)
    return x, n


STABLE = [pytest.param(m, o, id=variant_id(m, o)) for m, o in model_variants() if o.get("form") != "monomial"]
STABLE_FLOAT32_FROM_N = [m for m, o in model_variants() if o.get("form") != "monomial" and _per_element_float32(m, o)]


@pytest.mark.parametrize("method, options", STABLE)
def test_per_element_n_in_float32_stays_within_2e6_of_float64(method, options, rng):
    # the 2e-6 bound for every n in [1, 1e5], against the float64 lobe at the same float32 inputs
    x, n = _pairs(rng)
    got = lobe(x, n, method, backend="numba", **options)
    assert got.dtype == np.float32
    ref = lobe(x.astype(np.float64), n.astype(np.float64), method, backend="numpy", **options)
    keep = _zone(method, x, n)
    err = np.abs(got.astype(np.float64) - ref)[keep]
    assert err.max() <= PER_ELEMENT_F32_BOUND, (method, float(err.max()))


@pytest.mark.parametrize("method", model_names(lambda model: model.kernel is not None))
def test_per_element_n_matches_the_50_digit_formulas(method, rng):
    # an independent reference (tests/_reference.py, mpmath) on 300 random pairs, both dtypes
    from _reference import mp_reference

    x, n = _pairs(rng, 300)
    if method == "cubic":  # on its zone only
        x = np.float32(1) - (np.float32(1) - x) * (1 - np.float32(0.5) ** (np.float32(1) / n))
    want = np.array([float(mp_reference(method, float(a), float(b))) for a, b in zip(x, n)])
    for dtype, bound in ((np.float32, PER_ELEMENT_F32_BOUND), (np.float64, 1e-12)):
        got = lobe(x.astype(dtype), n.astype(np.float64), method, backend="numba")
        keep = _zone(method, x, n)
        err = np.abs(got.astype(np.float64) - want)[keep]
        # the models' own error against their formula (power-k's float32 conditioning: test_agrees_with_numpy)
        limit = max(bound, _f32_tol(method) * 5) if dtype == np.float32 else bound
        assert err.max() <= limit, (method, dtype.__name__, float(err.max()))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 1, width=32), st.floats(1, 1e5, width=32)), min_size=1, max_size=64),
       st.sampled_from(STABLE_FLOAT32_FROM_N))
def test_per_element_n_in_float32_property(pairs, method):
    # any float32 (x, n) with n in [1, 1e5]: within the bound of the float64 lobe, and in [0, 1] for whole lobes
    x = np.array([p[0] for p in pairs], np.float32)
    n = np.array([p[1] for p in pairs], np.float32)
    got = lobe(x, n, method, backend="numba").astype(np.float64)
    ref = lobe(x.astype(np.float64), n.astype(np.float64), method, backend="numpy")
    keep = _zone(method, x, n)
    assert np.all(np.abs(got - ref)[keep] <= PER_ELEMENT_F32_BOUND)
    if method not in ("cubic", "tail"):  # the pieces are not lobes on their own
        assert np.all((got >= 0) & (got <= 1))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", STABLE)
def test_per_element_n_parallel_loop_agrees_with_serial_loop(method, options, dtype, rng):
    x, n = _pairs(rng, (1 << 21) + 3)
    x = x.astype(dtype)
    big = lobe(x, n, method, backend="numba", **options)
    small = np.concatenate([lobe(x[i:i + 8192], n[i:i + 8192], method, backend="numba", **options)
                            for i in range(0, x.size, 8192)])
    assert np.array_equal(big, small, equal_nan=True)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method", model_names(lambda model: model.exact_at_one and model.kernel is not None))
def test_per_element_n_one_gives_exactly_x(method, dtype):
    x = np.linspace(0.5 if method == "cubic" else 0, 1, 4097).astype(dtype)
    assert np.array_equal(lobe(x, np.ones(x.shape), method, backend="numba"), x)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", STABLE)
def test_per_element_n_saturates_like_the_host(method, options, dtype):
    # exponents beyond the dtype's range: coefficients saturate (no inf * 0 = NaN at x = 1), as with a scalar n
    x = np.array([0.0, 0.25, 0.5, 0.999, 1.0], dtype)
    for n in (1e30, 1e39, 1e300):
        got = lobe(x, np.full(x.shape, n), method, backend="numba", **options)
        want = lobe(x, n, method, backend="numba", **options)
        assert not np.isnan(got).any(), (method, n, got)
        assert np.allclose(got, want, rtol=1e-6, atol=1e-30), (method, n, got, want)


def test_per_element_n_broadcasts_and_matches_scalar_n_columns():
    x = np.linspace(0, 1, 3001, dtype=np.float32)[:, None]
    ns = np.array([1.0, 3.5, 25.0, 1000.0, 1e5])
    got = lobe(x, ns, backend="numba")
    assert got.shape == (3001, 5) and got.dtype == np.float32
    for j, n in enumerate(ns):
        assert np.abs(got[:, j].astype(np.float64) - lobe(x[:, 0], n, backend="numba")).max() <= 1e-6


@pytest.mark.parametrize("method", model_names())  # each model in its default (stable) form
def test_stable_forms_in_float32_stay_within_1e6_of_float64(method):
    for n in (1.0, 25.0, 256.0, 10_000.0):
        x32 = _grid(n, np.float32)
        x64 = x32.astype(np.float64)
        if method == "cubic":  # the paper's cubic is a lobe only on its epicentre x^n >= 1/2
            keep = x64**n >= 0.5
            x32, x64 = x32[keep], x64[keep]
        err = np.abs(lobe(x32, n, method, backend="numba").astype(np.float64)
                     - lobe(x64, n, method, backend="numba"))
        assert err.max() <= 1e-6, (method, n, float(err.max()))


@pytest.mark.parametrize("method", model_names(lambda model: model.exact_at_one))
@pytest.mark.parametrize("dtype", DTYPES)
def test_n_one_gives_exactly_x(method, dtype):
    x = np.linspace(0.5 if method == "cubic" else 0, 1, 4097).astype(dtype)
    assert np.array_equal(lobe(x, 1.0, method, backend="numba"), x)


# ---------------------------------------------------------------- shapes, dtypes, clamping
@pytest.mark.parametrize("method, options", CASES)
def test_shapes_and_scalars_match_numpy(method, options):
    def both(x, n):
        got = lobe(x, n, method, backend="numba", **options)
        want = lobe(x, n, method, backend="numpy", **options)
        assert type(got) is type(want) and np.shape(got) == np.shape(want)
        assert np.asarray(got).dtype == np.asarray(want).dtype
        _assert_close(np.asarray(got), np.asarray(want), method, np.asarray(want).dtype.type)
        return got

    assert isinstance(both(0.9, 10), np.float64)  # Python scalars -> numpy scalar
    assert isinstance(both(np.float32(0.9), 10), np.float32)
    assert both(np.array(0.9, np.float32), np.array(10.0)).dtype == np.float32  # 0-d
    assert both(np.array(0.9), np.array([1.0, 10.0])).shape == (2,)  # 0-d x, array n
    assert both([0, 1], 10).dtype == np.float64  # integers -> float64
    x = np.linspace(-0.2, 1.2, 24).reshape(2, 3, 4)
    both(x, 25.0)  # n-d, scalar n
    both(x.reshape(2, 3, 4, 1), np.array([1.0, 5.0, 25.0, 256.0, 10_000.0]))  # broadcasting n
    both(x, np.full((3, 1), 7.0))
    both(x.astype(np.float32)[:, ::2, ::-1], 25.0)  # non-contiguous
    both(np.asfortranarray(x), 25.0)
    assert both(np.empty((0, 3)), 5.0).shape == (0, 3)
    assert both(np.empty((0, 3)), np.array([5.0, 6.0, 7.0])).shape == (0, 3)


def test_read_only_input():
    x = np.linspace(0, 1, 101)
    x.flags.writeable = False
    assert np.array_equal(lobe(x, 25.0, backend="numba"), lobe(x, 25.0, backend="numpy"))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", CASES)
def test_x_is_clamped_and_nan_propagates(method, options, dtype):
    x = np.array([-0.5, 1.5, np.nan, -np.inf, np.inf, -0.0, 0.0, 1.0], dtype)
    got = lobe(x, 25.0, method, backend="numba", **options)
    assert np.isnan(got[2]) and not np.isnan(np.delete(got, 2)).any()
    assert got[0] == got[3] == lobe(dtype(0), 25.0, method, backend="numba", **options)
    assert got[1] == got[4] == lobe(dtype(1), 25.0, method, backend="numba", **options)
    _assert_close(got, lobe(x, 25.0, method, backend="numpy", **options), method, dtype)


def test_float16_and_other_dtypes_are_numpy_only():
    x = np.linspace(0, 1, 2 * kernels.AUTO_MIN_SIZE).astype(np.float16)
    assert lobe(x, 25.0).dtype == np.float16  # "auto" falls back to numpy
    with pytest.raises(TypeError, match="'numba' evaluates float32 and float64, got x of dtype float16"):
        lobe(x, 25.0, backend="numba")


def test_bad_arguments_give_the_numpy_backend_errors():
    with pytest.raises(ValueError, match=r"^n must be a finite real number >= 1, got 0.5"):
        lobe(np.zeros(3), 0.5, backend="numba")
    with pytest.raises(TypeError, match=r"^x must be a real number"):
        lobe("0.5", 5, backend="numba")
    with pytest.raises(TypeError, match="unexpected keyword option"):
        lobe(0.5, 5, "exact", backend="numba", k=2)


# ---------------------------------------------------------------- coefficients are runtime values
def test_one_compiled_kernel_serves_every_n():
    # The coefficients are arguments, not literals: new n values compile nothing.
    kernel = _build.loops_of(LOBE_METHODS["combined"].kernel["stable"]).serial  # 64 values: the serial loop
    x = np.linspace(0, 1, 64, dtype=np.float32)
    lobe(x, 3.0, backend="numba")
    before = len(kernel.signatures)
    for n in (1.0, 7.5, 25.0, 999.0):
        lobe(x, n, backend="numba")
    assert len(kernel.signatures) == before


# ---------------------------------------------------------------- the loop factory
def _declared_kernels():
    """Every Kernel a registered model declares, one per variant (power-k's two by k)."""
    out = {}
    for method, options in model_variants(lambda model: model.kernel is not None):
        model, resolved = resolve_model(method, options)
        for k in ({resolved.get("k")} | {2.0, 20.0} if "k" in resolved else {None}):
            spec = model.compiled_kernel(resolved if k is None else {**resolved, "k": k})
            out.setdefault(id(spec), pytest.param(spec, id=f"{variant_id(method, options)}-{spec.piece.__name__}"))
    return list(out.values())


@pytest.mark.parametrize("spec", _declared_kernels())
def test_kernel_pieces_write_no_loops_and_need_no_numba(spec):
    # loops come from kernels/_loops.py: a model declares scalar pieces only, as plain functions
    import ast
    import inspect
    import textwrap

    for func in (spec.piece, spec.from_n):
        if func is None:
            continue
        assert not hasattr(func, "py_func"), f"{func.__qualname__} is compiled already; declare a plain function"
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
        loops = [f"line {node.lineno}" for node in ast.walk(tree) if isinstance(node, (ast.For, ast.While))]
        assert not loops, f"{func.__qualname__} writes its own loop ({', '.join(loops)}); kernels._loops makes them"


def test_kernels_hold_no_model_modules():
    # a model's kernel is built from its module's declaration: kernels/ keeps only what every kernel shares
    from pathlib import Path

    stems = {p.stem for p in Path(kernels.__file__).parent.glob("*.py")}
    assert stems == {"__init__", "_build", "_common", "_from_n", "_loops"}


def test_the_factory_makes_one_serial_and_one_threaded_loop_per_piece():
    from cubicbrdf.kernels import _loops
    from cubicbrdf.lobes import tail

    loops = _loops.uniform_loops(_build.jit_piece(tail.stable_piece))
    assert loops is _build.loops_of(tail.KERNELS["stable"])  # generated once per piece
    assert loops.serial.targetoptions["parallel"] is False and loops.parallel.targetoptions["parallel"] is True
    # compiled under the piece's file (numba's disk cache follows that file), one cache entry each
    assert loops.serial.py_func.__code__.co_filename == tail.stable_piece.__code__.co_filename
    assert loops.serial.__name__ != loops.parallel.__name__
    x = np.array([-1.0, 0.0, 0.3, 0.9, 1.0, 2.0, np.nan])
    a, b = np.empty_like(x), np.empty_like(x)
    loops.serial(x, a, 1.0, 3.0)
    loops.parallel(x, b, np.ones_like(x), np.full_like(x, 3.0))  # scalar or per-element coefficients
    want = np.clip(x, 0, 1) / (1.0 + 3.0 * (1 - np.clip(x, 0, 1)))
    assert np.array_equal(a, want, equal_nan=True) and np.array_equal(b, want, equal_nan=True)


@numba.njit(inline="always")
def _affine_piece(x, scale, offset):
    return x * scale + offset


@numba.njit(inline="always")
def _affine_from_n(n, like, factor):
    return (n * factor,)


def test_element_loops_pass_constants_and_uniforms_in_order():
    from cubicbrdf.kernels import _loops

    loops = _loops.element_loops(_affine_piece, _affine_from_n, uniforms=1)
    x, n = np.array([0.5, 2.0]), np.array([2.0, 3.0])
    out = np.empty(2)
    loops.serial(x, n, out, 10.0, 100.0)  # e1 = 10 for from_n, u1 = 100 for the piece
    assert out.tolist() == [0.5 * 20.0 + 100.0, 1.0 * 30.0 + 100.0]
    with pytest.raises(ValueError, match="takes 2 coefficients, not 2 uniforms and more; got uniforms=2"):
        _loops.element_loops(_affine_piece, _affine_from_n, uniforms=2)


def test_one_piece_with_two_modules_from_n_of_one_name_makes_two_loops():
    # sg's piece under phong_approx's _from_n (-(n + 0.775)): both modules name their from_n _from_n, and with
    # one loop name the disk cache handed the second the first's compiled loop (it computed sg)
    from cubicbrdf.kernels import _loops
    from cubicbrdf.lobes import karis2014, lagarde2012

    shared = _loops.element_loops(_build.jit_piece(lagarde2012._sg), _build.jit_piece(karis2014._from_n))
    assert shared.serial is not _build.loops_of(lagarde2012.KERNEL, per_element=True).serial
    x, n = np.linspace(0.5, 1.0, 64), np.full(64, 25.0)
    out = np.empty_like(x)
    shared.serial(x, n, out)
    assert np.array_equal(out, lobe(x, n, "phong_approx", backend="numpy"))
    assert not np.array_equal(out, lobe(x, n, "sg", backend="numpy"))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method, options", [pytest.param(m, o, id=variant_id(m, o)) for m, o in model_variants()
                                             if o.get("form") == "monomial"])
def test_monomial_forms_with_array_n_run_serial_and_threaded_alike(method, options, dtype, rng):
    # the one cell of (model x form x dtype x scalar/array n x serial/threaded) the tests above leave:
    # host coefficients broadcast per value, through the uniform loops
    x = rng.uniform(-0.1, 1.1, (1 << 21) + 3).astype(dtype)
    n = np.exp(rng.uniform(0, np.log(1e4), x.size))
    big = lobe(x, n, method, backend="numba", **options)
    small = np.concatenate([lobe(x[i:i + 8192], n[i:i + 8192], method, backend="numba", **options)
                            for i in range(0, x.size, 8192)])
    assert np.array_equal(big, small, equal_nan=True)


# ---------------------------------------------------------------- the backend switch
def test_unknown_backend_lists_the_valid_ones():
    with pytest.raises(ValueError, match=r"unknown backend 'cuda'; valid backends: 'auto', 'numpy', 'numba'"):
        lobe(0.5, 5, backend="cuda")
    with pytest.raises(ValueError, match=r"unknown backend 'gpu'"):
        lobe_derivative(0.5, 5, backend="gpu")
    with pytest.raises(TypeError, match="backend must be a string"):
        lobe(0.5, 5, backend=None)
    assert lobe(0.5, 5, backend=" NumBa ") == lobe(0.5, 5, backend="numba")


def test_derivatives_run_on_numpy():
    x = np.linspace(0, 1, 2 * kernels.AUTO_MIN_SIZE)
    assert np.array_equal(lobe_derivative(x, 25.0), lobe_derivative(x, 25.0, backend="numpy"))
    with pytest.raises(ValueError, match="no derivative kernels.*'auto', 'numpy'"):
        lobe_derivative(x, 25.0, backend="numba")


@pytest.fixture
def loads(monkeypatch):
    """Record every model whose compiled kernel the dispatcher asks for."""
    from cubicbrdf.lobes import _backends

    seen = []
    real = _backends.compiled

    def spy(model):
        seen.append(model.name)
        return real(model)

    monkeypatch.setattr(_backends, "compiled", spy)
    return seen


def test_auto_uses_numpy_for_small_and_kernels_for_large_input(loads):
    small = np.linspace(0, 1, kernels.AUTO_MIN_SIZE - 1, dtype=np.float32)
    large = np.linspace(0, 1, kernels.AUTO_MIN_SIZE, dtype=np.float32)
    lobe(small, 25.0)
    lobe(small[:, None], np.full(1, 25.0))
    assert loads == []
    lobe(large, 25.0)
    lobe(small[:1], np.full(kernels.AUTO_MIN_SIZE, 25.0), method="tail")  # large through n
    lobe(small[:512, None], np.full(128, 25.0), method="sg")  # large only once broadcast
    lobe(large, 25.0, method="power_k2")
    assert loads == ["combined", "tail", "sg", "power_k2"]
    assert lobe(large, 25.0, backend="numpy").dtype == np.float32 and len(loads) == 4


def test_auto_without_numba_uses_numpy(monkeypatch, loads):
    monkeypatch.setitem(kernels._numba_state, "available", False)
    x = np.linspace(0, 1, kernels.AUTO_MIN_SIZE)
    assert np.array_equal(lobe(x, 25.0), lobe(x, 25.0, backend="numpy"))
    assert loads == []
    with pytest.raises(ImportError, match="backend 'numba' needs the numba package"):
        lobe(x, 25.0, backend="numba")


def test_a_model_without_kernel_runs_on_numpy_under_auto():
    from dataclasses import replace

    from cubicbrdf import lobes

    model = replace(LOBE_METHODS["exact"], kernel=None, kernel_reason="for this test")
    x = np.zeros(kernels.AUTO_MIN_SIZE)
    assert lobes._kernel_for(model, "auto", x, np.asarray(25.0)) is None
    with pytest.raises(ValueError, match=r"method 'exact' has no compiled kernel \(for this test\); use backend='numpy'"):
        lobes._kernel_for(model, "numba", x, np.asarray(25.0))


@pytest.mark.parametrize("method, options", CASES)
def test_models_declare_their_kernels(method, options):
    # Every model declares a compiled kernel, or says why not (kernel_reason, the model unit's field).
    from cubicbrdf.lobes.model import Kernel

    model, resolved = resolve_model(method, options)
    if model.kernel is None:
        assert getattr(model, "kernel_reason", None), f"{method} has no kernel and says not why"
        return
    spec = model.compiled_kernel(resolved)
    assert isinstance(spec, (Kernel, str)), (method, spec)
    assert callable(_build.compiled(model)), method


def test_threads_sets_and_restores_the_thread_count():
    x = np.random.default_rng(1).random(1 << 17).astype(np.float32)
    before = kernels.num_threads()
    with kernels.threads(1) as used:
        assert used == 1 and kernels.num_threads() == 1
        one = lobe(x, 25.0, backend="numba")
    assert kernels.num_threads() == before
    with kernels.threads(None):
        assert np.array_equal(lobe(x, 25.0, backend="numba"), one)


def test_importing_cubicbrdf_does_not_import_numba():
    code = (
        "import sys, numpy as np, cubicbrdf\n"
        "assert 'numba' not in sys.modules, 'import'\n"
        "cubicbrdf.lobe(np.linspace(0, 1, 100), 25.0)\n"
        "assert 'numba' not in sys.modules, 'small auto call'\n"
        "assert cubicbrdf.kernels.available()\n"
        "assert 'numba' not in sys.modules, 'available()'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_the_library_leaves_the_environment_alone():
    # OMP_WAIT_POLICY=PASSIVE is the CLI's (cubicbrdf bench) choice, not the library's
    code = (
        "import os, numpy as np, cubicbrdf\n"
        "cubicbrdf.lobe(np.linspace(0, 1, 1 << 17), 25.0, backend='numba')\n"
        "print(os.environ.get('OMP_WAIT_POLICY', 'unset'))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert run.stdout.strip() == "unset"


def _layer_in_child(prelude: str, env_extra: dict[str, str] | None = None) -> str:
    code = (prelude + "import numpy as np, cubicbrdf\nfrom cubicbrdf import kernels\n"
            "cubicbrdf.lobe(np.linspace(0, 1, 1 << 22, dtype=np.float32), 25.0, backend='numba')\n"
            "print(kernels.threading_layer())\n")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_THREADING_LAYER"} | (env_extra or {})
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=True).stdout.strip()


@pytest.mark.slow
def test_the_kernels_prefer_threading_layers_whose_idle_workers_sleep():
    # tbb where installed, else numba's workqueue: never OpenMP's spinning workers by default
    import importlib.util

    want = "tbb" if importlib.util.find_spec("tbb") is not None else "workqueue"
    assert kernels.LAYER_PRIORITY.index("omp") == len(kernels.LAYER_PRIORITY) - 1
    assert _layer_in_child("") == want


def test_kernels_called_from_several_python_threads_at_once_under_workqueue():
    # numba's workqueue layer aborts the process on concurrent parallel launches; the kernels hold
    # the GIL, so threads calling them take turns. In a child process: an abort must not kill pytest.
    code = (
        "import numpy as np, cubicbrdf\nfrom concurrent.futures import ThreadPoolExecutor\n"
        "from cubicbrdf import kernels\n"
        "x = np.random.default_rng(0).random(1 << 21, dtype=np.float32)\n"
        "n = np.full(x.shape, 30.0, np.float32)\n"
        "want = cubicbrdf.lobe(x, n, backend='numba')\n"
        "with ThreadPoolExecutor(4) as pool:\n"
        "    got = list(pool.map(lambda _: cubicbrdf.lobe(x, n, backend='numba'), range(16)))\n"
        "assert all(np.array_equal(g, want) for g in got)\n"
        "print(kernels.threading_layer())\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_THREADING_LAYER"}
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip() in ("workqueue", "tbb")


@pytest.mark.slow
def test_a_threading_layer_the_process_chose_is_kept():
    assert _layer_in_child("", {"NUMBA_THREADING_LAYER": "omp"}) == "omp"
    assert _layer_in_child("import numba\nnumba.config.THREADING_LAYER = 'omp'\n") == "omp"
    # a pool the process started before the kernels were loaded keeps its layer (numba's own default)
    code = "import numba\nnumba.get_num_threads()\nprint(numba.threading_layer())\n"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_THREADING_LAYER"}
    numba_default = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                   check=True).stdout.strip()
    assert _layer_in_child("import numba\nnumba.get_num_threads()\n") == numba_default


def test_fork_children_of_a_threaded_process_still_work():
    # GNU OpenMP kills a fork child that reuses its parent's pool; the kernels
    # run serial loops there instead.
    code = (
        "import multiprocessing as mp, numpy as np, cubicbrdf\n"
        "x = np.linspace(0, 1, 1 << 17, dtype=np.float32)\n"
        "def f(_):\n"  # exact takes the threaded loop from 2^15 values
        "    return float(cubicbrdf.lobe(x, 25.0, 'exact', backend='numba').sum())\n"
        "if __name__ == '__main__':\n"
        "    want = f(0)\n"
        "    with mp.get_context('fork').Pool(2) as pool:\n"
        "        assert pool.map(f, range(2)) == [want, want]\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_kernels_are_exposed_on_the_package():
    assert cubicbrdf.kernels is kernels
    assert kernels.BACKENDS == ("auto", "numpy", "numba")


_CACHE_SCRIPT = (
    "import warnings, numpy as np, cubicbrdf\n"
    "x = np.linspace(0, 1, 1 << 17)\n"
    "with warnings.catch_warnings(record=True) as caught:\n"
    "    warnings.simplefilter('always')\n"
    "    for method in ('schlick', 'tail'):\n"
    "        for _ in range(2):\n"
    "            y = cubicbrdf.lobe(x, 25.0, method)\n"
    "            assert np.array_equal(y, cubicbrdf.lobe(x, 25.0, method, backend='numpy')), method\n"
    "for w in caught:\n"
    "    print(w.category.__name__, '|', w.message)\n"
)


def _run_with_cache(cache_dir):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache_dir)}
    run = subprocess.run([sys.executable, "-c", _CACHE_SCRIPT], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return [line for line in run.stdout.splitlines() if line]


@pytest.fixture(scope="module")
def filled_cache(tmp_path_factory):
    """A disk cache filled once by a fresh process (which compiles and warns nothing)."""
    cache = tmp_path_factory.mktemp("numba-cache")
    assert _run_with_cache(cache) == []  # compiles and fills the cache
    return cache


@pytest.fixture
def cache_copy(filled_cache, tmp_path):
    """A private copy of the filled cache, for a test to corrupt."""
    shutil.copytree(filled_cache, tmp_path, dirs_exist_ok=True)
    return tmp_path


@pytest.mark.slow
def test_a_corrupt_disk_cache_recompiles_with_one_warning(cache_copy):
    # Issue 8: truncated .nbc files made every large lobe() call raise EOFError/UnpicklingError.
    files = sorted(cache_copy.rglob("*.nbc"))
    assert len(files) >= 2
    for path in files:
        path.write_bytes(path.read_bytes()[:10])
    lines = _run_with_cache(cache_copy)
    assert len(lines) == 1, lines
    assert lines[0].startswith("KernelCacheWarning |") and "cache" in lines[0], lines
    assert _run_with_cache(cache_copy) == []  # the cache was healed: no warning next time


@pytest.mark.slow
def test_a_corrupt_cache_index_recompiles_with_one_warning(cache_copy):
    for path in sorted(cache_copy.rglob("*.nbi")):
        path.write_bytes(path.read_bytes()[:7])
    lines = _run_with_cache(cache_copy)
    assert len(lines) == 1 and lines[0].startswith("KernelCacheWarning |"), lines
    assert _run_with_cache(cache_copy) == []


MONOMIAL_OVERFLOW = [(np.float32, n) for n in (1e19, 1e20, 1e39, 1e300)] + [
    (np.float64, n) for n in (1e154, 1e155, 1e200, 1e300, 1.7976931348623157e308)
]


@pytest.mark.parametrize("method", model_names(lambda model: "monomial" in model_forms(model)))
@pytest.mark.parametrize("dtype, n", MONOMIAL_OVERFLOW)
def test_monomial_forms_overflow_identically_on_both_backends(method, dtype, n):
    # Issue 12: numpy gave [0, nan], numba [0, 3.4e38] for combined/monomial at n = 1e20 in float32.
    x = np.array([0.0, 0.25, 0.5, 0.999, 1.0], dtype=dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = lobe(x, n, method, backend="numba", form="monomial")
        want = lobe(x, n, method, backend="numpy", form="monomial")
        arr = lobe(x, np.full(x.shape, n), method, backend="numba", form="monomial")
    assert got.dtype == want.dtype == dtype
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(arr, want)
