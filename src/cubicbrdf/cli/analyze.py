"""The ``analyze`` subcommand: every model's error against x^n, as a table, JSON and figures.

    cubicbrdf analyze [--n-min 1] [--n-max 256] [--n-log K] [--json FILE] [--figures DIR]

Without ``--json`` the numbers are printed as a table; with it they are
written as JSON (the shape of :meth:`cubicbrdf.analysis.AccuracyReport.to_json`).
``--figures DIR`` writes every figure of :data:`cubicbrdf.plotting.FIGURES`
as PNG and SVG. Every output path is checked before the sweep runs;
everything is computed before anything is written, and the files are
renamed into place together, so a failure leaves every old file as it was.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from .._optional import require_extra
from ..analysis import (
    PAPER_EPICENTRE_BOUND,
    PAPER_TAIL_BOUNDS,
    AccuracyReport,
    ErrorCurve,
    analyze,
    first_n_above,
)
from ._common import number
from ._outputs import Outputs

__all__ = ["format_report", "register"]


# ----------------------------------------------------------------------------- the table
def _g(value: float) -> str:
    if value is None or math.isnan(value):
        return "-"
    return "inf" if math.isinf(value) else f"{value:.4g}"


def _n(value: float | None) -> str:
    return "-" if value is None or math.isnan(value) else f"{value:g}"


def _ranges(n: np.ndarray, mask: np.ndarray) -> str:
    """The n where ``mask`` holds, as runs of consecutive sampled exponents ("4-256", "none")."""
    runs, start = [], None
    for i, hit in enumerate(mask):
        if hit and start is None:
            start = i
        if start is not None and (not hit or i == len(mask) - 1):
            stop = i if hit else i - 1
            runs.append(_n(n[start]) if stop == start else f"{_n(n[start])}-{_n(n[stop])}")
            start = None
    return ", ".join(runs) if runs else "none"


def _table(header: Iterable[str], rows: Iterable[Iterable[str]]) -> list[str]:
    header, rows = list(header), [list(r) for r in rows]
    widths = [max(len(str(c)) for c in col) for col in zip(header, *rows)]
    line = lambda cells: "  ".join(str(c).rjust(w) if i else str(c).ljust(w)  # noqa: E731
                                   for i, (c, w) in enumerate(zip(cells, widths)))
    return [line(header), line("-" * w for w in widths), *(line(r) for r in rows)]


def _max_cells(curve: ErrorCurve) -> list[str]:
    return [_g(curve.max), _n(curve.max_n)]


def _band_rows(report: AccuracyReport, reading: str) -> list[list[str]]:
    rows = []
    for band in report.tail_bands:
        curves = getattr(band, reading)
        rows.append([f"({band.lo:g}, {band.hi:g})", *(c for m in curves for c in _max_cells(curves[m]))])
    return rows


def _band_header(report: AccuracyReport) -> list[str]:
    models = list(report.tail_bands[0].on_lobe)
    return ["band", *(h for m in models for h in (m, "at n"))]


def _section(title: str, lines: list[str]) -> list[str]:
    return [title, *lines, ""]


def _epicentre_lines(report: AccuracyReport) -> list[str]:
    rows = [[m, *_max_cells(c["abs"]), *_max_cells(c["rel"])] for m, c in report.epicentre.items()]
    lines = _table(["model", "max abs", "at n", "max rel", "at n"], rows)
    lines.append(f"Schlick / cubic (ratio of the two maxima over the range): max abs "
                 f"{_g(report.schlick_over_cubic('abs'))}, max rel {_g(report.schlick_over_cubic('rel'))}")
    return lines


def _whole_and_float16_lines(report: AccuracyReport) -> list[str]:
    models = list(dict.fromkeys([*report.whole_lobe, *report.float16]))
    rows = []
    for m in models:
        whole = _max_cells(report.whole_lobe[m]) if m in report.whole_lobe else ["", ""]
        f16 = _max_cells(report.float16[m]) + _max_cells(report.float16_input[m]) if m in report.float16 else [""] * 4
        rows.append([m, *whole, *f16])
    return _table(["model", "f64 max abs", "at n", "f16 arith", "at n", "f16 input", "at n"], rows)


def _cubic_outside_lines(report: AccuracyReport) -> list[str]:
    c, n = report.cubic_outside, report.n
    lo, hi = int(np.argmin(c.min_value)), int(np.argmax(c.max_value))
    return [
        f"smallest value {_g(c.min_value[lo])} at n = {_n(n[lo])}, x = {c.min_x[lo]:.4g}; "
        f"negative (< -1e-12) for n: {_ranges(n, c.min_value < -1e-12)}",
        f"largest value {_g(c.max_value[hi])} at n = {_n(n[hi])}, x = {c.max_x[hi]:.4g}; "
        f"above f(q) = 1/2 for n: {_ranges(n, c.max_value > 0.5 + 1e-12)}; above 1 for n: {_ranges(n, c.max_value > 1)}",
        f"not monotone (slope < -1e-12 somewhere) for n: {_ranges(n, c.min_slope < -1e-12)}",
        f"unclamped, at the cosines of angles beyond 90 degrees (x in [-1, 0)): negative at every such x "
        f"for n: {_ranges(n, c.behind_max < 0)}",
    ]


def _holds(curve: ErrorCurve, bound: float) -> str:
    first = first_n_above(curve, bound)
    return f"<= {bound:g} for every n" if first is None else f"exceeds {bound:g} from n = {_n(first)}"


def _claim_lines(report: AccuracyReport) -> list[str]:
    cubic = report.epicentre["cubic"]
    lines = [
        f"'error < 0.67 % for n in [1, 256]': cubic epicentre max abs {_g(cubic['abs'].max)} "
        f"({_holds(cubic['abs'], PAPER_EPICENTRE_BOUND)}); max rel {_g(cubic['rel'].max)} "
        f"({_holds(cubic['rel'], PAPER_EPICENTRE_BOUND)})",
        f"'about 17 times smaller than Schlick': ratio of max abs {_g(report.schlick_over_cubic('abs'))}, "
        f"of max rel {_g(report.schlick_over_cubic('rel'))}",
    ]
    for band in report.tail_bands:
        bound = PAPER_TAIL_BOUNDS.get((band.lo, band.hi))
        if bound is None:
            continue
        lines.append(
            f"'tail < {bound:g} where {band.lo:g} < f < {band.hi:g}': on x^n {_g(band.on_lobe['tail'].max)} "
            f"({_holds(band.on_lobe['tail'], bound)}); on g {_g(band.on_model['tail'].max)} "
            f"({_holds(band.on_model['tail'], bound)}); absolute {_g(band.absolute['tail'].max)} "
            f"({_holds(band.absolute['tail'], bound)})"
        )
    return lines


def format_report(report: AccuracyReport) -> str:
    """The readable table ``cubicbrdf analyze`` prints (errors as fractions, 4 significant digits)."""
    n = report.n
    kind = f"{n.size} integer exponents" if report.integer_n else f"{n.size} log-spaced exponents"
    bands = "Tail bands {x : lo < x^n < hi}"
    out = [
        f"cubicbrdf analyze: errors against exact x^n, n = {_n(n[0])}..{_n(n[-1])} ({kind}), float64",
        "Errors are fractions (0.01 = 1 %); 'at n' is the first n where the maximum occurs.",
        f"Grid: {report.grid.describe()}",
        "",
        *_section("Epicentre x^n >= 1/2 (x in [q, 1], q = 0.5**(1/n)): max |f - x^n| and max |f - x^n| / x^n",
                  _epicentre_lines(report)),
        *_section(f"{bands}: max relative error |f - x^n| / x^n (the paper's reading)",
                  _table(_band_header(report), _band_rows(report, "on_lobe"))),
        *_section("Tail bands read on the model's own value, {x : lo < f(x) < hi}: max |f - x^n| / x^n",
                  _table(_band_header(report), _band_rows(report, "on_model"))),
        *_section(f"{bands}: max absolute error |f - x^n|",
                  _table(_band_header(report), _band_rows(report, "absolute"))),
        *_section("Whole lobe x in [0, 1]: max |f - x^n| in float64; float16 (every float16 cosine): "
                  "'arith' max |f16(v) - f64(v)|, 'input' max |f16(fl16(x)) - x^n| with the cosine rounded too",
                  _whole_and_float16_lines(report)),
        *_section("The cubic outside its epicentre, x in [0, q] (the paper's Fig. 4)", _cubic_outside_lines(report)),
        *_section("The paper's claims, measured", _claim_lines(report)),
    ]
    return "\n".join(out).rstrip() + "\n"


# ----------------------------------------------------------------------------- writing files
def _cmd_analyze(args: argparse.Namespace) -> int:
    if args.figures is not None:
        require_extra("plots", "--figures")  # before the sweep, not after it
    with Outputs("cubicbrdf analyze") as out:
        # both outputs are checked, and hold a temporary file, before the sweep runs
        json_target = out.reserve(args.json, "--json") if args.json is not None else None
        stage = out.reserve_folder(args.figures, "--figures") if args.figures is not None else None
        report = analyze(args.n_min, args.n_max, args.n_log)
        if stage is not None:
            from ..plotting import write_figures  # matplotlib only when figures are wanted

            for staged in write_figures(report, stage):
                out.adopt(staged, "--figures")
        if json_target is not None:
            doc = report.to_json()
            out.write(json_target, lambda tmp: Path(tmp).write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n"))
        written = out.commit()
    if args.json is None:
        sys.stdout.write(format_report(report))
    for path in written:
        print(f"wrote {path}", file=sys.stderr)
    return 0


def _count(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid integer: {text!r}") from None


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``analyze`` subcommand."""
    p = sub.add_parser(
        "analyze", help="measure every model's error against x^n (the paper's claims)",
        description="Maximum errors of every lobe model against exact x^n, in float64 (float16 too), "
                    "over a range of exponents; errors are fractions.",
    )
    p.add_argument("--n-min", type=number, default=1.0, help="smallest exponent (default 1)")
    p.add_argument("--n-max", type=number, default=256.0, help="largest exponent (default 256)")
    p.add_argument("--n-log", type=_count, default=None, metavar="K",
                   help="K log-spaced real exponents in [n-min, n-max], ends included (default: every integer)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the numbers as JSON instead of printing the table")
    p.add_argument("--figures", default=None, metavar="DIR", help="write the figures (PNG and SVG) into DIR (created if missing)")
    p.set_defaults(func=_cmd_analyze)
