"""SASS instruction mix: what a GPU really executes for one lobe evaluation.

``cuobjdump -sass`` (CUDA toolkit) disassembles a cubin into one line per
machine instruction::

            Function : cubicbrdf_sass_combined
            /*0000*/                   LDC R1, c[0x0][0x28] ;      /* 0x00000a00ff017b82 */
            /*0040*/              @!P0 BRA 0x90 ;                  /* 0x000000000004a947 */
            /*0080*/                   MUFU.EX2 R5, R4 ;           /* 0x0000000400057308 */

:func:`parse_sass` counts each function's opcodes (the predicate ``@P0``
and operands dropped; padding ``NOP`` and the closing self-branch
``BRA <own address>`` left out), :func:`instruction_mix` sorts them into
FFMA, MUFU (special-function unit: ex2, lg2, rcp, rsq, sin, cos) and the
rest, and :func:`per_evaluation` subtracts a kernel that does everything
but the lobe (load x, store y): the instructions of one evaluation. These
are static counts; where the lobe branches (``control`` > 0), a thread
executes only some of them. :func:`nvrtc_cubin` compiles CUDA source to a
cubin with NVRTC (ctypes; CuPy loads the same library) and
:func:`disassemble` runs ``cuobjdump``.

Public objects: :data:`MIX_KINDS`, :func:`parse_sass`, :func:`instruction_mix`,
:func:`per_evaluation`, :func:`nvrtc_cubin`, :func:`find_nvrtc`, :func:`disassemble`.
"""

from __future__ import annotations

import re
import subprocess
import tempfile
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path

__all__ = ["MIX_KINDS", "disassemble", "find_nvrtc", "instruction_mix", "nvrtc_cubin", "parse_sass", "per_evaluation"]

_FUNCTION = re.compile(r"^\s*Function\s*:\s*(\S+)\s*$")
_INSTRUCTION = re.compile(
    r"^\s*/\*(?P<addr>[0-9a-fA-F]{4,})\*/\s+(?:@!?U?P(?:T|\d+)\s+)?(?P<op>[A-Z][A-Z0-9_]*(?:\.[A-Z0-9_]+)*)"
    r"(?P<operands>[^;]*);"
)
_KINDS = {
    "fma": {"FFMA", "FFMA32I"},
    "mufu": {"MUFU"},
    "fmul": {"FMUL", "FMUL32I"},
    "fadd": {"FADD", "FADD32I"},
    "compare_select": {"FSETP", "FSET", "FSEL", "FMNMX", "FCHK", "ISETP", "SEL", "PLOP3", "P2R", "R2P"},
    "control": {"BRA", "BSSY", "BSYNC", "CALL", "RET", "EXIT", "WARPSYNC", "BMOV", "JMP", "BREAK", "YIELD"},
    "memory": {"LDG", "STG", "LDC", "ULDC", "LDS", "STS", "LD", "ST", "LDL", "STL"},
}
MIX_KINDS = (*_KINDS, "other", "total")
"""Kinds of :func:`instruction_mix`: FFMA, MUFU, FMUL, FADD, compare/select, control, memory, other, total."""


def parse_sass(text: str) -> dict[str, dict[str, int]]:
    """Opcode counts per function of ``cuobjdump -sass`` output.

    Parameters
    ----------
    text : str
        The disassembly: ``Function : NAME`` lines, each followed by
        instruction lines ``/*ADDR*/ [@PRED] OPCODE[.MODIFIERS] operands ;``.

    Returns
    -------
    dict
        ``{function: {opcode: count}}``; ``MUFU`` keeps its function
        (``MUFU.EX2``), other opcodes lose their modifiers (``FFMA.FTZ``
        counts as ``FFMA``). ``NOP`` and a branch to its own address (the
        padding after ``EXIT``) are not counted.

    Examples
    --------
    >>> text = '''
    ...         Function : f
    ...         /*0000*/                   FFMA R2, R0, R2, R3 ;
    ...         /*0010*/              @!P0 MUFU.EX2 R2, R2 ;
    ...         /*0020*/                   EXIT ;
    ...         /*0030*/                   BRA 0x30;
    ...         /*0040*/                   NOP;
    ... '''
    >>> parse_sass(text)
    {'f': {'FFMA': 1, 'MUFU.EX2': 1, 'EXIT': 1}}
    """
    out: dict[str, Counter] = {}
    current: Counter | None = None
    for line in text.splitlines():
        m = _FUNCTION.match(line)
        if m:
            current = out.setdefault(m.group(1), Counter())
            continue
        m = _INSTRUCTION.match(line)
        if m is None or current is None:
            continue
        op = m["op"]
        base = op.split(".")[0]
        if base == "NOP":
            continue
        if base == "BRA":
            target = re.search(r"0x([0-9a-fA-F]+)", m["operands"])
            if target and int(target.group(1), 16) == int(m["addr"], 16):
                continue  # the self-loop that pads the end of a function
        current[op if base == "MUFU" else base] += 1
    return {name: dict(counts) for name, counts in out.items()}


def instruction_mix(opcodes: Mapping[str, int]) -> dict[str, int]:
    """Counts of :data:`MIX_KINDS` from ``{opcode: count}`` (as :func:`parse_sass` gives, or a difference).

    Examples
    --------
    >>> instruction_mix({"FFMA": 3, "MUFU.RCP": 1, "FSETP": 1, "IMAD": 2})["other"]
    2
    """
    mix = dict.fromkeys(MIX_KINDS, 0)
    for op, count in opcodes.items():
        base = op.split(".")[0]
        kind = next((k for k, ops in _KINDS.items() if base in ops), "other")
        mix[kind] += count
        mix["total"] += count
    return mix


def per_evaluation(kernel: Mapping[str, int], baseline: Mapping[str, int]) -> dict[str, int]:
    """Opcodes of ``kernel`` minus those of ``baseline`` (zeros left out; a negative count is kept).

    Examples
    --------
    >>> per_evaluation({"LDG": 1, "FFMA": 3, "STG": 1}, {"LDG": 1, "STG": 1, "IMAD": 1})
    {'FFMA': 3, 'IMAD': -1}
    """
    ops = dict.fromkeys([*kernel, *baseline])
    diff = {op: kernel.get(op, 0) - baseline.get(op, 0) for op in ops}
    return {op: v for op, v in diff.items() if v}


def find_nvrtc(maps: str | None = None) -> str | None:
    """The NVRTC library this process has loaded (CuPy's), else one the dynamic loader finds; None if none.

    ``maps`` is the text of ``/proc/self/maps`` (read when None).

    Examples
    --------
    >>> find_nvrtc("7f10-7f11 r-xp 00000000 08:01 2 /opt/cuda/lib64/libnvrtc.so.12")
    '/opt/cuda/lib64/libnvrtc.so.12'
    """
    import ctypes.util

    if maps is None:
        try:
            maps = Path("/proc/self/maps").read_text()
        except OSError:
            maps = ""
    for line in maps.splitlines():
        path = line.split()[-1] if line.split() else ""
        if re.search(r"/libnvrtc\.so[.\d]*$", path):
            return path
    found = ctypes.util.find_library("nvrtc")
    if found:
        return found
    for name in ("libnvrtc.so", "libnvrtc.so.13", "libnvrtc.so.12", "libnvrtc.so.11.2"):
        try:
            ctypes.CDLL(name)
            return name
        except OSError:
            continue
    return None


def nvrtc_cubin(source: str, options: Sequence[str], library: str) -> bytes:
    """Compile CUDA ``source`` to a cubin with NVRTC (``options`` must name a real ``-arch=sm_XY``).

    Raises
    ------
    RuntimeError
        With NVRTC's log when the source does not compile.
    """
    import ctypes

    lib = ctypes.CDLL(library)
    prog = ctypes.c_void_p()

    def check(result: int, what: str) -> None:
        if result != 0:
            raise RuntimeError(f"NVRTC {what} failed with code {result}")

    check(lib.nvrtcCreateProgram(ctypes.byref(prog), source.encode(), b"cubicbrdf_bench.cu", 0, None, None),
          "nvrtcCreateProgram")
    try:
        encoded = [o.encode() for o in options]
        result = lib.nvrtcCompileProgram(prog, len(encoded), (ctypes.c_char_p * len(encoded))(*encoded))
        if result != 0:
            size = ctypes.c_size_t()
            lib.nvrtcGetProgramLogSize(prog, ctypes.byref(size))
            log = ctypes.create_string_buffer(size.value)
            lib.nvrtcGetProgramLog(prog, log)
            raise RuntimeError(f"NVRTC could not compile the bench kernels (code {result}): "
                               + log.value.decode(errors="replace")[-3000:])
        size = ctypes.c_size_t()
        check(lib.nvrtcGetCUBINSize(prog, ctypes.byref(size)), "nvrtcGetCUBINSize")
        cubin = ctypes.create_string_buffer(size.value)
        check(lib.nvrtcGetCUBIN(prog, cubin), "nvrtcGetCUBIN")
        return cubin.raw
    finally:
        lib.nvrtcDestroyProgram(ctypes.byref(prog))


def disassemble(cubin: bytes, tools: Sequence[str] = ("cuobjdump", "/usr/local/cuda/bin/cuobjdump")) -> str:
    """``cuobjdump -sass`` of ``cubin``, with the first of ``tools`` that runs.

    Raises
    ------
    FileNotFoundError
        When none of ``tools`` exists.
    """
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.cubin"
        path.write_bytes(cubin)
        for tool in tools:
            try:
                res = subprocess.run([tool, "-sass", str(path)], capture_output=True, text=True, check=True)
            except FileNotFoundError:
                continue
            return res.stdout
    raise FileNotFoundError(f"no disassembler: none of {', '.join(tools)} found")
