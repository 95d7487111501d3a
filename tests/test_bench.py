"""The benchmark harness: a smoke run of ``bench --quick`` on a tiny size and its JSON schema.

Speed itself is never asserted here (shared, noisy machines): docs/performance.md
reports the measured figures.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from cubicbrdf.bench import BenchConfig, frame_cosines, frame_scene, median_time
from cubicbrdf.cli import main
from cubicbrdf.lobes import variants


SMOKE_MODELS = ("combined", "exp2poly")


@pytest.mark.slow
def test_bench_quick_smoke(tmp_path, capsys, gl_context):
    out = tmp_path / "bench.json"
    # every part, end to end, for a model with forms and a fitted one (exact always): each part's code is
    # one loop over the models, and every model's kernels, shaders and bench shaders have their own tests
    assert main(["bench", "--quick", "--size", "4096", "--archs", "gfx1100", "--models", ",".join(SMOKE_MODELS),
                 "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert {"machine", "cpu", "cpu_frame_x", "gl", "frame", "gpu_isa"} <= set(doc)
    models = ["exact", *SMOKE_MODELS]
    assert list(doc["cpu"]) == ["np.power", "copy", *models]
    _check_isa(doc["gpu_isa"], ("gfx1100",), [m for m in variants() if m.partition(":")[0] in SMOKE_MODELS], "16")
    assert {"cpu", "cores", "numpy"} <= set(doc["machine"]) and "renderer" in doc["machine"]["gl"]
    for part in ("cpu", "cpu_frame_x"):
        assert doc[part]["np.power"] > 0 and doc[part]["copy"] > 0
        for method in models:
            assert {"numpy", "numba", "numba_1thread", "auto"} <= set(doc[part][method])
            assert all(v > 0 for v in doc[part][method].values())
    for method in models:
        assert np.isfinite(doc["gl"][method]["marginal_ms"])
        assert np.isfinite(doc["gl"][method]["uniform_marginal_ms"])
        assert set(doc["frame"][method]) == {"1", "16"} and all(v > 0 for v in doc["frame"][method].values())
    _check_varying_n(doc, models, ("1", "4"))
    assert {"omp", "library", "library_1thread", "size"} == set(doc["cpu_busy_neighbour"])
    text = capsys.readouterr().out
    assert "auto/np.power" in text and "marginal" in text and "lights" in text
    assert "n per pixel" in text and "n per value" in text and "busy-loop" in text
    assert not list(tmp_path.glob("*.part*"))


def _check_isa(isa, archs, models, count):
    """The schema of gpu_isa: {arch: {model: {variant: {"lights": {count: {counts, vgprs, latency,
    inverse_throughput, marginal, ratio_to_pow}}}}}}."""
    assert list(isa) == list(archs)
    for arch in archs:
        table = isa[arch]
        assert set(table) == {"exact", *models, "baseline", "target"}
        nvidia = table["target"]["vendor"] == "NVIDIA"
        classes = {"fp32", "mufu", "division", "memory", "call", "other", "total"} if nvidia else {
            "valu", "transcendental", "salu", "memory", "other", "total"}
        for model in ("exact", *models):
            variants_here = {"uniform", "per_fragment"} if ":" not in model or not nvidia else {"uniform"}
            assert set(table[model]) == variants_here, (arch, model)
            for variant in variants_here:
                entry = table[model][variant]["lights"][count]
                assert {"counts", "vgprs", "latency", "inverse_throughput", "marginal", "ratio_to_pow"} <= set(entry)
                assert set(entry["counts"]) == set(entry["marginal"]["counts"]) == classes
                assert sum(v for k, v in entry["counts"].items() if k != "total") == entry["counts"]["total"]
                assert (entry["vgprs"] is None) == nvidia and (entry["latency"] is None) == nvidia
                assert entry["ratio_to_pow"] is None or entry["ratio_to_pow"] > 0
            assert table["exact"]["uniform"]["lights"][count]["ratio_to_pow"] == 1.0


def test_bench_isa_json_schema(tmp_path, capsys, monkeypatch, tmp_path_factory):
    from cubicbrdf.bench import isa

    cache = tmp_path_factory.mktemp("isa_helper")
    monkeypatch.setattr(isa, "default_cache_dir", lambda: cache)
    out = tmp_path / "isa.json"
    argv = ["bench", "--quick", "--only", "isa", "--archs", "gfx1100,sm_90", "--models", "poly8", "--json", str(out)]
    assert main(argv) == 0
    doc = json.loads(out.read_text())
    _check_isa(doc["gpu_isa"], ("gfx1100", "sm_90"), ["poly8"], "16")
    assert "compute" in doc["gpu_isa"]["gfx1100"]["poly8"]["uniform"]["lights"]["16"]
    text = capsys.readouterr().out
    assert "gfx1100 (Null hardware (RADV GFX1100))" in text and "sm_90 (PTX, not SASS)" in text
    assert main(["bench", "--only", "isa", "--archs", "gfx1200"]) == 2
    assert "--archs takes names of gfx900, gfx1030, gfx1100, sm_89, sm_90, got 'gfx1200'" in capsys.readouterr().err
    assert main(["bench", "--only", "cpu", "--archs", "gfx900"]) == 2
    assert "--archs is read by the parts isa" in capsys.readouterr().err


def _check_varying_n(doc, methods, counts):
    """The schema of gl_per_fragment_n ({model: {"lights": {count: {marginal_ms, ratio_to_pow}}}}) and cpu_per_element_n."""
    part = doc["gl_per_fragment_n"]
    assert set(part["baseline_ms"]) == set(counts) and all(v > 0 for v in part["baseline_ms"].values())
    assert part["n_range"] == [1.0, 1e4] and len(part["size"]) == 2
    for method in methods:
        rows = part[method]["lights"]
        assert set(rows) == set(counts), method
        for row in rows.values():
            assert set(row) == {"marginal_ms", "ratio_to_pow", "uniform_n_marginal_ms", "uniform_n_ratio_to_pow"}
            assert np.isfinite(row["marginal_ms"]) and np.isfinite(row["uniform_n_marginal_ms"])
            for key in ("ratio_to_pow", "uniform_n_ratio_to_pow"):  # None: pow's cost not above noise
                assert row[key] is None or np.isfinite(row[key])
    for row in part["exact"]["lights"].values():
        assert row["ratio_to_pow"] == pytest.approx(1.0) if row["marginal_ms"] > 0 else row["ratio_to_pow"] is None
    cpu = doc["cpu_per_element_n"]
    assert cpu["size"] > 0 and cpu["threads"] >= 1 and cpu["np.power_ms"] > 0 and cpu["np.power_float64_n_ms"] > 0
    for method in methods:
        assert set(cpu[method]) == {"numba_ms", "numba_1thread_ms", "speedup_vs_exact", "speedup_vs_exact_1thread"}
        assert all(v > 0 for v in cpu[method].values())


def test_bench_per_fragment_and_per_element_smoke(tmp_path, capsys, gl_context):
    # the exponent-per-pixel parts alone, tiny: a shader per model and light count, compiled and timed
    out = tmp_path / "bench.json"
    args = ["bench", "--quick", "--size", "4096", "--reps", "2", "--only", "per_fragment,per_element",
            "--models", "combined,poly8"]
    assert main([*args, "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert {"gl_per_fragment_n", "cpu_per_element_n"} <= set(doc) and "gl" not in doc and "cpu" not in doc
    _check_varying_n(doc, ("exact", "combined", "poly8"), ("1", "4"))
    assert "power_k" not in doc["gl_per_fragment_n"]


def test_per_fragment_shaders_read_n_from_a_noise_texture():
    from cubicbrdf.bench.gloss import gloss_noise
    from cubicbrdf.bench.per_fragment import from_n_shader, per_fragment_source

    n = gloss_noise((64, 64))
    assert n.min() >= 1 and n.max() <= 1e4 and np.mean(np.abs(np.diff(np.log(n), axis=1))) > 1  # neighbours differ
    assert np.array_equal(n, gloss_noise((64, 64)))  # seeded
    library, declarations, prologue = from_n_shader("power_k")
    assert "const float k = 4.0;" in declarations and "cubicbrdf_power_k_from_n(n, k)" in prologue
    src = per_fragment_source(library, declarations, prologue, "cubicbrdf_power_k(x, c)", 16)
    assert "texelFetch(u_n" in src and "i < 16" in src and "${" not in src


@pytest.mark.slow
def test_busy_neighbour_bench_smoke():
    from cubicbrdf.bench import bench_busy_neighbour

    doc = bench_busy_neighbour(size=4096, reps=2, alternations=2)
    assert doc["size"] == 4096
    assert doc["omp"]["layer"] == "omp" and doc["library"]["layer"] in ("tbb", "workqueue")
    assert doc["library_1thread"]["threads"] == 1
    for layer in ("omp", "library", "library_1thread"):
        row = doc[layer]
        assert set(row["quiet_ms"]) == set(row["busy_ms"]) == set(row["slowdown"]) == set(row["busy_cpu_ms"]) == {
            "combined", "combined_per_element_n", "exact_per_element_n"}
        assert all(v > 0 for v in row["busy_ms"].values())


def test_bench_rejects_bad_arguments(capsys):
    assert main(["bench", "--size", "0"]) == 2
    assert "--size must be in [1, 2**28], got 0" in capsys.readouterr().err
    assert main(["bench", "--reps", "0"]) == 2
    assert "--reps must be in [1, 1000], got 0" in capsys.readouterr().err
    assert main(["bench", "--reps", "many"]) == 2
    assert "invalid repetition count: 'many'" in capsys.readouterr().err
    assert main(["bench", "--quick", "--only", "cuda"]) == 2
    err = capsys.readouterr().err
    assert "--only takes cpu, gl, frame, mesh" in err and "per_fragment, per_element, busy" in err and "got 'cuda'" in err


def test_config_validation():
    with pytest.raises(ValueError, match="reps must be >= 1"):
        BenchConfig(reps=0)
    assert BenchConfig.quick().size == 2**20


def test_frame_inputs_are_cosines_of_a_real_frame(gl_context):
    from cubicbrdf.render.gl import Renderer

    with Renderer(gl_context) as renderer:
        x = frame_cosines(renderer, (160, 90), 10_000)
    assert x.dtype == np.float32 and x.shape == (10_000,)
    assert 0 < x.min() and x.max() <= 1 and 0.1 < float(np.median(x)) < 0.95
    scene = frame_scene("combined", 16)
    assert len(scene.lights) == 16 and {o.material.model for o in scene.objects} == {"combined"}


@pytest.mark.parametrize("durations", [[5.0, 1.0, 40.0, 2.0, 3.0], [4.0, 1.0, 30.0, 2.0]], ids=["odd", "even"])
def test_median_time_takes_the_median(monkeypatch, durations):
    # A fake clock: the k-th timed call takes durations[k] seconds, warm-up calls read no clock.
    import cubicbrdf.bench.timing as timing

    calls, reads = [], []
    now = [100.0]

    def fn():
        calls.append(1)
        if len(calls) > 2:  # after the two warm-up calls, each call advances the clock
            now[0] += durations[len(calls) - 3]

    def perf_counter():
        reads.append(now[0])
        return now[0]

    monkeypatch.setattr(timing, "time", SimpleNamespace(perf_counter=perf_counter))  # the bench's clock only
    got = median_time(fn, reps=len(durations), warmup=2)
    assert len(calls) == len(durations) + 2
    assert len(reads) == 2 * len(durations)  # the warm-up calls are not timed
    assert got == pytest.approx(float(np.median(durations)), rel=1e-12)
    assert got != pytest.approx(float(np.mean(durations)))  # the median, not the mean of outliers


def test_mesh_load_bench_smoke(tmp_path, gl_context):
    from cubicbrdf.bench import bench_mesh_load
    from cubicbrdf.render.gl import Renderer

    doc = bench_mesh_load([2000], directory=tmp_path)
    row = doc["2000"]
    assert row["triangles"] > 1500 and row["load_s"] > 0 and row["prepare_s"] >= 0 and "first_frame_s" not in row
    with Renderer(gl_context) as renderer:
        assert bench_mesh_load([500], renderer=renderer, frame_size=(32, 18))["500"]["first_frame_s"] > 0
    assert list(tmp_path.iterdir()) == []  # the generated files are removed


@pytest.mark.parametrize(("argv", "expected"), [([], None), (["--reps", "9"], 9)])
def test_bench_frame_takes_the_reps_given(monkeypatch, capsys, gl_context, argv, expected):
    # --only frame --reps 9: nine frames a figure (it was capped at 3 and --reps dropped); without --reps the cap stays
    import cubicbrdf.bench as bench

    seen = []
    monkeypatch.setattr(bench, "bench_frame", lambda renderer, config, reps=None: seen.append(reps) or {"exact": {"1": 1.0}})
    assert main(["bench", "--quick", "--only", "frame", "--models", "exact", *argv]) == 0
    assert seen == [expected]


def test_without_gl_the_skipped_parts_are_named(monkeypatch, capsys):
    # no GL: the line named gl and frame even when per_fragment was the GL part asked (and skipped)
    import cubicbrdf.render.gl as gl
    from cubicbrdf.render.context import GLUnavailableError

    def no_gl(*args, **kwargs):
        raise GLUnavailableError("no EGL here (test)")

    monkeypatch.setattr(gl, "Renderer", no_gl)
    argv = ["bench", "--quick", "--only", "per_fragment,per_element", "--size", "1024", "--reps", "1", "--models", "combined"]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "no GL (no EGL here (test)); skipping per_fragment\n" in err


@pytest.mark.parametrize(("call", "error", "message"), [
    (lambda: BenchConfig(methods=("exact", "nope")), ValueError, "unknown method 'nope'"),  # was accepted
    (lambda: __import__("cubicbrdf.bench").bench.gloss_noise(4, n_range=(0, 5)),
     ValueError, "n_range must be"),  # was numpy's OverflowError after a divide-by-zero warning
    (lambda: __import__("cubicbrdf.bench").bench.gloss_noise(4, n_range=(10, 5)),
     ValueError, r"1 <= lo <= hi, got \(10, 5\)"),
    (lambda: __import__("cubicbrdf.bench").bench.bench_busy_neighbour(size=0),
     ValueError, "size must be >= 1"),  # ran, on zero values
    (lambda: __import__("cubicbrdf.bench").bench.bench_busy_neighbour(reps=0),
     ValueError, "reps must be >= 1"),  # ran one round a child
    (lambda: __import__("cubicbrdf.bench").bench.bench_busy_neighbour(variants=("nope",)),
     ValueError, "unknown variant 'nope'"),  # was KeyError after the busy process started
])
def test_bench_library_refuses_bad_arguments_up_front(call, error, message):
    with pytest.raises(error, match=message):
        call()
