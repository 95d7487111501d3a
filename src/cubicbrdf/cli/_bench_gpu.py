"""``cubicbrdf bench``'s GPU part on the command line: run :func:`cubicbrdf.bench.bench_gpu`, print its tables."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from typing import Any


def run_gpu(parts: tuple[str, ...], args: argparse.Namespace) -> dict[str, Any] | None:
    """The ``gpu`` entry of the bench JSON; None (after one line on stderr) when only gpu was asked and there is
    no CUDA device. With other parts asked, a missing device is recorded (``available: false``) and said."""
    from ..bench import GPUBenchConfig, bench_gpu

    config = GPUBenchConfig.quick() if args.quick else GPUBenchConfig()
    if args.models is not None:
        config = replace(config, methods=args.models)
    if args.reps is not None:  # the timed rounds of every figure, as for the other parts
        config = replace(config, reps=args.reps)
    print("bench: gpu ...", file=sys.stderr)
    result = bench_gpu(config)
    failed = [part for part in ("throughput", "alu", "sass") if "error" in result.get(part, {})]
    if failed:
        print(f"cubicbrdf bench: gpu {', '.join(failed)} failed (recorded in the JSON)", file=sys.stderr)
    if not result["available"]:
        if parts == ("gpu",):
            print(f"cubicbrdf bench: failed: --only gpu: {result['reason']}", file=sys.stderr)
            return None
        print(f"cubicbrdf bench: {result['reason']}; skipping gpu", file=sys.stderr)
    return result


def _g(v: float | None, width: int, digits: int = 2) -> str:
    return f"{v:{width}.{digits}f}" if isinstance(v, (int, float)) else f"{'-':>{width}s}"


def gpu_report(gpu: dict[str, Any]) -> list[str]:
    """The report's lines for the ``gpu`` entry."""
    if not gpu["available"]:
        return [f"gpu: {gpu['reason']}"]
    d = gpu["device"]
    head = [f"gpu: {d['name']} (sm_{d['compute_capability']}, driver {d['driver']}, CUDA {d['cuda_runtime']}, "
            f"CuPy {d['cupy']})"]
    failed = [f"gpu {part}: failed: {gpu[part]['error']}" for part in ("throughput", "alu", "sass")
              if "error" in gpu[part]]
    if failed:
        return [*head, *failed]
    return head + _tables(gpu)


def _tables(gpu: dict[str, Any]) -> list[str]:
    c, t, alu, sass = gpu["config"], gpu["throughput"], gpu["alu"], gpu["sass"]
    models = c["methods"]
    lines = [f"gpu throughput over {c['size']:,} float32 values (Gvalues/s; powf {t['powf']['values_per_s'] / 1e9:.2f}, "
             f"__powf {t['__powf']['values_per_s'] / 1e9:.2f}, copy kernel {t['copy']['values_per_s'] / 1e9:.2f}, "
             f"memcpy {t['memcpy']['values_per_s'] / 1e9:.2f})",
             f"{'model':10s} {'Gval/s':>8s} {'t/powf':>7s} {'t/__powf':>8s} {'t/copy':>7s} {'max error':>10s}"]
    for m in models:
        r = t[m]
        lines.append(f"{m:10s} {r['values_per_s'] / 1e9:8.2f} {r['ratio_to_powf']:7.2f} {r['ratio_to_fast_powf']:8.2f} "
                     f"{r['ratio_to_copy']:7.2f} {r['max_abs_error']:10.2e}")
    lines += ["", f"gpu alu: {c['lights']} lights a thread, {alu['evaluations']:,} evaluations; marginal ms over "
                  f"{alu['baseline_ms']:.3f} ms (n = {c['n']:g}) / {alu['per_thread_baseline_ms']:.3f} ms "
                  f"(n per thread in [{c['n_range'][0]:g}, {c['n_range'][1]:g}], from_n)",
              f"{'model':10s} {'ms':>7s} {'ns/eval':>8s} {'x pow':>6s} {'x __powf':>8s} {'ms n/thr':>9s} {'x pow':>6s}"]
    for m in ("__powf", *models):
        r = alu[m]
        lines.append(f"{m:10s} {_g(r['marginal_ms'], 7, 3)} {_g(r['ns_per_evaluation'], 8, 4)} "
                     f"{_g(r.get('ratio_to_pow'), 6)} {_g(r.get('ratio_to_fast_pow'), 8)} "
                     f"{_g(r['per_thread_marginal_ms'], 9, 3)} {_g(r.get('per_thread_ratio_to_pow'), 6)}")
    if not sass["available"]:
        return [*lines, "", f"gpu sass: not measured ({sass['reason']})"]
    lines += ["", f"gpu sass ({sass['arch']}): static instructions of one evaluation; ops = the GLSL annotation",
              f"{'model':10s} {'FFMA':>5s} {'MUFU':>5s} {'FMUL':>5s} {'FADD':>5s} {'cmp/sel':>7s} {'control':>7s} "
              f"{'other':>5s} {'total':>5s}  ops (fma, transcendental)"]
    for m in ("powf", "__powf", *models):
        mix = sass[m]["mix"]
        ops = sass[m].get("operation_counts")
        lines.append(f"{m:10s} {mix['fma']:5d} {mix['mufu']:5d} {mix['fmul']:5d} {mix['fadd']:5d} "
                     f"{mix['compare_select']:7d} {mix['control']:7d} {mix['other'] + mix['memory']:5d} "
                     f"{mix['total']:5d}  " + (f"{ops['fma']}, {ops['transcendental']}" if ops else "-"))
    return lines
