"""Regenerate ``src/cubicbrdf/_measured.py``, the measurements behind ``cubicbrdf.recommended_method``.

For every registered model without a free option:

- accuracy over real n in [1, 1e5]: the worst whole-lobe absolute error and
  the worst epicentre (x^n >= 1/2) relative error, float64, on 480 n (400
  log-spaced and every integer up to 80), per n 4001 cosines uniform in x and
  4001 uniform in t = (1 - x)/s over [0, min(1/s, 40)]; and ``accurate_over``,
  [first, last] of the longest run of those n at each of which the model
  meets both goals (None if it meets them at none). The model's own float64
  evaluation (``accuracy``: what the GPUs' and the kernels' float32 follows,
  within 1e-6), and for the ``software`` target what Mesa's llvmpipe itself
  computes (``accuracy_on``), where an unfused multiply-add can cost accuracy
  at large n;
- cost, as a ratio to pow (``exact``) in the same run:
  ``gpu``: the largest of ``cubicbrdf.bench.isa``'s ratio_to_pow over gfx1030,
  gfx1100 (Mesa RADV ACO, null device) and sm_90 (clang-19 PTX, pipe-bound
  model), fragment shader of ``bench --only gl``, uniform n, 64 lights;
  ``cpu``: the numba kernel's float32 throughput in a ``cubicbrdf bench --only
  cpu`` JSON; ``software``: llvmpipe's marginal time per light with uniform n
  in the same JSON (``gl`` part).

Usage: PYTHONPATH=src .venv/bin/python scripts/measure_recommendation.py BENCH.json
where BENCH.json came from ``cubicbrdf bench --only cpu,gl --json BENCH.json`` on the machine to describe.
"""

from __future__ import annotations

import json
import pprint
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import cubicbrdf
from cubicbrdf.bench.isa import measure
from cubicbrdf.lobes import get_model, variants
from cubicbrdf.recommend import ACCURACY_GOALS, MEASURED_N

OUT = Path(__file__).resolve().parents[1] / "src" / "cubicbrdf" / "_measured.py"
GPU_ARCHS = ("gfx1030", "gfx1100", "sm_90")
N_GRID = np.unique(np.concatenate([np.geomspace(*MEASURED_N, 400), np.arange(1, 81)]))


def _models() -> list[str]:
    return [key for key in variants() if ":" not in key and not {k for k in get_model(key).options if k != "form"}]


def _grid(n: float) -> np.ndarray:
    s = float(cubicbrdf.split_gap(n))
    x = np.unique(np.concatenate([np.linspace(0, 1, 4001), 1 - s * np.linspace(0, min(1 / s, 40.0), 4001)]))
    return x[(x >= 0) & (x <= 1)]


def accuracy(model: str, evaluate: Callable[[np.ndarray, float], np.ndarray] | None = None) -> dict[str, Any]:
    """Worst errors of ``model`` over N_GRID and the n over which it meets both goals.

    ``evaluate(x, n)`` computes the lobe (default: float64 numpy at float64
    cosines); on a device it gets float32 cosines, and x^n is taken at those.
    """
    worst: dict[str, Any] = {"whole_lobe_abs": 0.0, "whole_lobe_n": 1.0, "epicentre_rel": 0.0,
                             "epicentre_n": 1.0, "accurate_over": None}
    meets = []
    for n in N_GRID:
        x = _grid(n)
        if evaluate is None:
            got = cubicbrdf.lobe(x, n, model)
        else:
            x = np.unique(x.astype(np.float32)).astype(np.float64)
            got = evaluate(x, n).astype(np.float64)
        exact = x**n
        err = np.abs(got - exact)
        epi = exact >= 0.5
        whole, rel = float(err.max()), float((err[epi] / exact[epi]).max())
        if whole > worst["whole_lobe_abs"]:
            worst.update(whole_lobe_abs=whole, whole_lobe_n=float(n))
        if rel > worst["epicentre_rel"]:
            worst.update(epicentre_rel=rel, epicentre_n=float(n))
        meets.append(whole <= ACCURACY_GOALS["whole_lobe_abs"] and rel <= ACCURACY_GOALS["epicentre_rel"])
    worst["accurate_over"] = _longest_run(meets)
    return worst


def _longest_run(meets: list[bool]) -> list[float] | None:
    """[first n, last n] of the longest run of consecutive grid exponents that meet both goals."""
    best, start = None, None
    for i, ok in enumerate([*meets, False]):
        if ok and start is None:
            start = i
        elif not ok and start is not None:
            if best is None or i - start > best[1] - best[0] + 1:
                best = (start, i - 1)
            start = None
    return None if best is None else [float(N_GRID[best[0]]), float(N_GRID[best[1]])]


def llvmpipe_accuracy(models: list[str]) -> tuple[dict[str, Any], str]:
    """:func:`accuracy` of each model as Mesa's llvmpipe computes it (the GL evaluator's shader, float32)."""
    from cubicbrdf.render.context import create_context, describe_context
    from cubicbrdf.render.evaluator import GLLobeEvaluator

    ctx = create_context()
    try:
        renderer = describe_context(ctx)["renderer"]
        with GLLobeEvaluator(ctx) as ev:
            return {m: accuracy(m, lambda x, n, m=m: ev.evaluate(x.astype(np.float32), n, m)) for m in models}, renderer
    finally:
        ctx.release()


def main() -> None:
    bench = json.loads(Path(sys.argv[1]).read_text())
    models = _models()
    isa = measure(models=models, archs=GPU_ARCHS, lights=(64,), variants=("uniform",), stages=("fragment",))
    gpu = {arch: {m: isa[arch][m]["uniform"]["lights"]["64"]["ratio_to_pow"] for m in models} for arch in GPU_ARCHS}
    cpu = bench["cpu"]
    gl = bench["gl"]
    on_llvmpipe, renderer = llvmpipe_accuracy(models)
    data = {
        "accuracy": {m: accuracy(m) for m in models},
        "accuracy_on": {"software": on_llvmpipe,
                        "source": {"software": f"the GL lobe evaluator's shaders on {renderer}, float32 cosines"}},
        "cost": {
            "gpu": {"ratio_to_pow": {m: max(gpu[a][m] for a in GPU_ARCHS) for m in models}, "per_arch": gpu,
                    "source": ("cubicbrdf.bench.isa: ACO inverse throughput ("
                               f"{isa['gfx1100']['target']['driver']}, RADV null device) on gfx1030 and gfx1100, "
                               "PTX pipe-bound cycles (clang-19) on sm_90; the GL bench's fragment shader, uniform n, "
                               "64 lights; the largest ratio of the three")},
            "cpu": {"ratio_to_pow": {m: cpu["exact"]["numba"] / cpu[m]["numba"] for m in models if m in cpu},
                    "source": (f"cubicbrdf bench --only cpu: numba, float32, n = {bench['n']}, {bench['size']} values, "
                               f"{bench['machine']['cpu']}, {bench['machine']['cores']} cores")},
            "software": {"ratio_to_pow": {m: gl[m]["uniform_ratio_to_pow"] for m in models if m in gl},
                         "source": (f"cubicbrdf bench --only gl: {bench['machine']['gl']['renderer']}, "
                                    f"{bench['gl_size'][0]}x{bench['gl_size'][1]}, {bench['gl_lights']} lights, "
                                    "uniform n, marginal time per light")},
        },
    }
    text = ('"""Measurements behind :func:`cubicbrdf.recommended_method`; written by '
            'scripts/measure_recommendation.py (do not edit)."""\n\n'
            f"MEASURED = {pprint.pformat(data, width=110, sort_dicts=False)}\n")
    OUT.write_text(text)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
