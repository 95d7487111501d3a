"""CUDA export: the header compiles as C++ and, with g++ standing in for them, in nvcc's two passes and under
NVRTC (no system headers); every stable lobe, with host coefficients, with the in-shader from_n and from the
table, agrees with numpy in each; and its functions are the C export's, qualified (one source).

No CUDA compiler is needed: nvcc's and NVRTC's qualifiers are defined away on the g++ command line and the
macros they define are set by hand, so each branch of the header's preprocessor split is compiled and run.
"""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

from _support import unfused_mad_error
from cubicbrdf import LOBE_METHODS, lobe
from cubicbrdf.cli import main
from cubicbrdf.glsl import SHADER_LOBES, library_source, shader_uniforms
from cubicbrdf.glsl.export import export_source
from cubicbrdf.glsl.in_shader import from_n_call
from cubicbrdf.lobes import models_tagged
from cubicbrdf.glsl.translate import _C_NAMES, c_to_cuda, to_dialect
from test_export import _grid, _method_form

QUALIFIERS = ["-D__host__=", "-D__device__=", "-D__constant__="]
# What each compiler defines; g++ runs every branch of the header's split.
MODES = {
    "c++": [],
    "nvcc-host": ["-D__CUDACC__", *QUALIFIERS],
    "nvcc-device": ["-D__CUDACC__", "-D__CUDA_ARCH__=900", *QUALIFIERS],
    "nvrtc": ["-D__CUDACC_RTC__", "-D__CUDA_ARCH__=900", "-nostdinc", *QUALIFIERS],
}
DEVICE_MODES = ("nvcc-device", "nvrtc")
# NVRTC's built-in device maths: the C names the translator emits, declared as NVRTC provides them (no header).
_MATHS = sorted((set(_C_NAMES.values()) | {"atan2f", "atanf"}) - {"cubicbrdf_clampf"})
NVRTC_PRELUDE = (
    'extern "C" {\nint printf(const char *, ...);\n'
    + "".join(f"float {f}(float, float);\n" if f in ("powf", "fmaxf", "fminf", "atan2f") else f"float {f}(float);\n"
              for f in _MATHS)
    + "}\n"
)
N_VALUES = (1, 5, 25, 256, 1000)
FROM_N_VALUES = (1.0, 2.5, 5.0, 25.0, 100.0, 256.0, 1000.0)
STABLE = [key for key in SHADER_LOBES if ":" not in key]
FROM_N = [name for name, model in LOBE_METHODS.items() if model.shader().from_n]
FUNCTION = re.compile(r"^static inline (?:CUBICBRDF_HD )?\w+ (cubicbrdf_\w+)\(.*?^\}", re.M | re.S)


def _compile_and_run(tool, tmp_path, mode: str, body: str, header: str) -> str:
    """Compile ``body`` (statements of main) with the CUDA header in ``mode`` with g++ and return its output."""
    (tmp_path / "cubicbrdf_cuda.h").write_text(header)
    prelude = NVRTC_PRELUDE if mode == "nvrtc" else "#include <stdio.h>\n"
    program = tmp_path / f"t_{mode}.cpp"
    program.write_text(f'{prelude}#include "cubicbrdf_cuda.h"\nint main() {{\n{body}\nreturn 0;\n}}\n')
    exe = tmp_path / f"t_{mode}"
    cmd = [tool("g++"), "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", *MODES[mode], "-o", str(exe),
           str(program), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout


def _float(v: float) -> str:
    return f"{float(np.float32(v))!r}f"


def _evaluations(x: np.ndarray):
    """(C++ statements printing each value, [(label, reference, mask)]) for every stable lobe three ways."""
    xs = ", ".join(_float(v) for v in x)
    blocks = [f"static const float xs[{x.size}] = {{{xs}}};"]
    expected = []
    x64 = x.astype(np.float64)

    def add(label, struct_expr, function, method, n, options):
        blocks.append(f"{{ const auto c = {struct_expr}; for (int i = 0; i < {x.size}; ++i) "
                      f'printf("%.9g\\n", {function}(xs[i], c)); }}')
        ref = lobe(x64, n, method, **options)
        keep = (x64**n >= 0.5) if method == "cubic" else np.ones(x.shape, bool)  # the cubic: its epicentre only
        expected.append((label, ref, keep, unfused_mad_error(method, x64, n, ref)))

    for key in STABLE:
        method, options = _method_form(key)
        sl = SHADER_LOBES[key]
        for n in N_VALUES:
            fields = ", ".join(_float(v) for v in shader_uniforms(method, n, **options).values())
            add(("host", key, n), f"{sl.struct}{{{fields}}}", sl.function, method, n, options)
    for name in FROM_N:
        model, sl = LOBE_METHODS[name], SHADER_LOBES[name]
        free = {k: float(v) for k, v in model.options.items() if k != "form"}  # power_k's k: its default
        for n in FROM_N_VALUES:
            call = from_n_call(name).replace("(n", f"({_float(n)}", 1)
            for option, value in free.items():
                call = re.sub(rf"\b{option}\b", _float(value), call)
            add(("from_n", name, n), call, sl.function, name, n, {})
    for piece in models_tagged("paper"):  # the tabulated models
        for n in (1, 2, 25, 100, 256):
            add(("table", piece, n), f"cubicbrdf_{piece}_table({n})", SHADER_LOBES[piece].function, piece, n, {})
    return "\n".join(blocks), expected


@pytest.fixture(scope="module")
def cuda_all():
    return export_source("all", "cuda")


@pytest.mark.parametrize("mode", list(MODES))
def test_cuda_header_compiles_and_agrees_with_numpy(tool, tmp_path, mode, cuda_all):
    x = _grid()[::41]
    body, expected = _evaluations(x)
    values = np.array(_compile_and_run(tool, tmp_path, mode, body, cuda_all).split(), float)
    values = values.reshape(len(expected), x.size)
    worst: dict[str, float] = {}
    for row, (label, ref, keep, unfused) in zip(values, expected):
        err = float(np.max(np.abs(row - ref)[keep]))
        # host C++ for x86-64 has no FMA: exp2lin's x c - c rounds twice (nvcc's device code would fuse it)
        assert np.all((np.abs(row - ref) <= 1e-6 + unfused)[keep]), (mode, label, err)
        worst[label[0]] = max(worst.get(label[0], 0.0), err)
    assert set(worst) == {"host", "from_n", "table"} and max(worst.values()) > 0  # float32 against float64


@pytest.mark.parametrize("mode", list(MODES))
def test_table_copy_of_each_side(tool, tmp_path, mode, cuda_all):
    # device code reads only the __constant__ copy: the host copy does not even exist there
    (tmp_path / "cubicbrdf_cuda.h").write_text(cuda_all)
    prelude = NVRTC_PRELUDE if mode == "nvrtc" else ""
    for array, side in (("CUBICBRDF_TABLE_H1", "host"), ("CUBICBRDF_TABLE_H1_DEVICE", "device")):
        src = tmp_path / "probe.cpp"
        src.write_text(f'{prelude}#include "cubicbrdf_cuda.h"\nfloat probe() {{ return {array}[24]; }}\n')
        res = subprocess.run([tool("g++"), "-std=c++17", "-fsyntax-only", *MODES[mode], str(src)],
                             capture_output=True, text=True)
        exists = mode in (("c++", "nvcc-host") if side == "host" else ("nvcc-host", *DEVICE_MODES))
        assert (res.returncode == 0) == exists, (mode, array, res.stderr[-500:])


def test_cuda_functions_are_the_c_translation(cuda_all):
    c_all = export_source("all", "c")
    c_functions = {m.group(1): m.group(0) for m in FUNCTION.finditer(c_all)}
    cuda_functions = {m.group(1): m.group(0) for m in FUNCTION.finditer(cuda_all)}
    accessors = {name for name in cuda_functions if name.startswith("cubicbrdf_table_")}
    columns = re.findall(r"^static const float CUBICBRDF_TABLE_(\w+)\[", c_all, re.M)
    assert accessors == {f"cubicbrdf_table_{f.lower()}" for f in columns} and len(columns) >= 2
    assert set(cuda_functions) - accessors == set(c_functions)
    for name, c_text in c_functions.items():
        qualified = c_to_cuda(c_text)
        if name.endswith("_table"):  # the lookups read the columns through the two-sided accessors
            qualified = re.sub(r"CUBICBRDF_TABLE_(\w+)\[i\]", lambda m: f"cubicbrdf_table_{m.group(1).lower()}(i)",
                               qualified)
        assert cuda_functions[name] == qualified, name
    # every function is qualified, and the dialect is the C translation of the GLSL, qualified
    assert all(text.startswith("static inline CUBICBRDF_HD ") for text in cuda_functions.values())
    glsl = library_source(STABLE)
    assert to_dialect(glsl, "cuda") == c_to_cuda(to_dialect(glsl, "c"))
    # the table's values: the C arrays' own lists, once each
    for name, values in re.findall(r"^static const float (CUBICBRDF_TABLE_\w+)\[256\] = \{(.*)\};$", c_all, re.M):
        assert cuda_all.count(f"#define {name}_VALUES {values}\n") == 1, name


def test_cuda_header_per_model_has_what_the_model_needs():
    for name in LOBE_METHODS:
        src = export_source(name, "cuda")
        assert f"static inline CUBICBRDF_HD float {SHADER_LOBES[name].function}(float x," in src
        if LOBE_METHODS[name].shader().from_n:
            assert f"{LOBE_METHODS[name].shader().from_n}(float n" in src
        has_table = name in models_tagged("paper")
        assert ("__constant__" in src) == has_table, name
    no_table = export_source("combined", "cuda", table=False)
    assert "__constant__" not in no_table and "cubicbrdf_combined_table" not in no_table


def test_cuda_header_and_c_header_refuse_each_other(tool, tmp_path):
    (tmp_path / "a.h").write_text(export_source("tail", "c"))
    (tmp_path / "b.h").write_text(export_source("tail", "cuda"))
    (tmp_path / "t.cpp").write_text('#include "a.h"\n#include "b.h"\n')
    res = subprocess.run([tool("g++"), "-fsyntax-only", str(tmp_path / "t.cpp")], capture_output=True, text=True)
    assert res.returncode != 0 and "include either the C header" in res.stderr


def test_cli_export_cuda(tmp_path, capsys):
    out = tmp_path / "cubicbrdf_cuda.h"
    assert main(["export", "--model", "poly8", "--format", "cuda", "-o", str(out)]) == 0
    assert out.read_text() == export_source("poly8", "cuda")
    assert main(["export", "--format", "cuda", "--shader", "-o", str(tmp_path / "x.h")]) == 2
    assert "--shader is only for glsl" in capsys.readouterr().err
    assert not (tmp_path / "x.h").exists()


# ------------------------------------------------------------ a real CUDA front end: clang (Debian clang-19)
def _call_everything(header: str, side: str = "device") -> str:
    """A kernel ("device") or a host function ("host") that calls every function of ``header``, using each result."""
    structs = dict(re.findall(r"^typedef struct (\w+) \{\s*float (\w+);", header, re.M))
    terms = []
    for ret, name, params in re.findall(r"^static inline CUBICBRDF_HD (\w+) (cubicbrdf_\w+)\(([^)]*)\)", header, re.M):
        args = []
        for param in filter(None, (p.strip() for p in params.split(","))):
            kind = param.split()[0]
            args.append({"float": "x", "int": "25"}.get(kind, f"{kind}{{}}"))
        call = f"{name}({', '.join(args)})"
        terms.append(call if ret in ("float", "int") else f"{call}.{structs[ret]}")
    body = " + ".join(terms)
    include = '#include "cubicbrdf_cuda.h"\n'
    if side == "device":
        return f'{include}extern "C" __global__ void call_everything(float* out, float x) {{ out[0] = {body}; }}\n'
    return f"{include}float call_everything_on_the_host(float x) {{ return {body}; }}\n"


@pytest.mark.parametrize("side", ["device", "host"])
def test_cuda_header_compiles_as_cuda_with_clang(tool, tmp_path, side, cuda_all):
    from _clang_cuda import CLANG, compile_cuda, entries

    source = _call_everything(cuda_all, side)
    functions = set(re.findall(r"^static inline CUBICBRDF_HD \w+ (cubicbrdf_\w+)\(", cuda_all, re.M))
    assert len(functions) > 50 and all(f"{name}(" in source for name in functions)
    ptx = compile_cuda(tool(CLANG), tmp_path, source, side, {"cubicbrdf_cuda.h": cuda_all})
    if side == "device":
        assert entries(ptx) == {"call_everything"}
        columns = re.findall(r"\.const \.align 4 \.b8 \w*?(CUBICBRDF_TABLE_\w+)_DEVICE\[1024\] = \{", ptx)
        assert len(set(columns)) == 5  # the five __constant__ columns, with their values


def test_clang_catches_a_function_without_the_qualifier(tool, tmp_path, cuda_all):
    # the check can fail: one function left host-only is an error in device code
    from _clang_cuda import CLANG, compile_cuda

    bad = cuda_all.replace("static inline CUBICBRDF_HD float cubicbrdf_tail_denominator",
                           "static inline float cubicbrdf_tail_denominator")
    assert bad != cuda_all
    with pytest.raises(AssertionError, match="reference to __host__ function 'cubicbrdf_tail_denominator'"):
        compile_cuda(tool(CLANG), tmp_path, _call_everything(bad), "device", {"cubicbrdf_cuda.h": bad})
