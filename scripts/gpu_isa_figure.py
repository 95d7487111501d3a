"""The GPU instruction-level figure and tables of docs/performance.md from ``cubicbrdf bench --only isa --json`` output.

Each model's marginal static cost over pow's (``ratio_to_pow``, 64 lights) per architecture, uniform n
and n per pixel: ACO's inverse-throughput estimate on AMD, pipe-bound clocks of PTX (not SASS) on NVIDIA.

Usage: .venv/bin/python scripts/gpu_isa_figure.py docs/figures/bench-isa.json docs/figures
(writes gpu-isa-ratio-to-pow.png/.svg there and prints the Markdown tables)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cubicbrdf.plotting import COLOURS


def main(isa_json: str, directory: str, lights: str = "64") -> None:
    isa = json.loads(Path(isa_json).read_text())["gpu_isa"]
    archs = list(isa)
    models = [m for m in isa[archs[0]] if m not in ("baseline", "target", "exact")]
    fig, axes = plt.subplots(2, 1, figsize=(13, 7.5), sharex=True)
    width = 0.8 / len(models)
    for ax, variant, title in zip(axes, ("uniform", "per_fragment"), ("n uniform (struct loaded once)",
                                                                      "n per pixel (coefficients from from_n)")):
        for i, model in enumerate(models):
            ratios = [isa[a][model].get(variant, {}).get("lights", {}).get(lights, {}).get("ratio_to_pow")
                      for a in archs]
            xs = np.arange(len(archs)) + (i - (len(models) - 1) / 2) * width
            # the registry gives a model's forms one colour: the monomial forms hatched, the power-k presets shaded
            shade = 0.55 + 0.45 * (i % 2) if model.startswith("power_k") else 1.0
            ax.bar(xs, [np.nan if r is None else r for r in ratios], width, color=COLOURS[model], alpha=shade,
                   hatch="//" if model.endswith(":monomial") else None, edgecolor="white", linewidth=0.3, label=model)
        ax.axhline(1.0, color="black", lw=1)
        ax.set_yscale("log")
        ax.set_ylabel("marginal cost / pow's")
        ax.set_title(f"{title}, {lights} lights: below 1 is cheaper than pow")
        ax.grid(axis="y", which="both", alpha=0.3)
    labels = [f"{a}\n{'ACO estimate' if isa[a]['target']['vendor'] == 'AMD' else 'PTX pipe bound (not SASS)'}"
              for a in archs]
    axes[1].set_xticks(np.arange(len(archs)), labels)
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    out = Path(directory)
    for suffix in ("png", "svg"):
        fig.savefig(out / f"gpu-isa-ratio-to-pow.{suffix}", dpi=110)


def _cell(entry: dict | None, key: str) -> str:
    value = None if entry is None else entry.get(key)
    return "-" if value is None else f"{value:.2f}"


def tables(isa: dict, lights: str = "64") -> str:
    """Markdown: ratio to pow (and alone) per model and architecture; instructions a light on each."""
    archs = list(isa)
    models = [m for m in isa[archs[0]] if m not in ("baseline", "target")]
    out = []
    for variant in ("uniform", "per_fragment"):
        out += [f"**{variant}**, {lights} lights: ratio to pow (lobe alone)", "",
                "| model | " + " | ".join(archs) + " |", "|---|" + "---:|" * len(archs)]
        for model in models:
            cells = []
            for arch in archs:
                entry = isa[arch][model].get(variant, {}).get("lights", {}).get(lights)
                cells.append(f"{_cell(entry, 'ratio_to_pow')} ({_cell(entry, 'ratio_to_pow_alone')})")
            out.append(f"| {model} | " + " | ".join(cells) + " |")
        out.append("")
    out += [f"Instructions a light (uniform, {lights} lights, marginal over the baseline): AMD transcendental + VALU "
            "(other); NVIDIA PTX MUFU + division + FP32 (other)", "",
            "| model | " + " | ".join(archs) + " |", "|---|" + "---:|" * len(archs)]
    for model in models:
        cells = []
        for arch in archs:
            counts = isa[arch][model]["uniform"]["lights"][lights]["marginal"]["counts"]
            n = int(lights)
            if isa[arch]["target"]["vendor"] == "NVIDIA":
                main_ = counts["mufu"] + counts["division"] + counts["fp32"]
                cells.append(f"{counts['mufu'] / n:.0f}+{counts['division'] / n:.0f}+{counts['fp32'] / n:.0f} "
                             f"({(counts['total'] - main_) / n:.0f})")
            else:
                main_ = counts["transcendental"] + counts["valu"]
                cells.append(f"{counts['transcendental'] / n:.0f}+{counts['valu'] / n:.0f} "
                             f"({(counts['total'] - main_) / n:.0f})")
        out.append(f"| {model} | " + " | ".join(cells) + " |")
    return "\n".join(out)


if __name__ == "__main__":
    main(*sys.argv[1:3])
    print(tables(json.loads(Path(sys.argv[1]).read_text())["gpu_isa"]))
