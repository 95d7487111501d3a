"""Measure what docs/shaders.md reports: op counts and float32 error of every shader lobe on the GL device.

Usage: .venv/bin/python scripts/shader_report.py docs/figures/shaders.json
Prints a markdown table and writes the numbers as JSON.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from cubicbrdf import lobe
from cubicbrdf.glsl import OPERATION_KINDS, SHADER_LOBES, operation_counts
from cubicbrdf.render.evaluator import GLLobeEvaluator
from cubicbrdf.render.context import create_context, describe_context

N_VALUES = (1, 2, 5, 25, 100, 256, 1000)


def main(out: str) -> None:
    ctx = create_context()
    x = np.unique(np.concatenate([np.linspace(0, 1, 100001, dtype=np.float32),
                                  (1 - np.geomspace(1e-7, 1e-2, 1000)).astype(np.float32)]))
    x64 = x.astype(np.float64)
    rows = {}
    with GLLobeEvaluator(ctx) as ev:
        for key, sl in SHADER_LOBES.items():
            method, _, form = key.partition(":")
            options = {"form": form} if form else {}
            device, approx = {}, {}
            for n in N_VALUES:
                keep = x64**n >= 0.5 if method == "cubic" else slice(None)
                got = ev.evaluate(x, n, method, **options).astype(np.float64)
                device[n] = float(np.max(np.abs(got - lobe(x64, n, method, **options))[keep]))
                approx[n] = float(np.max(np.abs(lobe(x64, n, method, **options) - x64**n)[keep]))
            rows[key] = {"function": sl.function, "ops": operation_counts(method, **options),
                         "device_float32_error": device, "approximation_error": approx}
    doc = {"gl": describe_context(ctx), "n": list(N_VALUES), "models": rows}
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
    print(f"GL: {doc['gl']['renderer']}")
    print("| function | " + " | ".join(OPERATION_KINDS) + " | max GL float32 error | max abs error vs x^n (n=25 / 256) |")
    print("|---|" + "---|" * (len(OPERATION_KINDS) + 2))
    for row in rows.values():
        ops = " | ".join(str(row["ops"][k]) for k in OPERATION_KINDS)
        dev = max(row["device_float32_error"].values())
        print(f"| `{row['function']}` | {ops} | {dev:.2g} | {row['approximation_error'][25]:.3g} / {row['approximation_error'][256]:.3g} |")
    ctx.release()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "shaders.json")
