"""Cost of each candidate form of x exp2(-t P(t)) on the GPU compilers, beside pow (docs/beyond.md's table).

Every candidate is registered as a throw-away model (its GLSL only) and
measured by :func:`cubicbrdf.bench.isa.measure` exactly as the registry's models
are: the GL bench's fragment shader, uniform n (the struct loaded once), 64
lights; ratio_to_pow is the marginal inverse throughput (AMD, ACO) or
pipe-bound cycles (NVIDIA sm_90 PTX) over pow's in the same run.

Candidates (u = 1 - x; c the struct's fields):

- ``p1``: y = c0 u (one coefficient)               - ``p2``: y = u (c0 + u c1)
- ``p1x``: y = x c0 - c0, one MAD (``exp2lin``; float32-accurate where the compiler fuses it)
- ``p2x``: y = c0 + x (c1 + x c2), two MADs (y(1) = 0 by c0 + c1 + c2 = 0; the same fusion caveat)
- ``p3``: y = u (c0 + u (c1 + u c2))               - ``p4``: y = u (c0 + u (c1 + u (c2 + u c3)))
- ``p4x``: R cubic in x, y = x R - R (needs FMA contraction for float32 accuracy)
- ``p4sub``: R cubic in x, y = (x - 1) R
- ``branch``: p3 for n >= 2.5 and p4x below, on a uniform flag
- ``exp2poly``: the registered model (R cubic in x, y = mix(-R, 0, x))

Accuracy: the per-n minimax fit of each number of coefficients
(``scripts/fit_exp2poly.py``'s ``fit_one``: the larger of whole-lobe absolute
error / (1/255) and epicentre relative error / 0.2 %), and the smallest n from
which it meets both goals at every n (bisected on the fit's worst envelope,
which falls with n). The forms of one number of coefficients differ only in
rounding (float32), not in the function they evaluate.

Usage: PYTHONPATH=src .venv/bin/python scripts/exp2poly_candidates.py   (about 4 minutes: the fits)
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np

import cubicbrdf
from cubicbrdf.bench.isa import measure
from cubicbrdf.lobes import LobeModel, shader_spec
from cubicbrdf.lobes.model import unregister

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fit_exp2poly import fit_one  # noqa: E402  (the fit script beside this one)

BODIES = {
    "p1": ("float y = c.c0 * (x - 1.0);", 1),
    "p1x": ("float y = x * c.c0 - c.c0;", 1),
    "p2": ("float u = 1.0 - x;\n    float y = u * (c.c0 + u * c.c1);", 2),
    "p2x": ("float y = c.c0 + x * (c.c1 + x * c.c2);", 3),
    "p3": ("float u = 1.0 - x;\n    float y = u * (c.c0 + u * (c.c1 + u * c.c2));", 3),
    "p4": ("float u = 1.0 - x;\n    float y = u * (c.c0 + u * (c.c1 + u * (c.c2 + u * c.c3)));", 4),
    "p4x": ("float r = c.c0 + x * (c.c1 + x * (c.c2 + x * c.c3));\n    float y = x * r - r;", 4),
    "p4sub": ("float r = c.c0 + x * (c.c1 + x * (c.c2 + x * c.c3));\n    float y = (x - 1.0) * r;", 4),
    "branch": ("float y;\n    if (c.c4 > 0.5) {\n        float r = c.c0 + x * (c.c1 + x * (c.c2 + x * c.c3));\n"
               "        y = x * r - r;\n    } else {\n        float u = 1.0 - x;\n"
               "        y = u * (c.c0 + u * (c.c1 + u * c.c2));\n    }", 5),
}
ARCHS = ("gfx1030", "gfx1100", "sm_90")
COEFFICIENTS = {"p1": 1, "p1x": 1, "p2": 2, "p2x": 2, "p3": 3, "p4": 4, "p4x": 4, "p4sub": 4}
"""The number of k_j each candidate's exponent has (p2x's three fields hold two k_j: y(1) = 0 ties them)."""


def _register(directory: Path) -> list[str]:
    names = []
    for key, (body, fields) in BODIES.items():
        name = f"candidate_{key}"
        struct = f"CubicbrdfCandidate{key.capitalize()}"
        record = NamedTuple(struct, [(f"c{i}", float) for i in range(fields)])
        decl = "".join(f"    float c{i};\n" for i in range(fields))
        glsl = directory / f"{name}.glsl"
        glsl.write_text(f"struct {struct} {{\n{decl}}};\n\n"
                        f"// ops: add=0 mul=0 fma=0 div=0 rcp=0 transcendental=1 compare=0 select=0\n"
                        f"float cubicbrdf_{name}(float x, {struct} c) {{\n    x = clamp(x, 0.0, 1.0);\n"
                        f"    {body}\n    return x * exp2(y);\n}}\n")

        def coefficients(n, _record=record, _fields=fields, **_):
            return _record(*([-1.0] * _fields))

        cubicbrdf.register_model(LobeModel(
            name, lambda x, n: x, lambda x, n: np.ones_like(x), name, "candidate",
            shaders={"": shader_spec(f"cubicbrdf_{name}", struct, coefficients, record)},
            glsl=str(glsl), kernel=None, kernel_reason="a throw-away candidate", order=1000))
        names.append(name)
    return names


def _worst(coefficients: int, n: float, start: list[float] | None = None) -> tuple[float, list[float]]:
    k, worst = fit_one(n, start or [1.0, 0.5, 1 / 3, 0.25][:coefficients], iterations=80)
    return worst, list(k)


def accurate_from(coefficients: int) -> float:
    """The smallest n from which the per-n optimum of ``coefficients`` meets both goals (1.0: every n)."""
    ns = np.geomspace(1.0 + 1e-3, 1e3, 61)[::-1]  # from large n down: each fit starts from its neighbour's
    start, below = None, None
    for n in ns:
        worst, start = _worst(coefficients, n, start)
        if worst > 1:
            below = n
            break
    if below is None:
        return 1.0
    lo, hi = float(below), float(ns[list(ns).index(below) - 1])
    for _ in range(30):
        mid = np.sqrt(lo * hi)
        worst, _k = _worst(coefficients, mid, start)
        lo, hi = (mid, hi) if worst > 1 else (lo, mid)
    return hi


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        names = _register(Path(tmp))
        try:
            models = ["exact", "sg", "poly8", "combined", "exp2poly", *names]
            r = measure(models=models, archs=ARCHS, lights=(64,), variants=("uniform",), stages=("fragment",))
        finally:
            for name in names:
                unregister(name)
    from_n = {j: accurate_from(j) for j in (1, 2, 3, 4)}
    print(f"{'model':18s}" + "".join(f"{a:>10s}" for a in ARCHS)
          + "   AMD VALU / trans a light   meets both goals for n >=")
    for m in models:
        entries = [r[a][m]["uniform"]["lights"]["64"] for a in ARCHS]
        amd = entries[1]["marginal"]["counts"]
        key = m.removeprefix("candidate_")
        j = COEFFICIENTS.get(key)
        accurate = f"{from_n[j]:.2f} (per-n optimum)" if j else ""
        print(f"{key:18s}" + "".join(f"{e['ratio_to_pow']:10.2f}" for e in entries)
              + f"   {amd['valu'] / 64:4.1f} / {amd['transcendental'] / 64:.1f}              {accurate}")


if __name__ == "__main__":
    main()
