"""cubicbrdf: fast specular highlights with known error.

Implements the cubic / rational approximation of the Blinn-Phong lobe by
Romanyuk, Snihur, Romanyuk, Koval and Zavalniuk (2023), its peers (exact
Phong / Blinn-Phong, Schlick, power-k, spherical Gaussian), their
coefficients and tables, and the illumination model they plug into.

Public objects
--------------
- :func:`lobe`, :func:`lobe_derivative`, :data:`LOBE_METHODS`
- :func:`recommended_method` (which model on a GPU, a CPU, a software rasteriser, by measured cost)
- :func:`cubic_coefficients`, :func:`cubic_stable_coefficients`,
  :func:`tail_coefficients`, :func:`tail_stable_coefficients`,
  :func:`split_point`, :func:`split_gap`
- :func:`coefficient_table`, :func:`table_row`
- :func:`shade`, :func:`half_vector`, :func:`mirror_direction`,
  :func:`blinn_cosine`, :func:`phong_cosine`
- :func:`exponent_from_roughness`, :func:`roughness_from_exponent`
  (:mod:`cubicbrdf.conventions`: n from roughness and gloss maps)
- :func:`normalization`, :func:`brdf`, :func:`sample_half_vector`
  (:mod:`cubicbrdf.physical`: every lobe as a normalised microfacet
  distribution, a BRDF and an importance sampler; docs/physically-based.md)

References
----------
O. N. Romanyuk, A. V. Snihur, O. V. Romanyuk, L. G. Koval, Ye. K. Zavalniuk,
"Approximation of the distribution function of the reflectiveness of the
surface by the third-degree polynom", Optoelectronic Information-Power
Technologies 46(2):37-43, 2023, doi:10.31649/1681-7893-2023-46-2-37-43.

Examples
--------
>>> import cubicbrdf
>>> float(cubicbrdf.lobe(1.0, 25))
1.0
>>> {"exact", "combined", "rational4"} <= set(cubicbrdf.LOBE_METHODS)
True
"""

from __future__ import annotations

import importlib

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (20 ms): type checkers take this spelling too

# Public names and the submodule each comes from. They are imported on first use (PEP 562), so that
# `import cubicbrdf` (and the command line, which must handle Ctrl-C and SIGTERM from its first
# moment) does not pay for numpy and the registry before it needs them.
_PUBLIC = {
    "cubic_coefficients": ".coefficients", "cubic_stable_coefficients": ".coefficients",
    "rational4_coefficients": ".coefficients", "split_gap": ".coefficients", "split_point": ".coefficients",
    "tail_coefficients": ".coefficients", "tail_stable_coefficients": ".coefficients",
    "exponent_from_roughness": ".conventions", "roughness_from_exponent": ".conventions",
    "blinn_cosine": ".geometry", "half_vector": ".geometry", "mirror_direction": ".geometry",
    "phong_cosine": ".geometry",
    **{name: ".lobes" for name in (
        "LOBE_METHODS", "RECOMMENDED_METHOD", "LobeModel", "combined_lobe", "models_tagged", "parse_model_name",
        "register_model", "shader_spec", "cubic_lobe", "exact_lobe", "lobe", "lobe_derivative", "power_k_lobe",
        "rational4_lobe", "schlick_lobe", "sg_lobe", "tail_lobe")},
    "poly8_lobe": ".lobes.poly8", "poly8_support": ".lobes.poly8",
    "brdf": ".physical", "normalization": ".physical", "sample_half_vector": ".physical",
    "recommended_method": ".recommend",
    "shade": ".shading",
    "coefficient_table": ".tables", "table_row": ".tables",
}

if TYPE_CHECKING:  # what type checkers and editors see: the eager imports
    from .coefficients import (cubic_coefficients, cubic_stable_coefficients, rational4_coefficients, split_gap,
                               split_point, tail_coefficients, tail_stable_coefficients)
    from .conventions import exponent_from_roughness, roughness_from_exponent
    from .geometry import blinn_cosine, half_vector, mirror_direction, phong_cosine
    from .lobes import (LOBE_METHODS, RECOMMENDED_METHOD, LobeModel, combined_lobe, cubic_lobe, exact_lobe, lobe,
                        lobe_derivative, models_tagged, parse_model_name, power_k_lobe, rational4_lobe,
                        register_model, schlick_lobe, sg_lobe, shader_spec, tail_lobe)
    from .lobes.poly8 import poly8_lobe, poly8_support
    from .physical import brdf, normalization, sample_half_vector
    from .recommend import recommended_method
    from .shading import shade
    from .tables import coefficient_table, table_row

    __version__: str


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("cubicbrdf")
    except PackageNotFoundError:  # running from a source tree without installation
        return "0.0.0+unknown"


def __getattr__(name: str) -> object:
    if name == "__version__":
        value = _version()
    elif name in _PUBLIC:
        value = getattr(importlib.import_module(_PUBLIC[name], __name__), name)
    else:  # a submodule (cubicbrdf.render, ...): as after `import cubicbrdf.render`
        try:
            value = importlib.import_module(f".{name}", __name__)
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    globals()[name] = value  # once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "LOBE_METHODS",
    "RECOMMENDED_METHOD",
    "LobeModel",
    "__version__",
    "blinn_cosine",
    "brdf",
    "coefficient_table",
    "combined_lobe",
    "cubic_coefficients",
    "cubic_lobe",
    "cubic_stable_coefficients",
    "exact_lobe",
    "exponent_from_roughness",
    "half_vector",
    "lobe",
    "lobe_derivative",
    "mirror_direction",
    "models_tagged",
    "normalization",
    "parse_model_name",
    "phong_cosine",
    "poly8_lobe",
    "poly8_support",
    "power_k_lobe",
    "rational4_coefficients",
    "rational4_lobe",
    "recommended_method",
    "register_model",
    "roughness_from_exponent",
    "sample_half_vector",
    "schlick_lobe",
    "sg_lobe",
    "shade",
    "shader_spec",
    "split_gap",
    "split_point",
    "table_row",
    "tail_coefficients",
    "tail_lobe",
    "tail_stable_coefficients",
]
