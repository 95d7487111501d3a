"""The shaders and kernels whose compiled code :mod:`cubicbrdf.bench.isa` reads: the benches' own.

GLSL: the fragment shaders of ``cubicbrdf bench --only gl`` (the uniform
struct loaded once per fragment, ``cubicbrdf_load_*``) and of ``--only
per_fragment`` (n read per fragment, coefficients from the model's
``from_n``), made by those benches' generators from the package's GLSL
files; the compute twin puts the same pieces in ``compute.comp.tmpl``.
CUDA: the light-loop kernels of ``--only gpu`` on the CUDA export. No lobe
formula is written here.
"""

from __future__ import annotations

import re
from importlib import resources
from string import Template

VARIANTS = ("uniform", "per_fragment")
"""n uniform (host coefficients, loaded once per fragment) or per fragment (the model's from_n)."""
BASELINE = "baseline"


def _pieces(model: str | None, variant: str) -> tuple[str, str, str, str]:
    """(library, declarations, prologue, call) of the GL benches for ``model`` (None: the baseline)."""
    from ...glsl import shader_lobe
    from ..per_fragment import from_n_shader, uniform_shader

    if model is None:
        return "", "", "", "x"
    pieces = uniform_shader(model) if variant == "uniform" else from_n_shader(model)
    return (*pieces, f"{shader_lobe(model).function}(x, c)")


def fragment_source(model: str | None, variant: str, lights: int, marked: bool = True) -> str:
    """GLSL of the GL bench's fragment shader for ``model`` (None: its baseline), ``variant`` and ``lights``.

    As the bench compiles it, or (``marked``, the default) with its light loop
    marked for unrolling (:func:`unrolled`).

    Examples
    --------
    >>> src = fragment_source("exact", "uniform", 4)
    >>> "cubicbrdf_exact(x, c)" in src and "u_to_light[4]" in src
    True
    """
    from ..gl import light_loop_source
    from ..per_fragment import per_fragment_source

    make = light_loop_source if variant == "uniform" else per_fragment_source
    source = make(*_pieces(model, variant), lights)
    return unrolled(source) if marked else source


# the benches' light loop (bench_lights.frag.tmpl, bench_per_fragment.frag.tmpl), not a loop of a lobe's library
_LOOP = re.compile(r"^(\s*)(for \(int i = 0; i < \d+; \+\+i\) \{\n\s*vec3 H = normalize\(u_to_light\[i\])", re.M)


def unrolled(source: str) -> str:
    """``source`` with its light loop marked ``[[unroll]]`` (GL_EXT_control_flow_attributes), for Vulkan GLSL.

    NIR unrolls the light loop of a small lobe by itself but keeps a large
    one (power-k's) rolled; marked, every lobe's loop is unrolled, so the
    static counts are those of every light. The GL benches' sources stay
    unmarked (GLSL 3.30 drivers need not know the extension).

    Examples
    --------
    >>> src = unrolled(fragment_source("exact", "uniform", 4, marked=False))
    >>> "[[unroll]] for (int i = 0; i < 4; ++i)" in src and "#extension GL_EXT_control_flow_attributes" in src
    True
    """
    marked, count = _LOOP.subn(r"\1[[unroll]] \2", source)
    if count != 1 or not marked.startswith("#version"):
        raise ValueError(f"expected one light loop after a #version line in the bench shader, found {count} loops")
    version, rest = marked.split("\n", 1)
    return f"{version}\n#extension GL_EXT_control_flow_attributes : require\n{rest}"


def compute_source(model: str | None, variant: str, lights: int) -> str:
    """The same light loop as :func:`fragment_source` in a compute shader (one invocation a pixel).

    Examples
    --------
    >>> "local_size_x" in compute_source("poly8", "per_fragment", 2)
    True
    """
    template = resources.files("cubicbrdf.bench.isa").joinpath("compute.comp.tmpl").read_text()
    library, declarations, prologue, call = _pieces(model, variant)
    fetch = "n_of(pixel)" if variant == "per_fragment" else "0.0"
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights, fetch=fetch)


def kernel_name(model: str | None, variant: str) -> str:
    """The CUDA kernel of ``model`` (None: the baseline) and ``variant`` in :func:`cuda_source`."""
    name = "baseline" if model is None else re.sub(r"[^a-z0-9_]", "_", model.lower())
    return f"cubicbrdf_alu_{name}" + ("_per_thread" if variant == "per_fragment" else "")


def has_from_n(model: str) -> bool:
    """Whether ``model`` has an in-shader from_n (without one, no n-per-pixel shader: host coefficients only).

    Examples
    --------
    >>> has_from_n("poly8")
    True
    """
    from ...glsl.in_shader import from_n_call

    try:
        from_n_call(model)
    except ValueError:
        return False
    return True


def _cuda_export() -> str:
    from ...glsl.export import export_source

    return export_source("all", "cuda")


def cuda_has_from_n(model: str) -> bool:
    """Whether the CUDA export defines ``model``'s from_n (it ships the stable forms' only).

    Examples
    --------
    >>> cuda_has_from_n("combined"), cuda_has_from_n("combined:monomial")
    (True, False)
    """
    from ...glsl.in_shader import from_n_call

    if not has_from_n(model):
        return False
    function = from_n_call(model).split("(", 1)[0]
    return re.search(rf"\b{function}\(", _cuda_export()) is not None


def cuda_source(models: tuple[str, ...], lights: int) -> str:
    """The GPU bench's light-loop kernels (:func:`cubicbrdf.bench.cuda_kernels.kernel_source`'s) for ``models`` and forms.

    The CUDA export verbatim, the lights as a ``__constant__`` array, then
    ``cubicbrdf_alu_<m>`` (coefficients as kernel parameters: loaded once)
    and ``cubicbrdf_alu_<m>_per_thread`` (n read per thread, coefficients
    from the model's from_n, where the export has it: :func:`cuda_has_from_n`)
    and the two baselines; a form's ``:`` becomes ``_`` in kernel names.

    Examples
    --------
    >>> src = cuda_source(("combined", "combined:monomial"), 2)
    >>> "cubicbrdf_alu_combined_monomial(" in src and "cubicbrdf_alu_combined_per_thread(" in src
    True
    >>> "cubicbrdf_alu_combined_monomial_per_thread" in src  # no from_n of the monomial form in the export
    False
    """
    from ...glsl import shader_lobe
    from ..cuda_kernels import ALU_KERNEL, coefficient_params, from_n_struct, light_directions

    per_thread = "const float n = n_map[i];"

    def name(model: str | None, variant: str) -> str:
        return kernel_name(model, variant).removeprefix("cubicbrdf_alu_")

    parts = [ALU_KERNEL.format(name=name(None, "uniform"), params="", prologue="", term="x", epilogue=""),
             ALU_KERNEL.format(name=name(None, "per_fragment"), params="", prologue=per_thread, term="x", epilogue=" + n")]
    for model in models:
        function = shader_lobe(model).function
        params, struct = coefficient_params(model)
        parts.append(ALU_KERNEL.format(name=name(model, "uniform"), params=params, prologue=struct,
                                 term=f"{function}(x, c)", epilogue=""))
        if cuda_has_from_n(model):
            parts.append(ALU_KERNEL.format(name=name(model, "per_fragment"), params="",
                                     prologue=f"{per_thread}\n    {from_n_struct(model)}",
                                     term=f"{function}(x, c)", epilogue=" + n"))
    directions = ", ".join(f"{float(v)!r}f" for v in light_directions(lights).ravel())
    return (_cuda_export() + f"\n#define CUBICBRDF_BENCH_LIGHTS {lights}\n"
            + f"__constant__ float cubicbrdf_bench_lights[{3 * lights}] = {{{directions}}};\n" + "".join(parts))
