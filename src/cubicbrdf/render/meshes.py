r"""Triangle meshes for the renderer: the Utah teapot, tori, sphere proxies, planes, mesh files.

Every mesh is a :class:`Mesh` in world space (y up), with one unit normal per
vertex and triangles wound counter-clockwise seen from the side the normals
point to, so that ``gl_FrontFacing`` tells the outside from the inside.

The teapot is tessellated here, in numpy, from Newell's 32 bicubic Bezier
patches (``data/teapot.txt``): a point of a patch with control points
:math:`P_{ij}` is

.. math::

    S(u, v) = \sum_{i=0}^{3} \sum_{j=0}^{3} B_i(u) B_j(v) P_{ij}, \qquad
    B_i(t) = \binom{3}{i} t^i (1 - t)^{3 - i},

and its normal is :math:`\partial_u S \times \partial_v S`, normalised.

Public objects: :class:`Mesh`, :class:`MeshFileError`, :data:`MESH_SUFFIXES`,
:func:`teapot_patches`, :func:`bezier_patch_mesh`, :func:`teapot_mesh`,
:func:`torus_mesh`, :func:`sphere_proxy_mesh`, :func:`plane_mesh`,
:func:`vertex_normals`, :func:`load_mesh_file`, :data:`MAX_MESH_TRIANGLES`,
:data:`MAX_MESH_FILE_BYTES`.

References
----------
M. Newell, the Utah teapot, 1975; F. Crow, "The Origins of the Teapot",
IEEE Computer Graphics and Applications 7(1):8-19, 1987.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .._checks import check_positive_int
from .._optional import require
from .exponent_maps import spherical_projection_uv

__all__ = [
    "MAX_MESH_FILE_BYTES",
    "MAX_MESH_TRIANGLES",
    "MESH_SUFFIXES",
    "Mesh",
    "MeshFileError",
    "bezier_patch_mesh",
    "load_mesh_file",
    "plane_mesh",
    "sphere_proxy_mesh",
    "teapot_mesh",
    "teapot_patches",
    "torus_mesh",
    "vertex_normals",
]

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".gltf", ".glb", ".off")
#: Most triangles a mesh file may hold. Measured on 2 cores (``cubicbrdf.bench.bench_mesh_load``,
#: binary STL, load + prepare + first 640x360 llvmpipe frame): 1M 1.9 s, 4M 9 s, 8M 19 s with a
#: peak of 2.8 GB; trimesh parses OBJ text ~4x slower than STL. Past 8M a load would pass half
#: a minute on these machines and the renderer (llvmpipe) redraws it at seconds a frame.
MAX_MESH_TRIANGLES = 8_000_000
#: Largest mesh file read at all (ASCII STL takes ~250 bytes a triangle).
MAX_MESH_FILE_BYTES = 4 * 2**30


class MeshFileError(ValueError):
    """A mesh file that cannot be used: unreadable, corrupt or without triangles."""


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh in world space.

    Attributes
    ----------
    positions : numpy.ndarray, (V, 3) float32
    normals : numpy.ndarray, (V, 3) float32, unit length
    faces : numpy.ndarray, (F, 3) uint32, counter-clockwise about the normals
    uvs : numpy.ndarray, (V, 2) float32, or None
        Texture coordinates (u, v) per vertex, for exponent maps
        (:mod:`cubicbrdf.render.exponent_maps`): each built-in shape's own
        parametrisation, a file's own UVs, else None.
    """

    positions: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    uvs: np.ndarray | None = None

    def __post_init__(self) -> None:
        p = np.ascontiguousarray(self.positions, dtype=np.float32)
        nrm = np.ascontiguousarray(self.normals, dtype=np.float32)
        f = np.ascontiguousarray(self.faces, dtype=np.uint32)
        if p.ndim != 2 or p.shape[1] != 3 or nrm.shape != p.shape:
            raise ValueError(f"mesh positions and normals must both have shape (V, 3), got {p.shape} and {nrm.shape}")
        if f.ndim != 2 or f.shape[1] != 3 or f.shape[0] == 0:
            raise ValueError(f"mesh faces must have shape (F, 3) with F >= 1, got {f.shape}")
        if f.max() >= p.shape[0]:
            raise ValueError(f"mesh faces index vertex {int(f.max())} but there are only {p.shape[0]} vertices")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(nrm))):
            raise ValueError("mesh positions and normals must be finite")
        uv = None
        if self.uvs is not None:
            uv = np.ascontiguousarray(self.uvs, dtype=np.float32)
            if uv.shape != (p.shape[0], 2) or not np.all(np.isfinite(uv)):
                raise ValueError(f"mesh uvs must be finite with shape ({p.shape[0]}, 2), got {uv.shape}")
        for name, value in (("positions", p), ("normals", nrm), ("faces", f), ("uvs", uv)):
            if value is not None:
                value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners of the axis-aligned bounding box."""
        return self.positions.min(axis=0), self.positions.max(axis=0)

    def transformed(self, matrix: np.ndarray) -> Mesh:
        """This mesh under a 4x4 affine ``matrix`` (normals by the inverse transpose).

        A mirroring matrix (negative determinant) reverses the winding, so
        that front faces stay front faces.
        """
        m = np.asarray(matrix, dtype=np.float64)
        lin = m[:3, :3]
        pos = self.positions.astype(np.float64) @ lin.T + m[:3, 3]
        nrm = self.normals.astype(np.float64) @ np.linalg.inv(lin)
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        faces = self.faces if np.linalg.det(lin) > 0 else self.faces[:, ::-1]
        return Mesh(pos, nrm, faces, self.uvs)

    def with_uvs(self, uvs: Any) -> Mesh:
        """This mesh with other texture coordinates, (V, 2)."""
        return Mesh(self.positions, self.normals, self.faces, uvs)


def _unit(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(length > 0, length, 1.0)


def _grid_faces(rows: int, cols: int, offset: int = 0) -> np.ndarray:
    """Two triangles per cell of a (rows+1) x (cols+1) vertex grid, row-major."""
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = offset + i * (cols + 1) + j
    b, c, d = a + 1, a + cols + 1, a + cols + 2
    return np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3), np.stack([b, c, d], -1).reshape(-1, 3)])


def _orient_and_clean(positions: np.ndarray, normals: np.ndarray, faces: np.ndarray, face_n: np.ndarray | None = None,
                      uvs: np.ndarray | None = None) -> Mesh:
    """Drop zero-area triangles and wind every triangle counter-clockwise about its normals."""
    if face_n is None:
        face_n = _face_normals(positions, faces)
    area2 = np.sqrt(np.einsum("ij,ij->i", face_n, face_n))
    scale = np.max(np.ptp(positions, axis=0)) ** 2
    keep = area2 > 1e-12 * scale
    if not keep.all():
        faces, face_n = faces[keep], face_n[keep]
    corner_sum = normals[faces[:, 0]] + normals[faces[:, 1]] + normals[faces[:, 2]]
    flip = np.einsum("ij,ij->i", face_n, corner_sum) < 0
    faces = np.where(flip[:, None], faces[:, ::-1], faces)
    return Mesh(positions, normals, faces, uvs)


# -- the Utah teapot ---------------------------------------------------------------------------


@cache
def teapot_patches() -> np.ndarray:
    """Control points of Newell's teapot, shape (32, 4, 4, 3), z up, read from ``data/teapot.txt``.

    Examples
    --------
    >>> teapot_patches().shape
    (32, 4, 4, 3)
    >>> float(teapot_patches()[..., 2].max())  # the lid's knob
    3.15
    """
    lines = [line.split("#", 1)[0].strip() for line in resources.files(__package__).joinpath("data/teapot.txt").read_text().splitlines()]
    lines = [line for line in lines if line]
    n_patches = int(lines[0])
    index = np.array([[int(v) for v in line.split(",")] for line in lines[1 : 1 + n_patches]]) - 1
    n_points = int(lines[1 + n_patches])
    points = np.array([[float(v) for v in line.split(",")] for line in lines[2 + n_patches : 2 + n_patches + n_points]])
    if index.shape != (n_patches, 16) or points.shape != (n_points, 3):
        raise RuntimeError("data/teapot.txt is damaged")  # pragma: no cover - package data
    out = points[index].reshape(n_patches, 4, 4, 3)
    out.setflags(write=False)
    return out


def _bernstein(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Bernstein basis and its derivative at ``t``, each shape (len(t), 4)."""
    s = 1.0 - t
    basis = np.stack([s**3, 3 * t * s**2, 3 * t**2 * s, t**3], axis=-1)
    deriv = np.stack([-3 * s**2, 3 * s**2 - 6 * t * s, 6 * t * s - 3 * t**2, 3 * t**2], axis=-1)
    return basis, deriv


def bezier_patch_mesh(patches: Any, segments: int = 12) -> Mesh:
    r"""Tessellate bicubic Bezier patches into one mesh of ``segments`` x ``segments`` cells each.

    Parameters
    ----------
    patches : array_like, shape (P, 4, 4, 3)
        Control points, ``patches[p, i, j]`` multiplying :math:`B_i(u) B_j(v)`.
    segments : int
        Cells per patch side (>= 1).

    Returns
    -------
    Mesh
        Texture coordinates: each patch's own parameters (u, v) in [0, 1]^2
        (every patch carries the whole map). Normals
        :math:`\partial_u S \times \partial_v S`; where a patch
        collapses to a point (the teapot's lid knob and bottom centre) the
        derivatives are taken a hair inside the patch, where they are not
        parallel.

    Examples
    --------
    >>> flat = np.zeros((1, 4, 4, 3))
    >>> flat[0, :, :, 0], flat[0, :, :, 1] = np.meshgrid(np.arange(4.0), np.arange(4.0), indexing="ij")
    >>> mesh = bezier_patch_mesh(flat, segments=2)
    >>> mesh.positions.shape, mesh.faces.shape, mesh.normals[0].tolist()
    ((9, 3), (8, 3), [0.0, 0.0, 1.0])
    """
    cp = np.asarray(patches, dtype=np.float64)
    if cp.ndim != 4 or cp.shape[1:] != (4, 4, 3):
        raise ValueError(f"patches must have shape (P, 4, 4, 3), got {cp.shape}")
    segments = check_positive_int(segments, "segments", 1, 512)
    t = np.linspace(0.0, 1.0, segments + 1)
    # derivatives a hair inside [0, 1]: at a collapsed edge dS/du or dS/dv vanishes exactly
    eps = 1e-4
    td = np.clip(t, eps, 1.0 - eps)
    b, _ = _bernstein(t)
    bd, dbd = _bernstein(td)
    pos = np.einsum("ui,vj,pijc->puvc", b, b, cp)
    du = np.einsum("ui,vj,pijc->puvc", dbd, bd, cp)
    dv = np.einsum("ui,vj,pijc->puvc", bd, dbd, cp)
    nrm = _unit(np.cross(du, dv))
    count = cp.shape[0]
    per = (segments + 1) ** 2
    faces = np.concatenate([_grid_faces(segments, segments, p * per) for p in range(count)])
    uu, vv = np.meshgrid(t, t, indexing="ij")
    uvs = np.tile(np.stack([uu, vv], -1).reshape(1, -1, 2), (count, 1, 1)).reshape(-1, 2)
    return _orient_and_clean(pos.reshape(-1, 3), nrm.reshape(-1, 3), faces, uvs=uvs)


def teapot_mesh(segments: int = 10, height: float = 1.0) -> Mesh:
    """The Utah teapot, y up, standing on y = 0, spout towards +x, ``height`` tall.

    Parameters
    ----------
    segments : int
        Cells per patch side (32 patches, 2 segments^2 triangles each).
    height : float
        Height of the lid's knob above the bottom (the data's 3.15 units).

    Examples
    --------
    >>> mesh = teapot_mesh(4)
    >>> round(float(mesh.bounds[1][1]), 6)
    1.0
    """
    if not (np.isfinite(height) and height > 0):
        raise ValueError(f"height must be finite and > 0, got {height!r}")
    mesh = bezier_patch_mesh(teapot_patches(), segments)
    # Newell's normals point inward with the patches' (u, v) order; z up -> y up is a
    # rotation of -90 degrees about x, (x, y, z) -> (x, z, -y)
    s = height / 3.15
    rot = np.array([[s, 0, 0, 0], [0, 0, s, 0], [0, -s, 0, 0], [0, 0, 0, 1.0]])
    turned = mesh.transformed(rot)
    return _orient_and_clean(turned.positions.astype(np.float64), -turned.normals.astype(np.float64), turned.faces,
                             uvs=turned.uvs)


# -- analytic shapes, tessellated ----------------------------------------------------------------


def torus_mesh(major: float = 1.0, minor: float = 0.35, segments: int = 96) -> Mesh:
    r"""A torus about the y axis, centred at the origin, with exact normals at the vertices.

    Texture coordinates are its two angles, :math:`u = \varphi / 2\pi` around
    the y axis (from +x towards +z) and :math:`v = \theta / 2\pi` around the
    tube (from the outer equator upwards); the seams carry both 0 and 1.

    Parameters
    ----------
    major, minor : float
        Distance from the centre to the tube's centre, and the tube's radius
        (0 < minor < major).
    segments : int
        Cells around the ring; the tube gets half as many.

    Examples
    --------
    >>> mesh = torus_mesh(1.0, 0.25, 16)
    >>> float(np.abs(mesh.positions[:, 1]).max()) <= 0.25 + 1e-6
    True
    """
    if not (np.isfinite(major) and np.isfinite(minor) and 0 < minor < major):
        raise ValueError(f"torus radii must satisfy 0 < minor < major, got major={major!r}, minor={minor!r}")
    segments = check_positive_int(segments, "segments", 3, 4096)
    ring = max(3, segments // 2)
    phi = np.linspace(0, 2 * np.pi, segments + 1)[:, None]  # around the y axis
    theta = np.linspace(0, 2 * np.pi, ring + 1)[None, :]  # around the tube
    nrm = np.stack(np.broadcast_arrays(np.cos(theta) * np.cos(phi), np.sin(theta), np.cos(theta) * np.sin(phi)), -1)
    centre = np.stack(np.broadcast_arrays(major * np.cos(phi), 0 * theta, major * np.sin(phi)), -1)
    pos = centre + minor * nrm
    faces = _grid_faces(segments, ring)
    uvs = np.stack(np.broadcast_arrays(phi / (2 * np.pi), theta / (2 * np.pi)), -1)
    return _orient_and_clean(pos.reshape(-1, 3), nrm.reshape(-1, 3), faces, uvs=uvs.reshape(-1, 2))


@cache
def _icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit icosphere (trimesh's subdivided icosahedron): vertices and faces."""
    trimesh = require("trimesh", extra="render", feature="the sphere proxies")

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    return np.asarray(sphere.vertices, dtype=np.float64), np.asarray(sphere.faces)


def sphere_proxy_mesh(center: Any, radius: float, subdivisions: int = 3) -> Mesh:
    """An icosphere that *contains* the sphere (every face plane at distance >= radius).

    The GL renderer draws it as a proxy and ray-casts the true sphere in the
    fragment shader, so its silhouette must enclose the sphere's; at
    ``subdivisions=3`` (1280 faces) its vertices lie at most 0.5 % of the
    radius outside the sphere.

    Examples
    --------
    >>> mesh = sphere_proxy_mesh([0, 0, 0], 1.0, 1)
    >>> mesh.faces.shape
    (80, 3)
    >>> p = mesh.positions[mesh.faces].astype(float)
    >>> d = np.abs(np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 0]))
    >>> bool(np.all(d / np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1) >= 1.0))
    True
    """
    subdivisions = check_positive_int(subdivisions, "subdivisions", 0, 6)
    verts, faces = _icosphere(subdivisions)
    p = verts[faces]
    face_n = _unit(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))
    inset = np.abs(np.einsum("ij,ij->i", face_n, p[:, 0])).min()
    scale = radius / inset * (1 + 1e-5)  # float32 rounding must not cut into the sphere
    c = np.asarray(center, dtype=np.float64)
    return _orient_and_clean(c + verts * scale, verts, faces)


def plane_mesh(size: float = 10.0, height: float = 0.0) -> Mesh:
    """A square of side ``size`` at y = ``height``, normal +y (two triangles).

    Planar texture coordinates: u = 0 at x = -size/2 to 1 at +size/2, v = 1
    at z = -size/2 (far from the built-in cameras) to 0 at +size/2, so a
    map reads upright seen from +z.

    Examples
    --------
    >>> plane_mesh(2.0).faces.shape
    (2, 3)
    """
    if not (np.isfinite(size) and size > 0):
        raise ValueError(f"plane size must be finite and > 0, got {size!r}")
    h = size / 2
    pos = np.array([[-h, height, -h], [h, height, -h], [-h, height, h], [h, height, h]])
    nrm = np.tile([0.0, 1.0, 0.0], (4, 1))
    uvs = np.array([[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]])
    return _orient_and_clean(pos, nrm, np.array([[0, 2, 1], [1, 2, 3]]), uvs=uvs)


# -- mesh files ------------------------------------------------------------------------------------


def _face_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(p1 - p0) x (p2 - p0) per face, float64: twice the area times the unit normal."""
    p0 = positions[faces[:, 0]]
    e1 = positions[faces[:, 1]] - p0
    e2 = positions[faces[:, 2]] - p0
    return np.cross(e1, e2)


def vertex_normals(positions: Any, faces: Any, face_normals: Any = None) -> np.ndarray:
    r"""Area-weighted vertex normals: each vertex gets the normalised sum of its faces' normals.

    .. math::

        n_v = \frac{\sum_{f \ni v} (p_1 - p_0) \times (p_2 - p_0)}
                   {\left\| \sum_{f \ni v} (p_1 - p_0) \times (p_2 - p_0) \right\|},

    the cross product being twice the face's area times its unit normal
    (counter-clockwise winding). Linear in the mesh's size (``np.bincount``
    per corner and coordinate; no per-vertex loop, no sparse matrix). A
    vertex that no face uses, or whose faces cancel, gets +y (any unit
    vector will do).

    Parameters
    ----------
    positions : array_like, shape (V, 3)
    faces : array_like of int, shape (F, 3)
    face_normals : array_like, shape (F, 3), optional
        The faces' cross products, when the caller has them already.

    Returns
    -------
    numpy.ndarray, shape (V, 3) float64

    Examples
    --------
    >>> vertex_normals([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]).tolist()
    [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]
    """
    p = np.asarray(positions, dtype=np.float64)
    f = np.asarray(faces, dtype=np.intp)
    face_n = _face_normals(p, f) if face_normals is None else np.asarray(face_normals, dtype=np.float64)
    summed = np.empty((len(p), 3))
    for c in range(3):
        w = np.ascontiguousarray(face_n[:, c])
        summed[:, c] = sum(np.bincount(f[:, k], weights=w, minlength=len(p)) for k in range(3))
    length = np.sqrt(np.einsum("ij,ij->i", summed, summed))
    ok = (length > 0) & np.isfinite(length)
    out = np.zeros_like(summed)
    out[:, 1] = 1.0
    out[ok] = summed[ok] / length[ok, None]
    return out


def _row_hash(p: np.ndarray) -> np.ndarray:
    """A 64-bit hash of each row of a C-contiguous (V, 3) float32 array's bits."""
    words = p.view(np.uint32)
    xy = np.ndarray((len(p),), dtype="<u8", buffer=p, strides=(12,))  # x and y of each row (unaligned view)
    h = xy * np.uint64(0x9E3779B97F4A7C15)
    tmp = np.right_shift(h, np.uint64(29))
    h ^= tmp
    np.multiply(words[:, 2], np.uint64(0xC2B2AE3D27D4EB4F), out=tmp, casting="unsafe")
    h ^= tmp
    np.right_shift(h, np.uint64(32), out=tmp)
    h ^= tmp
    return h


def _merge_vertices(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bit-identical float32 points merged into one: (unique points, index of each input point's merged one).

    A 64-bit hash of each row, one sort, and a check that every row equals
    its group's representative (an exact but slower ``np.unique(axis=0)`` on
    the rare hash collision): O(V log V), a few V-sized temporaries.
    """
    p = np.array(positions, dtype=np.float32, order="C")
    p += np.float32(0.0)  # -0.0 -> 0.0
    words = p.view(np.uint32)
    h = _row_hash(p)
    order = np.argsort(h)
    sorted_h = h[order]
    del h
    start = np.empty(len(sorted_h), dtype=bool)
    start[:1] = True
    np.not_equal(sorted_h[1:], sorted_h[:-1], out=start[1:])
    del sorted_h
    first = order[start]
    inverse = np.empty(len(order), dtype=np.intp)
    inverse[order] = np.cumsum(start) - 1
    del order, start
    unique = p[first]
    if not np.array_equal(unique.view(np.uint32)[inverse], words):  # a hash collision
        unique, inverse = np.unique(p, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)


def _binary_stl_count(path: Path) -> int | None:
    """The triangle count of a binary STL whose size agrees with its header, else None (ASCII or corrupt)."""
    with open(path, "rb") as fh:
        head = fh.read(84)
    if len(head) < 84:
        return None
    count = int(np.frombuffer(head[80:84], dtype="<u4")[0])
    return count if path.stat().st_size == 84 + 50 * count else None


def _join_scene(scene: Any, trimesh_class: type) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Vertices (float64), faces and UVs (None unless every part has one per vertex) of every triangle
    mesh in a trimesh Scene, transforms applied.

    Walks the scene graph instead of ``Scene.to_mesh()``, which copies and
    hashes every array several times (4.5 of 6.2 s for a 4M-triangle STL).
    """
    parts_v, parts_f, parts_uv, offset = [], [], [], 0
    for node in scene.graph.nodes_geometry:
        transform, geometry_name = scene.graph[node]
        geometry = scene.geometry.get(geometry_name)
        if not isinstance(geometry, trimesh_class) or len(geometry.faces) == 0:
            continue  # point clouds, paths
        v = np.asarray(geometry.vertices, dtype=np.float64)
        f = np.asarray(geometry.faces)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3 or f.dtype.kind not in "iu":
            raise ValueError(f"a geometry with vertices {v.shape} and faces {f.shape} {f.dtype}")
        if f.min() < 0 or f.max() >= len(v):
            raise ValueError(f"faces index vertices that do not exist (a geometry has {len(v)})")
        t = np.asarray(transform, dtype=np.float64)
        if not np.array_equal(t, np.eye(4)):
            v = v @ t[:3, :3].T + t[:3, 3]
            if np.linalg.det(t[:3, :3]) < 0:
                f = f[:, ::-1]
        parts_v.append(v)
        parts_f.append(f.astype(np.int64) + offset)
        uv = getattr(getattr(geometry, "visual", None), "uv", None)
        uv = None if uv is None else np.asarray(uv, dtype=np.float64)
        parts_uv.append(uv if uv is not None and uv.shape == (len(v), 2) and np.all(np.isfinite(uv)) else None)
        offset += len(v)
    if not parts_f:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), None
    uvs = None if any(uv is None for uv in parts_uv) else np.concatenate(parts_uv)
    if len(parts_f) == 1:
        return parts_v[0], parts_f[0], uvs
    return np.concatenate(parts_v), np.concatenate(parts_f), uvs


def _ply_face_count(path: Path) -> int | None:
    """The face count a PLY header declares (``element face N``), or None."""
    with open(path, "rb") as fh:
        head = fh.read(4096)
    end = head.find(b"end_header")
    found = re.search(rb"^element\s+face\s+(\d{1,20})\s*$", head[: end if end >= 0 else len(head)], re.MULTILINE)
    return int(found.group(1)) if found else None


def _one_line(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def load_mesh_file(path: str | os.PathLike, *, progress: Callable[[str, int, int], None] | None = None) -> Mesh:
    """Read a triangle mesh (OBJ, PLY, STL, glTF/GLB, OFF) through trimesh; merge vertices and compute normals here.

    trimesh only parses the file (``process=False``). Points that are equal
    in float32 are merged, so that normals are smooth wherever faces share a
    point (normals in the file are not used); the file's texture
    coordinates are kept when every part has them (a point with two UVs,
    on a seam, stays two vertices with one normal), else they are the
    fallback :func:`~cubicbrdf.render.exponent_maps.spherical_projection_uv`
    about the bounding box's centre, in the file's coordinates; normals are
    :func:`vertex_normals`; zero-area triangles are dropped and every
    triangle is wound counter-clockwise about its normals. A glTF scene's
    meshes are joined with their transforms applied. Everything after the
    parse is O(size log size) in numpy; the file may hold at most
    :data:`MAX_MESH_TRIANGLES` triangles.

    Parameters
    ----------
    path : str or os.PathLike
    progress : callable, optional
        Called as ``progress(description, completed, total)`` before each
        stage (``completed`` of ``total`` stages done; ``description`` names
        the file and the stage) and once at the end with ``completed ==
        total``. The parse itself gives no finer progress.

    Raises
    ------
    FileNotFoundError
        When ``path`` does not exist.
    MeshFileError
        For an unsupported extension, a file trimesh cannot read, one with no
        triangles (trimesh reads some corrupt files as empty meshes), with
        non-finite points, or with more than :data:`MAX_MESH_TRIANGLES`
        triangles. The message names the file.
    RuntimeError
        When trimesh needs a Python module that is not installed (a broken
        installation, not a bad file).

    Examples
    --------
    >>> import tempfile, trimesh
    >>> path = Path(tempfile.mkdtemp()) / "box.stl"
    >>> _ = trimesh.creation.box().export(path)  # 12 triangles, 36 corners in the file
    >>> mesh = load_mesh_file(path)
    >>> mesh.faces.shape, mesh.positions.shape
    ((12, 3), (8, 3))
    """
    path = Path(path)
    name = str(path)
    _check_mesh_path(path)
    stages = ("reading", "merging vertices", "computing normals", "orienting faces")

    def report(stage: int) -> None:
        if progress is not None:
            progress(f"{path.name}: {stages[stage]}" if stage < len(stages) else f"{path.name}: loaded", stage, len(stages))

    report(0)
    vertices, faces, uvs = _read_triangles(name)
    report(1)
    vertices, faces, uvs = _drop_unused_points(vertices, faces.astype(np.intp, copy=False), uvs)
    points = _float32_points(name, vertices)
    del vertices
    unique, inverse = _merge_vertices(points)
    corner_faces = faces
    faces = inverse[faces]
    del points
    report(2)
    positions, normals, uv_out, faces, face_n = _normals_and_uvs(unique.astype(np.float64), faces, uvs, inverse,
                                                                 corner_faces)
    del inverse, corner_faces
    report(3)
    try:
        mesh = _orient_and_clean(positions, normals, faces, face_n, uvs=uv_out)
    except ValueError as exc:
        raise MeshFileError(f"mesh file {name!r}: {exc}") from exc
    report(4)
    return mesh


def _check_triangle_count(name: str, count: int) -> None:
    if count > MAX_MESH_TRIANGLES:
        raise MeshFileError(f"mesh file {name!r} has {count} triangles; the limit is {MAX_MESH_TRIANGLES} "
                            f"(MAX_MESH_TRIANGLES): simplify the mesh")


def _check_mesh_path(path: Path) -> None:
    """Extension, a regular file (a FIFO would block the read), size, and the header's triangle count, if any."""
    name = str(path)
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise MeshFileError(f"mesh file {name!r}: unsupported extension {suffix!r}; use one of {', '.join(MESH_SUFFIXES)}")
    if not path.is_file():
        if path.exists():  # a folder, FIFO or device: reading a FIFO would wait for a writer forever
            raise MeshFileError(f"mesh file {name!r} is not a regular file")
        raise FileNotFoundError(f"mesh file {name!r} does not exist")
    size = path.stat().st_size
    if size > MAX_MESH_FILE_BYTES:
        raise MeshFileError(f"mesh file {name!r} is {size / 2**30:.1f} GiB; the limit is "
                            f"{MAX_MESH_FILE_BYTES / 2**30:.0f} GiB (MAX_MESH_FILE_BYTES)")
    count = _binary_stl_count(path) if suffix == ".stl" else _ply_face_count(path) if suffix == ".ply" else None
    if count is not None:  # the header's count, checked before the parse (a polygon may make several triangles)
        _check_triangle_count(name, count)


def _read_triangles(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Parse the file with trimesh (``process=False``): vertices, faces and UVs of every part, joined."""
    trimesh = require("trimesh", extra="meshes", feature=f"reading mesh file {name!r}")
    require("charset_normalizer", extra="meshes", feature=f"reading mesh file {name!r}")  # trimesh's text decoder

    try:
        loaded = trimesh.load(name, force="scene", process=False)
        vertices, faces, uvs = _join_scene(loaded, trimesh.Trimesh)
    except ImportError as exc:
        raise RuntimeError(f"reading mesh file {name!r} needs the Python module {exc.name or exc!s}, which is not "
                           f"installed; reinstall the extra: pip install 'cubicbrdf[meshes]'") from exc
    except Exception as exc:  # trimesh raises anything from IndexError to KeyError on bad files
        raise MeshFileError(f"mesh file {name!r} could not be read ({_one_line(exc)})") from exc
    if len(faces) == 0:
        raise MeshFileError(f"mesh file {name!r} has no triangles (empty or corrupt)")
    _check_triangle_count(name, faces.shape[0])
    return vertices, faces, uvs


def _drop_unused_points(vertices: np.ndarray, faces: np.ndarray,
                        uvs: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """The points no face uses dropped, and the faces renumbered."""
    used = np.bincount(faces.ravel(), minlength=len(vertices)) > 0
    if not used.all():
        vertices = vertices[used]
        uvs = None if uvs is None else uvs[used]
        faces = (np.cumsum(used) - 1)[faces]
    return vertices, faces, uvs


def _float32_points(name: str, vertices: np.ndarray) -> np.ndarray:
    """The points in float32, the precision they are merged and drawn in; non-finite ones refused."""
    with np.errstate(over="ignore", invalid="ignore"):
        points = vertices.astype(np.float32)
    if not np.isfinite(points).all():
        raise MeshFileError(f"mesh file {name!r} has non-finite vertex positions (or ones beyond float32's range)")
    return points


def _normals_and_uvs(positions: np.ndarray, faces: np.ndarray, uvs: np.ndarray | None, inverse: np.ndarray,
                     corner_faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Smooth normals over the merged points, then the UVs: the file's (split at seams) or the fallback.

    Returns positions, normals, UVs, faces and the face normals.
    """
    face_n = _face_normals(positions, faces)
    normals = vertex_normals(positions, faces, face_n)
    if uvs is None:  # the documented fallback: a spherical projection in the file's coordinates
        return positions, normals, spherical_projection_uv(positions), faces, face_n
    # normals are smooth across points shared by position; a UV seam splits the point again
    positions, normals, uv_out, faces = _split_uv_seams(positions, normals, uvs, inverse, corner_faces)
    return positions, normals, uv_out, faces, face_n


def _split_uv_seams(positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray, inverse: np.ndarray,
                    corner_faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One vertex per (merged point, float32 UV) pair: a point on a UV seam becomes two with one normal.

    ``inverse`` maps the file's points to the merged ones, ``corner_faces``
    are the faces over the file's points; returns positions, normals, UVs
    and faces over the split vertices.
    """
    uv32 = np.ascontiguousarray(uvs, dtype=np.float32)
    keys = np.column_stack([inverse.astype(np.uint64), uv32.view(np.uint32).astype(np.uint64)])
    split, first, again = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    point = split[:, 0].astype(np.intp)
    return positions[point], normals[point], uv32[first], again.reshape(-1)[corner_faces]
