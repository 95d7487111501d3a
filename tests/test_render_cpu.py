"""The numpy reference ray-caster (no GL)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from cubicbrdf.render.cpu import cpu_unsupported, render_cpu
from cubicbrdf.render.scene import Camera, Light, Material, Scene, SceneObject, Sphere, builtin_scene


def one_sphere_scene(lights, model="exact", n=40.0, cosine="blinn"):
    mat = Material(model, n, cosine=cosine, k_a=0.1, k_d=0.5, k_s=0.4, diffuse_color=(0.8, 0.4, 0.2), specular_color=(1.0, 0.9, 0.8))
    return Scene(Camera(eye=(0.3, 0.2, 4.0), target=(0, 0, 0), fov=30.0), tuple(lights),
                 (SceneObject("ball", Sphere((0.0, 0.0, 0.0), 1.0), mat),), background=(0.1, 0.2, 0.3),
                 ambient=(0.5, 0.5, 0.5))


def test_frame_layout_and_background():
    scene = builtin_scene("spheres")
    frame = render_cpu(scene, 48, 32)
    assert frame.linear.shape == (32, 48, 3) and frame.linear.dtype == np.float32
    assert frame.alpha.shape == (32, 48) and set(np.unique(frame.alpha)) == {0.0, 1.0}
    bg = frame.object_index < 0
    np.testing.assert_allclose(frame.linear[bg], np.broadcast_to(np.float32(scene.background), (bg.sum(), 3)))
    assert set(np.unique(frame.object_index)) == set(range(-1, len(scene.objects)))
    assert frame.exact_specular.max() > 0.1 and np.all(frame.exact_specular[bg] == 0)


@pytest.mark.parametrize("cosine", ["blinn", "phong"])
def test_pixels_follow_the_illumination_model(cosine):
    """Recompute every hit pixel independently: ray-sphere by hand, I = Ia ka Cd + sum Il (kd Cd N.L + ks Cs x^n)."""
    lights = [Light("point", (2.0, 3.0, 3.0), (1.0, 0.8, 0.6), 0.9), Light("directional", (-1.0, 0.5, 1.0), 1.0, 0.4)]
    scene = one_sphere_scene(lights, cosine=cosine)
    w, h = 40, 30
    frame = render_cpu(scene, w, h)
    cam = scene.camera
    eye = np.asarray(cam.eye)
    d = cam.ray_directions(w, h).reshape(-1, 3)
    b = d @ eye
    disc = b**2 - (eye @ eye - 1.0)
    hit = disc >= 0
    assert np.array_equal(hit.reshape(h, w), frame.alpha == 1)
    p = eye + (-b[hit] - np.sqrt(disc[hit]))[:, None] * d[hit]
    nrm, v = p, -d[hit]
    m = scene.objects[0].material
    expected = 0.5 * m.k_a * np.asarray(m.diffuse_color) * np.ones((len(p), 3))
    for light in lights:
        l_dir = np.asarray(light.vector) - p if light.kind == "point" else np.broadcast_to(light.vector, p.shape)
        l_dir = l_dir / np.linalg.norm(l_dir, axis=1, keepdims=True)
        nl = np.sum(nrm * l_dir, axis=1)
        nv = np.sum(nrm * v, axis=1)
        if cosine == "blinn":
            hv = (l_dir + v) / np.linalg.norm(l_dir + v, axis=1, keepdims=True)
            x = np.sum(nrm * hv, axis=1)
        else:
            x = np.sum((2 * nl[:, None] * nrm - l_dir) * v, axis=1)
        f = np.where((nl > 0) & (nv > 0), np.clip(x, 0, 1) ** m.n, 0.0)
        expected += np.asarray(light.radiance) * (m.k_d * np.asarray(m.diffuse_color) * np.maximum(nl, 0)[:, None]
                                                  + m.k_s * np.asarray(m.specular_color) * f[:, None])
    np.testing.assert_allclose(frame.linear.reshape(-1, 3)[hit], expected, rtol=1e-5, atol=1e-6)


def test_other_models_go_through_the_library_lobe():
    """combined - exact = k_s C_s I_l (f_combined(x) - x^n), x recovered from the exact specular term."""
    from cubicbrdf import lobe

    light = Light("directional", (0.3, 0.2, 1.0))
    exact = render_cpu(one_sphere_scene([light], "exact"), 24, 24)
    combined = render_cpu(one_sphere_scene([light], "combined"), 24, 24)
    lit = exact.exact_specular > 1e-6
    x = (exact.exact_specular[lit] / 0.4) ** (1 / 40.0)  # k_s = 0.4, max over RGB of C_s = 1 (red)
    expected = 0.4 * (lobe(x, 40.0, "combined") - x**40.0)
    diff = combined.linear[..., 0].astype(np.float64) - exact.linear[..., 0]
    np.testing.assert_allclose(diff[lit], expected, atol=2e-6)
    assert np.abs(expected).max() > 1e-3  # the models do differ here


def test_no_lights_is_ambient_only():
    frame = render_cpu(one_sphere_scene([]), 16, 16)
    np.testing.assert_allclose(frame.linear[8, 8], 0.5 * 0.1 * np.array([0.8, 0.4, 0.2]), rtol=1e-6)
    assert frame.exact_specular.max() == 0


def test_cpu_refuses_meshes_and_bad_sizes():
    scene = builtin_scene("default")
    assert cpu_unsupported(scene) == ["ground", "teapot", "torus"]
    with pytest.raises(ValueError, match="analytic spheres only; scene 'default' also has 'ground', 'teapot', 'torus'"):
        render_cpu(scene, 16, 16)
    with pytest.raises(ValueError, match="width must be >= 1"):
        render_cpu(builtin_scene("spheres"), 0, 16)


def test_nearest_sphere_wins():
    near = SceneObject("near", Sphere((0, 0, 1.0), 0.5), Material(diffuse_color=(1, 0, 0)))
    far = SceneObject("far", Sphere((0, 0, -1.0), 1.5), Material(diffuse_color=(0, 0, 1)))
    base = Scene(Camera(eye=(0, 0, 5)), (Light("directional", (0, 0, 1)),), (far, near))
    for scene in (base, replace(base, objects=(near, far))):
        frame = render_cpu(scene, 21, 21)
        assert scene.objects[frame.object_index[10, 10]].name == "near"
