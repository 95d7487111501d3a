"""Test support: the skip-or-fail rule for missing system parts."""

from __future__ import annotations

import os

import pytest


def require(what: str, reason: str):
    """Skip outside CI; fail in CI (CI=true), so tests that need a system part never silently stop running."""
    if os.environ.get("CI"):
        pytest.fail(f"{what} is required in CI: {reason}")
    pytest.skip(f"{what} unavailable: {reason}")
