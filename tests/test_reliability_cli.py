"""Regression tests for the command-line defects of the reliability issue (one test per defect).

Each failed on the commit before its fix. Files are only ever created under
the test's temporary folder (links and FIFOs too); /proc and /sys are only
named as places that cannot be written.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cubicbrdf.cli import main

CPU_RENDER = ["render", "--backend", "cpu", "--scene", "spheres", "--size", "24x16"]


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def no_backend(monkeypatch):
    """Fail the test if anything is rendered (checks that refusals come before rendering)."""
    from cubicbrdf.cli import render as cli_render

    def refuse(*args, **kwargs):
        raise AssertionError("rendered before the bad argument was refused")

    monkeypatch.setattr(cli_render, "_open_backend", refuse)


# -- 1. a failed render leaves the user's existing outputs as they were ---------------------------------------


@pytest.mark.parametrize("option, bad", [("--metrics", "/proc/m.json"), ("--float-out", "/sys/f.npy")])
def test_unwritable_second_output_keeps_the_old_png(tmp_path, capsys, monkeypatch, option, bad):
    old = tmp_path / "k.png"
    old.write_bytes(b"OLD")
    no_backend(monkeypatch)
    assert main([*CPU_RENDER, "--models", "exact,combined", "-o", str(old), option, bad]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err and bad[:5] in err and ".part" not in err
    assert old.read_bytes() == b"OLD" and listing(tmp_path) == ["k.png"]


def test_failure_while_writing_restores_every_old_file(tmp_path, capsys, monkeypatch):
    from cubicbrdf.cli import render as cli_render

    olds = {"k.png": b"OLD PNG", "f-exact.npy": b"OLD EXACT", "f-combined.npy": b"OLD COMBINED", "m.json": b"{}"}
    for name, data in olds.items():
        (tmp_path / name).write_bytes(data)

    def broken(doc):
        def write(tmp):
            raise OSError(28, "No space left on device")
        return write

    monkeypatch.setattr(cli_render, "_json_writer", broken)
    argv = [*CPU_RENDER, "--models", "exact,combined", "-o", str(tmp_path / "k.png"),
            "--float-out", str(tmp_path / "f.npy"), "--metrics", str(tmp_path / "m.json")]
    assert main(argv) == 1
    assert "No space left" in capsys.readouterr().err
    assert {name: (tmp_path / name).read_bytes() for name in olds} == olds
    assert listing(tmp_path) == sorted(olds)


def test_interrupt_while_writing_floats_restores_every_old_file(tmp_path, capsys, monkeypatch):
    from cubicbrdf.cli import render as cli_render

    olds = {"k.png": b"OLD PNG", "f-exact.npy": b"OLD EXACT"}
    for name, data in olds.items():
        (tmp_path / name).write_bytes(data)
    real = cli_render._float_writer
    calls = []

    def interrupted(path, linear):
        calls.append(path)
        if len(calls) == 2:  # the second float file: Ctrl-C in the middle of the outputs
            def write(tmp):
                Path(tmp).write_bytes(b"half")
                raise KeyboardInterrupt
            return write
        return real(path, linear)

    monkeypatch.setattr(cli_render, "_float_writer", interrupted)
    argv = [*CPU_RENDER, "--models", "exact,combined", "-o", str(tmp_path / "k.png"), "--float-out", str(tmp_path / "f.npy")]
    assert main(argv) == 130
    assert capsys.readouterr().err == "cubicbrdf: interrupted\n"
    assert {name: (tmp_path / name).read_bytes() for name in olds} == olds
    assert listing(tmp_path) == sorted(olds)


def test_a_failing_rename_puts_back_the_files_already_renamed(tmp_path, monkeypatch):
    from cubicbrdf.cli._outputs import Outputs

    (tmp_path / "a.txt").write_text("old a")
    real_replace = os.replace

    def flaky(src, dst):
        if Path(dst).name == "b.txt":
            raise OSError(5, "Input/output error")
        return real_replace(src, dst)

    with Outputs("t") as out:
        a, b = out.reserve(tmp_path / "a.txt", "--a"), out.reserve(tmp_path / "b.txt", "--b")
        out.write(a, lambda tmp: Path(tmp).write_text("new a"))
        out.write(b, lambda tmp: Path(tmp).write_text("new b"))
        monkeypatch.setattr(os, "replace", flaky)
        with pytest.raises(OSError, match="Input/output error"):
            out.commit()
        monkeypatch.setattr(os, "replace", real_replace)
    assert (tmp_path / "a.txt").read_text() == "old a" and listing(tmp_path) == ["a.txt"]


# -- 4. SIGINT / SIGTERM: one line, exit 130 / 143, nothing lost ---------------------------------------------


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_signal_during_a_turntable(tmp_path, sig, code, word):
    old = tmp_path / "t.gif"
    old.write_bytes(b"OLD GIF")
    proc = subprocess.Popen([sys.executable, "-m", "cubicbrdf", *CPU_RENDER, "--frames", "3600", "-o", str(old)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    try:
        deadline = time.monotonic() + 60
        while not any(".part" in name for name in listing(tmp_path)):  # outputs reserved: rendering begins
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.05)
        time.sleep(0.3)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == code, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == f"cubicbrdf: {word}"
    assert old.read_bytes() == b"OLD GIF" and listing(tmp_path) == ["t.gif"]


# -- 5. analyze on a range where the cubic is exact ----------------------------------------------------------


@pytest.mark.parametrize("argv", [["--n-min", "1", "--n-max", "1"], ["--n-max", "1e17", "--n-log", "2"]])
def test_analyze_degenerate_ranges_give_a_report(tmp_path, capsys, argv):
    target = tmp_path / "a.json"
    assert main(["analyze", *argv, "--json", str(target)]) == 0
    doc = json.loads(target.read_text())
    assert doc["epicentre"]["cubic"]["max_abs"] == 0.0 and doc["schlick_over_cubic_max_abs"] is None
    assert main(["analyze", *argv]) == 0
    assert "Schlick / cubic" in capsys.readouterr().out


def test_schlick_over_cubic_when_the_cubic_is_exact():
    from cubicbrdf.analysis import analyze

    report = analyze(1, 1)
    assert np.isnan(report.schlick_over_cubic("abs"))  # both exact at n = 1
    assert report.to_json()  # no ZeroDivisionError


# -- 6. --samples ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("samples", ["3", "0", "65", "128"])
def test_samples_that_are_not_a_power_of_two_in_range_are_refused(capsys, monkeypatch, samples, tmp_path):
    no_backend(monkeypatch)
    assert main(["render", "--size", "16x16", "--samples", samples, "-o", str(tmp_path / "x.png")]) == 2
    assert f"--samples must be a power of two within 1..64 (1, 2, 4, ...), got {samples}" in capsys.readouterr().err
    assert listing(tmp_path) == []


@pytest.mark.gl
def test_more_samples_than_the_context_offers_are_refused(gl, tmp_path, capsys):
    from cubicbrdf.render.context import supported_samples

    too_many = 2 * supported_samples(gl)
    if too_many > 64:
        pytest.skip(f"this context offers {too_many // 2} samples, the CLI's own limit")
    assert main(["render", "--size", "16x16", "--samples", str(too_many), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert f"--samples {too_many}" in err and f"supports at most {too_many // 2}" in err
    assert listing(tmp_path) == []


@pytest.mark.gl
def test_renderer_refuses_unsupported_samples(gl):
    from cubicbrdf.render.context import supported_samples
    from cubicbrdf.render.gl import Renderer

    with pytest.raises(ValueError, match="power of two"):
        Renderer(gl, samples=3)
    with pytest.raises(ValueError, match=f"supports at most {supported_samples(gl)}"):
        Renderer(gl, samples=2 * supported_samples(gl))


# -- 7. --fps ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("fps, out", [("1e-300", "t.gif"), ("1e300", "t.mp4"), ("nan", "t.gif"), ("0", "t.gif")])
def test_absurd_fps_is_refused_before_rendering(tmp_path, capsys, monkeypatch, fps, out):
    no_backend(monkeypatch)
    assert main([*CPU_RENDER, "--frames", "2", "--fps", fps, "-o", str(tmp_path / out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--fps must be within 0.1..240" in err
    assert listing(tmp_path) == []


# -- 9. huge n -----------------------------------------------------------------------------------------------


def test_huge_n_is_refused_up_front(tmp_path, capsys, monkeypatch):
    no_backend(monkeypatch)
    assert main(["render", "--scene", "spheres", "--models", "exact,cubic", "--n", "1e20", "-o", str(tmp_path / "h.png")]) == 2
    assert "--n must be a finite number within 1..1e+10" in capsys.readouterr().err
    scene = tmp_path / "s.toml"
    scene.write_text('[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n'
                     '[[objects]]\nshape = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n[objects.material]\nn = 1e20\n')
    assert main(["render", "--scene", str(scene), "-o", str(tmp_path / "h.png")]) == 2
    err = capsys.readouterr().err
    assert f"--scene {str(scene)!r}: objects[0]: n = 1e+20 is above the renderers' limit of 1e+10" in err
    assert listing(tmp_path) == ["s.toml"]


@pytest.mark.gl
def test_the_largest_n_renders_finite_images(gl, tmp_path, capsys):
    target = tmp_path / "m.json"
    assert main(["render", "--scene", "spheres", "--models", "exact,cubic,combined:monomial", "--n", "1e10",
                 "--size", "24x16", "-o", str(tmp_path / "h.png"), "--metrics", str(target)]) == 0
    doc = json.loads(target.read_text())
    assert all(np.isfinite(m["max_abs_linear"]) for m in doc["models"].values())


# -- 10. links, FIFOs ------------------------------------------------------------------------------------------


def test_output_through_a_symlink_replaces_its_target(tmp_path, capsys):
    real = tmp_path / "real.csv"
    real.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    assert main(["table", "--n-max", "3", "-o", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text().startswith("n,")
    assert listing(tmp_path) == ["link.csv", "real.csv"]


def test_output_into_a_fifo_is_refused(tmp_path, capsys):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    assert main(["table", "--n-max", "3", "-o", str(fifo)]) == 2
    err = capsys.readouterr().err
    assert "-o" in err and "is a FIFO" in err and "regular files only" in err
    assert fifo.is_fifo() and listing(tmp_path) == ["pipe.csv"]


def test_output_mode_follows_the_umask_and_a_replaced_file_keeps_its_mode(tmp_path, capsys):
    fresh, kept = tmp_path / "fresh.csv", tmp_path / "kept.csv"
    kept.write_text("old")
    kept.chmod(0o640)
    old_mask = os.umask(0o027)
    try:
        assert main(["table", "--n-max", "2", "-o", str(fresh)]) == 0
    finally:
        os.umask(old_mask)
    assert main(["table", "--n-max", "2", "-o", str(kept)]) == 0
    assert (fresh.stat().st_mode & 0o777) == 0o640 and (kept.stat().st_mode & 0o777) == 0o640


# -- smaller ones ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("target", ["/proc/x.png", "/sys/x.png", "/proc/nonexistent-dir/x.png"])
def test_unwritable_output_is_exit_2_before_rendering(capsys, monkeypatch, target):
    no_backend(monkeypatch)
    assert main([*CPU_RENDER, "-o", target]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"-o {target!r}" in err and ".part" not in err


def test_messages_show_no_internal_names(tmp_path, capsys):
    assert main(["table", "-o", "."]) == 2
    err = capsys.readouterr().err
    assert "PosixPath" not in err and "-o '.'" in err


def test_bench_json_into_a_folder_fails_before_the_run(tmp_path, capsys, monkeypatch):
    import cubicbrdf.bench as bench

    monkeypatch.setattr(bench, "bench_cpu", lambda *a, **k: pytest.fail("the bench ran"))
    assert main(["bench", "--quick", "--only", "cpu", "--json", str(tmp_path)]) == 2
    assert "--json" in (err := capsys.readouterr().err) and "is a directory" in err


def test_bench_gl_parts_without_gl_exit_1(capsys, monkeypatch):
    import cubicbrdf.render.gl as gl_module
    from cubicbrdf.render.context import GLUnavailableError

    def no_gl(*args, **kwargs):
        raise GLUnavailableError("found 0 devices (simulated)")

    monkeypatch.setattr(gl_module, "Renderer", no_gl)
    assert main(["bench", "--quick", "--only", "gl,frame"]) == 1
    captured = capsys.readouterr()
    assert "needs OpenGL" in captured.err and captured.out == ""


@pytest.mark.parametrize("argv, message", [
    (["--benchmark", "1000000"], "--benchmark must be within 2..10000"),
    (["--benchmark", "3", "--frames", "2", "-o", "{d}/t.gif"], "does not go with --frames"),
    (["--fps", "10"], "--fps is the frame rate of a turntable; it needs --frames"),
])
def test_render_benchmark_and_fps_contradictions(tmp_path, capsys, monkeypatch, argv, message):
    no_backend(monkeypatch)
    argv = [a.format(d=tmp_path) for a in argv]
    assert main([*CPU_RENDER, *argv]) == 2
    assert message in capsys.readouterr().err


def test_table_format_contradicting_the_name_is_refused(tmp_path, capsys):
    assert main(["table", "-o", str(tmp_path / "t.csv"), "--format", "json"]) == 2
    assert "--format json contradicts -o" in capsys.readouterr().err
    assert listing(tmp_path) == []


def test_eval_takes_negative_numbers_and_variants(capsys):
    assert main(["eval", "--n", "25", "0.5", "-inf", "-1e-3", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split("\t")[1] for line in lines[1:]] == ["0.0", "0.0", "1.0"]
    assert main(["eval", "--method", "combined:monomial", "--n", "25", "0.99"]) == 0
    from cubicbrdf import lobe

    assert float(capsys.readouterr().out.split("\t")[1]) == float(lobe(0.99, 25, "combined", form="monomial"))
    assert main(["eval", "--method", "combined:nope", "--n", "25", "1"]) == 2
    assert "--method 'combined:nope'" in capsys.readouterr().err


# -- found by review: long names, ignored signals, folders made for nothing, trailing slashes --------------


def test_the_longest_names_the_file_system_takes_work(tmp_path, capsys):
    for length in (251, 236):  # 255 bytes with ".csv"; and one replacing an existing file
        target = tmp_path / ("a" * length + ".csv")
        if length == 236:
            target.write_text("old")
        assert main(["table", "--n-max", "2", "-o", str(target)]) == 0, capsys.readouterr().err
        assert target.read_text().startswith("n,")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["a" * 251 + ".csv", "a" * 236 + ".csv"])


def test_an_ignored_sigint_does_not_cancel_the_commit(tmp_path):
    from cubicbrdf.cli._outputs import Outputs

    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with Outputs("t") as out:
            target = out.reserve(tmp_path / "a.txt", "-o")
            out.write(target, lambda tmp: Path(tmp).write_text("new"))
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            os.kill(os.getpid(), signal.SIGINT)  # pending while blocked, as under nohup
            try:
                written = out.commit()
            finally:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    finally:
        signal.signal(signal.SIGINT, old)
    assert [p.name for p in written] == ["a.txt"] and (tmp_path / "a.txt").read_text() == "new"


def test_a_refused_analyze_leaves_no_folder_it_made(tmp_path, capsys):
    figures = tmp_path / "new" / "deep" / "figs"
    assert main(["analyze", "--n-min", "5", "--n-max", "2", "--figures", str(figures)]) == 2
    assert list(tmp_path.iterdir()) == []


def test_a_trailing_slash_is_not_a_file_name(tmp_path, capsys):
    assert main(["table", "--n-max", "2", "--format", "csv", "-o", f"{tmp_path}/t.csv/"]) == 2
    assert "not a file name" in capsys.readouterr().err and list(tmp_path.iterdir()) == []
    assert main([*CPU_RENDER, "-o", f"{tmp_path}/t.png/"]) == 2
    assert list(tmp_path.iterdir()) == []


def test_a_dangling_link_into_a_missing_folder_says_so(tmp_path, capsys):
    link = tmp_path / "dl.csv"
    link.symlink_to(tmp_path / "missing" / "out.csv")
    assert main(["table", "--n-max", "2", "-o", str(link)]) == 2
    assert "is a link to" in capsys.readouterr().err


def test_write_errors_name_the_option_once(tmp_path, capsys, monkeypatch):
    from cubicbrdf.cli import render as cli_render

    def full(image):
        def write(tmp):
            raise OSError(28, "No space left on device")
        return write

    monkeypatch.setattr(cli_render, "_png_writer", full)
    assert main([*CPU_RENDER, "-o", str(tmp_path / "a.png")]) == 1
    err = capsys.readouterr().err
    assert err == f"cubicbrdf render: error: -o {str(tmp_path / 'a.png')!r}: No space left on device\n"


# -- a signal during start-up, while the package imports ------------------------------------------------------


def _catches(pid: int, sig: int) -> bool:
    """Whether process ``pid`` has a handler for ``sig`` (its SigCgt mask in /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (sig - 1) & 1)
    return False


def test_the_command_line_module_imports_nothing_heavy():
    # main() installs its signal handling first; numpy and the registry come after it
    code = "import sys, cubicbrdf.cli; print(sorted(m for m in ('numpy', 'cubicbrdf.lobes', 'argparse') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stderr


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_during_start_up_is_one_line(tmp_path, sig, code, word):
    proc = subprocess.Popen([sys.executable, "-m", "cubicbrdf", "table", "--n-max", "3"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while not _catches(proc.pid, signal.SIGTERM):  # main() has started: the heavy imports are next
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.001)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert (proc.returncode, err, out) == (code, f"cubicbrdf: {word}\n", "")


# -- Ctrl-C / SIGTERM while Mitsuba renders ---------------------------------------------------------------


def _mitsuba_llvm():
    from _support import require

    try:
        import mitsuba  # noqa: F401
    except ImportError as exc:
        require("mitsuba", f"cannot import mitsuba ({exc}); pip install 'cubicbrdf[mitsuba]'")
    if not os.path.exists(os.environ.get("DRJIT_LIBLLVM_PATH", "")):
        require("libLLVM for Dr.Jit", "DRJIT_LIBLLVM_PATH names no file (tests/conftest.py sets it)")


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of process ``pid`` and its threads (/proc/PID/stat)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_while_mitsuba_renders(tmp_path, sig, code, word):
    # Mitsuba wraps the interrupt raised in the plugin in a Dr.Jit RuntimeError (exit 1 once) and logs a coloured
    # notice from its own SIGINT handler
    _mitsuba_llvm()
    old = tmp_path / "k.png"
    old.write_bytes(b"OLD PNG")
    proc = subprocess.Popen([sys.executable, "-m", "cubicbrdf", "render", "--scene", "spheres", "--backend", "mitsuba",
                             "--shading", "physical", "--size", "320x180", "--spp", "4096", "-o", str(old)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    try:
        deadline = time.monotonic() + 120
        # CPU time, not wall time, says how far it got on a busy machine: the first pass of the render starts after
        # about 1.1 s of it and takes 2.3 s more (measured on 2 cores); the whole render takes a minute
        while _cpu_seconds(proc.pid) < 2.5:
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.05)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert (proc.returncode, err, out) == (code, f"cubicbrdf: {word}\n", "")
    assert old.read_bytes() == b"OLD PNG" and listing(tmp_path) == ["k.png"]


# -- explore --export over a previous export, or over the user's own folder ------------------------------------


def test_export_over_edited_files_is_refused_unless_forced(tmp_path, capsys):
    site = tmp_path / "site"
    assert main(["explore", "--export", str(site)]) == 0
    (site / "index.html").write_bytes(b"<!-- my notes -->")
    (site / "config.json").write_bytes(b"{}")
    before = {p: p.read_bytes() for p in site.rglob("*") if p.is_file()}
    capsys.readouterr()
    assert main(["explore", "--export", str(site)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "config.json, index.html" in err and "--force" in err
    assert {p: p.read_bytes() for p in site.rglob("*") if p.is_file()} == before
    assert listing(tmp_path) == ["site"]
    assert main(["explore", "--export", str(site), "--force"]) == 0
    assert "replacing 2 edited file(s)" in capsys.readouterr().err
    assert (site / "index.html").read_bytes() != b"<!-- my notes -->"


@pytest.mark.parametrize("where", [".", "{d}", "{d}/.."])
def test_export_onto_the_working_directory_is_refused(tmp_path, capsys, monkeypatch, where):
    # the working directory held a previous export and the user's files beside nothing else: never replaced
    monkeypatch.chdir(tmp_path)
    assert main(["explore", "--export", "."]) == 2  # even empty: it would be replaced whole
    assert main(["explore", "--export", str(tmp_path / "sub")]) == 0
    monkeypatch.chdir(tmp_path / "sub")
    before = sorted(p.name for p in (tmp_path / "sub").iterdir())
    capsys.readouterr()
    assert main(["explore", "--export", where.format(d=tmp_path / "sub")]) == 2
    assert "current directory" in capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == before and listing(tmp_path) == ["sub"]


def test_a_libllvm_path_that_names_no_file_is_refused_up_front(tmp_path, capsys, monkeypatch):
    # Dr.Jit printed two lines of its own and failed half-way (exit 1)
    _mitsuba_llvm()
    monkeypatch.setenv("DRJIT_LIBLLVM_PATH", str(tmp_path / "nolib.so"))
    no_backend(monkeypatch)
    out = tmp_path / "k.png"
    assert main(["render", "--scene", "spheres", "--backend", "mitsuba", "--size", "8x8", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "DRJIT_LIBLLVM_PATH" in err and "nolib.so" in err and listing(tmp_path) == []


def test_export_into_the_folder_of_its_own_bench_file_is_refused(tmp_path, capsys):
    site = tmp_path / "site"
    site.mkdir()
    bench = site / "bench.json"
    bench.write_bytes((Path(__file__).parent.parent / "docs" / "figures" / "bench.json").read_bytes())
    before = bench.read_bytes()
    assert main(["explore", "--export", str(site), "--bench", str(bench)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--bench" in err and "bench.json" in err and "an input of this command" in err
    assert bench.read_bytes() == before and listing(site) == ["bench.json"] and listing(tmp_path) == ["site"]
