"""Benchmarks where the exponent varies per pixel or per value (gloss maps), behind ``cubicbrdf bench``.

Three measurements, each as ratios measured side by side in one run:

- **gl_per_fragment_n**: n read per pixel from a texture of log-uniform
  noise over [1, 1e4] (seeded; neighbouring pixels differ), the model's
  coefficients computed per fragment with its in-shader ``from_n``, then the
  lobe once per light for 1, 4, 16 and 64 lights. Marginal cost over the same
  shader without ``from_n`` and lobe, and the ratio to pow (``exact``) at the
  same light count.
- **cpu_per_element_n**: :func:`cubicbrdf.lobe` with float32 x and an array n
  (log-uniform over [1, 1e4]) on the compiled kernels, which compute each
  value's coefficients in their loop; ratio to the compiled x^n at the same
  thread count, and ``np.power`` beside them.
- **cpu_busy_neighbour**: compiled kernels on every thread in a fresh
  process, without and with a competing busy-loop process, under numba's
  OpenMP threading layer with OpenMP's default (spinning) wait policy, and
  under the layer the library chooses (:func:`cubicbrdf.kernels.threading_layer`).

Every figure is a median over interleaved rounds (:func:`cubicbrdf.bench._paired_times`).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Callable, Sequence
from importlib import resources
from string import Template
from typing import Any

import numpy as np

from . import kernels
from ._checks import check_choice, check_positive_int
from .bench import BenchConfig, _paired_times
from .lobes import LOBE_METHODS, lobe

__all__ = ["PER_FRAGMENT_LIGHTS", "bench_busy_neighbour", "bench_cpu_per_element", "bench_gl_per_fragment",
           "gloss_noise"]

PER_FRAGMENT_LIGHTS = (1, 4, 16, 64)
"""Light counts of the per-fragment GL case."""

N_RANGE = (1.0, 1e4)


def gloss_noise(size: int | tuple[int, int], seed: int = 11, n_range: tuple[float, float] = N_RANGE) -> np.ndarray:
    """Log-uniform float32 exponents over ``n_range``, independent per value (white noise: neighbours differ).

    Examples
    --------
    >>> n = gloss_noise((4, 8))
    >>> n.shape, n.dtype, bool(n.min() >= 1.0 and n.max() <= 1e4)
    ((4, 8), dtype('float32'), True)
    """
    if not (len(n_range) == 2 and all(np.isfinite(n_range)) and 1 <= n_range[0] <= n_range[1]):
        raise ValueError(f"n_range must be (lo, hi), finite, with 1 <= lo <= hi, got {tuple(n_range)!r}")
    lo, hi = np.log(n_range[0]), np.log(n_range[1])
    n = np.exp(np.random.default_rng(seed).uniform(lo, hi, size)).astype(np.float32)
    return np.clip(n, np.float32(n_range[0]), np.float32(n_range[1]))


# ----------------------------------------------------------------------------- GL, n per fragment
def _per_fragment_source(library: str, declarations: str, prologue: str, call: str, lights: int) -> str:
    template = resources.files("cubicbrdf.glsl").joinpath("templates", "bench_per_fragment.frag.tmpl").read_text()
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights)


def _model_shader(method: str) -> tuple[str, str, str]:
    """(library, declarations, prologue) of ``method`` with coefficients from the fragment's n."""
    from .glsl import library_source, shader_lobe
    from .glsl.in_shader import from_n_call, from_n_library, from_n_options

    sl = shader_lobe(method)
    call = from_n_call(method)
    # a free option (power-k's k) is a compile-time constant at its default, as a material would fix it
    declarations = "\n".join(f"const float {name} = {value!r};" for name, value in from_n_options(method).items())
    library = library_source([sl.key]) + "\n" + from_n_library([call])
    return library, declarations, f"{sl.struct} c = {call};"


def _uniform_shader(method: str) -> tuple[str, str, str]:
    """(library, declarations, prologue) of ``method`` with host coefficients (uniforms), loaded per fragment."""
    from .glsl import library_source, shader_lobe

    sl = shader_lobe(method)
    return library_source([sl.key]), f"uniform {sl.struct} u_lobe;", f"{sl.struct} c = {sl.load}(u_lobe);"


def _uniform_values(method: str, n: float) -> dict[str, Any]:
    from .glsl import shader_uniforms

    return {f"u_lobe.{k}": v for k, v in shader_uniforms(method, n).items()}


def bench_gl_per_fragment(ctx: Any, config: BenchConfig,
                          lights: Sequence[int] = PER_FRAGMENT_LIGHTS) -> dict[str, Any]:
    """Marginal cost (ms per frame) of each model with an exponent per pixel, and its ratio to pow.

    Each light count is timed in its own interleaved rounds (``config.reps``
    times 16 / lights of them below 16 lights), the marginal cost is the
    median of the paired differences to the baseline.

    Beside each model, in the same rounds, the same shader with the
    coefficients of one exponent (``config.n``) from the host as uniforms,
    loaded once per fragment (``cubicbrdf_load_*``): the uniform-n case,
    so that what a gloss map adds is a paired difference too.

    Returns
    -------
    dict
        ``{"<model>": {"lights": {"<count>": {"marginal_ms": t, "ratio_to_pow": r,
        "uniform_n_marginal_ms": u, "uniform_n_ratio_to_pow": ru}}},
        "baseline_ms": {"<count>": b}, "size": [w, h], "n_range": [1, 1e4], "uniform_n": n}``.
        The baseline reads n and sums the cosines; ``exact`` (pow) has ratio 1 by definition;
        a ratio is ``None`` where pow's marginal cost is not positive (too small a frame to
        measure); ``uniform_n_ratio_to_pow`` is to pow's uniform-n marginal cost.
    """
    from .glsl import shader_lobe
    from .render.resources import GLResources

    width, height = config.gl_size
    rng = np.random.default_rng(1)
    gl = GLResources(ctx)
    try:
        n_tex = gl.texture((width, height), 1, gloss_noise((height, width)).tobytes(), dtype="f4")
        n_tex.filter = (ctx.NEAREST, ctx.NEAREST)
        colour = gl.texture((width, height), 4, dtype="f4")
        fbo = gl.framebuffer([colour])
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)

        def drawer(source: str, to_light: np.ndarray, uniforms: dict[str, Any] | None = None) -> Callable[[], None]:
            prog = gl.fullscreen_program(source)
            vao = gl.vertex_array(prog, [])
            prog["u_to_light"].write(to_light.astype("f4").tobytes())
            prog["u_size"].value = (float(width), float(height))
            if "u_n" in prog:
                prog["u_n"].value = 0
            for name, value in (uniforms or {}).items():
                if name in prog:
                    prog[name].value = value

            def draw() -> None:
                fbo.use()
                n_tex.use(0)
                vao.render(vertices=3)
                ctx.finish()

            return draw

        out: dict[str, Any] = {"baseline_ms": {}, "size": [width, height], "n_range": list(N_RANGE),
                               "uniform_n": float(config.n)}
        for method in config.methods:
            out[method] = {"lights": {}}
        for count in lights:
            to_light = rng.normal(size=(count, 3))
            to_light[:, 2] = np.abs(to_light[:, 2]) * 2
            to_light /= np.linalg.norm(to_light, axis=1, keepdims=True)
            draws = {"baseline": drawer(_per_fragment_source("", "", "", "x", count), to_light)}
            for method in config.methods:
                library, declarations, prologue = _model_shader(method)
                call = f"{shader_lobe(method).function}(x, c)"
                draws[method] = drawer(_per_fragment_source(library, declarations, prologue, call, count), to_light)
                draws[f"{method}:uniform_n"] = drawer(_per_fragment_source(*_uniform_shader(method), call, count),
                                                      to_light, _uniform_values(method, config.n))
            # few lights make short draws whose paired differences are mostly noise: more rounds there
            times = _paired_times(draws, config.reps * max(1, 16 // count))
            out["baseline_ms"][str(count)] = float(np.median(times["baseline"])) * 1e3
            marginal = {key: float(np.median(t - times["baseline"])) * 1e3 for key, t in times.items()
                        if key != "baseline"}

            def ratio(key: str, pow_key: str) -> float | None:
                # null where pow's own marginal is not above the noise (a run too small to measure)
                pow_ms = marginal.get(pow_key)
                return marginal[key] / pow_ms if pow_ms is not None and pow_ms > 0 else None

            for method in config.methods:
                out[method]["lights"][str(count)] = {
                    "marginal_ms": marginal[method], "ratio_to_pow": ratio(method, "exact"),
                    "uniform_n_marginal_ms": marginal[f"{method}:uniform_n"],
                    "uniform_n_ratio_to_pow": ratio(f"{method}:uniform_n", "exact:uniform_n")}
        return out
    finally:
        gl.close()


# ----------------------------------------------------------------------------- CPU, n per element
def bench_cpu_per_element(config: BenchConfig, size: int | None = None) -> dict[str, Any]:
    """Milliseconds of ``lobe(x, n)`` with float32 x and an array n on the compiled kernels, and ratios.

    Returns
    -------
    dict
        ``{"size": N, "threads": T, "np.power_ms": t, "np.power_float64_n_ms": t,
        "<model>": {"numba_ms": t, "numba_1thread_ms": t1, "speedup_vs_exact": r, "speedup_vs_exact_1thread": r1}}``;
        a speedup is the compiled x^n's time over the model's, paired round by round at the same thread count.
    """
    size = size or min(config.size, 1 << 20)
    rng = np.random.default_rng(2023)
    x = rng.random(size, dtype=np.float32)
    n = gloss_noise(size, seed=5)
    n64 = n.astype(np.float64)
    methods = [m for m in config.methods if LOBE_METHODS[m].kernel is not None]
    if "exact" not in methods:
        methods.insert(0, "exact")
    out: dict[str, Any] = {"size": size, "threads": kernels.num_threads()}

    def draws() -> dict[str, Callable[[], Any]]:
        return {m: (lambda m=m: lobe(x, n, m, backend="numba")) for m in methods}

    times = _paired_times({**draws(), "np.power": lambda: np.power(x, n), "np.power_f64": lambda: np.power(x, n64)},
                          config.reps)
    with kernels.threads(1):
        times1 = _paired_times(draws(), config.reps)
    out["np.power_ms"] = float(np.median(times["np.power"])) * 1e3
    out["np.power_float64_n_ms"] = float(np.median(times["np.power_f64"])) * 1e3
    for m in methods:
        out[m] = {"numba_ms": float(np.median(times[m])) * 1e3,
                  "numba_1thread_ms": float(np.median(times1[m])) * 1e3,
                  "speedup_vs_exact": float(np.median(times["exact"] / times[m])),
                  "speedup_vs_exact_1thread": float(np.median(times1["exact"] / times1[m]))}
    return out


# ----------------------------------------------------------------------------- beside a busy process
_CHILD = r"""
import json, os, signal, sys, time
import numpy as np
layer, size, reps, hog, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
if layer != "library":
    import numba
    numba.config.THREADING_LAYER = layer
import cubicbrdf
from cubicbrdf import kernels
if threads:
    import numba
    kernels.threading_layer()  # the kernels' choice of layer first, as a first kernel call would make it
    numba.set_num_threads(threads)
rng = np.random.default_rng(0)
x = rng.random(size, dtype=np.float32)
n = np.exp(rng.uniform(0, np.log(1e4), size)).astype(np.float32)
draws = {
    "combined": lambda: cubicbrdf.lobe(x, 25.0, backend="numba"),
    "combined_per_element_n": lambda: cubicbrdf.lobe(x, n, backend="numba"),
    "exact_per_element_n": lambda: cubicbrdf.lobe(x, n, "exact", backend="numba"),
}
times = {state: {k: [] for k in draws} for state in ("quiet", "busy")}
cpu = {state: {k: [] for k in draws} for state in ("quiet", "busy")}
for f in draws.values():
    f(); f()
for _ in range(reps):
    for state, sig in (("quiet", signal.SIGSTOP), ("busy", signal.SIGCONT)):
        os.kill(hog, sig)
        time.sleep(0.05)
        for k, f in draws.items():
            c0, t0 = time.process_time(), time.perf_counter()
            f()
            times[state][k].append(time.perf_counter() - t0)
            time.sleep(0.001)  # the caller's own work between calls, where idle workers may spin
            cpu[state][k].append(time.process_time() - c0)
os.kill(hog, signal.SIGSTOP)
q, b = ({k: np.asarray(v) for k, v in times[s].items()} for s in ("quiet", "busy"))
med = lambda d: {k: float(np.median(v)) * 1e3 for k, v in d.items()}
print(json.dumps({"layer": kernels.threading_layer(), "threads": kernels.num_threads(),
                  "quiet_ms": med(q), "busy_ms": med(b), "slowdown": {k: float(np.median(b[k] / q[k])) for k in q},
                  "quiet_cpu_ms": med(cpu["quiet"]), "busy_cpu_ms": med(cpu["busy"])}))
"""


def _child_env(layer: str) -> dict[str, str]:
    env = dict(os.environ)
    if layer == "omp":  # OpenMP's own default: idle workers spin (what a user gets who sets nothing)
        env.pop("OMP_WAIT_POLICY", None)
    return env


def _run_child(layer: str, size: int, reps: int, hog: int, threads: int) -> dict[str, Any]:
    res = subprocess.run([sys.executable, "-c", _CHILD, layer, str(size), str(reps), str(hog), str(threads)],
                         capture_output=True,
                         text=True, env=_child_env(layer), timeout=600)
    if res.returncode != 0:
        raise RuntimeError(f"busy-neighbour child ({layer}) failed: {res.stderr.strip()[-400:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


BUSY_VARIANTS = {"omp": ("omp", 0), "library": ("library", 0), "library_1thread": ("library", 1)}
"""Child processes of the busy-neighbour case: key -> (threading layer, threads; 0 = all)."""


def bench_busy_neighbour(size: int = 1 << 22, reps: int = 15, variants: Sequence[str] = tuple(BUSY_VARIANTS),
                         alternations: int = 3) -> dict[str, Any]:
    """The compiled kernels in fresh processes, with and without one busy neighbour.

    One busy-loop process is started; for each variant (``"omp"``: numba's
    OpenMP layer with OpenMP's default spinning wait, every thread;
    ``"library"``: the layer cubicbrdf chooses, every thread;
    ``"library_1thread"``: the same on one thread) a child process times the combined lobe (scalar n,
    and an array n) and x^n with an array n in rounds that alternate the
    neighbour paused (SIGSTOP, "quiet") and running (SIGCONT, "busy"), so each
    slowdown is a ratio of paired rounds. Other load on the machine is in both.

    Each call is followed by 1 ms of sleep (the caller's own work), and the
    process's CPU time over call and sleep is recorded too: OpenMP's idle
    workers spin through it, which is the time a neighbour loses.

    The variants' children run in turn, ``alternations`` times (each with
    about ``reps / alternations`` rounds), so that a burst of other load
    falls on all of them; each figure is the median over a variant's children.

    Returns
    -------
    dict
        ``{"<layer>": {"layer": name, "threads": T, "quiet_ms": {case: t}, "busy_ms": {case: t},
        "slowdown": {case: median busy / quiet}, "quiet_cpu_ms": {case: c}, "busy_cpu_ms": {case: c}},
        "size": N}``; ``*_ms`` are wall-clock medians of the call, ``*_cpu_ms`` of the CPU time.
    """
    import signal

    check_positive_int(size, "size", minimum=1, maximum=2**28)
    check_positive_int(reps, "reps", minimum=1, maximum=1000)
    check_positive_int(alternations, "alternations", minimum=1, maximum=100)
    variants = [check_choice(key, BUSY_VARIANTS, what="variant") for key in variants]
    runs: dict[str, list[dict[str, Any]]] = {key: [] for key in variants}
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        os.kill(hog.pid, signal.SIGSTOP)
        for _ in range(alternations):
            for key in variants:
                layer, threads = BUSY_VARIANTS[key]
                runs[key].append(_run_child(layer, size, max(1, reps // alternations), hog.pid, threads))
    finally:
        hog.kill()
        hog.wait()
    out: dict[str, Any] = {"size": size}
    for key, children in runs.items():
        row: dict[str, Any] = {"layer": children[0]["layer"], "threads": children[0]["threads"]}
        for field in ("quiet_ms", "busy_ms", "slowdown", "quiet_cpu_ms", "busy_cpu_ms"):
            row[field] = {case: float(np.median([c[field][case] for c in children])) for case in children[0][field]}
        out[key] = row
    return out
