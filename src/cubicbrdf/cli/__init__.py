"""The ``cubicbrdf`` command line: parses arguments, calls the library, prints.

Exit codes: 0 success, 2 usage errors, invalid argument values and a
missing extra (``pip install 'cubicbrdf[render]'``, named in the line), 1
failures while running (I/O and the like), 130 on SIGINT (Ctrl-C), 143 on
SIGTERM. Every error is one line on stderr, ``cubicbrdf COMMAND: error:
MESSAGE`` (``cubicbrdf: error: MESSAGE`` before a command is known); no
traceback at any point.

This module imports only ``signal`` and ``sys`` at its top: :func:`main`
takes over SIGINT and SIGTERM before anything heavy (numpy, the registry,
the subcommands) is imported, so a signal during start-up is handled like
any other.
"""

from __future__ import annotations

import signal
import sys

__all__ = ["build_parser", "main"]

# Subcommand modules, each with register(subparsers); imported when the parser is built.
COMMAND_MODULES = ("core", "export", "analyze", "render", "bench", "explore")


def build_parser():
    """The full parser (an :class:`argparse.ArgumentParser`): global options and every subcommand's commands."""
    import importlib

    from .. import __version__
    from ._common import Parser

    parser = Parser(
        prog="cubicbrdf",
        description="Fast specular highlights: the cubic Blinn-Phong approximation of Romanyuk et al. (2023) and its peers.",
    )
    parser.add_argument("--version", action="version", version=f"cubicbrdf {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


class Terminated(BaseException):
    """SIGTERM, turned into an exception so that clean-up runs as for Ctrl-C."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise Terminated()


def _unraisable(hook_args: object) -> None:
    # Exceptions in finalisers (an encoder closed by an interrupt, say): not the user's business.
    pass


def _signal_in(exc: BaseException) -> BaseException | None:
    """The KeyboardInterrupt or :class:`Terminated` behind ``exc``, if any.

    Code that calls back into Python (Mitsuba's render loop, Dr.Jit) wraps the
    interrupt raised in the callback in its own RuntimeError.
    """
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, (KeyboardInterrupt, Terminated)):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def main(argv=None) -> int:
    """Run the command line; return the exit code."""
    on_main_thread = _on_main_thread()
    old_int = None
    if on_main_thread:  # first of all: a signal during the imports below is handled too
        old_term = signal.signal(signal.SIGTERM, _on_sigterm)  # SIGINT: Python's own KeyboardInterrupt
        old_hook = sys.unraisablehook
        sys.unraisablehook = _unraisable
    try:
        try:
            return _main(argv)
        except BaseException as exc:
            stop = _signal_in(exc)
            if stop is None:
                raise
            raise stop from None
    except (KeyboardInterrupt, Terminated) as exc:
        if on_main_thread:  # a second Ctrl-C while the line is written must not print a traceback
            old_int = signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
        interrupted = isinstance(exc, KeyboardInterrupt)
        print("cubicbrdf: interrupted" if interrupted else "cubicbrdf: terminated", file=sys.stderr)
        return 130 if interrupted else 143
    finally:
        if on_main_thread:
            signal.signal(signal.SIGTERM, old_term)
            if old_int is not None:
                signal.signal(signal.SIGINT, old_int)
            sys.unraisablehook = old_hook


def _on_main_thread() -> bool:
    import threading  # light; signal handlers can only be set on the main thread

    return threading.current_thread() is threading.main_thread()


def _main(argv) -> int:
    from .._optional import MissingExtraError
    from ._common import UsageError, error_line

    command = parser = None
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        command = args.command
        if command is None:
            parser.print_help()
            return 2
        return args.func(args)
    except UsageError as exc:
        print(error_line(exc.command or command or _command_in(argv, parser), exc), file=sys.stderr)
        return 2
    except MissingExtraError as exc:  # an extra this command needs is not installed: as a usage error, exit 2
        print(error_line(command or _command_in(argv, parser), exc), file=sys.stderr)
        return 2
    except RecursionError:  # pragma: no cover - input is checked for depth where it can nest
        print(error_line(command, "input nested too deeply"), file=sys.stderr)
        return 2
    except MemoryError:
        print(error_line(command, "out of memory (try a smaller --size)"), file=sys.stderr)
        return 1
    except (ValueError, TypeError, KeyError) as exc:
        # the library's argument checks (bad n, method, size, scene value, ...)
        if _signal_in(exc) is not None:
            raise
        print(error_line(command, exc), file=sys.stderr)
        return 2
    except OSError as exc:
        print(error_line(command, exc), file=sys.stderr)
        return 1
    except Exception as exc:  # a failure while running (GL, numba, a bug): one line, exit 1
        if _signal_in(exc) is not None:
            raise
        print(error_line(command, f"{type(exc).__name__}: {exc}"), file=sys.stderr)
        return 1


def _command_in(argv, parser) -> str | None:
    """The subcommand named in ``argv`` (for errors the top-level parser raises: ``demo x``), if any."""
    import argparse

    if parser is None:
        return None
    names = next((a.choices for a in parser._actions if isinstance(a, argparse._SubParsersAction)), {})
    words = [w for w in (sys.argv[1:] if argv is None else argv) if not str(w).startswith("-")]
    return words[0] if words and words[0] in names else None


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
