r"""Figures of the lobe models and of their errors (matplotlib, no window ever opened).

The paper's figures rebuilt from the library's models, and the ones it lacks.
Every function returns ``(Figure, Axes)`` (an array of Axes for the
multi-panel :func:`plot_error_vs_angle`), saves to ``filename`` when given
(one path or several, the format taken from each suffix), and builds its
figure with :class:`matplotlib.figure.Figure` directly: no pyplot, no global
figure list, no GUI backend.

==========================================  ===================================================
function                                    figure
==========================================  ===================================================
:func:`plot_schlick_phong_lobes`            paper's Fig. 1: Schlick's and Phong's lobes against the angle
:func:`plot_cubic_vs_exact`                 paper's Fig. 2: the cubic against :math:`x^n` (n = 25)
:func:`plot_cubic_error_vs_n`               paper's Fig. 3: the cubic's maximum errors against n
:func:`plot_cubic_outside_epicentre`        paper's Fig. 4: the cubic where :math:`x^n < 1/2`
:func:`plot_combined`                       paper's Fig. 5: gg and its two pieces (n = 25)
:func:`plot_whole_lobe_error_vs_n`          every model's whole-lobe error against n
:func:`plot_error_vs_angle`                 error against the angle for several n
:func:`plot_attenuation_relative_error`     relative error in the attenuation zone, log axes
:func:`plot_float16_error_vs_n`             float16 rounding error against n
:func:`plot_throughput`                     benchmark: CPU throughput per model and backend
:func:`plot_frame_times`                    benchmark: frame time against the number of lights

:func:`write_figures` writes them all (PNG and SVG) for ``cubicbrdf analyze --figures``.

References
----------
O. N. Romanyuk, A. V. Snihur, O. V. Romanyuk, L. G. Koval, Ye. K. Zavalniuk,
"Approximation of the distribution function of the reflectiveness of the
surface by the third-degree polynom", Optoelectronic Information-Power
Technologies 46(2):37-43, 2023, doi:10.31649/1681-7893-2023-46-2-37-43.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._checks import check_choice
from .analysis import PAPER_EPICENTRE_BOUND, PAPER_TAIL_BOUNDS, AccuracyReport
from .coefficients import split_point
from collections.abc import Mapping

from .lobes import ResolvedModel, lobe, models_tagged, resolved_model, variants
from ._optional import require

require("matplotlib", extra="plots", feature="cubicbrdf.plotting")  # one clear error, not a bare ModuleNotFoundError
from matplotlib import rc_context  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

__all__ = [
    "FIGURES",
    "FORMATS",
    "plot_attenuation_relative_error",
    "plot_combined",
    "plot_cubic_error_vs_n",
    "plot_cubic_outside_epicentre",
    "plot_cubic_vs_exact",
    "plot_error_vs_angle",
    "plot_float16_error_vs_n",
    "plot_frame_times",
    "plot_throughput",
    "plot_schlick_phong_lobes",
    "plot_whole_lobe_error_vs_n",
    "write_figures",
]

class _Colours(Mapping):
    """Model (``MODEL`` or ``MODEL:FORM``) -> its colour, read from the registry (:attr:`LobeModel.colours`)."""

    def __getitem__(self, key: str) -> str:
        choice = _parse(key)
        return choice.model.colour(_named_form(choice))

    def __iter__(self):
        return iter(variants())

    def __len__(self) -> int:
        return len(variants())


def _parse(key: str) -> ResolvedModel:
    try:
        return resolved_model(key, what="model")
    except (ValueError, TypeError):
        raise KeyError(key) from None


def _named_form(choice: ResolvedModel) -> str:
    """The form the model's spelling names: ``""`` for the bare name (the stable form, or none)."""
    return "" if choice.key == choice.name else choice.form


COLOURS: Mapping[str, str] = _Colours()
"""One colour per model and form, the same in every figure (declared by each model)."""

FORMATS = ("png", "svg", "pdf")
"""File formats :func:`write_figures` accepts."""

_RC = {"svg.fonttype": "none", "svg.hashsalt": "cubicbrdf"}

FigureAxes = tuple[Figure, Any]


def _emphasised() -> set[str]:
    """Models drawn with a wide line: the reference, the paper's combined lobe (lobe's default), the recommended."""
    return {*models_tagged("reference"), *models_tagged("recommended"), "combined"}


def _label(model: str) -> str:
    choice = resolved_model(model, what="model")
    form = _named_form(choice)
    return choice.model.label + (f", paper's {form} form" if form else "")


def _figure(ncols: int = 1, nrows: int = 1, size: tuple[float, float] = (7.0, 4.4)) -> tuple[Figure, Any]:
    fig = Figure(figsize=size, layout="constrained")
    return fig, fig.subplots(nrows, ncols, squeeze=True)


def _save(fig: Figure, filename: str | os.PathLike | Sequence[str | os.PathLike] | None) -> None:
    if filename is None:
        return
    names = [filename] if isinstance(filename, (str, os.PathLike)) else list(filename)
    with rc_context(_RC):
        for name in names:
            path = Path(name)
            metadata = {"Date": None} if path.suffix.lower() == ".svg" else None
            fig.savefig(path, dpi=150, metadata=metadata)


def _angles(max_degrees: float = 90.0, points: int = 2001) -> tuple[np.ndarray, np.ndarray]:
    degrees = np.linspace(0.0, max_degrees, points)
    return degrees, np.cos(np.radians(degrees))


def _split_degrees(n: float) -> float:
    return float(np.degrees(np.arccos(split_point(n))))


def _finish(ax: Axes, title: str, xlabel: str, ylabel: str, legend: bool = True, **legend_options: Any) -> None:
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if legend:
        ax.legend(**{"fontsize": 8, **legend_options})


_ANGLE = "angle between N and H, arccos x (degrees)"
_VALUE = "lobe value (fraction of the peak)"


# ----------------------------------------------------------------------------- the paper's figures
def plot_schlick_phong_lobes(n_values: Sequence[float] = (5, 25, 100), filename: Any = None) -> FigureAxes:
    r"""The paper's Fig. 1: Phong's :math:`x^n` and Schlick's :math:`x / (n - n x + x)` against the angle.

    Parameters
    ----------
    n_values : sequence of float
        Exponents to draw.
    filename : path or sequence of paths, optional
        Where to save the figure (format from the suffix).

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 1; Schlick (1994).

    Examples
    --------
    >>> fig, ax = plot_schlick_phong_lobes()
    >>> ax.get_title()
    "Fig. 1 rebuilt: Phong's and Schlick's lobes"
    """
    fig, ax = _figure()
    degrees, x = _angles()
    for i, n in enumerate(n_values):
        colour = f"C{i}"
        ax.plot(degrees, lobe(x, n, "exact"), color=colour, label=f"Phong x^n, n = {n:g}")
        ax.plot(degrees, lobe(x, n, "schlick"), color=colour, ls="--", label=f"Schlick, n = {n:g}")
    _finish(ax, "Fig. 1 rebuilt: Phong's and Schlick's lobes", _ANGLE, _VALUE)
    _save(fig, filename)
    return fig, ax


def plot_cubic_vs_exact(n: float = 25, filename: Any = None) -> FigureAxes:
    r"""The paper's Fig. 2: the cubic against :math:`x^n`, over the whole angle range.

    The epicentre (:math:`x^n \ge 1/2`) is shaded; outside it the cubic is
    drawn as far as the axis goes and its off-scale maximum is written on the plot.

    Parameters
    ----------
    n : float
        The exponent (the paper's figure uses 25).
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 2.

    Examples
    --------
    >>> fig, ax = plot_cubic_vs_exact(25)
    >>> [float(v) for v in ax.get_ylim()]
    [-0.05, 1.6]
    """
    fig, ax = _figure()
    degrees, x = _angles()
    cubic = lobe(x, n, "cubic")
    split = _split_degrees(n)
    ax.axvspan(0, split, color="0.9", label=f"epicentre x^n >= 1/2 (angle <= {split:.1f} deg)")
    ax.plot(degrees, lobe(x, n, "exact"), color=COLOURS["exact"], label=f"exact x^n, n = {n:g}")
    ax.plot(degrees, cubic, color=COLOURS["cubic"], label="the paper's cubic")
    top = int(np.argmax(cubic))
    if cubic[top] > 1.6:
        ax.annotate(f"cubic peaks at {cubic[top]:.1f}\nat {degrees[top]:.0f} deg (off scale)",
                    xy=(degrees[top], 1.55), xytext=(degrees[top] - 25, 1.25),
                    arrowprops={"arrowstyle": "->"}, fontsize=8)
    ax.set_ylim(-0.05, 1.6)
    _finish(ax, f"Fig. 2 rebuilt: the cubic against x^n, n = {n:g}", _ANGLE, _VALUE)
    _save(fig, filename)
    return fig, ax


def plot_cubic_error_vs_n(report: AccuracyReport, filename: Any = None) -> FigureAxes:
    r"""The paper's Fig. 3: the cubic's maximum absolute and relative epicentre errors against n.

    .. math:: \max_{[q,1]} |f - x^n| \quad\text{and}\quad \max_{[q,1]} |f - x^n| / x^n

    with the paper's claimed bound 0.0067 drawn across.

    Parameters
    ----------
    report : AccuracyReport
        From :func:`cubicbrdf.analysis.analyze`.
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 3.

    Examples
    --------
    >>> from cubicbrdf.analysis import analyze
    >>> fig, ax = plot_cubic_error_vs_n(analyze(1, 8))
    >>> len(ax.get_lines())
    3
    """
    fig, ax = _figure()
    curves = report.epicentre["cubic"]
    ax.plot(curves["abs"].n, curves["abs"].value, color=COLOURS["cubic"], label="maximum absolute error")
    ax.plot(curves["rel"].n, curves["rel"].value, color=COLOURS["cubic"], ls="--",
            label="maximum relative error")
    ax.axhline(PAPER_EPICENTRE_BOUND, color="k", lw=0.8, ls=":", label="the paper's bound 0.0067")
    ax.set_xlim(report.n[0], report.n[-1])
    ax.set_ylim(0, None)
    _finish(ax, "Fig. 3 rebuilt: the cubic's error in the epicentre x^n >= 1/2",
            "specular exponent n", "error (fraction; 0.01 = 1 %)")
    _save(fig, filename)
    return fig, ax


def plot_cubic_outside_epicentre(n_values: Sequence[float] = (2.5, 4, 6, 8, 25, 256),
                                 filename: Any = None) -> FigureAxes:
    r"""The paper's Fig. 4: what the cubic does where :math:`x^n < 1/2` (symmetric-log axis).

    Each curve is the cubic over the whole x range; a dot marks its split
    point q, left of which it is not meant to be used. The axis is linear
    within :math:`\pm 10^{-4}`, so that small negative values stay visible.

    Parameters
    ----------
    n_values : sequence of float
        Exponents to draw.
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 4.

    Examples
    --------
    >>> fig, ax = plot_cubic_outside_epicentre((4, 25))
    >>> ax.get_yscale()
    'symlog'
    """
    fig, ax = _figure()
    x = np.linspace(0.0, 1.0, 4001)
    for i, n in enumerate(n_values):
        colour = f"C{i}"
        ax.plot(x, lobe(x, n, "cubic"), color=colour, label=f"cubic, n = {n:g}")
        ax.plot(x, lobe(x, n, "exact"), color=colour, ls=":", lw=0.8)
        q = float(split_point(n))
        ax.plot([q], [0.5], "o", color=colour, ms=4)
    ax.plot([], [], color="0.4", ls=":", lw=0.8, label="exact x^n (same colour)")
    ax.plot([], [], "o", color="0.4", ms=4, label="split point q, x^n = 1/2")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_yscale("symlog", linthresh=1e-4)
    ax.set_ylim(-1e-2, None)
    _finish(ax, "Fig. 4 rebuilt: the cubic outside its epicentre (x < q)",
            "cosine x = N.H (dimensionless)", "cubic value (fraction of the peak, symlog)")
    _save(fig, filename)
    return fig, ax


def plot_combined(n: float = 25, filename: Any = None) -> FigureAxes:
    r"""The paper's Fig. 5: the combined gg with its pieces f (cubic) and g (tail) against :math:`x^n`.

    Parameters
    ----------
    n : float
        The exponent (the paper's figure uses 25).
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43, Fig. 5.

    Examples
    --------
    >>> fig, ax = plot_combined(25)
    >>> ax.get_title()
    'Fig. 5 rebuilt: the combined gg and its pieces, n = 25'
    """
    fig, ax = _figure()
    split = _split_degrees(n)
    degrees, x = _angles(min(90.0, 4.0 * split))
    inside = degrees <= split
    cubic, tail = lobe(x, n, "cubic"), lobe(x, n, "tail")
    ax.plot(degrees, lobe(x, n, "exact"), color=COLOURS["exact"], label=f"exact x^n, n = {n:g}")
    ax.plot(degrees, lobe(x, n, "combined"), color=COLOURS["combined"], lw=3, alpha=0.5,
            label="combined gg")
    ax.plot(degrees[inside], cubic[inside], color=COLOURS["cubic"], label="cubic f (used for x >= q)")
    ax.plot(degrees[~inside], tail[~inside], color=COLOURS["tail"], label="tail g (used for x < q)")
    ax.plot(degrees[~inside], cubic[~inside], color=COLOURS["cubic"], ls=":", lw=0.8)
    ax.plot(degrees[inside], tail[inside], color=COLOURS["tail"], ls=":", lw=0.8)
    ax.axvline(split, color="0.5", lw=0.8, ls="--", label=f"split, x^n = 1/2 ({split:.1f} deg)")
    ax.set_ylim(0, 1.05)
    _finish(ax, f"Fig. 5 rebuilt: the combined gg and its pieces, n = {n:g}", _ANGLE, _VALUE)
    _save(fig, filename)
    return fig, ax


# ----------------------------------------------------------------------------- beyond the paper
def _plot_curves(ax: Axes, curves: dict, models: Sequence[str]) -> None:
    for m in models:
        c = curves[m]
        value = np.where(c.value > 0, c.value, np.nan)  # exact zeros cannot sit on a log axis
        wide = {"lw": 2.5, "zorder": 3} if m == "combined" else {}  # the paper's model on top
        ax.plot(c.n, value, color=COLOURS.get(m), label=_label(m), **wide)
    ax.set_yscale("log")


def plot_whole_lobe_error_vs_n(report: AccuracyReport, filename: Any = None) -> FigureAxes:
    r"""Every model's maximum absolute error over the whole lobe, :math:`\max_{[0,1]} |f - x^n|`, against n.

    Parameters
    ----------
    report : AccuracyReport
        From :func:`cubicbrdf.analysis.analyze`.
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> from cubicbrdf.analysis import analyze
    >>> fig, ax = plot_whole_lobe_error_vs_n(analyze(1, 8))
    >>> ax.get_yscale()
    'log'
    """
    fig, ax = _figure()
    _plot_curves(ax, report.whole_lobe, list(report.whole_lobe))
    ax.set_xlim(report.n[0], report.n[-1])
    ax.set_ylim(1e-4, None)  # below that only the exact cases (n = 1 etc.), which are rounding noise
    _finish(ax, "Maximum absolute error over the whole lobe x in [0, 1]",
            "specular exponent n", "max |f - x^n| (fraction of the peak, log)",
            fontsize=7, ncol=2)
    _save(fig, filename)
    return fig, ax


def plot_error_vs_angle(n_values: Sequence[float] = (5, 25, 100, 256),
                        models: Sequence[str] | None = None, filename: Any = None) -> FigureAxes:
    r"""Signed error :math:`f(x) - x^n` against the angle, one panel per n.

    Each panel spans the angles where :math:`x^n \ge 10^{-3}` (and a little
    beyond); the split angle is marked.

    Parameters
    ----------
    n_values : sequence of float
        Exponents, one panel each (2 columns).
    models : sequence of str, optional
        Models to draw (default: those tagged ``error_plots``).
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, numpy.ndarray of Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> fig, axes = plot_error_vs_angle((5, 25))
    >>> axes.shape
    (2,)
    """
    models = models_tagged("error_plots") if models is None else models
    rows = (len(n_values) + 1) // 2
    fig, axes = _figure(ncols=min(2, len(n_values)), nrows=rows, size=(8.0, 3.2 * rows + 0.6))
    axes = np.atleast_1d(axes)
    for ax, n in zip(axes.flat, n_values):
        reach = float(np.degrees(np.arccos(1e-3 ** (1.0 / n))))
        degrees, x = _angles(min(90.0, 1.2 * reach), 1501)
        exact = lobe(x, n, "exact")
        for m in models:
            ax.plot(degrees, lobe(x, n, m) - exact, color=COLOURS.get(m), label=_label(m))
        ax.axvline(_split_degrees(n), color="0.5", lw=0.8, ls="--")
        ax.axhline(0.0, color="k", lw=0.6)
        _finish(ax, f"n = {n:g} (dashed: x^n = 1/2)", _ANGLE, "f - x^n (fraction of the peak)", legend=False)
    for ax in list(axes.flat)[len(n_values):]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("Error of each model against the exact lobe, by angle")
    _save(fig, filename)
    return fig, axes


def plot_attenuation_relative_error(n: float = 25, models: Sequence[str] = ("tail", "schlick", "sg", "power_k4"),
                                    filename: Any = None) -> FigureAxes:
    r"""Relative error :math:`|f - x^n| / x^n` in the attenuation zone, against the lobe value, log axes.

    The horizontal axis is the lobe value :math:`x^n` from 1/2 (the split
    point) down to :math:`10^{-3}`; the paper's three bands and their claimed
    bounds (1 %, 3 %, 10 %) are drawn as a step line.

    Parameters
    ----------
    n : float
        The exponent (the paper's Fig. 5 uses 25).
    models : sequence of str
        Models to draw.
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (the tail bands).

    Examples
    --------
    >>> fig, ax = plot_attenuation_relative_error(25)
    >>> ax.get_xscale(), ax.get_yscale()
    ('log', 'log')
    """
    fig, ax = _figure()
    level = np.geomspace(0.5, 1e-3, 2001)
    x = level ** (1.0 / n)
    exact = lobe(x, n, "exact")
    for m in models:
        rel = np.abs(lobe(x, n, m) - exact) / exact
        ax.plot(level, np.where(rel > 0, rel, np.nan), color=COLOURS.get(m), label=_label(m))
    for i, ((lo, hi), bound) in enumerate(PAPER_TAIL_BOUNDS.items()):
        ax.plot([lo, hi], [bound, bound], color="k", lw=1.5,
                label="the paper's claimed bounds" if i == 0 else None)
        ax.axvline(lo, color="0.6", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(0.5, 1e-3)
    ax.set_ylim(1e-4, None)
    _finish(ax, f"Relative error in the attenuation zone x^n < 1/2, n = {n:g}",
            "lobe value x^n (fraction of the peak, log; falls to the right)",
            "|f - x^n| / x^n (fraction, log)")
    _save(fig, filename)
    return fig, ax


def plot_float16_error_vs_n(report: AccuracyReport, filename: Any = None) -> FigureAxes:
    r"""float16 rounding error of each model, :math:`\max |f_{16} - f_{64}|` over every float16 cosine, against n.

    Parameters
    ----------
    report : AccuracyReport
        From :func:`cubicbrdf.analysis.analyze`.
    filename : path or sequence of paths, optional
        Where to save the figure.

    Returns
    -------
    (Figure, Axes)

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43 (silent on precision).

    Examples
    --------
    >>> from cubicbrdf.analysis import analyze
    >>> fig, ax = plot_float16_error_vs_n(analyze(1, 8))
    >>> ax.get_yscale()
    'log'
    """
    fig, ax = _figure()
    _plot_curves(ax, report.float16, [m for m in report.float16 if m != "cubic"])
    ax.set_xlim(report.n[0], report.n[-1])
    _finish(ax, "float16 (mediump) rounding error over the whole lobe",
            "specular exponent n", "max |f16 - f64| (fraction of the peak, log)",
            fontsize=7, ncol=2, loc="upper left")
    _save(fig, filename)
    return fig, ax


# ----------------------------------------------------------------------------- all of them
FIGURES: dict[str, Callable[[AccuracyReport], FigureAxes]] = {
    "fig1_schlick_phong": lambda report: plot_schlick_phong_lobes(),
    "fig2_cubic_n25": lambda report: plot_cubic_vs_exact(25),
    "fig3_cubic_error_vs_n": plot_cubic_error_vs_n,
    "fig4_cubic_outside_epicentre": lambda report: plot_cubic_outside_epicentre(),
    "fig5_combined_n25": lambda report: plot_combined(25),
    "whole_lobe_error_vs_n": plot_whole_lobe_error_vs_n,
    "error_vs_angle": lambda report: plot_error_vs_angle(),
    "attenuation_relative_error": lambda report: plot_attenuation_relative_error(25),
    "float16_error_vs_n": plot_float16_error_vs_n,
}
"""File stem -> figure function of a report: the set ``cubicbrdf analyze --figures`` writes."""


def write_figures(report: AccuracyReport, directory: str | os.PathLike,
                  formats: Sequence[str] = ("png", "svg")) -> list[Path]:
    """Write every figure of :data:`FIGURES` into ``directory`` (which must exist), once per format.

    Returns the paths written, in order.

    Examples
    --------
    >>> import tempfile
    >>> from cubicbrdf.analysis import analyze
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = write_figures(analyze(1, 4), tmp, formats=("png",))
    >>> [p.name for p in paths][:2]
    ['fig1_schlick_phong.png', 'fig2_cubic_n25.png']
    """
    if isinstance(formats, str):
        raise TypeError(f"formats must be a sequence of format names, got the string {formats!r}")
    formats = [check_choice(fmt, FORMATS, what="format") for fmt in formats]
    directory = Path(directory)
    if not directory.is_dir():
        raise ValueError(f"directory must be an existing directory, got {str(directory)!r}")
    written = []
    for stem, make in FIGURES.items():
        paths = [directory / f"{stem}.{fmt}" for fmt in formats]
        fig, _ = make(report)
        _save(fig, paths)
        written.extend(paths)
    return written


# ----------------------------------------------------------------------------- benchmark figures
def plot_throughput(bench: dict, part: str = "cpu", filename: Any = None) -> FigureAxes:
    """Bar chart of CPU throughput per model and backend, from ``cubicbrdf bench --json`` output.

    Horizontal lines mark ``np.power`` (what users write today) and a plain
    copy (the memory-bandwidth limit). Log scale: the models span 100x.

    Examples
    --------
    >>> doc = {"cpu": {"np.power": 1e8, "copy": 3e9, "exact": {"numpy": 1e8, "numba": 2e8}}}
    >>> fig, ax = plot_throughput(doc)
    >>> ax.get_yscale()
    'log'
    """
    data = bench[part]
    models = [m for m, row in data.items() if isinstance(row, dict)]
    backends = [b for b in ("numpy", "numba_1thread", "numba", "auto") if any(b in data[m] for m in models)]
    fig, ax = _figure(size=(9.0, 4.6))
    width = 0.8 / max(1, len(backends))
    positions = np.arange(len(models))
    for i, backend in enumerate(backends):
        values = [data[m].get(backend, np.nan) / 1e9 for m in models]
        ax.bar(positions + (i - (len(backends) - 1) / 2) * width, values, width, label=backend.replace("_", ", "))
    ax.axhline(data["np.power"] / 1e9, color="black", linestyle="--", linewidth=1, label="np.power(x, n)")
    ax.axhline(data["copy"] / 1e9, color="black", linestyle=":", linewidth=1, label="array copy")
    ax.set_xticks(positions, models, rotation=30, ha="right")
    ax.set_yscale("log")
    _finish(ax, "CPU throughput, float32 (higher is better)", "lobe model",
            "throughput (10^9 values / s, log)", fontsize="small", ncol=3)
    _save(fig, filename)
    return fig, ax


def plot_frame_times(bench: dict, filename: Any = None) -> FigureAxes:
    """Frame time of the default scene against the number of lights, one line per model.

    Examples
    --------
    >>> doc = {"frame": {"exact": {"1": 150.0, "16": 400.0}}, "frame_size": [1920, 1080]}
    >>> fig, ax = plot_frame_times(doc)
    >>> ax.get_xscale()
    'log'
    """
    fig, ax = _figure()
    for model, row in bench["frame"].items():
        lights = sorted(row, key=float)
        ax.plot([float(k) for k in lights], [row[k] for k in lights], marker="o", label=_label(model),
                color=COLOURS.get(model), linewidth=2.5 if model in _emphasised() else 1.0)
    ax.set_xscale("log")
    size = bench.get("frame_size", ["?", "?"])
    _finish(ax, f"Default scene, {size[0]}x{size[1]}, 4x MSAA (lower is better)", "lights in the scene (log)",
            "frame time (ms, read-back included)", fontsize="small", ncol=2)
    _save(fig, filename)
    return fig, ax
