"""AMD: SPIR-V through Mesa RADV's ACO compiler on RADV's null device, and the disassembly's mix.

``RADV_FORCE_FAMILY`` makes RADV create a device for a GPU family that is
not installed ("Null hardware (RADV GFX1100)"): pipelines compile through
ACO, the production compiler, and ``VK_KHR_pipeline_executable_properties``
returns its statistics (VGPRs, "Latency", "Inverse Throughput": ACO's
static estimates in cycles) and the disassembly ("Assembly"). The Vulkan
side is a small C program (``pipeline_stats.c``, compiled once into a cache
directory with ``cc ... -lvulkan``) run with the ICD and the family in its
own environment only.
"""

from __future__ import annotations

import hashlib
import json
import platform
import re
import shutil
import struct
import subprocess
import tempfile
from collections import Counter
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from ._errors import GPUISAUnavailableError, ISACompileError

FAMILIES = {"gfx900": "vega10", "gfx1030": "navi21", "gfx1100": "gfx1100"}
"""Architecture -> the RADV_FORCE_FAMILY spelling Mesa 22.3 accepts (GCN5 Vega 10, RDNA2 Navi 21, RDNA3)."""
ICD_DIRS = ("/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d")
AMD_CLASSES = ("valu", "transcendental", "salu", "memory", "other", "total")
"""Classes of :func:`classify`; ``total`` is their sum."""

_TRANSCENDENTAL = re.compile(r"^v_(exp|log|rcp|rsq|sqrt|sin|cos)(_|$)")
_MEMORY = re.compile(r"^(s_(load|buffer_load|store|buffer_store|dcache|scratch)|buffer_|global_|flat_|scratch_|"
                     r"image_|tbuffer_|ds_|lds_)")
_SALU_OTHER = re.compile(r"^s_(waitcnt|nop|endpgm|branch|cbranch|clause|delay_alu|sendmsg|setprio|inst_prefetch|"
                         r"code_end|barrier|sleep|icache|ttrace|trap|setkill|set_inst_prefetch)")


def classify(assembly: str) -> dict[str, int]:
    """Instruction counts of ACO's disassembly by class.

    ``transcendental``: ``v_exp/v_log/v_rcp/v_rsq/v_sqrt/v_sin/v_cos`` (any
    type); ``valu``: the other ``v_*``; ``memory``: scalar and vector memory,
    LDS and image instructions; ``salu``: other ``s_*`` but waits, branches,
    clauses and the end (``other``, with exports).

    Examples
    --------
    >>> classify("BB0:\\n\\tv_log_f32_e32 v0, v0 ; 7e004f00\\n\\tv_mul_f32_e32 v0, s0, v0 ; 10000000\\n"
    ...          "\\tv_exp_f32_e32 v0, v0 ; 7e004b00\\n\\ts_endpgm ; bfb00000\\n")
    {'valu': 1, 'transcendental': 2, 'salu': 0, 'memory': 0, 'other': 1, 'total': 4}
    """
    counts = Counter({key: 0 for key in AMD_CLASSES})
    for line in assembly.splitlines():
        line = line.strip()
        if not line or line.endswith(":") or line.startswith(";"):
            continue
        op = line.split(None, 1)[0]
        if _TRANSCENDENTAL.match(op):
            counts["transcendental"] += 1
        elif _MEMORY.match(op):
            counts["memory"] += 1
        elif op.startswith("v_"):
            counts["valu"] += 1
        elif op.startswith("s_") and not _SALU_OTHER.match(op):
            counts["salu"] += 1
        else:
            counts["other"] += 1
        counts["total"] += 1
    return dict(counts)


# ----------------------------------------------------------------------------- tools and the helper
def _tool(name: str, package: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise GPUISAUnavailableError(f"{name} is not on PATH: install Debian's {package}")
    return path


def radv_icd() -> Path:
    """The RADV ICD manifest (``radeon_icd.<machine>.json``) of Debian's mesa-vulkan-drivers."""
    machine = platform.machine()
    found = [p for d in ICD_DIRS for p in sorted(Path(d).glob("radeon_icd*.json"))]
    for path in found:
        if machine in path.name:
            return path
    if found:
        return found[0]
    raise GPUISAUnavailableError(f"no Mesa RADV Vulkan driver (radeon_icd*.json in {', '.join(ICD_DIRS)}): "
                                 "install Debian's mesa-vulkan-drivers")


def helper_path(cache_dir: Path) -> Path:
    """The compiled Vulkan helper in ``cache_dir`` (built with ``cc -lvulkan`` when absent), keyed by its source."""
    source = resources.files("cubicbrdf.bench.isa").joinpath("pipeline_stats.c").read_bytes()
    target = Path(cache_dir) / f"pipeline_stats-{hashlib.sha256(source).hexdigest()[:16]}"
    if target.exists():
        return target
    cc = _tool("cc", "gcc")
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        src = Path(tmp) / "pipeline_stats.c"
        src.write_bytes(source)
        res = subprocess.run([cc, "-O1", "-o", str(Path(tmp) / "helper"), str(src), "-lvulkan"],
                             capture_output=True, text=True, check=False)
        if res.returncode:
            hint = ("install Debian's libvulkan-dev (the Vulkan headers and loader)"
                    if "vulkan" in res.stderr else "the C compiler failed")
            raise GPUISAUnavailableError(f"cannot build the Vulkan helper: {hint}: {res.stderr.strip()[:500]}")
        (Path(tmp) / "helper").replace(target)  # atomic: a concurrent build sees the whole file or none
    return target


def spirv(glsl: str, stage: str, directory: Path, name: str) -> Path:
    """SPIR-V of ``glsl`` (``stage`` "frag", "vert" or "comp") from ``glslangValidator -V``, in ``directory``.

    ``-R`` (Vulkan's relaxed rules) takes the GL benches' loose uniforms as
    they are: glslang gathers them into one uniform block.
    """
    src = directory / f"{name}.{stage}"
    out = directory / f"{name}.{stage}.spv"
    src.write_text(glsl)
    res = subprocess.run([_tool("glslangValidator", "glslang-tools"), "-V", "-R", "--amb", "--aml", "-o", str(out),
                          str(src)], capture_output=True, text=True, check=False)
    if res.returncode:
        lines = [ln for ln in (res.stdout + res.stderr).splitlines() if "ERROR" in ln] or [res.stdout.strip()]
        raise ISACompileError("glslangValidator: " + "; ".join(lines[:3]))
    return out


def descriptor_bindings(spv: Path) -> str:
    """The set-0 descriptors of a SPIR-V module as the helper's ``BINDING:KIND`` list ("-": none).

    Read from ``OpDecorate ... Binding`` and the variables' storage classes:
    ``Uniform`` -> ubo (ssbo when its block is decorated ``BufferBlock``),
    ``StorageBuffer`` -> ssbo, ``UniformConstant`` -> sampler.
    """
    words = struct.unpack(f"<{spv.stat().st_size // 4}I", spv.read_bytes())
    binding: dict[int, int] = {}
    buffer_blocks: set[int] = set()
    pointee: dict[int, int] = {}
    variables: dict[int, tuple[int, int]] = {}  # id -> (pointer type, storage class)
    i = 5
    while i < len(words):
        count, opcode = words[i] >> 16, words[i] & 0xFFFF
        if opcode == 71 and words[i + 2] == 33:  # OpDecorate id Binding n
            binding[words[i + 1]] = words[i + 3]
        elif opcode == 71 and words[i + 2] == 3:  # OpDecorate struct BufferBlock: SPIR-V 1.0's storage buffer
            buffer_blocks.add(words[i + 1])
        elif opcode == 32:  # OpTypePointer id storage-class type
            pointee[words[i + 1]] = words[i + 3]
        elif opcode == 59:  # OpVariable type id storage-class
            variables[words[i + 2]] = (words[i + 1], words[i + 3])
        i += max(count, 1)
    items = []
    for var, number in binding.items():
        pointer, storage = variables.get(var, (0, -1))
        if storage == 2:
            kind = "ssbo" if pointee.get(pointer) in buffer_blocks else "ubo"
        else:
            kind = {0: "sampler", 12: "ssbo"}.get(storage)
        if kind:
            items.append((number, kind))
    return ",".join(f"{b}:{k}" for b, k in sorted(items)) or "-"


def run_helper(helper: Path, arch: str, jobs: Sequence[str]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Run the helper on ``arch``'s null device over ``jobs`` (its job lines): (device info, one result a job).

    The ICD and ``RADV_FORCE_FAMILY`` are set in the child's environment
    only (with Mesa's shader cache off, so nothing is written to the user's),
    and ``ACO_DEBUG=perfinfo``, for the resource usage behind ACO's estimates.
    """
    env = {"RADV_FORCE_FAMILY": FAMILIES[arch], "VK_ICD_FILENAMES": str(radv_icd()),
           "VK_DRIVER_FILES": str(radv_icd()), "MESA_SHADER_CACHE_DISABLE": "true", "ACO_DEBUG": "perfinfo"}
    res = subprocess.run([str(helper)], input="".join(f"{j}\n" for j in jobs), env=env, capture_output=True, check=False,
                         text=True)
    lines = [json.loads(ln) for ln in res.stdout.splitlines() if ln.startswith("{")]
    if not lines or "device" not in lines[0]:
        detail = lines[0]["error"] if lines and "error" in lines[0] else (res.stderr.strip()[-500:] or res.returncode)
        raise GPUISAUnavailableError(f"RADV's null device for {arch} (RADV_FORCE_FAMILY={FAMILIES[arch]}) could not be "
                                     f"made: {detail}; install Debian's mesa-vulkan-drivers")
    results = lines[1:]
    usage = _perf_info(res.stderr)
    for i, result in enumerate(results):
        result["aco_usage"] = usage.get(i, [])
    if len(results) < len(jobs):  # ACO aborted on a job: the ones after it never ran
        results.append({"error": f"the compiler died (exit {res.returncode}): {res.stderr.strip()[-500:]}"})
    return lines[0], results


_USAGE = re.compile(r"^(num_waves|\w+_usage|latency|parallelism|max_utilization|wave64_per_cycle): ([-0-9.e+]+)$", re.M)


def _perf_info(stderr: str) -> dict[int, list[dict[str, float]]]:
    """ACO's ``perfinfo`` summaries (one a compiled shader) of each job: job -> [{resource: cycles, ...}, ...]."""
    out: dict[int, list[dict[str, float]]] = {}
    for chunk in re.split(r"^cubicbrdf-job (?=\d+$)", stderr, flags=re.M)[1:]:
        job = int(chunk.split("\n", 1)[0])
        shaders: list[dict[str, float]] = []
        for key, value in _USAGE.findall(chunk):
            if key == "num_waves":
                shaders.append({})
            if shaders:
                shaders[-1][key.removesuffix("_usage")] = float(value)
        out[job] = shaders
    return out


def stage_entry(result: dict[str, Any], stage_bit: int) -> dict[str, Any]:
    """counts, vgprs, sgprs, latency, inverse_throughput, ACO's instruction count and occupancy
    (``waves_per_simd``: "Subgroups per SIMD", limited by the registers), branches and ACO's resource usage
    of one stage's executable."""
    if "error" in result:
        raise ISACompileError(result["error"])
    for exe in result["executables"]:
        if exe["stages"] & stage_bit:
            stats = exe["statistics"]
            # the perfinfo summary of this stage: the one whose latency is the statistic (a pipeline has two shaders)
            usage = [u for u in result.get("aco_usage", []) if round(u.get("latency", -1)) == stats.get("Latency")]
            assembly = exe["assembly"] or ""
            return {"counts": classify(assembly), "vgprs": stats.get("VGPRs"), "sgprs": stats.get("SGPRs"),
                    "latency": stats.get("Latency"), "inverse_throughput": stats.get("Inverse Throughput"),
                    "aco_instructions": stats.get("Instructions"), "waves_per_simd": stats.get("Subgroups per SIMD"),
                    "branches": len(re.findall(r"^\s*s_(c?branch)\w*", assembly, re.M)),
                    "aco_usage": {k: v for k, v in usage[0].items() if k not in ("wave64_per_cycle", "max_utilization")}
                    if usage else None, "assembly": assembly}
    raise ISACompileError(f"the pipeline has no executable for stage bit {stage_bit}")
