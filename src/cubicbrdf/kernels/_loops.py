r"""The loops of every compiled kernel, written once and generated per scalar piece.

A model declares only scalar pieces (:class:`~cubicbrdf.lobes.model.Kernel`, compiled
``@njit(inline="always")`` by :mod:`cubicbrdf.kernels._build`):

- ``piece(x, c_1, ..., c_k)``: the lobe at one clamped cosine x, from its
  coefficients and uniforms;
- for an exponent per element, ``from_n(n, like, e_1, ...)``: the tuple of
  the first coefficients of ``piece`` for one element's exponent n, in the
  dtype of ``like`` (the clamped x), from float64 constants ``e_j``.

and asks this module for its loops:

.. math::

    \text{uniform}:\quad out_i = piece(\mathrm{clamp}(x_i),\ c_1[i], \dots, c_k[i])

    \text{per element}:\quad out_i = piece(\mathrm{clamp}(x_i),\ from\_n(n_i, x_i, e)_1, \dots,\ u_1, \dots)

where a coefficient is a scalar (one n) or an array as long as x (an array n
broadcast on the host; :func:`at` reads either).
Each factory returns a :class:`Loops` pair: one generated function compiled
twice, with ``parallel=False`` (``prange`` is then ``range``: a plain loop
for small inputs and fork children, which never touches the thread pool) and
with ``parallel=True`` (numba's thread pool). numba compiles each of the two
only when it is first called, so a process that only ever takes the serial
loop never compiles the threaded one.

The loops are generated as source text (numba compiles Python functions, and
the coefficients of a piece are positional arguments: their count is the
piece's). The text is compiled under the file name and first line of the
piece, because numba keys its disk cache (``cache=True``) on the function's
source file: editing a model module then invalidates the loops over its
pieces, as it did when each module wrote its own loops, and each loop has its
own cache entry, named after its piece. Loops are generated once per piece
(:func:`functools.cache`).

Examples
--------
>>> import numpy as np
>>> from cubicbrdf.kernels._build import jit_piece, loops_of
>>> from cubicbrdf.lobes import tail
>>> loops = uniform_loops(jit_piece(tail.stable_piece))  # x / (alpha + beta (1 - x)) at a clamped x
>>> loops is loops_of(tail.KERNELS["stable"])
True
>>> out = np.empty(3)
>>> loops.serial(np.array([-1.0, 0.5, 2.0]), out, 1.0, 2.0)
>>> out.tolist()
[0.0, 0.25, 1.0]
"""

from __future__ import annotations

import ast
import functools
import inspect
from typing import Any, Callable, NamedTuple

from . import _import_numba

_import_numba()  # first: it sets numba's threading-layer priority before any pool starts

from numba import njit, prange, types  # noqa: E402
from numba.extending import overload  # noqa: E402

__all__ = ["JIT", "Loops", "at", "clamp", "element_loops", "map_loops", "uniform_loops"]

# parallel: prange loops run on numba's thread pool (numba.set_num_threads
# picks how many). error_model="numpy": a division needs no ZeroDivisionError
# check per element, which is what lets LLVM vectorise the loops (with the
# Python model the serial combined lobe ran 7x slower), and x/0 gives inf as
# in numpy. cache: compiled code is kept on disk, so a new process only loads
# it. No fastmath: the kernels round like the numpy backend, operation by
# operation (no reassociation, no FMA contraction).
# No nogil. Holding the GIL does not stop two Python threads from launching
# parallel regions at once (which numba's workqueue layer answers by aborting
# the process): call_kernel serialises the parallel launches itself.
JIT = {"parallel": True, "cache": True, "error_model": "numpy"}

SERIAL_JIT = {**JIT, "parallel": False}
"""The serial loop's options: JIT's, on one thread (``prange`` is ``range``)."""


@njit(inline="always")
def clamp(x):
    """x clamped to [0, 1] in its own dtype (-0.0 to +0.0); NaN fails both tests and stays NaN."""
    zero = type(x)(0)
    one = type(x)(1)
    x = zero if x <= zero else x
    return one if x > one else x


def at(c, i):
    """Coefficient ``c`` for element ``i``: ``c[i]`` for an array, ``c`` itself for a scalar."""
    raise NotImplementedError("only callable from compiled code")


@overload(at, inline="always")
def _at(c, i):
    if isinstance(c, types.Array):
        return lambda c, i: c[i]
    return lambda c, i: c


class Loops(NamedTuple):
    """The two compiled loops over one piece: ``serial`` (one thread) and ``parallel`` (numba's pool)."""

    serial: Any
    parallel: Any


def _arity(func: Any) -> int:
    return len(inspect.signature(getattr(func, "py_func", func)).parameters)


def _generate(name: str, params: list[str], body: list[str], where: Any, env: dict[str, Any]) -> Loops:
    """Compile ``def name(params): for i in prange(x.size): body`` twice, under ``where``'s file and line."""
    py = getattr(where, "py_func", where)
    code = py.__code__
    if not name.isidentifier():
        raise ValueError(f"a kernel piece needs a plain module-level name, got {py.__qualname__!r}")
    compiled = []
    for mode, options in (("serial", SERIAL_JIT), ("parallel", JIT)):
        fname = f"{name}__{mode}"
        text = "\n".join([f"def {fname}({', '.join(params)}):", "    for i in prange(x.size):",
                          *(f"        {line}" for line in body)])
        tree = ast.parse(text)
        ast.increment_lineno(tree, code.co_firstlineno - 1)
        scope = {"prange": prange, "clamp": clamp, "at": at, **env}
        exec(compile(tree, code.co_filename, "exec"), scope)  # noqa: S102  (text built here from identifiers)
        func = scope[fname]
        func.__module__ = py.__module__
        compiled.append(njit(**options)(func))
    return Loops(*compiled)


@functools.cache
def uniform_loops(piece: Callable[..., Any]) -> Loops:
    """Loops ``loop(x, out, c_1, ..., c_k)`` with ``out[i] = piece(clamp(x[i]), at(c_1, i), ...)``.

    ``k`` is the piece's number of arguments after x; each ``c_j`` is a
    scalar or an array as long as ``x``.
    """
    cs = [f"c{j}" for j in range(1, _arity(piece))]
    call = ", ".join(["clamp(x[i])", *(f"at({c}, i)" for c in cs)])
    return _generate(piece.__name__, ["x", "out", *cs], [f"out[i] = piece({call})"], piece, {"piece": piece})


@functools.cache
def element_loops(piece: Callable[..., Any], from_n: Callable[..., Any], uniforms: int = 0) -> Loops:
    """Loops ``loop(x, n, out, e_1, ..., u_1, ...)`` for an exponent per element.

    ``xi = clamp(x[i]); c = from_n(n[i], xi, e_1, ...); out[i] = piece(xi, *c, u_1, ...)``.
    ``from_n``'s arguments after ``(n, like)`` are the float64 constants
    ``e_j``; the last ``uniforms`` arguments of ``piece`` are passed through
    (constants in x's dtype), the others come from ``from_n``'s tuple.
    """
    es = [f"e{j}" for j in range(1, _arity(from_n) - 1)]
    us = [f"u{j}" for j in range(1, uniforms + 1)]
    got = _arity(piece) - 1 - uniforms
    if got < 1:
        raise ValueError(f"uniforms must leave piece {piece.__name__} a coefficient from from_n: it takes "
                         f"{_arity(piece) - 1} coefficients, not {uniforms} uniforms and more; got uniforms={uniforms}")
    body = ["xi = clamp(x[i])", f"c = from_n({', '.join(['n[i]', 'xi', *es])})",
            f"out[i] = piece({', '.join(['xi', *(f'c[{j}]' for j in range(got)), *us])})"]
    return _generate(_element_name(piece, from_n), ["x", "n", "out", *es, *us], body, piece,
                     {"piece": piece, "from_n": from_n})


def _element_name(piece: Callable[..., Any], from_n: Callable[..., Any]) -> str:
    """The element loop's name: the cache entry under the piece's file. A from_n of another module is named
    with its module too: two modules' ``_from_n`` over one piece would otherwise share the cached loop."""
    p, f = (getattr(g, "py_func", g) for g in (piece, from_n))
    if f.__module__ == p.__module__:
        return f"{p.__name__}_from_{f.__name__}"
    return f"{p.__name__}_from_{f.__module__.rpartition('.')[2]}_{f.__name__}"


@functools.cache
def map_loops(func: Callable[..., Any]) -> Loops:
    """Loops ``loop(x, out)`` with ``out[i] = func(x[i])`` (no clamp): a conversion pass."""
    return _generate(func.__name__, ["x", "out"], ["out[i] = func(x[i])"], func, {"func": func})
