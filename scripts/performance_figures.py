"""Figures of docs/performance.md from ``cubicbrdf bench --json`` output.

Usage: .venv/bin/python scripts/performance_figures.py docs/figures/bench.json docs/figures
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from cubicbrdf.plotting import plot_frame_times, plot_throughput


def main(bench_json: str, directory: str) -> None:
    doc = json.loads(Path(bench_json).read_text())
    out = Path(directory)
    plot_throughput(doc, "cpu", [out / "bench-throughput.png", out / "bench-throughput.svg"])
    if "cpu_frame_x" in doc:
        plot_throughput(doc, "cpu_frame_x", [out / "bench-throughput-frame-x.png", out / "bench-throughput-frame-x.svg"])
    if "frame" in doc:
        plot_frame_times(doc, [out / "bench-frame-times.png", out / "bench-frame-times.svg"])


if __name__ == "__main__":
    main(*sys.argv[1:3])
