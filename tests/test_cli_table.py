"""Table-driven checks of every subcommand against bad input (the reliability issue's CLI suite).

Each row is one command line and what it must get: the exit code (2 for an
invalid argument, 1 for a failure while running), one line on stderr that
contains the given words (the option and the bad value), and nothing written
or removed: every file in the folder before the run is byte-identical after
it and no temporary file is left. A second part feeds random text to the
number and size options (hypothesis).
"""

from __future__ import annotations

import os
import string

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cubicbrdf.cli import main

# Files present in the folder before every run: outputs a failed command must not touch.
OLD_FILES = {"old.png": b"OLD PNG", "old.csv": b"OLD CSV", "old.json": b"{}", "old.npy": b"OLD NPY",
             "old-exact.npy": b"OLD EXACT", "old.gif": b"OLD GIF", "old.glsl": b"OLD GLSL", "scene.toml": b"",
             "seeded.toml": b"""[camera]
eye = [0, 0, 5]
target = [0, 0, 0]
[[objects]]
shape = "sphere"
center = [0, 0, 0]
radius = 1
exponent_map = { pattern = "stripes", seed = 3 }
"""}

SCENE_OK = """[camera]
eye = [0, 0, 5]
target = [0, 0, 0]
[[objects]]
shape = "sphere"
center = [0, 0, 0]
radius = 1
"""

RENDER = ["render", "--backend", "cpu", "--scene", "spheres", "--size", "16x16"]

# (argv with {d} for the folder, exit code, words stderr must contain)
CASES = [
    # eval: numbers
    (["eval", "--n", "0", "0.5"], 2, ["n must be", "0"]),
    (["eval", "--n", "-3", "0.5"], 2, ["n must be", "-3"]),
    (["eval", "--n", "nan", "0.5"], 2, ["n must be", "nan"]),
    (["eval", "--n", "inf", "0.5"], 2, ["n must be", "inf"]),
    (["eval", "--n", "1e400", "0.5"], 2, ["n must be", "inf"]),
    (["eval", "--n", "five", "0.5"], 2, ["--n", "'five'"]),
    (["eval", "--n", "", "0.5"], 2, ["--n", "''"]),
    (["eval", "--n", "5", "abc"], 2, ["X", "'abc'"]),
    (["eval", "--n", "5", "--method", "phong", "0.5"], 2, ["--method", "'phong'"]),
    (["eval", "--n", "5", "--method", "combined:", "0.5"], 2, ["--method", "'combined:'"]),
    (["eval", "--n", "5", "--method", "exact:monomial", "0.5"], 2, ["--method", "'exact:monomial'"]),
    (["eval", "--n", "5", "--method", "power_k", "--k", "0", "0.5"], 2, ["k", "0"]),
    (["eval", "--n", "5", "--method", "power_k", "--k", "nan", "0.5"], 2, ["k", "nan"]),
    (["eval", "--n", "5", "--k", "2", "0.5"], 2, ["unexpected keyword option", "k"]),
    (["eval", "--n", "5", "--dtype", "float16", "0.5"], 2, ["--dtype", "'float16'"]),
    (["eval", "0.5"], 2, ["--n"]),
    # table: numbers, paths, contradictions
    (["table", "--n-max", "0"], 2, ["--n-max", "0"]),
    (["table", "--n-max", "-5"], 2, ["--n-max", "-5"]),
    (["table", "--n-max", "2.5"], 2, ["--n-max", "'2.5'"]),
    (["table", "--n-max", "100000000000"], 2, ["--n-max", "100000000000"]),
    (["table", "-o", "{d}/old.csv", "--format", "json"], 2, ["--format json", "old.csv"]),
    (["table", "-o", "{d}/old.json", "--format", "npy"], 2, ["--format npy", "old.json"]),
    (["table", "-o", "{d}/t.xyz"], 2, ["-o", "t.xyz"]),
    (["table", "-o", "{d}"], 2, ["-o", "is a directory"]),
    (["table", "-o", "{d}/missing/t.csv"], 2, ["-o", "missing", "does not exist"]),
    (["table", "-o", "/proc/t.csv"], 2, ["-o", "/proc/t.csv", "cannot write"]),
    (["table", "--format", "npy"], 2, ["--format npy", "-o"]),
    (["table", "-o", "{d}/fifo.csv"], 2, ["-o", "fifo.csv", "FIFO"]),
    # export
    (["export", "--model", "nope", "--format", "glsl", "-o", "{d}/old.glsl"], 2, ["--model 'nope'"]),
    (["export", "--model", "", "--format", "threejs"], 2, ["--model ''", "unknown method"]),
    (["export", "--format", "pdf"], 2, ["--format", "'pdf'"]),
    (["export", "--format", "glsl", "--table", "--no-table"], 2, ["--no-table", "--table"]),
    (["export", "--format", "glsl", "-o", "{d}/missing/x.glsl"], 2, ["-o", "does not exist"]),
    (["export", "--format", "glsl", "-o", "/sys/x.glsl"], 2, ["-o", "/sys/x.glsl"]),
    (["export", "--format", "glsl", "--cosine", "phong", "-o", "{d}/old.glsl"], 2, ["--cosine phong", "--shader"]),
    (["export", "--format", "javascript", "--cosine", "blinn"], 2, ["--cosine blinn", "--shader"]),  # was ignored
    (["export", "--format", "glsl", "--model", "exact", "--table"], 2, ["'exact'", "no coefficient table", "--table"]),
    (["export", "--format", "hlsl", "--shader", "--model", "poly8", "--table"], 2, ["'poly8'", "--table"]),  # was ignored
    (["export", "--format", "json", "--model", "poly8"], 2, ["'json'", "'poly8' has none"]),  # was cubic/tail labelled poly8
    # explore --bench: never blocks on a FIFO nor reads a device (it did: hung, or filled memory)
    (["explore", "--bench", "{d}/fifo.csv", "--export", "{d}/site"], 2, ["--bench", "fifo.csv", "not a regular file"]),
    (["explore", "--bench", "/dev/zero", "--export", "{d}/site"], 2, ["--bench", "/dev/zero", "not a regular file"]),
    (["explore", "--bench", "{d}", "--export", "{d}/site"], 2, ["--bench", "is a directory"]),
    (["explore", "--export", "{d}/old.png/site"], 2, ["--export", "old.png' is not a directory"]),  # was "does not exist"
    # analyze
    (["analyze", "--n-min", "0"], 2, ["n_min", "0"]),
    (["analyze", "--n-min", "nan"], 2, ["n_min", "nan"]),
    (["analyze", "--n-min", "10", "--n-max", "5"], 2, ["n_max", "5"]),
    (["analyze", "--n-max", "1e400"], 2, ["n_max", "inf"]),
    (["analyze", "--n-log", "0"], 2, ["n_log", "0"]),
    (["analyze", "--n-log", "2.5"], 2, ["--n-log", "'2.5'"]),
    (["analyze", "--n-max", "3", "--json", "{d}"], 2, ["--json", "is a directory"]),
    (["analyze", "--n-max", "3", "--json", "/proc/a.json"], 2, ["--json", "/proc/a.json"]),
    (["analyze", "--n-max", "3", "--figures", "{d}/old.png"], 2, ["--figures", "old.png", "directory"]),
    # bench
    (["bench", "--size", "0"], 2, ["--size", "0"]),
    (["bench", "--size", "1e3"], 2, ["--size", "'1e3'"]),
    (["bench", "--size", str(2**29)], 2, ["--size", str(2**29)]),
    (["bench", "--only", "cuda"], 2, ["--only", "'cuda'"]),  # gpu is a part; cuda is not
    (["bench", "--models", "combined,phong"], 2, ["--models", "'phong'"]),
    (["bench", "--only", "cpu", "--json", "{d}"], 2, ["--json", "is a directory"]),
    # options the asked parts do not read were ignored
    (["bench", "--only", "gl", "--size", "100"], 2, ["--size", "--only gl"]),
    (["bench", "--only", "mesh", "--reps", "5"], 2, ["--reps", "--only mesh"]),
    (["bench", "--only", "busy,mesh", "--models", "combined"], 2, ["--models", "--only busy,mesh"]),
    (["bench", "--only", "cpu", "--json", "{d}/missing/b.json"], 2, ["--json", "does not exist"]),
    # render: numbers and sizes
    ([*RENDER, "--n", "0.5"], 2, ["--n", "0.5"]),
    ([*RENDER, "--n", "nan"], 2, ["--n", "nan"]),
    ([*RENDER, "--n", "1e20"], 2, ["--n", "1e+20"]),
    ([*RENDER, "--size", "0x0"], 2, ["--size", "'0x0'"]),
    ([*RENDER, "--size", "16"], 2, ["--size", "'16'"]),
    ([*RENDER, "--size", "-5x5"], 2, ["--size", "expected one argument"]),  # --size=-5x5 passes the text
    ([*RENDER, "--size", "99999x1"], 2, ["--size", "'99999x1'"]),
    ([*RENDER, "--frames", "0", "-o", "{d}/t.gif"], 2, ["--frames", "0"]),
    ([*RENDER, "--frames", "4000", "-o", "{d}/t.gif"], 2, ["--frames", "4000"]),
    ([*RENDER, "--frames", "2.5"], 2, ["--frames", "'2.5'"]),
    ([*RENDER, "--frames", "2", "--fps", "1e-300", "-o", "{d}/t.gif"], 2, ["--fps", "1e-300"]),
    ([*RENDER, "--frames", "2", "--fps", "inf", "-o", "{d}/t.gif"], 2, ["--fps", "inf"]),
    ([*RENDER, "--samples", "3"], 2, ["--samples", "3"]),
    ([*RENDER, "--samples", "0"], 2, ["--samples", "0"]),
    ([*RENDER, "--exposure", "nan"], 2, ["--exposure", "nan"]),
    ([*RENDER, "--exposure", "1e9"], 2, ["--exposure", "1000000000"]),
    ([*RENDER, "--benchmark", "1"], 2, ["--benchmark", "1"]),
    ([*RENDER, "--models", "exact,,combined"], 2, ["--models", "empty name"]),
    ([*RENDER, "--models", "exact,phong"], 2, ["--models", "'phong'"]),
    ([*RENDER, "--models", "combined:nope"], 2, ["--models", "'combined:nope'"]),
    ([*RENDER, "--tonemap", "filmic"], 2, ["--tonemap", "'filmic'"]),
    ([*RENDER, "--backend", "vulkan"], 2, ["--backend", "'vulkan'"]),
    # render: paths and contradictions
    ([*RENDER, "-o", "{d}/x.jpg"], 2, ["-o", "x.jpg", ".png"]),
    ([*RENDER, "-o", "{d}"], 2, ["-o", "must end in .png"]),
    ([*RENDER, "-o", "{d}/missing/x.png"], 2, ["-o", "does not exist"]),
    ([*RENDER, "-o", "/proc/x.png"], 2, ["-o", "/proc/x.png"]),
    ([*RENDER, "-o", "{d}/fifo.csv"], 2, ["-o", "fifo.csv"]),
    ([*RENDER, "-o", "{d}/old.png", "--metrics", "/proc/m.json"], 2, ["--metrics", "/proc/m.json"]),
    ([*RENDER, "-o", "{d}/old.png", "--metrics", "{d}/m.txt"], 2, ["--metrics", "m.txt", ".json"]),
    ([*RENDER, "-o", "{d}/old.png", "--float-out", "/sys/f.npy"], 2, ["--float-out", "/sys/f"]),
    ([*RENDER, "-o", "{d}/old.png", "--float-out", "{d}/f.tiff"], 2, ["--float-out", "f.tiff"]),
    ([*RENDER, "-o", "{d}/old.png", "--float-out", "{d}/old.png"], 2, ["--float-out", "old.png", ".npy or .exr"]),
    ([*RENDER, "--models", "exact,combined", "-o", "{d}/old.png", "--float-out", "{d}/old.npy",
      "--metrics", "{d}/old-exact.npy"], 2, ["--metrics", "old-exact.npy", ".json"]),
    ([*RENDER, "--frames", "2", "-o", "{d}/old.png"], 2, ["--frames", "old.png", ".gif"]),
    ([*RENDER, "--frames", "2", "-o", "{d}/t.gif", "--metrics", "{d}/m.json"], 2, ["--metrics", "--frames"]),
    ([*RENDER, "--fps", "10"], 2, ["--fps", "--frames"]),
    ([*RENDER, "--frames", "2", "--benchmark", "3", "-o", "{d}/t.gif"], 2, ["--benchmark", "--frames"]),
    ([*RENDER, "--benchmark", "100000"], 2, ["--benchmark", "100000"]),
    # render: scene files
    (["render", "--scene", "{d}/none.toml"], 2, ["none.toml"]),
    (["render", "--scene", "{d}/scene.toml", "-o", "{d}/old.png"], 2, ["scene.toml"]),
    (["render", "--scene", "nosuchscene"], 2, ["'nosuchscene'"]),
    (["render", "--scene", "{d}/fifo.toml"], 2, ["fifo.toml", "not a regular file"]),  # never waits for a writer
    (["render", "--scene", "{d}", "-o", "{d}/old.png"], 2, ["unknown scene", "'{d}'"]),
    (["render", "--scene", "{d}/seeded.toml", "-o", "{d}/old.png"], 2,  # once ignored: stripes have no seed
     ["objects[0].exponent_map.seed", "does not apply to pattern 'stripes'", "seed=3"]),
    # render: --samples is the gl backend's MSAA; the cpu and mitsuba backends once ignored it
    ([*RENDER, "--samples", "8", "-o", "{d}/old.png"], 2, ["--samples 8", "--backend cpu"]),
    (["render", "--backend", "mitsuba", "--scene", "spheres", "--samples", "8", "-o", "{d}/old.png"], 2,
     ["--samples 8", "--backend mitsuba", "--spp"]),
    # physical shading of the default scene on the cpu backend: one line, nothing else on stderr
    (["render", "--shading", "physical", "--backend", "cpu", "-o", "{d}/old.png"], 2,
     ["--backend cpu", "analytic spheres only"]),
]


def _ids(case) -> str:
    return " ".join(case[0])[:60]


@pytest.fixture
def folder(tmp_path):
    for name, data in OLD_FILES.items():
        (tmp_path / name).write_bytes(data)
    os.mkfifo(tmp_path / "fifo.csv")
    os.mkfifo(tmp_path / "fifo.toml")
    return tmp_path


def _snapshot(folder) -> dict[str, bytes | str]:
    return {p.name: ("<fifo>" if p.is_fifo() else p.read_bytes()) for p in folder.iterdir()}


@pytest.mark.parametrize("argv, code, words", CASES, ids=[_ids(c) for c in CASES])
def test_bad_command_lines(folder, capsys, monkeypatch, argv, code, words):
    monkeypatch.chdir(folder)  # a command that would write a default output writes it here, and fails the check
    before = _snapshot(folder)
    argv = [a.format(d=folder) for a in argv]
    assert main(argv) == code
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    for word in words:
        assert word.format(d=folder) in lines[0], (word, lines[0])
    assert "Traceback" not in captured.err and ".part" not in captured.err and "PosixPath" not in captured.err
    assert _snapshot(folder) == before


# -- random text into the number and size options ----------------------------------------------------------

_text = st.text(alphabet=string.printable + "∞é", max_size=12)
_fuzz = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@_fuzz
@given(text=_text)
def test_random_n_for_eval_is_a_value_or_exit_2(capsys, text):
    code = main(["eval", "--n", text, "0.5"])
    captured = capsys.readouterr()
    assert code in (0, 2)
    if code == 2:
        assert len(captured.err.splitlines()) == 1 and ("--n" in captured.err or "n must be" in captured.err)
    else:
        assert float(text) >= 1


@_fuzz
@given(size=_text)
def test_random_size_for_render_is_refused_in_one_line(capsys, size):
    # -o names a place that cannot be written, so no accepted size renders anything
    code = main(["render", "--backend", "cpu", "--scene", "spheres", "--size", size, "-o", "/proc/x.png"])
    captured = capsys.readouterr()
    assert code == 2 and len(captured.err.splitlines()) == 1
    assert "--size" in captured.err or "-o '/proc/x.png'" in captured.err
