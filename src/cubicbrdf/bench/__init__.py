"""The benchmark behind ``cubicbrdf bench``: every lobe on every backend, as ratios measured side by side.

One module a part (``--only``), all of them median figures of repeated,
interleaved runs in one process (docs/performance.md reports them):

- :mod:`~cubicbrdf.bench.cpu` (``cpu``): values per second of
  :func:`cubicbrdf.lobe` on each CPU backend, beside ``np.power`` and a copy;
- :mod:`~cubicbrdf.bench.gl` (``gl``): each lobe's marginal cost in an
  ALU-bound light-loop fragment shader (OpenGL);
- :mod:`~cubicbrdf.bench.frame` (``frame``): frame times of the default scene;
- :mod:`~cubicbrdf.bench.mesh_load` (``mesh``): a mesh file loaded, prepared, drawn;
- :mod:`~cubicbrdf.bench.per_fragment` (``per_fragment``),
  :mod:`~cubicbrdf.bench.per_element` (``per_element``),
  :mod:`~cubicbrdf.bench.busy_neighbour` (``busy``): the exponent per pixel
  or per value (gloss maps, :mod:`~cubicbrdf.bench.gloss`), and the compiled
  kernels beside a busy process;
- :mod:`~cubicbrdf.bench.gpu` (``gpu``): the lobes on a CUDA device through
  CuPy, on the kernels of :mod:`~cubicbrdf.bench.cuda_kernels`, with the
  SASS instruction mix of :mod:`~cubicbrdf.bench.sass`;
- :mod:`~cubicbrdf.bench.isa` (``isa``): the instruction mix and static cost
  the production GPU compilers give each lobe (AMD RADV/ACO, NVIDIA PTX),
  without a GPU.

Shared: :class:`BenchConfig` (:mod:`~cubicbrdf.bench.config`),
:func:`median_time` and :func:`paired_times` (:mod:`~cubicbrdf.bench.timing`),
:func:`machine_info` (:mod:`~cubicbrdf.bench.machine`).

Examples
--------
>>> from cubicbrdf import bench
>>> bench.BenchConfig.quick().reps
3
>>> "gfx1100" in bench.isa.ARCHS
True
"""

from __future__ import annotations

from . import isa
from .busy_neighbour import BUSY_VARIANTS, bench_busy_neighbour
from .config import BenchConfig
from .cpu import bench_cpu
from .frame import bench_frame, frame_cosines, frame_scene
from .gl import bench_gl
from .gloss import gloss_noise
from .gpu import GPUBenchConfig, bench_gpu, gpu_unavailable_reason
from .machine import machine_info
from .mesh_load import MESH_LOAD_SIZES, bench_mesh_load, write_binary_stl
from .per_element import bench_cpu_per_element
from .per_fragment import PER_FRAGMENT_LIGHTS, bench_gl_per_fragment
from .timing import median_time, paired_times

__all__ = ["BUSY_VARIANTS", "MESH_LOAD_SIZES", "PER_FRAGMENT_LIGHTS", "BenchConfig", "GPUBenchConfig",
           "bench_busy_neighbour", "bench_cpu", "bench_cpu_per_element", "bench_frame", "bench_gl",
           "bench_gl_per_fragment", "bench_gpu", "bench_mesh_load", "frame_cosines", "frame_scene", "gloss_noise",
           "gpu_unavailable_reason", "isa", "machine_info", "median_time", "paired_times", "write_binary_stl"]
