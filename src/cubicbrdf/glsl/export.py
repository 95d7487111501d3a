"""Export the lobe models as GLSL, GLSL ES, HLSL, C, a JSON table or a BRDF Explorer file.

All shader-language output is generated from the package's GLSL files
(:mod:`cubicbrdf.glsl.translate`), so the dialects cannot drift apart.

==================  ==========================================================
format              output
==================  ==========================================================
``glsl``            function library for ``#version 330 core`` (paste after the version line)
``glsl-es``         the same for ``#version 300 es``, with ``precision highp float;``
``hlsl``            Shader Model 5 function library
``c``               C99 header: ``static inline`` functions and the coefficient table
``cuda``            the C header as ``__host__ __device__`` functions for nvcc, NVRTC and C++ (:mod:`.cuda`)
``json``            the coefficient table of :func:`cubicbrdf.coefficient_table`
``brdf-explorer``   a ``.brdf`` file for Disney's BRDF Explorer (:mod:`.brdf_explorer`)
``javascript``      an ES module: the lobes, their from_n and ``MODELS`` in JavaScript (:mod:`.javascript`)
``threejs``         an ES module patching three.js's ``MeshPhongMaterial`` (:mod:`cubicbrdf.explorer.threejs`)
``wgsl``            WGSL (WebGPU) function library, translated from the GLSL (:mod:`.wgsl_export`)
``threejs-webgpu``  an ES module for three.js's ``MeshPhongNodeMaterial`` (WebGPURenderer; :mod:`cubicbrdf.glsl.threejs_webgpu`)
==================  ==========================================================

With ``shader=True`` (glsl, glsl-es, hlsl) the output is a complete fragment
shader using the library and the illumination model: an example and a test
vehicle (wgsl: a module with a vertex and a fragment entry point). The illumination model has one source, ``illumination.glsl``
(:func:`illumination_source`), shared with the renderer's scene shader; the
HLSL example includes its translation, only ``main`` is a template per dialect.
"""

from __future__ import annotations

import json
from importlib import resources
from string import Template

from .._checks import check_choice, normalise_name
from ..lobes import ResolvedModel, model_key, models_tagged, parse_model_name, resolved_model
from . import SHADER_LOBES, glsl_source, shader_lobe
from .library import _TABLE_FIELDS, TABLE_N_MAX, _header, _keys, _library, table_source
from .translate import to_dialect

__all__ = ["EXPORT_FORMATS", "FORM_FORMATS", "ILLUMINATION_DIALECTS", "TABLE_N_MAX", "export_source", "illumination_source",
           "table_source"]

EXPORT_FORMATS = ("glsl", "glsl-es", "hlsl", "c", "cuda", "json", "brdf-explorer", "javascript", "threejs", "wgsl",
                  "threejs-webgpu")
FORM_FORMATS = ("glsl", "glsl-es", "hlsl", "c", "cuda")
"""Formats that export one form of a model (``combined:monomial``) on its own; the others name models only."""
ILLUMINATION_DIALECTS = ("glsl", "glsl-es", "hlsl")
"""Dialects of :func:`illumination_source` (vector code: there is no C translation)."""


def _c_header(body: str, keys: list[str]) -> str:
    return (
        _header("c", keys)
        + "#ifndef CUBICBRDF_H\n#define CUBICBRDF_H\n\n#include <math.h>\n\n"
        + "static inline float cubicbrdf_clampf(float x, float lo, float hi) {\n"
        + "    return x < lo ? lo : (x > hi ? hi : x);  /* NaN passes through, as in numpy */\n}\n\n"
        + body
        + "\n\n#endif /* CUBICBRDF_H */\n"
    )


def illumination_source(dialect: str = "glsl") -> str:
    r"""The illumination model's shader functions in ``dialect``, translated from ``illumination.glsl``.

    .. math::

        I = I_a k_a C_d + \sum_l I_l \left( k_d C_d \max(N \cdot L, 0) + k_s C_s f(x) \right)

    as :func:`cubicbrdf.shading.shade` (f counts only where N.L > 0 and
    N.V > 0): ``CubicbrdfShading cubicbrdf_shading(Ia, ka, kd, ks, Cd, Cs,
    phong)`` premultiplies the material once per fragment (``m.ambient`` is
    the light-independent term), ``float cubicbrdf_specular_cosine(N, L, V,
    m)`` gives x (N.H, or R.V when ``phong`` is 1) and ``vec3
    cubicbrdf_illumination(N, L, V, I_l, m, f)`` one light's term for the
    lobe value f = f(x), which the caller computes with any lobe function.
    The one source of the model for the renderer's scene shader and the
    exported example shaders.

    Parameters
    ----------
    dialect : {"glsl", "glsl-es", "hlsl"}
        A :data:`ILLUMINATION_DIALECTS` entry; ``"c"`` is a ValueError (the
        model is vector code).

    References
    ----------
    Romanyuk et al. (2023), the illumination model their lobe plugs into.

    Examples
    --------
    >>> "vec3 cubicbrdf_illumination(vec3 N" in illumination_source("glsl")
    True
    >>> "float3 cubicbrdf_illumination(float3 N" in illumination_source("hlsl")
    True
    """
    if dialect == "c":
        raise ValueError("the illumination model is vector code; it has no C translation (dialects: "
                         + ", ".join(repr(d) for d in ILLUMINATION_DIALECTS) + ")")
    dialect = check_choice(dialect, ILLUMINATION_DIALECTS, what="dialect")
    return to_dialect(glsl_source("illumination"), dialect)


def _lobe_inputs(choice: ResolvedModel, dialect: str, exponent_map: str | None) -> dict[str, str]:
    """The template pieces that differ between coefficients from the host and n from a map per fragment."""
    lobe = shader_lobe(choice)
    hlsl = dialect == "hlsl"
    if exponent_map is None:
        return {
            "coefficients": f"Coefficients: set u_lobe from\n// cubicbrdf.glsl.shader_uniforms(\"{choice.key}\", n)"
                            " on the host (float64 -> float).",
            "lobe_inputs": f"    {lobe.struct} u_lobe;" if hlsl else f"\nuniform {lobe.struct} u_lobe;",
            "lobe_setup": f"{lobe.struct} lobe = {lobe.load}(u_lobe);", "resources": "", "uv_input": "",
        }
    from ..conventions import CONVENTION_FUNCTIONS
    from .in_shader import from_n_call, from_n_options

    if not choice.shader.from_n:
        raise ValueError(f"an exponent map needs in-shader coefficients (from_n); model {lobe.key!r} has none")
    # the from_n call with each free option (power_k's k) as a uniform u_<option>
    call = from_n_call(choice, prefix="u_")
    name = call.split("(")[0]
    options = "".join(f"    float u_{a};\n" if hlsl else f"uniform float u_{a};\n" for a in from_n_options(choice))
    value = ("u_exponent_map.Sample(u_exponent_sampler, i.uv).r" if hlsl
             else "texture(u_exponent_map, v_uv).r")
    return {
        "coefficients": f"n per fragment: the red channel of u_exponent_map is r of the\n"
                        f"// '{exponent_map}' convention (cubicbrdf.exponent_from_roughness), sampled bilinearly;\n"
                        f"// the coefficients come from n in the shader ({name}).",
        "lobe_inputs": options.rstrip("\n") if hlsl else "in vec2 v_uv;\nuniform sampler2D u_exponent_map;\n" + options,
        "lobe_setup": f"float n = {CONVENTION_FUNCTIONS[exponent_map]}({value});\n    {lobe.struct} lobe = {call};",
        "resources": ("Texture2D u_exponent_map : register(t0);\nSamplerState u_exponent_sampler : register(s0);\n"
                      if hlsl else ""),
        "uv_input": "\n    float2 uv : TEXCOORD2;" if hlsl else "",
    }


def _fragment_shader(model: str, dialect: str, table: bool, cosine: str, exponent_map: str | None) -> str:
    choice = resolved_model(model)
    lobe = shader_lobe(choice)
    library = _library([lobe.key], dialect, table, forms=exponent_map is not None)
    template = resources.files(__package__).joinpath(
        "templates", "fragment.hlsl.tmpl" if dialect == "hlsl" else "fragment.glsl.tmpl"
    ).read_text()
    text = Template(template).substitute(
        label=choice.model.label + (f", {choice.form} form" if choice.key != choice.name else ""),
        cosine=cosine,
        phong="0.0 /* blinn: x = N.H */" if cosine == "blinn" else "1.0 /* phong: x = R.V */",
        library=library, illumination=illumination_source(dialect), function=lobe.function,
        **_lobe_inputs(choice, dialect, exponent_map),
    )
    if dialect == "glsl":
        return "#version 330 core\n" + text
    if dialect == "glsl-es":
        return "#version 300 es\nprecision highp float;\n" + text
    return text


def export_source(model: str, fmt: str, *, shader: bool = False, table: bool | None = None,
                  cosine: str = "blinn", exponent_map: str | None = None) -> str:
    """The text of one export.

    Parameters
    ----------
    model : str
        A method of :data:`cubicbrdf.LOBE_METHODS`, or ``"all"``. A library
        of the paper's pieces also carries their monomial forms; a form on
        its own (``"combined:monomial"``) in the formats of
        :data:`FORM_FORMATS`, as a library or ``shader``.
    fmt : str
        One of :data:`EXPORT_FORMATS`.
    shader : bool
        A complete fragment shader instead of a library (glsl, glsl-es,
        hlsl; one model); for wgsl a vertex + fragment module
        (:func:`cubicbrdf.glsl.wgsl_export.wgsl_shader`).
    table : bool, optional
        Include the coefficient table for n in [1, 256]; default: only for
        ``c`` and ``cuda``.
    cosine : {"blinn", "phong"}
        The cosine of the example shader.
    exponent_map : {None, "alpha", "perceptual", "gloss"}
        The example shader's exponent: None, coefficients from the host
        (uniform ``u_lobe``); a convention of
        :data:`cubicbrdf.conventions.EXPONENT_CONVENTIONS`, n per fragment from the red
        channel of the texture ``u_exponent_map`` at the texture coordinate
        ``v_uv`` (HLSL: ``u_exponent_map``, ``u_exponent_sampler``,
        ``TEXCOORD2``), the coefficients from n in the shader
        (``cubicbrdf_<model>_from_n``; free options such as power_k's k are
        uniforms ``u_<option>``). Only with ``shader=True``.

    Returns
    -------
    str

    Examples
    --------
    >>> src = export_source("combined", "hlsl")
    >>> "float cubicbrdf_combined(float x, CubicbrdfCombined c)" in src
    True
    >>> "static inline float cubicbrdf_exact" in export_source("exact", "c")
    True
    """
    fmt, cosine, model, is_all, exponent_map = _check_request(model, fmt, shader, cosine, exponent_map)
    if fmt == "json":
        return _json_table(model, is_all, table)
    if fmt in ("brdf-explorer", "threejs-webgpu", "javascript", "threejs"):
        return _from_n_export(model, fmt, table)
    if fmt == "wgsl":
        return _wgsl_export(model, shader, table, cosine, exponent_map)
    return _shading_language_export(model, fmt, is_all, shader, table, cosine, exponent_map)


def _check_request(model: str, fmt: str, shader: bool, cosine: str,
                   exponent_map: str | None) -> tuple[str, str, str, bool, str | None]:
    """The checks every format shares: ``(fmt, cosine, model key, is_all, exponent_map)``, normalised.

    A form (``combined:monomial``) only in :data:`FORM_FORMATS`; ``shader``
    only for the dialects with an example shader and one model; an exponent
    map only with ``shader``.
    """
    fmt = check_choice(fmt, EXPORT_FORMATS, what="format")
    cosine = check_choice(cosine, ("blinn", "phong"), what="cosine")
    is_all = normalise_name(model, "model") == "all"
    if not is_all:
        name, named = parse_model_name(model, what="model")
        if named and fmt not in FORM_FORMATS:  # these hold each model once, in its stable form
            raise ValueError(f"model {model!r} names a form; format {fmt!r} exports models by name, in their "
                             f"stable forms (a form is exported by {', '.join(FORM_FORMATS)})")
        model = model_key(name, named)
    if shader and fmt not in ("glsl", "glsl-es", "hlsl", "wgsl"):
        raise ValueError(f"--shader is only for glsl, glsl-es, hlsl and wgsl, not format {fmt!r}")
    if shader and is_all:
        raise ValueError("--shader needs one model, not 'all' (a fragment shader shades with one lobe)")
    if exponent_map is not None:
        from ..conventions import EXPONENT_CONVENTIONS

        exponent_map = check_choice(exponent_map, EXPONENT_CONVENTIONS, what="exponent map convention")
        if not shader:
            raise ValueError(f"an exponent map ({exponent_map!r}) is for the example shader: it needs --shader")
    return fmt, cosine, model, is_all, exponent_map


def _json_table(model: str, is_all: bool, table: bool | None) -> str:
    """Format ``json``: the paper's coefficient table for n in [1, :data:`TABLE_N_MAX`], one for all its pieces."""
    if table is False:
        raise ValueError("format 'json' is the coefficient table; table=False contradicts it")
    if not is_all and model not in models_tagged("paper"):  # the table is the paper's pieces', one for all
        raise ValueError(f"format 'json' is the coefficient table of {', '.join(models_tagged('paper'))}; "
                         f"model {model!r} has none (it computes its coefficients from n)")
    from ..tables import TABLE_COLUMNS, coefficient_table

    rows = coefficient_table(TABLE_N_MAX)
    doc = {"model": model, "columns": TABLE_COLUMNS,
           "rows": [{k: float(r[k]) for k in rows.dtype.names} for r in rows]}
    return json.dumps(doc, indent=1) + "\n"


def _from_n_export(model: str, fmt: str, table: bool | None) -> str:
    """The formats that compute the coefficients from n and so take no table: a BRDF Explorer file, ES modules."""
    if fmt == "brdf-explorer":
        from .brdf_explorer import brdf_file

        if table:
            raise ValueError("a BRDF Explorer file computes its coefficients from n; it takes no table")
        return brdf_file(model)
    if table:
        raise ValueError(f"format {fmt!r} computes its coefficients from n; it takes no table")
    if fmt == "threejs-webgpu":  # an ES module of TSL functions over the wgsl and glsl-es exports
        from .threejs_webgpu import threejs_webgpu_module

        return threejs_webgpu_module(model)
    # ES modules: coefficients from n, in JavaScript or in the shader
    if fmt == "javascript":
        from .javascript import javascript_module

        return javascript_module(model)
    from .threejs import threejs_module

    return threejs_module(model)


def _wgsl_export(model: str, shader: bool, table: bool | None, cosine: str, exponent_map: str | None) -> str:
    """Format ``wgsl``: the library, or with ``shader`` a vertex + fragment module; never a table."""
    if table:
        raise ValueError("format 'wgsl' has no coefficient table: coefficients come from the host "
                         "(shader_uniforms) or from n in the shader (from_n); leave out --table (table=True)")
    from .wgsl_export import wgsl_library_export, wgsl_shader

    if shader:
        return wgsl_shader(model, cosine, exponent_map)
    return wgsl_library_export(model)


def _shading_language_export(model: str, fmt: str, is_all: bool, shader: bool, table: bool | None,
                             cosine: str, exponent_map: str | None) -> str:
    """glsl, glsl-es, hlsl, c and cuda: the function library (the table by default only in C and CUDA) or a shader."""
    if table and not is_all and not any(SHADER_LOBES[k].struct in _TABLE_FIELDS for k in _keys(model)):
        tabulated = ", ".join(models_tagged("paper"))
        raise ValueError(f"model {model!r} has no coefficient table (tabulated: {tabulated}); "
                         "it computes its coefficients from n: leave out --table (table=True)")
    table = (fmt in ("c", "cuda")) if table is None else bool(table)
    if shader:
        return _fragment_shader(model, fmt, table, cosine, exponent_map)
    keys = _keys(model)
    body = _library(keys, "c" if fmt == "cuda" else fmt, table)
    if fmt == "c":
        return _c_header(body, keys)
    if fmt == "cuda":  # the C header, rewritten for nvcc / NVRTC / C++
        from .cuda import cuda_header

        return cuda_header(_c_header(body, keys))
    prefix = "precision highp float;\n\n" if fmt == "glsl-es" else ""
    return _header(fmt, keys) + prefix + body + "\n"
