"""Core subcommands: ``eval``, ``table`` and ``demo``."""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from ..lobes import LOBE_METHODS, lobe
from ._common import UsageError, model_spec, number
from ._outputs import Outputs

DEMO_N = (5.0, 25.0, 100.0, 256.0)
MAX_TABLE_N = 10_000_000  # as coefficient_table allows (about 1 GB of CSV)
DEMO_X = (0.5, 0.9, 0.97, 0.99, 0.999, 1.0)


def _format_value(v: np.generic) -> str:
    return str(v) if isinstance(v, np.floating) and v.dtype != np.float64 else repr(float(v))


def _cmd_eval(args: argparse.Namespace) -> int:
    method, options = model_spec(args.method, "cubicbrdf eval: --method")
    if args.k is not None:
        options["k"] = args.k
    x = np.asarray(args.x, dtype=args.dtype)
    values = np.atleast_1d(lobe(x, args.n, method=method, **options))
    for xi, vi in zip(np.atleast_1d(x), values):
        print(f"{_format_value(xi)}\t{_format_value(vi)}")
    return 0


def _cmd_table(args: argparse.Namespace) -> int:
    from ..tables import TABLE_FORMATS, coefficient_table, save_table

    fmt = args.format
    if args.output is not None and os.path.isdir(args.output):
        raise UsageError(f"cubicbrdf table: -o {args.output!r} is a directory")
    if args.output is not None:
        suffix = args.output.rsplit(".", 1)[-1].lower() if "." in args.output else ""
        if fmt is None and suffix not in TABLE_FORMATS:
            raise UsageError(f"cubicbrdf table: cannot tell the format from -o {args.output!r}; "
                             f"use a .csv, .json or .npy name or --format")
        if fmt is not None and suffix in TABLE_FORMATS and suffix != fmt:
            raise UsageError(f"cubicbrdf table: --format {fmt} contradicts -o {args.output!r} (a .{suffix} name)")
        fmt = fmt or suffix
    fmt = fmt or "csv"
    if fmt == "npy" and args.output is None:
        raise UsageError("cubicbrdf table: --format npy needs -o FILE (binary output)")
    if not 1 <= args.n_max <= MAX_TABLE_N:
        raise UsageError(f"cubicbrdf table: --n-max must be within 1..{MAX_TABLE_N}, got {args.n_max}")
    with Outputs("cubicbrdf table") as out:
        target = out.reserve(args.output, "-o") if args.output is not None else None
        table = coefficient_table(args.n_max)
        if target is None:
            import tempfile
            from pathlib import Path

            with tempfile.TemporaryDirectory() as tmp:
                path = save_table(table, Path(tmp) / f"table.{fmt}", fmt)
                sys.stdout.write(path.read_text())
            return 0
        out.write(target, lambda tmp: save_table(table, tmp, fmt))
        (path,) = out.commit()
    print(f"wrote {len(table)} rows to {path}", file=sys.stderr)
    return 0


def _demo_table() -> str:
    from ..lobes import models_tagged

    names = list(models_tagged("demo"))
    lines = []
    header = f"{'n':>5} {'x':>6} " + " ".join(f"{m:>9}" for m in names)
    for n in DEMO_N:
        lines.append(header)
        for x in DEMO_X:
            vals = " ".join(f"{float(lobe(x, n, method=m)):9.5f}" for m in names)
            lines.append(f"{n:5g} {x:6g} {vals}")
        lines.append("")
    return "\n".join(lines)


def _cmd_demo(args: argparse.Namespace) -> int:
    """The main job: the default scene rendered with exact, combined and Schlick, then the lobe table."""
    from . import build_parser

    render_args = build_parser().parse_args(["render"])
    code = render_args.func(render_args)
    if code != 0:
        return code
    print("\nEvery lobe model against exact x**n (Blinn-Phong)")
    print("(the cubic alone is only meant for x**n >= 1/2; the tail only below)\n")
    print(_demo_table())
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add this module's subcommands."""
    p = sub.add_parser("eval", help="evaluate a lobe at cosines X")
    p.add_argument("--method", default="combined",
                   help=f"lobe method: {', '.join(LOBE_METHODS)}, or METHOD:FORM such as combined:monomial (default combined)")
    p.add_argument("--n", type=number, required=True, help="specular exponent, >= 1")
    p.add_argument("--k", type=number, default=None, help="k of the power_k method")
    p.add_argument("--dtype", choices=("float32", "float64"), default="float64")
    p.add_argument("x", nargs="+", type=number, metavar="X", help="cosines (clamped to [0, 1])")
    p.set_defaults(func=_cmd_eval)

    p = sub.add_parser("table", help="write the coefficient table for integer n")
    p.add_argument("--n-max", type=int, default=256, help="largest exponent (default 256)")
    p.add_argument("--format", choices=("csv", "json", "npy"), default=None, help="default: from -o's extension (csv on stdout)")
    p.add_argument("-o", "--output", default=None, help="output file (default: stdout, csv/json only)")
    p.set_defaults(func=_cmd_table)

    p = sub.add_parser("demo", help="the main job: render the default comparison (exact, combined, schlick) and a table of every model")
    p.set_defaults(func=_cmd_demo)
