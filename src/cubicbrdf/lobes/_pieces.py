r"""What a model's kernel pieces (:class:`~cubicbrdf.lobes.model.Kernel`) may call in compiled code, without numba.

A model module declares its pieces as plain functions and imports no numba,
so the names they call are declared here as plain functions too; numba
compiles each one in place of its call when :mod:`cubicbrdf.kernels._from_n`
loads (``numba.extending.overload``), choosing by the argument's dtype. In
plain Python they only raise.

- :func:`cast`: a float64 value in the dtype of ``like``, saturating at its
  largest finite value (the host's :func:`~cubicbrdf._checks.to_dtype`);
- :func:`cubic`, :func:`tail`, :func:`split`, :func:`rational4`,
  :func:`poly8`, :func:`exp2poly`, :func:`exp2lin`: a model's coefficients from one
  element's n: in float32 the in-shader forms of ``glsl/from_n.glsl``
  (polynomials in 1/n, no transcendental function), in float64 the host's
  closed forms, operation for operation.

Examples
--------
>>> cast(1.0, 2.0)
Traceback (most recent call last):
...
NotImplementedError: cast is only callable from compiled code (cubicbrdf.kernels)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["cast", "cubic", "exp2lin", "exp2poly", "poly8", "rational4", "split", "tail"]


def _compiled_only(func: Callable[..., Any]) -> Callable[..., Any]:
    """Mark ``func`` as compiled by an overload: the kernel builder leaves it to numba, never jits its body."""
    func.__cubicbrdf_overloaded__ = True
    return func


def _raise(name: str) -> None:
    raise NotImplementedError(f"{name} is only callable from compiled code (cubicbrdf.kernels)")


@_compiled_only
def cast(v, like):
    """float64 ``v`` in the dtype of ``like``, saturating at its largest finite value."""
    _raise("cast")


@_compiled_only
def cubic(n):
    """``(inv_s, h1, h2)`` of the stable cubic at n (float32: in-shader form; float64: closed form)."""
    _raise("cubic")


@_compiled_only
def tail(n):
    """``(alpha, beta)`` of the stable tail at n."""
    _raise("tail")


@_compiled_only
def split(n):
    """The split point q at n (float64: exp(-ln 2 / n), as the host; float32: 1 - s)."""
    _raise("split")


@_compiled_only
def rational4(n):
    """``(inv_s, a, b, c)`` of rational4 at n."""
    _raise("rational4")


@_compiled_only
def poly8(n):
    """``(inv_s, a, b, c)`` of poly8 at n."""
    _raise("poly8")


@_compiled_only
def exp2poly(n):
    """``(c0, c1, c2, c3)`` of exp2poly at n."""
    _raise("exp2poly")


@_compiled_only
def exp2lin(n):
    """``c`` of exp2lin at n."""
    _raise("exp2lin")
