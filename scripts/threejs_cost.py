"""What the three.js patch costs per model, against three.js's stock pow, with 1, 8 and 32 lights.

Renders a sphere that fills a square frame (orthographic camera, N white DirectionalLights spread
over the front hemisphere, RGBA8 render target) with the vendored three.js 0.187.0 in Debian's
chromium, once with the stock ``MeshPhongMaterial`` and once with the same material patched
(``cubicbrdf export --format threejs``) to each model, and times each frame on the device with
the backend's GPU timer. Measurements are paired and interleaved: every repetition visits the
models in a fresh random order and times stock and patched back to back (alternating which comes
first), so drift of a shared machine hits both sides of a pair; the figures per model are the
median over pairs of t_patched / t_stock (and its interquartile range) and the ratio of the two
sides' 10th-percentile times (the least disturbed samples: load only ever adds time), with the
median stock frame time.

Backends (``--backend``):

- ``webgl``: three.js's WebGLRenderer through ANGLE on SwiftShader (``--use-angle=swiftshader``),
  timed by ``EXT_disjoint_timer_query_webgl2`` (TIME_ELAPSED around ``renderer.render``; a
  disjoint sample is dropped). SwiftShader is a CPU rasteriser: its ratios say what the shader's
  arithmetic costs on a CPU's SIMD lanes, not what a GPU does.

A backend is an entry of :data:`BACKENDS`: chromium flags and a harness module that defines
``window.measure({models, lights, n, size, pairs, repeat})`` and returns
``{renderer, timer, samples: {"<lights>": {"<model>": [[stock_ns, patched_ns], ...]}}}``; add one
(WebGPU: its renderer and timestamp queries) and ``--backend`` takes it.

Usage:
    .venv/bin/python scripts/threejs_cost.py [--backend webgl] [--lights 1,8,32] [--pairs 40]
        [--size 256] [--n 64] [--json docs/figures/threejs-cost-webgl.json]
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import http.server
import json
import os
import re
import sys
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import cubicbrdf
from cubicbrdf.explorer.threejs import THREE_RELEASE, threejs_module

VENDOR = Path(cubicbrdf.__file__).parent / "explorer" / "vendor" / "three"
COMMON_ARGS = ["--no-sandbox", "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--no-first-run", "--disable-quic"]

WEBGL_HARNESS = """
import * as THREE from 'three';
import * as patch from './cubicbrdf-threejs.js';

function lightsScene(count, geometry) {
  const scene = new THREE.Scene();
  // directions spread over the front hemisphere (a Fibonacci spiral), total intensity 1
  for (let i = 0; i < count; i++) {
    const z = 1 - (i + 0.5) / count, r = Math.sqrt(1 - z * z), a = i * 2.399963229728653;
    const light = new THREE.DirectionalLight(0xffffff, 1 / count);
    light.position.set(r * Math.cos(a), r * Math.sin(a), z);
    scene.add(light);
  }
  scene.add(new THREE.Mesh(geometry));
  return scene;
}

const sleep = () => new Promise((resolve) => setTimeout(resolve, 0));

window.measure = async function ({ models, lights, n, size, pairs, repeat }) {
  const renderer = new THREE.WebGLRenderer({ antialias: false, powerPreference: 'high-performance' });
  renderer.setPixelRatio(1);
  renderer.setSize(size, size);
  const gl = renderer.getContext();
  const ext = gl.getExtension('EXT_disjoint_timer_query_webgl2');
  if (!ext) throw new Error('EXT_disjoint_timer_query_webgl2 is not exposed');
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const target = new THREE.WebGLRenderTarget(size, size);
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.set(0, 0, 4);
  const geometry = new THREE.SphereGeometry(1.0, 96, 64);
  const phong = () => new THREE.MeshPhongMaterial({ color: 0x334466, specular: 0x999999, shininess: n });
  const materials = { stock: phong() };
  for (const m of models) materials[m] = patch.patchPhongMaterial(phong(), { model: m });

  async function timed(scene, material) {
    scene.children[scene.children.length - 1].material = material;
    renderer.setRenderTarget(target);
    const query = gl.createQuery();
    gl.beginQuery(ext.TIME_ELAPSED_EXT, query);
    for (let i = 0; i < repeat; i++) renderer.render(scene, camera);
    gl.endQuery(ext.TIME_ELAPSED_EXT);
    gl.flush();
    while (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) await sleep();
    const ns = gl.getQueryParameter(query, gl.QUERY_RESULT);
    const disjoint = gl.getParameter(ext.GPU_DISJOINT_EXT);
    gl.deleteQuery(query);
    return disjoint ? null : ns / repeat;
  }

  const samples = {};
  for (const count of lights) {
    const scene = lightsScene(count, geometry);
    for (const m of Object.keys(materials)) await timed(scene, materials[m]);  // compile, warm up
    const rows = Object.fromEntries(models.map((m) => [m, []]));
    for (let rep = 0; rep < pairs; rep++) {
      const order = models.slice().sort(() => Math.random() - 0.5);
      for (const [i, m] of order.entries()) {
        const stockFirst = (rep + i) % 2 === 0;
        const a = await timed(scene, stockFirst ? materials.stock : materials[m]);
        const b = await timed(scene, stockFirst ? materials[m] : materials.stock);
        if (a !== null && b !== null) rows[m].push(stockFirst ? [a, b] : [b, a]);
      }
    }
    samples[String(count)] = rows;
  }
  renderer.setRenderTarget(null);
  const name = debug ? gl.getParameter(debug.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  return { renderer: name, timer: 'EXT_disjoint_timer_query_webgl2 TIME_ELAPSED', revision: THREE.REVISION, samples };
};
window.harnessReady = true;
"""

PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>cubicbrdf three.js cost</title>
<script type="importmap">{"imports": {"three": "./three/three.module.js"}}</script>
<script type="module" src="./harness.js"></script></head><body></body></html>
"""


@dataclass(frozen=True)
class Backend:
    """How one renderer is measured: chromium's flags, the harness module, and ``files()``: more files
    the harness imports, by path in the page's folder (made when the page is, e.g. a generated module)."""

    name: str
    label: str
    chromium_args: list[str]
    harness: str
    files: Callable[[], dict[str, str]] = field(default=dict)


BACKENDS = {
    "webgl": Backend("webgl", "WebGL 2 on SwiftShader (a CPU rasteriser), EXT_disjoint_timer_query_webgl2",
                     ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"], WEBGL_HARNESS),
}
"""Backend name -> how it is measured (``--backend``)."""


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@contextlib.contextmanager
def _serve(root: Path):
    handler = functools.partial(_Quiet, directory=str(root))
    handler.extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map, ".js": "text/javascript"}
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


def measure(backend: Backend, models: list[str], lights: list[int], *, n: float, size: int, pairs: int,
            repeat: int) -> dict:
    """Run the backend's harness in chromium; returns its result (renderer, timer, samples)."""
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        os.symlink(VENDOR, root / "three")
        (root / "cubicbrdf-threejs.js").write_text(threejs_module())
        (root / "harness.js").write_text(backend.harness)
        (root / "index.html").write_text(PAGE)
        for rel, text in backend.files().items():
            (root / rel).write_text(text)
        with _serve(root) as url, sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                        args=COMMON_ARGS + backend.chromium_args)
            try:
                page = browser.new_page()
                errors = []
                page.on("pageerror", lambda exc: errors.append(str(exc)))
                page.goto(url + "index.html")
                page.wait_for_function("window.harnessReady === true", timeout=60_000)
                result = page.evaluate("(c) => window.measure(c)", {
                    "models": models, "lights": lights, "n": n, "size": size, "pairs": pairs, "repeat": repeat})
            finally:
                browser.close()
    if errors:
        raise RuntimeError("; ".join(errors))
    return result


def summarise(result: dict) -> dict:
    """Per light count and model: median ratio patched / stock over pairs, its quartiles, median times (ms)."""
    out = {}
    for count, rows in result["samples"].items():
        out[count] = {}
        for model, pairs in rows.items():
            a = np.asarray(pairs, dtype=np.float64).reshape(-1, 2)
            ratio = a[:, 1] / a[:, 0]
            out[count][model] = {
                "pairs": len(a),
                "ratio_median": float(np.median(ratio)),
                "ratio_q1": float(np.percentile(ratio, 25)),
                "ratio_q3": float(np.percentile(ratio, 75)),
                "stock_ms": float(np.median(a[:, 0]) / 1e6),
                "patched_ms": float(np.median(a[:, 1]) / 1e6),
                # the least disturbed samples of each side (a shared machine only ever adds time)
                "fast_ratio": float(np.percentile(a[:, 1], 10) / np.percentile(a[:, 0], 10)),
            }
    return out


def markdown(summary: dict, models: list[str]) -> str:
    """The table: one row per model, one column per light count: the median ratio to stock pow over
    pairs (its quartiles), and the ratio of the two sides' 10th-percentile times."""
    counts = list(summary)
    head = "| model | " + " | ".join(f"{c} light{'s' if c != '1' else ''}" for c in counts) + " |"
    lines = [head, "|---|" + "---|" * len(counts)]
    stock = [np.median([summary[c][m]["stock_ms"] for m in models]) for c in counts]
    lines.append("| stock pow, ms per frame | " + " | ".join(f"{s:.2f} ms" for s in stock) + " |")
    for m in models:
        cells = [f"{summary[c][m]['ratio_median']:.2f} ({summary[c][m]['ratio_q1']:.2f}-{summary[c][m]['ratio_q3']:.2f}); "
                 f"{summary[c][m]['fast_ratio']:.2f}" for c in counts]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--backend", default="webgl", choices=sorted(BACKENDS))
    parser.add_argument("--lights", default="1,8,32", help="comma-separated light counts")
    parser.add_argument("--models", default="all", help="comma-separated models of the patch, or 'all'")
    parser.add_argument("--pairs", type=int, default=40, help="timed pairs per model and light count")
    parser.add_argument("--repeat", type=int, default=1, help="frames per timed sample")
    parser.add_argument("--size", type=int, default=256, help="frame width and height in pixels")
    parser.add_argument("--n", type=float, default=64.0, help="the material's shininess")
    parser.add_argument("--json", type=Path, default=None, help="write the samples and summary here")
    args = parser.parse_args(argv)
    from cubicbrdf.glsl.javascript import models_with_from_n

    models = models_with_from_n("all") if args.models == "all" else args.models.split(",")
    lights = [int(c) for c in args.lights.split(",")]
    backend = BACKENDS[args.backend]
    result = measure(backend, models, lights, n=args.n, size=args.size, pairs=args.pairs, repeat=args.repeat)
    summary = summarise(result)
    print(f"three.js {THREE_RELEASE} (r{result['revision']}), {backend.label}; renderer: {result['renderer']}; "
          f"{args.size}x{args.size}, n = {args.n:g}, {args.pairs} pairs x {args.repeat} frames; "
          "median t_patched / t_stock over pairs (quartiles); ratio of 10th-percentile times:")
    print(markdown(summary, models))
    if args.json is not None:
        doc = {"backend": backend.name, "label": backend.label, "three": THREE_RELEASE, "size": args.size,
               "n": args.n, "pairs": args.pairs, "repeat": args.repeat, "renderer": result["renderer"],
               "timer": result["timer"], "summary": summary,
               "samples": {c: {m: [[round(a), round(b)] for a, b in pairs] for m, pairs in rows.items()}
                           for c, rows in result["samples"].items()}}  # ns; [stock, patched] per pair
        text = json.dumps(doc, indent=1)
        text = re.sub(r"\[\s+(\d+),\s+(\d+)\s+\]", r"[\1, \2]", text)  # one pair a line
        args.json.write_text(text + "\n")
        print(f"wrote {args.json}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
