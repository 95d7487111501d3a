"""cubicbrdf.bench.isa: the lobes through Mesa RADV/ACO (AMD, null device) and clang's NVPTX (NVIDIA PTX).

Instruction mixes only, never timings: ACO's estimates are reported, not asserted.
"""

from __future__ import annotations

import json

import pytest
from _support import require

from cubicbrdf.bench import isa
from cubicbrdf.bench.isa import _amd, _nvidia

LIGHTS = (1, 4)  # small loops keep the compiles short; a light's instructions are the difference


@pytest.fixture(scope="session")
def cache(tmp_path_factory):
    """One build of the Vulkan helper for the session; skip locally (fail in CI) without RADV or the loader."""
    directory = tmp_path_factory.mktemp("gpu_isa_cache")
    try:
        _amd.radv_icd()
        _amd.helper_path(directory)
    except isa.GPUISAUnavailableError as exc:
        require("Mesa RADV and the Vulkan loader", str(exc))
    return directory


@pytest.fixture(scope="session")
def amd(cache):
    """pow and poly8 on every AMD architecture, both variants, fragment and compute, at 1 and 4 lights."""
    return isa.measure(["poly8"], archs=isa.AMD_ARCHS, lights=LIGHTS, cache_dir=cache)


def _per_light(table, model, variant, kind):
    """Instructions of ``kind`` that one more light adds (4 lights minus 1, over 3): the lobe's own, per light."""
    lights = table[model][variant]["lights"]
    return (lights["4"]["marginal"]["counts"][kind] - lights["1"]["marginal"]["counts"][kind]) / 3


@pytest.mark.parametrize("arch", isa.AMD_ARCHS)
def test_pow_is_two_transcendentals_a_light_and_poly8_none(amd, arch):
    table = amd[arch]
    assert table["target"]["device"] == f"Null hardware (RADV {_amd.FAMILIES[arch].upper()})"
    for variant in isa.VARIANTS:
        for stage in (None, "compute"):
            def entry(model, count, v=variant, s=stage):
                e = table[model][v]["lights"][str(count)]
                return e if s is None else e[s]

            for count in LIGHTS:  # v_log_f32 + v_exp_f32 a light
                assert entry("exact", count)["marginal"]["counts"]["transcendental"] == 2 * count, (variant, stage)
            # poly8 evaluates no transcendental; its from_n's one reciprocal a fragment is all there is
            assert entry("poly8", 4)["marginal"]["counts"]["transcendental"] == (variant == "per_fragment")
            assert entry("poly8", 1)["marginal"]["counts"]["valu"] > entry("exact", 1)["marginal"]["counts"]["valu"]
            # the light loop is unrolled (no branch left) and ACO's resource usage was read back
            assert entry("poly8", 4)["branches"] == 0 and entry("poly8", 4)["aco_usage"]["valu"] > 0
            # pow's transcendentals occupy the transcendental unit (RDNA) or the VALU itself (GCN5)
            assert entry("exact", 4)["marginal"]["aco_usage"]["valu" if arch == "gfx900" else "valu_complex"] > 0
        assert _per_light(table, "exact", variant, "transcendental") == 2
        assert _per_light(table, "poly8", variant, "transcendental") == 0
        assert table["exact"][variant]["lights"]["4"]["ratio_to_pow"] == 1.0


def test_counts_are_stable_across_runs(amd, cache):
    again = isa.measure(["poly8"], archs=("gfx1100",), lights=LIGHTS, variants=("uniform",), stages=("fragment",),
                            cache_dir=cache)["gfx1100"]
    for model in ("exact", "poly8", "baseline"):
        for count in LIGHTS:
            first = dict(amd["gfx1100"][model]["uniform"]["lights"][str(count)])
            first.pop("compute")
            assert json.dumps(again[model]["uniform"]["lights"][str(count)], sort_keys=True) == json.dumps(
                first, sort_keys=True)


def test_nvidia_ptx_pow_is_two_mufu_a_light_and_poly8_none():
    if _nvidia.shutil.which(_nvidia.CLANG) is None:
        require(_nvidia.CLANG, "not on PATH (scripts/bootstrap installs clang-19)")
    result = isa.measure(["poly8"], archs=isa.NVIDIA_ARCHS, lights=LIGHTS)
    for arch in isa.NVIDIA_ARCHS:
        table = result[arch]
        assert "not SASS" in table["target"]["isa"]
        for variant in isa.VARIANTS:
            assert _per_light(table, "exact", variant, "mufu") == 2  # lg2.approx + ex2.approx
            assert _per_light(table, "exact", variant, "division") == 0
            assert _per_light(table, "poly8", variant, "mufu") == 0
            assert _per_light(table, "poly8", variant, "division") == 0
            pow4 = table["exact"][variant]["lights"]["4"]
            assert pow4["marginal"]["pipe_cycles"]["mufu"] == 4 * 2 * 32 / 16  # 2 MUFU a light, 16 lanes a clock
            assert pow4["vgprs"] is None and pow4["ratio_to_pow"] == 1.0


def test_a_shader_that_does_not_compile_names_the_model_and_the_architecture(monkeypatch, cache):
    real = isa.fragment_source

    def broken(model, variant, lights):
        source = real(model, variant, lights)
        return source.replace("acc += ", "acc += )") if model == "poly8" else source

    monkeypatch.setattr(isa, "fragment_source", broken)
    with pytest.raises(isa.ISACompileError, match=r"model 'poly8' .* does not compile for gfx1100: glslangValidator"):
        isa.measure(["poly8"], archs=("gfx1100",), lights=(1,), variants=("uniform",), stages=("fragment",),
                        cache_dir=cache)
    monkeypatch.setattr(isa, "cuda_source", lambda models, lights: "this is not CUDA;")
    with pytest.raises(isa.ISACompileError, match=r"model 'exact' \(1 lights\) does not compile for sm_89: clang"):
        isa.measure(["exact"], archs=("sm_89",), lights=(1,))


def test_a_missing_driver_names_what_to_install(monkeypatch, tmp_path):
    monkeypatch.setattr(_amd, "ICD_DIRS", (str(tmp_path),))
    with pytest.raises(isa.GPUISAUnavailableError, match="install Debian's mesa-vulkan-drivers"):
        isa.measure(["poly8"], archs=("gfx900",), lights=(1,), cache_dir=tmp_path)


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="archs must be among gfx900, .* got 'gfx1200'"):
        isa.measure(archs=["gfx1200"])
    with pytest.raises(ValueError, match=r"lights must be light counts in \[1, 256\], got \(0,\)"):
        isa.measure(lights=(0,))
    with pytest.raises(ValueError, match="variants must be among uniform, per_fragment, got 'both'"):
        isa.measure(variants=("both",))
    with pytest.raises(ValueError, match="unknown"):
        isa.measure(["nosuchlobe"])


def test_spirv_descriptors_are_read_from_the_module(cache, tmp_path):
    source = isa.compute_source("poly8", "per_fragment", 2)
    spv = _amd.spirv(source, "comp", tmp_path, "probe")
    kinds = sorted(item.split(":")[1] for item in _amd.descriptor_bindings(spv).split(","))
    assert kinds == ["sampler", "ssbo", "ubo"]  # u_n, the output buffer, the loose uniforms' block


def test_a_compiler_that_dies_is_an_error_naming_the_model_and_the_architecture(monkeypatch, tmp_path, cache):
    # a stand-in helper: makes the device, then dies on the first pipeline as an ACO assertion would
    fake = tmp_path / "helper"
    fake.write_text('#!/bin/sh\necho \'{"device": "Null hardware (RADV NAVI21)", "driver": "Mesa"}\'\n'
                    'echo "aco: assertion failed" >&2\nexit 134\n')
    fake.chmod(0o755)
    monkeypatch.setattr(_amd, "helper_path", lambda cache_dir: fake)
    with pytest.raises(isa.ISACompileError,
                       match=r"model 'baseline' \(uniform n, 1 lights, fragment shader\) does not compile for gfx1030: "
                             r"the compiler died \(exit 134\): .*aco: assertion failed"):
        isa.measure(["poly8"], archs=("gfx1030",), lights=(1,), variants=("uniform",), stages=("fragment",))
