"""Which lobe to use where: :func:`recommended_method`, chosen by measured cost among the accurate models.

The accuracy goals (:data:`ACCURACY_GOALS`): whole-lobe absolute error at
most 1/255 of the peak (below 8-bit visibility) and relative error in the
epicentre (x^n >= 1/2) at most 0.2 %, over every real n in [1, 1e5] or,
for one material's exponent n, at n (a model's ``accurate_over``: the
measured exponents, first and last, of the longest run over which it meets
both). Accuracy is the model's own on GPUs and CPUs (float32 there follows
float64 within 1e-6), and for ``"software"`` what Mesa's llvmpipe computes,
which does not fuse multiply-adds (``exp2lin`` loses its accuracy there above
n = 4.5e4).
Among the models that meet both, the cheapest on the target, by the cost
measurements in :mod:`cubicbrdf._measured` (each a ratio to pow measured in
the same run; its ``source`` says what, where and with which compiler;
``scripts/measure_recommendation.py`` regenerates it).
"""

from __future__ import annotations

from typing import Any

from ._checks import as_exponent, normalise_name

__all__ = ["ACCURACY_GOALS", "MEASURED_N", "TARGETS", "recommended_method"]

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


MEASURED_N = (1.0, 1e5)
"""The exponents over which the accuracy was measured: :func:`recommended_method` takes n in this range."""


def _accurate(target: str, n: float | None) -> list[str]:
    """Models meeting both goals on ``target`` at every measured n (``n`` None) or over a run holding ``n``."""
    measured = _measured()
    accuracy = measured["accuracy_on"].get(target, measured["accuracy"])
    lo, hi = MEASURED_N if n is None else (n, n)
    return [m for m, a in accuracy.items()
            if a["accurate_over"] is not None and a["accurate_over"][0] <= lo and hi <= a["accurate_over"][1]]


def _exponent(n: Any) -> float | None:
    if n is None:
        return None
    value = as_exponent(n)
    if value.ndim or not value <= MEASURED_N[1]:
        raise ValueError(f"n must be one exponent in [1, 1e5] (the measured range), got {n!r}")
    return float(value)


def recommended_method(target: Any = "cpu", n: Any = None) -> str:
    """The model to use on ``target``: the cheapest measured one that meets :data:`ACCURACY_GOALS`.

    Parameters
    ----------
    target : {"gpu", "cpu", "software"}
        Where the lobe runs (:data:`TARGETS`).
    n : float, optional
        One material's exponent, in [1, 1e5]: the cheapest model accurate at
        n (a shader permutation per material, as engines choose one).
        Without it, the cheapest model accurate for every n.

    Returns
    -------
    str
        A model name for :func:`cubicbrdf.lobe` and the exports.

    Raises
    ------
    ValueError
        If ``target`` is not one of :data:`TARGETS`, or ``n`` is not one exponent in [1, 1e5].

    Examples
    --------
    >>> recommended_method("gpu")  # pow: AMD's transcendental unit hides it in a light loop
    'exact'
    >>> recommended_method("cpu")  # one exp2 beats log2 + exp2 in numba's float32 loops
    'exp2poly'
    >>> recommended_method("gpu", n=200)  # two issue slots a light where pow takes three
    'exp2lin'
    """
    if not isinstance(target, str) or normalise_name(target, "target") not in TARGETS:
        raise ValueError(f"target must be one of {', '.join(map(repr, TARGETS))}, got {target!r}")
    target = normalise_name(target, "target")
    costs = _measured()["cost"][target]["ratio_to_pow"]
    candidates = [m for m in _accurate(target, _exponent(n)) if costs.get(m) is not None]
    return min(candidates, key=lambda m: costs[m])
