"""The CUDA source of the GPU bench (``cubicbrdf bench --only gpu``): the CUDA export and kernels around it.

Every kernel is built on the CUDA export (``export_source("all", "cuda")``,
included verbatim at the top of one source, :func:`kernel_source`): no lobe
is written by hand here. Per model and per pow yardstick
(:data:`REFERENCES`): a streaming kernel (throughput), a light-loop kernel
with n uniform and one with n per thread (ALU cost), and a one-evaluation
kernel (the SASS instruction mix). :mod:`cubicbrdf.bench.isa` compiles the
same light-loop kernels (:data:`ALU_KERNEL`) to PTX.
"""

from __future__ import annotations

import re

import numpy as np

from .._checks import check_positive_int
from ..glsl import shader_lobe
from ..glsl.export import export_source
from ..glsl.in_shader import from_n_call, from_n_options
from . import gl

__all__ = ["ALU_KERNEL", "REFERENCES", "coefficient_params", "from_n_struct", "kernel_id", "kernel_source",
           "light_directions"]

REFERENCES = ("powf", "__powf")
"""The pow yardsticks beside the models: CUDA's accurate powf and the fast-maths __powf."""


def kernel_id(name: str) -> str:
    """The name in kernel identifiers: ``__powf`` -> ``fast_powf`` (no reserved double underscore)."""
    return "fast_powf" if name == "__powf" else name


def _ident(method: str) -> str:
    if not re.fullmatch(r"[a-z_][a-z0-9_]*", method):
        raise ValueError(f"model name {method!r} is not a C identifier; the GPU bench cannot name its kernels")
    return method


def coefficient_params(method: str) -> tuple[str, str]:
    """(kernel parameters ``, float c0, ...``, the struct built from them) of a model's uniform coefficients."""
    sl = shader_lobe(method)
    params = "".join(f", float c{i}" for i in range(len(sl.fields)))
    values = ", ".join(f"c{i}" for i in range(len(sl.fields)))
    return params, f"const {sl.struct} c = {{{values}}};"


def from_n_struct(method: str) -> str:
    """The struct from the per-thread ``n`` through the model's from_n (free options at their defaults)."""
    free = "".join(f"const float {name} = {value!r}f; " for name, value in from_n_options(method).items())
    return f"{free}const {shader_lobe(method).struct} c = {from_n_call(method)};"


def light_directions(lights: int) -> np.ndarray:
    """Unit vectors to ``lights`` lights above the surface, float32: the GL bench's (:func:`.gl.light_directions`)."""
    return gl.light_directions(lights).astype(np.float32)


ALU_KERNEL = """
extern "C" __global__ void cubicbrdf_alu_{name}(float* __restrict__ out, const float* __restrict__ n_map,
                                                int width, int count{params}) {{
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    (void)n_map;  // read by the per-thread variants only
    if (i >= count) return;
    // the pixel's normal: a hemisphere over the image; the viewer along +z
    const float px = ((i % width) + 0.5f) / width * 1.6f - 0.8f;
    const float py = ((i / width) + 0.5f) / (count / width) * 1.6f - 0.8f;
    const float inv_len = rsqrtf(px * px + py * py + 1.0f);
    const float nx = px * inv_len, ny = py * inv_len, nz = inv_len;
    {prologue}
    float acc = 0.0f;
    for (int l = 0; l < CUBICBRDF_BENCH_LIGHTS; ++l) {{
        const float hx = cubicbrdf_bench_lights[3 * l];
        const float hy = cubicbrdf_bench_lights[3 * l + 1];
        const float hz = cubicbrdf_bench_lights[3 * l + 2] + 1.0f;  // L + V, V = (0, 0, 1)
        const float x = (nx * hx + ny * hy + nz * hz) * rsqrtf(hx * hx + hy * hy + hz * hz);
        acc += {term};
    }}
    out[i] = acc{epilogue};
}}
"""

_STREAM = """
extern "C" __global__ void cubicbrdf_stream_{name}(const float* __restrict__ x, float* __restrict__ y,
                                                   long long count{params}) {{
    {prologue}
    const long long stride = (long long)blockDim.x * gridDim.x;
    for (long long i = (long long)blockIdx.x * blockDim.x + threadIdx.x; i < count; i += stride)
        y[i] = {term};
}}
"""

_SASS = """
extern "C" __global__ void cubicbrdf_sass_{name}(const float* __restrict__ x, float* __restrict__ y{params}) {{
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    {prologue}
    y[i] = {term};
}}
"""


def _kernels(methods: tuple[str, ...]) -> list[str]:
    clamp = "cubicbrdf_clampf(x, 0.0f, 1.0f)"
    per_thread = "const float n = n_map[i];"
    parts = [
        ALU_KERNEL.format(name="baseline", params="", prologue="", term="x", epilogue=""),
        ALU_KERNEL.format(name="baseline_per_thread", params="", prologue=per_thread, term="x", epilogue=" + n"),
        _STREAM.format(name="copy", params="", prologue="", term="x[i]"),
        _SASS.format(name="copy", params="", prologue="", term="x[i]"),
    ]
    for ref in REFERENCES:
        parts += [
            ALU_KERNEL.format(name=kernel_id(ref), params=", float n", prologue="", term=f"{ref}({clamp}, n)",
                        epilogue=""),
            ALU_KERNEL.format(name=f"{kernel_id(ref)}_per_thread", params="", prologue=per_thread,
                        term=f"{ref}({clamp}, n)", epilogue=" + n"),
            _STREAM.format(name=kernel_id(ref), params=", float n", prologue="", term=f"{ref}(x[i], n)"),
            _SASS.format(name=kernel_id(ref), params=", float n", prologue="", term=f"{ref}(x[i], n)"),
        ]
    for method in methods:
        name, function = _ident(method), shader_lobe(method).function
        params, struct = coefficient_params(method)
        parts += [
            ALU_KERNEL.format(name=name, params=params, prologue=struct, term=f"{function}(x, c)", epilogue=""),
            ALU_KERNEL.format(name=f"{name}_per_thread", params="", prologue=f"{per_thread}\n    {from_n_struct(method)}",
                        term=f"{function}(x, c)", epilogue=" + n"),
            _STREAM.format(name=name, params=params, prologue=struct, term=f"{function}(x[i], c)"),
            _SASS.format(name=name, params=params, prologue=struct, term=f"{function}(x[i], c)"),
        ]
    return parts


def kernel_source(methods: tuple[str, ...], lights: int = 64) -> str:
    """The CUDA source of every GPU bench kernel: the CUDA export verbatim, the lights, the kernels.

    Kernels (``extern "C"``): ``cubicbrdf_stream_<m>(x, y, count[, c0, ...])``
    (throughput), ``cubicbrdf_alu_<m>(out, n_map, width, count[, c0, ...])``
    and ``cubicbrdf_alu_<m>_per_thread(...)`` (the light loop),
    ``cubicbrdf_sass_<m>(x, y[, c0, ...])`` (one evaluation), for each model
    ``m`` and for ``copy``/``baseline``, ``powf`` and ``__powf`` (``fast_powf``). A model's
    coefficients are its struct's fields in order (``c0, c1, ...``).

    Examples
    --------
    >>> src = kernel_source(("combined",), lights=4)
    >>> src.startswith(export_source("all", "cuda"))
    True
    >>> "cubicbrdf_alu_combined_per_thread" in src and "cubicbrdf_combined_from_n(n)" in src
    True
    """
    check_positive_int(lights, "lights", minimum=1, maximum=1024)
    directions = ", ".join(f"{float(v)!r}f" for v in light_directions(lights).ravel())
    return (
        export_source("all", "cuda")
        + f"\n#define CUBICBRDF_BENCH_LIGHTS {lights}\n"
        + f"__constant__ float cubicbrdf_bench_lights[{3 * lights}] = {{{directions}}};  // unit vectors to the lights\n"
        + "".join(_kernels(tuple(methods)))
    )
