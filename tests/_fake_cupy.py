"""A stand-in for the few CuPy calls of cubicbrdf.bench.gpu that runs the bench's CUDA kernels on the CPU.

Test support only, and no GPU model: ``RawModule`` compiles the kernel source with g++ (nvcc's device-pass
macros set, the execution-space qualifiers defined away, ``rsqrtf`` and ``__powf`` given their
definitions) into a shared library, and a kernel launch runs every (block, thread) of the grid in C. So
the bench's orchestration runs end to end here and its kernels compute real values that tests compare
with numpy; the timings it reports are of the CPU and mean nothing.

The CuPy calls it stands in for, as the bench makes them: ``cuda.runtime.getDeviceCount /
getDeviceProperties / driverGetVersion / runtimeGetVersion``, ``cuda.Device(0).compute_capability``,
``cuda.Event().record() / .synchronize()``, ``cuda.get_elapsed_time`` (ms), ``asarray``, ``asnumpy``,
``empty``, ``empty_like``, ``ndarray.data.copy_from_device(src.data, nbytes)``, ``RawModule(code=,
options=).get_function(name)(grid, block, args)``.
"""

from __future__ import annotations

import ctypes
import re
import subprocess
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

PRELUDE = """\
#include <math.h>
struct cubicbrdf_fake_dim3 { unsigned x, y, z; };
static cubicbrdf_fake_dim3 threadIdx, blockIdx, blockDim, gridDim;
#define __global__
#define __host__
#define __device__
#define __constant__
static inline float rsqrtf(float v) { return 1.0f / sqrtf(v); }
#define __powf(x, y) exp2f((y) * log2f(x))  /* ex2(y lg2 x), as CUDA's (glibc declares a __powf of its own) */
"""
_KERNEL = re.compile(r'extern "C" __global__ void (\w+)\(([^)]*)\)', re.S)
_CTYPES = {"float": ctypes.c_float, "int": ctypes.c_int, "long long": ctypes.c_longlong}


class DeviceArray(np.ndarray):
    """A numpy array standing for device memory (``.data`` is its pointer)."""

    @property
    def data(self):  # noqa: D401  (CuPy's MemoryPointer)
        array = self

        class Pointer:
            ptr = array.ctypes.data

            @staticmethod
            def copy_from_device(src, nbytes):
                ctypes.memmove(array.ctypes.data, src.ptr, nbytes)

        return Pointer()


def _device(a) -> DeviceArray:
    return np.ascontiguousarray(a).view(DeviceArray)


def _launcher(name: str, params: str) -> tuple[str, list]:
    decls = [" ".join(p.split()) for p in params.split(",") if p.strip()]
    names, types = [], []
    for decl in decls:
        arg = decl.split()[-1].lstrip("*")
        names.append(arg)
        base = decl.rsplit(" ", 1)[0].replace("__restrict__", "").replace("const", "").strip()
        types.append(ctypes.c_void_p if "*" in decl else _CTYPES[base])
    signature = ", ".join(["unsigned gx", "unsigned bx", *decls])
    code = (f'extern "C" void fake_launch_{name}({signature}) {{\n'
            "    gridDim.x = gx; blockDim.x = bx; gridDim.y = gridDim.z = blockDim.y = blockDim.z = 1;\n"
            "    for (unsigned b = 0; b < gx; ++b) for (unsigned t = 0; t < bx; ++t) {\n"
            f"        blockIdx.x = b; threadIdx.x = t; {name}({', '.join(names)});\n    }}\n}}\n")
    return code, [ctypes.c_uint, ctypes.c_uint, *types]


class RawModule:
    def __init__(self, code: str, options=(), directory: Path | None = None, compiler: str = "g++"):
        self.options = tuple(options)
        launchers = [_launcher(name, params) for name, params in _KERNEL.findall(code)]
        self.argtypes = {m.group(1): types for m, (_, types) in zip(_KERNEL.finditer(code), launchers)}
        source = Path(directory) / "fake_kernels.cpp"
        source.write_text(PRELUDE + code + "\n" + "".join(c for c, _ in launchers))
        library = source.with_suffix(".so")
        cmd = [compiler, "-std=c++17", "-O1", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror",
               "-D__CUDACC__", "-D__CUDA_ARCH__=900", "-o", str(library), str(source), "-lm"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode:
            raise RuntimeError(res.stderr[-4000:])
        self.library = ctypes.CDLL(str(library))

    def get_function(self, name: str):
        fn = getattr(self.library, f"fake_launch_{name}")
        fn.argtypes = self.argtypes[name]
        fn.restype = None

        def launch(grid, block, args):
            values = [a.ctypes.data if isinstance(a, np.ndarray) else a.item() for a in args]
            fn(grid[0], block[0], *values)

        return launch


class _Event:
    def record(self):
        self.t = time.perf_counter()

    def synchronize(self):
        pass


def fake_cupy(directory: Path, compiler: str = "g++") -> SimpleNamespace:
    """The CuPy stand-in; kernels are built in ``directory`` with ``compiler``."""
    runtime = SimpleNamespace(
        getDeviceCount=lambda: 1,
        getDeviceProperties=lambda i: {"name": b"g++ on the CPU (test stand-in)", "multiProcessorCount": 1},
        driverGetVersion=lambda: 0,
        runtimeGetVersion=lambda: 0,
    )
    cuda = SimpleNamespace(
        runtime=runtime,
        Device=lambda i=0: SimpleNamespace(compute_capability="90"),
        Event=_Event,
        get_elapsed_time=lambda a, b: (b.t - a.t) * 1e3,
    )
    return SimpleNamespace(
        __version__="fake",
        cuda=cuda,
        asarray=_device,
        asnumpy=lambda a: np.array(a),
        empty=lambda shape, dtype=np.float32: _device(np.empty(shape, dtype)),
        empty_like=lambda a: _device(np.empty_like(a)),
        RawModule=lambda code, options=(): RawModule(code, options, directory, compiler),
    )
