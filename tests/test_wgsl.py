"""The WGSL dialect (cubicbrdf.glsl.wgsl) and its export, checked by a real WGSL compiler.

The translator's subset and refusals are checked in Python. The exports are compiled by Tint inside
Debian's chromium (WebGPU through Dawn on the SwiftShader adapter, a page served from 127.0.0.1:
WebGPU needs a secure context): getCompilationInfo must report nothing, and a compute shader
evaluates every model with an in-shader from_n (and the exponent conventions) on the analysis
grid (cubicbrdf.analysis's whole-lobe domain: per n, 1025 uniform points, 1025 on [1 - 40 s, 1)
and 1025 with 1 - x log-spaced in [s/1000, 1)), n in [1, 1e5], against the numpy models in
float64 at the same float32 inputs. Bounds: 1e-6 for the stable lobes with in-shader
coefficients (the GL check of the same functions, tests/test_from_n.py, allows 2e-6); exact held
to the pow bound that WGSL and GLSL share (exp2(y log2 x): exp2 within 3 + 2|y log2 x| ulp, log2
within 2^-21 absolute on [0.5, 2], 3 ulp elsewhere); power-k to the GL check's 5e-5 plus what
WGSL's cos may add: an absolute error of 2^-11 on [-pi, pi] (the WGSL spec's accuracy table), which
moves cos^k(y) by up to k cos^(k-1)(y) 2^-11; SwiftShader uses that latitude (power-k4 7.3e-4,
independent of n, where llvmpipe's GLSL gives 1.6e-5). A copy with one function broken must fail
the same check.
"""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cubicbrdf import LOBE_METHODS, lobe
from cubicbrdf.analysis import Grid, _whole_lobe_domain
from cubicbrdf.cli import main
from cubicbrdf.conventions import CONVENTION_FUNCTIONS, exponent_from_roughness
from cubicbrdf.glsl import SHADER_LOBES, glsl_source, library_source, shader_lobe
from cubicbrdf.glsl.export import export_source
from cubicbrdf.glsl.in_shader import from_n_call
from cubicbrdf.glsl.translate import to_dialect
from cubicbrdf.glsl.wgsl import to_wgsl

from _browser import browser, static_server  # noqa: F401  (pytest fixture)
from _support import unfused_mad_error

WITH_FROM_N = [name for name, model in LOBE_METHODS.items() if model.shader().from_n]
CHECKED = [*WITH_FROM_N, "power_k_k3"]
"""Each model through its from_n (free options at their defaults), and power_k with k = 3."""
N_VALUES = np.unique(np.concatenate([[1.0, 1.0001, 1.5, 2.0, 2.7725887, 3.0], np.geomspace(1, 1e5, 48)]))
BOUND = 1e-6
"""A stable lobe with in-shader coefficients in float32."""
POWER_K_BOUND = 5e-5
"""power-k on the GL device (tests/test_export.py), before WGSL's latitude for cos."""
WGSL_COS = 2.0**-11
"""WGSL's accuracy of cos: absolute, on [-pi, pi]."""
CONVENTION_RTOL = 4e-6
"""gloss is exp2(13 r): WGSL's exp2 is within 3 + 2|13 r| ulp (<= 29 ulp = 3.5e-6 relative)."""
SIGNATURE = re.compile(r"^fn (cubicbrdf_\w+)\(([^)]*)\)(?: -> (\w+))?", re.M)


# ------------------------------------------------------------ the translator, in Python
def test_translation_of_the_subset():
    src = ("struct S {\n    float a;    // the a\n};\n\n"
           "float f(float x, S c) {\n    x = clamp(x, 0.0, 1.0);\n    float y = x * c.a;\n    float z = 1.0;\n"
           "    for (int i = 0; i < 2; ++i) { z = z * y; }\n    if (z > 1.0)\n        return 1.0;\n"
           "    return z > 0.5 ? atan(z, 1.0) : inversesqrt(z + 1.0);\n}\n")
    assert to_wgsl(src) == (
        "struct S {\n    a: f32,    // the a\n}\n\n"
        "fn f(x_in: f32, c: S) -> f32 {\n    var x: f32 = x_in;\n    x = clamp(x, 0.0, 1.0);\n"
        "    let y: f32 = x * c.a;\n    var z: f32 = 1.0;\n"
        "    for (var i: i32 = 0; i < 2; i++) { z = z * y; }\n    if (z > 1.0) {\n        return 1.0;\n    }\n"
        "    return select(inverseSqrt(z + 1.0), atan2(z, 1.0), z > 0.5);\n}\n")
    # a struct filled field by field is a zero-initialised var; a literal that WGSL would refuse to round
    assert to_wgsl("S g(float n) { S c; c.a = max(n, -3.4028235e38); return c; }\nstruct S { float a; };") == (
        "fn g(n: f32) -> S { var c: S; c.a = max(n, -3.4028234663852886e+38); return c; }\nstruct S { a: f32, }")
    assert to_dialect("float f(float x) { return x; }", "wgsl") == "fn f(x: f32) -> f32 { return x; }"


@settings(max_examples=200, deadline=None)
@example(3.4028235e38)  # float32's maximum as GLSL sources write it: above the maximum, rounds to it
@example(3.4028235677973362e38)  # just below the rounding boundary
@example(1.401298464324817e-45)
@given(st.floats(min_value=-3.5e38, max_value=3.5e38, allow_nan=False, allow_infinity=False))
def test_a_literal_denotes_the_same_float32_within_range(value):
    # WGSL rounds a literal to f32 like GLSL does, but refuses one beyond f32's range: each literal that
    # GLSL would round to a finite f32 becomes one WGSL accepts, with the same f32 value
    text = repr(abs(value))
    with np.errstate(over="ignore"):
        finite = np.isfinite(np.float32(float(text)))
    if not finite:
        return  # GLSL would overflow too: nothing to keep
    out = to_wgsl(f"float f() {{ return {text}; }}")
    literal = re.fullmatch(r"fn f\(\) -> f32 \{ return (\S+); \}", out).group(1)
    assert np.float32(float(literal)) == np.float32(float(text))
    assert abs(float(literal)) <= float(np.finfo(np.float32).max)


@pytest.mark.parametrize(
    "source, message",
    [
        ("void f(out float x) { x = 1.0; }", "out parameters have no WGSL translation"),
        ("float f(float x) { return tanh(x); }", "GLSL function 'tanh' has no WGSL translation"),
        ("float f(float a, float b) { return a > b && b > 0.0 || a < 0.0 ? 1.0 : 0.0; }", "'&&' and '||' mixed"),
        ("float f(float loop) { return loop; }", "name 'loop' is a WGSL keyword"),
        ("float f(float x) { float a[2]; return x; }", "array variable 'a'"),
        ("float f(mat3 m) { return 1.0; }", "type 'mat3' has no WGSL translation"),
        ("uniform float u;", "at the top level has no WGSL translation"),
        ("float f(float x) { float a = 1.0, b = 2.0; return x; }", "several variables in one statement"),
    ],
)
def test_outside_the_subset_is_refused(source, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        to_wgsl(source)


def test_every_glsl_function_is_translated_once():
    glsl = library_source(list(SHADER_LOBES))
    wgsl = export_source("all", "wgsl")
    translated = re.findall(r"^fn (\w+)\(", wgsl, re.M)
    assert len(translated) == len(set(translated))
    assert set(re.findall(r"^\w+ (cubicbrdf_\w+)\(", glsl, re.M)) <= set(translated)
    assert {fn for fn in CONVENTION_FUNCTIONS.values()} <= set(translated)
    assert {LOBE_METHODS[m].shader().from_n for m in WITH_FROM_N} <= set(translated)
    assert set(re.findall(r"^struct (\w+)", wgsl, re.M)) == {lobe.struct for lobe in SHADER_LOBES.values()}


def test_cli_writes_wgsl_and_refuses_a_table(tmp_path, capsys):
    out = tmp_path / "combined.wgsl"
    assert main(["export", "--format", "wgsl", "--model", "combined", "--shader", "--exponent-map", "gloss",
                 "-o", str(out)]) == 0
    text = out.read_text()
    assert "@vertex\nfn vs_main(" in text and "let lobe = cubicbrdf_combined_from_n(n);" in text
    assert "cubicbrdf_exponent_from_gloss(textureSample(u_exponent_map, u_exponent_sampler, v.uv).r)" in text
    assert main(["export", "--format", "wgsl", "--table", "-o", str(tmp_path / "t.wgsl")]) == 2
    assert "'wgsl' has no coefficient table" in capsys.readouterr().err
    assert not (tmp_path / "t.wgsl").exists()
    # a form alone is for the GLSL-family formats; WGSL exports models (their stable and monomial forms together)
    assert main(["export", "--format", "wgsl", "--model", "combined:monomial", "-o", str(tmp_path / "f.wgsl")]) == 2
    assert "--format wgsl exports models by name" in capsys.readouterr().err
    assert "fn cubicbrdf_combined_monomial(" in export_source("combined", "wgsl")


# ------------------------------------------------------------ in chromium's WebGPU (Tint)
HARNESS = """
window.cubicbrdfDevice = async () => {
  if (!window.device) {
    const adapter = await navigator.gpu.requestAdapter();
    window.device = await adapter.requestDevice();
    window.adapterInfo = [adapter.info.vendor, adapter.info.architecture];
  }
  return window.device;
};
window.compile = async (code) => {
  const device = await cubicbrdfDevice();
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  return { module, messages: info.messages.map((m) => `${m.type} ${m.lineNum}:${m.linePos} ${m.message}`) };
};
window.pipelineErrors = async (code, kind) => {
  const device = await cubicbrdfDevice();
  const { module, messages } = await compile(code);
  device.pushErrorScope("validation");
  if (kind === "compute") {
    device.createComputePipeline({ layout: "auto", compute: { module, entryPoint: "cubicbrdf_check" } });
  } else {
    device.createRenderPipeline({
      layout: "auto",
      vertex: { module, entryPoint: "vs_main", buffers: [0, 1, 2].map((i) => ({
        arrayStride: i === 2 ? 8 : 12,
        attributes: [{ shaderLocation: i, offset: 0, format: i === 2 ? "float32x2" : "float32x3" }] })) },
      fragment: { module, entryPoint: "fs_main", targets: [{ format: "rgba8unorm" }] },
    });
  }
  const error = await device.popErrorScope();
  return { messages, error: error ? error.message : null, adapter: window.adapterInfo };
};
window.renderExample = async (code, frame, lobe, mapRed, k, size) => {
  // a flat quad (z = 0, normal +z) filling the frame, drawn by the example's vs_main / fs_main
  const device = await cubicbrdfDevice();
  const { module, messages } = await compile(code);
  const usage = GPUBufferUsage;
  const buffer = (data, use) => {
    const b = device.createBuffer({ size: Math.max(16, Math.ceil(data.byteLength / 16) * 16), usage: use | usage.COPY_DST });
    device.queue.writeBuffer(b, 0, data);
    return b;
  };
  const quad = [[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]];
  const positions = buffer(new Float32Array(quad.flatMap(([x, y]) => [x, y, 0])), usage.VERTEX);
  const normals = buffer(new Float32Array(quad.flatMap(() => [0, 0, 1])), usage.VERTEX);
  const uvs = buffer(new Float32Array(quad.flatMap(([x, y]) => [(x + 1) / 2, (1 - y) / 2])), usage.VERTEX);
  device.pushErrorScope("validation");
  const pipeline = device.createRenderPipeline({
    layout: "auto",
    vertex: { module, entryPoint: "vs_main", buffers: [0, 1, 2].map((i) => ({
      arrayStride: i === 2 ? 8 : 12,
      attributes: [{ shaderLocation: i, offset: 0, format: i === 2 ? "float32x2" : "float32x3" }] })) },
    fragment: { module, entryPoint: "fs_main", targets: [{ format: "rgba32float" }] },
  });
  const entries = [{ binding: 0, resource: { buffer: buffer(new Float32Array(frame), usage.UNIFORM) } }];
  if (lobe !== null) {
    entries.push({ binding: 1, resource: { buffer: buffer(new Float32Array(lobe), usage.UNIFORM) } });
  } else {
    const map = device.createTexture({ size: [1, 1], format: "rgba8unorm", usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST });
    device.queue.writeTexture({ texture: map }, new Uint8Array([mapRed, 0, 0, 255]), { bytesPerRow: 4 }, [1, 1]);
    entries.push({ binding: 1, resource: map.createView() }, { binding: 2, resource: device.createSampler({ magFilter: "linear", minFilter: "linear" }) });
    if (k !== null) entries.push({ binding: 3, resource: { buffer: buffer(new Float32Array([k]), usage.UNIFORM) } });
  }
  const bind = device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries });
  const target = device.createTexture({ size: [size, size], format: "rgba32float", usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC });
  const read = device.createBuffer({ size: size * size * 16, usage: usage.MAP_READ | usage.COPY_DST });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginRenderPass({ colorAttachments: [{ view: target.createView(), loadOp: "clear", storeOp: "store", clearValue: [0, 0, 0, 0] }] });
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, bind);
  [positions, normals, uvs].forEach((b, i) => pass.setVertexBuffer(i, b));
  pass.draw(6);
  pass.end();
  encoder.copyTextureToBuffer({ texture: target }, { buffer: read, bytesPerRow: size * 16 }, [size, size]);
  device.queue.submit([encoder.finish()]);
  const error = await device.popErrorScope();
  await read.mapAsync(GPUMapMode.READ);
  const pixels = Array.from(new Float32Array(read.getMappedRange()));
  read.unmap();
  return { messages, error: error ? error.message : null, pixels };
};
window.evaluate = async (code, inputUrl, outputs) => {
  const device = await cubicbrdfDevice();
  const { module, messages } = await compile(code);
  const input = new Float32Array(await (await fetch(inputUrl)).arrayBuffer());
  const count = input.length / 2;
  const usage = GPUBufferUsage;
  const inBuf = device.createBuffer({ size: input.byteLength, usage: usage.STORAGE | usage.COPY_DST });
  device.queue.writeBuffer(inBuf, 0, input);
  const size = count * outputs * 4;
  const outBuf = device.createBuffer({ size, usage: usage.STORAGE | usage.COPY_SRC });
  const readBuf = device.createBuffer({ size, usage: usage.MAP_READ | usage.COPY_DST });
  device.pushErrorScope("validation");
  const pipeline = device.createComputePipeline({ layout: "auto", compute: { module, entryPoint: "cubicbrdf_check" } });
  const bind = device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries: [
    { binding: 0, resource: { buffer: inBuf } }, { binding: 1, resource: { buffer: outBuf } }] });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, bind);
  pass.dispatchWorkgroups(Math.ceil(count / 64));
  pass.end();
  encoder.copyBufferToBuffer(outBuf, 0, readBuf, 0, size);
  device.queue.submit([encoder.finish()]);
  const error = await device.popErrorScope();
  await readBuf.mapAsync(GPUMapMode.READ);
  const blob = new Blob([readBuf.getMappedRange().slice(0)]);
  readBuf.unmap();
  [inBuf, outBuf, readBuf].forEach((b) => b.destroy());
  const data = await new Promise((resolve) => {
    const reader = new FileReader();
    reader.onload = () => resolve(reader.result.split(",", 2)[1]);
    reader.readAsDataURL(blob);
  });
  return { messages, error: error ? error.message : null, data };
};
"""


@pytest.fixture(scope="module")
def gpu(browser, tmp_path_factory):  # noqa: F811
    """One page on a loopback server (WebGPU needs a secure context), its GPU device made once."""
    root = tmp_path_factory.mktemp("wgsl")
    (root / "index.html").write_text('<!doctype html><link rel="icon" href="data:,"><title>wgsl</title>')
    (root / "harness.js").write_text(HARNESS)
    context = browser.new_context()
    page = context.new_page()
    page.errors = []
    page.on("console", lambda msg: page.errors.append(msg.text) if msg.type == "error" else None)
    page.on("pageerror", lambda exc: page.errors.append(str(exc)))
    with static_server(root) as url:
        page.goto(url + "index.html")
        page.add_script_tag(url=url + "harness.js")
        has_gpu = page.evaluate("() => !!navigator.gpu")
        assert has_gpu, "chromium exposes no navigator.gpu (flags: tests/_browser.py CHROMIUM_ARGS)"
        page.root = root
        yield page
    context.close()


def _grid() -> tuple[np.ndarray, np.ndarray]:
    """The analysis grid (whole-lobe domain) for each of N_VALUES, as float32 (x, n) pairs."""
    x = _whole_lobe_domain(Grid())(N_VALUES)
    n = np.broadcast_to(N_VALUES[:, None], x.shape)
    return x.ravel().astype(np.float32), n.ravel().astype(np.float32)


def _calls() -> list[str]:
    """One WGSL expression per checked model and per convention, of x and n."""
    calls = []
    for name in CHECKED:
        model, call = ("power_k", "cubicbrdf_power_k_from_n(n, 3.0)") if name == "power_k_k3" else (
            name, from_n_call(name).replace(", k)", ", 4.0)"))
        sl = shader_lobe(model)
        calls.append(f"{sl.function}(x, {sl.load}({call}))")
    return calls + [f"{fn}(x)" for fn in CONVENTION_FUNCTIONS.values()]


def _check_module(library: str) -> str:
    body = "\n".join(f"    outputs[{i}u * count + i] = {call};" for i, call in enumerate(_calls()))
    return (f"{library}\n@group(0) @binding(0) var<storage, read> inputs: array<vec2f>;\n"
            "@group(0) @binding(1) var<storage, read_write> outputs: array<f32>;\n\n"
            "@compute @workgroup_size(64)\nfn cubicbrdf_check(@builtin(global_invocation_id) id: vec3u) {\n"
            "    let count = arrayLength(&inputs);\n    let i = id.x;\n    if (i >= count) {\n        return;\n    }\n"
            f"    let x = inputs[i].x;\n    let n = inputs[i].y;\n{body}\n}}\n")


def _run(gpu, library: str) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray]:
    x, n = _grid()
    (gpu.root / "inputs.bin").write_bytes(np.stack([x, n], axis=-1).tobytes())
    result = gpu.evaluate("([code, count]) => evaluate(code, 'inputs.bin', count)",
                          [_check_module(library), len(_calls())])
    values = np.frombuffer(base64.b64decode(result.pop("data")), np.float32).reshape(len(_calls()), x.size)
    return result, x, n, values


def _tolerance(name: str, x: np.ndarray, n: np.ndarray, ref: np.ndarray):
    kernel = LOBE_METHODS["power_k" if name == "power_k_k3" else name].glsl  # power-k's presets share its file
    if kernel == "exact":
        with np.errstate(divide="ignore"):
            arg = np.abs(n * np.log2(x))
        arg = np.where(np.isfinite(arg), arg, 0)
        return ref * (np.log(2) * n * 2.0**-21 + (3 + 2 * arg) * 2.0**-23) + 1e-7
    if kernel == "power_k":
        k = 3.0 if name == "power_k_k3" else float(LOBE_METHODS[name].fixed.get("k", 4.0))
        return POWER_K_BOUND + k * ref ** ((k - 1) / k) * WGSL_COS  # d(h^k) = k h^(k-1) dh, h = f^(1/k)
    return BOUND + unfused_mad_error(kernel, x, n, ref)  # SwiftShader does not fuse exp2lin's x c - c


def _errors(x32: np.ndarray, n32: np.ndarray, values: np.ndarray) -> dict[str, tuple[float, bool]]:
    """Worst absolute error of each model (and worst relative one of each convention), and whether it is within bounds."""
    x, n = x32.astype(np.float64), n32.astype(np.float64)
    out = {}
    for name, got in zip(CHECKED, values):
        method, options = ("power_k", {"k": 3.0}) if name == "power_k_k3" else (
            name, {"k": 4.0} if "k" in LOBE_METHODS[name].options else {})
        ref = lobe(x, n, method, backend="numpy", **options)
        keep = x**n >= 0.5 if name == "cubic" else np.ones(x.shape, bool)  # the cubic is a lobe on its epicentre
        err = np.abs(got.astype(np.float64) - ref)[keep]
        out[name] = (float(err.max()), bool(np.all(err <= np.broadcast_to(_tolerance(name, x, n, ref), x.shape)[keep])))
    for convention, got in zip(CONVENTION_FUNCTIONS, values[len(CHECKED):]):
        ref = exponent_from_roughness(x, convention)
        rel = np.abs(got.astype(np.float64) - ref) / ref
        out[convention] = (float(rel.max()), bool(rel.max() <= CONVENTION_RTOL))
    return out


def test_every_model_in_webgpu_matches_numpy(gpu):
    result, x, n, values = _run(gpu, export_source("all", "wgsl"))
    assert result["messages"] == [] and result["error"] is None, result
    errors = _errors(x, n, values)
    assert all(ok for _, ok in errors.values()), {k: e for k, (e, ok) in errors.items() if not ok}
    assert gpu.errors == []


def test_a_broken_function_fails_the_check(gpu):
    # the harness must be able to fail: the cubic's bracket off by 1e-4 of its t^2 term, and a typo
    good = export_source("all", "wgsl")
    broken = good.replace("return 1.0 + t * (h1 + t * h2);", "return 1.0 + t * (h1 + t * h2 * 1.0001);")
    assert broken != good
    result, x, n, values = _run(gpu, broken)
    assert result["messages"] == []
    errors = _errors(x, n, values)
    assert not errors["cubic"][1] and not errors["combined"][1] and errors["tail"][1], errors
    typo = gpu.evaluate("(code) => pipelineErrors(code, 'compute')",
                        _check_module(good.replace("return alpha + beta * u;", "return alpha + beta * w;")))
    assert any(m.startswith("error") and "unresolved value 'w'" in m for m in typo["messages"]), typo


def _every_function_caller(library: str) -> str:
    """A compute entry point that calls every cubicbrdf_* function of ``library`` (its result stored)."""
    terms = []
    structs = {name: re.search(r"(\w+): f32,", body).group(1)  # each struct's first f32 field
               for name, body in re.findall(r"^struct (\w+) \{(.*?)^\}", library, re.M | re.S)}
    for name, params, ret in SIGNATURE.findall(library):
        args = []
        for param in filter(None, (p.strip() for p in params.split(","))):
            ptype = param.split(":")[1].strip()
            args.append({"f32": "v", "i32": "i32(v)"}.get(ptype, f"{ptype}()"))
        call = f"{name}({', '.join(args)})"
        terms.append(call if ret == "f32" else f"{call}.{structs.get(ret, 'x')}")  # a struct's first field, a vector's x
    body = " + ".join(terms)
    return (f"{library}\n@group(0) @binding(0) var<storage, read> inputs: array<vec2f>;\n"
            "@group(0) @binding(1) var<storage, read_write> outputs: array<f32>;\n"
            "@compute @workgroup_size(1)\nfn cubicbrdf_check() {\n    let v = inputs[0].x;\n"
            f"    outputs[0] = {body};\n}}\n")


def test_every_exported_function_compiles_without_a_message(gpu):
    library = export_source("all", "wgsl") + "\n" + to_wgsl(glsl_source("illumination"))
    source = _every_function_caller(library)
    called = re.findall(r"(cubicbrdf_\w+)\(", source.split("outputs[0] = ")[1])
    assert sorted(called) == sorted(re.findall(r"^fn (cubicbrdf_\w+)\(", library, re.M))  # each one, once
    assert "cubicbrdf_poly8_support" in called and "cubicbrdf_physical_illumination" in called
    result = gpu.evaluate("(code) => pipelineErrors(code, 'compute')", source)
    assert result == {"messages": [], "error": None, "adapter": ["google", "swiftshader"]}


EXAMPLES = [(m, "blinn", None) for m in WITH_FROM_N] + [("combined", "phong", None), ("exact", "phong", None)] + [
    (m, "blinn", c) for m in ("combined", "power_k", "poly8") for c in CONVENTION_FUNCTIONS]


def test_example_shaders_compile_and_make_pipelines(gpu):
    failures = {}
    for model, cosine, exponent_map in EXAMPLES:
        code = export_source(model, "wgsl", shader=True, cosine=cosine, exponent_map=exponent_map)
        result = gpu.evaluate("(code) => pipelineErrors(code, 'render')", code)
        if result["messages"] or result["error"]:
            failures[model, cosine, exponent_map] = result
    assert failures == {}


SIZE = 48
EYE, LIGHT_AT, LIGHT = (0.3, -0.2, 3.0), (-0.5, 0.8, 1.5), (0.9, 0.85, 0.8)
AMBIENT, DIFFUSE, SPECULAR, K = (0.2, 0.25, 0.3), (0.2, 0.3, 0.5), (0.9, 0.8, 0.7), (0.1, 0.6, 0.4)


def _frame() -> list[float]:
    """The example's Frame uniform at the byte offsets its header documents (160 bytes)."""
    view_projection = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0.5, 0, 0, 0, 0.5, 1]  # column-major: z = 0 -> depth 0.5
    return [*view_projection, *EYE, K[0], *LIGHT_AT, K[1], *LIGHT, K[2], *AMBIENT, 0, *DIFFUSE, 0, *SPECULAR, 0]


def _expected(model: str, n: float, **options) -> np.ndarray:
    """numpy's shade at each pixel centre of the quad (N = +z; L and V from the pixel's point)."""
    from cubicbrdf import shade

    centre = (np.arange(SIZE) + 0.5) / SIZE * 2 - 1
    x, y = np.meshgrid(centre, -centre)  # rows top down
    point = np.stack([x, y, np.zeros_like(x)], axis=-1)
    return shade([0, 0, 1], np.array(LIGHT_AT) - point, np.array(EYE) - point, n, model, k_a=K[0], k_d=K[1],
                 k_s=K[2], ambient=AMBIENT, light=LIGHT, diffuse_color=DIFFUSE, specular_color=SPECULAR, **options)


@pytest.mark.parametrize("model, exponent_map", [("combined", None), ("rational4", None), ("combined", "gloss"),
                                                 ("poly8", "perceptual"), ("power_k", "gloss")])
def test_the_example_shader_renders_numpy_s_illumination(gpu, model, exponent_map):
    """The --shader pair on a flat quad: its Frame layout, bindings, lobe input (host coefficients or n from a
    1x1 map) and the translated illumination model against cubicbrdf.shade at every pixel centre. Measured:
    within 2.1e-6 (power-k 2.4e-4); the Frame's ambient and light swapped fails it."""
    from cubicbrdf.conventions import exponent_from_roughness
    from cubicbrdf.glsl import shader_uniforms

    code = export_source(model, "wgsl", shader=True, exponent_map=exponent_map)
    red = 128
    if exponent_map is None:
        n, lobe = 40.0, list(shader_uniforms(model, 40.0).values())
    else:
        n, lobe = float(exponent_from_roughness(np.float32(red / 255), exponent_map)), None
    k = 4.0 if "k" in LOBE_METHODS[model].options else None
    result = gpu.evaluate("(a) => renderExample(...a)", [code, _frame(), lobe, red, k, SIZE])
    assert result["messages"] == [] and result["error"] is None, result
    got = np.array(result["pixels"]).reshape(SIZE, SIZE, 4)
    expected = _expected(model, n, **({"k": 4.0} if k else {}))
    # float32 shading and the lobe's 1e-6; power-k adds WGSL's cos latitude (k 2^-11) times ks Cs
    tolerance = 2e-5 + (k * WGSL_COS * K[2] * max(SPECULAR) if k else 0.0)
    assert np.all(got[..., 3] == 1.0) and expected.max() > 0.4  # every pixel drawn, a highlight (ks Cs = 0.36)
    assert np.abs(got[..., :3] - expected).max() <= tolerance, float(np.abs(got[..., :3] - expected).max())
