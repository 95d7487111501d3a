"""Physical shading (--shading physical) in the GL and CPU renderers, Mitsuba against the rasteriser, the CLI's
mitsuba backend and OpenEXR output."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from _support import require
from cubicbrdf.cli import main
from cubicbrdf.render.cpu import render_cpu
from cubicbrdf.render.exr import read_exr
from cubicbrdf.render.scene import Camera, Light, Material, Scene, SceneObject, Sphere, builtin_scene


def _physical(name, model=None):
    scene = replace(builtin_scene(name), shading="physical")
    return scene if model is None else scene.with_overrides(model)


@pytest.fixture
def mitsuba():
    try:
        import drjit as dr
        import mitsuba as mi

        mi.set_variant("llvm_ad_rgb")
        dr.llvm.Float([1.0]).numpy()
    except Exception as exc:  # noqa: BLE001 - no mitsuba, or no usable libLLVM
        require("Mitsuba 3 with llvm_ad_rgb", str(exc))
    return mi


# -- GL against the CPU ray-caster, both physical ----------------------------------------------------------
@pytest.mark.gl
@pytest.mark.parametrize("model", ["exact", "combined", "poly8", "power_k4"])
def test_gl_and_cpu_agree_in_physical_shading(gl, model):
    from cubicbrdf.render.gl import Renderer

    scene = _physical("spheres", model)
    with Renderer(gl, samples=1) as r:
        g = r.render(scene, 160, 90)
    c = render_cpu(scene, 160, 90)
    both = (g.object_index >= 0) & (g.object_index == c.object_index)
    assert both.sum() > 1500
    d = np.abs(g.linear - c.linear)[both]
    # float32 shading against float64: relative 1e-4 at the sharpest highlight (n = 512), mean 1e-6
    assert d.max() <= 2e-4 * c.linear[both].max() + 1e-6 and d.mean() < 2e-6, (d.max(), d.mean())


def _phong_spheres(model, mapped=False):
    """The spheres scene with every material Phong (R.V), physical; optionally one sphere with a gloss map."""
    from cubicbrdf.render.exponent_maps import pattern_map

    scene = _physical("spheres", model)
    objects = [replace(o, material=replace(o.material, cosine="phong")) for o in scene.objects]
    if mapped:
        objects[0] = replace(objects[0], exponent_map=pattern_map("stripes", "gloss", low=0.2, high=0.85, count=6))
    return replace(scene, objects=tuple(objects))


@pytest.mark.gl
@pytest.mark.parametrize("model,mapped", [("exact", False), ("combined", False), ("rational4", True)])
def test_gl_and_cpu_agree_on_phong_materials_in_physical_shading(gl, model, mapped):
    """A Phong material is physical.phong_brdf in both renderers (it was shaded with N.H, silently)."""
    from cubicbrdf.render.gl import Renderer

    scene = _phong_spheres(model, mapped)
    with Renderer(gl, samples=1) as r:
        g = r.render(scene, 160, 90)
    c = render_cpu(scene, 160, 90)
    blinn = render_cpu(_physical("spheres", model), 160, 90)
    both = (g.object_index >= 0) & (g.object_index == c.object_index)
    assert both.sum() > 1500
    d = np.abs(g.linear - c.linear)[both]
    if mapped:  # c_n from the shader's table, as in the mapped test below
        assert np.mean(d) < 1e-3 * np.mean(c.linear[both]) + 1e-6, np.mean(d)
    else:
        assert d.max() <= 2e-4 * c.linear[both].max() + 1e-6 and d.mean() < 2e-6, (d.max(), d.mean())
    # not vacuous: the Phong image differs from the Blinn one
    assert np.abs(c.linear - blinn.linear)[both].max() > 0.05 * c.linear[both].max()


def test_cpu_phong_material_is_phong_brdf():
    """One pixel by hand: the CPU's physical Phong shading is sum over lights of phong_brdf E max(N.L, 0)."""
    from cubicbrdf.physical import phong_brdf

    ball = SceneObject("ball", Sphere((0, 0, 0), 1.0), Material("combined", 30.0, cosine="phong", k_d=0.3, k_s=0.7))
    light = Light("point", (2, 3, 4), intensity=20.0)
    scene = Scene(Camera(eye=(0, 0, 4.0)), (light,), (ball,), shading="physical")
    c = render_cpu(scene, 33, 33)
    hit = np.array([0.0, 0.0, 1.0])  # the centre pixel sees the sphere's front point
    to_light = np.asarray(light.vector) - hit
    f = phong_brdf(hit, to_light, np.array([0, 0, 4.0]) - hit, 30.0, "combined",
                   specular=np.clip(np.multiply(0.7, ball.material.specular_color), 0, 1),
                   diffuse=np.clip(np.multiply(0.3, ball.material.diffuse_color), 0, 1))
    expected = f * np.asarray(light.radiance) / to_light.dot(to_light) * (to_light[2] / np.linalg.norm(to_light))
    np.testing.assert_allclose(c.linear[16, 16], expected, rtol=1e-6)


@pytest.mark.gl
def test_gl_mapped_object_physical_matches_the_cpu(gl):
    from cubicbrdf.render.exponent_maps import pattern_map
    from cubicbrdf.render.gl import Renderer

    ball = SceneObject("ball", Sphere((0, 0, 0), 1.0), Material("rational4", k_d=0.4, k_s=0.6),
                       pattern_map("stripes", "gloss", low=0.2, high=0.85, count=6, direction="u"))
    scene = Scene(Camera(eye=(0, 0.5, 4.0)), (Light("point", (2, 3, 4), intensity=20.0),), (ball,), shading="physical")
    with Renderer(gl, samples=1) as r:
        g = r.render(scene, 128, 96)
    c = render_cpu(scene, 128, 96)
    both = (g.object_index == 0) & (c.object_index == 0)
    d = np.abs(g.linear - c.linear)[both]
    # c_n from the shader's table (linear in log2 n, 128 entries) against the CPU's quadrature: within 1e-3 relative
    assert np.mean(d) < 1e-3 * np.mean(c.linear[both]) + 1e-6 and np.percentile(d, 99) < 0.02 * c.linear[both].max()


def test_physical_shading_has_no_seam_at_the_terminator():
    """n = 5, light at 90 degrees to the view: paper shading jumps where N.L changes sign, physical does not."""
    light = Light("directional", (1.0, 0.0, 0.0), intensity=3.0)
    ball = SceneObject("ball", Sphere((0, 0, 0), 1.0), Material("exact", 5.0, k_a=0.0, k_d=0.0, k_s=1.0))
    jumps = {}
    for shading in ("paper", "physical"):
        scene = Scene(Camera(eye=(0, 0, 4.0), fov=35.0), (light,), (ball,), ambient=(0, 0, 0), shading=shading)
        frame = render_cpu(scene, 401, 401)
        row = frame.linear[200, :, 0].astype(np.float64)  # the equator: N.L goes through 0 at the centre column
        step = np.abs(np.diff(row))[196:204]  # the steps across the terminator
        jumps[shading] = step.max() / row[frame.object_index[200] == 0].max()
    assert jumps["paper"] > 0.1  # the paper's model cuts a still-bright broad lobe at N.L = 0
    assert jumps["physical"] < 0.02, jumps


def test_scene_shading_is_checked_and_read_from_files():
    from cubicbrdf.render.scene import scene_from_mapping

    with pytest.raises(ValueError, match="unknown shading 'pbr'"):
        replace(builtin_scene("spheres"), shading="pbr")
    doc = {"camera": {"eye": [0, 0, 5]}, "lights": [{"type": "point", "position": [1, 1, 4]}],
           "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1}], "shading": "physical"}
    assert scene_from_mapping(doc).shading == "physical"


# -- Mitsuba against the rasteriser -------------------------------------------------------------------------
SIZE, SUPER = (96, 54), 8


def _gl_box_filtered(gl, scene):
    """The rasteriser's image under a box pixel filter: rendered SUPER x SUPER times larger, averaged per pixel."""
    from cubicbrdf.render.gl import Renderer

    w, h = SIZE
    with Renderer(gl, samples=1) as r:
        centre = r.render(scene, w, h)
        big = r.render(scene, w * SUPER, h * SUPER).linear
    return centre.object_index, big.reshape(h, SUPER, w, SUPER, 3).mean(axis=(1, 3))


@pytest.mark.slow
@pytest.mark.gl
@pytest.mark.parametrize("name", ["spheres", "default"])
@pytest.mark.parametrize("model", ["exact", "combined"])
def test_rasteriser_agrees_with_mitsuba_within_the_monte_carlo_noise(gl, mitsuba, name, model):
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    scene = _physical(name, model)
    index, reference = _gl_box_filtered(gl, scene)
    differences = []
    for spp in (16, 64):
        a = render_mitsuba(scene, *SIZE, spp=spp, seed=0)
        b = render_mitsuba(scene, *SIZE, spp=spp, seed=1)
        covered = (index >= 0) & (a.object_index == index)
        lit = covered & ~a.shadowed  # the rasteriser draws no shadows
        assert lit.sum() > 0.3 * covered.sum() > 0
        # the noise of one render (mean |X - E X|), measured from two independent ones: E|a - b| = sqrt 2 E|X - EX|
        noise = np.abs(a.linear - b.linear)[lit].mean() / np.sqrt(2)
        d = np.abs(reference - a.linear)[lit].mean()
        print(f"{name} {model} spp={spp}: mean |GL - Mitsuba| over {lit.sum()} lit covered pixels {d:.3e}, "
              f"Monte Carlo noise {noise:.3e}; in shadow ({(covered & a.shadowed).sum()} px) "
              f"{np.abs(reference - a.linear)[covered & a.shadowed].mean():.3e}")
        # within the noise (+25 %: the two estimates are themselves noisy) plus the supersampled reference's floor
        assert d <= 1.25 * noise + 2e-4, (spp, d, noise)
        differences.append(d)
    assert differences[1] < 0.75 * differences[0]  # and it shrinks as spp grows (1/sqrt(spp): 0.5)


@pytest.mark.slow
@pytest.mark.gl
def test_where_they_disagree_it_is_the_shadows_mitsuba_draws(gl, mitsuba):
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    scene = _physical("default", "exact")
    index, reference = _gl_box_filtered(gl, scene)
    a = render_mitsuba(scene, *SIZE, spp=64, seed=0)
    ground = (index == 0) & (a.object_index == 0)
    shadow, lit = ground & a.shadowed, ground & ~a.shadowed
    excess = (reference - a.linear).mean(axis=-1)
    # in the ground's shadows the rasteriser is brighter (it does not test visibility), outside them it is not
    assert excess[shadow].mean() > 5 * abs(excess[lit].mean())
    assert excess[shadow].mean() > 0


# -- the CLI ------------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_cli_mitsuba_backend_writes_png_exr_and_metrics(mitsuba, tmp_path, capsys):
    args = ["render", "--backend", "mitsuba", "--scene", "spheres", "--models", "exact,combined", "--size", "48x27",
            "--spp", "8", "-o", str(tmp_path / "g.png"), "--float-out", str(tmp_path / "f.exr"),
            "--metrics", str(tmp_path / "m.json")]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "mitsuba backend" in out and "physical shading" in out and "8 samples a pixel" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f-combined.exr", "f-exact.exr", "g.png", "m.json"]
    image = read_exr(tmp_path / "f-combined.exr")
    assert image.shape == (27, 48, 3) and image.dtype == np.float32 and np.all(np.isfinite(image))
    doc = json.loads((tmp_path / "m.json").read_text())
    assert doc["backend"] == "mitsuba" and doc["samples"] == 8 and "combined" in doc["models"]


@pytest.mark.gl
def test_cli_physical_shading_and_exr_on_gl(gl, tmp_path, capsys):
    args = ["render", "--shading", "physical", "--scene", "spheres", "--models", "combined", "--size", "40x30",
            "-o", str(tmp_path / "p.png"), "--float-out", str(tmp_path / "p.exr")]
    assert main(args) == 0
    assert "physical shading" in capsys.readouterr().out
    image = read_exr(tmp_path / "p.exr")
    assert image.shape == (30, 40, 3)
    npy = tmp_path / "p.npy"
    assert main([*args[:-2], "--float-out", str(npy), "-o", str(tmp_path / "q.png")]) == 0
    np.testing.assert_array_equal(np.load(npy), image)  # .exr keeps the float32 values exactly


@pytest.mark.parametrize("argv,message", [
    (["--spp", "16"], "--spp sets up Mitsuba; it needs --backend mitsuba"),
    (["--integrator", "path"], "--integrator sets up Mitsuba"),
    (["--backend", "mitsuba", "--shading", "paper"], "renders --shading physical only"),
    (["--backend", "mitsuba", "--spp", "0"], "--spp must be within 1..65536, got 0"),
    (["--backend", "mitsuba", "--frames", "3", "-o", "x.gif"], "does not go with --frames"),
])
def test_cli_refuses_bad_mitsuba_options(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(["render", "--scene", "spheres", *argv]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_the_path_integrator_adds_inter_reflections(mitsuba):
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    scene = _physical("default", "exact")
    direct = render_mitsuba(scene, 64, 36, spp=32, integrator="direct")
    path = render_mitsuba(scene, 64, 36, spp=32, integrator="path")
    covered = direct.object_index >= 0
    assert path.linear[covered].mean() > 1.02 * direct.linear[covered].mean()  # light bounced off the ground


def test_mitsuba_refuses_paper_shading_and_bad_spp(mitsuba):
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    with pytest.raises(ValueError, match="physical shading mode only"):
        render_mitsuba(builtin_scene("spheres"), 16, 9)
    with pytest.raises(ValueError, match="spp must be an integer within 1..65536, got 0"):
        render_mitsuba(_physical("spheres"), 16, 9, spp=0)
    with pytest.raises(ValueError, match="unknown integrator 'bdpt'"):
        render_mitsuba(_physical("spheres"), 16, 9, integrator="bdpt")


@pytest.mark.parametrize("seed", [-1, 2.5, True, 2**32])
def test_mitsuba_refuses_a_bad_seed(mitsuba, seed):
    """2.5 was truncated to 2 and -1 failed inside Mitsuba's parser."""
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    with pytest.raises(ValueError, match=rf"seed must be an integer within 0..4294967295, got {seed!r}"):
        render_mitsuba(_physical("spheres"), 8, 8, spp=1, seed=seed)


def test_mitsuba_takes_any_seed_of_32_bits(mitsuba):
    """seed 5000 made a pass seed (5000 x 1000003) beyond 32 bits: a TypeError deep in Dr.Jit."""
    from cubicbrdf.render.mitsuba_backend import render_mitsuba

    images = [render_mitsuba(_physical("spheres"), 8, 8, spp=2, seed=s).linear for s in (5000, 2**32 - 1, 5000)]
    assert all(np.all(np.isfinite(im)) for im in images)
    np.testing.assert_array_equal(images[0], images[2])  # a seed gives the same image again


def test_cli_physical_shading_follows_a_scene_files_phong_cosine(tmp_path, capsys):
    """cosine = 'phong' in physical shading is physical.phong_brdf (it was shaded as 'blinn' without a word)."""
    def scene(cosine):
        path = tmp_path / f"{cosine}.toml"
        path.write_text(f"""shading = "physical"
[camera]
eye = [0, 0, 4]
target = [0, 0, 0]
[[lights]]
type = "point"
position = [2, 3, 4]
intensity = 20
[[objects]]
name = "shiny"
shape = "sphere"
center = [0, 0, 0]
radius = 1
material = {{ model = "combined", n = 40, cosine = "{cosine}" }}
""")
        return path

    for cosine in ("phong", "blinn"):
        assert main(["render", "--scene", str(scene(cosine)), "--backend", "cpu", "--size", "24x24",
                     "-o", str(tmp_path / f"{cosine}.png"), "--float-out", str(tmp_path / f"{cosine}.npy")]) == 0
        assert capsys.readouterr().err == ""
    phong, blinn = np.load(tmp_path / "phong.npy"), np.load(tmp_path / "blinn.npy")
    assert np.abs(phong - blinn).max() > 0.05 * blinn.max()
