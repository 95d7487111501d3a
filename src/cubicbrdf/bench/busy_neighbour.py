"""``cubicbrdf bench --only busy``: the compiled kernels beside a busy process, per threading layer.

Compiled kernels on every thread in a fresh process, without and with a
competing busy-loop process, under numba's OpenMP threading layer with
OpenMP's default (spinning) wait policy, and under the layer the library
chooses (:func:`cubicbrdf.kernels.threading_layer`).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._checks import check_choice, check_positive_int

__all__ = ["BUSY_VARIANTS", "bench_busy_neighbour"]

_CHILD = r"""
import json, os, signal, sys, time
import numpy as np
layer, size, reps, hog, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
if layer != "library":
    import numba
    numba.config.THREADING_LAYER = layer
import cubicbrdf
from cubicbrdf import kernels
if threads:
    import numba
    kernels.threading_layer()  # the kernels' choice of layer first, as a first kernel call would make it
    numba.set_num_threads(threads)
rng = np.random.default_rng(0)
x = rng.random(size, dtype=np.float32)
n = np.exp(rng.uniform(0, np.log(1e4), size)).astype(np.float32)
draws = {
    "combined": lambda: cubicbrdf.lobe(x, 25.0, backend="numba"),
    "combined_per_element_n": lambda: cubicbrdf.lobe(x, n, backend="numba"),
    "exact_per_element_n": lambda: cubicbrdf.lobe(x, n, "exact", backend="numba"),
}
times = {state: {k: [] for k in draws} for state in ("quiet", "busy")}
cpu = {state: {k: [] for k in draws} for state in ("quiet", "busy")}
for f in draws.values():
    f(); f()
for _ in range(reps):
    for state, sig in (("quiet", signal.SIGSTOP), ("busy", signal.SIGCONT)):
        os.kill(hog, sig)
        time.sleep(0.05)
        for k, f in draws.items():
            c0, t0 = time.process_time(), time.perf_counter()
            f()
            times[state][k].append(time.perf_counter() - t0)
            time.sleep(0.001)  # the caller's own work between calls, where idle workers may spin
            cpu[state][k].append(time.process_time() - c0)
os.kill(hog, signal.SIGSTOP)
q, b = ({k: np.asarray(v) for k, v in times[s].items()} for s in ("quiet", "busy"))
med = lambda d: {k: float(np.median(v)) * 1e3 for k, v in d.items()}
print(json.dumps({"layer": kernels.threading_layer(), "threads": kernels.num_threads(),
                  "quiet_ms": med(q), "busy_ms": med(b), "slowdown": {k: float(np.median(b[k] / q[k])) for k in q},
                  "quiet_cpu_ms": med(cpu["quiet"]), "busy_cpu_ms": med(cpu["busy"])}))
"""


def _child_env(layer: str) -> dict[str, str]:
    env = dict(os.environ)
    if layer == "omp":  # OpenMP's own default: idle workers spin (what a user gets who sets nothing)
        env.pop("OMP_WAIT_POLICY", None)
    return env


def _run_child(layer: str, size: int, reps: int, hog: int, threads: int) -> dict[str, Any]:
    res = subprocess.run([sys.executable, "-c", _CHILD, layer, str(size), str(reps), str(hog), str(threads)],
                         capture_output=True,
                         text=True, env=_child_env(layer), timeout=600)
    if res.returncode != 0:
        raise RuntimeError(f"busy-neighbour child ({layer}) failed: {res.stderr.strip()[-400:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


BUSY_VARIANTS = {"omp": ("omp", 0), "library": ("library", 0), "library_1thread": ("library", 1)}
"""Child processes of the busy-neighbour case: key -> (threading layer, threads; 0 = all)."""


def bench_busy_neighbour(size: int = 1 << 22, reps: int = 15, variants: Sequence[str] = tuple(BUSY_VARIANTS),
                         alternations: int = 3) -> dict[str, Any]:
    """The compiled kernels in fresh processes, with and without one busy neighbour.

    One busy-loop process is started; for each variant (``"omp"``: numba's
    OpenMP layer with OpenMP's default spinning wait, every thread;
    ``"library"``: the layer cubicbrdf chooses, every thread;
    ``"library_1thread"``: the same on one thread) a child process times the combined lobe (scalar n,
    and an array n) and x^n with an array n in rounds that alternate the
    neighbour paused (SIGSTOP, "quiet") and running (SIGCONT, "busy"), so each
    slowdown is a ratio of paired rounds. Other load on the machine is in both.

    Each call is followed by 1 ms of sleep (the caller's own work), and the
    process's CPU time over call and sleep is recorded too: OpenMP's idle
    workers spin through it, which is the time a neighbour loses.

    The variants' children run in turn, ``alternations`` times (each with
    about ``reps / alternations`` rounds), so that a burst of other load
    falls on all of them; each figure is the median over a variant's children.

    Returns
    -------
    dict
        ``{"<layer>": {"layer": name, "threads": T, "quiet_ms": {case: t}, "busy_ms": {case: t},
        "slowdown": {case: median busy / quiet}, "quiet_cpu_ms": {case: c}, "busy_cpu_ms": {case: c}},
        "size": N}``; ``*_ms`` are wall-clock medians of the call, ``*_cpu_ms`` of the CPU time.
    """
    import signal

    check_positive_int(size, "size", minimum=1, maximum=2**28)
    check_positive_int(reps, "reps", minimum=1, maximum=1000)
    check_positive_int(alternations, "alternations", minimum=1, maximum=100)
    variants = [check_choice(key, BUSY_VARIANTS, what="variant") for key in variants]
    runs: dict[str, list[dict[str, Any]]] = {key: [] for key in variants}
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        os.kill(hog.pid, signal.SIGSTOP)
        for _ in range(alternations):
            for key in variants:
                layer, threads = BUSY_VARIANTS[key]
                runs[key].append(_run_child(layer, size, max(1, reps // alternations), hog.pid, threads))
    finally:
        hog.kill()
        hog.wait()
    out: dict[str, Any] = {"size": size}
    for key, children in runs.items():
        row: dict[str, Any] = {"layer": children[0]["layer"], "threads": children[0]["threads"]}
        for field in ("quiet_ms", "busy_ms", "slowdown", "quiet_cpu_ms", "busy_cpu_ms"):
            row[field] = {case: float(np.median([c[field][case] for c in children])) for case in children[0][field]}
        out[key] = row
    return out
