"""Translate the package's GLSL subset to WGSL (WebGPU's shading language), statement by statement.

WGSL is not a renaming of GLSL: functions are ``fn f(x: f32) -> f32``,
locals are ``let`` or ``var`` with the type after the name, parameters are
immutable, ``?:`` does not exist and ``if``/``for`` bodies need braces. So,
unlike the other dialects of :mod:`cubicbrdf.glsl.translate`, the source is
tokenised and parsed (a small recursive-descent parser of the subset the
lobe, ``from_n``, conventions and illumination files use), and every
statement is written again in WGSL, keeping the source's comments and line
layout.

=============================  ================================================
GLSL                           WGSL
=============================  ================================================
``struct S { float a; };``     ``struct S { a: f32, }``
``float f(float x, S c) {``    ``fn f(x: f32, c: S) -> f32 {``
a parameter assigned to        renamed ``x_in``; ``var x: f32 = x_in;`` first
``float y = e;``               ``let y: f32 = e;`` (``var`` if assigned later)
``S c;``                       ``var c: S;`` (zero-initialised, then filled)
``c ? a : b``                  ``select(b, a, c)`` (both sides evaluated: the subset has no side effects)
``if (c) s;``                  ``if (c) { s; }``
``for (int i = 0; i < k; ++i)`` ``for (var i: i32 = 0; i < k; i++)``
float, int, vec3               f32, i32, vec3f
atan(y, x), inversesqrt        atan2(y, x), inverseSqrt
=============================  ================================================

Other built-ins (clamp, max, min, pow, exp2, sqrt, cos, mix, dot, length,
...) have the same name and meaning in WGSL. A literal beyond float32's
range that rounds to its largest value (``-3.4028235e38``) is written as
that value (WGSL refuses to round it). Anything outside the subset (``out``
parameters, arrays, mixing ``&&`` and ``||`` without parentheses, which
WGSL forbids, a call of an unknown function, a WGSL keyword as a name) is a
ValueError naming it: a source either translates faithfully or not at all.

Public objects: :func:`to_wgsl`.

References
----------
W3C, WebGPU Shading Language (WGSL), https://www.w3.org/TR/WGSL/.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

__all__ = ["to_wgsl"]

_TYPES = {"float": "f32", "int": "i32", "uint": "u32", "bool": "bool",
          "vec2": "vec2f", "vec3": "vec3f", "vec4": "vec4f", "ivec2": "vec2i", "ivec3": "vec3i", "ivec4": "vec4i"}
_RENAMED = {"inversesqrt": "inverseSqrt"}
_SAME = {"abs", "acos", "asin", "atan", "ceil", "clamp", "cos", "cross", "degrees", "distance", "dot", "exp",
         "exp2", "floor", "fract", "length", "log", "log2", "max", "min", "mix", "normalize", "pow", "radians",
         "reflect", "refract", "sign", "sin", "smoothstep", "sqrt", "step", "tan"}
# WGSL keywords and the reserved words a GLSL name could plausibly be (a name among them would not compile)
_WGSL_WORDS = {"alias", "break", "case", "const", "const_assert", "continue", "continuing", "default", "diagnostic",
               "discard", "else", "enable", "false", "fn", "for", "if", "let", "loop", "override", "requires",
               "return", "struct", "switch", "true", "var", "while", "array", "atomic", "ptr", "sampler", "f16",
               "f32", "i32", "u32", "mat2x2", "mat3x3", "mat4x4", "vec2", "vec3", "vec4", "texture_2d", "common",
               "filter", "final", "from", "get", "impl", "match", "meta", "mod", "module", "move", "mut", "of",
               "pass", "patch", "ref", "self", "set", "shared", "target", "this", "type", "unless", "use", "where",
               "with", "yield", "select", "bitcast", "atan2", "inverseSqrt", "fma", "saturate"}
_ASSIGN = {"=", "+=", "-=", "*=", "/=", "%="}
_BINARY = {"+", "-", "*", "/", "%", "<", ">", "<=", ">=", "==", "!=", "&&", "||", "&", "|", "^", "<<", ">>"}
_TOKEN = re.compile(r"""
    (?P<trivia>(?:\s+|//[^\n]*|/\*.*?\*/)+)
  | (?P<number>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?[fF]?)
  | (?P<ident>[A-Za-z_]\w*)
  | (?P<op>\+\+|--|<<|>>|[-+*/%<>=!]=|&&|\|\||[-+*/%<>=!?:;,.(){}\[\]&|^~])
""", re.X | re.S)
_F32_MAX = float(np.finfo(np.float32).max)


@dataclass
class _Token:
    kind: str
    text: str
    pre: str  # the whitespace and comments before it, kept in the output


def _tokens(source: str) -> list[_Token]:
    out, pre, i = [], "", 0
    while i < len(source):
        m = _TOKEN.match(source, i)
        if m is None:
            raise ValueError(f"GLSL text {source[i:i + 20]!r} has no WGSL translation")
        if m.lastgroup == "trivia":
            pre += m.group(0)
        else:
            if m.group(0).startswith("#"):
                raise ValueError("preprocessor lines have no WGSL translation")
            out.append(_Token(m.lastgroup, m.group(0), pre))
            pre = ""
        i = m.end()
    out.append(_Token("end", "", pre))
    return out


def _literal(text: str) -> str:
    """A GLSL float literal in WGSL: unchanged, unless it is beyond float32's range but rounds to its maximum."""
    text = text.rstrip("fF")
    if re.fullmatch(r"\d+", text):
        return text
    value = float(text)
    if abs(value) > _F32_MAX and np.isfinite(np.float32(value)):
        return repr(float(np.float32(value)))
    return text


def _check_name(name: str) -> str:
    if name in _WGSL_WORDS or name.startswith("__"):
        raise ValueError(f"name {name!r} is a WGSL keyword or reserved word; rename it in the GLSL source")
    return name


class _Translator:
    def __init__(self, source: str, elsewhere: tuple[str, ...] = ()) -> None:
        self.tokens = _tokens(source)
        self.i = 0
        self.defined: set[str] = set(elsewhere)
        self.elsewhere = set(elsewhere)
        self.structs: set[str] = set(re.findall(r"\bstruct\s+(\w+)", source))
        self.called: dict[str, None] = {}

    # ------------------------------------------------------------------ token helpers
    def peek(self, k: int = 0) -> _Token:
        return self.tokens[min(self.i + k, len(self.tokens) - 1)]

    def take(self, expected: str | None = None) -> _Token:
        token = self.peek()
        if expected is not None and token.text != expected:
            raise ValueError(f"expected {expected!r} but found {token.text!r} (GLSL outside the WGSL subset)")
        self.i += 1
        return token

    def type_name(self, token: _Token) -> str:
        if token.text in _TYPES:
            return _TYPES[token.text]
        if token.kind == "ident" and token.text in self.structs | self.elsewhere:
            return token.text
        raise ValueError(f"type {token.text!r} has no WGSL translation (nor a struct definition here)")

    # ------------------------------------------------------------------ top level
    def translate(self) -> str:
        out = []
        while self.peek().kind != "end":
            token = self.peek()
            if token.text == "struct":
                out.append(self.struct())
            elif token.text == "const":
                raise ValueError("global constants have no WGSL translation in this subset")
            elif token.kind == "ident" and self.peek(2).text == "(":
                out.append(self.function())
            else:
                raise ValueError(f"{token.text!r} at the top level has no WGSL translation (structs and functions only)")
        out.append(self.peek().pre)
        unknown = [name for name in self.called if name not in self.defined and name not in self.structs]
        if unknown:
            raise ValueError(f"GLSL function {unknown[0]!r} has no WGSL translation (nor a definition here)")
        return "".join(out)

    def struct(self) -> str:
        head = self.take("struct")
        name = self.take()
        self.structs.add(name.text)
        out = [f"{head.pre}struct {_check_name(name.text)} {{"]
        self.take("{")
        while self.peek().text != "}":
            ftype = self.take()
            fname = self.take()
            if self.peek().text == "[":
                raise ValueError(f"array field {fname.text!r} has no WGSL translation in this subset")
            semi = self.take(";")
            out.append(f"{ftype.pre}{_check_name(fname.text)}: {self.type_name(ftype)},{semi.pre}")
        close = self.take("}")
        out.append(f"{close.pre}}}")
        self.take(";")
        return "".join(out)

    def function(self) -> str:
        rtype, name = self.take(), self.take()
        self.take("(")
        params = []
        while self.peek().text != ")":
            words = []
            while self.peek().text not in (",", ")"):
                words.append(self.take())
            if self.peek().text == ",":
                self.take(",")
            words = [w for w in words if w.text not in ("const", "in", "highp", "mediump", "lowp")]
            if words and words[0].text in ("out", "inout"):
                raise ValueError(f"function {name.text!r}: {words[0].text} parameters have no WGSL translation")
            params.append((self.type_name(words[0]), _check_name(words[-1].text)))
        self.take(")")
        body_start = self.i
        assigned = self._assigned_names(body_start)
        self.defined.add(name.text)
        signature = ", ".join(f"{p}_in: {t}" if p in assigned else f"{p}: {t}" for t, p in params)
        ret = "" if rtype.text == "void" else f" -> {self.type_name(rtype)}"
        brace = self.take("{")
        first = self.peek().pre
        indent = first.rsplit("\n", 1)[-1] if "\n" in first else " "
        copies = "".join(f"\n{indent}var {p}: {t} = {p}_in;" for t, p in params if p in assigned)
        out = [f"{rtype.pre}fn {_check_name(name.text)}({signature}){ret}{brace.pre}{{{copies}"]
        self.mutated = assigned
        while self.peek().text != "}":
            out.append(self.statement())
        close = self.take("}")
        out.append(f"{close.pre}}}")
        return "".join(out)

    def _assigned_names(self, start: int) -> set[str]:
        """Names assigned anywhere in the function body from ``start`` (``x = ...``, ``x += ...``, ``x++``, ``c.f = ...``)."""
        names, depth, j = set(), 0, start
        while True:
            t = self.tokens[j]
            depth += (t.text == "{") - (t.text == "}")
            if t.kind == "end" or (t.text == "}" and depth == 0):
                return names
            nxt = self.tokens[j + 1]
            prev = self.tokens[j - 1]
            # (an identifier after a type or another name is a declaration, not an assignment)
            if t.kind == "ident" and prev.text != "." and prev.kind != "ident" and (nxt.text in _ASSIGN or nxt.text in ("++", "--", ".")):
                if nxt.text == ".":  # a field assignment c.f = ... makes c mutable
                    k = j + 1
                    while self.tokens[k].text == "." and self.tokens[k + 1].kind == "ident":
                        k += 2
                    if self.tokens[k].text in _ASSIGN:
                        names.add(t.text)
                else:
                    names.add(t.text)
            if t.text in ("++", "--") and nxt.kind == "ident":
                names.add(nxt.text)
            j += 1

    # ------------------------------------------------------------------ statements
    def _is_declaration(self) -> bool:
        a, b = self.peek(), self.peek(1)
        if a.text == "const":
            return True
        return (a.text in _TYPES or a.kind == "ident") and b.kind == "ident" and a.text not in ("return", "else")

    def body(self, owner: _Token) -> str:
        """An ``if``/``for`` body: a block as it is, a single statement inside braces."""
        if self.peek().text == "{":
            return self.statement()
        indent = owner.pre.rsplit("\n", 1)[-1] if "\n" in owner.pre else ""
        return f" {{{self.statement()}\n{indent}}}"

    def statement(self) -> str:
        token = self.peek()
        if token.text == "{":
            self.take()
            out = [f"{token.pre}{{"]
            while self.peek().text != "}":
                out.append(self.statement())
            close = self.take("}")
            return "".join(out) + f"{close.pre}}}"
        if token.text == "return":
            self.take()
            if self.peek().text == ";":
                return f"{token.pre}return{self.take(';').pre};"
            value = self.expression()
            return f"{token.pre}return{value}{self.take(';').pre};"
        if token.text == "if":
            self.take()
            paren = self.take("(")
            cond = self.expression()
            close = self.take(")")
            out = f"{token.pre}if{paren.pre}({cond}{close.pre}){self.body(token)}"
            if self.peek().text == "else":
                other = self.take()
                rest = self.statement() if self.peek().text == "if" else self.body(token)
                out += f"{other.pre}else{rest}"
            return out
        if token.text == "for":
            self.take()
            paren = self.take("(")
            init = self.simple(";")
            semi = self.take(";")
            cond = self.expression()
            semi2 = self.take(";")
            update = self.simple(")")
            close = self.take(")")
            return f"{token.pre}for{paren.pre}({init.lstrip()}{semi.pre};{cond}{semi2.pre};{update}{close.pre}){self.body(token)}"
        if token.text in ("break", "continue", "discard"):
            self.take()
            return f"{token.pre}{token.text}{self.take(';').pre};"
        text = self.simple(";")
        return f"{text}{self.take(';').pre};"

    def simple(self, end: str) -> str:
        """A declaration, assignment or increment, up to (not including) ``end``."""
        token = self.peek()
        if self._is_declaration():
            const = self.take() if token.text == "const" else None
            dtype = self.take()
            name = self.take()
            if self.peek().text == "[":
                raise ValueError(f"array variable {name.text!r} has no WGSL translation in this subset")
            wtype = self.type_name(dtype)
            pre = (const or dtype).pre
            _check_name(name.text)
            several = ValueError(f"declarations of several variables in one statement ({name.text!r}, ...) "
                                 "have no WGSL translation in this subset")
            if self.peek().text == ",":
                raise several
            if self.peek().text != "=":
                return f"{pre}var {name.text}: {wtype}"
            eq = self.take("=")
            value = self.expression()
            if self.peek().text == ",":
                raise several
            keyword = "var" if name.text in self.mutated else "let"
            return f"{pre}{keyword} {name.text}: {wtype}{eq.pre}={value}"
        if token.text in ("++", "--"):  # ++i -> i++ (WGSL has increments as statements only)
            self.take()
            target = self.postfix()
            return f"{token.pre}{target.lstrip()}{token.text}"
        target = self.postfix()
        op = self.peek()
        if op.text in ("++", "--"):
            self.take()
            return f"{target}{op.pre}{op.text}"
        if op.text not in _ASSIGN:
            if end == ";" and target.lstrip().split("(")[0] in self.defined | set(self.called):
                return target  # a call as a statement
            raise ValueError(f"statement {target.strip()!r} has no WGSL translation (expected an assignment)")
        self.take()
        return f"{target}{op.pre}{op.text}{self.expression()}"

    # ------------------------------------------------------------------ expressions
    def expression(self) -> str:
        cond = self.binary()
        if self.peek().text != "?":
            return cond
        self.take("?")
        yes = self.expression()
        self.take(":")
        no = self.expression()
        lead = cond[:len(cond) - len(cond.lstrip())]
        return f"{lead}select({no.strip()}, {yes.strip()}, {cond.strip()})"

    def binary(self) -> str:
        parts = [self.unary()]
        logical = set()
        while self.peek().text in _BINARY:
            op = self.take()
            if op.text in ("&&", "||"):
                logical.add(op.text)
            parts.append(f"{op.pre}{op.text}")
            parts.append(self.unary())
        if len(logical) > 1:
            raise ValueError("'&&' and '||' mixed without parentheses: WGSL requires them; add them in the GLSL")
        return "".join(parts)

    def unary(self) -> str:
        token = self.peek()
        if token.text in ("-", "!", "~"):
            self.take()
            return f"{token.pre}{token.text}{self.unary()}"
        if token.text == "+":  # WGSL has no unary plus
            self.take()
            return token.pre + self.unary().lstrip()
        if token.text in ("++", "--"):
            raise ValueError(f"'{token.text}' inside an expression has no WGSL translation")
        return self.postfix()

    def postfix(self) -> str:
        out = self.primary()
        while self.peek().text in (".", "["):
            token = self.take()
            if token.text == ".":
                field = self.take()
                out += f"{token.pre}.{field.pre}{field.text}"
            else:
                index = self.expression()
                out += f"{token.pre}[{index}{self.take(']').pre}]"
        if self.peek().text in ("++", "--") and self.peek(1).text not in (";", ")"):
            raise ValueError(f"'{self.peek().text}' inside an expression has no WGSL translation")
        return out

    def primary(self) -> str:
        token = self.take()
        if token.kind == "number":
            return token.pre + _literal(token.text)
        if token.text == "(":
            inner = self.expression()
            return f"{token.pre}({inner}{self.take(')').pre})"
        if token.kind != "ident":
            raise ValueError(f"{token.text!r} has no WGSL translation here")
        if self.peek().text != "(":
            if token.text in ("true", "false"):
                return token.pre + token.text
            return token.pre + _check_name(token.text)
        self.take("(")
        args = []
        while self.peek().text != ")":
            args.append(self.expression())
            if self.peek().text == ",":
                args.append(f"{self.take(',').pre},")
        close = self.take(")")
        name = token.text
        if name in _TYPES:
            name = _TYPES[name]
        elif name == "atan" and sum(a.endswith(",") for a in args) == 1:
            name = "atan2"
        elif name in _RENAMED:
            name = _RENAMED[name]
        elif name not in _SAME and name not in self.structs:
            self.called.setdefault(name)
        return f"{token.pre}{name}({''.join(args)}{close.pre})"


def to_wgsl(source: str, elsewhere: tuple[str, ...] = ()) -> str:
    """Translate GLSL of the package's subset (structs, functions of scalars, vectors and structs) to WGSL.

    Parameters
    ----------
    source : str
        GLSL text: structs and functions, no ``#`` lines, no globals. The
        functions it calls must be GLSL built-ins, defined in ``source`` or
        named in ``elsewhere``.
    elsewhere : tuple of str
        Functions and structs defined in another part of the same shader (a
        library the translated text is pasted after).

    Returns
    -------
    str
        The WGSL text, with the source's comments and layout.

    Raises
    ------
    ValueError
        For a construct outside the subset (see the module docstring), naming it.

    Examples
    --------
    >>> print(to_wgsl("float f(float x, float n) { x = clamp(x, 0.0, 1.0); return x > 0.5 ? pow(x, n) : 0.0; }"))
    fn f(x_in: f32, n: f32) -> f32 {
     var x: f32 = x_in; x = clamp(x, 0.0, 1.0); return select(0.0, pow(x, n), x > 0.5); }
    >>> print(to_wgsl("struct S {\\n    float a;    // the a\\n};"))
    struct S {
        a: f32,    // the a
    }
    """
    return _Translator(source, tuple(elsewhere)).translate()
