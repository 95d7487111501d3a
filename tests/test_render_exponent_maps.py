"""Exponent maps in the renderers: PNG decoding, patterns, bilinear sampling, texture coordinates of
every shape, scene files, the highlight following the map on the CPU and on GL, GL against the CPU on a mapped
sphere, and the metrics JSON."""

from __future__ import annotations

import json
import math
import struct
import zlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

from cubicbrdf import exponent_from_roughness
from cubicbrdf.render.model_comparison import Backend, compare_models
from cubicbrdf.render.cpu import render_cpu
from cubicbrdf.render.exponent_maps import (
    ExponentMap,
    load_exponent_map,
    pattern_map,
    sample_bilinear,
    sphere_uv,
    spherical_projection_uv,
)
from cubicbrdf.render.meshes import Mesh, load_mesh_file, plane_mesh, teapot_mesh, torus_mesh
from cubicbrdf.render.scene import (
    Camera,
    Light,
    Material,
    Scene,
    SceneObject,
    Sphere,
    builtin_scene,
    load_scene_file,
    scene_from_mapping,
)

W, H = 128, 96


# ------------------------------------------------------------ PNG files
def _raw_png(path: Path, depth: int, colour: int, rows: np.ndarray) -> None:
    """A PNG written by hand (Pillow cannot write 16-bit colour): filter 0 on every row."""
    h, w = rows.shape[:2]
    body = rows.astype(">u2" if depth == 16 else "u1").reshape(h, -1).tobytes()
    stride = len(body) // h
    raw = b"".join(b"\x00" + body[i * stride:(i + 1) * stride] for i in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def test_8_bit_and_16_bit_greyscale_decode_to_value_over_full_scale(tmp_path):
    codes8 = np.array([[0, 1, 128, 255]], np.uint8)
    Image.fromarray(codes8).save(tmp_path / "g8.png")
    m8 = load_exponent_map(tmp_path / "g8.png", "perceptual")
    np.testing.assert_array_equal(m8.values, (codes8 / 255.0).astype(np.float32))
    assert m8.convention == "perceptual" and "8-bit" in m8.source
    codes16 = np.array([[0, 1, 32768, 65535], [257, 1000, 40000, 65534]], np.uint16)
    Image.fromarray(codes16).save(tmp_path / "g16.png")
    m16 = load_exponent_map(tmp_path / "g16.png")
    np.testing.assert_array_equal(m16.values, (codes16 / 65535.0).astype(np.float32))
    assert "16-bit" in m16.source
    # a hand-written 16-bit greyscale PNG decodes the same (big-endian samples)
    _raw_png(tmp_path / "raw16.png", 16, 0, codes16)
    np.testing.assert_array_equal(load_exponent_map(tmp_path / "raw16.png").values, m16.values)
    # 16 bits resolve what 8 bits cannot: 1/65535 steps
    assert m16.values[0, 1] > 0 and float(m16.values[0, 1]) == pytest.approx(1 / 65535)


def test_colour_pngs_need_a_channel(tmp_path):
    rgba = np.zeros((2, 3, 4), np.uint8)
    rgba[..., 0], rgba[..., 1], rgba[..., 2], rgba[..., 3] = 10, 20, 30, 40
    Image.fromarray(rgba).save(tmp_path / "rgba.png")
    Image.fromarray(rgba[..., :3]).save(tmp_path / "rgb.png")
    Image.fromarray(np.stack([rgba[..., 0], rgba[..., 3]], -1), "LA").save(tmp_path / "la.png")
    assert float(load_exponent_map(tmp_path / "rgba.png", channel="g").values[0, 0]) == pytest.approx(20 / 255)
    assert float(load_exponent_map(tmp_path / "rgba.png", channel="A").values[0, 0]) == pytest.approx(40 / 255)
    assert float(load_exponent_map(tmp_path / "rgb.png", channel="b").values[0, 0]) == pytest.approx(30 / 255)
    assert float(load_exponent_map(tmp_path / "la.png").values[0, 0]) == pytest.approx(10 / 255)
    assert float(load_exponent_map(tmp_path / "la.png", channel="a").values[0, 0]) == pytest.approx(40 / 255)
    with pytest.raises(ValueError, match=r"rgb.png' is RGB: say which channel .*'r', 'g', 'b'"):
        load_exponent_map(tmp_path / "rgb.png")
    with pytest.raises(ValueError, match=r"has no channel 'a'; it has 'r', 'g', 'b'"):
        load_exponent_map(tmp_path / "rgb.png", channel="a")
    with pytest.raises(ValueError, match=r"unknown channel 'x'"):
        load_exponent_map(tmp_path / "rgb.png", channel="x")


def test_unreadable_maps_are_refused_naming_the_file(tmp_path):
    _raw_png(tmp_path / "rgb16.png", 16, 2, np.zeros((2, 2, 3), np.uint16))
    with pytest.raises(ValueError, match=r"rgb16.png' is a 16-bit RGB PNG; maps are 8-bit .* or 16-bit greyscale"):
        load_exponent_map(tmp_path / "rgb16.png", channel="r")
    Image.fromarray(np.zeros((2, 2), np.uint8)).convert("P").save(tmp_path / "p.png")
    with pytest.raises(ValueError, match="palette PNG"):
        load_exponent_map(tmp_path / "p.png")
    Image.fromarray(np.zeros((2, 2), bool)).save(tmp_path / "bits.png")
    with pytest.raises(ValueError, match="1-bit greyscale PNG"):
        load_exponent_map(tmp_path / "bits.png")
    (tmp_path / "fake.png").write_bytes(b"GIF89a not a png at all, but long enough....")
    with pytest.raises(ValueError, match="fake.png' is not a PNG file"):
        load_exponent_map(tmp_path / "fake.png")
    Image.fromarray(np.zeros((2, 2), np.uint8)).save(tmp_path / "g.jpg", format="PNG")
    with pytest.raises(ValueError, match=r"g.jpg' must be a .png file"):
        load_exponent_map(tmp_path / "g.jpg")
    with pytest.raises(FileNotFoundError, match="nosuch.png' does not exist"):
        load_exponent_map(tmp_path / "nosuch.png")
    Image.fromarray(np.zeros((4, 4), np.uint8)).save(tmp_path / "cut.png")
    (tmp_path / "cut.png").write_bytes((tmp_path / "cut.png").read_bytes()[:40])
    with pytest.raises(ValueError, match="cut.png' could not be decoded"):
        load_exponent_map(tmp_path / "cut.png")
    _raw_png(tmp_path / "wide.png", 8, 0, np.zeros((1, 8193), np.uint8))
    with pytest.raises(ValueError, match=r"8193x1; the largest side is 8192"):
        load_exponent_map(tmp_path / "wide.png")
    _raw_png(tmp_path / "empty.png", 8, 0, np.zeros((1, 0), np.uint8))  # a header of width 0
    with pytest.raises(ValueError, match=r"empty.png' is 0x1; a side of 0 pixels is no image"):
        load_exponent_map(tmp_path / "empty.png")
    with pytest.raises(ValueError, match="unknown convention 'roughness'"):
        load_exponent_map(tmp_path / "wide.png", "roughness")


# ------------------------------------------------------------ sampling and patterns
def _gl_bilinear(img: np.ndarray, u: float, v: float) -> float:
    """GL's LINEAR filter written out texel by texel (REPEAT in u, CLAMP_TO_EDGE in v, row 0 = v 1)."""
    h, w = img.shape
    x, y = u * w - 0.5, (1 - v) * h - 0.5  # y in image rows, from the top
    total = 0.0
    for i in (math.floor(x), math.floor(x) + 1):
        for j in (math.floor(y), math.floor(y) + 1):
            weight = (1 - abs(x - i)) * (1 - abs(y - j))
            total += weight * img[min(max(j, 0), h - 1), i % w]
    return total


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 6), st.integers(1, 6)), elements=st.floats(0, 1)),
       st.floats(-2, 3), st.floats(-0.5, 1.5))
def test_bilinear_sampling_is_gls_linear_filter(img, u, v):
    assert float(sample_bilinear(img, u, v)) == pytest.approx(_gl_bilinear(img, u, v), abs=1e-12)


def test_texel_centres_give_the_texels_and_u_wraps():
    img = np.arange(12.0).reshape(3, 4) / 11
    for i in range(3):
        for j in range(4):
            assert float(sample_bilinear(img, (j + 0.5) / 4, 1 - (i + 0.5) / 3)) == pytest.approx(img[i, j])
    assert float(sample_bilinear(img, 0.0, 5 / 6)) == pytest.approx((img[0, 0] + img[0, 3]) / 2)  # wraps
    assert float(sample_bilinear(img, 1.3, 0.4)) == pytest.approx(float(sample_bilinear(img, 0.3, 0.4)))
    assert float(sample_bilinear(img, 0.125, 1.0)) == pytest.approx(img[0, 0])  # v clamps at the top row


def test_patterns():
    halves = pattern_map("stripes", count=2, low=0.1, high=0.4, resolution=8)
    assert np.all(halves.values[:, :4] == np.float32(0.1)) and np.all(halves.values[:, 4:] == np.float32(0.4))
    rows = pattern_map("stripes", count=2, direction="v", low=0.1, high=0.4, resolution=8).values
    assert np.all(rows[4:] == np.float32(0.1)) and np.all(rows[:4] == np.float32(0.4))  # v = 0 at the bottom
    checker = pattern_map("checker", count=2, resolution=4, low=0.0, high=1.0).values
    assert checker.tolist() == [[1, 1, 0, 0], [1, 1, 0, 0], [0, 0, 1, 1], [0, 0, 1, 1]]
    grad = pattern_map("gradient", low=0.2, high=0.6, resolution=16)
    np.testing.assert_allclose(grad.values[0], 0.2 + 0.4 * (np.arange(16) + 0.5) / 16, rtol=1e-6)
    noise = pattern_map("noise", count=5, seed=7, low=0.3, high=0.5)
    assert noise.values.shape == (5, 5) and noise.values.min() >= 0.3 and noise.values.max() <= 0.5
    np.testing.assert_array_equal(noise.values, pattern_map("noise", count=5, seed=7, low=0.3, high=0.5).values)
    assert not np.array_equal(noise.values, pattern_map("noise", count=5, seed=8, low=0.3, high=0.5).values)
    ends = exponent_from_roughness(np.array([grad.values.max(), grad.values.min()], np.float64))  # alpha: n falls
    assert grad.exponent_range() == pytest.approx(ends.tolist(), rel=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    ({"pattern": "dots"}, "unknown pattern 'dots'"),
    ({"pattern": "stripes", "direction": "w"}, "unknown direction 'w'"),
    ({"pattern": "stripes", "low": 1.5}, r"low must be within \[0, 1\]"),
    ({"pattern": "stripes", "high": "x"}, "high must be a number"),
    ({"pattern": "noise", "count": 0}, "count must be >= 1"),
    ({"pattern": "checker", "count": 2.5}, "count must be an integer"),
    ({"pattern": "gradient", "resolution": 9000}, "resolution must be >= 1 and <= 8192"),
    ({"pattern": "stripes", "convention": "ggx"}, "unknown convention 'ggx'"),
    # a parameter the pattern does not take is an error, not ignored
    ({"pattern": "stripes", "seed": 3}, r"seed does not apply to pattern 'stripes' \(only to 'noise'\), got seed=3"),
    ({"pattern": "checker", "direction": "v"}, "direction does not apply to pattern 'checker'"),
    ({"pattern": "noise", "resolution": 4}, "resolution does not apply to pattern 'noise'"),
    ({"pattern": "gradient", "count": 3}, "count does not apply to pattern 'gradient'"),
])
def test_pattern_errors_name_the_parameter(kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        pattern_map(**kwargs)


def test_map_values_are_checked():
    with pytest.raises(ValueError, match=r"within \[0, 1\], got 1.5"):
        ExponentMap(np.array([[0.5, 1.5]]))
    with pytest.raises(ValueError, match="2-D image"):
        ExponentMap(np.zeros(4))


# ------------------------------------------------------------ texture coordinates of every shape
def test_sphere_uv_is_longitude_latitude():
    theta = np.linspace(-math.pi + 0.01, math.pi - 0.01, 9)
    lat = np.linspace(-1.5, 1.5, 7)
    t, la = np.meshgrid(theta, lat)
    nrm = np.stack([np.cos(la) * np.sin(t), np.sin(la), np.cos(la) * np.cos(t)], -1)
    uv = sphere_uv(nrm)
    np.testing.assert_allclose(uv[..., 0], 0.5 + t / (2 * math.pi), atol=1e-12)
    np.testing.assert_allclose(uv[..., 1], 0.5 + la / math.pi, atol=1e-12)


def test_torus_uv_are_its_two_angles():
    mesh = torus_mesh(1.0, 0.3, 24)
    phi, theta = 2 * math.pi * mesh.uvs[:, 0].astype(float), 2 * math.pi * mesh.uvs[:, 1].astype(float)
    expected = np.stack([(1 + 0.3 * np.cos(theta)) * np.cos(phi), 0.3 * np.sin(theta),
                         (1 + 0.3 * np.cos(theta)) * np.sin(phi)], -1)
    np.testing.assert_allclose(mesh.positions, expected, atol=1e-5)
    assert mesh.uvs.min() == 0 and mesh.uvs.max() == 1


def test_plane_uv_are_planar_and_teapot_uv_are_patch_parameters():
    plane = plane_mesh(4.0)
    np.testing.assert_allclose(plane.uvs[:, 0], (plane.positions[:, 0] + 2) / 4)
    np.testing.assert_allclose(plane.uvs[:, 1], (2 - plane.positions[:, 2]) / 4)
    tea = teapot_mesh(4)
    assert tea.uvs.shape == (32 * 25, 2) and tea.uvs.min() == 0 and tea.uvs.max() == 1
    grid = np.linspace(0, 1, 5)
    np.testing.assert_allclose(tea.uvs[:25], np.stack(np.meshgrid(grid, grid, indexing="ij"), -1).reshape(-1, 2))
    moved = tea.transformed(np.diag([2.0, 2.0, 2.0, 1.0]))
    np.testing.assert_array_equal(moved.uvs, tea.uvs)  # transforms keep the UVs


def test_mesh_files_keep_their_uvs_else_a_spherical_projection(tmp_path):
    import trimesh

    box = trimesh.creation.box()
    uv = np.random.default_rng(1).random((len(box.vertices), 2))
    box.visual = trimesh.visual.TextureVisuals(uv=uv)
    box.export(tmp_path / "box.obj")
    mesh = load_mesh_file(tmp_path / "box.obj")
    # every vertex's (position, uv) pair is one of the file's
    rows = np.hstack([box.vertices, uv])
    for row in np.hstack([mesh.positions, mesh.uvs]).astype(np.float64):
        assert np.abs(rows - row).max(axis=1).min() < 1e-6
    trimesh.creation.box().export(tmp_path / "box.stl")  # STL has no UVs
    plain = load_mesh_file(tmp_path / "box.stl")
    np.testing.assert_allclose(plain.uvs, spherical_projection_uv(plain.positions), atol=1e-6)
    # a mesh made in code without UVs gets the fallback when it carries a map
    bare = Mesh(plain.positions, plain.normals, plain.faces)
    obj = SceneObject("bare", bare, Material(), pattern_map("checker"))
    np.testing.assert_allclose(obj.shape.uvs, spherical_projection_uv(bare.positions), atol=1e-6)
    assert SceneObject("no map", bare).shape.uvs is None


# ------------------------------------------------------------ scenes and scene files
def test_render_n_overrides_only_objects_without_a_map():
    scene = builtin_scene("default")
    mapped = [o.name for o in scene.objects if o.mapped]
    assert mapped == ["gloss-striped sphere"]
    over = scene.with_overrides("schlick", 77.0)
    for old, new in zip(scene.objects, over.objects):
        assert new.material.model == "schlick"
        assert new.exponent_map is old.exponent_map
        assert new.material.n == (old.material.n if old.mapped else 77.0)


def _doc(exponent_map, material=None):
    obj = {"shape": "sphere", "center": [0, 0, 0], "radius": 1, "exponent_map": exponent_map}
    if material is not None:
        obj["material"] = material
    return {"camera": {"eye": [0, 0, 4]}, "lights": [{"type": "directional", "direction": [0, 0, 1]}], "objects": [obj]}


def test_scene_files_take_a_png_relative_to_the_file_or_a_pattern(tmp_path):
    (tmp_path / "maps").mkdir()
    Image.fromarray(np.array([[0, 65535]], np.uint16)).save(tmp_path / "maps" / "g.png")
    (tmp_path / "s.toml").write_text(
        '[camera]\neye = [0, 0, 4]\n[[objects]]\nshape = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'
        'exponent_map = { file = "maps/g.png", convention = "gloss" }\n'
        '[[objects]]\nshape = "torus"\nexponent_map = { pattern = "checker", count = 4, low = 0.1, high = 0.3 }\n')
    scene = load_scene_file(tmp_path / "s.toml")
    a, b = scene.objects
    assert a.exponent_map.convention == "gloss" and a.exponent_map.values.tolist() == [[0.0, 1.0]]
    assert b.exponent_map.convention == "alpha" and "checker(count=4" in b.exponent_map.source
    assert b.shape.uvs is not None


@pytest.mark.parametrize("exponent_map, material, error, message", [
    ({"pattern": "stripes", "file": "x.png"}, None, ValueError, r"objects\[0\].exponent_map: give exactly one of 'file'"),
    ({"convention": "gloss"}, None, ValueError, r"objects\[0\].exponent_map: give exactly one"),
    ({"pattern": "stripes", "colour": 1}, None, ValueError, r"objects\[0\].exponent_map: unknown key\(s\) 'colour'"),
    ({"pattern": "spots"}, None, ValueError, r"objects\[0\].exponent_map.pattern: unknown pattern 'spots'"),
    ({"pattern": "stripes", "convention": "ggx"}, None, ValueError,
     r"objects\[0\].exponent_map.convention: unknown convention 'ggx'"),
    ({"pattern": "stripes", "low": -1}, None, ValueError, r"objects\[0\].exponent_map.low: low must be within"),
    ({"pattern": "stripes", "low": 10**400}, None, ValueError,
     (r"^objects\[0\].exponent_map.low: low must be within \[0, 1\] \(a value of the 'alpha' convention\), "
      r"got a 401-digit integer$")),
    ({"pattern": "stripes", "high": -10**400}, None, ValueError,
     r"^objects\[0\].exponent_map.high: high must be within .*, got a negative 401-digit integer$"),
    ({"pattern": "stripes", "count": "4"}, None, TypeError, r"objects\[0\].exponent_map.count: count must be an integer"),
    ({"file": 3}, None, TypeError, r"objects\[0\].exponent_map.file must be a path string"),
    ({"file": "nosuch.png"}, None, FileNotFoundError, r"objects\[0\].exponent_map.file: exponent map .*nosuch.png"),
    ("stripes", None, TypeError, r"objects\[0\].exponent_map must be a table/object"),
    ({"pattern": "stripes"}, {"n": 20}, ValueError, r"objects\[0\]: material.n and exponent_map both give the exponent"),
])
def test_scene_file_errors_name_the_key_and_value(exponent_map, material, error, message):
    with pytest.raises(error, match=message):
        scene_from_mapping(_doc(exponent_map, material))


def test_scene_file_map_errors_from_a_file_say_which_file(tmp_path):
    (tmp_path / "s.json").write_text(json.dumps(_doc({"pattern": "stripes", "direction": "up"})))
    with pytest.raises(ValueError, match=r"scene file '.*s.json': objects\[0\].exponent_map.direction: unknown direction"):
        load_scene_file(tmp_path / "s.json")


# ------------------------------------------------------------ the highlight follows the map
def half_and_half_scene(model: str = "combined") -> Scene:
    """A sphere lit from the camera: its highlight sits on the meridian u = 0.5, where a two-stripe map
    changes from alpha 0.05 (n = 798, left half, x < 0) to alpha 0.4 (n = 10.5, right half)."""
    halves = pattern_map("stripes", "alpha", count=2, low=0.05, high=0.4, resolution=64)
    ball = SceneObject("halves", Sphere((0.0, 0.0, 0.0), 1.0), Material(model, k_a=0.0, k_d=0.2, k_s=0.8), halves)
    cam = Camera(eye=(0.0, 0.0, 4.0), fov=35.0)
    return Scene(cam, (Light("point", (0.0, 0.0, 4.0)),), (ball,), ambient=(0.0, 0.0, 0.0))


def _uniform(scene: Scene, r: float) -> Scene:
    obj = scene.objects[0]
    n = float(exponent_from_roughness(r, obj.exponent_map.convention))
    return replace(scene, objects=(replace(obj, exponent_map=None, material=replace(obj.material, n=n)),))


def _halves(frame_linear, alpha, scene, width, height):
    """Pixels of the left and right halves at least two texels of u away from the boundaries."""
    d = scene.camera.ray_directions(width, height)
    eye = np.asarray(scene.camera.eye)
    b = d @ eye
    disc = b * b - (eye @ eye - 1.0)
    t = -b - np.sqrt(np.maximum(disc, 0))
    u = sphere_uv(eye + t[..., None] * d)[..., 0]
    inside = (alpha == 1) & (disc > 0)
    margin = 2 / 64
    return inside & (u < 0.5 - margin) & (u > margin), inside & (u > 0.5 + margin) & (u < 1 - margin)


def _check_map_changes_the_highlight_where_it_says(render):
    scene = half_and_half_scene()
    mapped, alpha = render(scene)
    glossy, _ = render(_uniform(scene, 0.05))
    rough, _ = render(_uniform(scene, 0.4))
    left, right = _halves(mapped, alpha, scene, W, H)
    assert left.sum() > 500 and right.sum() > 500
    # each half is the uniform render of its own exponent
    np.testing.assert_allclose(mapped[left], glossy[left], atol=2e-3)
    np.testing.assert_allclose(mapped[right], rough[right], atol=2e-3)
    assert np.abs(mapped[right] - glossy[right]).max() > 0.1  # and not the other one
    # the highlight is narrow on the glossy half, broad on the rough one
    spec = mapped.max(axis=2) - 0.2  # k_d N.L <= 0.2; above it the specular term shows
    wide, narrow = int((spec[right] > 0.1).sum()), int((spec[left] > 0.1).sum())
    assert wide > 10 * max(narrow, 1), (wide, narrow)
    return mapped


def test_cpu_map_changes_the_highlight_where_it_says():
    def render(scene):
        frame = render_cpu(scene, W, H)
        return frame.linear, frame.alpha
    _check_map_changes_the_highlight_where_it_says(render)


def test_cpu_renders_models_without_in_shader_coefficients_on_maps():
    frame = render_cpu(half_and_half_scene("combined:monomial"), 32, 24)
    assert np.all(np.isfinite(frame.linear)) and frame.linear.max() > 0.1


# ------------------------------------------------------------ metrics
def test_metrics_json_reports_the_map_and_compares_on_its_pixels():
    scene = half_and_half_scene()
    plain = SceneObject("plain", Sphere((2.2, 0.0, -1.0), 0.6), Material("combined", 40.0))
    scene = replace(scene, objects=scene.objects + (plain,))
    result = compare_models(scene, ["combined", "schlick"], backend=Backend("cpu"), width=64, height=48, n=90.0)
    doc = json.loads(json.dumps(result.to_json()))
    halves, other = doc["objects"]
    assert halves["n"] is None and halves["exponent_map"]["convention"] == "alpha"
    assert halves["exponent_map"]["n_range"] == pytest.approx([10.5, 798.0], rel=1e-5)
    assert other["n"] == 90.0 and other["exponent_map"] is None  # --n sets the unmapped object only
    assert halves["pixels"] > 100 and other["pixels"] > 10
    for label in ("combined", "schlick"):
        region = doc["models"][label]["mapped_pixels"]
        assert region["pixels"] == halves["pixels"]
        mask = render_cpu(scene, 64, 48).object_index == 0
        diff = np.abs(result.linear[label].astype(float) - result.linear["exact"].astype(float))[mask]
        assert region["max_abs_linear"] == pytest.approx(diff.max()) and region["mean_abs_linear"] == pytest.approx(diff.mean())
    assert doc["models"]["schlick"]["mapped_pixels"]["max_abs_linear"] > doc["models"]["combined"]["mapped_pixels"]["max_abs_linear"]


def test_scenes_without_maps_have_no_mapped_metrics():
    result = compare_models(builtin_scene("spheres"), ["combined"], backend=Backend("cpu"), width=32, height=24,
                            reference=True)
    assert "mapped_pixels" not in result.metrics["combined"]
    assert all(o["exponent_map"] is None and o["n"] is not None for o in result.to_json()["objects"])


# ------------------------------------------------------------ GL
@pytest.fixture
def renderer(gl):
    from cubicbrdf.render.gl import Renderer

    with Renderer(gl, samples=4) as r:
        yield r


@pytest.mark.gl
def test_gl_map_changes_the_highlight_where_it_says(renderer):
    def render(scene):
        frame = renderer.render(scene, W, H)
        return frame.linear, frame.alpha
    _check_map_changes_the_highlight_where_it_says(render)


@pytest.mark.gl
@pytest.mark.parametrize("model, exponent_map", [
    ("combined", pattern_map("stripes", "gloss", count=8, low=0.2, high=0.85)),
    ("combined", pattern_map("noise", "alpha", count=12, seed=3, low=0.05, high=0.5)),
    ("rational4", pattern_map("checker", "perceptual", count=6, low=0.2, high=0.7)),
    ("power_k", pattern_map("gradient", "gloss", direction="v", low=0.1, high=0.9)),
])
def test_gl_agrees_with_the_cpu_on_a_mapped_sphere(renderer, model, exponent_map):
    from test_render_gl import check_agreement

    ball = SceneObject("ball", Sphere((0.0, 0.0, 0.0), 1.0), Material(model, k_d=0.5, k_s=0.5), exponent_map)
    scene = Scene(Camera(eye=(0.0, 0.3, 4.0), fov=35.0),
                  (Light("point", (-3.0, 3.0, 4.0)), Light("directional", (1.0, 0.5, 1.0), intensity=0.5)), (ball,))
    gl_frame, cpu_frame = renderer.render(scene, W, H), render_cpu(scene, W, H)
    result = check_agreement(gl_frame, cpu_frame, scene)  # the GL-vs-CPU tolerance of every other scene
    both = (gl_frame.alpha == 1) & (cpu_frame.alpha == 1)
    assert result["highlight_pixels"] > 50
    diff = np.abs(gl_frame.linear[both] - cpu_frame.linear[both])
    # GLSL's asin for the latitude was off by 3.9e-4 rad on llvmpipe: 1.3e-2 at the checker's edges; atan 1e-4
    assert diff.mean() < 2e-5 and diff.max() < 2e-3, (float(diff.mean()), float(diff.max()))


@pytest.mark.gl
def test_gl_object_index_and_mapped_meshes(renderer):
    scene = builtin_scene("default")
    frame = renderer.render(scene, 160, 90)
    cpu_like = {i for i, o in enumerate(scene.objects)}
    assert set(np.unique(frame.object_index)) - {-1} == cpu_like  # every object in view, by its index
    assert (frame.object_index == -1).mean() < 0.05  # only shared edge pixels
    # a map on meshes (the torus's angles, the plane, the teapot's patches) changes them, and only them
    checker = pattern_map("checker", "gloss", count=6, low=0.1, high=0.9)
    objects = tuple(replace(o, exponent_map=checker) if o.name in ("torus", "teapot", "ground") else o
                    for o in scene.objects)
    mapped = renderer.render(replace(scene, objects=objects), 160, 90)
    np.testing.assert_array_equal(mapped.object_index, frame.object_index)
    for i, o in enumerate(scene.objects):
        inside = frame.object_index == i
        changed = np.abs(mapped.linear[inside] - frame.linear[inside]).max()
        assert (changed > 0.02) if o.name in ("torus", "teapot", "ground") else (changed == 0), (o.name, changed)


@pytest.mark.gl
def test_gl_renders_a_map_with_a_monomial_form_as_the_cpu_does(renderer):
    # the paper's formulas computed per fragment in float32 (glsl/from_n.glsl) against the CPU's float64
    # coefficients: at n = 798 and 10.5 the monomial form's float32 error is small
    scene = half_and_half_scene("combined:monomial")
    gl, cpu = renderer.render(scene, 64, 48), render_cpu(scene, 64, 48)
    inside = (gl.alpha >= 1.0) & (cpu.alpha >= 1.0)
    assert inside.sum() > 500
    assert np.abs(gl.linear[inside] - cpu.linear[inside]).mean() < 1e-5  # measured 8.8e-7 (stable: 2.2e-7)


@pytest.mark.gl
def test_gl_metrics_report_the_default_scenes_mapped_sphere(gl):
    backend = Backend("gl", samples=4)
    try:
        result = compare_models(builtin_scene("default"), ["combined"], backend=backend, width=96, height=54,
                                reference=True)
    finally:
        backend.close()
    mapped = [o for o in result.objects if o["exponent_map"] is not None]
    assert [o["name"] for o in mapped] == ["gloss-striped sphere"] and mapped[0]["pixels"] > 50
    region = result.metrics["combined"]["mapped_pixels"]
    assert region["pixels"] == mapped[0]["pixels"] and 0 < region["max_abs_linear"] < 0.2


# ------------------------------------------------------------ the render command
MAPPED_SCENE = '''[camera]
eye = [0, 0.3, 4]
fov = 40
[[lights]]
type = "point"
position = [-3, 3, 4]
[[objects]]
name = "mapped"
shape = "sphere"
center = [-0.6, 0, 0]
radius = 0.5
exponent_map = { pattern = "stripes", convention = "gloss", count = 6, low = 0.2, high = 0.8 }
[[objects]]
name = "plain"
shape = "sphere"
center = [0.6, 0, 0]
radius = 0.5
material = { n = 20 }
'''


def test_render_command_reports_the_map_and_n_sets_only_the_other_objects(tmp_path, capsys):
    from cubicbrdf.cli import main

    (tmp_path / "s.toml").write_text(MAPPED_SCENE)
    args = ["render", "--scene", str(tmp_path / "s.toml"), "--backend", "cpu", "--size", "48x32",
            "--models", "exact,combined", "--n", "300", "-o", str(tmp_path / "g.png"), "--metrics", str(tmp_path / "m.json")]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "exponent map on 'mapped': pattern stripes(count=6" in out and "convention gloss" in out
    assert "on mapped pixels" in out
    doc = json.loads((tmp_path / "m.json").read_text())
    mapped, plain = doc["objects"]
    assert mapped["n"] is None and mapped["exponent_map"]["n_range"] == pytest.approx([8192 ** 0.2, 8192 ** 0.8])
    assert plain["n"] == 300.0
    assert doc["models"]["combined"]["mapped_pixels"]["pixels"] == mapped["pixels"] > 0


@pytest.mark.parametrize("colour", [1, 5, 7, 255])
def test_a_colour_type_png_does_not_define_is_refused_naming_file_and_type(tmp_path, capsys, colour):
    """Colour type 7 once got a bare KeyError: 'cubicbrdf: error: 7'."""
    from cubicbrdf.cli import main

    _raw_png(tmp_path / "odd.png", 8, colour, np.zeros((2, 2), np.uint8))
    message = (f"exponent map {str(tmp_path / 'odd.png')!r} has PNG colour type {colour}, which PNG does not define "
               "(valid: 0 greyscale, 2 RGB, 3 palette, 4 greyscale + alpha, 6 RGBA)")
    with pytest.raises(ValueError) as info:
        load_exponent_map(tmp_path / "odd.png", channel="r")
    assert str(info.value) == message
    (tmp_path / "s.toml").write_text(MAPPED_SCENE.replace(
        'pattern = "stripes", convention = "gloss", count = 6, low = 0.2, high = 0.8', 'file = "odd.png", channel = "r"'))
    code = main(["render", "--scene", str(tmp_path / "s.toml"), "--backend", "cpu", "-o", str(tmp_path / "g.png")])
    err = capsys.readouterr().err
    assert code == 2 and err == (f"cubicbrdf render: error: scene file {str(tmp_path / 's.toml')!r}: "
                                 f"objects[0].exponent_map.file: {message}\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["odd.png", "s.toml"]


def test_render_command_refuses_a_bad_map_and_writes_nothing(tmp_path, capsys):
    from cubicbrdf.cli import main

    (tmp_path / "s.toml").write_text(MAPPED_SCENE.replace('count = 6', 'count = 0'))
    code = main(["render", "--scene", str(tmp_path / "s.toml"), "--backend", "cpu", "-o", str(tmp_path / "g.png")])
    assert code != 0
    assert r"objects[0].exponent_map.count: count must be >= 1" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.gl
def test_gl_plane_reads_its_map_where_its_uvs_say(renderer):
    """A plane seen from straight above (image left = -x = u 0): a two-stripe map along u is the glossy
    render on the image's left half and the rough one on its right; along v, on its top and bottom."""
    light = (Light("point", (0.0, 1.5, 0.0)),)
    cam = Camera(eye=(0.0, 3.0, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0), fov=30.0)
    for direction in ("u", "v"):
        halves = pattern_map("stripes", "gloss", count=2, low=0.9, high=0.3, direction=direction, resolution=64)
        plane = SceneObject("floor", plane_mesh(2.0), Material("combined", k_a=0.0, k_d=0.1, k_s=0.9), halves)
        scene = Scene(cam, light, (plane,), ambient=(0.0, 0.0, 0.0))
        mapped = renderer.render(scene, 96, 96)
        glossy = renderer.render(_uniform(scene, 0.9), 96, 96).linear
        rough = renderer.render(_uniform(scene, 0.3), 96, 96).linear
        first, second = (np.s_[:, :40], np.s_[:, 56:]) if direction == "u" else (np.s_[56:, :], np.s_[:40, :])
        assert mapped.alpha[first].min() == 1 and mapped.alpha[second].min() == 1  # the plane fills both
        np.testing.assert_allclose(mapped.linear[first], glossy[first], atol=2e-3)  # u < 0.5 (v < 0.5: bottom)
        np.testing.assert_allclose(mapped.linear[second], rough[second], atol=2e-3)
        assert np.abs(glossy[second] - rough[second]).max() > 0.05  # the two differ there


@pytest.mark.gl
def test_gl_object_index_without_msaa_matches_the_cpu(gl):
    from cubicbrdf.render.gl import Renderer

    scene = builtin_scene("spheres")
    with Renderer(gl, samples=1) as r:
        frame = r.render(scene, 96, 54)
    cpu = render_cpu(scene, 96, 54)
    same = (frame.object_index == cpu.object_index).mean()
    assert same > 0.995, same  # one sample a pixel on both: only silhouette pixels may differ
    assert set(np.unique(frame.object_index)) == set(range(len(scene.objects))) | {-1}


@pytest.mark.gl
def test_gl_early_out_renders_mapped_objects_the_same(gl):
    from cubicbrdf.render.gl import Renderer

    scene = builtin_scene("default").with_overrides("poly8")  # poly8 declares a support
    with Renderer(gl) as plain, Renderer(gl, early_out=True) as skipping:
        a, b = plain.render(scene, 160, 90), skipping.render(scene, 160, 90)
    assert (a.object_index == 7).sum() > 100  # the gloss-striped sphere is in view
    np.testing.assert_array_equal(a.linear, b.linear)
