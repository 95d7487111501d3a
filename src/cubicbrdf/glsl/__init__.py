"""Shader sources of the lobe models: one GLSL file per model, the single source of truth.

Each lobe model has a GLSL function ``float cubicbrdf_<method>(float x,
Cubicbrdf<Model> c)`` whose struct holds coefficients computed once on the
host in float64 (:func:`shader_uniforms`). HLSL, GLSL ES and C are generated
from the same files by :mod:`cubicbrdf.glsl.translate`; tests compile every
dialect and hold all of them equal to the numpy models.

Public objects: :data:`SHADER_LOBES`, :class:`ShaderLobe`, :func:`shader_lobe`,
:func:`shader_uniforms`, :func:`library_source`, :func:`glsl_source`,
:func:`operation_counts`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Any

import numpy as np

from .._checks import as_exponent
from ..coefficients import (
    cubic_coefficients,
    cubic_stable_coefficients,
    rational4_coefficients,
    split_point,
    tail_coefficients,
    tail_stable_coefficients,
)
from ..lobes import get_model

__all__ = [
    "OPERATION_KINDS",
    "SHADER_LOBES",
    "ShaderLobe",
    "glsl_source",
    "library_source",
    "operation_counts",
    "shader_lobe",
    "shader_uniforms",
    "struct_piece",
]

OPERATION_KINDS = ("add", "mul", "fma", "div", "rcp", "transcendental", "compare", "select")


@dataclass(frozen=True)
class ShaderLobe:
    """How one lobe method (and form) appears in shader code.

    ``load`` is the per-fragment register load of its struct (see
    :func:`library_source`).

    Attributes
    ----------
    key : str
        ``method`` or ``method:form`` for the paper's monomial forms.
    file : str
        GLSL file (stem) in this package that defines it.
    function, struct : str
        The GLSL function and its coefficient struct.
    fields : tuple of str
        The struct's fields in declaration order.
    uniforms : callable
        ``uniforms(n, **resolved_options) -> dict`` of float64 field values.
    """

    key: str
    file: str
    function: str
    struct: str
    fields: tuple[str, ...]
    uniforms: Callable[..., dict[str, float]]

    @property
    def load(self) -> str:
        """Name of the struct's register-load function, ``cubicbrdf_load_<piece>``."""
        return f"cubicbrdf_load_{struct_piece(self.struct)}"


def struct_piece(struct: str) -> str:
    """``CubicbrdfPowerK`` -> ``power_k``: the lower-case name used in generated function names."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", struct.removeprefix("Cubicbrdf")).lower()


def _f(v: Any) -> float:
    return float(np.asarray(v))


def _power_k_uniforms(n, k=4.0, **_):
    return {"scale": _f(np.sqrt(n / k)), "k": float(k)}


_LOBES = [
    ShaderLobe("exact", "exact", "cubicbrdf_exact", "CubicbrdfExact", ("n",), lambda n, **_: {"n": _f(n)}),
    ShaderLobe("schlick", "schlick", "cubicbrdf_schlick", "CubicbrdfSchlick", ("nm1",),
               lambda n, **_: {"nm1": _f(n - 1.0)}),
    ShaderLobe("sg", "sg", "cubicbrdf_sg", "CubicbrdfSg", ("k",), lambda n, **_: {"k": _f(n / np.log(2.0))}),
    ShaderLobe("power_k", "power_k", "cubicbrdf_power_k", "CubicbrdfPowerK", ("scale", "k"), _power_k_uniforms),
    *[ShaderLobe(f"power_k{k}", "power_k", f"cubicbrdf_power_k{k}", "CubicbrdfPowerK", ("scale", "k"),
                 _power_k_uniforms) for k in (2, 4, 8)],
    ShaderLobe("cubic", "cubic", "cubicbrdf_cubic", "CubicbrdfCubic", ("inv_s", "h1", "h2"),
               lambda n, **_: {k: _f(v) for k, v in cubic_stable_coefficients(n)._asdict().items()}),
    ShaderLobe("cubic:monomial", "cubic", "cubicbrdf_cubic_monomial", "CubicbrdfCubicMonomial", ("a", "b", "c"),
               lambda n, **_: {k: _f(v) for k, v in cubic_coefficients(n)._asdict().items() if k != "d"}),
    ShaderLobe("tail", "tail", "cubicbrdf_tail", "CubicbrdfTail", ("alpha", "beta"),
               lambda n, **_: {k: _f(v) for k, v in tail_stable_coefficients(n)._asdict().items()}),
    ShaderLobe("tail:monomial", "tail", "cubicbrdf_tail_monomial", "CubicbrdfTailMonomial", ("A", "B"),
               lambda n, **_: {k: _f(v) for k, v in tail_coefficients(n)._asdict().items()}),
    ShaderLobe("combined", "combined", "cubicbrdf_combined", "CubicbrdfCombined",
               ("inv_s", "h1", "h2", "alpha", "beta"),
               lambda n, **_: {**{k: _f(v) for k, v in cubic_stable_coefficients(n)._asdict().items()},
                               **{k: _f(v) for k, v in tail_stable_coefficients(n)._asdict().items()}}),
    ShaderLobe("combined:monomial", "combined", "cubicbrdf_combined_monomial", "CubicbrdfCombinedMonomial",
               ("q", "a", "b", "c", "A", "B"),
               lambda n, **_: {"q": _f(split_point(n)),
                               **{k: _f(v) for k, v in cubic_coefficients(n)._asdict().items() if k != "d"},
                               **{k: _f(v) for k, v in tail_coefficients(n)._asdict().items()}}),
    ShaderLobe("rational4", "rational4", "cubicbrdf_rational4", "CubicbrdfRational4", ("inv_s", "a", "b", "c"),
               lambda n, **_: {k: _f(v) for k, v in rational4_coefficients(n)._asdict().items()}),
]

SHADER_LOBES: Mapping[str, ShaderLobe] = MappingProxyType({lobe.key: lobe for lobe in _LOBES})


def shader_lobe(method: str, **options: Any) -> ShaderLobe:
    """The :class:`ShaderLobe` of a method name and its options (``form``, ``k``).

    Examples
    --------
    >>> shader_lobe("combined").function
    'cubicbrdf_combined'
    >>> shader_lobe("cubic", form="monomial").struct
    'CubicbrdfCubicMonomial'
    """
    model = get_model(method)
    resolved = model.resolve_options(options)
    key = model.name if resolved.get("form", "stable") == "stable" else f"{model.name}:{resolved['form']}"
    return SHADER_LOBES[key]


def shader_uniforms(method: str, n: Any, **options: Any) -> dict[str, float]:
    """Coefficient struct values of a lobe at exponent ``n``, computed in float64.

    Parameters
    ----------
    method : str
        Lobe method name; ``options`` as for :func:`cubicbrdf.lobe`.
    n : float
        Specular exponent, finite and >= 1 (a single value: one material).

    Returns
    -------
    dict
        Field name -> float, in the struct's field order.

    Examples
    --------
    >>> shader_uniforms("tail", 1.0)
    {'alpha': 1.0, 'beta': 0.0}
    """
    model = get_model(method)
    resolved = model.resolve_options(options)
    n = as_exponent(n)
    if n.ndim:
        raise TypeError(f"n must be a single number for shader uniforms, got an array of shape {n.shape}")
    lobe = shader_lobe(method, **options)
    values = lobe.uniforms(n[()], **resolved)
    return {field: values[field] for field in lobe.fields}


@cache
def glsl_source(file: str) -> str:
    """The text of one GLSL file of this package (``"combined"`` -> combined.glsl)."""
    return resources.files(__package__).joinpath(f"{file}.glsl").read_text()



_FILE_REQUIRES = {"combined": ("cubic", "tail")}
"""GLSL files whose functions another file calls (combined.glsl uses the pieces')."""

_STRUCT = re.compile(r"^struct (\w+) \{(.*?)^\};", re.M | re.S)


def _load_function(struct: str, body: str) -> str:
    fields = re.findall(r"^\s*float (\w+);", body, re.M)
    piece = struct_piece(struct)
    lines = "\n".join(f"    c.{f} = max(u.{f}, -3.4028235e38);" for f in fields)
    return f"{struct} cubicbrdf_load_{piece}({struct} u) {{\n    {struct} c;\n{lines}\n    return c;\n}}\n"


def library_source(keys: Iterable[str]) -> str:
    """GLSL (330 core / 300 es compatible) defining the lobes ``keys`` (:data:`SHADER_LOBES` keys).

    Each file appears once, in a stable order, without a ``#version`` line
    (paste the library after the shader's own). No line starts with ``#``,
    so BRDF Explorer's parser keeps all of it.

    Every struct ``CubicbrdfX`` also gets ``CubicbrdfX cubicbrdf_load_x(CubicbrdfX u)``:
    call it once per fragment, before a loop over lights, on the uniform
    struct. It returns the same values (``max(v, -FLT_MAX)`` is v for every
    finite v), but as per-fragment registers: llvmpipe otherwise re-fetches
    each uniform field in every iteration, which made the five-field
    combined lobe cost 1.6x pow instead of 0.36x (docs/performance.md).
    """
    order = [lobe.file for lobe in _LOBES]
    wanted = {SHADER_LOBES[k].file for k in keys}
    wanted |= {dep for f in wanted for dep in _FILE_REQUIRES.get(f, ())}
    files = sorted(wanted, key=order.index)
    parts = []
    for file in files:
        src = glsl_source(file)
        loads = "\n".join(_load_function(m.group(1), m.group(2)) for m in _STRUCT.finditer(src))
        parts.append(f"{src}\n{loads}")
    return "\n".join(parts)


_OPS = re.compile(r"^// ops: (?P<ops>[^(\n]*).*\nfloat (?P<fn>\w+)\(", re.M)


@cache
def _all_operation_counts() -> dict[str, dict[str, int]]:
    counts = {}
    for file in dict.fromkeys(lobe.file for lobe in _LOBES):
        for m in _OPS.finditer(glsl_source(file)):
            counts[m["fn"]] = {k: int(v) for k, v in (item.split("=") for item in m["ops"].split())}
    return counts


def operation_counts(method: str, **options: Any) -> dict[str, int]:
    """Per-evaluation operation counts of a lobe's shader function, as annotated in its GLSL file.

    Kinds: :data:`OPERATION_KINDS` (``transcendental`` counts each call of
    pow's log2/exp2, exp2, sqrt, asin, cos; a clamp of x is extra for all).

    Examples
    --------
    >>> operation_counts("exact")["transcendental"]
    2
    >>> operation_counts("combined")["fma"]
    3
    """
    return dict(_all_operation_counts()[shader_lobe(method, **options).function])
