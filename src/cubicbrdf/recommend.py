"""Which lobe to use where: :func:`recommended_method`, chosen by measured cost among the accurate models.

The accuracy goals (:data:`ACCURACY_GOALS`): over every real n in [1, 1e5],
whole-lobe absolute error at most 1/255 of the peak (below 8-bit
visibility) and relative error in the epicentre (x^n >= 1/2) at most 0.2 %.
Among the models that meet both, the cheapest on the target, by the cost
measurements in :mod:`cubicbrdf._measured` (each a ratio to pow measured in
the same run; its ``source`` says what, where and with which compiler;
``scripts/measure_recommendation.py`` regenerates it).
"""

from __future__ import annotations

from typing import Any

from ._checks import normalise_name

__all__ = ["ACCURACY_GOALS", "TARGETS", "recommended_method"]

ACCURACY_GOALS = {"whole_lobe_abs": 1 / 255, "epicentre_rel": 0.002}
"""Worst whole-lobe absolute error and epicentre relative error allowed, over n in [1, 1e5]."""

TARGETS = {
    "gpu": "GPU shaders: AMD RDNA2/RDNA3 (ACO) and NVIDIA sm_90 (PTX), the worst of the three",
    "cpu": "the compiled CPU kernels (numba), float32",
    "software": "software rasterisers: Mesa llvmpipe (and SwiftShader, the same kind of SIMD JIT)",
}
"""The targets :func:`recommended_method` knows, and what each one's cost measures."""


def _measured() -> dict[str, Any]:
    from ._measured import MEASURED  # on first use: the script that writes it imports the package

    return MEASURED


def _accurate() -> list[str]:
    return [m for m, a in _measured()["accuracy"].items()
            if a["whole_lobe_abs"] <= ACCURACY_GOALS["whole_lobe_abs"]
            and a["epicentre_rel"] <= ACCURACY_GOALS["epicentre_rel"]]


def recommended_method(target: Any = "cpu") -> str:
    """The model to use on ``target``: the cheapest measured one that meets :data:`ACCURACY_GOALS`.

    Parameters
    ----------
    target : {"gpu", "cpu", "software"}
        Where the lobe runs (:data:`TARGETS`).

    Returns
    -------
    str
        A model name for :func:`cubicbrdf.lobe` and the exports.

    Raises
    ------
    ValueError
        If ``target`` is not one of :data:`TARGETS`.

    Examples
    --------
    >>> recommended_method("gpu")  # pow: AMD's transcendental unit hides it in a light loop
    'exact'
    >>> recommended_method("cpu")  # one exp2 beats log2 + exp2 in numba's float32 loops
    'exp2poly'
    """
    if not isinstance(target, str) or normalise_name(target, "target") not in TARGETS:
        raise ValueError(f"target must be one of {', '.join(map(repr, TARGETS))}, got {target!r}")
    costs = _measured()["cost"][normalise_name(target, "target")]["ratio_to_pow"]
    candidates = [m for m in _accurate() if costs.get(m) is not None]
    return min(candidates, key=lambda m: costs[m])
