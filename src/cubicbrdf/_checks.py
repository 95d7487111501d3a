"""Argument validation and dtype rules: the one place for their error messages.

Every public function of cubicbrdf that takes a cosine ``x`` or an exponent
``n`` passes them through here, so the rules below hold everywhere:

- ``x``: any real array-like. The working dtype is
  ``numpy.result_type(x, 1.0)`` (float32 stays float32, integers become
  float64). Values are clamped to [0, 1] -- a cosine below zero means the
  direction is below the surface, where every lobe is zero -- and NaN stays
  NaN.
- ``n``: a finite real number >= 1 (the paper's domain), or an array of them;
  held in float64 because coefficients are always derived in float64.
- Masked arrays (``numpy.ma``): the lobe functions (:func:`keeps_masks`)
  evaluate the data under the mask as if it were valid and return a masked
  array with the broadcast mask of ``x`` and ``n``; everywhere else (these
  checks, coefficients, geometry) a masked array is a TypeError rather than
  having its mask dropped silently.
- Derivatives are those of the clamped lobe: 0 for x < 0 and x > 1
  (:func:`zero_outside`); at exactly 0 and 1 the one-sided derivative from
  inside [0, 1].
- Method names are normalised once (case, surrounding blanks, ``-`` for
  ``_``); unknown names and unknown keyword options are errors.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

__all__ = [
    "as_cosine",
    "as_exponent",
    "check_broadcast",
    "check_choice",
    "check_options",
    "check_positive_int",
    "check_shapes",
    "finish",
    "keeps_masks",
    "normalise_name",
    "prepare",
    "to_dtype",
    "to_dtype_as_written",
    "zero_outside",
]


def _describe(value: Any) -> str:
    return f"{value!r} ({type(value).__name__})"


def _real_array(value: Any, name: str) -> np.ndarray:
    if isinstance(value, np.ma.MaskedArray):
        raise TypeError(
            f"{name} must not be a masked array here (its mask would be lost), got {_describe(value)}; "
            "the lobe functions keep masks, pass the data (numpy.ma.getdata) elsewhere"
        )
    try:
        arr = np.asarray(value)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name} must be a real number or array of real numbers, got {_describe(value)}") from exc
    if arr.dtype.kind not in "iuf":
        raise TypeError(
            f"{name} must be a real number or array of real numbers, got {_describe(value)} with dtype {arr.dtype}"
        )
    return arr


def as_cosine(x: Any, name: str = "x") -> np.ndarray:
    """Return ``x`` as a float array in its working dtype, clamped to [0, 1].

    Examples
    --------
    >>> as_cosine([-0.5, 0.25, 2])
    array([0.  , 0.25, 1.  ])
    >>> as_cosine(np.float32(0.5)).dtype
    dtype('float32')
    """
    arr = _real_array(x, name)
    dtype = np.result_type(arr, 1.0)
    # "+ 0" turns -0.0 into +0.0 (x - 0 would not); NaN stays NaN
    return np.clip(arr.astype(dtype, copy=False), 0.0, 1.0) + dtype.type(0)


def as_exponent(n: Any, name: str = "n") -> np.ndarray:
    """Return ``n`` as a float64 array after checking it is finite and >= 1.

    Examples
    --------
    >>> as_exponent(25)
    array(25.)
    >>> as_exponent(0.5)
    Traceback (most recent call last):
    ...
    ValueError: n must be a finite real number >= 1, got 0.5
    """
    arr = _real_array(n, name).astype(np.float64, copy=False)
    bad = ~(np.isfinite(arr) & (arr >= 1.0))
    if bad.any():
        first = arr[bad].flat[0] if arr.ndim else arr[()]
        raise ValueError(f"{name} must be a finite real number >= 1, got {float(first)!r}")
    return arr


def check_positive_int(value: Any, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """Return ``value`` as an int after checking ``minimum <= value <= maximum``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {_describe(value)}")
    value = int(value)
    if value < minimum or (maximum is not None and value > maximum):
        upper = f" and <= {maximum}" if maximum is not None else ""
        raise ValueError(f"{name} must be >= {minimum}{upper}, got {value}")
    return value


def normalise_name(name: Any, what: str = "method") -> str:
    """The single name normalisation: ``' Power-K4 '`` -> ``'power_k4'``."""
    if not isinstance(name, str):
        raise TypeError(f"{what} must be a string, got {_describe(name)}")
    return name.strip().lower().replace("-", "_")


def check_choice(name: Any, choices: Iterable[str], what: str = "method") -> str:
    """Normalise ``name`` and return the one of ``choices`` it names (compared normalised).

    Examples
    --------
    >>> check_choice("Combined", ["exact", "combined"])
    'combined'
    >>> check_choice("cubik", ["exact", "combined"])
    Traceback (most recent call last):
    ...
    ValueError: unknown method 'cubik'; valid methods: 'exact', 'combined'
    """
    choices = list(choices)
    canonical = {normalise_name(c, what): c for c in choices}
    key = normalise_name(name, what)
    if key not in canonical:
        valid = ", ".join(repr(c) for c in choices)
        raise ValueError(f"unknown {what} {name!r}; valid {what}s: {valid}")
    return canonical[key]


def check_options(owner: str, options: Mapping[str, Any], allowed: Iterable[str]) -> None:
    """Raise TypeError for keyword options ``owner`` does not take."""
    allowed = set(allowed)
    unknown = sorted(set(options) - allowed)
    if unknown:
        valid = ", ".join(sorted(allowed)) or "none"
        raise TypeError(f"{owner} got unexpected keyword option(s) {', '.join(unknown)}; it takes: {valid}")


def prepare(x: Any, n: Any) -> tuple[np.ndarray, np.ndarray, bool]:
    """Validate a lobe's ``(x, n)``: clamped ``x`` in its dtype, float64 ``n``, scalar flag.

    The scalar flag is true when both inputs are 0-d, so that the caller can
    return a numpy scalar as numpy's ufuncs do.
    """
    xa = as_cosine(x)
    na = as_exponent(n)
    check_broadcast(xa, na)
    return xa, na, (xa.ndim == 0 and na.ndim == 0)


def check_broadcast(x: np.ndarray, n: np.ndarray) -> None:
    """Raise ValueError naming ``x`` and ``n`` when their shapes do not broadcast together.

    Examples
    --------
    >>> check_broadcast(np.zeros(2), np.ones(3))
    Traceback (most recent call last):
    ...
    ValueError: x and n must broadcast together, got shapes (2,) and (3,)
    """
    try:
        np.broadcast_shapes(np.shape(x), np.shape(n))
    except ValueError:
        raise ValueError(
            f"x and n must broadcast together, got shapes {np.shape(x)} and {np.shape(n)}"
        ) from None


def check_shapes(*named: tuple[str, Any]) -> tuple[int, ...]:
    """The broadcast shape of named arrays, or ValueError naming every one of them and its shape.

    Examples
    --------
    >>> check_shapes(("u1", np.zeros(2)), ("u2", 0.5), ("n", np.ones(3)))
    Traceback (most recent call last):
    ...
    ValueError: u1, u2 and n must broadcast together, got shapes (2,), () and (3,)
    """
    shapes = [np.shape(a) for _, a in named]
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        names = [name for name, _ in named]
        raise ValueError(f"{', '.join(names[:-1])} and {names[-1]} must broadcast together, got shapes "
                         f"{', '.join(map(str, shapes[:-1]))} and {shapes[-1]}") from None


def zero_outside(x: Any, derivative: Any) -> np.ndarray:
    """A derivative of the clamped lobe: 0 where the (validated, unclamped) ``x`` is < 0 or > 1.

    At x = 0 and x = 1 exactly the one-sided derivative from inside [0, 1] is
    kept; NaN stays NaN.

    Examples
    --------
    >>> zero_outside([-1.0, 0.0, 1.0, 1.5], np.array([3.0, 3.0, 3.0, 3.0]))
    array([0., 3., 3., 0.])
    """
    d = np.asarray(derivative)
    xr = np.asarray(x)
    return np.where((xr < 0) | (xr > 1), d.dtype.type(0), d)


def keeps_masks(func: Callable[..., Any]) -> Callable[..., Any]:
    """Decorator for a lobe function ``func(x, n, ...)``: a masked ``x`` or ``n`` gives a masked result.

    The masked entries are replaced by valid values (x = 1, n = 1) before
    evaluation, so whatever they hold (NaN, n < 1) raises nothing; the
    result carries the broadcast mask of ``x`` and ``n``. Unmasked input
    passes straight through.

    Examples
    --------
    >>> f = keeps_masks(lambda x, n: as_cosine(x) * as_exponent(n))
    >>> f(np.ma.masked_array([0.5, 2.0], mask=[False, True]), 2.0)
    masked_array(data=[1.0, --],
                 mask=[False,  True],
           fill_value=1e+20)
    """

    @functools.wraps(func)
    def wrapper(x: Any, n: Any, *args: Any, **kwargs: Any) -> Any:
        x_masked, n_masked = isinstance(x, np.ma.MaskedArray), isinstance(n, np.ma.MaskedArray)
        if not (x_masked or n_masked):
            return func(x, n, *args, **kwargs)
        mask = np.ma.getmaskarray(x) | np.ma.getmaskarray(n)
        xd = np.ma.getdata(x).copy() if x_masked else x
        nd = np.ma.getdata(n).copy() if n_masked else n
        if x_masked and np.ma.getmaskarray(x).any():
            xd[np.ma.getmaskarray(x)] = 1
        if n_masked and np.ma.getmaskarray(n).any():
            nd[np.ma.getmaskarray(n)] = 1
        out = np.asarray(func(xd, nd, *args, **kwargs))
        return np.ma.masked_array(out, mask=np.broadcast_to(mask, out.shape).copy())

    return wrapper


def finish(out: np.ndarray, scalar: bool) -> Any:
    """Return a numpy scalar for scalar input, the array otherwise."""
    out = np.asarray(out)
    return out[()] if scalar else out


def to_dtype(value: Any, dtype: Any) -> np.ndarray:
    """Cast float64 coefficients to the working dtype, saturating at its largest finite value.

    A coefficient too large for the dtype (n = 1e5 in float16, 1e39 in
    float32) would otherwise become inf, and inf * (1 - x) at x = 1 is NaN.
    Saturated, it multiplies 0 to 0 and anything else to a value whose lobe
    is 0, as the exact lobe is there.

    Examples
    --------
    >>> float(to_dtype(1e39, np.float32)) == float(np.finfo(np.float32).max)
    True
    """
    big = np.finfo(dtype).max
    return np.clip(np.asarray(value, dtype=np.float64), -big, big).astype(dtype)


def to_dtype_as_written(value: Any, dtype: Any) -> np.ndarray:
    """Cast as a shader uniform would: a coefficient too large for the dtype becomes inf.

    For the paper's monomial forms, kept to show how they fail: in float16 their
    O(n^2) coefficients overflow from n ~ 320, and that must stay visible.
    """
    with np.errstate(over="ignore"):
        return np.asarray(value, dtype=np.float64).astype(dtype)
