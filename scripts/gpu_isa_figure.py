"""The GPU instruction-level figure of docs/performance.md from ``cubicbrdf bench --only isa --json`` output.

Each model's marginal static cost over pow's (``ratio_to_pow``, 64 lights) per architecture, uniform n
and n per pixel: ACO's inverse-throughput estimate on AMD, pipe-bound clocks of PTX (not SASS) on NVIDIA.

Usage: .venv/bin/python scripts/gpu_isa_figure.py docs/figures/bench-isa.json docs/figures
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cubicbrdf.plotting import COLOURS  # noqa: E402


def main(isa_json: str, directory: str, lights: str = "64") -> None:
    isa = json.loads(Path(isa_json).read_text())["gpu_isa"]
    archs = list(isa)
    models = [m for m in isa[archs[0]] if m not in ("baseline", "target", "exact")]
    fig, axes = plt.subplots(2, 1, figsize=(12, 7.5), sharex=True)
    width = 0.8 / len(models)
    for ax, variant, title in zip(axes, ("uniform", "per_fragment"), ("n uniform (struct loaded once)",
                                                                      "n per pixel (coefficients from from_n)")):
        for i, model in enumerate(models):
            ratios = [isa[a][model].get(variant, {}).get("lights", {}).get(lights, {}).get("ratio_to_pow")
                      for a in archs]
            xs = np.arange(len(archs)) + (i - (len(models) - 1) / 2) * width
            ax.bar(xs, [np.nan if r is None else r for r in ratios], width, color=COLOURS[model], label=model)
        ax.axhline(1.0, color="black", lw=1)
        ax.set_yscale("log")
        ax.set_ylabel("marginal cost / pow's")
        ax.set_title(f"{title}, {lights} lights: below 1 is cheaper than pow")
        ax.grid(axis="y", which="both", alpha=0.3)
    labels = [f"{a}\n{'ACO estimate' if isa[a]['target']['vendor'] == 'AMD' else 'PTX pipe bound (not SASS)'}"
              for a in archs]
    axes[1].set_xticks(np.arange(len(archs)), labels)
    axes[0].legend(ncol=5, fontsize=8, loc="upper left")
    fig.tight_layout()
    out = Path(directory)
    for suffix in ("png", "svg"):
        fig.savefig(out / f"gpu-isa-ratio-to-pow.{suffix}", dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:3])
