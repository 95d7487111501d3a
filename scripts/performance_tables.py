"""Markdown tables of docs/performance.md from ``cubicbrdf bench --json`` output.

Usage: .venv/bin/python scripts/performance_tables.py docs/figures/bench.json
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def cpu_table(cpu: dict, models: list[str] | None = None) -> str:
    power, copy = cpu["np.power"], cpu["copy"]
    exact = cpu["exact"]["numba_1thread"]
    rows = ["| model | numpy | numba | numba, 1 thread | auto | auto / np.power | copy time / auto time "
            "| vs exact, numba 1 thread |", "|---|---|---|---|---|---|---|---|"]
    for model, row in cpu.items():
        if not isinstance(row, dict) or (models and model not in models):
            continue
        rows.append(f"| {model} | {row['numpy'] / 1e9:.3f} | {row['numba'] / 1e9:.3f} | {row['numba_1thread'] / 1e9:.3f} "
                    f"| {row['auto'] / 1e9:.3f} | {row['auto'] / power:.1f} | {copy / row['auto']:.2f} "
                    f"| {row['numba_1thread'] / exact:.1f} |")
    return "\n".join(rows)


def gl_table(gl: dict) -> str:
    rows = ["| model | load: ms | load: x pow | uniform: ms | uniform: x pow |", "|---|---|---|---|---|"]
    for model, row in gl.items():
        if isinstance(row, dict):
            rows.append(f"| {model} | {row['marginal_ms']:.2f} | {row['ratio_to_pow']:.2f} "
                        f"| {row['uniform_marginal_ms']:.2f} | {row['uniform_ratio_to_pow']:.2f} |")
    return "\n".join(rows)


def frame_table(frame: dict) -> str:
    counts = list(next(iter(frame.values())))
    rows = ["| model | " + " | ".join(f"{c} light{'s' if c != '1' else ''}" for c in counts) + " |",
            "|---|" + "---|" * len(counts)]
    for model, row in frame.items():
        rows.append(f"| {model} | " + " | ".join(f"{row[c]:.1f}" for c in counts) + " |")
    return "\n".join(rows)


def main(path: str) -> None:
    doc = json.loads(Path(path).read_text())
    print(f"cpu, uniform x (np.power {doc['cpu']['np.power'] / 1e9:.3f}, copy {doc['cpu']['copy'] / 1e9:.3f}):\n")
    print(cpu_table(doc["cpu"]))
    print(f"\ncpu, frame x (np.power {doc['cpu_frame_x']['np.power'] / 1e9:.3f}, "
          f"copy {doc['cpu_frame_x']['copy'] / 1e9:.3f}):\n")
    print(cpu_table(doc["cpu_frame_x"]))
    print(f"\ngl (baseline {doc['gl']['baseline_ms']:.2f} ms):\n")
    print(gl_table(doc["gl"]))
    print("\nframe:\n")
    print(frame_table(doc["frame"]))


if __name__ == "__main__":
    main(sys.argv[1])
