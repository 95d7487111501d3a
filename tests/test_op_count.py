"""cubicbrdf.glsl.op_count: operation counts computed from the GLSL, against the files' ``// ops:`` lines
and against what Mesa RADV's ACO compiler makes of the shaders (gfx1100, null device)."""

from __future__ import annotations

import re

import pytest
from _support import require
from hypothesis import given
from hypothesis import strategies as st

from cubicbrdf.glsl import OPERATION_KINDS, SHADER_LOBES, glsl_source, library_source, operation_counts
from cubicbrdf.glsl.in_shader import from_n_call, from_n_operation_counts
from cubicbrdf.glsl.op_count import COUNTED_KINDS, count_operations
from cubicbrdf.lobes import get_model

_OPS_LINE = r"^// ops: (?P<ops>[^\n]*)\n\w+ {function}\("


def _annotation(source: str, function: str, required: bool = True) -> tuple[dict[str, int] | None, bool]:
    """The ``// ops:`` line right above ``function`` (documentation the test holds equal to the counter)."""
    m = re.search(_OPS_LINE.format(function=re.escape(function)), source, re.M)
    assert m or not required, f"{function} has no '// ops:' line above it"
    if m is None:
        return None, False
    text = m["ops"].split(" (both sides of the branch)")[0]  # a note for the reader, not a count
    text, clamp = text.removesuffix(" (+ clamp)"), text.endswith(" (+ clamp)")
    return {k: int(v) for k, v in (item.split("=") for item in text.split())}, clamp


def _counts(**kinds: int) -> dict[str, int]:
    return {kind: kinds.get(kind, 0) for kind in COUNTED_KINDS}


def _key_options(key: str) -> tuple[str, dict[str, str]]:
    name, _, form = key.partition(":")
    return name, ({"form": form} if form else {})


# ------------------------------------------------------------ the files' annotations
@pytest.mark.parametrize("key", list(SHADER_LOBES))
def test_every_lobe_function_annotation_equals_the_computed_counts(key):
    lobe = SHADER_LOBES[key]
    name, options = _key_options(key)
    annotated, clamp = _annotation(glsl_source(lobe.file), lobe.function)
    assert operation_counts(name, **options) == annotated
    assert list(annotated) == list(OPERATION_KINDS)
    assert clamp == (count_operations(library_source([key]), lobe.function)["clamp"] > 0)


@pytest.mark.parametrize("key", [k for k in SHADER_LOBES if get_model(_key_options(k)[0]).shader(
    **_key_options(k)[1]).from_n])
def test_every_from_n_annotation_equals_the_computed_counts(key):
    function = from_n_call(key).split("(")[0]
    source = glsl_source("from_n")
    shared = bool(re.search(rf"\b{function}\(", source))  # every from_n of from_n.glsl is annotated
    if not shared:
        source = glsl_source(get_model(_key_options(key)[0]).glsl)
    annotated, clamp = _annotation(source, function, required=shared)
    if annotated is not None:
        assert from_n_operation_counts(key) == annotated and not clamp


# ------------------------------------------------------------ the definitions
def test_a_product_used_once_by_an_add_is_an_fma_in_every_sign():
    for expr in ("a * x + c", "c + a * x", "a * x - c", "c - a * x", "c - (-(a * x))"):
        assert count_operations(f"float f(float x, float a, float c) {{ return {expr}; }}", "f") == _counts(fma=1), expr
    # a Horner polynomial of degree 4: four fmas
    assert count_operations("float f(float x) { return 1.0 + x * (2.0 + x * (3.0 + x * (4.0 + x * 5.0))); }",
                            "f") == _counts(fma=4)
    # two products into one add: one fuses, one stays a mul
    assert count_operations("float f(float a, float b, float c, float d) { return a * b + c * d; }",
                            "f") == _counts(fma=1, mul=1)


def test_a_product_used_twice_stays_a_mul_and_its_add_an_add():
    src = "float f(float u, float g) { float s = u * g; return (0.5 - s) * s; }"
    assert count_operations(src, "f") == _counts(mul=2, add=1)


def test_common_subexpressions_count_once_across_inlined_calls():
    src = """
    float g(float n) { float u = 1.0 / n; return 1.0 - u; }
    float h(float n) { return -1.0 / n; }
    float f(float n) { return g(n) * h(n) * (n + 2.0) * (2.0 + n); }
    """
    # 1/n and -1/n: one rcp (the sign is free); n + 2 and 2 + n: one add
    assert count_operations(src, "f") == _counts(rcp=1, add=2, mul=3)


def test_built_ins_select_and_compare():
    assert count_operations("float f(float x, float n) { return pow(x, n); }", "f") == _counts(mul=1, transcendental=2)
    assert count_operations("float f(float x) { return exp2(sqrt(x) + atan(x, 1.0)); }", "f") == _counts(
        add=1, transcendental=3)
    assert count_operations("float f(float x) { x = clamp(x, 0.0, 1.0); return x <= 0.5 ? max(x, 0.1) : -x; }",
                            "f") == _counts(compare=2, select=1, clamp=1)
    assert count_operations("float f(float x, float y) { return abs(x) / y + 2.0 * 3.0; }", "f") == _counts(
        div=1, add=1)  # 2 * 3 folds to a constant


def test_only_what_the_result_needs_counts_and_struct_fields_are_inputs():
    src = """
    struct S { float a; float b; };
    S make(float n) { S s; s.a = n * n; s.b = n + 1.0; float unused = sqrt(n); return s; }
    float f(float x, S c) { S t = make(x); return t.a * c.b; }
    """
    assert count_operations(src, "f") == _counts(mul=2)
    assert count_operations(src, "make") == _counts(mul=1, add=1)


@pytest.mark.parametrize(("source", "message"), [
    ("float f(float x) { for (int i = 0; i < 2; ++i) x = x * x; return x; }", "straight-line"),
    ("float f(float x) { if (x > 0.0) x = -x; return x; }", "without braces"),
    ("float f(float x) { if (x > 0.0) { return -x; } return x; }", "return inside 'if'"),
    ("float f(float x) { return g(x); }", "'g' is neither defined"),
    ("float f(float x) { return y; }", "name 'y'"),
    ("float f(float x) { return x > 0.0 && x < 1.0 ? x : 0.0; }", "'&&'"),
    ("float f(float x) { return x; return x; }", "after its return"),
    ("float f(vec3 v) { return v.x; }", "vec3 values"),
    ("float f(float x) { return f(x); }", "calls itself"),
    ("float f(float x) { vec3 v = vec3(x); return x; }", "vec3 values"),
])
def test_outside_the_subset_is_refused_by_name(source, message):
    with pytest.raises(ValueError, match=message):
        count_operations(source, "f")
    with pytest.raises(ValueError, match="'nope' is not defined"):
        count_operations("float f(float x) { return x; }", "nope")


_LEAVES = st.sampled_from(["a", "b", "c", "d", "e"])


@st.composite
def _trees(draw, depth=4):
    """A random expression of + - * over inputs, each operator node distinct (no two equal subtrees)."""
    if depth == 0 or draw(st.booleans()):
        return draw(_LEAVES)
    op = draw(st.sampled_from("+-*"))
    return f"({draw(_trees(depth - 1))} {op} {draw(_trees(depth - 1))})"


@given(_trees())
def test_every_operator_is_counted_once_as_add_mul_or_fma(expr):
    src = f"float f(float a, float b, float c, float d, float e) {{ return {expr} * 1.5; }}"
    counts = count_operations(src, "f")
    # distinct subtrees only: drop expressions where two operator nodes coincide (one node after value numbering)
    inner = [re.fullmatch(r"\((\w) (.) (\w)\)", t).groups() for t in re.findall(r"\([^()]*\)", expr)]
    canonical = [(op, *sorted((x, y))) if op in "+*" else (op, x, y) for x, op, y in inner]
    if len(canonical) != len(set(canonical)):
        return
    ops = expr.count("+") + expr.count("-"), expr.count("*") + 1
    assert counts["add"] + counts["fma"] == ops[0]
    assert counts["mul"] + counts["fma"] == ops[1]
    assert sum(counts.values()) == counts["add"] + counts["mul"] + counts["fma"]


# ------------------------------------------------------------ against the compiler
@pytest.fixture(scope="module")
def gfx1100(tmp_path_factory):
    from cubicbrdf.bench import isa
    from cubicbrdf.bench.isa import _amd

    cache = tmp_path_factory.mktemp("gpu_isa_cache")
    try:
        _amd.radv_icd()
        _amd.helper_path(cache)
    except isa.GPUISAUnavailableError as exc:
        require("Mesa RADV and the Vulkan loader", str(exc))
    return isa.measure(list(_ISA_MODELS), archs=["gfx1100"], lights=(1,), variants=("uniform", "per_fragment"),
                       stages=("fragment",), cache_dir=cache)["gfx1100"]


# pow, exp2, Schlick's division, the combined lobe's reciprocal, rational4's division, poly8's none
_ISA_MODELS = ("exact", "sg", "schlick", "combined", "rational4", "poly8")


def _unit(counts: dict[str, int]) -> int:
    """Instructions of the transcendental class AMD's disassembly counts (v_exp, v_log, v_rcp, v_sqrt, ...):
    each transcendental, each reciprocal and each division (ACO divides by a reciprocal and a multiply)."""
    return counts["transcendental"] + counts["rcp"] + counts["div"]


@pytest.mark.parametrize("model", _ISA_MODELS)
def test_transcendental_unit_counts_equal_acos_on_gfx1100(gfx1100, model):
    marginal = gfx1100[model]["uniform"]["lights"]["1"]["marginal"]["counts"]
    assert marginal["transcendental"] == _unit(operation_counts(model))
    # n per fragment: the from_n's once a fragment, on top (one light)
    marginal = gfx1100[model]["per_fragment"]["lights"]["1"]["marginal"]["counts"]
    assert marginal["transcendental"] == _unit(operation_counts(model)) + _unit(from_n_operation_counts(model))


def test_a_vector_function_beside_the_counted_one_is_no_obstacle():
    src = "float g(vec3 v) { return v.x; }\nfloat f(float x) { return x * x; }"
    assert count_operations(src, "f") == _counts(mul=1)
