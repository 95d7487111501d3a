"""The accuracy analysis and ``cubicbrdf analyze``: brute force, convergence, JSON shape, CLI.

The brute-force references below are written here from the published
formulas (Romanyuk et al. 2023, Schlick 1994, ...), in plain numpy on dense grids, so
they share neither the library's lobe code nor its maximiser.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cubicbrdf import lobe
from cubicbrdf.analysis import (
    EPICENTRE_MODELS,
    FLOAT16_MODELS,
    TAIL_BANDS,
    TAIL_MODELS,
    WHOLE_LOBE_MODELS,
    Grid,
    analyze,
    cubic_outside_epicentre,
    epicentre_errors,
    exponents,
    first_n_above,
    float16_errors,
    tail_band_errors,
    whole_lobe_errors,
)
from cubicbrdf.cli import main
from _support import split_variant

SMALL_N = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 25.0])
DENSE = 200_001


# ----------------------------------------------------------------------------- independent formulas
# The float64 oracle lives with the 50-digit one in tests/_reference.py: a new model adds both there.
from _reference import np_paper_cubic as _paper_cubic  # noqa: E402
from _reference import np_reference as reference  # noqa: E402


def brute_max(values, x):
    i = int(np.argmax(values))
    return float(values[i]), float(x[i])


def rel(f, ref):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ref > 0, np.abs(f - ref) / ref, np.where(f == ref, 0.0, np.inf))


def assert_close_to_brute(got, brute, rtol=1e-6, atol=1e-13):
    """The maximiser may only be better (higher) than a dense grid, and not by more than rtol."""
    assert got >= brute - atol, (got, brute)
    assert got <= brute * (1 + rtol) + atol, (got, brute)


# ----------------------------------------------------------------------------- exponents
def test_exponents_integer_and_log_ranges():
    assert np.array_equal(exponents(), np.arange(1.0, 257.0))
    assert np.array_equal(exponents(3, 5), [3.0, 4.0, 5.0])
    n = exponents(1, 1000, n_log=7)
    assert n.size == 7 and n[0] == 1.0 and n[-1] == 1000.0 and np.all(np.diff(n) > 0)
    assert np.allclose(np.diff(np.log(n)), math.log(1000) / 6)
    assert np.array_equal(exponents(2.5, 2.5, n_log=2), [2.5, 2.5])


@pytest.mark.parametrize(
    "args, error, message",
    [
        ((0, 256), ValueError, "n_min must be a finite real number >= 1, got 0.0"),
        ((1, float("nan")), ValueError, "n_max must be a finite real number >= 1, got nan"),
        ((5, 4), ValueError, "n_max must be >= n_min = 5.0, got 4.0"),
        ((1.5, 4), ValueError, "n_min must be an integer unless n_log is given, got 1.5"),
        ((1, 4, 1), ValueError, "n_log must be an integer in [2, 100000], got 1"),
        ((1, 4, 2.0), TypeError, "n_log must be an integer, got 2.0"),
        (("1", 4), TypeError, "n_min must be a real number, got '1'"),
        ((1, 10**6), ValueError, "the number of exponents"),
    ],
)
def test_exponents_errors_name_the_argument(args, error, message):
    with pytest.raises(error, match=message.replace("[", r"\[").replace("(", r"\(")):
        exponents(*args)


def test_grid_and_argument_errors():
    with pytest.raises(ValueError, match="zoom_points must be odd, got 16"):
        Grid(zoom_points=16)
    with pytest.raises(ValueError, match="points must be an integer >= 3, got 2"):
        Grid(points=2)
    with pytest.raises(ValueError, match="widths must be a finite number > 0"):
        Grid(widths=0)
    with pytest.raises(ValueError, match="unknown model 'phong'"):
        epicentre_errors([5], models=["phong"])
    with pytest.raises(TypeError, match="models must be a sequence of model names"):
        whole_lobe_errors([5], models="schlick")
    with pytest.raises(ValueError, match="each band must be"):
        tail_band_errors([5], bands=[(0.5, 0.4)])
    with pytest.raises(ValueError, match="unknown reference 'float64'"):
        float16_errors([5], against="float64")
    with pytest.raises(ValueError, match="n must be a finite real number >= 1, got 0.5"):
        epicentre_errors([0.5, 2])
    with pytest.raises(TypeError, match="grid must be a Grid"):
        analyze(1, 2, grid=1025)


# ----------------------------------------------------------------------------- brute force
@pytest.fixture(scope="module")
def small():
    return {
        "epicentre": epicentre_errors(SMALL_N),
        "bands": tail_band_errors(SMALL_N),
        "whole": whole_lobe_errors(SMALL_N),
        "outside": cubic_outside_epicentre(SMALL_N),
    }


@pytest.mark.parametrize("model", EPICENTRE_MODELS)
def test_epicentre_matches_brute_force(small, model):
    for i, n in enumerate(SMALL_N):
        x = np.linspace(0.5 ** (1 / n), 1.0, DENSE)
        ref, f = reference("exact", x, n), reference(model, x, n)
        assert_close_to_brute(small["epicentre"][model]["abs"].value[i], brute_max(np.abs(f - ref), x)[0])
        assert_close_to_brute(small["epicentre"][model]["rel"].value[i], brute_max(rel(f, ref), x)[0])


def test_maxima_over_n_and_where(small):
    cubic = small["epicentre"]["cubic"]["abs"]
    assert cubic.max == cubic.value.max() and cubic.max_n == 25.0
    assert cubic.value[0] == 0.0 and cubic.value[1] < 1e-15 and cubic.value[2] < 1e-15  # exact at n = 1, 2, 3
    i = 4  # n = 5: the maximum sits where the brute force finds it
    x = np.linspace(0.5 ** (1 / 5), 1.0, DENSE)
    _, where = brute_max(np.abs(reference("cubic", x, 5.0) - x**5), x)
    assert cubic.x[i] == pytest.approx(where, abs=2e-5)
    assert small["epicentre"]["sg"]["abs"].max_n == 1.0  # sg is worst at n = 1 (not x there)


@pytest.mark.parametrize("model", TAIL_MODELS)
def test_tail_bands_on_the_lobe_value_match_brute_force(small, model):
    for band in small["bands"]:
        for i, n in enumerate(SMALL_N):
            # the open band's supremum is approached at its closure: grid the closed band densely
            x = np.linspace(band.lo ** (1 / n), band.hi ** (1 / n), DENSE)
            ref, f = x**n, reference(model, x, n)
            assert_close_to_brute(band.on_lobe[model].value[i], brute_max(rel(f, ref), x)[0])
            assert_close_to_brute(band.absolute[model].value[i], brute_max(np.abs(f - ref), x)[0])


@pytest.mark.parametrize("model", TAIL_MODELS)
def test_tail_bands_on_the_model_value_match_brute_force(small, model):
    x = np.linspace(0.0, 1.0, 2_000_001)
    for i, n in enumerate(SMALL_N):
        f, ref = reference(model, x, n), x**n
        for band in small["bands"]:
            inside = (band.lo < f) & (f < band.hi)
            got = band.on_model[model].value[i]
            if not inside.any():
                assert math.isnan(got)
                continue
            brute = rel(f[inside], ref[inside]).max()
            if np.isinf(brute):
                assert np.isinf(got)
            else:
                # the dense grid only approaches the band's edges, so it may stay a little lower
                assert brute * (1 - 1e-4) - 1e-12 <= got <= brute * (1 + 2e-3) + 1e-12, (model, n, band.lo)


def test_sg_band_on_its_own_value_reaches_zero_cosine(small):
    # sg(0) = e^-n > 0 = 0^n: for n = 1 the band (0.27, 0.37) on sg contains x = 0, where x^n = 0.
    band = next(b for b in small["bands"] if (b.lo, b.hi) == (0.27, 0.37))
    assert np.isinf(band.on_model["sg"].value[0])
    empty = next(b for b in small["bands"] if (b.lo, b.hi) == (0.1, 0.27))
    assert math.isnan(empty.on_model["sg"].value[0])  # sg > 0.27 everywhere at n = 1


@pytest.mark.parametrize("model", WHOLE_LOBE_MODELS)
def test_whole_lobe_matches_brute_force(small, model):
    for i, n in enumerate(SMALL_N):
        x = np.unique(np.concatenate([np.linspace(0, 1, 1_000_001), 1 - np.geomspace(1e-7, 0.2, 20001)]))
        brute = brute_max(np.abs(reference(model, x, n) - x**n), x)[0]
        assert_close_to_brute(small["whole"][model].value[i], brute, rtol=1e-5)


def test_cubic_outside_epicentre_matches_brute_force(small):
    out = small["outside"]
    for i, n in enumerate(SMALL_N):
        x = np.linspace(0.0, 0.5 ** (1 / n), DENSE)
        f, (a, b, c) = _paper_cubic(x, n)
        assert out.min_value[i] == pytest.approx(f.min(), abs=1e-12)
        assert out.max_value[i] == pytest.approx(f.max(), rel=1e-7, abs=1e-12)
        assert out.min_slope[i] == pytest.approx((3 * a * x**2 + 2 * b * x + c).min(), rel=1e-6, abs=1e-9)
        behind = np.linspace(-1, -1e-9, DENSE)
        assert out.behind_max[i] == pytest.approx(_paper_cubic(behind, n)[0].max(), rel=1e-6, abs=1e-12)
    # integer n: never negative on [0, 1]; from n = 4 on it is not monotone below q, from 8 on above 1.
    assert np.all(out.min_value > -1e-12)
    assert np.array_equal(SMALL_N[out.min_slope < -1e-12], [4.0, 5.0, 6.0, 25.0])
    assert out.max_value[-1] > 22.8


def test_the_cubic_dips_below_zero_only_for_n_between_2_and_3():
    n = np.linspace(1.0, 4.0, 61)
    out = cubic_outside_epicentre(n, grid=Grid(points=257))
    negative = n[out.min_value < -1e-12]
    assert negative.min() > 2.0 and negative.max() < 3.0 and negative.size == 19
    assert out.min_value.min() == pytest.approx(-0.003298, abs=2e-6)


def _float16_cosines():
    return np.frombuffer(np.arange(0, 0x3C01, dtype="<u2").tobytes(), dtype="<f2")


@pytest.mark.parametrize("model", FLOAT16_MODELS)
def test_float16_matches_a_per_n_loop(model):
    n_values = [1.0, 2.0, 7.0, 25.0, 256.0]
    got = float16_errors(n_values, models=[model])[model].value
    method, options = split_variant(model)
    v16 = _float16_cosines()
    for i, n in enumerate(n_values):
        with np.errstate(all="ignore"):
            f16 = lobe(v16, n, method, **options).astype(np.float64)
            f64 = lobe(v16.astype(np.float64), n, method, **options)
        assert got[i] == pytest.approx(np.abs(f16 - f64).max(), rel=1e-9, abs=1e-15)


def test_float16_with_the_cosine_rounded_matches_dense_sampling():
    n_values = [5.0, 25.0]
    got = float16_errors(n_values, models=["exact", "combined"], against="exact")
    x = np.linspace(0.0, 1.0, 4_000_001)
    for model in ("exact", "combined"):
        for i, n in enumerate(n_values):
            with np.errstate(all="ignore"):
                brute = np.abs(lobe(x.astype(np.float16), n, model).astype(np.float64) - x**n).max()
            assert brute - 1e-12 <= got[model].value[i] <= brute * (1 + 1e-3) + 1e-12


def test_float16_overflow_counts_as_infinite():
    got = float16_errors([1000.0], models=["cubic", "combined", "combined:monomial"])
    assert np.isinf(got["cubic"].value[0]) and np.isinf(got["combined:monomial"].value[0])
    assert got["combined"].value[0] < 0.01  # the stable forms stay finite


# ----------------------------------------------------------------------------- convergence
CONVERGENCE_N = np.array([1.0, 2.0, 3.0, 4.0, 7.0, 25.0, 100.0, 256.0, 1000.0])


def _all_maxima(grid):
    values = {}
    for model, curves in epicentre_errors(CONVERGENCE_N, grid=grid).items():
        for measure, curve in curves.items():
            values[("epicentre", model, measure)] = curve.value
    for band in tail_band_errors(CONVERGENCE_N, grid=grid):
        for reading in ("on_lobe", "on_model", "absolute"):
            for model, curve in getattr(band, reading).items():
                values[(band.lo, reading, model)] = curve.value
    for model, curve in whole_lobe_errors(CONVERGENCE_N, grid=grid).items():
        values[("whole", model)] = curve.value
    out = cubic_outside_epicentre(CONVERGENCE_N, grid=grid)
    for name in ("min_value", "max_value", "min_slope", "behind_max"):
        values[("outside", name)] = getattr(out, name)
    return values


def _worst_relative_change(a, b):
    worst = 0.0
    for key in a:
        ok = np.isfinite(b[key]) & (np.abs(b[key]) > 1e-12)  # skip exact zeros, rounding noise and inf
        if ok.any():
            worst = max(worst, float(np.max(np.abs(a[key][ok] - b[key][ok]) / np.abs(b[key][ok]))))
    return worst


def test_maxima_are_converged_to_three_significant_digits():
    default = _all_maxima(Grid())
    finer = _all_maxima(Grid(points=4097, zoom_points=33, zoom_steps=12))
    coarse_refined = _all_maxima(Grid(points=65))
    # 3 significant digits means a relative change below 5e-4; the default is far inside that.
    assert _worst_relative_change(default, finer) < 1e-9
    assert _worst_relative_change(coarse_refined, finer) < 5e-4
    # and the refinement is what does it: the default grid without zooms is not converged
    assert _worst_relative_change(_all_maxima(Grid(zoom_steps=0)), finer) > 1e-4


# ----------------------------------------------------------------------------- the report and its JSON
@pytest.fixture(scope="module")
def report():
    return analyze(1, 6)


def test_json_has_exactly_the_documented_shape(report):
    doc = json.loads(json.dumps(report.to_json(), allow_nan=False))
    assert list(doc) == ["n_min", "n_max", "grid", "epicentre", "schlick_over_cubic_max_abs",
                         "schlick_over_cubic_max_rel", "tail_bands", "whole_lobe", "float16"]
    assert doc["n_min"] == 1 and doc["n_max"] == 6 and isinstance(doc["n_min"], int)
    assert isinstance(doc["grid"], str) and "refined" not in doc["grid"] and "re-gridded" in doc["grid"]
    assert list(doc["epicentre"]) == list(EPICENTRE_MODELS)
    assert {"power_k2", "power_k4", "power_k8"} <= set(doc["epicentre"])
    for entry in doc["epicentre"].values():
        assert list(entry) == ["max_abs", "max_abs_n", "max_rel", "max_rel_n"]
        assert isinstance(entry["max_abs"], float) and isinstance(entry["max_abs_n"], int)
    assert [(b["lo"], b["hi"]) for b in doc["tail_bands"]] == list(TAIL_BANDS)
    for band in doc["tail_bands"]:
        assert list(band) == ["lo", "hi", *TAIL_MODELS]
        for model in TAIL_MODELS:
            assert list(band[model]) == ["max_rel", "max_rel_n"]
    assert list(doc["whole_lobe"]) == list(WHOLE_LOBE_MODELS)
    assert list(doc["float16"]) == list(FLOAT16_MODELS)
    for section in ("whole_lobe", "float16"):
        for entry in doc[section].values():
            assert list(entry) == ["max_abs", "max_abs_n"]
            assert isinstance(entry["max_abs"], float) and isinstance(entry["max_abs_n"], int)


def test_json_numbers_are_the_report_maxima(report):
    doc = report.to_json()
    cubic, schlick = report.epicentre["cubic"], report.epicentre["schlick"]
    assert doc["epicentre"]["cubic"]["max_rel"] == cubic["rel"].max == cubic["rel"].value.max()
    assert doc["schlick_over_cubic_max_abs"] == schlick["abs"].max / cubic["abs"].max
    assert doc["schlick_over_cubic_max_rel"] == schlick["rel"].max / cubic["rel"].max
    # one ratio of two maxima, not a maximum of per-n ratios (those are 0/0 at n = 1, 2, 3)
    assert doc["schlick_over_cubic_max_abs"] != pytest.approx(np.max(schlick["abs"].value[3:] / cubic["abs"].value[3:]))


def test_json_with_log_spaced_n_and_overflow_as_null():
    doc = analyze(1, 1000, n_log=3, grid=Grid(points=129)).to_json()
    assert doc["n_min"] == 1.0 and doc["n_max"] == 1000.0 and "3 log-spaced" in doc["grid"]
    assert doc["float16"]["cubic"]["max_abs"] is None and doc["float16"]["cubic"]["max_abs_n"] == 1000.0
    json.dumps(doc, allow_nan=False)


def test_tail_is_half_of_schlick_stretched_to_the_split_point():
    # g(x) = S(x / q) / 2 and x^n = (x / q)^n / 2: the tail's error is exactly half Schlick's.
    n = np.array([2.0, 5.0, 25.0, 256.0])
    whole = whole_lobe_errors(n, models=["combined", "schlick"])
    assert np.allclose(whole["combined"].value, whole["schlick"].value / 2, rtol=1e-9)


def test_first_n_above():
    curves = epicentre_errors([1, 50, 100, 150], models=["cubic"])["cubic"]
    assert first_n_above(curves["rel"], 0.0067) == 150.0
    assert first_n_above(curves["abs"], 0.0067) is None


# ----------------------------------------------------------------------------- the command line
def test_cli_prints_the_table(capsys):
    assert main(["analyze", "--n-max", "6"]) == 0
    out = capsys.readouterr().out
    for text in ("Epicentre x^n >= 1/2", "Tail bands", "Whole lobe", "float16", "Schlick / cubic",
                 "The paper's claims", "power_k8", "(0.42, 0.5)"):
        assert text in out


@pytest.mark.slow
def test_cli_writes_json_and_figures(tmp_path, capsys):
    target, figures = tmp_path / "accuracy.json", tmp_path / "figs"  # figs is created, a JSON folder must exist
    assert main(["analyze", "--n-max", "4", "--json", str(target), "--figures", str(figures)]) == 0
    captured = capsys.readouterr()
    assert captured.out == ""  # with --json the table is not printed
    assert str(target) in captured.err
    assert json.loads(target.read_text()) == json.loads(json.dumps(analyze(1, 4).to_json()))
    names = sorted(p.name for p in figures.iterdir())
    assert len(names) == 18 and all(p.stat().st_size > 0 for p in figures.iterdir())
    assert [p.name for p in tmp_path.rglob("*.part")] == []


def test_cli_log_spaced(capsys):
    assert main(["analyze", "--n-min", "2", "--n-max", "3", "--n-log", "5"]) == 0
    assert "5 log-spaced exponents" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--n-min", "0"], "n_min must be a finite real number >= 1, got 0.0"),
        (["--n-min", "1.5"], "n_min must be an integer unless n_log is given, got 1.5"),
        (["--n-max", "0.5"], "n_max must be a finite real number >= 1, got 0.5"),
        (["--n-min", "9", "--n-max", "4"], "n_max must be >= n_min = 9.0, got 4.0"),
        (["--n-log", "1"], "n_log must be an integer in [2, 100000], got 1"),
        (["--n-log", "two"], "invalid integer: 'two'"),
        (["--n-max", "lots"], "invalid number: 'lots'"),
    ],
)
def test_cli_bad_values_exit_2(argv, message, capsys):
    assert main(["analyze", *argv]) == 2
    assert message in capsys.readouterr().err


def test_cli_bad_paths_exit_2_before_computing(tmp_path, capsys):
    assert main(["analyze", "--n-max", "2", "--json", str(tmp_path)]) == 2
    assert "--json" in (err := capsys.readouterr().err) and "is a directory" in err
    afile = tmp_path / "file"
    afile.write_text("x")
    assert main(["analyze", "--n-max", "2", "--figures", str(afile)]) == 2
    assert "--figures" in (err := capsys.readouterr().err) and "must name a directory" in err


def test_cli_failure_leaves_no_partial_files(tmp_path, monkeypatch, capsys):
    import cubicbrdf.plotting as plotting

    def broken(report):
        raise OSError("disk full (simulated)")

    first = next(iter(plotting.FIGURES.items()))
    monkeypatch.setattr(plotting, "FIGURES", dict([first, ("broken", broken)]))
    target, figures = tmp_path / "accuracy.json", tmp_path / "figs"
    assert main(["analyze", "--n-max", "2", "--json", str(target), "--figures", str(figures)]) == 1
    assert "disk full (simulated)" in capsys.readouterr().err
    assert not target.exists()
    assert not figures.exists()  # the first figure was staged, never moved into place; the folder made for it went too
