"""A core install is numpy alone; every optional package is an extra, and its absence is one error naming the extra.

Absence is simulated by ``sys.modules[name] = None`` (``import name`` then
raises ModuleNotFoundError, and ``importlib.util.find_spec`` returns None),
for the package and every submodule already imported, restored after each
test. ``scripts/check_core_install`` checks the same with a real install.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import cubicbrdf
from cubicbrdf import _colours, _optional
from cubicbrdf._optional import EXTRAS, MissingExtraError, missing, require, require_extra
from cubicbrdf.cli import main

ROOT = Path(__file__).resolve().parents[1]
OPTIONAL = sorted(_optional.DISTRIBUTIONS)


def _absent(monkeypatch: pytest.MonkeyPatch, *tops: str) -> None:
    """Make the packages ``tops`` unimportable (and their already imported submodules) for this test."""
    for top in tops:
        for name in [k for k in sys.modules if k == top or k.startswith(f"{top}.")] or [top]:
            monkeypatch.setitem(sys.modules, name, None)


def _requirement_names(requirements: list[str]) -> set[str]:
    return {re.split(r"[<>=!~\[; ]", r, maxsplit=1)[0].lower() for r in requirements}


# -- the table, pyproject.toml and bootstrap agree -----------------------------------------------------------


def test_pyproject_extras_are_the_table():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert _requirement_names(project["dependencies"]) == {"numpy"}
    extras = project["optional-dependencies"]
    for extra, modules in EXTRAS.items():
        assert _requirement_names(extras[extra]) == {_optional.DISTRIBUTIONS[m].lower() for m in modules}, extra
    assert extras["all"] == [f"cubicbrdf[{','.join(EXTRAS)}]"]
    assert set(_optional.FEATURES) == set(EXTRAS)


def test_bootstrap_installs_every_extra():
    assert "-e '.[test,all]'" in (ROOT / "scripts" / "bootstrap").read_text()


# -- require, missing, require_extra ----------------------------------------------------------------------------


def test_require_returns_the_module():
    assert require("numpy.linalg", extra="render") is np.linalg


def test_require_names_the_package_and_extra(monkeypatch):
    _absent(monkeypatch, "PIL")
    with pytest.raises(MissingExtraError) as info:
        require("PIL.Image", extra="render", feature="PNG output")
    assert str(info.value) == "PNG output needs Pillow, which is not installed: pip install 'cubicbrdf[render]'"
    assert isinstance(info.value, ImportError) and isinstance(info.value.__cause__, ModuleNotFoundError)


def test_require_tells_a_broken_install_from_a_missing_one(tmp_path, monkeypatch):
    (tmp_path / "cubicbrdf_test_broken.py").write_text("import cubicbrdf_test_not_there\n")
    (tmp_path / "cubicbrdf_test_nolib.py").write_text("raise ImportError('libfoo.so.1: cannot open shared object')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    for name, detail in (("cubicbrdf_test_broken", "No module named 'cubicbrdf_test_not_there'"),
                         ("cubicbrdf_test_nolib", "libfoo.so.1: cannot open shared object")):
        with pytest.raises(MissingExtraError, match=re.escape(f"installed but fails to import ({detail}); "
                                                              "reinstall it: pip install 'cubicbrdf[plots]'")):
            require(name, extra="plots")


def test_require_refuses_an_unknown_extra():
    with pytest.raises(ValueError, match="extra must be one of numba, render, meshes, plots, mitsuba, got 'gl'"):
        require("numpy", extra="gl")


def test_missing_and_require_extra(monkeypatch):
    _absent(monkeypatch, "PIL", "rich")
    assert missing("render") == ["Pillow", "rich"]
    with pytest.raises(MissingExtraError, match=r"^rendering needs Pillow, rich, which are not installed: "
                                                r"pip install 'cubicbrdf\[render\]'$"):
        require_extra("render")
    _absent(monkeypatch, "drjit", "mitsuba")
    assert missing("mitsuba") == ["mitsuba"]  # one distribution for both modules
    with pytest.raises(MissingExtraError, match="^x needs mitsuba, which is not installed"):
        require_extra("mitsuba", "x")


# -- every place that imports an optional package ---------------------------------------------------------------


def _reimport(monkeypatch, module: str):
    import importlib

    monkeypatch.delitem(sys.modules, module, raising=False)
    return importlib.import_module(module)


@pytest.mark.parametrize("module, absent, extra", [
    ("cubicbrdf.plotting", "matplotlib", "plots"),
    ("cubicbrdf.integrations.mitsuba", "mitsuba", "mitsuba"),
])
def test_importing_a_feature_module_names_its_extra(monkeypatch, module, absent, extra):
    _absent(monkeypatch, absent)
    with pytest.raises(MissingExtraError, match=re.escape(f"pip install 'cubicbrdf[{extra}]'")):
        _reimport(monkeypatch, module)


def _flip():
    from cubicbrdf.render.image_diff import flip_error

    flip_error(np.zeros((2, 2, 3), np.uint8), np.ones((2, 2, 3), np.uint8))


def _heat_map():
    from cubicbrdf.render import image_diff

    image_diff._magma.cache_clear()
    try:
        image_diff.heat_map([[0.5]], 1.0)
    finally:
        image_diff._magma.cache_clear()


def _icosphere():
    from cubicbrdf.render import meshes

    meshes._icosphere.cache_clear()
    try:
        meshes._icosphere(1)
    finally:
        meshes._icosphere.cache_clear()


def _mesh_file(tmp_path):
    from cubicbrdf.render.meshes import load_mesh_file

    path = tmp_path / "t.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    load_mesh_file(path)


def _exr(tmp_path):
    from cubicbrdf.render.exr import write_exr

    write_exr(tmp_path / "a.exr", np.zeros((2, 2, 3), np.float32))


def _png_map(tmp_path):
    from cubicbrdf.render.exponent_maps import _decode_png

    _decode_png(tmp_path / "a.png", "r", "r", (2, 2))


def _numba_kernels():
    from cubicbrdf import kernels

    kernels._import_numba()


def _mitsuba_backend():
    from cubicbrdf.render.model_comparison import Backend

    Backend("mitsuba")


def _mitsuba_module():
    from cubicbrdf.render.mitsuba_backend import _mi

    _mi()


def _colour():
    _colours.to_hex("C0")


CALLS = [
    (_flip, "flip_evaluator", "render", "the FLIP metric"),
    (_heat_map, "matplotlib", "render", "the heat maps"),
    (_icosphere, "trimesh", "render", "the sphere proxies"),
    (_mesh_file, "trimesh", "meshes", "reading mesh file"),
    (_mesh_file, "charset_normalizer", "meshes", "reading mesh file"),
    (_exr, "OpenEXR", "render", "OpenEXR images"),
    (_png_map, "PIL", "render", "reading PNG exponent maps"),
    (_numba_kernels, "numba", "numba", "the compiled CPU kernels"),
    (_mitsuba_backend, "mitsuba", "mitsuba", "the mitsuba backend"),
    (_mitsuba_module, "mitsuba", "mitsuba", "Mitsuba 3 rendering"),
    (_colour, "matplotlib", "plots", "colour 'C0'"),
]


@pytest.mark.parametrize("call, absent, extra, feature", CALLS, ids=[f"{c[0].__name__}-{c[1]}" for c in CALLS])
def test_a_feature_without_its_package_names_the_extra(monkeypatch, tmp_path, call, absent, extra, feature):
    _absent(monkeypatch, absent)
    package = _optional.DISTRIBUTIONS[absent]
    with pytest.raises(MissingExtraError) as info:
        call(tmp_path) if call.__code__.co_argcount else call()
    message = str(info.value)
    assert message.startswith(feature) and f"needs {package}, which is not installed" in message
    assert message.endswith(f"pip install 'cubicbrdf[{extra}]'")


def test_no_moderngl_is_still_no_gl(monkeypatch):
    """open_backend("auto") falls back to the CPU on GLUnavailableError: a missing moderngl stays one."""
    from cubicbrdf.render.context import GLUnavailableError, create_context

    _absent(monkeypatch, "moderngl")
    with pytest.raises(GLUnavailableError, match=re.escape("OpenGL rendering needs moderngl, which is not "
                                                           "installed: pip install 'cubicbrdf[render]'")):
        create_context()


def test_numba_backend_without_numba_names_the_extra(monkeypatch):
    from cubicbrdf import kernels

    monkeypatch.setitem(kernels._numba_state, "available", False)
    with pytest.raises(MissingExtraError, match=re.escape("pip install 'cubicbrdf[numba]'")):
        cubicbrdf.lobe(np.ones(3), 2.0, backend="numba")
    assert cubicbrdf.lobe(np.ones(3), 2.0).tolist() == [1.0, 1.0, 1.0]  # "auto" stays on numpy


# -- the CLI: one line, exit 2, nothing written ------------------------------------------------------------------


@pytest.mark.parametrize("argv, absent, extra", [
    (["render", "-o", "{tmp}/r.png"], "moderngl", "render"),
    (["render", "--scene", "spheres", "--backend", "cpu", "-o", "{tmp}/r.png"], "flip_evaluator", "render"),
    (["demo"], "PIL", "render"),
    (["analyze", "--figures", "{tmp}/figs", "--json", "{tmp}/a.json"], "matplotlib", "plots"),
    (["render", "--backend", "mitsuba", "-o", "{tmp}/r.png"], "mitsuba", "mitsuba"),
])
def test_cli_without_an_extra(monkeypatch, tmp_path, capsys, argv, absent, extra):
    _absent(monkeypatch, absent)
    code = main([a.format(tmp=tmp_path) for a in argv])
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2 and len(lines) == 1, captured.err
    assert lines[0].startswith(f"cubicbrdf {argv[0]}: error: ")
    assert f"needs {_optional.DISTRIBUTIONS[absent]}" in lines[0]
    assert lines[0].endswith(f"pip install 'cubicbrdf[{extra}]'")
    assert list(tmp_path.iterdir()) == []


def test_cli_mesh_scene_without_the_meshes_extra(monkeypatch, tmp_path, capsys):
    (tmp_path / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "s.toml").write_text('[camera]\neye = [0, 0, 4]\n[[lights]]\ntype = "directional"\n'
                                     'direction = [0, 0, 1]\n[[objects]]\nshape = "mesh"\nfile = "t.obj"\n')
    _absent(monkeypatch, "charset_normalizer")
    code = main(["render", "--scene", str(tmp_path / "s.toml"), "-o", str(tmp_path / "r.png")])
    err = capsys.readouterr().err
    assert code == 2 and err == (f"cubicbrdf render: error: reading mesh file {str(tmp_path / 't.obj')!r} needs "
                                 "charset-normalizer, which is not installed: pip install 'cubicbrdf[meshes]'\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml", "t.obj"]


# -- colours without matplotlib ----------------------------------------------------------------------------------


def test_colour_names_match_matplotlib():
    from matplotlib.colors import CSS4_COLORS, TABLEAU_COLORS, to_hex

    names = [*CSS4_COLORS, *TABLEAU_COLORS]
    names += [n.replace("gray", "grey") for n in names if "gray" in n] + [n.upper() for n in names]
    assert {n: _colours.to_hex(n) for n in names} == {n: to_hex(n) for n in names}
    models = cubicbrdf.LOBE_METHODS.values()
    assert all(_colours.to_hex(m.colour(f)) == to_hex(m.colour(f)) for m in models for f in ("", "monomial"))


@given(st.text("0123456789abcdefABCDEF", min_size=3, max_size=8).filter(lambda s: len(s) in (3, 4, 6, 8)))
def test_hex_codes_match_matplotlib(digits):
    from matplotlib.colors import to_hex

    assert _colours.to_hex(f"#{digits}") == to_hex(f"#{digits}")


def test_model_colours_need_no_matplotlib(monkeypatch):
    _absent(monkeypatch, "matplotlib")
    assert [_colours.to_hex(m.colour()) for m in cubicbrdf.LOBE_METHODS.values()][:1] == ["#000000"]  # exact: black


# -- the core imports no optional package ------------------------------------------------------------------------

CORE_SCRIPT = """
import sys
for name in {optional!r}:
    sys.modules[name] = None  # as if not installed: any import of it fails
import contextlib, io, json, os
import numpy as np
import cubicbrdf
from cubicbrdf.cli import main
from cubicbrdf.kernels import AUTO_MIN_SIZE
out = sys.argv[1]
x = np.linspace(0, 1, AUTO_MIN_SIZE, dtype=np.float32)
report = {{"lobe": {{m: float(cubicbrdf.lobe(x, 25.0, method=m).sum()) for m in cubicbrdf.LOBE_METHODS}},
          "table": cubicbrdf.coefficient_table(4).shape[0], "codes": {{}}}}
for argv in {commands!r}:
    with contextlib.redirect_stdout(io.StringIO()):
        report["codes"][" ".join(argv)] = main([a.format(out=out) for a in argv])
print(json.dumps(report))
"""


def test_core_runs_with_every_optional_package_blocked(tmp_path):
    from cubicbrdf.glsl.export import EXPORT_FORMATS as FORMATS

    commands = [["export", "--format", f, "-o", f"{{out}}/x.{f}"] for f in FORMATS]
    commands += [["table", "-o", "{out}/t.csv"], ["eval", "--n", "25", "0.5"], ["explore", "--export", "{out}/site"]]
    script = CORE_SCRIPT.format(optional=OPTIONAL, commands=commands)
    run = subprocess.run([sys.executable, "-c", textwrap.dedent(script), str(tmp_path)], capture_output=True,
                         text=True, timeout=300, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout.strip().splitlines()[-1])
    assert report["codes"] == {" ".join(c): 0 for c in commands}, run.stderr
    assert report["table"] == 4 and set(report["lobe"]) == set(cubicbrdf.LOBE_METHODS)
    x = np.linspace(0, 1, 1 << 16, dtype=np.float32)
    for method, total in report["lobe"].items():  # numpy there; the same sums here with every package
        assert total == pytest.approx(float(cubicbrdf.lobe(x, 25.0, method=method, backend="numpy").sum()), rel=1e-6)
    assert all((tmp_path / f"x.{f}").stat().st_size > 0 for f in FORMATS)
