"""Generate GLSL ES, HLSL and C from the package's GLSL lobe sources.

The lobe sources use a small, portable subset of GLSL (scalar float code,
structs, ``?:``, and the built-ins mapped below), so each dialect is a
token-level translation of the same text: one definition, several
languages. Tests compile every dialect and compare it with numpy.

=============  ===================  ================  ================
GLSL           GLSL ES 3.00         HLSL (SM 5)       C99
=============  ===================  ================  ================
clamp          clamp                clamp             cubicbrdf_clampf
max / min      max / min            max / min         fmaxf / fminf
pow, exp2      same                 same              powf, exp2f
sqrt, cos      same                 same              sqrtf, cosf
atan(y, x)     atan(y, x)           atan2(y, x)       atan2f(y, x)
vecN           vecN                 floatN            (not allowed)
1.0            1.0                  1.0               1.0f
struct S {};   same                 same              typedef struct S {} S;
=============  ===================  ================  ================
"""

from __future__ import annotations

import re

from .._checks import check_choice

__all__ = ["DIALECTS", "to_dialect"]

DIALECTS = ("glsl", "glsl-es", "hlsl", "c")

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


def to_dialect(source: str, dialect: str) -> str:
    """Translate lobe GLSL to ``dialect`` ("glsl", "glsl-es", "hlsl" or "c").

    Examples
    --------
    >>> to_dialect("float f(float x) { return pow(x, 2.0); }", "c")
    'float f(float x) { return powf(x, 2.0f); }'
    >>> to_dialect("float y = atan(a, b) + atan(c);", "hlsl")
    'float y = atan2(a, b) + atan(c);'
    """
    dialect = check_choice(dialect, DIALECTS, what="dialect")
    if dialect in ("glsl", "glsl-es"):
        return source
    if dialect == "hlsl":
        return _code_only(source, lambda code: _rename(_rename_two_argument_atan(code, "atan2"), _HLSL_NAMES))
    return _to_c(source)
