"""The shaders and kernels whose compiled code :mod:`cubicbrdf.gpu_isa` reads: the benches' own.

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
    from ..bench_varying_n import _model_shader, _uniform_shader
    from ..glsl import shader_lobe

    if model is None:
        return "", "", "", "x"
    pieces = _uniform_shader(model) if variant == "uniform" else _model_shader(model)
    return (*pieces, f"{shader_lobe(model).function}(x, c)")


def fragment_source(model: str | None, variant: str, lights: int) -> str:
    """GLSL of the GL bench's fragment shader for ``model`` (None: its baseline), ``variant`` and ``lights``.

    Examples
    --------
    >>> src = fragment_source("exact", "uniform", 4)
    >>> "cubicbrdf_exact(x, c)" in src and "u_to_light[4]" in src
    True
    """
    from ..bench import _gl_source
    from ..bench_varying_n import _per_fragment_source

    make = _gl_source if variant == "uniform" else _per_fragment_source
    return make(*_pieces(model, variant), lights)


def compute_source(model: str | None, variant: str, lights: int) -> str:
    """The same light loop as :func:`fragment_source` in a compute shader (one invocation a pixel).

    Examples
    --------
    >>> "local_size_x" in compute_source("poly8", "per_fragment", 2)
    True
    """
    template = resources.files("cubicbrdf.gpu_isa").joinpath("compute.comp.tmpl").read_text()
    library, declarations, prologue, call = _pieces(model, variant)
    fetch = "n_of(pixel)" if variant == "per_fragment" else "0.0"
    return Template(template).substitute(library=library, declarations=declarations, prologue=prologue,
                                         call=call, lights=lights, fetch=fetch)


def kernel_name(model: str | None, variant: str) -> str:
    """The CUDA kernel of ``model`` (None: the baseline) and ``variant`` in :func:`cuda_source`."""
    name = "baseline" if model is None else re.sub(r"[^a-z0-9_]", "_", model.lower())
    return f"cubicbrdf_alu_{name}" + ("_per_thread" if variant == "per_fragment" else "")


def _cuda_export() -> str:
    from ..glsl.export import export_source

    return export_source("all", "cuda")


def cuda_has_from_n(model: str) -> bool:
    """Whether the CUDA export defines ``model``'s from_n (it ships the stable forms' only).

    Examples
    --------
    >>> cuda_has_from_n("combined"), cuda_has_from_n("combined:monomial")
    (True, False)
    """
    from ..glsl.in_shader import from_n_call

    try:
        function = from_n_call(model).split("(", 1)[0]
    except ValueError:  # no in-shader from_n at all
        return False
    return re.search(rf"\b{function}\(", _cuda_export()) is not None


def cuda_source(models: tuple[str, ...], lights: int) -> str:
    """The GPU bench's light-loop kernels (:func:`cubicbrdf.bench_gpu.kernel_source`'s) for ``models`` and forms.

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
    from ..bench_gpu import _ALU, _coefficient_params, _from_n_struct, _light_directions
    from ..glsl import shader_lobe

    per_thread = "const float n = n_map[i];"
    name = lambda model, variant: kernel_name(model, variant).removeprefix("cubicbrdf_alu_")
    parts = [_ALU.format(name=name(None, "uniform"), params="", prologue="", term="x", epilogue=""),
             _ALU.format(name=name(None, "per_fragment"), params="", prologue=per_thread, term="x", epilogue=" + n")]
    for model in models:
        function = shader_lobe(model).function
        params, struct = _coefficient_params(model)
        parts.append(_ALU.format(name=name(model, "uniform"), params=params, prologue=struct,
                                 term=f"{function}(x, c)", epilogue=""))
        if cuda_has_from_n(model):
            parts.append(_ALU.format(name=name(model, "per_fragment"), params="",
                                     prologue=f"{per_thread}\n    {_from_n_struct(model)}",
                                     term=f"{function}(x, c)", epilogue=" + n"))
    directions = ", ".join(f"{float(v)!r}f" for v in _light_directions(lights).ravel())
    return (_cuda_export() + f"\n#define CUBICBRDF_BENCH_LIGHTS {lights}\n"
            + f"__constant__ float cubicbrdf_bench_lights[{3 * lights}] = {{{directions}}};\n" + "".join(parts))
