"""The three.js patch (cubicbrdf.explorer.threejs) in Debian's chromium with the vendored three.js 0.187.0.

One page renders a 128x128 sphere (orthographic camera: V = (0, 0, 1) everywhere; one white
DirectionalLight: no decay) into an RGBA32F render target (linear output, no tone mapping), with
the stock MeshPhongMaterial and patched ones, plus a MeshNormalMaterial pass for the per-pixel
normals, and the same with a perspective camera and a decaying PointLight (a third pass reads
back view-space positions). The tests then compare, in numpy:

- stock against the patch set to ``exact``: within 1/255 per pixel;
- patched minus stock for ``combined`` and ``rational4`` (and every model at n = 25) against the
  difference predicted with three.js's own BRDF (D = (n/2 + 1)/pi f(N.H), F_Schlick, G = 1/4, times
  N.L and the light's falloff), within the per-pixel bound of :func:`_tolerance` (float32
  arithmetic, SwiftShader's pow; the read-back is float, not 8-bit);
- setModel / setExponent against freshly patched materials, a free option, the shininess map
  against uniform exponents on each half of the sphere, and the loud failures.
"""

from __future__ import annotations

import base64
import json
import os
import re
from pathlib import Path

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.explorer.threejs import EXPECTED_POW, THREE_RELEASE, threejs_module
from cubicbrdf.cli import main
from cubicbrdf.glsl import glsl_source

from _browser import browser, static_server  # noqa: F401  (pytest fixture)

VENDOR = Path(cubicbrdf.__file__).parent / "explorer" / "vendor" / "three"
SIZE = 128
LIGHT = np.array([0.3, 0.4, 1.0])  # the DirectionalLight's position (direction to the light, world = view)
POINT = np.array([1.5, 2.0, 3.0])  # the PointLight (decay 2, no cut-off); the perspective camera sits at (0, 0, 4)
POINT_INTENSITY = 8.0
POINT_EXPONENT = 100.0
FOV = 35.0
DIFFUSE = (0.2, 0.3, 0.4)
SPECULAR = (0.9, 0.6, 0.3)
EXPONENTS = (7.0, 100.0)
MAP_RED = (64, 160)  # shininess map texels: left (u < 1/4) and right (1/4 < u < 1/2) of the front
EPS_POW = 2e-4
"""Relative error allowed for three.js's stock pow(dotNH, n) on SwiftShader (measured: ~1e-4)."""
EPS_X = 4 * 2.0 ** -24
"""dotNH as the shader computes it against the read-back normal (float32, a few roundings)."""
EPS_LOBE = 2e-6
"""A stable lobe with in-shader from_n in float32 (within 2e-6 of float64)."""

HARNESS = """
import * as THREE from 'three';
import * as patch from './cubicbrdf-threejs.js';

const SIZE = %(size)d;
const renderer = new THREE.WebGLRenderer({ antialias: false });
renderer.setPixelRatio(1);
renderer.setSize(SIZE, SIZE);
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
renderer.toneMapping = THREE.NoToneMapping;
renderer.setClearColor(0x000000, 0);  // background alpha 0: the sphere mask
const target = new THREE.WebGLRenderTarget(SIZE, SIZE, { type: THREE.FloatType, colorSpace: THREE.NoColorSpace });
const scene = new THREE.Scene();
const camera = new THREE.OrthographicCamera(-1.05, 1.05, 1.05, -1.05, 0.1, 10);
camera.position.set(0, 0, 4);
camera.lookAt(0, 0, 0);
const light = new THREE.DirectionalLight(0xffffff, 1.0);
light.position.set(%(light)s);
scene.add(light);
const mesh = new THREE.Mesh(new THREE.SphereGeometry(1, 96, 64));
scene.add(mesh);
const linear = (rgb) => new THREE.Color().setRGB(...rgb, THREE.LinearSRGBColorSpace);

function encode(pixels) {
  const bytes = new Uint8Array(pixels.buffer);
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(text);
}

function render(material, view = [scene, camera]) {
  mesh.material = material;
  renderer.setRenderTarget(target);
  renderer.render(...view);
  const pixels = new Float32Array(SIZE * SIZE * 4);
  renderer.readRenderTargetPixels(target, 0, 0, SIZE, SIZE, pixels);
  renderer.setRenderTarget(null);
  return encode(pixels);
}

const phong = (n) => new THREE.MeshPhongMaterial({ color: linear(%(diffuse)s), specular: linear(%(specular)s), shininess: n });

function error(f) {
  try { f(); } catch (e) { return `${e.name}: ${e.message}`; }
  return null;
}

window.runAll = function (exponents, mapRed) {
  const out = { revision: THREE.REVISION, images: {}, errors: {} };
  out.images.normals = render(new THREE.MeshNormalMaterial());
  for (const n of exponents) {
    out.images[`stock_${n}`] = render(phong(n));
    for (const model of ['exact', 'combined', 'rational4']) {
      out.images[`${model}_${n}`] = render(patch.patchPhongMaterial(phong(n), { model }));
    }
  }
  // every model of the module compiles and shades
  for (const model of Object.keys(patch.MODELS)) {
    out.images[`every_${model}`] = render(patch.patchPhongMaterial(phong(25), { model }));
  }
  out.images.stock_25 = render(phong(25));
  // a free option (power_k's k, a uniform)
  out.images.power_k3_100 = render(patch.patchPhongMaterial(phong(100), { model: 'power_k', options: { k: 3 } }));
  // setModel / setExponent on one material, against fresh ones
  const m = patch.patchPhongMaterial(phong(50), { model: 'exact' });
  out.images.switch_exact_50 = render(m);
  out.images.switch_rational4_50 = render(patch.setModel(m, 'rational4'));
  out.images.switch_rational4_200 = render(patch.setExponent(m, 200));
  out.images.fresh_rational4_200 = render(patch.patchPhongMaterial(phong(200), { model: 'rational4' }));
  // the shininess map (gloss: n = 2^(13 r)), against the two uniform exponents it encodes
  const data = new Uint8Array([mapRed[0], 0, 0, 255, mapRed[1], 0, 0, 255, mapRed[0], 0, 0, 255, mapRed[1], 0, 0, 255]);
  const map = new THREE.DataTexture(data, 4, 1);
  map.needsUpdate = true;
  out.images.map = render(patch.patchPhongMaterial(phong(30), { model: 'combined', shininessMap: map }));
  out.mapExponents = mapRed.map((r) => Math.pow(2, 13 * r / 255));
  out.mapExponents.forEach((n, i) => {
    out.images[`map_uniform_${i}`] = render(patch.patchPhongMaterial(phong(n), { model: 'combined' }));
  });
  out.images.map_removed = render(patch.setShininessMap(patch.patchPhongMaterial(phong(30), { model: 'combined', shininessMap: map }), null));
  out.images.map_none = render(patch.patchPhongMaterial(phong(30), { model: 'combined' }));
  // loud failures
  const bsdfs = THREE.ShaderChunk.bsdfs;
  THREE.ShaderChunk.bsdfs = bsdfs.replace('pow( dotNH, shininess )', 'pow( dotNH, shininess * 1.0 )');
  out.errors.changed_chunk = error(() => patch.patchPhongMaterial(phong(30)));
  THREE.ShaderChunk.bsdfs = bsdfs;
  const early = patch.patchPhongMaterial(phong(30), { model: 'combined' });
  THREE.ShaderChunk.bsdfs = bsdfs + '\\nfloat unused( float dotNH, float shininess ) { return pow( dotNH, shininess ); }';
  out.errors.changed_chunk_at_render = error(() => render(early));
  THREE.ShaderChunk.bsdfs = bsdfs;
  out.errors.not_phong = error(() => patch.patchPhongMaterial(new THREE.MeshStandardMaterial()));
  out.errors.bad_model = error(() => patch.setModel(m, 'phong'));
  out.errors.bad_exponent = error(() => patch.setExponent(m, 0.5));
  out.errors.bad_setting = error(() => patch.patchPhongMaterial(phong(30), { shininess: 30 }));
  out.errors.bad_map = error(() => patch.patchPhongMaterial(phong(30), { shininessMap: 'map.png' }));
  out.errors.unpatched = error(() => patch.setExponent(phong(30), 10));
  out.errors.null_settings = error(() => patch.patchPhongMaterial(phong(30), null));
  out.errors.null_options = error(() => patch.setModel(m, 'power_k', null));
  out.models = Object.keys(patch.MODELS);
  out.defaultModel = patch.DEFAULT_MODEL;
  out.caseErrors = {};
  const attempt = (name, f) => { try { f(); } catch (e) { out.caseErrors[name] = `${e.name}: ${e.message}`; } };
  // the default export's default model, and the recommended model (exp2poly) asked for by name
  attempt('default', () => {
    out.images.default_7 = render(patch.patchPhongMaterial(phong(7)));
    out.images.recommended_by_name_7 = render(patch.patchPhongMaterial(phong(7), { model: 'exp2poly' }));
  });
  // a user's onBeforeCompile set after patching runs and keeps the patch (here: halves the colour)
  const hooked = patch.patchPhongMaterial(phong(100), { model: 'rational4' });
  out.userCompiles = 0;
  hooked.onBeforeCompile = (shader) => {
    out.userCompiles += 1;
    shader.fragmentShader = shader.fragmentShader.replace('#include <dithering_fragment>', '#include <dithering_fragment>\\ngl_FragColor.rgb *= 0.5;');
  };
  out.images.user_hook_rational4_100 = render(hooked);
  // the chaining idiom: a hook that calls the one it read from the material
  attempt('chained', () => {
    const chained = patch.patchPhongMaterial(phong(100), { model: 'rational4' });
    const previous = chained.onBeforeCompile;
    chained.onBeforeCompile = function (shader, renderer) {
      previous.call(this, shader, renderer);
      shader.fragmentShader = shader.fragmentShader.replace('#include <dithering_fragment>', '#include <dithering_fragment>\\ngl_FragColor.rgb *= 0.5;');
    };
    out.images.chained_hook_rational4_100 = render(chained);
  });
  // one user cache key on two materials with different models: two programs
  out.userKeys = 0;
  const keyed = (model) => {
    const m = patch.patchPhongMaterial(phong(100), { model });
    m.customProgramCacheKey = () => { out.userKeys += 1; return 'mine'; };
    return m;
  };
  out.images.user_key_combined_100 = render(keyed('combined'));
  out.images.user_key_rational4_100 = render(keyed('rational4'));
  // shininess set directly outside the models' domain (n >= 1): three.js's own shading, and back
  attempt('direct', () => {
    const direct = patch.patchPhongMaterial(phong(25), { model: 'poly8' });
    for (const n of [0, 0.5]) {
      direct.shininess = n;
      out.images[`direct_${n}`] = render(direct);
      out.images[`stock_${n}`] = render(phong(n));
    }
    direct.shininess = 25;
    out.images.direct_back_25 = render(direct);
  });
  // copy() and clone() carry the patch; the copy's settings are its own
  attempt('copy', () => {
    const source = patch.patchPhongMaterial(phong(100), { model: 'rational4' });
    const copied = new THREE.MeshPhongMaterial().copy(source);
    out.images.copy_rational4_100 = render(copied);
    out.images.clone_rational4_100 = render(source.clone());
    patch.setModel(copied, 'combined');
    out.images.copy_then_combined_100 = render(copied);
    out.images.source_after_copy_100 = render(source);
  });
  out.errors.bad_hook = error(() => { hooked.onBeforeCompile = null; });
  out.errors.bad_key = error(() => { hooked.customProgramCacheKey = 'mine'; });
  return out;
};
// a perspective camera and a PointLight with three.js's decay (1 / d^2): V, L and the falloff per pixel
const pointScene = new THREE.Scene();
const perspective = new THREE.PerspectiveCamera(%(fov)s, 1, 0.1, 20);
perspective.position.set(0, 0, 4);
perspective.lookAt(0, 0, 0);
const point = new THREE.PointLight(0xffffff, %(point_intensity)s, 0, 2);
point.position.set(%(point)s);
pointScene.add(point);
const positions = new THREE.ShaderMaterial({
  vertexShader: 'varying vec3 vPos; void main() { vec4 mv = modelViewMatrix * vec4(position, 1.0); vPos = mv.xyz; gl_Position = projectionMatrix * mv; }',
  fragmentShader: 'varying vec3 vPos; void main() { gl_FragColor = vec4(vPos, 1.0); }',
});
window.runPoint = function (n, models) {
  const view = [pointScene, perspective];
  pointScene.add(mesh);
  const out = { positions: render(positions, view), normals: render(new THREE.MeshNormalMaterial(), view),
                stock: render(phong(n), view) };
  for (const model of models) out[model] = render(patch.patchPhongMaterial(phong(n), { model }), view);
  scene.add(mesh);
  return out;
};
window.harnessReady = true;
"""

PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>cubicbrdf three.js patch</title>
<script type="importmap">{"imports": {"three": "./three/three.module.js"}}</script>
<script type="module" src="./harness.js"></script></head><body></body></html>
"""


def _image(text: str) -> np.ndarray:
    """A read-back RGBA32F image, rows top to bottom."""
    return np.frombuffer(base64.b64decode(text), dtype=np.float32).reshape(SIZE, SIZE, 4)[::-1].astype(np.float64)


@pytest.fixture(scope="module")
def rendered(browser, tmp_path_factory):  # noqa: F811
    root = tmp_path_factory.mktemp("threejs")
    os.symlink(VENDOR, root / "three")
    # the module as `cubicbrdf export --format threejs` writes it with no --model
    assert main(["export", "--format", "threejs", "-o", str(root / "cubicbrdf-threejs.js")]) == 0
    (root / "harness.js").write_text(HARNESS % {
        "size": SIZE, "light": ", ".join(map(str, LIGHT)), "diffuse": list(DIFFUSE), "specular": list(SPECULAR),
        "fov": FOV, "point": ", ".join(map(str, POINT)), "point_intensity": POINT_INTENSITY})
    (root / "index.html").write_text(PAGE)
    context = browser.new_context(viewport={"width": 400, "height": 300})
    page = context.new_page()
    errors = []
    page.on("console", lambda msg: errors.append(f"console.{msg.type}: {msg.text}") if msg.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(f"pageerror: {exc}"))
    try:
        with static_server(root) as url:
            page.goto(url + "index.html")
            page.wait_for_function("window.harnessReady === true", timeout=30_000)
            out = page.evaluate("([e, r]) => window.runAll(e, r)", [list(EXPONENTS), list(MAP_RED)])
            point = page.evaluate("([n, m]) => window.runPoint(n, m)", [POINT_EXPONENT, ["combined", "rational4"]])
    finally:
        context.close()
    out["page_errors"] = errors
    out["images"] = {k: _image(v) for k, v in out["images"].items()}
    out["point"] = {k: _image(v) for k, v in point.items()}
    return out


def _geometry(rendered):
    """Per-pixel N (from the normal pass), the sphere mask, and three.js's BRDF terms for our light."""
    normals = rendered["images"]["normals"]
    mask = normals[..., 3] > 0.5
    n = 2.0 * normals[..., :3] - 1.0
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
    light = LIGHT / np.linalg.norm(LIGHT)
    view = np.array([0.0, 0.0, 1.0])
    half = (light + view) / np.linalg.norm(light + view)
    dot_nh = np.clip(n @ half, 0.0, 1.0)
    dot_nl = np.clip(n @ light, 0.0, 1.0)
    dot_vh = float(np.clip(view @ half, 0.0, 1.0))
    fresnel = 2.0 ** ((-5.55473 * dot_vh - 6.98316) * dot_vh)  # three.js's F_Schlick, f90 = 1
    f = np.array(SPECULAR) * (1.0 - fresnel) + fresnel
    return mask, n, dot_nh, dot_nl, f


def _tolerance(brdf, dot_nl, x, n, lobe_difference, stock, relative=1e-5, eps_lobe=EPS_LOBE):
    """The per-pixel bound on |measured - predicted| for patched minus stock.

    brdf = F G (n/2 + 1)/pi per channel, scale = N.L brdf. Terms: three.js's pow on SwiftShader
    (EPS_POW of x^n), dotNH's float32 rounding through both lobes' slopes (<= n x^(n-1) each; EPS_X),
    the model's float32 lobe with in-shader coefficients (EPS_LOBE), N.L's float32 rounding (EPS_X,
    absolute: it matters near the terminator), F and the sums in float32 (``relative``: 1e-5 of the
    difference; a decaying light adds its pow) and the float32 output (4 ulp of the stock value).
    """
    scale = dot_nl * brdf
    xn1 = np.power(x, n - 1.0)
    delta = scale * lobe_difference
    return (scale * (EPS_POW * x * xn1 + 2.0 * n * xn1 * EPS_X + eps_lobe)
            + brdf * EPS_X * np.abs(lobe_difference) + relative * np.abs(delta)
            + 4.0 * np.spacing(np.abs(stock).astype(np.float32)).astype(np.float64))


def _predicted_and_tolerance(rendered, model, n, base, eps_lobe=EPS_LOBE, **options):
    """Predicted (patched - base) for the sphere's pixels, its bound, and the sphere's mask."""
    mask, _, x, dot_nl, f = _geometry(rendered)
    stock = rendered["images"][base][..., :3]
    brdf = np.broadcast_to(f * 0.25 * (n * 0.5 + 1.0) / np.pi, stock.shape)[mask]
    xm, nl = x[mask][:, None], dot_nl[mask][:, None]
    lobe_difference = cubicbrdf.lobe(xm, n, model, **options) - np.power(xm, n)
    predicted = nl * brdf * lobe_difference
    return predicted, _tolerance(brdf, nl, xm, n, lobe_difference, stock[mask], eps_lobe=eps_lobe), mask


@pytest.mark.slow
def test_the_page_runs_the_pinned_release_without_errors(rendered):
    assert rendered["page_errors"] == []
    assert "0." + rendered["revision"] + ".0" == THREE_RELEASE
    assert rendered["models"] == [name for name, m in cubicbrdf.LOBE_METHODS.items() if m.shader().from_n]


@pytest.mark.slow
@pytest.mark.parametrize("n", EXPONENTS)
def test_exact_patch_matches_stock_phong(rendered, n):
    stock = rendered["images"][f"stock_{n:g}"]
    exact = rendered["images"][f"exact_{n:g}"]
    mask, *_ = _geometry(rendered)
    assert mask.sum() > 0.7 * np.pi / 4 * SIZE * SIZE  # the sphere fills most of the frame
    assert stock[mask, :3].max() > 0.3  # a lit sphere with a highlight
    assert np.abs(exact - stock).max() <= 1.0 / 255.0


@pytest.mark.slow
@pytest.mark.parametrize("model", ["combined", "rational4"])
@pytest.mark.parametrize("n", EXPONENTS)
def test_patched_minus_stock_is_threejs_brdf_with_the_model(rendered, model, n):
    predicted, tolerance, mask = _predicted_and_tolerance(rendered, model, n, f"stock_{n:g}")
    difference = rendered["images"][f"{model}_{n:g}"] - rendered["images"][f"stock_{n:g}"]
    miss = np.abs(difference[..., :3][mask] - predicted)
    assert np.abs(predicted).max() > 1e-4  # the model differs measurably from pow here
    assert np.all(miss <= tolerance), (float(miss.max()), float(miss.mean()), float(np.abs(predicted).max()))
    assert np.all(difference[~mask] == 0.0)  # background untouched


EPS_TRIG_LOBE = 2e-3
"""A lobe built on GLSL's atan and cos (power-k) on SwiftShader: within ~1.4e-3 of numpy."""


@pytest.mark.slow
@pytest.mark.parametrize("model", [name for name, m in cubicbrdf.LOBE_METHODS.items() if m.shader().from_n])
def test_every_model_compiles_and_shades_as_predicted(rendered, model):
    trig = re.search(r"\b(atan|cos|sin|acos|asin)\(", glsl_source(cubicbrdf.LOBE_METHODS[model].glsl))
    predicted, tolerance, mask = _predicted_and_tolerance(rendered, model, 25.0, "stock_25",
                                                          eps_lobe=EPS_TRIG_LOBE if trig else EPS_LOBE)
    difference = (rendered["images"][f"every_{model}"] - rendered["images"]["stock_25"])[..., :3]
    assert rendered["page_errors"] == []  # three.js reports shader compile errors on the console
    assert np.all(np.abs(difference[mask] - predicted) <= tolerance)


@pytest.mark.slow
def test_a_free_option_reaches_the_shader(rendered):
    """power_k with k = 3 (a uniform): its prediction holds, k = 4's (the default) does not."""
    base = "stock_100"
    difference = (rendered["images"]["power_k3_100"] - rendered["images"][base])[..., :3]
    predicted, tolerance, mask = _predicted_and_tolerance(rendered, "power_k", 100.0, base, eps_lobe=EPS_TRIG_LOBE, k=3.0)
    assert np.all(np.abs(difference[mask] - predicted) <= tolerance)
    default, _, _ = _predicted_and_tolerance(rendered, "power_k", 100.0, base, eps_lobe=EPS_TRIG_LOBE)
    assert not np.all(np.abs(difference[mask] - default) <= tolerance)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["combined", "rational4"])
def test_point_light_with_decay_in_perspective(rendered, model):
    """V, L, N.L, F and three.js's falloff 1 / max(d^2, 0.01) per pixel, from read-back positions."""
    images, n = rendered["point"], POINT_EXPONENT
    mask = images["normals"][..., 3] > 0.5
    normal = 2.0 * images["normals"][mask][:, :3] - 1.0
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    position = images["positions"][mask][:, :3]
    to_light = (POINT - np.array([0.0, 0.0, 4.0])) - position  # the camera looks down -z: view = world - camera
    distance = np.linalg.norm(to_light, axis=-1, keepdims=True)
    light = to_light / distance
    view = -position / np.linalg.norm(position, axis=-1, keepdims=True)
    half = light + view
    half /= np.linalg.norm(half, axis=-1, keepdims=True)
    x = np.clip(np.sum(normal * half, axis=-1, keepdims=True), 0.0, 1.0)
    dot_nl = np.clip(np.sum(normal * light, axis=-1, keepdims=True), 0.0, 1.0)
    dot_vh = np.clip(np.sum(view * half, axis=-1, keepdims=True), 0.0, 1.0)
    fresnel = 2.0 ** ((-5.55473 * dot_vh - 6.98316) * dot_vh)
    falloff = POINT_INTENSITY / np.maximum(distance ** 2, 0.01)
    brdf = falloff * (np.array(SPECULAR) * (1.0 - fresnel) + fresnel) * 0.25 * (n * 0.5 + 1.0) / np.pi
    lobe_difference = cubicbrdf.lobe(x, n, model) - np.power(x, n)
    predicted = dot_nl * brdf * lobe_difference
    stock = images["stock"][..., :3]
    measured = (images[model][..., :3] - stock)[mask]
    tolerance = _tolerance(brdf, dot_nl, x, n, lobe_difference, stock[mask], relative=EPS_POW + 1e-5)
    miss = np.abs(measured - predicted)
    assert rendered["page_errors"] == []
    assert mask.sum() > 0.3 * SIZE * SIZE and np.abs(predicted).max() > 1e-4
    assert np.all(miss <= tolerance), (float(miss.max()), float(miss.mean()), float((miss / tolerance).max()))


@pytest.mark.slow
def test_set_model_and_set_exponent_change_the_output(rendered):
    images = rendered["images"]
    # setModel: exact -> rational4 on one material gives the rational4 prediction at n = 50
    predicted, tolerance, mask = _predicted_and_tolerance(rendered, "rational4", 50.0, "switch_exact_50")
    difference = images["switch_rational4_50"] - images["switch_exact_50"]
    assert np.abs(predicted).max() > 1e-4
    assert np.all(np.abs(difference[..., :3][mask] - predicted) <= tolerance)
    # setExponent: a uniform, the same image as a material patched at that exponent from the start
    assert np.abs(images["switch_rational4_200"] - images["switch_rational4_50"]).max() > 1e-2
    np.testing.assert_allclose(images["switch_rational4_200"], images["fresh_rational4_200"], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_shininess_map_sets_the_exponent_where_it_says(rendered):
    mask, normal, *_ = _geometry(rendered)
    images = rendered["images"]
    left = mask & (normal[..., 0] < -0.05) & (normal[..., 2] > 0.05)   # u in (0, 1/4): texel 0
    right = mask & (normal[..., 0] > 0.05) & (normal[..., 2] > 0.05)   # u in (1/4, 1/2): texel 1
    n_left, n_right = rendered["mapExponents"]
    assert n_left == pytest.approx(2.0 ** (13 * MAP_RED[0] / 255)) and n_right > 10 * n_left
    for region, uniform, other in ((left, "map_uniform_0", "map_uniform_1"), (right, "map_uniform_1", "map_uniform_0")):
        diff = np.abs(images["map"] - images[uniform])[region]
        assert diff.max() <= 2e-5 * max(1.0, images[uniform][region].max()), diff.max()
        assert np.abs(images["map"] - images[other])[region].max() > 1e-2  # and not the other exponent
    # setShininessMap(material, null): back to the uniform exponent
    np.testing.assert_allclose(images["map_removed"], images["map_none"], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_loud_failures(rendered):
    errors = rendered["errors"]
    release = f"(written for three.js {THREE_RELEASE}; this is r{rendered['revision']})"
    assert errors["changed_chunk"] == (
        f"Error: cubicbrdf three.js patch: three.js's bsdfs chunk (D_BlinnPhong) contains 0 copies of "
        f"\"{EXPECTED_POW}\", expected exactly 1 {release}")
    assert errors["changed_chunk_at_render"] == (
        f"Error: cubicbrdf three.js patch: three.js's bsdfs chunk (D_BlinnPhong) contains 2 copies of "
        f"\"{EXPECTED_POW}\", expected exactly 1 {release}")
    assert errors["not_phong"] == "TypeError: patchPhongMaterial needs a THREE.MeshPhongMaterial, got MeshStandardMaterial"
    assert errors["bad_model"].startswith("Error: unknown model \"phong\"; valid models: 'exact', ")
    assert errors["bad_exponent"] == "RangeError: exponent must be a finite number >= 1, got 0.5"
    assert errors["bad_setting"].startswith("TypeError: patchPhongMaterial: unknown setting 'shininess'")
    assert errors["bad_map"] == "TypeError: shininessMap must be a THREE.Texture or null, got map.png"
    assert errors["unpatched"] == "TypeError: material is not patched: call patchPhongMaterial(material) first"
    # null settings or options: a TypeError naming them (it was "Cannot convert undefined or null to object")
    assert errors["null_settings"] == "TypeError: patchPhongMaterial: settings must be an object, got null"
    assert errors["null_options"] == "TypeError: model 'power_k': options must be an object, got null"


@pytest.mark.slow
def test_default_export_holds_every_model_and_shades_with_the_recommended_one(rendered):
    """`export --format threejs` with no --model: every model, DEFAULT_MODEL the recommended one (exp2poly)."""
    recommended = cubicbrdf.RECOMMENDED_METHOD
    assert "default" not in rendered["caseErrors"], rendered["caseErrors"]
    assert rendered["defaultModel"] == recommended
    assert rendered["models"] == [name for name, m in cubicbrdf.LOBE_METHODS.items() if m.shader().from_n]
    # n = 7: the recommended lobe (0.03 % of x^n there) still differs from pow beyond the bound
    predicted, tolerance, mask = _predicted_and_tolerance(rendered, recommended, 7.0, "stock_7")
    for key in ("default_7", "recommended_by_name_7"):
        difference = (rendered["images"][key] - rendered["images"]["stock_7"])[..., :3]
        assert np.all(np.abs(difference[mask] - predicted) <= tolerance), key
    difference = (rendered["images"]["default_7"] - rendered["images"]["stock_7"])[..., :3]
    assert not np.all(np.abs(difference[mask]) <= tolerance)  # not pow itself
    combined, _, _ = _predicted_and_tolerance(rendered, "combined", 7.0, "stock_7")
    assert not np.all(np.abs(difference[mask] - combined) <= tolerance)  # not the paper's lobe


@pytest.mark.slow
def test_a_user_onbeforecompile_set_after_patching_is_chained(rendered):
    """The user's hook (halving the colour) runs, and the patch (rational4) still shades."""
    images = rendered["images"]
    assert rendered["userCompiles"] >= 1
    patched = images["rational4_100"]
    assert np.abs(patched - images["stock_100"]).max() > 1e-3  # rational4 is visible at n = 100
    np.testing.assert_allclose(images["user_hook_rational4_100"][..., :3], 0.5 * patched[..., :3], rtol=0, atol=1e-6)
    # a hook that calls the one it replaced (previous.call(this, shader, renderer)): patched once, then halved
    assert "chained" not in rendered["caseErrors"], rendered["caseErrors"]
    np.testing.assert_allclose(images["chained_hook_rational4_100"][..., :3], 0.5 * patched[..., :3], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_a_user_cache_key_keeps_materials_of_different_models_apart(rendered):
    """Two patched materials whose customProgramCacheKey returns the same text: each its own model."""
    images = rendered["images"]
    assert rendered["userKeys"] >= 2  # the user's key is asked for (and combined with the patch's)
    assert np.abs(images["combined_100"] - images["rational4_100"]).max() > 1e-2
    np.testing.assert_allclose(images["user_key_combined_100"], images["combined_100"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(images["user_key_rational4_100"], images["rational4_100"], rtol=0, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("n", [0, 0.5])
def test_shininess_set_directly_below_one_shades_as_stock(rendered, n):
    """material.shininess = 0 (pow(x, 0) = 1) or 0.5 on a patched material: three.js's own pixels."""
    images = rendered["images"]
    assert "direct" not in rendered["caseErrors"], rendered["caseErrors"]
    assert np.array_equal(images[f"direct_{n:g}"], images[f"stock_{n:g}"])
    assert np.abs(images["stock_0"] - images["stock_25"]).max() > 0.1  # n = 0 looks different from 25
    # and back in the domain, the model again (as freshly patched at n = 25)
    np.testing.assert_allclose(images["direct_back_25"], images["every_poly8"], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_copy_and_clone_carry_the_patch(rendered):
    images = rendered["images"]
    assert "copy" not in rendered["caseErrors"], rendered["caseErrors"]
    for key in ("copy_rational4_100", "clone_rational4_100", "source_after_copy_100"):
        np.testing.assert_allclose(images[key], images["rational4_100"], rtol=0, atol=1e-6, err_msg=key)
    # setModel on the copy changes the copy only
    np.testing.assert_allclose(images["copy_then_combined_100"], images["combined_100"], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_hooks_of_a_patched_material_refuse_what_is_not_a_function(rendered):
    assert rendered["errors"]["bad_hook"] == "TypeError: material.onBeforeCompile must be a function, got null"
    assert rendered["errors"]["bad_key"] == "TypeError: material.customProgramCacheKey must be a function, got mine"


def test_module_injects_the_glsl_es_export_of_each_model():
    from cubicbrdf.glsl.export import export_source

    text = threejs_module("rational4")
    assert re.findall(r"^  (\w+): Object\.freeze\(\{name:", text, re.M) == ["exact", "rational4"]
    for name in ("exact", "rational4"):
        library = export_source(name, "glsl-es").replace("precision highp float;\n", "")
        assert f"  {name}: {json.dumps(library)}," in text  # the export itself, not a copy of formulas
    assert "cubicbrdf_coefficients = cubicbrdf_rational4_from_n(material.specularShininess);" in text
    assert "return cubicbrdf_rational4( x, cubicbrdf_coefficients );" in text
    assert "cubicbrdf_power_k_from_n(material.specularShininess, cubicbrdf_option_k)" in threejs_module("power_k")
    assert 'export const DEFAULT_MODEL = "rational4";' in text
    assert f'export const DEFAULT_MODEL = "{cubicbrdf.RECOMMENDED_METHOD}";' in threejs_module()
    from cubicbrdf.conventions import EXPONENT_CONVENTIONS

    conventions = json.loads(re.search(r"SHININESS_MAP_CONVENTIONS = Object\.freeze\((\{.*?\})\);", text).group(1))
    assert sorted(conventions) == sorted(EXPONENT_CONVENTIONS)
    assert all(f"float {fn}(" in export_source("exact", "glsl-es") for fn in conventions.values())


def test_cli_export_threejs(tmp_path, capsys):
    out = tmp_path / "patch.js"
    assert main(["export", "--model", "combined", "--format", "threejs", "-o", str(out)]) == 0
    assert out.read_text() == threejs_module("combined")
    default = tmp_path / "default.js"
    assert main(["export", "--format", "threejs", "-o", str(default)]) == 0  # no --model: every model
    assert default.read_text() == threejs_module("all")
    bad = tmp_path / "bad.js"
    assert main(["export", "--format", "threejs", "--table", "-o", str(bad)]) == 2
    assert "format 'threejs' computes its coefficients from n; it takes no table" in capsys.readouterr().err
    assert not bad.exists()
    # --help says what the default is
    with pytest.raises(SystemExit) as exit_info:
        main(["export", "--help"])
    assert exit_info.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert (f"(default: 'all' for javascript and threejs, whose DEFAULT_MODEL is then the recommended model, "
            f"{cubicbrdf.RECOMMENDED_METHOD}; 'combined' for the other formats)") in text
