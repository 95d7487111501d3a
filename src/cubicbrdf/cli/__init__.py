"""The ``cubicbrdf`` command line: parses arguments, calls the library, prints.

Exit codes: 0 success, 2 usage errors and invalid argument values, 1
failures while running (I/O and the like). Errors go to stderr.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from .. import __version__
from ._common import Parser, UsageError

__all__ = ["build_parser", "main"]

# Subcommand modules, each with register(subparsers); imported when the parser is built.
COMMAND_MODULES = ("core", "export", "analyze", "render", "bench")


def build_parser() -> argparse.ArgumentParser:
    """The full parser: global options and every subcommand module's commands."""
    parser = Parser(
        prog="cubicbrdf",
        description="Fast specular highlights: the cubic Blinn-Phong approximation of Romanyuk et al. (2023) and its peers.",
    )
    parser.add_argument("--version", action="version", version=f"cubicbrdf {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        return args.func(args)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except (ValueError, TypeError, KeyError) as exc:
        # the library's argument checks (bad n, method, size, scene value, ...)
        print(f"cubicbrdf: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"cubicbrdf: failed: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # a failure while running (GL, numba, a bug): one line, exit 1
        print(f"cubicbrdf: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
