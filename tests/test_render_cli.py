"""``cubicbrdf render``: the main job, every option, bad input, no GL, no partial files."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from cubicbrdf.cli import main
from cubicbrdf.render.context import GLUnavailableError


def files(path) -> list[str]:
    return sorted(p.name for p in path.iterdir())


# -- with GL --------------------------------------------------------------------------------------------


@pytest.mark.gl
def test_no_arguments_is_the_main_job(gl, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["render"]) == 0
    out = capsys.readouterr().out
    assert files(tmp_path) == ["cubicbrdf-render.png"]
    assert f"wrote {tmp_path.resolve() / 'cubicbrdf-render.png'}" in out
    for model in ("combined", "schlick"):
        assert any(line.startswith(model) for line in out.splitlines())
    assert "PSNR dB" in out and "FLIP" in out
    grid = np.asarray(Image.open(tmp_path / "cubicbrdf-render.png"))
    assert grid.shape[1] == 3 * 640 + 4 * 4 and grid.shape[0] > 2 * 360  # 3 panels, heat maps below


@pytest.mark.gl
def test_one_model_is_exactly_the_panel_size(gl, tmp_path, capsys):
    out = tmp_path / "one.png"
    assert main(["render", "--models", "combined", "--size", "64x48", "-o", str(out), "--n", "30"]) == 0
    img = Image.open(out)
    assert img.size == (64, 48) and img.mode == "RGB"
    assert files(tmp_path) == ["one.png"]


@pytest.mark.gl
def test_metrics_and_float_outputs(gl, tmp_path, capsys):
    args = ["render", "--scene", "spheres", "--models", "exact,combined,cubic:monomial", "--size", "48x32",
            "-o", str(tmp_path / "g.png"), "--metrics", str(tmp_path / "m.json"), "--float-out", str(tmp_path / "f.npy")]
    assert main(args) == 0
    assert files(tmp_path) == ["f-combined.npy", "f-cubic-monomial.npy", "f-exact.npy", "g.png", "m.json"]
    doc = json.loads((tmp_path / "m.json").read_text())
    assert doc["reference"] == "exact" and doc["size"] == [48, 32] and doc["backend"] == "gl"
    assert set(doc["models"]) == {"combined", "cubic:monomial"}
    for m in doc["models"].values():
        assert set(m) == {"max_abs_linear", "mean_abs_linear", "psnr_db", "flip"}
        assert m["max_abs_linear"] >= m["mean_abs_linear"] >= 0
    exact = np.load(tmp_path / "f-exact.npy")
    combined = np.load(tmp_path / "f-combined.npy")
    assert exact.shape == (32, 48, 3) and exact.dtype == np.float32
    assert float(np.abs(combined - exact).max()) == pytest.approx(doc["models"]["combined"]["max_abs_linear"], rel=1e-6)
    table = capsys.readouterr().out
    assert "cubic:monomial" in table and "max|d| linear" in table


@pytest.mark.gl
def test_metrics_of_the_scene_materials_render_exact_for_reference(gl, tmp_path, capsys):
    assert main(["render", "--scene", "spheres", "--size", "40x30", "-o", str(tmp_path / "s.png"),
                 "--metrics", str(tmp_path / "m.json"), "--float-out", str(tmp_path / "s.npy")]) == 0
    doc = json.loads((tmp_path / "m.json").read_text())
    assert list(doc["models"]) == ["scene materials"] and set(doc["render_ms"]) == {"exact", "scene materials"}
    assert np.load(tmp_path / "s.npy").shape == (30, 40, 3)
    assert Image.open(tmp_path / "s.png").size == (40, 30)


@pytest.mark.gl
def test_turntable_gif(gl, tmp_path, capsys):
    out = tmp_path / "spin.gif"
    assert main(["render", "--scene", "spheres", "--models", "exact,combined", "--size", "40x30", "--frames", "4",
                 "-o", str(out)]) == 0
    with Image.open(out) as gif:
        assert gif.n_frames == 4
    assert files(tmp_path) == ["spin.gif"]


@pytest.mark.gl
def test_benchmark_option_reports_frame_times(gl, tmp_path, capsys):
    assert main(["render", "--scene", "spheres", "--models", "exact", "--size", "32x24", "--benchmark", "3",
                 "-o", str(tmp_path / "b.png"), "--metrics", str(tmp_path / "b.json")]) == 0
    assert "benchmark (exact, 3 more frames): cold first frame" in capsys.readouterr().out
    assert json.loads((tmp_path / "b.json").read_text())["benchmark"]["frames"] == 3


@pytest.mark.gl
def test_scene_file_with_a_mesh(gl, tmp_path):
    import trimesh

    trimesh.creation.icosphere(subdivisions=2).export(tmp_path / "ball.ply")
    doc = {"camera": {"eye": [0, 0, 4]}, "lights": [{"type": "directional", "direction": [0, 1, 1]}],
           "objects": [{"shape": "mesh", "file": "ball.ply", "material": {"model": "sg", "n": 30}}]}
    (tmp_path / "scene.json").write_text(json.dumps(doc))
    assert main(["render", "--scene", str(tmp_path / "scene.json"), "--size", "32x32", "-o", str(tmp_path / "o.png")]) == 0
    assert Image.open(tmp_path / "o.png").size == (32, 32)


# -- the CPU backend and the fallback without GL ---------------------------------------------------------


def test_cpu_backend(tmp_path, capsys):
    assert main(["render", "--scene", "spheres", "--backend", "cpu", "--models", "exact,schlick", "--size", "40x30",
                 "-o", str(tmp_path / "c.png"), "--metrics", str(tmp_path / "c.json")]) == 0
    doc = json.loads((tmp_path / "c.json").read_text())
    assert doc["backend"] == "cpu" and "schlick" in doc["models"]
    assert "cpu backend" in capsys.readouterr().out


@pytest.fixture
def no_gl(monkeypatch):
    def refuse(*args, **kwargs):
        raise GLUnavailableError("no OpenGL 3.3 context through EGL: libEGL.so.1 not loaded. apt-get install -y libegl1 ...")

    monkeypatch.setattr("cubicbrdf.render.resources.create_context", refuse)


def test_without_gl_spheres_fall_back_to_the_cpu(no_gl, tmp_path, capsys):
    out = tmp_path / "fallback.png"
    assert main(["render", "--scene", "spheres", "--models", "combined", "--size", "40x30", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "no OpenGL" in err and "libEGL.so.1 not loaded" in err and "falling back to the CPU" in err
    assert Image.open(out).size == (40, 30)


def test_without_gl_the_default_scene_fails_plainly(no_gl, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["render"]) == 1
    err = capsys.readouterr().err
    assert "libEGL.so.1 not loaded" in err and "analytic spheres only" in err and "'teapot'" in err
    assert files(tmp_path) == []


# -- bad input: a message, a non-zero exit, no output ---------------------------------------------------------


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--scene", "nosuch"], "unknown scene 'nosuch'"),
        (["--models", "exact,blinn"], "--models 'blinn': unknown method 'blinn'"),
        (["--models", "combined:fast"], "unknown form 'fast'"),
        (["--models", "exact,,combined"], "empty name"),
        (["--backend", "vulkan"], "invalid choice: 'vulkan'"),
        (["--size", "640"], "--size must be WxH"),
        (["--size", "0x360"], "width and height must be within 1..16384"),
        (["--size", "20000x100"], "width and height must be within 1..16384"),
        (["--size", "16384x16384"], "GiB of buffers, more than the"),
        (["--n", "0.5"], "--n must be a finite number within 1..1e+10"),
        (["--frames", "0", "-o", "x.gif"], "--frames must be within 1..3600"),
        (["-o", "out.jpg"], "must end in .png"),
        (["--frames", "2", "-o", "out.png"], "must end in .gif or .mp4"),
        (["--frames", "2", "-o", "x.gif", "--metrics", "m.json"], "do not go with --frames"),
        (["--float-out", "f.tiff"], "must end in .npy or .exr"),
        (["--metrics", "m.csv"], "must end in .json"),
        (["-o", "no/such/folder/x.png"], "does not exist"),
        (["--backend", "cpu"], "--backend cpu: the cpu backend draws analytic spheres only"),
        (["--exposure", "99"], "exposure must be finite and within [-20, 20]"),
    ],
)
def test_bad_arguments(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(["render", *argv]) == 2
    assert message in capsys.readouterr().err
    assert files(tmp_path) == []


def test_missing_exr_and_mp4_writers_are_clear_errors(tmp_path, monkeypatch, capsys):
    from cubicbrdf.cli import render as cli_render

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(cli_render, "_exr_writable", lambda: False)
    monkeypatch.setattr(cli_render, "_mp4_backend", lambda: None)
    assert main(["render", "--float-out", "f.exr"]) == 2
    assert "no OpenEXR writer" in capsys.readouterr().err
    assert main(["render", "--frames", "2", "-o", "a.mp4"]) == 2
    assert "MP4 needs imageio's ffmpeg plugin" in capsys.readouterr().err
    assert files(tmp_path) == []


@pytest.mark.gl
def test_turntable_mp4(gl, tmp_path, capsys):
    # imageio-ffmpeg is a dependency: its wheel carries the ffmpeg binary
    import imageio.v2 as iio2

    out = tmp_path / "spin.mp4"
    assert main(["render", "--scene", "spheres", "--models", "combined", "--size", "48x32", "--frames", "5",
                 "-o", str(out)]) == 0
    reader = iio2.get_reader(out)
    try:
        frames = [frame for frame in reader]
    finally:
        reader.close()
    assert len(frames) == 5 and frames[0].shape == (32, 48, 3)
    assert files(tmp_path) == ["spin.mp4"]


def mesh_scene(tmp_path, mesh_name: str) -> str:
    doc = {"camera": {"eye": [0, 0, 4]}, "objects": [{"shape": "mesh", "file": mesh_name}]}
    (tmp_path / "scene.json").write_text(json.dumps(doc))
    return str(tmp_path / "scene.json")


@pytest.mark.parametrize(
    "mesh, content, message",
    [
        ("missing.obj", None, "missing.obj' does not exist"),
        ("empty.stl", b"solid empty\nendsolid empty\n", "has no triangles"),
        ("corrupt.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n", "corrupt.ply"),
        ("junk.glb", b"glTF\x02\x00\x00\x00garbage", "junk.glb"),
    ],
)
def test_bad_mesh_files(tmp_path, capsys, mesh, content, message):
    if content is not None:
        (tmp_path / mesh).write_bytes(content)
    scene = mesh_scene(tmp_path, mesh)
    before = files(tmp_path)
    assert main(["render", "--scene", scene, "-o", str(tmp_path / "out.png")]) == 2
    assert message in capsys.readouterr().err
    assert files(tmp_path) == before


def test_missing_and_broken_scene_files(tmp_path, capsys):
    assert main(["render", "--scene", str(tmp_path / "none.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "bad.toml").write_text("[camera\n")
    assert main(["render", "--scene", str(tmp_path / "bad.toml"), "-o", str(tmp_path / "o.png")]) == 2
    assert "does not parse" in capsys.readouterr().err
    assert files(tmp_path) == ["bad.toml"]


def test_a_failing_write_leaves_nothing_behind(tmp_path, monkeypatch, capsys):
    from cubicbrdf.cli import render as cli_render

    def broken(doc):
        def write(tmp):
            raise OSError(28, "No space left on device")
        return write

    monkeypatch.setattr(cli_render, "_json_writer", broken)
    assert main(["render", "--scene", "spheres", "--backend", "cpu", "--size", "16x16", "-o", str(tmp_path / "a.png"),
                 "--float-out", str(tmp_path / "a.npy"), "--metrics", str(tmp_path / "a.json")]) == 1
    assert "--metrics" in (err := capsys.readouterr().err) and "No space left on device" in err and ".part" not in err
    assert files(tmp_path) == []  # the PNG and the .npy written before are gone too
