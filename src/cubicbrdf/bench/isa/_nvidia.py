"""NVIDIA: PTX from clang's CUDA front end (no CUDA SDK), its instruction mix and a pipe-bound cost.

PTX is NVIDIA's virtual ISA, not SASS (what the GPU runs): ptxas schedules,
allocates registers and may expand or fuse instructions. The counts here
are PTX instructions, with the maths functions as their approximate
(fast-maths) instructions (``cuda_prelude.h``) and the light loop fully
unrolled, so the static count is the executed count (both sides of a
branch count).

Cost model, per warp on one SM (compute capability 8.6 to 12.x: Ada sm_89,
Hopper sm_90): the CUDA Best Practices Guide's arithmetic throughput table
gives 128 results per clock per SM for 32-bit floating-point add, multiply
and multiply-add and 16 for the special functions (reciprocal, reciprocal
square root, log2, exp2, sine, cosine: the MUFU unit); and each of the SM's
four schedulers issues one warp instruction per clock. A warp's
instructions then need at least ``max(32 fp32 / 128, 32 mufu / 16, total / 4)``
clocks of one SM. Division is an instruction sequence in SASS: assumed
(not read from SASS here) to be one MUFU reciprocal plus FP32 work,
:data:`DIVISION_SEQUENCES`.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from collections import Counter
from importlib import resources
from pathlib import Path
from typing import Any

from ._errors import GPUISAUnavailableError, ISACompileError

ARCHS = ("sm_89", "sm_90")
PTX_CLASSES = ("fp32", "mufu", "division", "memory", "call", "other", "total")
"""Classes of :func:`classify`; ``total`` is their sum (PTX instructions)."""
FP32_PER_CLOCK = 128
MUFU_PER_CLOCK = 16
ISSUE_PER_CLOCK = 4
DIVISION_SEQUENCES = {"div.approx": (1, 1), "div.full": (1, 3), "div.rn": (1, 8), "rcp.rn": (1, 6), "sqrt.rn": (1, 6)}
"""PTX division-like instruction -> assumed (MUFU, FP32) instructions of its SASS sequence."""
LIBDEVICE_PATHS = ("/usr/local/cuda/nvvm/libdevice/libdevice.10.bc", "/usr/lib/nvidia-cuda-toolkit/libdevice/libdevice.10.bc",
                   "/usr/lib/cuda/nvvm/libdevice/libdevice.10.bc")
CLANG = "clang++-19"

_INSTRUCTION = re.compile(r"^(?:@!?%\w+\s+)?(?P<op>[a-z][a-z0-9_]*(?:\.[a-z0-9_]+)*)\b")
_MUFU = re.compile(r"^(ex2|lg2|rcp|rsqrt|sqrt|sin|cos|tanh)\.approx\b")
_DIVISION = re.compile(r"^(div\.(approx|full|rn|rz|rm|rp)|rcp\.(rn|rz|rm|rp)|sqrt\.(rn|rz|rm|rp))\b.*\.f32$")
_FP32 = re.compile(r"^(add|sub|mul|fma|mad)\b.*\.f32$")
_MEMORY = re.compile(r"^(ld|st|ldu|tex|tld4|suld|sust|atom|red|prefetch)\b")


def branches(ptx_body: str) -> int:
    """Branch instructions (``bra``) of a PTX body: where both sides of a branch are counted."""
    return len(re.findall(r"^\s*(?:@!?%\w+\s+)?bra(?:\.uni)?\s", ptx_body, re.M))


def classify(ptx_body: str) -> dict[str, Any]:
    """PTX instruction counts of one function body by class, and the division instructions by kind.

    ``fp32``: add, sub, mul, fma, mad on .f32; ``mufu``: the ``.approx``
    special functions; ``division``: f32 division, and IEEE reciprocal and
    square root (SASS sequences); ``memory``: loads, stores, textures;
    ``call``: calls left unresolved (no libdevice); ``other``: the rest
    (compare, select, min/max, moves, conversions, integer, branches).

    Examples
    --------
    >>> c = classify("lg2.approx.ftz.f32 %f2, %f1;\\nmul.ftz.f32 %f3, %f2, %f0;\\nex2.approx.ftz.f32 %f4, %f3;\\n"
    ...              "div.approx.ftz.f32 %f5, %f4, %f1;\\n@%p1 bra $L__BB0_2;")
    >>> c["counts"]
    {'fp32': 1, 'mufu': 2, 'division': 1, 'memory': 0, 'call': 0, 'other': 1, 'total': 5}
    >>> c["divisions"]
    {'div.approx': 1}
    """
    counts = Counter({key: 0 for key in PTX_CLASSES})
    divisions: Counter[str] = Counter()
    calls: Counter[str] = Counter()
    lines = ptx_body.splitlines()
    for i, raw in enumerate(lines):
        line = raw.strip()
        if not line or line.startswith(("//", ".", "{", "}", "$", ")", "(")) or line.endswith(":"):
            continue
        match = _INSTRUCTION.match(line)
        if not match:
            continue
        op = match.group("op")
        if _MUFU.match(op):
            counts["mufu"] += 1
        elif _DIVISION.match(op):
            counts["division"] += 1
            divisions[".".join(op.split(".")[:2])] += 1
        elif _FP32.match(op):
            counts["fp32"] += 1
        elif _MEMORY.match(op):
            counts["memory"] += 1
        elif op.startswith("call"):
            counts["call"] += 1
            # the callee follows the return value on a later line: "call.uni (retval0), atan2f, (...);"
            text = " ".join(ln.strip() for ln in lines[i:i + 4])
            callee = re.search(r"call(?:\.uni)?\s+(?:\([^)]*\),\s*)?(\w+)", text)
            calls[callee.group(1) if callee else "?"] += 1
        else:
            counts["other"] += 1
        counts["total"] += 1
    return {"counts": dict(counts), "divisions": dict(divisions), "calls": dict(calls)}


def pipe_cycles(counts: dict[str, int], divisions: dict[str, int]) -> dict[str, float]:
    """SM clocks per warp of each bound (fp32, mufu, issue) and their maximum ``pipe_bound`` (see the module docstring).

    Examples
    --------
    >>> pipe_cycles({"fp32": 1, "mufu": 2, "total": 3}, {})  # __powf: lg2, mul, ex2
    {'fp32': 0.25, 'mufu': 4.0, 'issue': 0.75, 'pipe_bound': 4.0}
    """
    mufu = counts.get("mufu", 0) + sum(DIVISION_SEQUENCES[k][0] * v for k, v in divisions.items())
    fp32 = counts.get("fp32", 0) + sum(DIVISION_SEQUENCES[k][1] * v for k, v in divisions.items())
    issue = counts.get("total", 0) + sum((sum(DIVISION_SEQUENCES[k]) - 1) * v for k, v in divisions.items())
    out = {"fp32": 32 * fp32 / FP32_PER_CLOCK, "mufu": 32 * mufu / MUFU_PER_CLOCK, "issue": issue / ISSUE_PER_CLOCK}
    out["pipe_bound"] = max(out.values())
    return out


def functions(ptx: str) -> dict[str, str]:
    """PTX kernel name -> its body."""
    out = {}
    for match in re.finditer(r"\.entry\s+(\w+)\s*\((.*?)\n\}", ptx, re.DOTALL):
        out[match.group(1)] = match.group(2)
    return out


def libdevice() -> Path | None:
    """CUDA's libdevice bitcode where a CUDA toolkit put it (None: not installed)."""
    candidates = [Path(p) for p in LIBDEVICE_PATHS] + sorted(Path("/usr/local").glob("cuda-*/nvvm/libdevice/libdevice.10.bc"))
    return next((p for p in candidates if p.is_file()), None)


def compile_ptx(source: str, arch: str, library: Path | None) -> str:
    """PTX of CUDA ``source`` for ``arch`` from clang, or raise.

    The options mirror ``nvcc -use_fast_math`` (flush denormals to zero;
    ``x / y`` as ``div.approx``, nvcc's ``__fdividef``: ``-nvptx-prec-divf32=0``;
    contractions to FMA, no reassociation) and the maths functions are their
    approximate instructions (``cuda_prelude.h``). Loops are unrolled in
    full (``-unroll-threshold``), as the light loop is on the AMD side, so
    that each light's instructions appear.
    """
    clang = shutil.which(CLANG)
    if clang is None:
        raise GPUISAUnavailableError(f"{CLANG} is not on PATH: install Debian's clang-19")
    prelude = resources.files("cubicbrdf.bench.isa").joinpath("cuda_prelude.h").read_text()
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "prelude.h").write_text(prelude)
        src = Path(tmp) / "kernels.cu"
        src.write_text(source)
        out = Path(tmp) / "kernels.ptx"
        linked = (["-DCUBICBRDF_LIBDEVICE", "-Xclang", "-mlink-builtin-bitcode", "-Xclang", str(library)]
                  if library is not None else [])
        cmd = [clang, "-x", "cuda", "--cuda-device-only", f"--cuda-gpu-arch={arch}", "-S", "-O3", "-nocudainc",
               "-nocudalib", "-ffast-math", "-fno-associative-math", "-fcuda-flush-denormals-to-zero", "-std=c++17", "-w",
               "-Wno-unknown-cuda-version", "-mllvm", "-unroll-threshold=1000000", "-mllvm", "-nvptx-prec-divf32=0", *linked,
               "-include", str(Path(tmp) / "prelude.h"), "-o", str(out), str(src)]
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if res.returncode:
            errors = [ln for ln in res.stderr.splitlines() if "error" in ln] or [res.stderr.strip()]
            raise ISACompileError(f"{CLANG}: " + "; ".join(errors[:3]))
        return out.read_text()
