"""What every subcommand module shares: the parser class and the usage error."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path

__all__ = ["Parser", "UsageError", "number", "part_path", "write_atomic"]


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


def part_path(path: Path) -> Path:
    """The temporary name of ``path`` while it is written (keeps the extension for encoders)."""
    return path.with_name(f".{path.stem}.part{path.suffix}")


def write_atomic(path: Path, write: Callable[[Path], object]) -> Path:
    """Run ``write(tmp)`` and rename tmp to ``path``: a failure leaves no partial file behind."""
    tmp = part_path(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
