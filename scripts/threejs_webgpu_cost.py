"""Cost of the models in three.js's WebGPURenderer against stock pow, per light count, on SwiftShader.

Renders a screen-filling plane (every pixel shaded, so the fragment shader dominates) with
MeshPhongNodeMaterial, stock and given each model by ``cubicbrdf export --format threejs-webgpu``,
lit by 1, 8 or 32 point lights, into a SIZE x SIZE RGBA16F target, in Debian's chromium (Playwright).
WebGPU backend: Dawn on the SwiftShader adapter, a CPU rasteriser, so these are CPU times of the
shader code, not a GPU's. Each frame is timed by the adapter's timestamp queries where it offers
'timestamp-query' (three.js's ``trackTimestamp``), else by the wall clock from ``render()`` to
``queue.onSubmittedWorkDone()`` (both are recorded). Frames are paired and interleaved (stock, model,
stock, model, ...) after warm-up frames; the ratio is the median over pairs of model / stock.
``--backend webgl`` runs the same on WebGPURenderer's WebGL 2 fallback (timer queries through
EXT_disjoint_timer_query_webgl2 where chromium exposes it, ``--use-angle=swiftshader``; the wall clock
waits for a one-pixel read-back).

Usage: .venv/bin/python scripts/threejs_webgpu_cost.py [--pairs 15] [--size 256] [--backend webgpu]
       [--json out.json]
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import http.server
import json
import os
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np
from playwright.sync_api import sync_playwright

import cubicbrdf
from cubicbrdf.explorer.threejs_webgpu import threejs_webgpu_module

VENDOR = Path(cubicbrdf.__file__).parent / "explorer" / "vendor" / "three"
LIGHTS = (1, 8, 32)
CHROMIUM_ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--enable-unsafe-webgpu", "--use-webgpu-adapter=swiftshader",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--no-first-run", "--disable-quic"]

HARNESS = """
import * as THREE from 'three/webgpu';
import * as patch from './cubicbrdf-threejs-webgpu.js';

window.measure = async function (backend, size, lightCounts, models, pairs, warmup) {
  const renderer = new THREE.WebGPURenderer({ antialias: false, forceWebGL: backend === 'webgl', trackTimestamp: true });
  renderer.setPixelRatio(1);
  renderer.setSize(size, size);
  await renderer.init();
  const timestamps = renderer.hasFeature('timestamp-query');  // WebGL 2: EXT_disjoint_timer_query_webgl2
  const target = new THREE.RenderTarget(size, size, { type: THREE.HalfFloatType });
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.set(0, 0, 2);
  const out = { timestamps, adapter: null, results: {} };
  if (backend === 'webgpu') {
    const info = renderer.backend.device.adapterInfo || {};
    out.adapter = [info.vendor, info.architecture];
  }
  const finish = async () => {
    if (backend === 'webgpu') await renderer.backend.device.queue.onSubmittedWorkDone();
    else await renderer.readRenderTargetPixelsAsync(target, 0, 0, 1, 1);  // waits for the frame
  };
  const frame = async (scene) => {
    renderer.setRenderTarget(target);
    const t0 = performance.now();
    renderer.render(scene, camera);
    await finish();
    const wall = performance.now() - t0;
    const gpu = timestamps ? await renderer.resolveTimestampsAsync(THREE.TimestampQuery.RENDER) : null;
    return { wall, gpu };
  };
  for (const count of lightCounts) {
    const scene = new THREE.Scene();
    for (let i = 0; i < count; i++) {
      const a = 2 * Math.PI * i / count;
      const light = new THREE.PointLight(0xffffff, 1.0 / count, 0, 0);
      light.position.set(Math.cos(a), Math.sin(a), 1.5);
      scene.add(light);
    }
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(2, 2));
    scene.add(plane);
    const stock = new THREE.MeshPhongNodeMaterial({ color: 0x4080c0, specular: 0xffffff, shininess: 60 });
    out.results[count] = {};
    for (const model of models) {
      const material = patch.patchPhongNodeMaterial(
        new THREE.MeshPhongNodeMaterial({ color: 0x4080c0, specular: 0xffffff, shininess: 60 }), { model });
      for (let i = 0; i < warmup; i++) {
        plane.material = stock; await frame(scene);
        plane.material = material; await frame(scene);
      }
      const times = { stock: [], model: [] };
      for (let i = 0; i < pairs; i++) {
        const order = i % 2 === 0 ? [['stock', stock], ['model', material]] : [['model', material], ['stock', stock]];
        for (const [key, m] of order) {
          plane.material = m;
          times[key].push(await frame(scene));
        }
      }
      out.results[count][model] = times;
    }
  }
  renderer.dispose();
  return out;
};
window.ready = true;
"""

PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>cubicbrdf three.js WebGPU cost</title>
<script type="importmap">{"imports": {"three": "./three/three.webgpu.js", "three/webgpu": "./three/three.webgpu.js",
                                      "three/tsl": "./three/three.tsl.js"}}</script>
<script type="module" src="./harness.js"></script></head><body></body></html>
"""


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@contextlib.contextmanager
def _serve(root: Path):
    handler = functools.partial(_Quiet, directory=str(root))
    handler.extensions_map = {**_Quiet.extensions_map, ".js": "text/javascript"}
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


def measure(backend: str, size: int, pairs: int, warmup: int, models: list[str]) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        os.symlink(VENDOR, root / "three")
        (root / "cubicbrdf-threejs-webgpu.js").write_text(threejs_webgpu_module())
        (root / "harness.js").write_text(HARNESS)
        (root / "index.html").write_text(PAGE)
        errors: list[str] = []
        with sync_playwright() as p, _serve(root) as url:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", headless=True, args=CHROMIUM_ARGS)
            page = browser.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(url + "index.html")
            page.wait_for_function("window.ready === true", timeout=60_000)
            out = page.evaluate("(a) => window.measure(...a)", [backend, size, list(LIGHTS), models, pairs, warmup])
            browser.close()
    if errors:
        raise RuntimeError("page errors: " + "; ".join(errors))
    return out


def summarise(out: dict) -> dict:
    """Per light count and model: median stock frame (ms) and the median over pairs of model / stock."""
    key = "gpu" if out["timestamps"] else "wall"
    table = {}
    for count, per_model in out["results"].items():
        table[count] = {}
        for model, times in per_model.items():
            stock = np.array([t[key] for t in times["stock"]])
            mine = np.array([t[key] for t in times["model"]])
            ratios = mine / stock
            table[count][model] = {"stock_ms": float(np.median(stock)), "model_ms": float(np.median(mine)),
                                   "ratio": float(np.median(ratios)),
                                   "ratio_iqr": [float(np.percentile(ratios, 25)), float(np.percentile(ratios, 75))],
                                   "wall_ratio": float(np.median(np.array([t["wall"] for t in times["model"]])
                                                                 / np.array([t["wall"] for t in times["stock"]])))}
    return table


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--backend", choices=("webgpu", "webgl"), default="webgpu")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--pairs", type=int, default=15)
    parser.add_argument("--warmup", type=int, default=3)
    parser.add_argument("--models", default=None, help="comma-separated (default: every model with from_n)")
    parser.add_argument("--json", default=None, help="write the raw times and the summary here")
    args = parser.parse_args(argv)
    models = args.models.split(",") if args.models else [
        name for name, m in cubicbrdf.LOBE_METHODS.items() if m.shader().from_n]
    out = measure(args.backend, args.size, args.pairs, args.warmup, models)
    table = summarise(out)
    clock = "timestamp queries" if out["timestamps"] else "wall clock"
    print(f"three.js WebGPURenderer ({args.backend} backend, adapter {out['adapter']}), SwiftShader (CPU), "
          f"{args.size}x{args.size}, {args.pairs} interleaved pairs, {clock}; model / stock pow, median over pairs")
    print("| model | " + " | ".join(f"{c} light{'s' if c != 1 else ''}" for c in LIGHTS) + " |")
    print("|---|" + "---|" * len(LIGHTS))
    print("| stock (ms) | " + " | ".join(f"{table[str(c)][models[0]]['stock_ms']:.2f}" for c in LIGHTS) + " |")
    for model in models:
        print(f"| {model} | " + " | ".join(
            f"{table[str(c)][model]['ratio']:.2f} ({table[str(c)][model]['ratio_iqr'][0]:.2f}-"
            f"{table[str(c)][model]['ratio_iqr'][1]:.2f})" for c in LIGHTS) + " |")
    if args.json:
        Path(args.json).write_text(json.dumps({"raw": out, "summary": table, "args": vars(args)}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
