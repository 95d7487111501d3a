"""What every subcommand module shares: the parser class and the usage error."""

from __future__ import annotations

import argparse
import re
from typing import Any

__all__ = ["Parser", "UsageError", "model_spec", "number"]

# Negative numbers argparse should take as values, not options: -1, -.5, -1e-3, -inf, -nan.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class UsageError(Exception):
    """A bad argument value found after parsing (exit code 2)."""


class Parser(argparse.ArgumentParser):
    """argparse, with usage errors raised (exit 2 in ``main``) and every negative number a value."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse's own pattern misses -1e-3 and -inf (``eval --n 25 0.5 -inf`` needed ``--``);
        # no cubicbrdf option looks like a number, so every such word is a value.
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # argparse exits 2 itself; keep its message, raise instead
        raise UsageError(f"{self.prog}: {message}")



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
