"""The command line: output, exit codes, errors on stderr, no partial files."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from cubicbrdf import __version__, lobe
from cubicbrdf.cli import main
from cubicbrdf.tables import load_table


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0 and __version__ in capsys.readouterr().out
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0 and "eval" in capsys.readouterr().out


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2


def test_eval_prints_the_library_values(capsys):
    assert main(["eval", "--method", "schlick", "--n", "25", "0.5", "0.99", "1"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    values = [float(line.split("\t")[1]) for line in lines]
    assert values == [float(v) for v in lobe(np.array([0.5, 0.99, 1.0]), 25, "schlick")]


def test_eval_float32_and_k(capsys):
    assert main(["eval", "--method", "power_k", "--k", "2", "--n", "25", "--dtype", "float32", "0.99"]) == 0
    value = capsys.readouterr().out.split("\t")[1].strip()
    assert np.float32(value) == lobe(np.float32(0.99), 25, "power_k", k=2)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["eval", "--n", "0", "0.5"], "n must be a finite real number >= 1, got 0.0"),
        (["eval", "--n", "nan", "0.5"], "n must be a finite real number >= 1, got nan"),
        (["eval", "--n", "5", "--method", "phong", "0.5"], "unknown method 'phong'"),
        (["eval", "--n", "5", "--k", "2", "0.5"], "unexpected keyword option"),
        (["eval", "--n", "five", "0.5"], "invalid number: 'five'"),
        (["eval", "0.5"], "--n"),
        (["table", "--n-max", "0"], "--n-max must be within 1..10000000, got 0"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err


def test_table_to_files(tmp_path, capsys):
    for fmt in ("csv", "json", "npy"):
        out = tmp_path / f"table.{fmt}"
        assert main(["table", "--n-max", "12", "-o", str(out)]) == 0
        assert load_table(out)["n"].tolist() == list(range(1, 13))
    assert main(["table", "--n-max", "3", "--format", "json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["rows"]) == 3


def test_table_into_a_missing_folder_exits_2_and_leaves_nothing(tmp_path, capsys):
    target = tmp_path / "missing-dir" / "t.csv"
    assert main(["table", "-o", str(target)]) == 2
    assert "-o" in (err := capsys.readouterr().err) and "does not exist" in err
    assert not target.exists() and not (tmp_path / "missing-dir").exists()


def test_npy_to_stdout_is_refused(capsys):
    assert main(["table", "--format", "npy"]) == 2
    assert "needs -o" in capsys.readouterr().err


def test_console_script_runs_demo(tmp_path, gl_context):
    # the main job: renders the default comparison into the working directory
    proc = subprocess.run([sys.executable, "-m", "cubicbrdf", "demo"], capture_output=True, text=True, check=False,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    png = tmp_path / "cubicbrdf-render.png"
    assert png.stat().st_size > 10_000
    assert str(png) in proc.stdout
    assert "combined" in proc.stdout and "schlick" in proc.stdout and "PSNR" in proc.stdout


@pytest.mark.parametrize(
    "argv, message",
    [
        (["analyze", "--n-max", "3", "--json", "{d}/missing/a.json"], "/missing' does not exist"),
        (["bench", "--quick", "--json", "{d}/missing/b.json"], "/missing' does not exist"),
        (["table", "-o", "{d}/t.xyz"], "cannot tell the format from"),
    ],
)
def test_outputs_into_missing_folders_or_unknown_formats_are_refused(tmp_path, capsys, argv, message):
    argv = [a.format(d=tmp_path) for a in argv]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_unexpected_failures_are_one_line_exit_1(monkeypatch, capsys):
    import cubicbrdf.cli.core as core

    def boom(args):
        raise RuntimeError("the GL driver went away")

    monkeypatch.setattr(core, "_cmd_eval", boom)
    assert main(["eval", "--n", "5", "0.5"]) == 1
    assert capsys.readouterr().err.strip() == "cubicbrdf eval: error: RuntimeError: the GL driver went away"
