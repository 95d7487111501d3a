"""The three.js WebGPU module (cubicbrdf.explorer.threejs_webgpu) in Debian's chromium with the vendored
three.js 0.187.0: ``WebGPURenderer`` on its WebGPU backend (Dawn, WGSL by Tint, SwiftShader adapter) and on
its WebGL 2 fallback (``forceWebGL: true``, GLSL ES on ANGLE/SwiftShader).

One page renders, on each backend, the scene of tests/test_threejs.py (a 128x128 sphere, orthographic
camera, one white DirectionalLight) into an RGBA32F render target with the stock
``MeshPhongNodeMaterial`` and patched ones, plus a pass for the per-pixel
normals (normalView packed as MeshNormalMaterial packs it, written as linear data). The checks are that test's: the patch set to ``exact`` against stock; patched minus stock
against the difference predicted with three.js's BRDF and numpy's lobe, within the same per-pixel bound
(float32 arithmetic, SwiftShader's pow); every model, a free option, setModel / setExponent, the
shininess map, and the loud failures.
"""

from __future__ import annotations

import base64
import json
import os
import re

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.explorer.threejs import THREE_RELEASE
from cubicbrdf.explorer.threejs_webgpu import EXPECTED_DIRECT, threejs_webgpu_module
from cubicbrdf.glsl import glsl_source

from _browser import browser, page, static_server  # noqa: F401  (pytest fixtures)
from test_threejs import (  # the WebGL patch's scene, geometry and bounds: one prediction for both
    DIFFUSE,
    EPS_TRIG_LOBE,
    LIGHT,
    MAP_RED,
    SIZE,
    SPECULAR,
    VENDOR,
    _geometry,
    _predicted_and_tolerance,
)

BACKENDS = ("webgpu", "webgl")
EXPONENTS = (7.0, 100.0)
WITH_FROM_N = [name for name, m in cubicbrdf.LOBE_METHODS.items() if m.shader().from_n]
EVERY_MODEL = {"webgpu": WITH_FROM_N, "webgl": ["schlick", "power_k4", "combined", "poly8"]}
"""The models rendered at n = 25 on each backend: all on WebGPU; on the WebGL 2 fallback (slower to compile,
and the same glslFn path for every model) one struct of each size, a trigonometric one and the paper's."""

HARNESS = """
import * as THREE from 'three/webgpu';
import { normalView } from 'three/tsl';
import * as patch from './cubicbrdf-threejs-webgpu.js';

const SIZE = %(size)d;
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
const phong = (n) => new THREE.MeshPhongNodeMaterial({ color: linear(%(diffuse)s), specular: linear(%(specular)s), shininess: n });

function encode(pixels) {
  const bytes = new Uint8Array(pixels.buffer, pixels.byteOffset, pixels.byteLength);
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(text);
}

function error(f) {
  try { f(); } catch (e) { return `${e.name}: ${e.message}`; }
  return null;
}

window.runAll = async function (backend, exponents, mapRed, everyModel) {
  const renderer = new THREE.WebGPURenderer({ antialias: false, forceWebGL: backend === 'webgl' });
  renderer.setPixelRatio(1);
  renderer.setSize(SIZE, SIZE);
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.toneMapping = THREE.NoToneMapping;
  renderer.setClearColor(0x000000, 0);
  await renderer.init();
  const target = new THREE.RenderTarget(SIZE, SIZE, { type: THREE.FloatType, colorSpace: THREE.NoColorSpace });
  const render = async (material) => {
    mesh.material = material;
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const pixels = await renderer.readRenderTargetPixelsAsync(target, 0, 0, SIZE, SIZE);
    renderer.setRenderTarget(null);
    return encode(pixels);
  };
  const out = { revision: THREE.REVISION, webgpu: renderer.backend.isWebGPUBackend === true, images: {}, errors: {} };
  // the normals packed as MeshNormalMaterial does, but as linear data (MeshNormalNodeMaterial treats them as sRGB)
  const normals = new THREE.MeshBasicNodeMaterial();
  normals.colorNode = normalView.mul(0.5).add(0.5);
  out.images.normals = await render(normals);
  for (const n of exponents) {
    out.images[`stock_${n}`] = await render(phong(n));
    for (const model of ['exact', 'combined', 'rational4']) {
      out.images[`${model}_${n}`] = await render(patch.patchPhongNodeMaterial(phong(n), { model }));
    }
  }
  for (const model of everyModel) {
    out.images[`every_${model}`] = await render(patch.patchPhongNodeMaterial(phong(25), { model }));
  }
  out.images.stock_25 = await render(phong(25));
  out.images.power_k3_100 = await render(patch.patchPhongNodeMaterial(phong(100), { model: 'power_k', options: { k: 3 } }));
  const m = patch.patchPhongNodeMaterial(phong(50), { model: 'exact' });
  out.images.switch_exact_50 = await render(m);
  out.images.switch_rational4_50 = await render(patch.setModel(m, 'rational4'));
  out.images.switch_rational4_200 = await render(patch.setExponent(m, 200));
  out.images.fresh_rational4_200 = await render(patch.patchPhongNodeMaterial(phong(200), { model: 'rational4' }));
  const data = new Uint8Array([mapRed[0], 0, 0, 255, mapRed[1], 0, 0, 255, mapRed[0], 0, 0, 255, mapRed[1], 0, 0, 255]);
  const map = new THREE.DataTexture(data, 4, 1);
  map.needsUpdate = true;
  out.images.map = await render(patch.patchPhongNodeMaterial(phong(30), { model: 'combined', shininessMap: map }));
  // a second material with another map (the same program): its own texture, not the first one's
  const swapped = new THREE.DataTexture(new Uint8Array([...data.slice(4, 8), ...data.slice(0, 4), ...data.slice(4, 8), ...data.slice(0, 4)]), 4, 1);
  swapped.needsUpdate = true;
  out.images.map_swapped = await render(patch.patchPhongNodeMaterial(phong(30), { model: 'combined', shininessMap: swapped }));
  out.mapExponents = mapRed.map((r) => Math.pow(2, 13 * r / 255));
  for (const [i, n] of out.mapExponents.entries()) {
    out.images[`map_uniform_${i}`] = await render(patch.patchPhongNodeMaterial(phong(n), { model: 'combined' }));
  }
  out.images.map_removed = await render(patch.setShininessMap(
    patch.patchPhongNodeMaterial(phong(30), { model: 'combined', shininessMap: map }), null));
  out.images.map_none = await render(patch.patchPhongNodeMaterial(phong(30), { model: 'combined' }));
  // material.shininess set directly outside the domain: three.js's own pow, then the model again
  const d = patch.patchPhongNodeMaterial(phong(30), { model: 'combined' });
  out.images.domain_30 = await render(d);
  d.shininess = 0;
  out.images.domain_0 = await render(d);
  out.images.stock_0 = await render(phong(0));
  d.shininess = 30;
  out.images.domain_back = await render(d);
  // two lights: the shader calls from_n once and the lobe twice
  const twoLights = new THREE.Scene();
  for (const position of [[0.3, 0.4, 1.0], [-1, 1, 1]]) {
    const l = new THREE.DirectionalLight(0xffffff, 0.5);
    l.position.set(...position);
    twoLights.add(l);
  }
  const probe = new THREE.Mesh(mesh.geometry, patch.patchPhongNodeMaterial(phong(30), { model: 'combined' }));
  twoLights.add(probe);
  out.shader = (await renderer.debug.getShaderAsync(twoLights, camera, probe)).fragmentShader;
  const direct = THREE.PhongLightingModel.prototype.direct;
  THREE.PhongLightingModel.prototype.direct = function (data) { return direct.call(this, data); };
  out.errors.changed_direct = error(() => patch.patchPhongNodeMaterial(phong(30)));
  THREE.PhongLightingModel.prototype.direct = direct;
  out.errors.not_phong = error(() => patch.patchPhongNodeMaterial(new THREE.MeshStandardNodeMaterial()));
  out.errors.webgl_material = error(() => patch.patchPhongNodeMaterial(new THREE.MeshPhongMaterial()));
  out.errors.bad_model = error(() => patch.setModel(m, 'phong'));
  out.errors.bad_exponent = error(() => patch.setExponent(m, 0.5));
  out.errors.bad_option = error(() => patch.setModel(m, 'power_k', { k: 0 }));
  out.errors.bad_setting = error(() => patch.patchPhongNodeMaterial(phong(30), { shininess: 30 }));
  out.errors.unpatched = error(() => patch.setExponent(phong(30), 10));
  out.models = Object.keys(patch.MODELS);
  renderer.dispose();
  return out;
};
window.harnessReady = true;
"""

PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>cubicbrdf three.js WebGPU</title>
<script type="importmap">{"imports": {"three": "./three/three.webgpu.js", "three/webgpu": "./three/three.webgpu.js",
                                      "three/tsl": "./three/three.tsl.js"}}</script>
<script type="module" src="./harness.js"></script></head><body></body></html>
"""


def _image(text: str) -> np.ndarray:
    """A read-back RGBA32F image (the row order is the backend's; the normal pass has the same)."""
    return np.frombuffer(base64.b64decode(text), dtype=np.float32).reshape(SIZE, SIZE, 4).astype(np.float64)


@pytest.fixture(scope="module")
def rendered(browser, tmp_path_factory):  # noqa: F811
    root = tmp_path_factory.mktemp("threejs_webgpu")
    os.symlink(VENDOR, root / "three")
    (root / "cubicbrdf-threejs-webgpu.js").write_text(threejs_webgpu_module())
    (root / "harness.js").write_text(HARNESS % {
        "size": SIZE, "light": ", ".join(map(str, LIGHT)), "diffuse": list(DIFFUSE), "specular": list(SPECULAR)})
    (root / "index.html").write_text(PAGE)
    context = browser.new_context(viewport={"width": 400, "height": 300})
    pg = context.new_page()
    errors = []
    pg.on("console", lambda msg: errors.append(f"console.{msg.type}: {msg.text}")
            if msg.type in ("error", "warning") else None)
    pg.on("pageerror", lambda exc: errors.append(f"pageerror: {exc}"))
    out = {}
    try:
        with static_server(root) as url:
            pg.goto(url + "index.html")
            pg.wait_for_function("window.harnessReady === true", timeout=30_000)
            for backend in BACKENDS:
                result = pg.evaluate("([b, e, r, m]) => window.runAll(b, e, r, m)",
                                     [backend, list(EXPONENTS), list(MAP_RED), EVERY_MODEL[backend]])
                result["images"] = {k: _image(v) for k, v in result["images"].items()}
                out[backend] = result
    finally:
        context.close()
    out["page_errors"] = errors
    return out


@pytest.mark.slow
def test_the_page_runs_the_pinned_release_on_both_backends(rendered):
    assert rendered["page_errors"] == []
    for backend in BACKENDS:
        assert "0." + rendered[backend]["revision"] + ".0" == THREE_RELEASE
        assert rendered[backend]["webgpu"] is (backend == "webgpu")
        assert rendered[backend]["models"] == WITH_FROM_N


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", EXPONENTS)
def test_exact_patch_matches_stock_phong(rendered, backend, n):
    images = rendered[backend]
    stock, exact = images["images"][f"stock_{n:g}"], images["images"][f"exact_{n:g}"]
    mask, *_ = _geometry(images)
    assert mask.sum() > 0.7 * np.pi / 4 * SIZE * SIZE
    assert stock[mask, :3].max() > 0.3
    assert np.abs(exact - stock).max() <= 1.0 / 255.0


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("model", ["combined", "rational4"])
@pytest.mark.parametrize("n", EXPONENTS)
def test_patched_minus_stock_is_threejs_brdf_with_the_model(rendered, backend, model, n):
    images = rendered[backend]
    predicted, tolerance, mask = _predicted_and_tolerance(images, model, n, f"stock_{n:g}")
    difference = images["images"][f"{model}_{n:g}"] - images["images"][f"stock_{n:g}"]
    miss = np.abs(difference[..., :3][mask] - predicted)
    assert np.abs(predicted).max() > 1e-4
    assert np.all(miss <= tolerance), (float(miss.max()), float(miss.mean()), float(np.abs(predicted).max()))
    assert np.all(difference[~mask] == 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("backend, model", [(b, m) for b in BACKENDS for m in EVERY_MODEL[b]])
def test_every_model_shades_as_predicted(rendered, backend, model):
    images = rendered[backend]
    trig = re.search(r"\b(atan|cos|sin|acos|asin)\(", glsl_source(cubicbrdf.LOBE_METHODS[model].glsl))
    predicted, tolerance, mask = _predicted_and_tolerance(images, model, 25.0, "stock_25",
                                                          **({"eps_lobe": EPS_TRIG_LOBE} if trig else {}))
    difference = (images["images"][f"every_{model}"] - images["images"]["stock_25"])[..., :3]
    assert np.all(np.abs(difference[mask] - predicted) <= tolerance)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_a_free_option_reaches_the_shader(rendered, backend):
    images = rendered[backend]
    difference = (images["images"]["power_k3_100"] - images["images"]["stock_100"])[..., :3]
    predicted, tolerance, mask = _predicted_and_tolerance(images, "power_k", 100.0, "stock_100",
                                                          eps_lobe=EPS_TRIG_LOBE, k=3.0)
    assert np.all(np.abs(difference[mask] - predicted) <= tolerance)
    default, _, _ = _predicted_and_tolerance(images, "power_k", 100.0, "stock_100", eps_lobe=EPS_TRIG_LOBE)
    assert not np.all(np.abs(difference[mask] - default) <= tolerance)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_set_model_set_exponent_and_the_shininess_map(rendered, backend):
    result = rendered[backend]
    images = result["images"]
    predicted, tolerance, mask = _predicted_and_tolerance(result, "rational4", 50.0, "switch_exact_50")
    difference = images["switch_rational4_50"] - images["switch_exact_50"]
    assert np.abs(predicted).max() > 1e-4
    assert np.all(np.abs(difference[..., :3][mask] - predicted) <= tolerance)
    assert np.abs(images["switch_rational4_200"] - images["switch_rational4_50"]).max() > 1e-2
    np.testing.assert_allclose(images["switch_rational4_200"], images["fresh_rational4_200"], rtol=0, atol=1e-6)
    # the shininess map: each half of the front at the exponent its texel encodes
    mask, normal, *_ = _geometry(result)
    u_left = (normal[..., 0] < -0.05) & (normal[..., 2] > 0.05)
    u_right = (normal[..., 0] > 0.05) & (normal[..., 2] > 0.05)
    assert result["mapExponents"][1] > 10 * result["mapExponents"][0]
    for image, left in (("map", "map_uniform_0"), ("map_swapped", "map_uniform_1")):
        right = "map_uniform_1" if left == "map_uniform_0" else "map_uniform_0"
        for region, same, other in ((mask & u_left, left, right), (mask & u_right, right, left)):
            assert np.abs(images[image] - images[same])[region].max() <= 2e-5 * max(1.0, images[same][region].max())
            assert np.abs(images[image] - images[other])[region].max() > 1e-2
    np.testing.assert_allclose(images["map_removed"], images["map_none"], rtol=0, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_coefficients_are_computed_once_per_fragment(rendered, backend):
    shader = rendered[backend]["shader"]
    main = shader[shader.index("main("):]
    assert main.count("cubicbrdf_three_combined_coefficients(") == 1  # from_n once, before the lights' terms
    assert main.count("cubicbrdf_three_combined_lobe(") == 2  # the lobe per light
    assert "fn cubicbrdf_combined_from_n(" in shader if backend == "webgpu" else "cubicbrdf_combined_from_n(" in shader


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_shininess_outside_the_domain_shades_as_stock(rendered, backend):
    images = rendered[backend]["images"]
    np.testing.assert_allclose(images["domain_0"], images["stock_0"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(images["domain_back"], images["domain_30"], rtol=0, atol=1e-6)
    assert np.abs(images["domain_0"] - images["domain_30"]).max() > 1e-2


@pytest.mark.slow
def test_loud_failures(rendered):
    errors = rendered["webgpu"]["errors"]
    assert errors["changed_direct"] == (
        "Error: cubicbrdf three.js WebGPU module: PhongLightingModel.prototype.direct is not the code this module "
        f"reproduces (written for three.js {THREE_RELEASE}; this is r{rendered['webgpu']['revision']})")
    assert errors["not_phong"] == "TypeError: patchPhongNodeMaterial needs a MeshPhongNodeMaterial, got MeshStandardNodeMaterial"
    assert errors["webgl_material"] == "TypeError: patchPhongNodeMaterial needs a MeshPhongNodeMaterial, got MeshPhongMaterial"
    assert errors["bad_model"].startswith("Error: unknown model \"phong\"; valid models: 'exact', ")
    assert errors["bad_exponent"] == "RangeError: exponent must be a finite number >= 1, got 0.5"
    assert errors["bad_option"] == "RangeError: model 'power_k': option 'k' must be a finite number >= 1, got 0"
    assert errors["bad_setting"].startswith("TypeError: patchPhongNodeMaterial: unknown setting 'shininess'")
    assert errors["unpatched"] == "TypeError: material is not patched: call patchPhongNodeMaterial(material) first"


def test_module_carries_the_wgsl_and_glsl_es_exports():
    from cubicbrdf.glsl.export import export_source

    text = threejs_webgpu_module("rational4")
    assert re.findall(r"^  (\w+): Object\.freeze\(\{name:", text, re.M) == ["exact", "rational4"]
    for name in ("exact", "rational4"):
        assert json.dumps(export_source(name, "wgsl")) in text  # the exports themselves, not copies of formulas
        assert json.dumps(export_source(name, "glsl-es").replace("precision highp float;\n", "")) in text
    assert json.dumps("fn cubicbrdf_three_rational4(x: f32, n: f32) -> f32 {\n"
                      "    return cubicbrdf_rational4(x, cubicbrdf_rational4_from_n(n));\n}")[1:-1] in text
    assert "float cubicbrdf_three_power_k(float x, float n, float k)" in threejs_webgpu_module("power_k")
    assert json.dumps(EXPECTED_DIRECT) in text


def test_pinned_direct_is_the_vendored_source():
    # the text the module checks at run time is the vendored three.js's, whitespace collapsed
    source = (VENDOR / "three.webgpu.js").read_text()
    start = source.index("\tdirect( { lightDirection, lightColor, reflectedLight } ) {", source.index("class PhongLightingModel"))
    end = source.index("\n\t}\n", start) + 3
    assert re.sub(r"\s+", " ", source[start:end]).strip() == EXPECTED_DIRECT


def test_cli_export_threejs_webgpu(tmp_path, capsys):
    from cubicbrdf.cli import main

    out = tmp_path / "module.js"
    assert main(["export", "--model", "combined", "--format", "threejs-webgpu", "-o", str(out)]) == 0
    assert out.read_text() == threejs_webgpu_module("combined")
    assert main(["export", "--format", "threejs-webgpu", "--table", "-o", str(tmp_path / "bad.js")]) == 2
    assert "format 'threejs-webgpu' computes its coefficients from n; it takes no table" in capsys.readouterr().err


# ------------------------------------------------------------ the explorer's renderer switch
@pytest.mark.slow
def test_explorer_switches_its_views_to_webgpu_and_back(page, tmp_path):  # noqa: F811
    """Where the browser offers WebGPU the explorer shows a renderer control; on WebGPU the views show the
    same spheres and differences as on WebGL 2 (8-bit screenshots of the elements, within 2/255: the two
    backends round and encode to sRGB each their own way), and switching back restores the WebGL 2 views."""
    import io

    from PIL import Image

    from cubicbrdf.explorer.page import site_files

    for rel, body in site_files().items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_bytes(body)

    def shot(selector):
        png = page.locator(selector).screenshot()
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.float64) / 255.0

    def settle():
        page.evaluate("window.cubicbrdfExplorer.idle()")
        page.wait_for_timeout(300)  # a WebGPU frame reaches the canvas on the next compositor frame
        page.evaluate("window.cubicbrdfExplorer.idle()")

    selectors = ['.view[data-model="stock"]', '.view[data-model="combined"]', '.diff[data-diff="combined"]']
    with static_server(tmp_path) as url:
        page.goto(url + "index.html#n=25&models=combined")
        page.wait_for_function("window.cubicbrdfExplorer && window.cubicbrdfExplorer.ready", timeout=30_000)
        page.wait_for_selector("#renderer", timeout=30_000)
        settle()
        webgl = [shot(s) for s in selectors]
        page.select_option("#renderer", "webgpu")
        page.wait_for_function("window.cubicbrdfExplorer.views.backend === 'webgpu'", timeout=30_000)
        settle()
        webgpu = [shot(s) for s in selectors]
        page.select_option("#renderer", "webgl")
        page.wait_for_function("window.cubicbrdfExplorer.views.backend === undefined", timeout=30_000)
        settle()
        back = [shot(s) for s in selectors]
        problem = page.evaluate("document.getElementById('renderer-problem').hidden")
    assert page.errors == [] and problem
    for name, a, b, c in zip(selectors, webgl, webgpu, back):
        assert a.max() > 0.5, name  # something lit is drawn
        assert np.abs(a - b).max() <= 2 / 255, name  # measured: 1/255 at a few pixels, 0 elsewhere
        assert np.abs(a - c).max() <= 1 / 255, name
