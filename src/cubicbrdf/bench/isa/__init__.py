"""What the production GPU compilers make of each lobe: instruction mix and static cost, without a GPU.

The shaders are the benches' own (``cubicbrdf bench --only gl`` and
``--only per_fragment`` for GLSL, ``--only gpu`` for CUDA), built by their
generators from the package's shader sources, so every registered model
and form is measured with no formula written here:

- **AMD** (``gfx900`` GCN5 Vega 10, ``gfx1030`` RDNA2 Navi 21, ``gfx1100``
  RDNA3): GLSL -> SPIR-V (``glslangValidator -V``) -> Mesa RADV's ACO
  compiler on RADV's null device (``RADV_FORCE_FAMILY``, set in a helper
  process's environment only), as a fragment shader in a graphics pipeline
  and as a compute shader. Read back: the disassembly, classified as VALU,
  transcendental (``v_exp/v_log/v_rcp/v_rsq/v_sqrt/v_sin/v_cos``), SALU,
  memory and other; VGPRs; ACO's own "Latency" and "Inverse Throughput"
  estimates (cycles of one wave).
- **NVIDIA** (``sm_89`` Ada, ``sm_90`` Hopper): the CUDA export's kernels ->
  PTX from clang-19 (no CUDA SDK), classified as FP32 pipe, MUFU, division
  sequences, memory, calls and others, with a pipe-bound cost from the CUDA
  guide's throughput table (128 FP32 : 16 MUFU results per SM per clock,
  compute capability 8.6 to 12.x) and an issue bound of 4 warp instructions
  per SM per clock. PTX is not SASS: ptxas schedules and may rewrite it.

Each shader has a baseline twin that does everything but the lobe (it sums
the cosines); a model's **marginal** cost is its shader's figure minus the
baseline's, and **ratio_to_pow** is its marginal inverse throughput (AMD)
or pipe-bound cycles (NVIDIA) over that of ``exact`` (pow) in the same
variant and light count. ACO's inverse throughput is the busiest of its
resources (VALU issue, the transcendental unit, SALU, memory...) or the
latency over the waves in flight; a lobe whose work lands on a resource the
rest of the shader leaves idle costs little there. **ratio_to_pow_alone**
divides the lobe's own busiest resource (marginal cycles; on NVIDIA its
busiest pipe) by pow's: the lobe as if nothing else competed. Two variants: ``uniform`` (host coefficients, the
struct loaded once per fragment) and ``per_fragment`` (n per fragment, the
coefficients from the model's in-shader ``from_n``).

These are static counts of straight-line code (the light loop is fully
unrolled by both compilers): where a lobe branches, both sides count. They
say nothing of occupancy beyond the registers, of memory, of clocks, or of
what a real driver's scheduler and caches do.

Public objects: :func:`measure`, :data:`ARCHS`, :data:`AMD_ARCHS`,
:data:`NVIDIA_ARCHS`, :data:`VARIANTS`, :class:`GPUISAUnavailableError`,
:class:`ISACompileError`, :func:`default_cache_dir`.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from importlib import resources
from pathlib import Path
from typing import Any

from . import _amd, _nvidia
from ._errors import GPUISAUnavailableError, ISACompileError
from ._sources import (
    VARIANTS,
    compute_source,
    cuda_has_from_n,
    cuda_source,
    fragment_source,
    has_from_n,
    kernel_name,
)

__all__ = ["AMD_ARCHS", "ARCHS", "NVIDIA_ARCHS", "VARIANTS", "GPUISAUnavailableError", "ISACompileError",
           "default_cache_dir", "measure"]

AMD_ARCHS = tuple(_amd.FAMILIES)
"""AMD architectures through RADV's null device: gfx900 (GCN5), gfx1030 (RDNA2), gfx1100 (RDNA3)."""
NVIDIA_ARCHS = _nvidia.ARCHS
"""NVIDIA architectures through clang's PTX: sm_89 (Ada), sm_90 (Hopper)."""
ARCHS = (*AMD_ARCHS, *NVIDIA_ARCHS)
STAGES = ("fragment", "compute")
_STAGE_BITS = {"fragment": 0x10, "compute": 0x20}  # VkShaderStageFlagBits
_RESOURCES = ("salu_smem", "branch_sendmsg", "valu", "valu_complex", "lds", "export_gds", "vmem")
"""ACO's cost-model resources (``ACO_DEBUG=perfinfo``): cycles each is busy for one wave."""


def default_cache_dir() -> Path:
    """Where the compiled Vulkan helper is kept: ``~/.cache/cubicbrdf/gpu_isa``."""
    return Path.home() / ".cache" / "cubicbrdf" / "gpu_isa"


def _check(models: Sequence[str] | None, archs: Sequence[str] | None, lights: Sequence[int],
           variants: Sequence[str]) -> tuple[tuple[str, ...], tuple[str, ...], tuple[int, ...], tuple[str, ...]]:
    from ...glsl import shader_lobe
    from ...lobes import variants as registry_variants

    keys = tuple(registry_variants()) if models is None else tuple(models)
    keys = tuple(dict.fromkeys(["exact", *keys]))  # pow, the yardstick of every ratio
    for key in keys:
        shader_lobe(key)  # an unknown name: the registry's error, listing the valid ones
    archs = ARCHS if archs is None else tuple(archs)
    bad = [a for a in archs if a not in ARCHS]
    if bad or not archs:
        raise ValueError(f"archs must be among {', '.join(ARCHS)}, got {', '.join(map(repr, bad)) or 'none'}")
    counts = tuple(lights)
    if not counts or any(isinstance(c, bool) or not isinstance(c, int) or not 1 <= c <= 256 for c in counts):
        raise ValueError(f"lights must be light counts in [1, 256], got {tuple(lights)!r}")
    bad = [v for v in variants if v not in VARIANTS]
    if bad or not variants:
        raise ValueError(f"variants must be among {', '.join(VARIANTS)}, got {', '.join(map(repr, bad)) or 'none'}")
    return keys, tuple(dict.fromkeys(archs)), tuple(dict.fromkeys(counts)), tuple(dict.fromkeys(variants))


def _difference(entry: dict[str, Any], base: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {"counts": {k: v - base["counts"].get(k, 0) for k, v in entry["counts"].items()}}
    for key in ("vgprs", "latency", "inverse_throughput"):
        if entry.get(key) is not None and base.get(key) is not None:
            out[key] = entry[key] - base[key]
    if "pipe_cycles" in entry:
        out["pipe_cycles"] = {k: v - base["pipe_cycles"][k] for k, v in entry["pipe_cycles"].items()}
    if entry.get("aco_usage") and base.get("aco_usage"):
        out["aco_usage"] = {k: entry["aco_usage"][k] - base["aco_usage"].get(k, 0.0) for k in _RESOURCES
                            if k in entry["aco_usage"]}
    return out


def _alone(marginal: dict[str, Any]) -> float | None:
    """The lobe's own bound: its busiest resource's marginal cycles (ACO usage; PTX pipes), as if nothing else ran."""
    if "aco_usage" in marginal:
        return max(marginal["aco_usage"].values())
    if "pipe_cycles" in marginal:
        return max(v for k, v in marginal["pipe_cycles"].items() if k != "pipe_bound")
    return None


def _with_ratios(table: dict[str, dict[str, Any]], baseline: dict[str, Any]) -> None:
    """Add marginal (against ``baseline``) and ratio_to_pow (against ``exact``) to every model's entry in ``table``."""
    for entry in table.values():
        entry["marginal"] = _difference(entry, baseline)
    def ratio(cost: float | None, pow_cost: float | None, entry: dict[str, Any]) -> float | None:
        ok = cost is not None and pow_cost is not None and pow_cost > 0 and not entry.get("unresolved_calls")
        return cost / pow_cost if ok else None

    pow_marginal = table["exact"]["marginal"]
    for entry in table.values():
        entry["ratio_to_pow"] = ratio(entry["marginal"].get("inverse_throughput"),
                                      pow_marginal.get("inverse_throughput"), entry)
        entry["ratio_to_pow_alone"] = ratio(_alone(entry["marginal"]), _alone(pow_marginal), entry)


# ----------------------------------------------------------------------------- AMD
def _amd_measure(keys: tuple[str, ...], archs: tuple[str, ...], lights: tuple[int, ...], variants: tuple[str, ...],
                 stages: tuple[str, ...], cache_dir: Path, workers: int) -> dict[str, Any]:
    _amd.radv_icd()  # the driver's absence, named before any compile
    helper = _amd.helper_path(cache_dir)
    no_from_n = [key for key in keys if not has_from_n(key)]  # coefficients from the host only: no per-pixel n
    shaders = [(key, variant, count, stage) for key in (None, *keys) for variant in variants
               for count in lights for stage in stages if not (variant == "per_fragment" and key in no_from_n)]
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(workers) as pool:
        directory = Path(tmp)
        # the GL benches' vertex shader: one triangle over the viewport
        vertex = _amd.spirv(resources.files("cubicbrdf.render").joinpath("shaders", "fullscreen.vert").read_text(),
                            "vert", directory, "fullscreen")

        def compile_one(i: int) -> str:
            key, variant, count, stage = shaders[i]
            source = (fragment_source if stage == "fragment" else compute_source)(key, variant, count)
            try:
                spv = _amd.spirv(source, "frag" if stage == "fragment" else "comp", directory, f"s{i}")
            except ISACompileError as exc:
                raise ISACompileError(f"model {key or 'baseline'!r} ({variant} n, {count} lights, {stage} shader) does "
                                      f"not compile for {', '.join(archs)}: {exc}") from None
            bindings = _amd.descriptor_bindings(spv)
            return f"frag {spv} {vertex} {bindings}" if stage == "fragment" else f"comp {spv} {bindings}"

        jobs = list(pool.map(compile_one, range(len(shaders))))
        runs = dict(zip(archs, pool.map(lambda arch: _amd.run_helper(helper, arch, jobs), archs)))
    for arch, (device, results) in runs.items():
        raw: dict[tuple[Any, ...], dict[str, Any]] = {}
        # where the compiler died, run_helper's last result is the error of the job it died on
        for (key, variant, count, stage), result in zip(shaders, results):
            try:
                entry = _amd.stage_entry(result, _STAGE_BITS[stage])
            except ISACompileError as exc:
                raise ISACompileError(f"model {key or 'baseline'!r} ({variant} n, {count} lights, {stage} shader) "
                                      f"does not compile for {arch}: {exc}") from None
            entry.pop("assembly")
            raw[key, variant, count, stage] = entry
        out[arch] = _arch_table(raw, keys, variants, lights, stages)
        out[arch]["target"] = {"vendor": "AMD", "isa": "AMD GCN/RDNA machine code (ACO disassembly)",
                               "device": device["device"], "driver": device["driver"],
                               "radv_force_family": _amd.FAMILIES[arch], "compiler": "Mesa RADV ACO",
                               "stages": list(stages), "no_from_n": no_from_n,
                               "latency": "ACO's static estimate, cycles of one wave",
                               "inverse_throughput": "ACO's static estimate, cycles of one wave"}
    return out


def _arch_table(raw: dict[tuple[Any, ...], dict[str, Any]], keys: tuple[str, ...], variants: tuple[str, ...],
                lights: tuple[int, ...], stages: tuple[str, ...]) -> dict[str, Any]:
    """{model: {variant: {"lights": {count: entry}}}, "baseline": ...}; the first stage's figures, others nested."""
    table: dict[str, Any] = {key: {variant: {"lights": {}} for variant in variants} for key in (*keys, "baseline")}
    for variant in variants:
        for count in lights:
            per_stage = {}
            for stage in stages:
                models = {key: dict(raw[key, variant, count, stage]) for key in keys if (key, variant, count, stage) in raw}
                _with_ratios(models, raw[None, variant, count, stage])
                per_stage[stage] = models
            for key in keys:
                if key not in per_stage[stages[0]]:
                    table[key].pop(variant, None)  # not measured here (target says why)
                    continue
                entry = per_stage[stages[0]][key]
                for stage in stages[1:]:
                    entry[stage] = per_stage[stage][key]
                table[key][variant]["lights"][str(count)] = entry
            base = dict(raw[None, variant, count, stages[0]])
            for stage in stages[1:]:
                base[stage] = raw[None, variant, count, stage]
            table["baseline"][variant]["lights"][str(count)] = base
    return table


# ----------------------------------------------------------------------------- NVIDIA
def _ptx_entry(body: str) -> dict[str, Any]:
    mix = _nvidia.classify(body)
    cycles = _nvidia.pipe_cycles(mix["counts"], mix["divisions"])
    entry = {"counts": mix["counts"], "divisions": mix["divisions"], "vgprs": None, "latency": None,
             "inverse_throughput": cycles["pipe_bound"], "pipe_cycles": cycles, "branches": _nvidia.branches(body)}
    if mix["calls"]:
        entry["unresolved_calls"] = mix["calls"]
    return entry


def _nvidia_measure(keys: tuple[str, ...], archs: tuple[str, ...], lights: tuple[int, ...], variants: tuple[str, ...],
                    workers: int) -> dict[str, Any]:
    library = _nvidia.libdevice()
    tasks = [(arch, key, count) for arch in archs for key in keys for count in lights]

    def compile_one(task: tuple[str, str, int]) -> dict[str, str]:
        arch, key, count = task
        try:
            return _nvidia.functions(_nvidia.compile_ptx(cuda_source((key,), count), arch, library))
        except ISACompileError as exc:
            raise ISACompileError(f"model {key!r} ({count} lights) does not compile for {arch}: {exc}") from None

    with ThreadPoolExecutor(workers) as pool:
        compiled = dict(zip(tasks, pool.map(compile_one, tasks)))
    out: dict[str, Any] = {}
    for arch in archs:
        raw: dict[tuple[Any, ...], dict[str, Any]] = {}
        for (a, key, count), kernels in compiled.items():
            if a != arch:
                continue
            for variant in variants:
                raw[None, variant, count, "compute"] = _ptx_entry(kernels[kernel_name(None, variant)])
                if kernel_name(key, variant) in kernels:
                    raw[key, variant, count, "compute"] = _ptx_entry(kernels[kernel_name(key, variant)])
        out[arch] = _arch_table(raw, keys, variants, lights, ("compute",))
        out[arch]["target"] = {
            "vendor": "NVIDIA", "isa": "PTX (virtual ISA; not SASS, which ptxas makes from it)",
            "compiler": f"{_nvidia.CLANG} NVPTX, -O3, fast maths as nvcc -use_fast_math (ftz, approximate division and functions, no reassociation), loops fully unrolled", "stages": ["compute"],
            "libdevice": None if library is None else str(library),
            "not_exported": {"per_fragment": [k for k in keys if not cuda_has_from_n(k)],
                             "why": "the CUDA export ships the from_n of the stable forms only"},
            "inverse_throughput": "pipe-bound SM clocks per warp: max(32 fp32 / 128, 32 mufu / 16, instructions / 4), "
                                  "division as an assumed MUFU reciprocal + FP32 sequence"}
    return out


def measure(models: Sequence[str] | None = None, archs: Sequence[str] | None = None, lights: Sequence[int] = (1, 64),
            variants: Sequence[str] = VARIANTS, stages: Sequence[str] = STAGES, cache_dir: str | Path | None = None,
            workers: int = 2) -> dict[str, Any]:
    """Instruction mix and static cost of each lobe's light-loop shader on AMD and NVIDIA GPU compilers.

    For each architecture, model (and form), variant and light count, the
    compiled shader's figures, the lobe's marginal cost over a shader
    without it, and its ratio to pow (see the module docstring).

    Parameters
    ----------
    models : sequence of str, optional
        Registry names or ``model:form`` keys (default: every registered
        model and form); ``exact`` is always added.
    archs : sequence of str, optional
        Among :data:`ARCHS` (default: all of them).
    lights : sequence of int
        Light counts of the loop, each in [1, 256].
    variants : sequence of str
        ``"uniform"`` and/or ``"per_fragment"``.
    stages : sequence of str
        AMD shader stages, ``"fragment"`` and/or ``"compute"``; the first
        one's figures are the entry's own, the others nested under their
        name. NVIDIA kernels are compute kernels.
    cache_dir : path, optional
        Where the compiled Vulkan helper is kept (:func:`default_cache_dir`).
    workers : int
        Compiles run at once.

    Returns
    -------
    dict
        ``{arch: {model: {variant: {"lights": {"<count>": entry}}},
        "baseline": {variant: {"lights": {"<count>": figures}}}, "target": {...}}}``
        with ``entry`` = ``{"counts": {class: n}, "vgprs", "latency",
        "inverse_throughput", "marginal": {"counts", "inverse_throughput", ...},
        "ratio_to_pow", "ratio_to_pow_alone"}``. AMD classes: valu, transcendental, salu, memory,
        other, total (plus ``sgprs``, ``aco_instructions``, ``branches``,
        ``aco_usage``: ACO's resource cycles, ``waves_per_simd``: occupancy,
        and the other stage under its name); NVIDIA classes: fp32, mufu, division, memory,
        call, other, total (PTX instructions), with ``divisions``,
        ``pipe_cycles`` and, where a maths function has no PTX here,
        ``unresolved_calls`` (then ``ratio_to_pow`` is None); NVIDIA has no
        ``vgprs`` or ``latency`` (None). A ratio is None where pow's
        marginal cost is not positive.

    Raises
    ------
    GPUISAUnavailableError
        A compiler, the Vulkan loader or Mesa's RADV driver is missing (the message names the package).
    ISACompileError
        A shader does not compile; the message names the model and the architecture.

    Examples
    --------
    >>> isa = measure(["poly8"], archs=["gfx1100"], lights=(64,), variants=("uniform",), stages=("fragment",))
    >>> pow64 = isa["gfx1100"]["exact"]["uniform"]["lights"]["64"]
    >>> pow64["marginal"]["counts"]["transcendental"] // 64  # v_log_f32 and v_exp_f32 a light
    2
    >>> isa["gfx1100"]["poly8"]["uniform"]["lights"]["64"]["marginal"]["counts"]["transcendental"]
    0
    """
    keys, archs, lights, variants = _check(models, archs, lights, variants)
    stages = tuple(dict.fromkeys(stages))
    if not stages or any(s not in STAGES for s in stages):
        raise ValueError(f"stages must be among {', '.join(STAGES)}, got {stages!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be a positive int, got {workers!r}")
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    amd = tuple(a for a in archs if a in AMD_ARCHS)
    nvidia = tuple(a for a in archs if a in NVIDIA_ARCHS)
    out: dict[str, Any] = {}
    if amd:
        out.update(_amd_measure(keys, amd, lights, variants, stages, cache, workers))
    if nvidia:
        out.update(_nvidia_measure(keys, nvidia, lights, variants, workers))
    return {arch: out[arch] for arch in archs}
