"""What every subcommand module shares: the parser class and the usage error."""

from __future__ import annotations

import argparse
import re
from typing import Any

__all__ = ["Parser", "UsageError", "error_line", "model_spec", "number"]

# Negative numbers argparse should take as values, not options: -1, -.5, -1e-3, -inf, -nan.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class UsageError(Exception):
    """A bad argument value (exit code 2); ``command`` is the subcommand when the raiser knows it best."""

    def __init__(self, message: str, command: str | None = None) -> None:
        super().__init__(message)
        self.command = command


# What messages may already start with: the program and command, then error:/failed: (stripped, then written once).
_PREFIX = re.compile(r"^cubicbrdf(?: [a-z]+)?: (?:(?:error|failed): )?")
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def error_line(command: str | None, message: object) -> str:
    """The one line every CLI error is: ``cubicbrdf COMMAND: error: MESSAGE``.

    A prefix the message already has is not repeated; line breaks become
    spaces and other control characters are escaped (``\\x1b``), so a file
    name or a library's message can neither break the line nor drive the
    terminal.

    Examples
    --------
    >>> error_line("render", "cubicbrdf render: --size must be WxH, got 'x'")
    "cubicbrdf render: error: --size must be WxH, got 'x'"
    >>> error_line(None, "bad\\nthing \\x1b[2J")
    'cubicbrdf: error: bad thing \\\\x1b[2J'
    """
    text = _PREFIX.sub("", str(message).strip()) or type(message).__name__
    text = _CONTROL.sub(lambda m: f"\\x{ord(m[0]):02x}", " ".join(text.splitlines()))
    return f"cubicbrdf {command}: error: {text}" if command else f"cubicbrdf: error: {text}"


class Parser(argparse.ArgumentParser):
    """argparse, with usage errors raised (exit 2 in ``main``) and every negative number a value."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse's own pattern misses -1e-3 and -inf (``eval --n 25 0.5 -inf`` needed ``--``);
        # no cubicbrdf option looks like a number, so every such word is a value.
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # argparse exits 2 itself; keep its message, raise instead
        command = self.prog.split(" ", 1)[1] if " " in self.prog else None
        raise UsageError(message, command)



def number(text: str) -> float:
    """argparse type: a float, with a message naming the bad text."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}") from None


def model_spec(text: str, where: str) -> tuple[str, dict[str, Any]]:
    """``"combined:monomial"`` -> ``("combined", {"form": "monomial"})``, checked; errors name ``where``."""
    from ..lobes import parse_model_name

    try:
        return parse_model_name(text, what="method")
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{where} {text.strip()!r}: {exc}") from None
