"""The WGSL export: the lobe library and an example vertex + fragment shader, for WebGPU.

Everything is the package's GLSL translated by :func:`cubicbrdf.glsl.wgsl.to_wgsl`:
each model's lobe, coefficient struct and its register load
(:func:`cubicbrdf.glsl.library_source`), its in-shader ``from_n``
(:mod:`cubicbrdf.glsl.in_shader`), the exponent conventions
(``conventions.glsl``) and, for the example shader, the illumination model
(``illumination.glsl``). Only the entry points (``vs_main``, ``fs_main``) are
a template (``templates/shader.wgsl.tmpl``).

A host fills a lobe struct (``var<uniform> u_lobe``) with the float64
coefficients of :func:`cubicbrdf.glsl.shader_uniforms` rounded to float32:
every struct holds only ``f32`` fields, so its WGSL uniform layout is the
fields in order, 4 bytes each, padded to 16.

Public objects: :func:`wgsl_library`, :func:`wgsl_shader`.
"""

from __future__ import annotations

from importlib import resources
from string import Template

from ..lobes import ResolvedModel, resolved_model
from . import glsl_source, library_source, shader_lobe
from .library import _from_n_for, _header, _keys
from .wgsl import to_wgsl

__all__ = ["wgsl_library", "wgsl_library_export", "wgsl_shader"]


def _glsl_library(keys: list[str]) -> str:
    """The GLSL the WGSL library is translated from: lobes, their from_n, the conventions (one text:
    from_n calls the lobes' structs, combined the pieces' functions)."""
    parts = [library_source(keys)]
    from_n = _from_n_for(keys)
    if from_n:
        parts.append(from_n)
    parts.append(glsl_source("conventions"))
    return "\n".join(parts)


def wgsl_library(keys: list[str]) -> str:
    """WGSL defining the lobes ``keys`` (:data:`cubicbrdf.glsl.SHADER_LOBES` keys), their ``from_n`` and the
    exponent conventions, translated from the GLSL sources.

    Examples
    --------
    >>> src = wgsl_library(["combined"])
    >>> "fn cubicbrdf_combined(x_in: f32, c: CubicbrdfCombined) -> f32 {" in src
    True
    >>> "fn cubicbrdf_combined_from_n(n: f32) -> CubicbrdfCombined {" in src
    True
    """
    return to_wgsl(_glsl_library(keys))


def wgsl_library_export(model: str) -> str:
    """The WGSL library that ``export_source(model, "wgsl")`` writes: its header, then :func:`wgsl_library`.

    Examples
    --------
    >>> wgsl_library_export("combined").splitlines()[0]
    '// cubicbrdf lobe library (wgsl): combined, combined:monomial.'
    """
    keys = _keys(model)
    return _header("wgsl", keys) + wgsl_library(keys) + "\n"


def _lobe_inputs(choice: ResolvedModel, exponent_map: str | None) -> dict[str, str]:
    lobe = shader_lobe(choice)
    if exponent_map is None:
        return {
            "coefficients": f"Coefficients: fill u_lobe from\n// cubicbrdf.glsl.shader_uniforms(\"{choice.name}\", n)"
                            " on the host (float64 -> f32).",
            "lobe_inputs": f"@group(0) @binding(1) var<uniform> u_lobe: {lobe.struct};",
            "lobe_setup": f"let lobe = {lobe.load}(u_lobe);",
        }
    from ..conventions import CONVENTION_FUNCTIONS
    from .in_shader import from_n_call, from_n_options

    if not choice.shader.from_n:
        raise ValueError(f"an exponent map needs in-shader coefficients (from_n); model {lobe.key!r} has none")
    call = from_n_call(choice, prefix="u_")  # free options (power_k's k) as uniforms u_<option>
    options = "".join(f"\n@group(0) @binding({3 + i}) var<uniform> u_{a}: f32;"
                      for i, a in enumerate(from_n_options(choice)))
    return {
        "coefficients": f"n per fragment: the red channel of u_exponent_map is r of the\n"
                        f"// '{exponent_map}' convention (cubicbrdf.exponent_from_roughness), sampled bilinearly;\n"
                        f"// the coefficients come from n in the shader ({call.split('(')[0]}).",
        "lobe_inputs": "@group(0) @binding(1) var u_exponent_map: texture_2d<f32>;\n"
                       "@group(0) @binding(2) var u_exponent_sampler: sampler;" + options,
        "lobe_setup": f"let n = {CONVENTION_FUNCTIONS[exponent_map]}("
                      "textureSample(u_exponent_map, u_exponent_sampler, v.uv).r);\n"
                      f"    let lobe = {call};",
    }


def wgsl_shader(model: str, cosine: str = "blinn", exponent_map: str | None = None) -> str:
    """A WGSL module with ``vs_main`` and ``fs_main`` shading a sphere with one model (see the module docstring).

    Parameters
    ----------
    model : str
        One lobe method.
    cosine : {"blinn", "phong"}
        x = N.H or R.V.
    exponent_map : {None, "alpha", "perceptual", "gloss"}
        None: coefficients from the host in ``u_lobe`` (binding 1); else n per
        fragment from the red channel of ``u_exponent_map`` (binding 1, its
        sampler binding 2) by that convention, the coefficients from n in the
        shader (free options such as power_k's k: ``var<uniform> u_<option>: f32``
        from binding 3).

    Examples
    --------
    >>> src = wgsl_shader("combined")
    >>> "@fragment\\nfn fs_main(v: Varyings) -> @location(0) vec4f {" in src
    True
    """
    choice = resolved_model(model, forms=False)
    lobe = shader_lobe(choice)
    template = resources.files(__package__).joinpath("templates", "shader.wgsl.tmpl").read_text()
    return Template(template).substitute(
        label=choice.model.label, cosine=cosine,
        phong="0.0 /* blinn: x = N.H */" if cosine == "blinn" else "1.0 /* phong: x = R.V */",
        library=wgsl_library([lobe.key]), illumination=to_wgsl(glsl_source("illumination")), function=lobe.function,
        **_lobe_inputs(choice, exponent_map),
    )
