"""Corrupt and hostile scene and mesh files: one table, each class of bad file made in tmp_path.

For every class: the library raises the stated exception type, its message
names the file (and the key, where there is one), and ``cubicbrdf render``
exits with 2 and prints exactly one line to stderr that names the file. No
GL is needed: a scene is loaded (and refused) before any context is made.
"""

from __future__ import annotations

import json
import struct
import warnings
import zlib
from pathlib import Path

import numpy as np
import pytest

from cubicbrdf.cli import main
from cubicbrdf.render import meshes
from cubicbrdf.render.meshes import MeshFileError, load_mesh_file
from cubicbrdf.render.scene import files as scene_files
from cubicbrdf.render.scene import load_scene, load_scene_file

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "scene.toml"
HEAD = '[camera]\neye = [0, 0, 4]\n[[lights]]\ntype = "directional"\ndirection = [0, 0, 1]\n'


def mesh_scene(mesh_name: str) -> bytes:
    return (HEAD + f'[[objects]]\nshape = "mesh"\nfile = "{mesh_name}"\n').encode()


def binary_stl(triangles: int, count: int | None = None) -> bytes:
    rec = np.zeros(triangles, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["v"] = np.random.default_rng(3).random((triangles, 3, 3))
    return b"\0" * 80 + np.uint32(triangles if count is None else count).tobytes() + rec.tobytes()


SPHERE = '[[objects]]\nshape = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'


def png_bytes(colour: int) -> bytes:
    """A 1x1 8-bit PNG with the given colour type in its header, whatever PNG defines."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", 1, 1, 8, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\x00" + bytes(4))) + \
        chunk(b"IEND", b"")


# name: (scene file name, scene bytes, {mesh file name: bytes}, exception type, key in the message or None,
#        the file the message must name, more text the message must hold)
CASES = {
    "nested brackets (TOML)": ("nested.toml", ("x = " + "[" * 100_000 + "]" * 100_000 + "\n").encode(), {},
                               ValueError, None, "nested.toml", "nested too deeply"),
    "nested brackets (JSON)": ("nested.json", ("[" * 100_000 + "]" * 100_000).encode(), {},
                               ValueError, None, "nested.json", "nested too deeply"),
    "binary file": ("binary.toml", bytes(range(256)) * 4, {}, ValueError, None, "binary.toml", "not UTF-8"),
    "UTF-16 TOML": ("utf16.toml", EXAMPLE.read_text().encode("utf-16"), {}, ValueError, None, "utf16.toml", "UTF-16"),
    "UTF-16 JSON": ("utf16.json", json.dumps({"camera": {}}).encode("utf-16-le"), {}, ValueError, None,
                    "utf16.json", "UTF-16"),
    "5001-digit integer (TOML)": ("bigint.toml", (HEAD + "exposure = " + "1" * 5001 + "\n").encode(), {},
                                  ValueError, "exposure", "bigint.toml", "5001 digits"),
    "5001-digit integer (JSON)": ("bigint.json", ('{"camera": {}, "exposure": ' + "7" * 5001 + "}").encode(), {},
                                  ValueError, "exposure", "bigint.json", "5001 digits"),
    "400-digit integer (beyond float)": ("huge.toml", (HEAD + "[[objects]]\nshape = \"sphere\"\ncenter = [0, 0, 0]\n"
                                                       "radius = 1" + "0" * 400 + "\n").encode(), {},
                                         ValueError, "radius", "huge.toml", "401-digit integer"),
    "400-digit exponent_map.low (TOML)": ("low.toml", (HEAD + '[[objects]]\nshape = "sphere"\ncenter = [0, 0, 0]\n'
                                                       'radius = 1\nexponent_map = { pattern = "stripes", low = 1'
                                                       + "0" * 400 + " }\n").encode(), {},
                                          ValueError, "exponent_map.low", "low.toml", "got a 401-digit integer"),
    "400-digit exponent_map.low (JSON)": ("low.json", ('{"camera": {"eye": [0, 0, 4]}, "objects": [{"shape": "sphere", '
                                                       '"center": [0, 0, 0], "radius": 1, "exponent_map": {"pattern": '
                                                       '"stripes", "low": 1' + "0" * 400 + '}}]}').encode(), {},
                                          ValueError, "exponent_map.low", "low.json", "got a 401-digit integer"),
    "PNG colour type 7": ("odd.toml", (HEAD + '[[objects]]\nshape = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'
                                       'exponent_map = { file = "odd.png", channel = "r" }\n').encode(),
                          {"odd.png": png_bytes(colour=7)}, ValueError, "exponent_map.file", "odd.png",
                          "has PNG colour type 7, which PNG does not define"),
    "light intensity 1e18": ("bright.toml", (HEAD + "intensity = 1e18\n" + SPHERE).encode(), {}, ValueError,
                             "intensity", "bright.toml", "light intensity must be <= 1e+09 (MAX_LIGHT_INTENSITY"),
    "light intensity 1e39 (JSON)": ("bright.json", json.dumps({"camera": {"eye": [0, 0, 4]}, "lights": [
        {"type": "point", "position": [0, 0, 4], "intensity": 1e39}], "objects": [
        {"shape": "sphere", "center": [0, 0, 0], "radius": 1}]}).encode(), {}, ValueError, "intensity", "bright.json",
        "got 1e+39"),
    "light color x intensity": ("colour.toml", (HEAD + "color = [1e6, 1, 1]\nintensity = 1e4\n" + SPHERE).encode(), {},
                                ValueError, "intensity", "colour.toml",
                                ("light color x intensity must be <= 1e+09 in every channel (MAX_LIGHT_INTENSITY: "
                                 "the renderers' float32 radiance stays finite), got (1e+06, 1, 1) x 10000")),
    "ambient 1e10": ("ambient.toml", (HEAD.replace("[camera]", "ambient = 1e10\n[camera]") + SPHERE).encode(), {},
                     ValueError, None, "ambient.toml", "ambient must be <= 1e+09 in every channel"),
    "segments = 2.5": ("seg.toml", (HEAD + '[[objects]]\nshape = "teapot"\nsegments = 2.5\n').encode(), {},
                       TypeError, "segments", "seg.toml", "2.5"),
    "height = 'tall'": ("tall.toml", (HEAD + '[[objects]]\nshape = "teapot"\nheight = "tall"\n').encode(), {},
                        TypeError, "height", "tall.toml", "'tall'"),
    "unknown key": ("unknown.toml", (HEAD + '[[objects]]\nshape = "torus"\nradius = 3\n').encode(), {},
                    ValueError, "radius", "unknown.toml", "unknown key"),
    "not TOML": ("syntax.toml", b"[camera\n", {}, ValueError, None, "syntax.toml", "does not parse"),
    "JSON list, not object": ("list.json", b"[1, 2]", {}, TypeError, None, "list.json", "table/object"),
    "missing mesh file": ("nomesh.toml", mesh_scene("nowhere.obj"), {}, FileNotFoundError, "file", "nowhere.obj",
                          "does not exist"),
    "corrupt STL": ("stl.toml", mesh_scene("bad.stl"), {"bad.stl": b"\xff\xfe" + bytes(range(256)) * 3},
                    MeshFileError, "file", "bad.stl", ""),
    "truncated binary STL": ("short.toml", mesh_scene("short.stl"), {"short.stl": binary_stl(100, count=1000)[:3000]},
                             MeshFileError, "file", "short.stl", ""),
    "ASCII STL garbage": ("astl.toml", mesh_scene("garbage.stl"), {"garbage.stl": b"solid x\nfacet normal a b c\n"},
                          MeshFileError, "file", "garbage.stl", ""),
    "junk OBJ": ("obj.toml", mesh_scene("junk.obj"), {"junk.obj": b"\x00\x01garbage, not a mesh\xff"},
                 MeshFileError, "file", "junk.obj", ""),
    "OBJ face out of range": ("range.toml", mesh_scene("range.obj"), {"range.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"},
                              MeshFileError, "file", "range.obj", ""),
    "OBJ non-finite vertex": ("nan.toml", mesh_scene("nan.obj"), {"nan.obj": b"v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"},
                              MeshFileError, "file", "nan.obj", "non-finite"),
    "OBJ vertex beyond float32": ("far.toml", mesh_scene("far.obj"), {"far.obj": b"v 0 0 0\nv 1 0 0\nv 1e39 1 0\nf 1 2 3\n"},
                                  MeshFileError, "file", "far.obj", "float32"),
    "junk PLY": ("ply.toml", mesh_scene("junk.ply"),
                 {"junk.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\nend_header\n\x01"},
                 MeshFileError, "file", "junk.ply", ""),
    "empty OFF": ("off.toml", mesh_scene("empty.off"), {"empty.off": b""}, MeshFileError, "file", "empty.off", ""),
    "too many triangles": ("big.toml", mesh_scene("big.stl"), {"big.stl": binary_stl(300)}, MeshFileError, "file",
                           "big.stl", "300 triangles"),
}


@pytest.fixture
def small_limit(monkeypatch):
    monkeypatch.setattr(meshes, "MAX_MESH_TRIANGLES", 200)


def make(tmp_path: Path, case: str) -> tuple[Path, tuple]:
    scene_name, scene_bytes, mesh_files, *expect = CASES[case]
    for name, data in mesh_files.items():
        (tmp_path / name).write_bytes(data)
    path = tmp_path / scene_name
    path.write_bytes(scene_bytes)
    return path, tuple(expect)


@pytest.mark.parametrize("case", list(CASES))
def test_bad_file_raises_a_typed_error_naming_the_file_and_key(tmp_path, case, small_limit):
    path, (error, key, names, text) = make(tmp_path, case)
    with pytest.raises(error) as info:
        load_scene_file(path)
    message = str(info.value)
    assert type(info.value) is error, (type(info.value), message)
    assert names in message and path.name in message, message
    if key is not None:
        assert repr(key) in message or f".{key}" in message or f"{key} " in message, message
    assert text in message, message
    assert "\n" not in message and len(message) < 600, message


@pytest.mark.parametrize("case", list(CASES))
def test_cli_exits_2_with_one_line_naming_the_file(tmp_path, case, small_limit, capsys):
    path, (_, _, names, _) = make(tmp_path, case)
    code = main(["render", "--scene", str(path), "--size", "32x18", "-o", str(tmp_path / "out.png")])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and names in lines[0], err
    assert "Traceback" not in err and "ModuleNotFoundError" not in err
    assert not (tmp_path / "out.png").exists()


def test_mesh_errors_name_the_mesh_file_directly(tmp_path, small_limit):
    """The same mesh classes through load_mesh_file itself: a MeshFileError naming the mesh file."""
    for case, (_, _, mesh_files, error, _, names, text) in CASES.items():
        if error is not MeshFileError:
            continue
        (name, data), = mesh_files.items()
        (tmp_path / name).write_bytes(data)
        with pytest.raises(MeshFileError, match=name.replace(".", r"\.")) as info:
            load_mesh_file(tmp_path / name)
        assert text in str(info.value), (case, str(info.value))


def test_what_still_loads(tmp_path):
    """The guards refuse only what is bad: a UTF-8 BOM, a deep-but-sane file and a 4300-digit-free scene load."""
    text = EXAMPLE.read_text()
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "capsule.obj").write_bytes((EXAMPLE.parent / "meshes" / "capsule.obj").read_bytes())
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "ball-roughness.png").write_bytes((EXAMPLE.parent / "maps" / "ball-roughness.png").read_bytes())
    (tmp_path / "bom.toml").write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert load_scene_file(tmp_path / "bom.toml").name == "example"
    assert load_scene(tmp_path / "bom.toml").objects[2].name == "capsule"


def test_scene_file_size_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(scene_files, "MAX_SCENE_FILE_BYTES", 100)
    path = tmp_path / "long.toml"
    path.write_bytes(b"# " + b"x" * 200 + b"\n")
    with pytest.raises(ValueError, match=r"long\.toml.*limit is 100 bytes"):
        load_scene_file(path)


def test_scene_progress_passes_through_to_the_mesh_loader():
    seen = []
    load_scene(EXAMPLE, progress=lambda description, completed, total: seen.append(description))
    assert any("capsule.obj" in d for d in seen)


# -- the brightest light: bounded in the scene, and any radiance tone-maps without overflow ----------------------


def test_the_tone_curves_take_any_float32_radiance_without_warning():
    """At an intensity of 1e18 the ACES curve's x^2 overflowed float32: black highlights and RuntimeWarnings."""
    from cubicbrdf.render.tonemap import TONEMAPS, to_srgb8, tone_curve

    huge = np.array([7.3, 8.0, 1e4, 1e19, 1e30, np.finfo(np.float32).max, np.inf], np.float32)
    moderate = np.linspace(0, 50, 20001, dtype=np.float32)
    aces = moderate * (2.51 * moderate + 0.03) / (moderate * (2.43 * moderate + 0.59) + 0.14)  # Narkowicz's fit
    reinhard = moderate * (1 + moderate / np.float32(16)) / (1 + moderate)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for op in TONEMAPS:
            assert tone_curve(huge[1:], op).tolist() == [1.0] * 6, op
            assert to_srgb8(np.array([[1e20, 1e38, np.inf]], np.float32), op, exposure=20).tolist() == [[255] * 3]
        np.testing.assert_array_equal(tone_curve(moderate, "aces"), np.clip(aces, 0, 1))
        np.testing.assert_array_equal(tone_curve(moderate, "reinhard"), np.clip(reinhard, 0, 1))
        assert tone_curve(1e300, "aces") == 1.0


def test_the_brightest_light_allowed_renders_finite_white_highlights():
    from dataclasses import replace

    from cubicbrdf.render.cpu import render_cpu
    from cubicbrdf.render.limits import MAX_LIGHT_INTENSITY
    from cubicbrdf.render.scene import Light, builtin_scene
    from cubicbrdf.render.tonemap import to_srgb8

    base = builtin_scene("spheres")
    for shading in ("paper", "physical"):
        lights = tuple(Light(light.kind, light.vector, light.color, MAX_LIGHT_INTENSITY / max(light.color))
                       for light in base.lights)
        bright = replace(base, lights=lights, shading=shading)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            result = render_cpu(bright, 48, 32)
            pixels = to_srgb8(result.linear, bright.tonemap, bright.exposure)
        assert np.all(np.isfinite(result.linear)), shading
        lit = result.linear.max(axis=-1) > 100
        assert lit.any() and np.all(pixels[lit].max(axis=-1) == 255), shading
