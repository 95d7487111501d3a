"""The benchmark harness behind ``cubicbrdf bench``: every lobe on every backend.

Three measurements, all as ratios measured side by side in one run:

- **cpu**: throughput (values per second) of :func:`cubicbrdf.lobe` over
  float32 cosines on each CPU backend (numpy; numba with all threads and with
  one), beside ``np.power(x, n)`` (what users write today) and a plain array
  copy (the memory-bandwidth limit). Two inputs: x uniform in [0, 1] (most
  values in the tail) and the N.H values of a rendered frame.
- **gl**: the marginal cost of each lobe in an ALU-bound fragment shader
  (many lights per pixel, the lobe per light) minus a baseline shader that
  does everything but the lobe; wall clock around the draw plus
  ``ctx.finish()`` (timer queries are meaningless on llvmpipe). Two
  variants: coefficients read from the uniform struct inside the light loop
  ("uniform") and loaded once per fragment ("load", the library's
  ``cubicbrdf_load_*``).
- **frame**: the default scene at 1920x1080 with 1, 16 and 64 lights.

Every figure is a median of repeated runs after warm-up. The exponent and
coefficients are runtime values (uniforms) everywhere.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from string import Template
from typing import Any

import numpy as np

from . import kernels
from ._checks import check_positive_int
from .lobes import LOBE_METHODS, get_model, lobe

__all__ = ["MESH_LOAD_SIZES", "BenchConfig", "bench_cpu", "bench_frame", "bench_gl", "bench_mesh_load", "frame_cosines", "frame_scene",
           "machine_info", "median_time", "write_binary_stl"]


@dataclass(frozen=True)
class BenchConfig:
    """What to measure and how long.

    Attributes
    ----------
    size : int
        Number of float32 values for the CPU benchmark (2**22 by default).
    reps : int
        Timed repetitions per figure (median reported), >= 1; 7 by default.
    n : float
        Specular exponent of every lobe.
    gl_size : (int, int)
        Framebuffer of the GL ALU benchmark.
    gl_lights : int
        Lights per pixel in the GL ALU benchmark.
    frame_size : (int, int)
        Frame of the scene benchmark.
    frame_lights : tuple of int
        Light counts of the scene benchmark.
    methods : tuple of str
        Lobe methods to measure (all by default).
    """

    size: int = 2**22
    reps: int = 7
    n: float = 25.0
    gl_size: tuple[int, int] = (512, 512)
    gl_lights: int = 64
    frame_size: tuple[int, int] = (1920, 1080)
    frame_lights: tuple[int, ...] = (1, 16, 64)
    methods: tuple[str, ...] = field(default_factory=lambda: tuple(LOBE_METHODS))

    def __post_init__(self) -> None:
        check_positive_int(self.size, "size", minimum=1, maximum=2**28)
        check_positive_int(self.reps, "reps", minimum=1, maximum=1000)
        check_positive_int(self.gl_lights, "gl_lights", minimum=1, maximum=256)
        for method in self.methods:
            get_model(method)  # an unknown name fails here, not midway through a long run

    @classmethod
    def quick(cls, size: int | None = None) -> BenchConfig:
        """A configuration that finishes in well under a minute on two cores."""
        return cls(size=size or 2**20, reps=3, gl_size=(256, 256), gl_lights=32, frame_size=(640, 360),
                   frame_lights=(1, 16))


def median_time(fn: Callable[[], Any], reps: int, warmup: int = 2) -> float:
    """Median wall-clock seconds of ``fn()`` over ``reps`` runs after ``warmup`` untimed runs.

    Examples
    --------
    >>> median_time(lambda: sum(range(100)), reps=3) > 0
    True
    """
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info(gl: dict[str, str] | None = None) -> dict[str, Any]:
    """CPU, cores, GL renderer and library versions, for the benchmark report."""
    from . import __version__

    info: dict[str, Any] = {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "cubicbrdf": __version__,
    }
    try:
        import numba

        info["numba"] = numba.__version__
        info["numba_threads"] = numba.config.NUMBA_NUM_THREADS
    except ImportError:
        info["numba"] = None
    if gl:
        info["gl"] = gl
    return info


def bench_cpu(x: np.ndarray, config: BenchConfig) -> dict[str, Any]:
    """Throughput (values/s) of every lobe on every CPU backend, np.power and a copy, over ``x``.

    Returns
    -------
    dict
        ``{"<model>": {"<backend>": values_per_s}, "np.power": v, "copy": v}``
        with backends ``numpy``, ``numba`` (all threads) and ``numba_1thread``.
    """
    x = np.ascontiguousarray(x, dtype=np.float32)
    size = x.size
    n = float(config.n)
    out: dict[str, Any] = {
        "np.power": size / median_time(lambda: np.power(x, np.float32(n)), config.reps),
        "copy": size / median_time(lambda: x.copy(), config.reps),
    }
    for method in config.methods:
        row = {"numpy": size / median_time(lambda: lobe(x, n, method, backend="numpy"), config.reps)}
        if kernels.available() and LOBE_METHODS[method].kernel is not None:
            row["numba"] = size / median_time(lambda: lobe(x, n, method, backend="numba"), config.reps)
            with kernels.threads(1):
                row["numba_1thread"] = size / median_time(lambda: lobe(x, n, method, backend="numba"), config.reps)
        row["auto"] = size / median_time(lambda: lobe(x, n, method), config.reps)
        out[method] = row
    return out


def _gl_source(library: str, declarations: str, prologue: str, call: str, lights: int) -> str:
    template = resources.files("cubicbrdf.glsl").joinpath("templates", "bench_lights.frag.tmpl").read_text()
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights)


def _paired_times(draws: dict[str, Callable[[], None]], reps: int, warmup: int = 2) -> dict[str, np.ndarray]:
    """Seconds of each draw over ``reps`` rounds, each round timing every draw once, in turn.

    Interleaving puts a lobe's timings and the baseline's in the same moments
    of a shared machine's load, so their paired differences drift less than
    two medians taken minutes apart.
    """
    for draw in draws.values():
        for _ in range(warmup):
            draw()
    times: dict[str, list[float]] = {name: [] for name in draws}
    for _ in range(reps):
        for name, draw in draws.items():
            start = time.perf_counter()
            draw()
            times[name].append(time.perf_counter() - start)
    return {name: np.asarray(t) for name, t in times.items()}


def bench_gl(ctx: Any, config: BenchConfig, variants: Sequence[str] = ("load", "uniform", "early_out")) -> dict[str, Any]:
    """Marginal cost (ms per frame) of each lobe in the ALU-bound light-loop shader.

    For each model the baseline and the lobe's variants are timed in
    interleaved rounds (:func:`_paired_times`); the marginal cost is the
    median of the paired differences.

    Returns
    -------
    dict
        ``{"<model>": {"marginal_ms": t, "uniform_marginal_ms": t2, "ratio_to_pow": r, ...},
        "baseline_ms": b, "evaluations": width * height * lights}``; ``marginal_ms`` is
        the "load" variant.
    """
    from .glsl import library_source, shader_lobe, shader_uniforms
    from .render.resources import GLResources

    width, height = config.gl_size
    lights = config.gl_lights
    rng = np.random.default_rng(1)
    to_light = rng.normal(size=(lights, 3))
    to_light[:, 2] = np.abs(to_light[:, 2]) * 2
    to_light /= np.linalg.norm(to_light, axis=1, keepdims=True)
    gl = GLResources(ctx)
    colour = gl.texture((width, height), 4, dtype="f4")
    fbo = gl.framebuffer([colour])  # no depth buffer: nothing can be rejected
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)  # state a renderer may have left on

    def drawer(source: str, uniforms: dict[str, Any]) -> Callable[[], None]:
        prog = gl.fullscreen_program(source)
        vao = gl.vertex_array(prog, [])
        prog["u_to_light"].write(to_light.astype("f4").tobytes())
        prog["u_size"].value = (float(width), float(height))
        for name, value in uniforms.items():
            if name in prog:
                prog[name].value = value

        def draw() -> None:
            fbo.use()
            vao.render(vertices=3)
            ctx.finish()

        return draw

    try:
        baseline = drawer(_gl_source("", "", "", "x", lights), {})
        out: dict[str, Any] = {"evaluations": width * height * lights}
        baselines = []
        for method in config.methods:
            sl = shader_lobe(method)
            uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms(method, config.n).items()}
            decl = f"uniform {sl.struct} u_lobe;"
            draws = {"baseline": baseline}
            if "load" in variants:
                draws["marginal_ms"] = drawer(_gl_source(library_source([sl.key]), decl,
                                                         f"{sl.struct} c = {sl.load}(u_lobe);",
                                                         f"{sl.function}(x, c)", lights), uniforms)
            if "uniform" in variants:
                draws["uniform_marginal_ms"] = drawer(_gl_source(library_source([sl.key]), decl, "",
                                                                 f"{sl.function}(x, u_lobe)", lights), uniforms)
            if "early_out" in variants and sl.support:  # skip the lobe below its support
                draws["early_out_marginal_ms"] = drawer(_gl_source(
                    library_source([sl.key]), decl, f"{sl.struct} c = {sl.load}(u_lobe); float cut = {sl.support}(c);",
                    f"(x > cut ? {sl.function}(x, c) : 0.0)", lights), uniforms)
            times = _paired_times(draws, config.reps)
            baselines.append(times["baseline"])
            out[method] = {key: float(np.median(t - times["baseline"])) * 1e3
                           for key, t in times.items() if key != "baseline"}
        out["baseline_ms"] = float(np.median(np.concatenate(baselines))) * 1e3
        pow_cost = out.get("exact", {})
        for method in config.methods:
            for key in ("marginal_ms", "uniform_marginal_ms", "early_out_marginal_ms"):
                base = "marginal_ms" if key == "early_out_marginal_ms" else key  # pow has no support: its plain cost
                if key in out[method] and pow_cost.get(base, 0) > 0:
                    out[method][key.replace("marginal_ms", "ratio_to_pow")] = out[method][key] / pow_cost[base]
        return out
    finally:
        gl.close()


# ----------------------------------------------------------------------------- frames
def _ring_of_lights(count: int) -> tuple[Any, ...]:
    """``count`` lights around and above the default scene, total intensity ~1.2 (timing only)."""
    from .render.scene import Light

    lights = []
    for i in range(count):
        angle = 2 * np.pi * (i + 0.5) / count
        height = 3.0 + 2.0 * ((i * 0.618) % 1.0)
        kind = "point" if i % 2 == 0 else "directional"
        vec = (4.0 * np.cos(angle), height, 4.0 * np.sin(angle) + 2.0)
        lights.append(Light(kind, vec, (1.0, 1.0, 1.0), 1.2 / count))
    return tuple(lights)


def frame_scene(method: str, lights: int, n: float | None = None) -> Any:
    """The default scene with every object on ``method`` and ``lights`` lights."""
    from dataclasses import replace

    from .render.scene import builtin_scene

    scene = builtin_scene("default").with_overrides(model=method, n=n)
    return replace(scene, lights=_ring_of_lights(lights))


def frame_cosines(renderer: Any, size: tuple[int, int], count: int) -> np.ndarray:
    """N.H of a rendered frame of the default scene, ``count`` float32 values (tiled).

    Rendered with the ``exact`` lobe at n = 1 (so the lobe is x itself),
    k_s = 1 and no ambient or diffuse term, one white light of intensity 1:
    the linear image is then N.H per pixel. Pixels where the light or the
    viewer is below the surface (no highlight at all) are left out.
    """
    from dataclasses import replace

    from .render.scene import Light, Material, builtin_scene

    scene = builtin_scene("default")
    probe = Material(model="exact", n=1.0, k_a=0.0, k_d=0.0, k_s=1.0, specular_color=(1.0, 1.0, 1.0))
    # no exponent maps either: a mapped object would shade x^n(uv), not x
    objects = tuple(replace(obj, material=probe, exponent_map=None) for obj in scene.objects)
    light = scene.lights[0]
    scene = replace(scene, objects=objects, lights=(Light(light.kind, light.vector, (1.0, 1.0, 1.0), 1.0),),
                    ambient=(0.0, 0.0, 0.0))
    result = renderer.render(scene, *size)
    x = result.linear[..., 0][(result.alpha >= 1.0) & (result.linear[..., 0] > 0)]
    x = np.clip(x.astype(np.float32), 0, 1)
    if x.size == 0:
        raise RuntimeError("the probe frame has no lit pixels")
    return np.resize(x, count)


def bench_frame(renderer: Any, config: BenchConfig, reps: int | None = None) -> dict[str, dict[str, float]]:
    """Frame time (ms, median after a warm-up frame, read-back included) per model and light count."""
    width, height = config.frame_size
    reps = reps or max(1, min(config.reps, 3))
    out: dict[str, dict[str, float]] = {}
    for method in config.methods:
        out[method] = {}
        for lights in config.frame_lights:
            scene = frame_scene(method, lights, config.n)
            out[method][str(lights)] = median_time(lambda: renderer.render(scene, width, height), reps, warmup=1) * 1e3
    return out


# ----------------------------------------------------------------------------- mesh files
MESH_LOAD_SIZES = (40_000, 1_000_000, 4_000_000)


def write_binary_stl(path: Any, mesh: Any) -> None:
    """Write ``mesh`` (a :class:`~cubicbrdf.render.meshes.Mesh`) as a binary STL (zero facet normals)."""
    tri = mesh.positions[mesh.faces]
    records = np.zeros(len(tri), dtype=[("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    records["corners"] = tri
    with open(path, "wb") as fh:
        fh.write(b"cubicbrdf bench mesh".ljust(80, b" "))
        fh.write(np.uint32(len(tri)).tobytes())
        fh.write(records.tobytes())


def bench_mesh_load(sizes: Sequence[int] = MESH_LOAD_SIZES, renderer: Any = None, directory: Any = None,
                    frame_size: tuple[int, int] = (640, 360)) -> dict[str, dict[str, float]]:
    """Seconds to load, prepare and (with a ``renderer``) draw a generated mesh file, per triangle count.

    Each mesh is a torus of about ``size`` triangles written as a binary STL
    (three corners a triangle, so every vertex has to be merged: the worst
    case of the common formats) into ``directory`` (default: a temporary
    one, removed afterwards). One run each, no warm-up (a load is a cold,
    one-off cost):

    - ``load_s``: :func:`~cubicbrdf.render.meshes.load_mesh_file` (trimesh's
      parse, merging, normals, winding);
    - ``prepare_s``: what a scene file adds (the object's transform, the
      :class:`~cubicbrdf.render.scene.Scene`);
    - ``first_frame_s``: the first frame at ``frame_size`` of a fresh
      scene on ``renderer`` (vertex upload, shader compile, draw, read-back).

    ``triangles``, ``vertices`` and ``file_mb`` describe the mesh.
    """
    import tempfile
    from pathlib import Path

    from .render.meshes import load_mesh_file, torus_mesh
    from .render.scene.model import Camera, Light, Material, Scene, SceneObject, _transform

    out: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        for size in sizes:
            segments = max(3, int(round(np.sqrt(check_positive_int(size, "size", 1)))))  # segments^2 triangles
            path = Path(tmp) / f"torus{segments * segments}.stl"
            write_binary_stl(path, torus_mesh(1.0, 0.35, segments))
            row: dict[str, float] = {"file_mb": path.stat().st_size / 1e6}
            t0 = time.perf_counter()
            mesh = load_mesh_file(path)
            t1 = time.perf_counter()
            obj = SceneObject("mesh", mesh.transformed(_transform((0, 0.5, 0), (60, 20, 0), 1.0)), Material("combined", 64.0))
            scene = Scene(Camera(eye=(0.0, 1.5, 4.0), target=(0.0, 0.5, 0.0)), (Light("point", (-3.0, 4.0, 3.0)),), (obj,))
            t2 = time.perf_counter()
            row.update(triangles=float(len(mesh.faces)), vertices=float(len(mesh.positions)), load_s=t1 - t0, prepare_s=t2 - t1)
            if renderer is not None:
                renderer.render(scene, *frame_size)
                row["first_frame_s"] = time.perf_counter() - t2
            out[str(size)] = row
            del mesh, obj, scene
            path.unlink()
    return out
