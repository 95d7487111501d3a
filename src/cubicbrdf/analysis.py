r"""Error analysis: every lobe model against the exact Blinn-Phong lobe :math:`x^n`.

The paper (Romanyuk et al. 2023) states error figures without saying how they
were measured. This module defines the measures and computes them in float64
from the library's own models (each :data:`cubicbrdf.LOBE_METHODS` entry's
numpy evaluator, the one :func:`cubicbrdf.lobe` runs on numpy); it never
re-implements a lobe. Errors are fractions, never percent. For each exponent n, with the
split point :math:`q = 0.5^{1/n}` and :math:`f` the model:

==================  =======================================================  ==========================================
measure             domain                                                   error
==================  =======================================================  ==========================================
epicentre           :math:`E(n) = \{x \in [0,1] : x^n \ge 1/2\} = [q, 1]`    :math:`\max |f - x^n|` and :math:`\max |f - x^n| / x^n`
tail band           :math:`\{x : lo < x^n < hi\} = (lo^{1/n}, hi^{1/n})`     :math:`\sup |f - x^n| / x^n`
tail band (model)   :math:`\{x : lo < f(x) < hi\}` (the band read on f)      :math:`\sup |f - x^n| / x^n`
whole lobe          :math:`[0, 1]`                                           :math:`\max |f - x^n|`
float16             every float16 value v in [0, 1]                          :math:`\max |f_{16}(v) - f_{64}(v)|`
float16 (input)     x in [0, 1], rounded to float16 first                    :math:`\max |f_{16}(\mathrm{fl}_{16}(x)) - x^n|`
==================  =======================================================  ==========================================

The bands are open, so their error is a supremum; the errors are continuous
in x, so it equals the maximum over the closed band, which is what is
computed (the worst point of a tail band is usually its lower edge itself).
A relative error where :math:`x^n = 0` is 0 if :math:`f = 0` too, else inf.

How the maxima are found (:class:`Grid`): for each n a dense grid over the
domain, then the bracket around the grid's best point is re-gridded
(``zoom_points`` points, ``zoom_steps`` times), each time keeping the best
value seen, so the result never decreases and converges to the local
maximum; the domain's end points are always on the grid. The float16 measure
is exhaustive (every float16 in [0, 1]), so it is exact. The reported
maximum over a range of n is the largest per-n maximum, with the first n
where it occurs.

Public objects
--------------
- :func:`analyze`, :class:`AccuracyReport`, :class:`Grid`
- :func:`exponents`, :func:`epicentre_errors`, :func:`tail_band_errors`,
  :func:`whole_lobe_errors`, :func:`float16_errors`,
  :func:`cubic_outside_epicentre`, :func:`first_n_above`
- :class:`ErrorCurve`, :class:`TailBand`, :class:`CubicOutside`
- :data:`EPICENTRE_MODELS`, :data:`TAIL_MODELS`, :data:`WHOLE_LOBE_MODELS`,
  :data:`FLOAT16_MODELS` (from the registry's tags), :data:`TAIL_BANDS`, :data:`PAPER_TAIL_BOUNDS`,
  :data:`PAPER_EPICENTRE_BOUND`, :data:`PAPER_SCHLICK_RATIO`

References
----------
O. N. Romanyuk, A. V. Snihur, O. V. Romanyuk, L. G. Koval, Ye. K. Zavalniuk,
"Approximation of the distribution function of the reflectiveness of the
surface by the third-degree polynom", Optoelectronic Information-Power
Technologies 46(2):37-43, 2023, doi:10.31649/1681-7893-2023-46-2-37-43.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._checks import as_cosine, as_exponent, check_choice
from .coefficients import split_gap, split_point
from .lobes import LOBE_METHODS, ResolvedModel, model_key, models_tagged, resolved_model

__all__ = [
    "EPICENTRE_MODELS",
    "FLOAT16_MODELS",
    "PAPER_EPICENTRE_BOUND",
    "PAPER_SCHLICK_RATIO",
    "PAPER_TAIL_BOUNDS",
    "TAIL_BANDS",
    "TAIL_MODELS",
    "WHOLE_LOBE_MODELS",
    "AccuracyReport",
    "CubicOutside",
    "ErrorCurve",
    "Grid",
    "TailBand",
    "analyze",
    "cubic_outside_epicentre",
    "epicentre_errors",
    "exponents",
    "first_n_above",
    "float16_errors",
    "tail_band_errors",
    "whole_lobe_errors",
]

EPICENTRE_MODELS = models_tagged("epicentre")
"""Models whose epicentre error is measured: those tagged ``epicentre`` (at import; the functions
read the registry when called, so models registered later take part)."""

TAIL_MODELS = models_tagged("tail")
"""Models whose tail-band relative error is measured (tag ``tail``)."""

WHOLE_LOBE_MODELS = models_tagged("whole_lobe")
"""Models whose whole-lobe absolute error is measured (tag ``whole_lobe``; the cubic to show why it fails)."""


def _float16_models() -> tuple[str, ...]:
    out = []
    for name, model in LOBE_METHODS.items():  # in registration order, as models_tagged
        if "float16" in model.tags:
            out.append(name)
            if "float16_monomial" in model.tags:
                out.append(model_key(name, {"form": "monomial"}))
    return tuple(out)


FLOAT16_MODELS = _float16_models()
"""Models evaluated in float16 (tag ``float16``, and ``MODEL:monomial`` for tag ``float16_monomial``);
``exact`` is the floor set by float16 rounding itself."""


TAIL_BANDS = ((0.42, 0.5), (0.37, 0.42), (0.27, 0.37), (0.1, 0.27), (0.01, 0.1))
"""Tail bands (lo, hi) on the lobe value: the paper's three, then two further out."""

PAPER_TAIL_BOUNDS: Mapping[tuple[float, float], float] = {
    (0.42, 0.5): 0.01, (0.37, 0.42): 0.03, (0.27, 0.37): 0.10,
}
"""The paper's claimed bound on the tail's relative error in each of its bands."""

PAPER_EPICENTRE_BOUND = 0.0067
"""The paper's claimed bound on the cubic's epicentre error for n in [1, 256]."""

PAPER_SCHLICK_RATIO = 17.0
"""The paper's "about 17 times" smaller maximum error than Schlick's."""

_MAX_EXPONENTS = 100_000
_BLOCK = 64  # exponents evaluated together: bounds the memory of a long range


# ----------------------------------------------------------------------------- exponents
def _real(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    value = float(value)
    if not (math.isfinite(value) and value >= 1.0):
        raise ValueError(f"{name} must be a finite real number >= 1, got {value!r}")
    return value


def _count(value: Any, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r} ({type(value).__name__})")
    value = int(value)
    if not minimum <= value <= _MAX_EXPONENTS:
        raise ValueError(f"{name} must be an integer in [{minimum}, {_MAX_EXPONENTS}], got {value}")
    return value


def exponents(n_min: Any = 1, n_max: Any = 256, n_log: Any = None) -> np.ndarray:
    r"""The exponents an analysis runs over: every integer in [n_min, n_max], or K log-spaced.

    Parameters
    ----------
    n_min, n_max : float
        Ends of the range, finite, :math:`1 \le n_{min} \le n_{max}`; integers
        unless ``n_log`` is given.
    n_log : int, optional
        K >= 2: K log-spaced real exponents :math:`n_{min} (n_{max}/n_{min})^{i/(K-1)}`,
        both ends included.

    Returns
    -------
    numpy.ndarray
        float64, increasing.

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (the paper's range is [1, 256]).

    Examples
    --------
    >>> exponents(1, 4)
    array([1., 2., 3., 4.])
    >>> exponents(1, 100, n_log=3)
    array([  1.,  10., 100.])
    """
    lo, hi = _real(n_min, "n_min"), _real(n_max, "n_max")
    if hi < lo:
        raise ValueError(f"n_max must be >= n_min = {lo!r}, got {hi!r}")
    if n_log is not None:
        k = _count(n_log, "n_log", 2)
        out = np.geomspace(lo, hi, k)
        out[0], out[-1] = lo, hi
        return out
    for name, value in (("n_min", lo), ("n_max", hi)):
        if not value.is_integer():
            raise ValueError(f"{name} must be an integer unless n_log is given, got {value!r}")
    _count(int(hi - lo) + 1, "the number of exponents n_max - n_min + 1", 1)
    return np.arange(lo, hi + 1.0)


# ----------------------------------------------------------------------------- grid and maximiser
@dataclass(frozen=True)
class Grid:
    """How maxima are searched for: a dense grid per n, then zooms on the best bracket.

    Attributes
    ----------
    points : int
        Grid points per n over each domain (the whole lobe gets this many
        uniform in x, this many on [1 - widths s, 1) and this many with 1 - x
        log-spaced in [s/1000, 1), s = 1 - q).
    zoom_points : int
        Points of each re-gridding of the bracket around the best point (odd,
        so the best point so far is re-evaluated at the centre).
    zoom_steps : int
        Number of re-griddings; each shrinks the bracket (zoom_points - 1)/2 times.
    widths : float
        Extent of the whole lobe's second grid, in units of s.

    Examples
    --------
    >>> Grid().points
    1025
    >>> Grid(points=2)
    Traceback (most recent call last):
    ...
    ValueError: points must be an integer >= 3, got 2
    """

    points: int = 1025
    zoom_points: int = 17
    zoom_steps: int = 8
    widths: float = 40.0

    def __post_init__(self) -> None:
        for name in ("points", "zoom_points", "zoom_steps"):
            value = getattr(self, name)
            minimum = 0 if name == "zoom_steps" else 3
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
                raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
        if self.zoom_points % 2 == 0:
            raise ValueError(f"zoom_points must be odd, got {self.zoom_points!r}")
        if not (isinstance(self.widths, (int, float)) and math.isfinite(self.widths) and self.widths > 0):
            raise ValueError(f"widths must be a finite number > 0, got {self.widths!r}")

    def describe(self) -> str:
        """One sentence saying how the maxima were found (the JSON's ``grid``)."""
        shrink = (self.zoom_points - 1) // 2
        return (
            f"float64; per n, {self.points} uniform points on each domain (whole lobe: also "
            f"{self.points} on [1 - {self.widths:g} s, 1) and {self.points} with 1 - x log-spaced "
            f"in [s/1000, 1), s = 1 - 0.5**(1/n)); the bracket around the best grid point re-gridded "
            f"with {self.zoom_points} points {self.zoom_steps} times (each {shrink}x narrower); "
            "float16: every float16 value in [0, 1]"
        )


Objective = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _uniform(lo: np.ndarray, hi: np.ndarray, m: int, endpoint: bool = True) -> np.ndarray:
    frac = np.linspace(0.0, 1.0, m, endpoint=endpoint)
    return lo[:, None] + (hi - lo)[:, None] * frac


def _rows(values: np.ndarray, index: np.ndarray) -> np.ndarray:
    return np.take_along_axis(values, index[:, None], axis=1)[:, 0]


def _maximise(objective: Objective, points: np.ndarray, n: np.ndarray, grid: Grid):
    """Row-wise maximum of ``objective(x, n)`` over sorted ``points`` (N, M), refined by zooms.

    Returns ``(value, x)``, each (N,); NaN for rows with no finite point (empty domain).
    """
    nn = n[:, None]
    with np.errstate(all="ignore"):
        values = np.nan_to_num(objective(points, nn), nan=-np.inf, posinf=np.inf)
    m = points.shape[1]
    i = np.argmax(values, axis=1)
    best, where = _rows(values, i), _rows(points, i)
    a, b = _rows(points, np.maximum(i - 1, 0)), _rows(points, np.minimum(i + 1, m - 1))
    for _ in range(grid.zoom_steps):
        xs = _uniform(a, b, grid.zoom_points)
        with np.errstate(all="ignore"):
            vs = np.nan_to_num(objective(xs, nn), nan=-np.inf, posinf=np.inf)
        j = np.argmax(vs, axis=1)
        v = _rows(vs, j)
        better = v > best
        best, where = np.where(better, v, best), np.where(better, _rows(xs, j), where)
        a = _rows(xs, np.maximum(j - 1, 0))
        b = _rows(xs, np.minimum(j + 1, grid.zoom_points - 1))
    empty = best == -np.inf
    return np.where(empty, np.nan, best), np.where(empty, np.nan, where)


# ----------------------------------------------------------------------------- models and errors
def _evaluator(model: ResolvedModel, derivative: bool = False,
               clamp: bool = True) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """The model's numpy evaluator (its :class:`~cubicbrdf.lobes.LobeModel` ``value``), options bound.

    Called directly rather than through :func:`~cubicbrdf.lobe` so that the
    analysis always runs the reference numpy definitions, single-threaded and
    in any dtype (float16 included), whatever backend ``lobe`` would pick.
    ``clamp=False`` skips the clamp of x to [0, 1] (to show what the formula
    gives beyond 90 degrees).
    """
    options = model.options
    func = model.model.derivative if derivative else model.model.value
    if not clamp:
        return lambda x, n: func(np.asarray(x, dtype=np.float64), as_exponent(n), **options)
    return lambda x, n: func(as_cosine(x), as_exponent(n), **options)


def _check_models(models: Sequence[str] | None, default: str) -> tuple[ResolvedModel, ...]:
    """The models named (``MODEL`` or ``MODEL:FORM``, or resolved), resolved; None: the registry's models for
    ``default``. Their ``key`` is their one spelling, the key of the results."""
    if models is None:  # read when called: models registered after import take part
        models = _float16_models() if default == "float16" else models_tagged(default)
    elif isinstance(models, str):
        raise TypeError(f"models must be a sequence of model names, got the string {models!r}")
    return tuple(resolved_model(name, what="model") for name in models)


_exact = _evaluator(resolved_model("exact"))


def _relative(f: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """|f - ref| / ref; where ref = 0: 0 if f = 0 as well, else inf; NaN stays NaN."""
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(f - ref) / ref
    return np.where(ref > 0, rel, np.where(f == ref, 0.0, np.where(np.isnan(f) | np.isnan(ref), np.nan, np.inf)))


def _abs_error(model: ResolvedModel) -> Objective:
    f = _evaluator(model)
    return lambda x, n: np.abs(f(x, n) - _exact(x, n))


def _rel_error(model: ResolvedModel) -> Objective:
    f = _evaluator(model)
    return lambda x, n: _relative(f(x, n), _exact(x, n))


def _check_n(n: Any) -> np.ndarray:
    arr = np.atleast_1d(as_exponent(n))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"n must be a non-empty 1-d sequence of exponents, got shape {arr.shape}")
    return arr


@dataclass(frozen=True)
class ErrorCurve:
    """One error measure of one model over one domain: its maximum at every n.

    Attributes
    ----------
    model : str
        Model name, ``MODEL`` or ``MODEL:FORM`` (:func:`cubicbrdf.lobes.model_key`).
    measure : str
        ``"abs"`` or ``"rel"`` (fractions).
    n : numpy.ndarray
        The exponents.
    value : numpy.ndarray
        The maximum error at each n (NaN where the domain is empty, inf where
        the error is unbounded or float16 overflows).
    x : numpy.ndarray
        The cosine where each maximum occurs.
    """

    model: str
    measure: str
    n: np.ndarray
    value: np.ndarray
    x: np.ndarray

    @property
    def max(self) -> float:
        """The largest per-n maximum (NaN if every domain was empty)."""
        finite = ~np.isnan(self.value)
        return float(self.value[finite].max()) if finite.any() else math.nan

    @property
    def max_n(self) -> float:
        """The first n where :attr:`max` occurs (NaN if none)."""
        finite = ~np.isnan(self.value)
        if not finite.any():
            return math.nan
        return float(self.n[np.flatnonzero(self.value == self.max)[0]])


def _curve(model: str, measure: str, n: np.ndarray, objective: Objective,
           domain: Callable[[np.ndarray], np.ndarray], grid: Grid) -> ErrorCurve:
    values, xs = [], []
    for start in range(0, n.size, _BLOCK):
        block = n[start:start + _BLOCK]
        v, x = _maximise(objective, domain(block), block, grid)
        values.append(v)
        xs.append(x)
    return ErrorCurve(model, measure, n, np.concatenate(values), np.concatenate(xs))


def _epicentre_domain(grid: Grid) -> Callable[[np.ndarray], np.ndarray]:
    return lambda n: _uniform(split_point(n), np.ones_like(n), grid.points)


def epicentre_errors(n: Any, models: Sequence[str] | None = None,
                     grid: Grid = Grid()) -> dict[str, dict[str, ErrorCurve]]:
    r"""Maximum absolute and relative error of each model on the epicentre, for each n.

    .. math::

        e_{abs}(n) = \max_{x \in [q, 1]} |f(x) - x^n|, \qquad
        e_{rel}(n) = \max_{x \in [q, 1]} \frac{|f(x) - x^n|}{x^n}, \qquad q = 0.5^{1/n}

    Parameters
    ----------
    n : array_like
        Exponents, each finite and >= 1.
    models : sequence of str
        Model names (default: the registry's models tagged ``epicentre``).
    grid : Grid
        How the maxima are searched for.

    Returns
    -------
    dict
        ``{model: {"abs": ErrorCurve, "rel": ErrorCurve}}``.

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (the epicentre is their x^n >= 1/2).

    Examples
    --------
    >>> e = epicentre_errors([1, 25], models=["cubic"])
    >>> [round(float(v), 6) for v in e["cubic"]["abs"].value]
    [0.0, 0.004366]
    """
    n, models = _check_n(n), _check_models(models, "epicentre")
    domain = _epicentre_domain(grid)
    return {
        m.key: {"abs": _curve(m.key, "abs", n, _abs_error(m), domain, grid),
                "rel": _curve(m.key, "rel", n, _rel_error(m), domain, grid)}
        for m in models
    }


# ----------------------------------------------------------------------------- tail bands
@dataclass(frozen=True)
class TailBand:
    """The errors in one tail band (lo, hi), under its two readings.

    Attributes
    ----------
    lo, hi : float
        The band's limits.
    on_lobe : dict of ErrorCurve
        Relative error on :math:`\\{x : lo < x^n < hi\\}` (the paper's reading).
    on_model : dict of ErrorCurve
        Relative error on :math:`\\{x : lo < f(x) < hi\\}`, f the model itself
        (the other reading; NaN where that set is empty).
    absolute : dict of ErrorCurve
        Absolute error on :math:`\\{x : lo < x^n < hi\\}`.
    """

    lo: float
    hi: float
    on_lobe: dict[str, ErrorCurve]
    on_model: dict[str, ErrorCurve]
    absolute: dict[str, ErrorCurve]


def _lobe_band(lo: float, hi: float, grid: Grid) -> Callable[[np.ndarray], np.ndarray]:
    # {x : lo < x^n < hi} = (lo^(1/n), hi^(1/n)); its closure is gridded.
    return lambda n: _uniform(np.exp(math.log(lo) / n), np.exp(math.log(hi) / n), grid.points)


def _level_crossing(model: ResolvedModel, level: float, n: np.ndarray, steps: int = 64) -> np.ndarray:
    """The x in [0, 1] where the (increasing) model reaches ``level``; 0 if it starts above."""
    f = _evaluator(model)
    a, b = np.zeros_like(n), np.ones_like(n)
    for _ in range(steps):
        mid = 0.5 * (a + b)
        below = f(mid, n) < level
        a, b = np.where(below, mid, a), np.where(below, b, mid)
    return np.where(f(np.zeros_like(n), n) >= level, 0.0, b)


def _model_band(model: ResolvedModel, lo: float, hi: float, grid: Grid) -> Callable[[np.ndarray], np.ndarray]:
    def domain(n: np.ndarray) -> np.ndarray:
        a, b = _level_crossing(model, lo, n), _level_crossing(model, hi, n)
        a = np.where(a < b, a, np.nan)  # empty band: no point at all
        return _uniform(a, b, grid.points)
    return domain


def _check_bands(bands: Sequence[tuple[float, float]]) -> tuple[tuple[float, float], ...]:
    out = []
    for band in bands:
        lo, hi = (float(v) for v in band)
        if not 0 < lo < hi <= 1:
            raise ValueError(f"each band must be (lo, hi) with 0 < lo < hi <= 1, got {band!r}")
        out.append((lo, hi))
    return tuple(out)


def tail_band_errors(n: Any, bands: Sequence[tuple[float, float]] = TAIL_BANDS,
                     models: Sequence[str] | None = None, grid: Grid = Grid()) -> tuple[TailBand, ...]:
    r"""Relative (and absolute) error of each model in each tail band, for each n.

    .. math::

        e_{rel}(n) = \sup_{lo < x^n < hi} \frac{|f(x) - x^n|}{x^n}
        \quad\text{(and the same over } lo < f(x) < hi \text{)}

    The supremum over the open band is the maximum over its closure (the
    error is continuous); the band read on f assumes f increasing, as all
    :data:`TAIL_MODELS` are.

    Parameters
    ----------
    n : array_like
        Exponents, each finite and >= 1.
    bands : sequence of (lo, hi)
        Bands on the lobe value, 0 < lo < hi <= 1 (default :data:`TAIL_BANDS`).
    models : sequence of str
        Model names (default: those tagged ``tail``).
    grid : Grid
        How the maxima are searched for.

    Returns
    -------
    tuple of TailBand

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (their bands 0.42/0.37/0.27 to 0.5).

    Examples
    --------
    >>> (band,) = tail_band_errors([25], bands=[(0.42, 0.5)], models=["tail"])
    >>> round(float(band.on_lobe["tail"].value[0]), 5)
    0.0132
    """
    n, models, bands = _check_n(n), _check_models(models, "tail"), _check_bands(bands)
    out = []
    for lo, hi in bands:
        on_lobe = _lobe_band(lo, hi, grid)
        out.append(TailBand(
            lo, hi,
            on_lobe={m.key: _curve(m.key, "rel", n, _rel_error(m), on_lobe, grid) for m in models},
            on_model={m.key: _curve(m.key, "rel", n, _rel_error(m), _model_band(m, lo, hi, grid), grid)
                      for m in models},
            absolute={m.key: _curve(m.key, "abs", n, _abs_error(m), on_lobe, grid) for m in models},
        ))
    return tuple(out)


# ----------------------------------------------------------------------------- whole lobe
def _whole_lobe_domain(grid: Grid) -> Callable[[np.ndarray], np.ndarray]:
    def domain(n: np.ndarray) -> np.ndarray:
        s = split_gap(n)
        zeros, ones = np.zeros_like(n), np.ones_like(n)
        uniform = _uniform(zeros, ones, grid.points)
        near = _uniform(np.maximum(0.0, 1.0 - grid.widths * s), ones, grid.points, endpoint=False)
        u = np.exp(_uniform(np.log(s * 1e-3), zeros, grid.points, endpoint=False))
        return np.sort(np.concatenate([uniform, near, 1.0 - u], axis=1), axis=1)
    return domain


def whole_lobe_errors(n: Any, models: Sequence[str] | None = None,
                      grid: Grid = Grid()) -> dict[str, ErrorCurve]:
    r"""Maximum absolute error of each model over the whole lobe, for each n.

    .. math:: e(n) = \max_{x \in [0, 1]} |f(x) - x^n|

    Parameters
    ----------
    n : array_like
        Exponents, each finite and >= 1.
    models : sequence of str
        Model names (default: those tagged ``whole_lobe``).
    grid : Grid
        How the maxima are searched for.

    Returns
    -------
    dict of ErrorCurve

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> e = whole_lobe_errors([25], models=["combined", "cubic"])
    >>> round(float(e["combined"].value[0]), 4), round(float(e["cubic"].value[0]), 2)
    (0.0967, 22.88)
    """
    n, models = _check_n(n), _check_models(models, "whole_lobe")
    domain = _whole_lobe_domain(grid)
    return {m.key: _curve(m.key, "abs", n, _abs_error(m), domain, grid) for m in models}


# ----------------------------------------------------------------------------- float16
def _float16_cosines() -> np.ndarray:
    """Every float16 value in [0, 1], increasing (0x0000 .. 0x3C00)."""
    return np.arange(0, 0x3C01, dtype=np.uint16).view(np.float16)


def _float16_block(model: ResolvedModel, n: np.ndarray) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """Per-n maximum float16 errors, with where: arithmetic only, and with the cosine rounded too.

    The second error compares f16(v) with :math:`x^n` over the whole rounding
    cell of each float16 value v; :math:`x^n` is monotone, so the worst x of a
    cell is one of its two edges (the midpoints between float16 neighbours).
    """
    f = _evaluator(model)
    v16 = _float16_cosines()
    v64 = v16.astype(np.float64)
    edges = np.concatenate([[0.0], 0.5 * (v64[:-1] + v64[1:]), [1.0]])[None, :]
    nn = n[:, None]
    with np.errstate(all="ignore"):
        got = f(v16[None, :], nn).astype(np.float64)
        overflow = ~np.isfinite(got)
        arithmetic = np.where(overflow, np.inf, np.abs(got - f(v64[None, :], nn)))
        exact_at_edges = _exact(edges, nn)
        below, above = np.abs(got - exact_at_edges[:, :-1]), np.abs(got - exact_at_edges[:, 1:])
        rounded = np.where(overflow, np.inf, np.maximum(below, above))
        rounded_x = np.where(below >= above, edges[:, :-1], edges[:, 1:])
    i, j = np.argmax(arithmetic, axis=1), np.argmax(rounded, axis=1)
    return (_rows(arithmetic, i), v64[i]), (_rows(rounded, j), _rows(np.broadcast_to(rounded_x, rounded.shape), j))


def _float16_curves(n: np.ndarray,
                    models: tuple[ResolvedModel, ...]) -> tuple[dict[str, ErrorCurve], dict[str, ErrorCurve]]:
    arithmetic: dict[str, ErrorCurve] = {}
    rounded: dict[str, ErrorCurve] = {}
    for m in models:
        parts = [_float16_block(m, n[i:i + _BLOCK]) for i in range(0, n.size, _BLOCK)]
        for which, target in enumerate((arithmetic, rounded)):
            target[m.key] = ErrorCurve(m.key, "abs", n, np.concatenate([p[which][0] for p in parts]),
                                   np.concatenate([p[which][1] for p in parts]))
    return arithmetic, rounded


def float16_errors(n: Any, models: Sequence[str] | None = None,
                   against: str = "model") -> dict[str, ErrorCurve]:
    r"""Whole-lobe maximum absolute error of each model evaluated in float16 (numpy), per n.

    ``against="model"`` (the default, the JSON's ``float16``): the rounding
    error of the arithmetic alone,

    .. math:: e(n) = \max_{v \in \mathbb{F}_{16} \cap [0, 1]} |f_{16}(v) - f_{64}(v)|,

    :math:`f_{16}` the model evaluated with float16 input (so float16
    coefficients and arithmetic, as a mediump uniform and ALU would give),
    :math:`f_{64}` the same model in float64 at the same v. ``against="exact"``:
    what a float16 pipeline really delivers, the cosine rounded to float16 too,

    .. math:: e(n) = \max_{x \in [0, 1]} |f_{16}(\mathrm{fl}_{16}(x)) - x^n|,

    which adds the model's own error and the rounding of the cosine (the
    latter alone is what ``exact`` shows). Both are exhaustive over the 15361
    float16 values in [0, 1], so exact; a non-finite float16 result
    (overflow) counts as an infinite error.

    Parameters
    ----------
    n : array_like
        Exponents, each finite and >= 1.
    models : sequence of str
        Model names (default: those tagged ``float16``).
    against : {"model", "exact"}
        The reference, as above.

    Returns
    -------
    dict of ErrorCurve

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (the paper is silent on precision).

    Examples
    --------
    >>> e = float16_errors([1, 25], models=["exact"])
    >>> [round(float(v), 6) for v in e["exact"].value]  # n = 1 is exact; then below half an ulp of 1
    [0.0, 0.000234]
    >>> e = float16_errors([256], models=["exact"], against="exact")
    >>> round(float(e["exact"].value[0]), 3)  # the rounding of the cosine alone
    0.061
    """
    n, models = _check_n(n), _check_models(models, "float16")
    against = check_choice(against, ("model", "exact"), what="reference")
    return _float16_curves(n, models)[0 if against == "model" else 1]


# ----------------------------------------------------------------------------- the cubic outside its zone
@dataclass(frozen=True)
class CubicOutside:
    """What the paper's cubic does where it is not meant to be used, x in [0, q].

    Attributes
    ----------
    n : numpy.ndarray
        The exponents.
    min_value, min_x : numpy.ndarray
        Smallest value of the cubic on [0, q] and where (negative: the cubic
        dips below zero).
    max_value, max_x : numpy.ndarray
        Largest value on [0, q] and where (above 1/2 = f(q): it overshoots).
    min_slope : numpy.ndarray
        Smallest derivative on [0, q] (negative: the cubic is not monotone there).
    behind_max : numpy.ndarray
        Largest value of the cubic at the cosines of [-1, 0] (angles beyond
        90 degrees), as an unclamped evaluation would give (negative: it is
        negative for every such angle). The library clamps x to [0, 1], so
        this is never seen through :func:`cubicbrdf.lobe`.
    """

    n: np.ndarray
    min_value: np.ndarray
    min_x: np.ndarray
    max_value: np.ndarray
    max_x: np.ndarray
    min_slope: np.ndarray
    behind_max: np.ndarray


def cubic_outside_epicentre(n: Any, grid: Grid = Grid()) -> CubicOutside:
    r"""Extremes of the paper's cubic and of its slope on :math:`[0, q]`, for each n (its Fig. 4).

    .. math::

        \min_{[0,q]} f, \quad \max_{[0,q]} f, \quad \min_{[0,q]} f', \quad \max_{[-1,0)} f,
        \qquad f(x) = a x^3 + b x^2 + c x, \quad q = 0.5^{1/n}

    Parameters
    ----------
    n : array_like
        Exponents, each finite and >= 1.
    grid : Grid
        How the extremes are searched for.

    Returns
    -------
    CubicOutside

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 4.

    Examples
    --------
    >>> c = cubic_outside_epicentre([2.5, 25])
    >>> [round(float(v), 5) for v in c.min_value], [round(float(v), 2) for v in c.max_value]
    ([-0.00313, 0.0], [0.5, 22.88])
    >>> bool(c.behind_max[1] < 0)  # negative at every angle beyond 90 degrees
    True
    """
    n = _check_n(n)

    def domain(block: np.ndarray) -> np.ndarray:
        return _uniform(np.zeros_like(block), split_point(block), grid.points)

    def run(objective: Objective) -> ErrorCurve:
        return _curve("cubic", "value", n, objective, domain, grid)

    def behind(block: np.ndarray) -> np.ndarray:
        # x in [-1, -tiny]: x = 0 itself (f = 0) would hide the sign just below it.
        return _uniform(-np.ones_like(block), np.full_like(block, -1e-9), grid.points)

    cubic = resolved_model("cubic")
    value, derivative = _evaluator(cubic), _evaluator(cubic, derivative=True)
    unclamped = _evaluator(cubic, clamp=False)
    low = run(lambda x, m: -value(x, m))
    high = run(value)
    slope = run(lambda x, m: -derivative(x, m))
    back = _curve("cubic", "value", n, unclamped, behind, grid)
    return CubicOutside(n, -low.value, low.x, high.value, high.x, -slope.value, back.value)


# ----------------------------------------------------------------------------- the report
@dataclass(frozen=True)
class AccuracyReport:
    """Everything :func:`analyze` measures, per n, with the JSON view of it.

    Attributes
    ----------
    n : numpy.ndarray
        The exponents.
    integer_n : bool
        Whether the exponents are every integer of a range (JSON writes them as ints).
    grid : Grid
        How the maxima were found.
    epicentre : dict
        ``{model: {"abs": ErrorCurve, "rel": ErrorCurve}}`` (:func:`epicentre_errors`).
    tail_bands : tuple of TailBand
        (:func:`tail_band_errors`).
    whole_lobe : dict of ErrorCurve
        (:func:`whole_lobe_errors`).
    float16 : dict of ErrorCurve
        float16 against the same model in float64 (:func:`float16_errors`).
    float16_input : dict of ErrorCurve
        float16 with the cosine rounded to float16 too, against :math:`x^n`
        at the true cosine (:func:`float16_errors` ``against="exact"``).
    cubic_outside : CubicOutside
        (:func:`cubic_outside_epicentre`).
    """

    n: np.ndarray
    integer_n: bool
    grid: Grid
    epicentre: dict[str, dict[str, ErrorCurve]]
    tail_bands: tuple[TailBand, ...]
    whole_lobe: dict[str, ErrorCurve]
    float16: dict[str, ErrorCurve]
    float16_input: dict[str, ErrorCurve]
    cubic_outside: CubicOutside

    def schlick_over_cubic(self, measure: str) -> float:
        """Schlick's epicentre maximum over the whole range divided by the cubic's (``"abs"`` or ``"rel"``).

        One ratio of two maxima, not a per-n ratio (the cubic is exact at n = 1, 2, 3):
        ``inf`` when the cubic is exact over the whole range and Schlick is not,
        ``nan`` when both are (``null`` in :meth:`to_json`).
        """
        measure = check_choice(measure, ("abs", "rel"), what="measure")
        schlick, cubic = self.epicentre["schlick"][measure].max, self.epicentre["cubic"][measure].max
        if cubic == 0.0:  # the cubic is exact over the whole range (n in {1, 2, 3} only)
            return math.inf if schlick > 0.0 else math.nan
        return schlick / cubic

    def _n_out(self, value: float) -> int | float | None:
        if math.isnan(value):
            return None
        return int(value) if self.integer_n else value

    def to_json(self) -> dict[str, Any]:
        """The report as the JSON document of ``cubicbrdf analyze --json`` (non-finite values as null)."""
        def num(value: float) -> float | None:
            return value if math.isfinite(value) else None

        def entry(curve: ErrorCurve, key: str) -> dict[str, Any]:
            return {f"max_{key}": num(curve.max), f"max_{key}_n": self._n_out(curve.max_n)}

        return {
            "n_min": self._n_out(float(self.n[0])),
            "n_max": self._n_out(float(self.n[-1])),
            "grid": self.grid.describe() + ("" if self.integer_n else f"; n: {self.n.size} log-spaced values"),
            "epicentre": {m: {**entry(c["abs"], "abs"), **entry(c["rel"], "rel")}
                          for m, c in self.epicentre.items()},
            "schlick_over_cubic_max_abs": num(self.schlick_over_cubic("abs")),
            "schlick_over_cubic_max_rel": num(self.schlick_over_cubic("rel")),
            "tail_bands": [{"lo": b.lo, "hi": b.hi, **{m: entry(c, "rel") for m, c in b.on_lobe.items()}}
                           for b in self.tail_bands],
            "whole_lobe": {m: entry(c, "abs") for m, c in self.whole_lobe.items()},
            "float16": {m: entry(c, "abs") for m, c in self.float16.items()},
        }


def analyze(n_min: Any = 1, n_max: Any = 256, n_log: Any = None, grid: Grid = Grid()) -> AccuracyReport:
    r"""Measure every model against :math:`x^n` over a range of exponents (``cubicbrdf analyze``).

    Runs :func:`epicentre_errors`, :func:`tail_band_errors`,
    :func:`whole_lobe_errors`, :func:`float16_errors` (arithmetic only, and
    with the cosine rounded too) and :func:`cubic_outside_epicentre` over
    :func:`exponents` ``(n_min, n_max, n_log)``.

    Parameters
    ----------
    n_min, n_max : float
        The range of exponents (integers unless ``n_log`` is given).
    n_log : int, optional
        Use this many log-spaced real exponents instead of every integer.
    grid : Grid
        How the maxima are searched for.

    Returns
    -------
    AccuracyReport

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> r = analyze(1, 4)
    >>> r.to_json()["epicentre"]["cubic"]["max_abs_n"]
    4
    >>> round(r.to_json()["epicentre"]["cubic"]["max_abs"], 6)
    0.000566
    """
    if not isinstance(grid, Grid):
        raise TypeError(f"grid must be a Grid, got {grid!r} ({type(grid).__name__})")
    n = exponents(n_min, n_max, n_log)
    float16, float16_input = _float16_curves(n, _check_models(None, "float16"))
    return AccuracyReport(
        n=n,
        integer_n=n_log is None,
        grid=grid,
        epicentre=epicentre_errors(n, grid=grid),
        tail_bands=tail_band_errors(n, grid=grid),
        whole_lobe=whole_lobe_errors(n, grid=grid),
        float16=float16,
        float16_input=float16_input,
        cubic_outside=cubic_outside_epicentre(n, grid=grid),
    )


def first_n_above(curve: ErrorCurve, bound: float) -> float | None:
    """The first n of ``curve`` whose error exceeds ``bound`` (None if none does).

    Examples
    --------
    >>> e = epicentre_errors([1, 50, 100, 150], models=["cubic"])
    >>> first_n_above(e["cubic"]["rel"], 0.0067)
    150.0
    >>> first_n_above(e["cubic"]["abs"], 0.0067) is None
    True
    """
    above = np.flatnonzero(curve.value > bound)
    return float(curve.n[above[0]]) if above.size else None
