"""``cubicbrdf bench --only mesh``: loading, preparing and drawing a generated mesh file."""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._checks import check_positive_int

__all__ = ["MESH_LOAD_SIZES", "bench_mesh_load", "write_binary_stl"]

MESH_LOAD_SIZES = (40_000, 1_000_000, 4_000_000)


def write_binary_stl(path: Any, mesh: Any) -> None:
    """Write ``mesh`` (a :class:`~cubicbrdf.render.meshes.Mesh`) as a binary STL (zero facet normals)."""
    tri = mesh.positions[mesh.faces]
    records = np.zeros(len(tri), dtype=[("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    records["corners"] = tri
    with open(path, "wb") as fh:
        fh.write(b"cubicbrdf bench mesh".ljust(80, b" "))
        fh.write(np.uint32(len(tri)).tobytes())
        fh.write(records.tobytes())


def bench_mesh_load(sizes: Sequence[int] = MESH_LOAD_SIZES, renderer: Any = None, directory: Any = None,
                    frame_size: tuple[int, int] = (640, 360)) -> dict[str, dict[str, float]]:
    """Seconds to load, prepare and (with a ``renderer``) draw a generated mesh file, per triangle count.

    Each mesh is a torus of about ``size`` triangles written as a binary STL
    (three corners a triangle, so every vertex has to be merged: the worst
    case of the common formats) into ``directory`` (default: a temporary
    one, removed afterwards). One run each, no warm-up (a load is a cold,
    one-off cost):

    - ``load_s``: :func:`~cubicbrdf.render.meshes.load_mesh_file` (trimesh's
      parse, merging, normals, winding);
    - ``prepare_s``: what a scene file adds (the object's transform, the
      :class:`~cubicbrdf.render.scene.Scene`);
    - ``first_frame_s``: the first frame at ``frame_size`` of a fresh
      scene on ``renderer`` (vertex upload, shader compile, draw, read-back).

    ``triangles``, ``vertices`` and ``file_mb`` describe the mesh.
    """
    import tempfile
    from pathlib import Path

    from ..render.meshes import load_mesh_file, torus_mesh
    from ..render.scene.model import Camera, Light, Material, Scene, SceneObject, _transform

    out: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        for size in sizes:
            segments = max(3, int(round(np.sqrt(check_positive_int(size, "size", 1)))))  # segments^2 triangles
            path = Path(tmp) / f"torus{segments * segments}.stl"
            write_binary_stl(path, torus_mesh(1.0, 0.35, segments))
            row: dict[str, float] = {"file_mb": path.stat().st_size / 1e6}
            t0 = time.perf_counter()
            mesh = load_mesh_file(path)
            t1 = time.perf_counter()
            obj = SceneObject("mesh", mesh.transformed(_transform((0, 0.5, 0), (60, 20, 0), 1.0)), Material("combined", 64.0))
            scene = Scene(Camera(eye=(0.0, 1.5, 4.0), target=(0.0, 0.5, 0.0)), (Light("point", (-3.0, 4.0, 3.0)),), (obj,))
            t2 = time.perf_counter()
            row.update(triangles=float(len(mesh.faces)), vertices=float(len(mesh.positions)), load_s=t1 - t0, prepare_s=t2 - t1)
            if renderer is not None:
                renderer.render(scene, *frame_size)
                row["first_frame_s"] = time.perf_counter() - t2
            out[str(size)] = row
            del mesh, obj, scene
            path.unlink()
    return out
