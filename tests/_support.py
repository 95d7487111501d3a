"""Test support: the skip-or-fail rule for missing system parts; the registry's models and forms."""

from __future__ import annotations

import os

import pytest


def require(what: str, reason: str):
    """Skip outside CI; fail in CI (CI=true), so tests that need a system part never silently stop running."""
    if os.environ.get("CI"):
        pytest.fail(f"{what} is required in CI: {reason}")
    pytest.skip(f"{what} unavailable: {reason}")


# ---------------------------------------------------------------- the registry's models and forms
# Tests derive their model lists from the registry (cubicbrdf.LOBE_METHODS), never from
# hand-kept lists of names: a new model gets every registry-wide test automatically.

def model_forms(model) -> tuple[str, ...]:
    """The forms of ``model`` (``("stable", "monomial")`` for the paper's pieces), ``()`` if it has none."""
    forms = getattr(model, "forms", None)  # the model unit (lobes/model.py) declares them itself
    if forms is None:
        from cubicbrdf.lobes._forms import FORMS

        forms = FORMS if "form" in model.options else ()
    return tuple(forms)


def model_variants(where=None) -> list[tuple[str, dict]]:
    """Every ``(method, options)`` variant of every registered model, in registry order.

    A model with forms gives one variant per form (``("combined", {"form": "monomial"})``),
    any other model one variant with its default options (``("power_k", {})``).
    ``where(model) -> bool`` keeps a subset chosen by the model's attributes.
    """
    from cubicbrdf import LOBE_METHODS

    out = []
    for name, model in LOBE_METHODS.items():
        if where is not None and not where(model):
            continue
        forms = model_forms(model)
        out.extend([(name, {"form": form}) for form in forms] if forms else [(name, {})])
    return out


def variant_id(method: str, options: dict) -> str:
    """Test id of a variant: ``combined-monomial``, ``exact``."""
    return "-".join([method, *map(str, options.values())])


def variant_params(where=None) -> list:
    """:func:`model_variants` as ``pytest.param(method, options)`` with readable ids."""
    return [pytest.param(m, o, id=variant_id(m, o)) for m, o in model_variants(where)]


def model_names(where=None) -> list[str]:
    """Names of the registered models (``where(model)`` keeps a subset), in registry order."""
    from cubicbrdf import LOBE_METHODS

    return [name for name, model in LOBE_METHODS.items() if where is None or where(model)]


def split_variant(key: str) -> tuple[str, dict]:
    """``"combined:monomial"`` (or the older ``"combined_monomial"``) -> ``("combined", {"form": "monomial"})``."""
    from cubicbrdf import LOBE_METHODS

    if key in LOBE_METHODS:
        return key, {}
    for sep in (":", "_"):
        name, _, form = key.rpartition(sep)
        if name in LOBE_METHODS and form in model_forms(LOBE_METHODS[name]):
            return name, {"form": form}
    raise ValueError(f"{key!r} names no registered model or form")


def unfused_mad_error(method: str, x, n, ref):
    """Bound on how far a lobe whose shader exponent is the MAD ``x c - c`` moves where it is not fused.

    exp2lin's shaders write ``exp2(x * c - c)`` for one fused multiply-add on
    GPUs; llvmpipe, SwiftShader and a C compiler for a CPU without FMA round
    ``x c`` first: ``|x c| 2^-24`` in the exponent, a relative
    ``ln 2 |x c| 2^-24`` in the lobe (5 % margin). 0 for every other model.
    """
    import numpy as np

    if method != "exp2lin":
        return 0.0
    from cubicbrdf.coefficients import exp2lin_coefficients

    c = np.asarray(exp2lin_coefficients(n).c, np.float32).astype(np.float64)
    return np.asarray(ref, np.float64) * np.log(2) * c * np.asarray(x, np.float64) * 2.0**-24 * 1.05
