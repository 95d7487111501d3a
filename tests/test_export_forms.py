"""``MODEL:FORM`` in the exporting and benchmarking commands: taken where a form can be exported, refused saying why elsewhere.

Before, ``export --model combined:monomial`` and ``bench --models combined:monomial``
both answered "unknown method", though the README said the spelling works in every tool.
"""

from __future__ import annotations

import subprocess

import pytest

from cubicbrdf.cli import main
from cubicbrdf.glsl.export import EXPORT_FORMATS, FORM_FORMATS


@pytest.mark.parametrize("fmt", FORM_FORMATS)
def test_export_takes_a_form_in_the_library_formats(tmp_path, capsys, fmt):
    out = tmp_path / f"lib.{fmt}"
    assert main(["export", "--model", "combined:monomial", "--format", fmt, "-o", str(out)]) == 0
    text = out.read_text()
    assert "combined:monomial" in text.splitlines()[0] or "combined:monomial" in text[:400]
    assert "cubicbrdf_combined_monomial(float x, CubicbrdfCombinedMonomial m)" in text


@pytest.mark.parametrize("exponent_map", [None, "gloss"])
def test_an_example_shader_of_a_form_compiles(tmp_path, capsys, tool, exponent_map):
    frag = tmp_path / "form.frag"
    argv = ["export", "--model", "combined:monomial", "--format", "glsl", "--shader", "-o", str(frag)]
    assert main(argv + (["--exponent-map", exponent_map] if exponent_map else [])) == 0
    text = frag.read_text()
    assert "monomial form" in text[:400]
    if exponent_map is None:
        assert 'shader_uniforms("combined:monomial", n)' in text
    else:
        assert "cubicbrdf_combined_monomial_from_n(n)" in text
    res = subprocess.run([tool("glslangValidator"), str(frag)], capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.parametrize("fmt", [f for f in EXPORT_FORMATS if f not in FORM_FORMATS])
def test_formats_that_hold_each_model_once_refuse_a_form_saying_so(tmp_path, capsys, fmt):
    out = tmp_path / "x.out"
    assert main(["export", "--model", "combined:monomial", "--format", fmt, "-o", str(out)]) == 2
    assert capsys.readouterr().err == (
        f"cubicbrdf export: error: --model 'combined:monomial' names a form; --format {fmt} exports models by name, in "
        "their stable forms (a form alone: --format glsl, glsl-es, hlsl, c, cuda)\n")
    assert list(tmp_path.iterdir()) == []


def test_bench_refuses_a_form_saying_so(capsys):
    assert main(["bench", "--models", "exact,combined:monomial", "--only", "cpu"]) == 2
    assert capsys.readouterr().err == ("cubicbrdf bench: error: --models takes model names, not forms: 'combined:monomial'; "
                                       "the benchmark times each model in its stable form\n")


def test_the_stable_form_spelled_out_is_the_model_itself(capsys):
    assert main(["export", "--model", "combined:stable", "--format", "glsl"]) == 0
    spelled = capsys.readouterr().out
    assert main(["export", "--model", "combined", "--format", "glsl"]) == 0
    assert capsys.readouterr().out == spelled
