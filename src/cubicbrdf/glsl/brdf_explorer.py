"""Disney BRDF Explorer ``.brdf`` files for the lobe models.

BRDF Explorer (github.com/wdas/brdf) loads "analytic" BRDFs: a parameter
block that becomes sliders and uniforms, and GLSL defining
``vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)`` that it pastes into
``#version 410 core`` templates. Its traps, all handled here:

- every line starting with ``#`` is dropped by its parser, so the file has
  no preprocessor lines (the package's GLSL has none);
- template names (gamma, exposure, thetaH, ...) are not used;
- the application has no host code, so this one format computes the
  coefficients in the shader from the slider n (``from_n.glsl``), guarding
  the q - 1 cancellation that the missing expm1 would cause.

Parameters: ``n`` (1 to 1000), ``useApproximation`` (off: exact pow, for
side-by-side comparison), ``specColor``; with ``model="all"`` also ``model``
(an index; the shader's comments list the names) and ``k`` for power-k.
"""

from __future__ import annotations

import re
from importlib import resources
from string import Template

from .._checks import normalise_name
from ..lobes import LOBE_METHODS, ResolvedModel, resolved_model
from . import library_source, shader_lobe
from .in_shader import from_n_call, from_n_library, from_n_options, from_n_source  # noqa: F401 - from_n_source re-exported

__all__ = ["BRDF_EXPLORER_MODELS", "RESERVED_NAMES", "brdf_explorer_models", "brdf_file", "from_n_source", "parse_brdf"]

RESERVED_NAMES = frozenset(
    "gamma brightness exposure incidentVector incidentTheta incidentPhi useNDotL useLogPlot drawColor "
    "colorMask thetaH thetaD phiD phiV nSamples".split()
)

def brdf_explorer_models() -> tuple[str, ...]:
    """Models of the ``model="all"`` file, in the order of its ``model`` parameter: every registered
    model whose shader declares an in-shader ``from_n`` (BRDF Explorer has no host to compute coefficients)."""
    return tuple(choice.name for choice in _explorer_choices())


def _explorer_choices() -> list[ResolvedModel]:
    """:func:`brdf_explorer_models`, each with its default options."""
    return [ResolvedModel.of(model) for model in LOBE_METHODS.values() if model.shader().from_n]


BRDF_EXPLORER_MODELS = brdf_explorer_models()
"""The built-in models of the ``model="all"`` file (:func:`brdf_explorer_models` at import)."""


def brdf_file(model: str = "combined") -> str:
    """The text of a ``.brdf`` file for one model, or for ``"all"`` with a model selector.

    Examples
    --------
    >>> text = brdf_file("combined")
    >>> text.splitlines()[0]
    'analytic'
    >>> any(line.startswith("#") for line in text.splitlines())
    False
    """
    chosen = _explorer_choices() if normalise_name(model, "model") == "all" else [resolved_model(model, forms=False)]
    methods = [choice.name for choice in chosen]
    lobes = [shader_lobe(choice) for choice in chosen]
    calls = [from_n_call(choice) for choice in chosen]
    params = ["float n 1 1000 100", "bool useApproximation 1", "color specColor 1 1 1"]
    if len(methods) > 1:
        params.insert(1, f"float model 0 {len(methods) - 1} {methods.index('combined')}")
    for name, default in {o: d for choice in chosen for o, d in from_n_options(choice).items()}.items():
        params.insert(-1, f"float {name} 1 16 {default:g}")  # a free option of a model: a slider
    if len(methods) == 1:
        approx = f"{lobes[0].function}(x, {calls[0]})"
        legend = f"// model: {methods[0]} ({chosen[0].model.label})"
    else:
        approx = "0.0"
        for i in reversed(range(len(methods))):
            approx = f"(m == {i} ? {lobes[i].function}(x, {calls[i]}) : {approx})"
        legend = "\n".join(f"// model {i}: {c.name} ({c.model.label})" for i, c in enumerate(chosen))
    keys = [lobe.key for lobe in lobes]  # library_source adds the files combined.glsl calls
    selector = "\n    int m = int(model + 0.5);" if len(methods) > 1 else ""
    template = resources.files(__package__).joinpath("templates", "brdf_explorer.glsl.tmpl").read_text()
    shader = Template(template).substitute(library=library_source(keys), from_n=from_n_library(calls), legend=legend,
                                           selector=selector, approx=approx).rstrip("\n")
    text = "analytic\n\n::begin parameters\n" + "\n".join(params) + "\n::end parameters\n\n"
    text += "::begin shader\n" + shader + "\n::end shader\n"
    return text


def parse_brdf(text: str) -> tuple[list[tuple[str, str, list[str]]], str]:
    """Parse a ``.brdf`` file as BRDF Explorer does: ``(parameters, shader)``.

    Lines starting with ``#`` are dropped everywhere (as its parser does);
    each parameter is ``(type, name, values)``.
    """
    lines = [line for line in text.splitlines() if not line.lstrip().startswith("#")]
    if not lines or lines[0].strip() != "analytic":
        raise ValueError("a BRDF Explorer file starts with the line 'analytic'")
    body = "\n".join(lines)
    params_m = re.search(r"::begin parameters\n(.*?)::end parameters", body, re.S)
    shader_m = re.search(r"::begin shader\n(.*?)::end shader", body, re.S)
    if not params_m or not shader_m:
        raise ValueError("missing '::begin parameters' or '::begin shader' section")
    params = []
    for line in params_m.group(1).splitlines():
        if line.strip():
            kind, name, *values = line.split()
            if name in RESERVED_NAMES:
                raise ValueError(f"parameter name {name!r} is reserved by BRDF Explorer's templates")
            params.append((kind, name, values))
    return params, shader_m.group(1)
