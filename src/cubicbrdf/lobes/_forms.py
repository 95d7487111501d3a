"""The ``form=`` option shared by the paper's three pieces (cubic, tail, combined)."""

from __future__ import annotations

from typing import Any

from .._checks import check_choice

FORMS = ("stable", "monomial")
"""``"stable"``: the cancellation-free forms this package recommends;
``"monomial"``: the paper's formulas as written (kept to show their float32 failure)."""


def check_form(form: Any) -> str:
    return check_choice(form, FORMS, what="form")
