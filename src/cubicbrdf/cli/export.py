"""``cubicbrdf export``: the lobe models as GLSL, GLSL ES, HLSL, C, CUDA, JSON, a BRDF Explorer file, or ES modules
(JavaScript, the three.js patch)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .._checks import normalise_name
from ..conventions import EXPONENT_CONVENTIONS
from ..glsl.export import EXPORT_FORMATS, FORM_FORMATS, export_source
from ..lobes import LOBE_METHODS, RECOMMENDED_METHOD, parse_model_name
from ._common import UsageError
from ._outputs import Outputs

_EVERY_MODEL_BY_DEFAULT = ("javascript", "threejs")
"""Formats whose default --model is 'all': an ES module picks its model at run time (DEFAULT_MODEL)."""


def _cmd_export(args: argparse.Namespace) -> int:
    if args.model is None:
        args.model = "all" if args.format in _EVERY_MODEL_BY_DEFAULT else "combined"
    if normalise_name(args.model, "model") != "all":
        try:
            _, form = parse_model_name(args.model, what="method")  # MODEL or MODEL:FORM
        except ValueError as exc:  # the registry's list of valid names, under the option's name
            raise UsageError(f"cubicbrdf export: --model {args.model!r}: {exc}") from None
        if form and args.format not in FORM_FORMATS:
            raise UsageError(f"cubicbrdf export: --model {args.model!r} names a form; --format {args.format} exports "
                             f"models by name, in their stable forms (a form alone: --format "
                             f"{', '.join(FORM_FORMATS)})")
    if args.cosine is not None and not args.shader:  # the cosine is the example shader's; a library has none
        raise UsageError(f"cubicbrdf export: --cosine {args.cosine} is the --shader example's cosine; "
                         "without --shader there is none to set")
    with Outputs("cubicbrdf export") as out:
        target = out.reserve(args.output, "-o") if args.output is not None else None
        text = export_source(args.model, args.format, shader=args.shader, table=args.table,
                             cosine=args.cosine or "blinn", exponent_map=args.exponent_map)
        if target is None:
            sys.stdout.write(text)
            return 0
        out.write(target, lambda tmp: Path(tmp).write_text(text))
        (path,) = out.commit()
    print(f"wrote {args.format} ({len(text.splitlines())} lines) to {path}", file=sys.stderr)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``export`` subcommand."""
    p = sub.add_parser("export", help="export lobe models as shader code, C, JSON, a BRDF Explorer file or JavaScript")
    p.add_argument("--model", default=None,
                   help=f"a lobe method ({', '.join(LOBE_METHODS)}), MODEL:FORM (combined:monomial; glsl, glsl-es, "
                        f"hlsl, c and cuda) or 'all' (default: 'all' for javascript and threejs, whose DEFAULT_MODEL "
                        f"is then the recommended model, {RECOMMENDED_METHOD}; 'combined' for the other formats)")
    p.add_argument("--format", required=True, choices=EXPORT_FORMATS)
    p.add_argument("-o", "--output", default=None, help="output file (default: stdout)")
    p.add_argument("--shader", action="store_true", help="a complete fragment shader instead of a library")
    table = p.add_mutually_exclusive_group()
    table.add_argument("--table", dest="table", action="store_true", default=None,
                       help="include the coefficient table for n in [1, 256] (default for c)")
    table.add_argument("--no-table", dest="table", action="store_false", help="leave the table out")
    p.add_argument("--cosine", default=None, choices=("blinn", "phong"),
                   help="cosine of the --shader example (default blinn)")
    p.add_argument("--exponent-map", default=None, choices=EXPONENT_CONVENTIONS, metavar="CONVENTION",
                   help="the --shader example reads n per fragment from a map of this convention's r "
                        f"({', '.join(EXPONENT_CONVENTIONS)}) and computes the coefficients in the shader")
    p.set_defaults(func=_cmd_export)
