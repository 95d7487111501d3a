"""Generate GLSL ES, HLSL, C and CUDA from the package's GLSL lobe sources.

The lobe sources use a small, portable subset of GLSL (scalar float code,
structs, ``?:``, and the built-ins mapped below), so each dialect is a
token-level translation of the same text: one definition, several
languages. Tests compile every dialect and compare it with numpy.

=============  ===================  ================  ========================  ==============================
GLSL           GLSL ES 3.00         HLSL (SM 5)       C99                       CUDA / C++
=============  ===================  ================  ========================  ==============================
clamp          clamp                clamp             cubicbrdf_clampf          as C
mix            mix                  lerp              (not allowed)             (not allowed)
max / min      max / min            max / min         fmaxf / fminf             as C
pow, exp2      same                 same              powf, exp2f               as C
sqrt, cos      same                 same              sqrtf, cosf               as C
atan(y, x)     atan(y, x)           atan2(y, x)       atan2f(y, x)              as C
vecN           vecN                 floatN            (not allowed)             (not allowed)
1.0            1.0                  1.0               1.0f                      1.0f
struct S {};   same                 same              typedef struct S {} S;    as C
float f(...)   same                 same              static inline float f     static inline CUBICBRDF_HD float f
=============  ===================  ================  ========================  ==============================

The CUDA dialect is the C translation with one more qualifier on every
function: ``CUBICBRDF_HD``, which the CUDA header
(:mod:`cubicbrdf.glsl.cuda`) defines as ``__host__ __device__`` under nvcc
and NVRTC and as nothing elsewhere, so the same text is device code, host
code and plain C++. CUDA's device maths library has every C function above
under the same name.

WGSL (WebGPU) is not a token mapping of GLSL (``fn f(x: f32) -> f32``,
``let``/``var``, immutable parameters, ``select`` for ``?:``): its dialect
``"wgsl"`` parses the same text and writes each statement again
(:mod:`cubicbrdf.glsl.wgsl`).
"""

from __future__ import annotations

import re

from .._checks import check_choice

__all__ = ["CUDA_QUALIFIER", "DIALECTS", "c_to_cuda", "to_dialect"]

DIALECTS = ("glsl", "glsl-es", "hlsl", "c", "cuda", "wgsl")
CUDA_QUALIFIER = "CUBICBRDF_HD"
"""The macro the CUDA dialect puts on each function (``__host__ __device__`` under CUDA, empty elsewhere)."""

_HLSL_NAMES = {"vec2": "float2", "vec3": "float3", "vec4": "float4", "mix": "lerp", "fract": "frac",
               "inversesqrt": "rsqrt"}
_C_NAMES = {"clamp": "cubicbrdf_clampf", "max": "fmaxf", "min": "fminf", "pow": "powf", "exp2": "exp2f",
            "exp": "expf", "log2": "log2f", "sqrt": "sqrtf", "cos": "cosf", "sin": "sinf", "asin": "asinf",
            "acos": "acosf"}
_FLOAT = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)(?![\w.])")
_IDENT = re.compile(r"\b[A-Za-z_]\w*\b")


def _rename_two_argument_atan(src: str, name: str) -> str:
    """Rename ``atan(y, x)`` calls (a top-level comma inside the parentheses) to ``name``."""
    out, i = [], 0
    for m in re.finditer(r"\batan\s*\(", src):
        if m.start() < i:
            continue
        depth, j, comma = 1, m.end(), False
        while depth:
            ch = src[j]
            depth += (ch == "(") - (ch == ")")
            comma |= ch == "," and depth == 1
            j += 1
        out.append(src[i:m.start()])
        out.append(f"{name}(" if comma else "atan(")
        i = m.end()
    out.append(src[i:])
    return "".join(out)


def _rename(src: str, names: dict[str, str]) -> str:
    return _IDENT.sub(lambda m: names.get(m.group(0), m.group(0)), src)


def _code_only(src: str, fn) -> str:
    """Apply ``fn`` to the code of each line, leaving ``//`` comments as they are."""
    out = []
    for line in src.split("\n"):
        code, sep, comment = line.partition("//")
        out.append(fn(code) + sep + comment)
    return "\n".join(out)


def _c_code(code: str) -> str:
    code = _rename_two_argument_atan(code, "atan2f")
    code = _rename(code, {**_C_NAMES, "atan": "atanf"})
    return _FLOAT.sub(lambda m: m.group(1) + "f", code)


def _to_c(src: str) -> str:
    if re.search(r"\bvec[234]\b", src):
        raise ValueError("vector types cannot be translated to C; lobe code must be scalar")
    src = _code_only(src, _c_code)
    src = re.sub(r"^struct (\w+) \{(.*?)^\};", r"typedef struct \1 {\2} \1;", src, flags=re.M | re.S)
    return re.sub(r"^(float|int|Cubicbrdf\w+) (cubicbrdf_\w+\()", r"static inline \1 \2", src, flags=re.M)


def c_to_cuda(c_source: str) -> str:
    """The CUDA dialect of C translated by :func:`to_dialect`: ``CUBICBRDF_HD`` on each ``static inline`` function.

    Examples
    --------
    >>> c_to_cuda("static inline float cubicbrdf_f(float x) { return x; }")
    'static inline CUBICBRDF_HD float cubicbrdf_f(float x) { return x; }'
    >>> to_dialect("float f(float x) { return x > 0.5 ? x : 0.0; }", "wgsl")
    'fn f(x: f32) -> f32 { return select(0.0, x, x > 0.5); }'
    """
    return re.sub(r"^static inline ", f"static inline {CUDA_QUALIFIER} ", c_source, flags=re.M)


def to_dialect(source: str, dialect: str) -> str:
    """Translate lobe GLSL to ``dialect`` ("glsl", "glsl-es", "hlsl", "c", "cuda" or "wgsl").

    Examples
    --------
    >>> to_dialect("float f(float x) { return pow(x, 2.0); }", "c")
    'float f(float x) { return powf(x, 2.0f); }'
    >>> to_dialect("float y = atan(a, b) + atan(c);", "hlsl")
    'float y = atan2(a, b) + atan(c);'
    >>> to_dialect("float cubicbrdf_f(float x) { return x; }", "cuda")
    'static inline CUBICBRDF_HD float cubicbrdf_f(float x) { return x; }'
    >>> to_dialect("float f(float x) { return x > 0.5 ? x : 0.0; }", "wgsl")
    'fn f(x: f32) -> f32 { return select(0.0, x, x > 0.5); }'
    """
    dialect = check_choice(dialect, DIALECTS, what="dialect")
    if dialect in ("glsl", "glsl-es"):
        return source
    if dialect == "hlsl":
        return _code_only(source, lambda code: _rename(_rename_two_argument_atan(code, "atan2"), _HLSL_NAMES))
    if dialect == "cuda":
        return c_to_cuda(_to_c(source))
    if dialect == "wgsl":
        from .wgsl import to_wgsl

        return to_wgsl(source)
    return _to_c(source)
