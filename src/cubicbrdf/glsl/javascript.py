"""Generate a JavaScript (ES module) translation of the package's GLSL lobe sources.

The same GLSL text that :mod:`cubicbrdf.glsl.translate` turns into GLSL ES,
HLSL and C is translated token by token into JavaScript, so a web page (the
explorer's plots and numbers, a three.js host computing uniforms) evaluates
exactly the shader formulas, in float64, and nothing is typed twice.

========================  ====================================================
GLSL                      JavaScript
========================  ====================================================
``struct S { float a; }``  a plain object ``{a}`` (a JSDoc ``@typedef``)
``float f(float x, S c)``  ``export function f(x, c)``
``float y = ...;``         ``let y = ...;`` (``S c;`` is ``let c = {};``)
``for (int i = 0; ...)``   ``for (let i = 0; ...)``
max, min, pow, exp, ...    ``Math.max``, ``Math.min``, ``Math.pow``, ``Math.exp``, ...
``atan(y, x)``             ``Math.atan2(y, x)``
clamp, mix, exp2, ...      small helpers ``glsl_clamp``, ... emitted once, only if used
``?:``, ``if``, ``return``   unchanged
========================  ====================================================

A GLSL construct outside this subset (vector types, ``out`` parameters, a
built-in without a mapping) is a ValueError naming it: a new model's source
either translates faithfully or not at all.

:func:`javascript_module` writes the module: every translated function, and
``MODELS``, the registry's models (each with an in-shader ``from_n``) with
their label, options, operation counts, reference, colour and
``evaluate(x, n[, options])`` = the lobe at cosine x for exponent n, its
coefficients computed by the translated ``from_n``; and ``DEFAULT_MODEL``
(:func:`default_model`: the recommended model in a module of every model).

Public objects: :func:`to_javascript`, :func:`javascript_module`, :func:`models_with_from_n`,
:func:`default_model`.
"""

from __future__ import annotations

import json
import re
from .._checks import normalise_name
from ..lobes import RECOMMENDED_METHOD, ResolvedModel, registry, resolved_model
from . import library_source, operation_counts
from .in_shader import from_n_call, from_n_library, from_n_operation_counts, from_n_options
from .translate import _code_only, _rename, _rename_two_argument_atan

__all__ = ["default_model", "javascript_module", "models_with_from_n", "to_javascript"]

_MATH = {name: f"Math.{name}" for name in
         ("max", "min", "pow", "exp", "log", "log2", "sqrt", "cos", "sin", "tan", "asin", "acos", "abs",
          "floor", "ceil", "sign")}
_HELPERS = {
    # GLSL's clamp(x, lo, hi) = min(max(x, lo), hi)
    "clamp": ("glsl_clamp", "const glsl_clamp = (x, lo, hi) => Math.min(Math.max(x, lo), hi);"),
    "mix": ("glsl_mix", "const glsl_mix = (a, b, t) => a * (1 - t) + b * t;"),
    "exp2": ("glsl_exp2", "const glsl_exp2 = (x) => Math.pow(2, x);"),
    "fract": ("glsl_fract", "const glsl_fract = (x) => x - Math.floor(x);"),
    "inversesqrt": ("glsl_inversesqrt", "const glsl_inversesqrt = (x) => 1 / Math.sqrt(x);"),
    "step": ("glsl_step", "const glsl_step = (edge, x) => (x < edge ? 0 : 1);"),
    "smoothstep": ("glsl_smoothstep", "const glsl_smoothstep = (a, b, x) => "
                   "{ const t = glsl_clamp((x - a) / (b - a), 0, 1); return t * t * (3 - 2 * t); };"),
}
_HELPER_DEPENDS = {"smoothstep": ("clamp",)}
_SCALARS = ("float", "int", "uint", "bool")
_KEYWORDS = {"if", "for", "while", "return", "function", "switch", "else", "do"}
_STRUCT = re.compile(r"^struct (\w+) \{(.*?)^\};", re.M | re.S)
_HEADER = re.compile(r"^(\w+) (\w+)\(([^)]*)\) \{", re.M)
_CALL = re.compile(r"(?<![\w.])([A-Za-z_]\w*)\s*\(")


def _typedef(match: re.Match) -> str:
    fields = re.findall(r"^\s*float (\w+);(?:\s*//\s*(.*))?$", match.group(2), re.M)
    lines = [f"/**\n * @typedef {{object}} {match.group(1)}"]
    lines += [f" * @property {{number}} {name}" + (f" {comment.strip()}" if comment else "") for name, comment in fields]
    return "\n".join(lines) + "\n */"


def _parameters(params: str, function: str) -> str:
    names = []
    for param in filter(None, (p.strip() for p in params.split(","))):
        words = [w for w in param.split() if w not in ("const", "in", "highp", "mediump", "lowp")]
        if words[0] in ("out", "inout"):
            raise ValueError(f"function {function!r}: {words[0]} parameters have no JavaScript translation")
        names.append(words[-1])
    return ", ".join(names)


def to_javascript(source: str) -> tuple[str, list[str]]:
    """Translate lobe GLSL (the scalar subset the dialects share) to JavaScript.

    Parameters
    ----------
    source : str
        GLSL function library text (structs, scalar functions; no ``#`` lines).

    Returns
    -------
    code : str
        The functions as ``export function``; structs become JSDoc typedefs.
    helpers : list of str
        The GLSL built-ins the code uses that need a helper (see :func:`javascript_module`).

    Raises
    ------
    ValueError
        For vector types, ``out`` parameters, integer variables other than ``for`` loop counters
        (JavaScript has no integer division), or a call of a GLSL built-in without a translation.

    Examples
    --------
    >>> code, helpers = to_javascript("float f(float x) { float y = clamp(x, 0.0, 1.0); return pow(y, 2.0); }")
    >>> code
    'export function f(x) { let y = glsl_clamp(x, 0.0, 1.0); return Math.pow(y, 2.0); }'
    >>> helpers
    ['clamp']
    """
    vector = re.search(r"\b([iu]?vec[234]|mat[234])\b", "\n".join(line.partition("//")[0] for line in source.split("\n")))
    if vector:
        raise ValueError(f"vector type {vector.group(1)!r} has no JavaScript translation; lobe code must be scalar")
    code_lines = "\n".join(line.partition("//")[0] for line in source.split("\n"))
    integer = re.search(r"(?<!for \()\b(?:u?int)\s+\w+", code_lines)
    if integer:  # JavaScript numbers are float64: 7 / 2 is 3.5, not GLSL's 3
        raise ValueError(f"{integer.group(0)!r}: integer variables other than loop counters have no faithful "
                         "JavaScript translation (integer division)")
    structs = [m.group(1) for m in _STRUCT.finditer(source)]
    types = "|".join((*_SCALARS, *structs))
    typedefs = [_typedef(m) for m in _STRUCT.finditer(source)]
    text = _STRUCT.sub(lambda m: f"@@typedef{structs.index(m.group(1))}@@", source)
    used: set[str] = set()

    def code(line: str) -> str:
        line = _HEADER.sub(lambda m: f"export function {m.group(2)}({_parameters(m.group(3), m.group(2))}) {{"
                           if m.group(1) in (*_SCALARS, "void", *structs) else m.group(0), line)
        line = re.sub(rf"\bconst\s+(?:{types})\s+(?=\w+\s*=)", "const ", line)
        # S c; (a struct filled field by field) -> an empty object; float y = ... -> let y = ...
        line = re.sub(rf"\b({'|'.join(structs) or '(?!)'})\s+(\w+)\s*;", r"let \2 = {};", line)
        line = re.sub(rf"\b(?:{types})\s+(?=[A-Za-z_]\w*\s*[=;,])", "let ", line)
        line = re.sub(r"\b(float|int)\s*\(", lambda m: "Number(" if m.group(1) == "float" else "Math.trunc(", line)
        line = _rename_two_argument_atan(line, "Math.atan2")
        used.update(name for name in _HELPERS if re.search(rf"(?<![\w.]){name}\s*\(", line))
        return _rename(line, {**_MATH, "atan": "Math.atan", **{k: v[0] for k, v in _HELPERS.items()}})

    text = _code_only(text, code)
    text = re.sub(r"@@typedef(\d+)@@", lambda m: typedefs[int(m.group(1))], text)
    defined = set(re.findall(r"export function (\w+)\(", text))
    helpers = {v[0] for v in _HELPERS.values()} | {"Number"}
    for line in text.split("\n"):
        for name in _CALL.findall("" if line.lstrip().startswith(("/**", "*")) else line.partition("//")[0]):
            if name not in _KEYWORDS and name not in defined and name not in helpers:
                raise ValueError(f"GLSL function {name!r} has no JavaScript translation (nor a definition here)")
    for name in list(used):
        used.update(_HELPER_DEPENDS.get(name, ()))
    return text, sorted(used, key=list(_HELPERS).index)


def _colour_hex(colour: str) -> str:
    from .._colours import to_hex  # matplotlib's names, without matplotlib

    return to_hex(colour)


def models_with_from_n(model: str = "all", what: str = "the JavaScript module") -> list[str]:
    """Registry names (in order) of the models with an in-shader from_n: all of them for ``"all"``, else
    ``model`` and the reference (``exact``); a model without one is a ValueError naming ``what`` needs it.

    Examples
    --------
    >>> models_with_from_n("rational4")
    ['exact', 'rational4']
    """
    return [choice.name for choice in resolved_with_from_n(model, what)]


def resolved_with_from_n(model: str, what: str = "the JavaScript module") -> list[ResolvedModel]:
    """:func:`models_with_from_n`, each model resolved (its default form and options)."""
    with_from_n = [ResolvedModel.of(m) for m in registry().values() if m.shader().from_n]
    if normalise_name(model, "model") == "all":
        return with_from_n
    name = resolved_model(model, forms=False).name
    if name not in [choice.name for choice in with_from_n]:
        raise ValueError(f"model {name!r} has no in-shader from_n function, which {what} needs "
                         "(models with one: " + ", ".join(choice.name for choice in with_from_n) + ")")
    return [choice for choice in with_from_n if choice.name == name or "reference" in choice.model.tags]


def default_model(model: str = "all") -> str:
    """The model an ES module made for ``model`` uses when none is asked for (its ``DEFAULT_MODEL``).

    For ``"all"`` the registry's recommended model (:data:`cubicbrdf.RECOMMENDED_METHOD`), else the
    one model the module was made for; the JavaScript module and the three.js patch both read it here.

    Examples
    --------
    >>> from cubicbrdf import RECOMMENDED_METHOD
    >>> default_model() == RECOMMENDED_METHOD
    True
    >>> default_model("rational4")
    'rational4'
    """
    return default_among(model, models_with_from_n(model))


def default_among(model: str, names: list[str]) -> str:
    """:func:`default_model`, ``names`` the models of the module (:func:`models_with_from_n`)."""
    if normalise_name(model, "model") == "all":
        return RECOMMENDED_METHOD if RECOMMENDED_METHOD in names else names[0]
    # names holds the model (a bare name, checked) and the reference
    return next((name for name in names if normalise_name(name, "model") == normalise_name(model, "model")), names[0])


def _from_n_ops(choice: ResolvedModel) -> dict[str, int] | None:
    """The counts of one call of the model's from_n (:func:`from_n_operation_counts`, computed from its GLSL);
    None where they cannot be counted (a from_n that is not straight-line code of the counted subset)."""
    try:
        return from_n_operation_counts(choice)
    except ValueError:
        return None


def _model_entry(choice: ResolvedModel) -> str:
    name, model, spec = choice.name, choice.model, choice.shader
    free = from_n_options(choice)
    call = from_n_call(choice)  # cubicbrdf_power_k_from_n(n, k): free options are variables of their name
    defaults = json.dumps(free)
    unpack = f"const {{{', '.join(free)}}} = " if free else ""
    check = f"checkExponent(n); {unpack}checkOptions({json.dumps(name)}, options, {defaults});"
    fields = {
        "name": json.dumps(name),
        "label": json.dumps(model.label),
        "reference": json.dumps(model.reference),
        "colour": json.dumps(_colour_hex(model.colour())),
        "tags": f"Object.freeze({json.dumps(sorted(model.tags))})",
        "options": f"Object.freeze({defaults})",
        "fixed": f"Object.freeze({json.dumps({k: float(v) for k, v in model.fixed.items()})})",
        "function": json.dumps(spec.function),
        "fromN": json.dumps(spec.from_n),
        "struct": json.dumps(spec.struct),
        "fields": f"Object.freeze({json.dumps(list(spec.fields))})",
        "ops": f"Object.freeze({json.dumps(operation_counts(choice))})",
        "fromNOps": f"Object.freeze({json.dumps(_from_n_ops(choice))})" if _from_n_ops(choice) else "null",
        "coefficients": f"(n, options = {{}}) => {{ {check} return {call}; }}",
        "evaluate": f"(x, n, options = {{}}) => {{ {check} return {spec.function}(x, {call}); }}",
    }
    body = "".join(f"    {k}: {v},\n" for k, v in fields.items())
    return f"  {name}: Object.freeze({{\n{body}  }})"


_RUNTIME = """\
function checkExponent(n) {
  if (typeof n !== "number" || !Number.isFinite(n) || !(n >= 1)) {
    throw new RangeError(`n must be a finite real number >= 1, got ${String(n)}`);
  }
}

function checkOptions(model, options, defaults) {
  if (options === null || typeof options !== "object") {
    throw new TypeError(`model '${model}': options must be an object, got ${String(options)}`);
  }
  for (const key of Object.keys(options)) {
    if (!Object.hasOwn(defaults, key)) {  // own keys only: 'toString' is no option
      const valid = Object.keys(defaults).map((k) => `'${k}'`).join(", ") || "none";
      throw new TypeError(`model '${model}': unknown option '${key}' (options: ${valid})`);
    }
    // the free options are exponents (power_k's k), >= 1 as in Python and the three.js patch
    if (typeof options[key] !== "number" || !Number.isFinite(options[key]) || !(options[key] >= 1)) {
      throw new RangeError(`model '${model}': option '${key}' must be a finite number >= 1, got ${String(options[key])}`);
    }
  }
  return { ...defaults, ...options };
}
"""


def javascript_module(model: str = "all") -> str:
    r"""An ES module with the lobe functions, their ``from_n`` and ``MODELS``, translated from the GLSL.

    Every GLSL function of the models' files (and of the ``from_n`` functions
    they need) becomes an exported JavaScript function of the same name and
    arguments (structs are plain objects). ``MODELS`` maps each registry model
    with an in-shader ``from_n`` (registry order) to a frozen object::

        {name, label, reference, colour, tags, options, fixed, function, fromN, struct, fields, ops,
         fromNOps, coefficients(n, options), evaluate(x, n, options)}

    ``evaluate(x, n)`` is :math:`f(x)` with the coefficients of
    ``coefficients(n)`` = the translated ``from_n``; ``options`` holds the
    free options (``power_k``'s ``k``), ``ops`` the operation counts of
    :func:`cubicbrdf.glsl.operation_counts` (one lobe evaluation) and ``fromNOps``
    those of :func:`cubicbrdf.glsl.in_shader.from_n_operation_counts` (one ``from_n``
    call, once per fragment; null where from_n.glsl does not define it). ``n`` must be finite and >= 1
    (RangeError otherwise); unknown options are a TypeError. JavaScript
    numbers are float64, so the values are the GLSL formulas in float64.

    Parameters
    ----------
    model : str
        ``"all"`` (default), or one model: the module then holds that model
        and the reference (``exact``).

    Returns
    -------
    str
        The module text (``import`` it, or ``<script type="module">``).

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (the paper's lobes); see each
    model's ``reference``.

    Examples
    --------
    >>> src = javascript_module("combined")
    >>> "export function cubicbrdf_combined(x, c) {" in src
    True
    >>> "export function cubicbrdf_combined_from_n(n) {" in src
    True
    >>> "export const MODELS" in src and "  exact: Object.freeze(" in src
    True
    """
    chosen = resolved_with_from_n(model)
    names = [choice.name for choice in chosen]
    keys = list(names)  # the models' stable forms (their files carry the other forms too)
    library = library_source(keys)
    from_n = from_n_library([from_n_call(choice) for choice in chosen])
    code, helpers = to_javascript(library + "\n" + from_n)
    helper_lines = "\n".join(_HELPERS[h][1] for h in helpers)
    entries = ",\n".join(_model_entry(choice) for choice in chosen)
    return (
        f"// cubicbrdf lobe library (JavaScript ES module): {', '.join(names)}.\n"
        "// Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43, and peers.\n"
        "// Generated by cubicbrdf (cubicbrdf.glsl.javascript) from the same GLSL sources as every shader\n"
        "// export; do not edit. Numbers are float64: the shader formulas, without float32 rounding.\n\n"
        "// GLSL built-ins without a Math equivalent\n"
        f"{helper_lines}\n\n{_RUNTIME}\n{code}\n\n"
        "/** The models, in registry order: label, options, operation counts, evaluate(x, n[, options]). */\n"
        f"export const MODELS = Object.freeze({{\n{entries},\n}});\n\n"
        "/** The model to use when none is chosen: the recommended one (or the one this module was made for). */\n"
        f"export const DEFAULT_MODEL = {json.dumps(default_among(model, names))};\n"
    )

