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
from typing import Any

import numpy as np

from .._checks import as_exponent
from ..lobes import ResolvedModel, registry, resolved_model
from ..lobes.model import ShaderSpec, model_key, resolve_path
from ..lobes.model import version as _registry_version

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
    support : str or None
        GLSL ``float support(struct c)``: the cosine below which the lobe is 0 (None: it never is).
    """

    key: str
    file: str
    function: str
    struct: str
    fields: tuple[str, ...]
    uniforms: Callable[..., dict[str, float]]
    support: str | None = None

    @property
    def load(self) -> str:
        """Name of the struct's register-load function, ``cubicbrdf_load_<piece>``."""
        return f"cubicbrdf_load_{struct_piece(self.struct)}"


def struct_piece(struct: str) -> str:
    """``CubicbrdfPowerK`` -> ``power_k``: the lower-case name used in generated function names."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", struct.removeprefix("Cubicbrdf")).lower()


def _f(v: Any) -> float:
    return float(np.asarray(v))


def _uniforms(spec: ShaderSpec) -> Callable[..., dict[str, float]]:
    return lambda n, **options: {k: _f(v) for k, v in spec.coefficients(n, **options)._asdict().items()}


class _ShaderTable(Mapping):
    """:data:`SHADER_LOBES`, derived from the model registry (rebuilt when a model is registered)."""

    def _table(self) -> dict[str, ShaderLobe]:
        if self.__dict__.get("_version") != _registry_version():
            table = {}
            for name, model in registry().items():
                for form, spec in model.shaders.items():
                    key = model_key(name, {"form": form})
                    table[key] = ShaderLobe(key, model.glsl, spec.function, spec.struct, spec.fields, _uniforms(spec),
                                            spec.support)
            self.__dict__.update(_cache=table, _version=_registry_version())
        return self.__dict__["_cache"]

    def __getitem__(self, key: str) -> ShaderLobe:
        return self._table()[key]

    def __iter__(self):
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())


SHADER_LOBES: Mapping[str, ShaderLobe] = _ShaderTable()
"""Every model and form in shader code, keyed ``model`` or ``model:form`` (derived from the registry)."""


def shader_lobe(method: str | ResolvedModel, **options: Any) -> ShaderLobe:
    """The :class:`ShaderLobe` of a method name and its options (``form``, ``k``), or of a resolved model.

    Examples
    --------
    >>> shader_lobe("combined").function
    'cubicbrdf_combined'
    >>> shader_lobe("cubic", form="monomial").struct
    'CubicbrdfCubicMonomial'
    """
    return SHADER_LOBES[resolved_model(method, options).key]


def shader_uniforms(method: str | ResolvedModel, n: Any, **options: Any) -> dict[str, float]:
    """Coefficient struct values of a lobe at exponent ``n``, computed in float64.

    Parameters
    ----------
    method : str or ResolvedModel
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
    choice = resolved_model(method, options)
    n = as_exponent(n)
    if n.ndim:
        raise TypeError(f"n must be a single number for shader uniforms, got an array of shape {n.shape}")
    lobe = SHADER_LOBES[choice.key]
    values = lobe.uniforms(n[()], **choice.options)
    return {field: values[field] for field in lobe.fields}


@cache
def _package_glsl(file: str) -> str:
    return resources.files(__package__).joinpath(f"{file}.glsl").read_text()


def glsl_source(file: str) -> str:
    """The text of one GLSL file: a stem of this package's (``"combined"`` -> combined.glsl) or a path."""
    path = resolve_path(file)
    return _package_glsl(file) if path is None else path.read_text()



def _file_requires() -> dict[str, tuple[str, ...]]:
    """GLSL files whose functions another file calls (combined.glsl uses the pieces'), from the models."""
    return {model.glsl: model.requires for model in registry().values() if model.requires}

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
    order = list(dict.fromkeys(model.glsl for model in registry().values()))
    requires = _file_requires()
    wanted = {SHADER_LOBES[k].file for k in keys}
    wanted |= {dep for f in wanted for dep in requires.get(f, ())}
    files = sorted(wanted, key=order.index)
    parts = []
    for file in files:
        src = glsl_source(file)
        loads = "\n".join(_load_function(m.group(1), m.group(2)) for m in _STRUCT.finditer(src))
        parts.append(f"{src}\n{loads}")
    return "\n".join(parts)


def _all_operation_counts() -> dict[str, dict[str, int]]:
    return _operation_counts_at(_registry_version())


@cache
def _operation_counts_at(version: int) -> dict[str, dict[str, int]]:
    """Counts of every registered shader function, from its library (computed once per registry version)."""
    from .op_count import count_operations

    counts = {}
    for key, lobe in SHADER_LOBES.items():
        found = count_operations(library_source([key]), lobe.function)
        counts[lobe.function] = {kind: found[kind] for kind in OPERATION_KINDS}
    return counts


def operation_counts(method: str, **options: Any) -> dict[str, int]:
    """Per-evaluation operation counts of a lobe's shader function, computed from its GLSL.

    Kinds: :data:`OPERATION_KINDS`, as :mod:`cubicbrdf.glsl.op_count` defines
    them (callees inlined, common subexpressions once, ``a * b + c`` an fma;
    ``transcendental`` counts each of pow's log2 and exp2, exp2, sqrt, atan,
    cos...); a clamp of x is extra for all.

    Examples
    --------
    >>> operation_counts("exact")["transcendental"]
    2
    >>> operation_counts("combined")["fma"]
    3
    """
    return dict(_all_operation_counts()[shader_lobe(method, **options).function])
