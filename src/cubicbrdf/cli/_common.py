"""What every subcommand module shares: the parser class and the usage error."""

from __future__ import annotations

import argparse

__all__ = ["Parser", "UsageError", "number"]


class UsageError(Exception):
    """A bad argument value found after parsing (exit code 2)."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse exits 2 itself; keep its message, raise instead
        raise UsageError(f"{self.prog}: {message}")



def number(text: str) -> float:
    """argparse type: a float, with a message naming the bad text."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}") from None
