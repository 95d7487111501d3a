"""In-shader coefficients: each model's ``from_n`` functions of ``glsl/from_n.glsl``, for hosts without
float64 coefficients (BRDF Explorer files) and for exponents that vary per pixel (every library export).

The file's fitted constants (``rational4``'s, ``poly8``'s and the polynomials in
u = 1/n that replace exp, :data:`~cubicbrdf.coefficients.FROM_N_POLYNOMIALS`)
are filled in from their one definition in :mod:`cubicbrdf.coefficients`.
No ``from_n`` calls a transcendental function (power-k's sqrt aside): one
reciprocal and a few FMAs per fragment (:func:`from_n_operation_counts`).

Public objects: :func:`from_n_source`, :func:`from_n_call`, :func:`from_n_options`, :func:`from_n_library`,
:func:`from_n_operation_counts`.
"""

from __future__ import annotations

import re
from functools import cache
from string import Template
from typing import Any

from ..coefficients import (EXP2LIN_POLYNOMIAL, EXP2POLY_POLYNOMIALS, EXP2POLY_SPLIT, FROM_N_POLYNOMIALS, POLY8_POLYNOMIALS,
                            RATIONAL4_POLYNOMIALS)
from ..lobes import ResolvedModel, resolved_model
from . import glsl_source

__all__ = ["from_n_call", "from_n_library", "from_n_operation_counts", "from_n_options", "from_n_source"]

# template key prefix of each FROM_N_POLYNOMIALS entry in from_n.glsl
_FIT_KEYS = {"gap": "k", "inv_s": "i", "h1": "g1", "h2": "g2"}


@cache
def from_n_source() -> str:
    """from_n.glsl with the fitted constants (rational4's, poly8's, the fits in 1/n) filled in from their one definition."""
    values = {f"{name}{j}": repr(float(p)) for name, poly in zip("abc", RATIONAL4_POLYNOMIALS)
              for j, p in enumerate(poly)}
    values.update({f"{_FIT_KEYS[name]}{j}": repr(float(p)) for name, poly in FROM_N_POLYNOMIALS.items()
                   for j, p in enumerate(poly)})
    values.update({f"p{name}{j}": repr(float(p)) for name, poly in zip("abc", POLY8_POLYNOMIALS)
                   for j, p in enumerate(poly)})
    values.update({f"e{side}{i + 1}{j}": repr(float(p)) for side, polys in zip("ls", EXP2POLY_POLYNOMIALS)
                   for i, poly in enumerate(polys) for j, p in enumerate(poly)})
    values["esplit"] = repr(float(EXP2POLY_SPLIT))
    values.update({f"lin{j}": repr(float(p)) for j, p in enumerate(EXP2LIN_POLYNOMIAL)})
    return Template(glsl_source("from_n")).substitute(values)


@cache
def _from_n_blocks() -> dict[str, str]:
    """from_n.glsl split into its functions: name -> source."""
    blocks = {}
    for block in re.split(r"\n\s*\n", from_n_source()):
        m = re.search(r"^\w+ (cubicbrdf_\w+)\(", block, re.M)
        if m:
            blocks[m.group(1)] = block.strip()
    return blocks


def from_n_options(method: str | ResolvedModel) -> dict[str, float]:
    """The free options of a model's ``from_n`` call, with their defaults: the variables :func:`from_n_call`
    leaves in it (power_k's ``{"k": 4.0}``; a preset's fixed options are literals there, so ``{}``).

    Examples
    --------
    >>> from_n_options("power_k"), from_n_options("power_k4"), from_n_options("combined:monomial")
    ({'k': 4.0}, {}, {})
    """
    return _free_options(_choice(method))


def _choice(method: Any) -> ResolvedModel:
    """The model a method name stands for, and its form (its other options: the model's defaults)."""
    return resolved_model(method, what="model")


def _free_options(choice: ResolvedModel) -> dict[str, float]:
    return {k: float(v) for k, v in choice.model.options.items() if k != "form"}


def from_n_call(method: str | ResolvedModel, prefix: str = "") -> str:
    """``from_n(n[, option...])``: a preset's fixed options as literals, free ones as variables named
    ``prefix + option`` (BRDF Explorer's sliders, a shader's own parameters or uniforms). ``method`` may name a
    form (``"combined:monomial"``: the paper's formulas computed in float32, without the stable forms' accuracy
    bound)."""
    return _call(_choice(method), prefix, method)


def _call(choice: ResolvedModel, prefix: str = "", shown: Any = None) -> str:
    """:func:`from_n_call` of a resolved model (``shown``: the name its errors show)."""
    spec = choice.shader
    if not spec.from_n:
        shown = choice.key if shown is None or isinstance(shown, ResolvedModel) else shown
        raise ValueError(f"model {shown!r} has no in-shader from_n function (coefficients from the host only)")
    fixed = [repr(float(value)) for value in choice.model.fixed.values()]
    return f"{spec.from_n}({', '.join(['n', *fixed, *(prefix + k for k in _free_options(choice))])})"


def from_n_library(calls: list[str]) -> str:
    """The from_n.glsl functions the ``calls`` (``from_n_call`` texts) need, each once, callees first."""
    blocks = _from_n_blocks()
    wanted: list[str] = []

    def visit(name: str) -> None:
        if name in wanted:
            return
        for other in blocks:
            if other != name and re.search(rf"\b{other}\(", blocks[name]):
                visit(other)
        wanted.append(name)

    for call in calls:
        name = call.split("(")[0]
        if name in blocks:  # a model registered from outside has its from_n in its own GLSL file
            visit(name)
    return "\n\n".join(blocks[name] for name in wanted)


def from_n_operation_counts(method: str | ResolvedModel) -> dict[str, int]:
    """Operations of one call of a model's ``from_n`` (callees included), computed from its GLSL.

    The kinds are those of :func:`cubicbrdf.glsl.operation_counts`, defined
    in :mod:`cubicbrdf.glsl.op_count` (common subexpressions once: the
    ``1.0 / n`` that both of combined's callees compute is one ``rcp``);
    the cost is paid once per fragment, before the loop over lights. The
    function is the one in from_n.glsl, else the one in the model's own GLSL file.

    Raises
    ------
    ValueError
        The model has no in-shader ``from_n``, or neither file defines it.

    Examples
    --------
    >>> from_n_operation_counts("combined")["transcendental"]
    0
    >>> from_n_operation_counts("exact")
    {'add': 0, 'mul': 0, 'fma': 0, 'div': 0, 'rcp': 0, 'transcendental': 0, 'compare': 0, 'select': 0}
    """
    from . import OPERATION_KINDS
    from .op_count import count_operations, defined_functions

    choice = _choice(method)
    name = _call(choice, shown=method).split("(")[0]
    source = from_n_source()
    if name not in defined_functions(source):
        source = glsl_source(choice.model.glsl)
        if name not in defined_functions(source):
            raise ValueError(f"neither from_n.glsl nor the model's GLSL file defines {name!r}")
    counts = count_operations(source, name)
    return {kind: counts[kind] for kind in OPERATION_KINDS}
