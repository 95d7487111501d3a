"""The moderngl renderer, and its agreement with the CPU ray-caster (needs GL: llvmpipe in CI).

Agreement over the pixels both images cover: mean
absolute difference of the 8-bit images <= 0.01 of full scale, <= 0.02 in
the highlights (exact specular term >= 0.1), and each highlight's peak on
the linear images within one pixel.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from cubicbrdf import LOBE_METHODS
from cubicbrdf.glsl import SHADER_LOBES, library_source
from cubicbrdf.render.image_diff import agreement
from cubicbrdf.render.cpu import render_cpu
from cubicbrdf.lobes import resolved_model
from cubicbrdf.render.gl import Renderer, _fragment_source, time_frames
from cubicbrdf.render.scene import Camera, Light, Material, Scene, SceneObject, Sphere, builtin_scene, load_scene_file

pytestmark = pytest.mark.gl

W, H = 128, 96


@pytest.fixture
def renderer(gl):
    with Renderer(gl, samples=4) as r:
        yield r


def test_fragment_shader_pastes_the_glsl_library():
    for key in ("exact", "combined", "schlick", "cubic:monomial"):
        lobe = SHADER_LOBES[key]
        for sphere in (False, True):
            src = _fragment_source(resolved_model(key), sphere)
            assert library_source([key]) in src
            assert f"uniform {lobe.struct} u_lobe;" in src and f"{lobe.function}(x, lobe)" in src
            assert f"{lobe.load}(u_lobe)" in src and "$" not in src


def test_default_scene_renders(renderer):
    scene = builtin_scene("default")
    frame = renderer.render(scene, W, H)
    assert frame.linear.shape == (H, W, 3) and frame.linear.dtype == np.float32
    assert np.all(np.isfinite(frame.linear)) and frame.linear.min() >= 0
    assert frame.alpha.min() > 0.99  # the ground plane covers the whole view
    assert frame.linear.max() > 0.5  # highlights
    # the teapot's red shows in the middle of the image
    mid = frame.linear[H // 3 : H // 2, W // 3 : W // 2]
    assert (mid[..., 0] > 1.5 * mid[..., 2]).mean() > 0.5


@pytest.mark.parametrize("key", sorted(SHADER_LOBES))
def test_every_lobe_model_renders(renderer, key):
    model, _, form = key.partition(":")
    options = {"form": form} if form else {}
    scene = builtin_scene("default").with_overrides(model, 64.0, **options)
    if not LOBE_METHODS[model].shader(**options).from_n:  # the monomial forms cannot follow an exponent map
        with pytest.raises(ValueError, match="gloss-striped sphere.*has no in-shader coefficients"):
            renderer.render(scene, 32, 24)
        scene = replace(scene, objects=tuple(o for o in scene.objects if not o.mapped))
    frame = renderer.render(scene, 32, 24)
    assert np.all(np.isfinite(frame.linear)) and frame.linear.max() > 0.2


def scene_for(model: str, cosine: str = "blinn", lights=None) -> Scene:
    scene = builtin_scene("spheres").with_overrides(model)
    if cosine != "blinn":
        scene = replace(scene, objects=tuple(replace(o, material=replace(o.material, cosine=cosine)) for o in scene.objects))
    return scene if lights is None else replace(scene, lights=tuple(lights))


def check_agreement(gl_frame, cpu_frame, scene) -> dict:
    covered = (gl_frame.alpha == 1.0) & (cpu_frame.alpha == 1.0)
    result = agreement(cpu_frame.linear, gl_frame.linear, covered, cpu_frame.exact_specular >= 0.1, scene.tonemap, scene.exposure)
    assert covered.sum() > 0.1 * covered.size
    assert result["mean_abs_8bit"] <= 0.01, result
    assert result["mean_abs_8bit_highlights"] <= 0.02, result
    assert result["max_peak_offset"] <= 1, result
    return result


@pytest.mark.parametrize("model, cosine", [("exact", "blinn"), ("combined", "blinn"), ("schlick", "blinn"),
                                           ("combined", "phong"), ("sg", "blinn"), ("power_k", "phong")])
def test_gl_agrees_with_the_cpu_ray_caster(renderer, model, cosine):
    scene = scene_for(model, cosine)
    result = check_agreement(renderer.render(scene, W, H), render_cpu(scene, W, H), scene)
    assert result["highlights"] >= 5  # one per sphere at least, two lights
    assert result["highlight_pixels"] > 50


def test_the_agreement_check_is_not_vacuous(renderer):
    """A wrong cosine or a wrong lobe in the shader would fail it."""
    scene = scene_for("exact")
    cpu = render_cpu(scene, W, H)
    for wrong in (scene_for("exact", "phong"), scene_for("schlick")):
        frame = renderer.render(wrong, W, H)
        covered = (frame.alpha == 1) & (cpu.alpha == 1)
        result = agreement(cpu.linear, frame.linear, covered, cpu.exact_specular >= 0.1)
        assert result["mean_abs_8bit"] > 0.01 or result["mean_abs_8bit_highlights"] > 0.02


def test_agreement_without_msaa_and_at_another_size(gl):
    scene = scene_for("combined")
    with Renderer(gl, samples=1) as r:
        assert r.samples == 1
        frame = r.render(scene, 96, 54)
        assert set(np.unique(frame.alpha)) <= {0.0, 1.0}  # no anti-aliasing: full or empty pixels
        check_agreement(frame, render_cpu(scene, 96, 54), scene)


def test_msaa_antialiases_the_edges(renderer):
    frame = renderer.render(scene_for("exact"), W, H)
    partial = (frame.alpha > 0) & (frame.alpha < 1)
    assert partial.sum() > 20
    assert renderer.samples == 4


def test_point_and_directional_lights_and_no_light(renderer):
    ball = SceneObject("ball", Sphere((0.0, 0.0, 0.0), 1.0), Material("exact", 30.0))
    cam = Camera(eye=(0.0, 0.0, 4.0), fov=35.0)
    for lights in ([], [Light("point", (3.0, 3.0, 3.0))], [Light("directional", (-1.0, 1.0, 1.0), (0.2, 0.4, 1.0), 2.0)]):
        scene = Scene(cam, tuple(lights), (ball,), ambient=(0.4, 0.4, 0.4))
        gl_frame, cpu_frame = renderer.render(scene, 64, 64), render_cpu(scene, 64, 64)
        both = (gl_frame.alpha == 1) & (cpu_frame.alpha == 1)
        np.testing.assert_allclose(gl_frame.linear[both], cpu_frame.linear[both], atol=2e-3)


def test_meshes_from_a_scene_file_render(renderer):
    from pathlib import Path

    scene = load_scene_file(Path(__file__).resolve().parents[1] / "examples" / "scene.toml")
    frame = renderer.render(scene, 64, 36)
    assert frame.linear.max() > 0.3 and np.all(np.isfinite(frame.linear))


def test_resizing_and_timing(renderer):
    scene = scene_for("schlick")
    a = renderer.render(scene, 40, 30)
    b = renderer.render(scene, 80, 60)
    c = renderer.render(scene, 40, 30)
    assert b.linear.shape == (60, 80, 3)
    np.testing.assert_array_equal(a.linear, c.linear)  # deterministic
    t = time_frames(renderer, scene, 40, 30, frames=3)
    assert t["frames"] == 3 and t["median_ms"] > 0
    with pytest.raises(ValueError, match="frames must be >= 2"):
        time_frames(renderer, scene, 40, 30, frames=1)


def test_bad_sizes_are_refused_before_allocating(renderer):
    with pytest.raises(ValueError, match="width must be >= 1 and <= 16384"):
        renderer.render(scene_for("exact"), 0, 10)
    with pytest.raises(ValueError, match="height must be >= 1 and <= 16384, got 16385"):
        renderer.render(scene_for("exact"), 10, 16385)
    with pytest.raises(TypeError, match="scene must be a Scene"):
        renderer.render("spheres", 10, 10)


def test_release_frees_everything_and_keeps_a_borrowed_context(gl):
    r = Renderer(gl)
    r.render(scene_for("combined"), 16, 16)
    assert r._programs and r._vaos and r._meshes
    r.release()
    r.release()  # twice is fine
    assert not (r._programs or r._vaos or r._meshes or r._targets)
    assert gl.error == "GL_NO_ERROR"
    with pytest.raises(RuntimeError, match="released"):
        r.render(scene_for("combined"), 16, 16)
    gl.buffer(reserve=4).release()  # the borrowed context still works


def test_owned_context_through_the_one_factory(gl):
    with Renderer(samples=2) as r:  # makes (and then releases) its own context
        assert r.samples == 2 and "renderer" in r.device
        assert r.render(scene_for("exact"), 8, 8).linear.shape == (8, 8, 3)
    with pytest.raises(ValueError, match="samples must be an integer >= 1"):
        Renderer(gl, samples=0)


@pytest.mark.gl
def test_one_owner_of_gl_objects_and_nothing_leaks(gl):
    from cubicbrdf.render.evaluator import GLLobeEvaluator
    from cubicbrdf.render.resources import GLResources

    with Renderer(gl, samples=4) as r:
        scene = builtin_scene("spheres")
        r.render(scene, 32, 24)
        alive = r.gl.count
        r.render(scene, 48, 20)  # a new size replaces the targets, it does not add to them
        r.render(scene, 32, 24)
        assert r.gl.count == alive
    assert r.gl.count == 0 and gl.error == "GL_NO_ERROR"
    with GLLobeEvaluator(gl) as ev:
        ev.evaluate(np.linspace(0, 1, 5, dtype=np.float32), 25.0, "combined")
        ev.evaluate(np.linspace(0, 1, 7, dtype=np.float32), 25.0, "combined")
        assert ev.gl.count == 1  # the program only: textures and framebuffers of a run are released
    assert ev.gl.count == 0
    with GLResources(gl) as res:
        res.framebuffer([res.texture((4, 4), 4)])
        assert res.count == 2
    assert res.count == 0 and not gl.error != "GL_NO_ERROR"
