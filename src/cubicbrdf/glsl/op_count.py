"""Operation counts computed from the GLSL itself: one call of a function, its callees inlined.

The package's straight-line GLSL subset (scalar ``float`` code, structs,
``?:``, calls of built-ins and of other functions in the same text) is
tokenised as the WGSL translator does (:mod:`cubicbrdf.glsl.wgsl`) and
evaluated symbolically into an expression graph. Equal subexpressions are
one node (common subexpressions count once, as a compiler's value
numbering gives: ``1.0 / n`` in two inlined callees is one reciprocal),
constants fold, and only the nodes the result depends on count. The kinds
(:data:`cubicbrdf.glsl.OPERATION_KINDS`) are defined by what each node is:

=================  ==========================================================
kind               nodes
=================  ==========================================================
``add``            ``a + b``, ``a - b`` (either operand not a product)
``mul``            ``a * b``, unless fused into an fma
``fma``            ``a * b + c``, ``c + a * b``, ``a * b - c``, ``c - a * b``:
                   an add or subtract with an operand that is a product used
                   there only (one product per add; a product used twice
                   stays a ``mul`` and its adds stay adds)
``div``            ``a / b`` but the two below
``rcp``            ``1.0 / b`` and ``-1.0 / b``
``transcendental`` each of ``exp2 exp log2 log sqrt inversesqrt sin cos tan
                   asin acos atan`` (one- or two-argument); ``pow(x, y)`` is
                   ``exp2(y * log2(x))``: two, plus a ``mul``
``compare``        ``< > <= >= == !=``, ``max``, ``min``
``select``         ``c ? a : b`` (both sides count: the code is branch-free)
(``if``)           ``if (c) {...} else {...}`` of assignments: its compare
                   and both sides count, and no select (a branch)
``clamp``          each ``clamp`` call (reported apart: the ``(+ clamp)`` of
                   :func:`cubicbrdf.glsl.operation_counts`)
=================  ==========================================================

Negation and ``abs`` are free (source modifiers on GPUs). Anything else
(loops, a ``return`` inside ``if``, vectors' built-ins, ``&&``) is a
ValueError naming it: the count is of branch-free scalar code, or of code
whose branches only assign, or of nothing.

Public objects: :func:`count_operations`, :func:`defined_functions`, :data:`COUNTED_KINDS`.

Examples
--------
>>> count_operations("float f(float x, float a) { return a * x + 1.0; }", "f")["fma"]
1
"""

from __future__ import annotations

import re
from collections import Counter
from typing import Any

from .wgsl import _tokens

__all__ = ["COUNTED_KINDS", "count_operations", "defined_functions"]

COUNTED_KINDS = ("add", "mul", "fma", "div", "rcp", "transcendental", "compare", "select", "clamp")
"""Kinds :func:`count_operations` returns: :data:`cubicbrdf.glsl.OPERATION_KINDS` and ``clamp``."""

_TRANSCENDENTAL = {"exp2", "exp", "log2", "log", "sqrt", "inversesqrt", "sin", "cos", "tan", "asin", "acos", "atan"}
_COMPARE = {"<", ">", "<=", ">=", "==", "!="}
_VECTOR = re.compile(r"[biud]?vec[234]|d?mat[234](x[234])?")
_COMMUTATIVE = {"add", "mul", "max", "min"}
_FOLD = {"add": lambda a, b: a + b, "sub": lambda a, b: a - b, "mul": lambda a, b: a * b}


class _Graph:
    """Hash-consed expression nodes: ``(op, *operands)``, operands node ids; inputs and constants are leaves."""

    def __init__(self) -> None:
        self.nodes: list[tuple[Any, ...]] = []
        self.ids: dict[tuple[Any, ...], int] = {}

    def node(self, *key: Any) -> int:
        op, args = key[0], key[1:]
        if op in _COMMUTATIVE:
            key = (op, *sorted(args))
        if op in _FOLD and all(self.nodes[a][0] == "const" for a in args):
            return self.const(_FOLD[op](*(self.nodes[a][1] for a in args)))
        if op == "neg":
            inner = self.nodes[args[0]]
            if inner[0] == "const":
                return self.const(-inner[1])
            if inner[0] == "neg":
                return inner[1]
        if key not in self.ids:
            self.ids[key] = len(self.nodes)
            self.nodes.append(key)
        return self.ids[key]

    def const(self, value: float) -> int:
        return self.node("const", float(value))


class _Parser:
    """Structs and function definitions of a GLSL text (token ranges), and the symbolic evaluation of a call."""

    def __init__(self, source: str) -> None:
        self.tokens = _tokens(source)
        self.structs: dict[str, list[str]] = {}
        self.functions: dict[str, tuple[list[tuple[str, str]], int]] = {}
        self.active: list[str] = []  # the calls being evaluated
        self.i = 0
        while self.peek().kind != "end":
            if self.peek().text == "struct":
                self.take()
                name = self.take().text
                self.take("{")
                fields = []
                while self.peek().text != "}":
                    self.take()
                    fields.append(self.take().text)
                    self.take(";")
                self.take("}")
                self.take(";")
                self.structs[name] = fields
            else:
                self.take()  # return type
                name = self.take().text
                self.take("(")
                params = []
                while self.peek().text != ")":
                    words = []
                    while self.peek().text not in (",", ")"):
                        words.append(self.take().text)
                    if self.peek().text == ",":
                        self.take()
                    words = [w for w in words if w not in ("const", "in", "highp", "mediump", "lowp")]
                    params.append((words[0], words[-1]))
                self.take(")")
                self.functions[name] = (params, self.i)
                self.skip_block()

    # ------------------------------------------------------------------ tokens
    def peek(self, k: int = 0):
        return self.tokens[min(self.i + k, len(self.tokens) - 1)]

    def take(self, expected: str | None = None):
        token = self.peek()
        if expected is not None and token.text != expected:
            raise ValueError(f"expected {expected!r} but found {token.text!r} (GLSL outside the counted subset)")
        self.i += 1
        return token

    def skip_block(self) -> None:
        depth = 0
        while True:
            text = self.take().text
            depth += (text == "{") - (text == "}")
            if depth == 0:
                return

    @staticmethod
    def scalar(type_name: str, function: str) -> str:
        if _VECTOR.fullmatch(type_name):
            raise ValueError(f"function {function!r}: {type_name} values are outside the counted (scalar) subset")
        return type_name

    # ------------------------------------------------------------------ evaluation
    def call(self, graph: _Graph, name: str, args: list[Any]) -> Any:
        params, start = self.functions[name]
        if len(args) != len(params):
            raise ValueError(f"function {name!r} takes {len(params)} arguments, got {len(args)}")
        if name in self.active:
            raise ValueError(f"function {name!r} calls itself (GLSL has no recursion)")
        env = {}
        for (ptype, pname), arg in zip(params, args):
            self.scalar(ptype, name)
            env[pname] = arg
        self.active.append(name)
        saved, self.i = self.i, start
        self.take("{")
        result = None
        while self.peek().text != "}":
            if result is not None:
                raise ValueError(f"function {name!r}: statements after its return cannot be counted")
            result = self.statement(graph, env, name)
        self.i = saved
        self.active.pop()
        if result is None:
            raise ValueError(f"function {name!r} returns nothing to count")
        return result

    def statement(self, graph: _Graph, env: dict[str, Any], function: str) -> Any:
        token = self.peek()
        if token.text == "if":
            self.branch(graph, env, function)
            return None
        if token.text in ("for", "while", "do", "{", "break", "continue", "discard"):
            raise ValueError(f"function {function!r}: {token.text!r} is not straight-line code; it cannot be counted")
        if token.text == "return":
            self.take()
            value = self.expression(graph, env)
            self.take(";")
            return value
        if token.kind == "ident" and self.peek(1).kind == "ident" and token.text != "return":
            self.scalar(self.take().text, function)
            name = self.take().text
            if self.peek().text == "=":
                self.take()
                env[name] = self.expression(graph, env)
            else:
                env[name] = {}  # a struct filled field by field (or a float assigned later)
            self.take(";")
            return None
        name = self.take().text
        field = None
        if self.peek().text == ".":
            self.take()
            field = self.take().text
        op = self.take().text
        if op not in ("=", "+=", "-=", "*=", "/="):
            raise ValueError(f"function {function!r}: statement at {name!r} is not an assignment; it cannot be counted")
        value = self.expression(graph, env)
        if op != "=":
            old = env[name][field] if field else env[name]
            value = self.arithmetic(graph, op[0], old, value)
        if field:
            env[name] = {**env[name], field: value}
        else:
            env[name] = value
        self.take(";")
        return None

    def branch(self, graph: _Graph, env: dict[str, Any], function: str) -> None:
        """``if (c) { ... } else { ... }`` of assignments: the compare and both sides count (ACO's static
        estimate does the same; on a GPU a branch on a uniform runs one side only)."""
        self.take("if")
        self.take("(")
        cond = self.expression(graph, env)
        self.take(")")
        yes = self.block(graph, dict(env), function)
        if self.peek().text != "else":
            no = dict(env)
        elif self.peek(1).text == "if":  # else if: a side that is one more branch
            self.take("else")
            no = dict(env)
            self.branch(graph, no, function)
        else:
            self.take("else")
            no = self.block(graph, dict(env), function)
        sides = (yes, no)
        for name in env:  # variables declared inside a side end with it
            env[name] = self.merge(graph, cond, sides[0][name], sides[1][name])

    def block(self, graph: _Graph, env: dict[str, Any], function: str) -> dict[str, Any]:
        if self.peek().text != "{":
            raise ValueError(f"function {function!r}: an 'if' side without braces cannot be counted")
        self.take("{")
        while self.peek().text != "}":
            if self.peek().text == "return" or self.statement(graph, env, function) is not None:
                raise ValueError(f"function {function!r}: a return inside 'if' cannot be counted")
        self.take("}")
        return env

    def merge(self, graph: _Graph, cond: int, yes: Any, no: Any) -> Any:
        if yes == {} or no == {}:  # declared before the branch, assigned on one side only
            return no if yes == {} else yes
        if isinstance(yes, dict) or isinstance(no, dict):
            yes, no = (v if isinstance(v, dict) else {} for v in (yes, no))
            return {f: self.merge(graph, cond, yes[f], no[f]) if f in yes and f in no else yes.get(f, no.get(f))
                    for f in {**yes, **no}}
        return yes if yes == no else graph.node("branch", cond, yes, no)

    def expression(self, graph: _Graph, env: dict[str, Any]) -> Any:
        cond = self.binary(graph, env, 0)
        if self.peek().text != "?":
            return cond
        self.take()
        yes = self.expression(graph, env)
        self.take(":")
        no = self.expression(graph, env)
        return graph.node("select", cond, yes, no)

    _LEVELS = (_COMPARE, {"+", "-"}, {"*", "/"})

    def binary(self, graph: _Graph, env: dict[str, Any], level: int) -> Any:
        if level == len(self._LEVELS):
            return self.unary(graph, env)
        left = self.binary(graph, env, level + 1)
        while self.peek().text in self._LEVELS[level]:
            op = self.take().text
            right = self.binary(graph, env, level + 1)
            left = self.arithmetic(graph, op, left, right)
        if self.peek().text in ("&&", "||", "%", "&", "|", "^", "<<", ">>"):
            raise ValueError(f"operator {self.peek().text!r} is outside the counted subset")
        return left

    @staticmethod
    def arithmetic(graph: _Graph, op: str, a: int, b: int) -> int:
        if op in _COMPARE:
            return graph.node("cmp", op, a, b)
        if op == "/":
            numerator = graph.nodes[a]
            if numerator[0] == "const" and abs(numerator[1]) == 1.0:
                rcp = graph.node("rcp", b)
                return rcp if numerator[1] > 0 else graph.node("neg", rcp)
            return graph.node("div", a, b)
        return graph.node({"+": "add", "-": "sub", "*": "mul"}[op], a, b)

    def unary(self, graph: _Graph, env: dict[str, Any]) -> Any:
        token = self.peek()
        if token.text == "-":
            self.take()
            return graph.node("neg", self.unary(graph, env))
        if token.text == "+":
            self.take()
            return self.unary(graph, env)
        if token.text in ("!", "~", "++", "--"):
            raise ValueError(f"operator {token.text!r} is outside the counted subset")
        value = self.primary(graph, env)
        while self.peek().text == ".":
            self.take()
            field = self.take().text
            if not isinstance(value, dict) or field not in value:
                raise ValueError(f"field {field!r} is not set where it is read (or not a struct's)")
            value = value[field]
        return value

    def primary(self, graph: _Graph, env: dict[str, Any]) -> Any:
        token = self.take()
        if token.kind == "number":
            return graph.const(float(token.text.rstrip("fF")))
        if token.text == "(":
            value = self.expression(graph, env)
            self.take(")")
            return value
        if token.kind != "ident":
            raise ValueError(f"{token.text!r} is outside the counted subset")
        if self.peek().text != "(":
            if token.text not in env:
                raise ValueError(f"name {token.text!r} is not defined where it is used")
            return env[token.text]
        self.take("(")
        args = []
        while self.peek().text != ")":
            args.append(self.expression(graph, env))
            if self.peek().text == ",":
                self.take()
        self.take(")")
        return self.builtin(graph, token.text, args)

    def builtin(self, graph: _Graph, name: str, args: list[Any]) -> Any:
        if name in self.functions:
            return self.call(graph, name, args)
        if name == "pow":
            return graph.node("exp2", graph.node("mul", args[1], graph.node("log2", args[0])))
        if name in _TRANSCENDENTAL or name in ("max", "min", "clamp"):
            return graph.node(name, *args)
        if name == "abs":
            return graph.node("abs", *args)
        if name == "float" and len(args) == 1:
            return args[0]
        raise ValueError(f"function {name!r} is neither defined in the source nor a counted built-in")


def _kind(node: tuple[Any, ...]) -> str | None:
    op = node[0]
    if op in ("add", "sub"):
        return "add"
    if op in ("mul", "div", "rcp", "select", "clamp"):
        return op
    if op in _TRANSCENDENTAL:
        return "transcendental"
    if op in ("cmp", "max", "min"):
        return "compare"
    return None  # inputs, constants, negation, abs: free


def _operands(node: tuple[Any, ...]) -> tuple[int, ...]:
    if node[0] in ("const", "in"):
        return ()
    return tuple(a for a in node[1:] if isinstance(a, int))


def _leaves(value: Any) -> list[int]:
    return [v for item in value.values() for v in _leaves(item)] if isinstance(value, dict) else [value]


def defined_functions(source: str) -> tuple[str, ...]:
    """The functions a GLSL text of the subset defines, in order.

    Examples
    --------
    >>> defined_functions("struct S { float a; };\\nfloat f(S s) { return s.a; }\\nfloat g(float x) { return x; }")
    ('f', 'g')
    """
    return tuple(_Parser(source).functions)


def count_operations(source: str, function: str) -> dict[str, int]:
    """Operations of one call of ``function``, defined in ``source`` with every function it calls.

    Parameters
    ----------
    source : str
        GLSL text of the package's subset (structs and functions; the
        function and its callees straight-line scalar code).
    function : str
        The function to count. Its ``float`` parameters and the fields of
        its struct parameters are inputs; its result (a float, or each field
        of a returned struct) is what is counted for.

    Returns
    -------
    dict
        :data:`COUNTED_KINDS` -> count (see the module docstring for what
        each kind is).

    Raises
    ------
    ValueError
        ``function`` is not defined in ``source``, or uses a construct
        outside the counted subset (named in the message).

    Examples
    --------
    >>> src = "float g(float u) { return 1.0 / u; } float f(float n) { return g(n) * g(n) + pow(n, 2.5); }"
    >>> count_operations(src, "f")
    {'add': 0, 'mul': 1, 'fma': 1, 'div': 0, 'rcp': 1, 'transcendental': 2, 'compare': 0, 'select': 0, 'clamp': 0}
    """
    parser = _Parser(source)
    if function not in parser.functions:
        raise ValueError(f"function {function!r} is not defined in the GLSL source")
    graph = _Graph()
    args = []
    for ptype, name in parser.functions[function][0]:
        if ptype in parser.structs:
            args.append({f: graph.node("in", f"{name}.{f}") for f in parser.structs[ptype]})
        else:
            args.append(graph.node("in", name))
    roots = _leaves(parser.call(graph, function, args))
    # the nodes the result depends on, and each one's users (a root's user is the result itself)
    users: Counter[int] = Counter(roots)
    live, stack = set(), list(roots)
    while stack:
        i = stack.pop()
        if i in live:
            continue
        live.add(i)
        for a in _operands(graph.nodes[i]):
            users[a] += 1
            stack.append(a)

    def product(i: int) -> int | None:
        """The product ``i`` is, or negates, if used there only (a compiler fuses a product used once)."""
        node = graph.nodes[i]
        if node[0] == "neg" and users[i] == 1:  # -(a b) + c is an fma with a negated operand
            i, node = node[1], graph.nodes[node[1]]
        return i if node[0] == "mul" and users[i] == 1 else None

    fused, fma = set(), set()
    for i in sorted(live):
        node = graph.nodes[i]
        if node[0] in ("add", "sub"):
            products = [p for p in map(product, node[1:]) if p is not None]
            if products:  # one product per add; a second one stays a mul
                fused.add(products[0])
                fma.add(i)
    counts = Counter({kind: 0 for kind in COUNTED_KINDS})
    for i in live:
        kind = _kind(graph.nodes[i])
        if i in fma:
            counts["fma"] += 1
        elif kind is not None and i not in fused:
            counts[kind] += 1
    return {kind: counts[kind] for kind in COUNTED_KINDS}
