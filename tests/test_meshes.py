"""Mesh files: the load path is linear in the mesh's size, needs no optional module, and refuses what it cannot use.

Speed is not asserted (shared, noisy machines): the tests pin *which* code
runs instead, and ``cubicbrdf.bench.bench_mesh_load`` measures it.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cubicbrdf.render import meshes
from cubicbrdf.render.meshes import MAX_MESH_TRIANGLES, MeshFileError, load_mesh_file, torus_mesh, vertex_normals

ROOT = Path(__file__).resolve().parents[1]


def write_binary_stl(path: Path, mesh: meshes.Mesh, count: int | None = None) -> Path:
    """A binary STL of ``mesh`` (zero facet normals, as many exporters write); ``count`` overrides the header."""
    tri = mesh.positions[mesh.faces]
    rec = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["v"] = tri
    path.write_bytes(b"\0" * 80 + np.uint32(len(tri) if count is None else count).tobytes() + rec.tobytes())
    return path


def _arrays(mesh: meshes.Mesh) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(mesh.positions), np.asarray(mesh.faces)


def test_example_scene_renders_without_a_traceback(tmp_path, gl_context):
    """The shipped example scene (with a mesh file) renders with nothing on stderr that looks like an error.

    Regression: trimesh computed vertex normals with scipy, which is not a
    dependency, and printed ``ModuleNotFoundError: No module named 'scipy'``
    with a traceback for every mesh scene.
    """
    cli = Path(sys.executable).with_name("cubicbrdf")
    command = [str(cli)] if cli.exists() else [sys.executable, "-m", "cubicbrdf"]
    out = tmp_path / "x.png"
    proc = subprocess.run([*command, "render", "--scene", str(ROOT / "examples" / "scene.toml"), "--size", "64x36",
                           "-o", str(out)], capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    for word in ("Traceback", "ModuleNotFoundError", "Error"):
        assert word not in proc.stderr, proc.stderr
    assert out.stat().st_size > 0


def test_trimesh_normals_and_merging_are_never_used(tmp_path, monkeypatch, capfd):
    """The loader computes normals and merges vertices itself, in numpy, in O(size log size).

    Regression: without scipy, trimesh's ``weighted_vertex_normals`` falls back
    to a loop that is quadratic in the mesh size (159k triangles: ~2 minutes),
    and its ``merge_vertices`` took 13 s for 4M triangles.
    """
    import trimesh

    def forbidden(*args, **kwargs):
        raise AssertionError("trimesh's slow path was taken")

    for name in ("weighted_vertex_normals", "mean_vertex_normals"):
        monkeypatch.setattr(trimesh.geometry, name, forbidden)
    monkeypatch.setattr(trimesh.Trimesh, "merge_vertices", forbidden)
    monkeypatch.setattr(trimesh.grouping, "unique_rows", forbidden)
    calls = []
    real = meshes.vertex_normals
    monkeypatch.setattr(meshes, "vertex_normals", lambda *a: calls.append(1) or real(*a))
    source = torus_mesh(1.0, 0.3, 48)
    mesh = load_mesh_file(write_binary_stl(tmp_path / "torus.stl", source))
    assert calls == [1]
    assert mesh.faces.shape == source.faces.shape
    assert len(mesh.positions) == len(source.positions)  # the STL's 3 corners a triangle merged back
    p = mesh.positions.astype(np.float64)
    ring = p * [1, 0, 1] / np.linalg.norm(p[:, [0, 2]], axis=1, keepdims=True)
    exact = (p - ring) / 0.3  # the torus's normals; one-sided ones at the STL's unmerged seam are off by ~8 degrees
    assert np.median(np.einsum("ij,ij->i", mesh.normals, exact)) > 0.998
    assert np.min(np.einsum("ij,ij->i", mesh.normals, exact)) > 0.98
    assert capfd.readouterr().err == ""


def test_vertex_normals_are_area_weighted_and_match_the_surface():
    mesh = torus_mesh(1.0, 0.3, 96)
    nrm = vertex_normals(mesh.positions, mesh.faces)
    assert nrm.shape == mesh.positions.shape
    np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-6)
    assert np.min(np.einsum("ij,ij->i", nrm, mesh.normals)) > 0.995  # the exact normals of the torus
    # a vertex no face uses gets +y (any unit vector will do), and a zero-area face weighs nothing
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 0, -1], [5, 5, 5], [2, 0, 0]], dtype=np.float64)
    out = vertex_normals(pos, np.array([[0, 1, 2], [0, 1, 4]]))
    np.testing.assert_allclose(out, [[0, 1, 0]] * 5, atol=1e-12)


def test_merged_vertices_keep_distinct_points_apart(tmp_path):
    """-0.0 and 0.0 are one point; points a float32 ulp apart stay two."""
    import trimesh

    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, -1], [-0.0, 0, 0], [1, 1e-7, 0], [0, 1, 0]])
    trimesh.Trimesh(v, [[0, 1, 2], [3, 4, 5]], process=False).export(tmp_path / "two.ply")
    mesh = load_mesh_file(tmp_path / "two.ply")
    assert len(mesh.positions) == 5


@pytest.mark.parametrize("collide", [False, True])
def test_merging_is_exact_even_when_hashes_collide(monkeypatch, rng, collide):
    if collide:  # every row the same hash: the exact fallback must give the same answer
        monkeypatch.setattr(meshes, "_row_hash", lambda p: np.zeros(len(p), dtype=np.uint64))
    points = rng.random((500, 3)).astype(np.float32)
    rows = points[rng.integers(0, 500, 3000)]
    unique, inverse = meshes._merge_vertices(rows)
    assert len(unique) == len(np.unique(rows, axis=0)) and np.array_equal(unique[inverse], rows)


def test_mesh_size_limit_names_the_file_and_the_count(tmp_path, monkeypatch):
    """A mesh over MAX_MESH_TRIANGLES is refused with a MeshFileError, before its vertices are processed."""
    assert 1_000_000 <= MAX_MESH_TRIANGLES <= 50_000_000
    path = write_binary_stl(tmp_path / "big.stl", torus_mesh(1.0, 0.3, 16))  # 256 triangles
    monkeypatch.setattr(meshes, "MAX_MESH_TRIANGLES", 100)
    with pytest.raises(MeshFileError, match=r"big\.stl.*256 triangles.*limit is 100"):
        load_mesh_file(path)
    # a binary STL's count (when the file's size agrees with it) is checked before trimesh parses the file
    import trimesh

    trimesh.Trimesh(*_arrays(torus_mesh(1.0, 0.3, 16)), process=False).export(tmp_path / "big.ply")
    monkeypatch.setattr(trimesh, "load", lambda *a, **k: pytest.fail("parsed a mesh over the limit"))
    with pytest.raises(MeshFileError, match=r"big\.stl.*256 triangles.*limit is 100"):
        load_mesh_file(path)
    with pytest.raises(MeshFileError, match=r"big\.ply.*256 triangles.*limit is 100"):  # PLY: its header's count
        load_mesh_file(tmp_path / "big.ply")


def test_progress_reports_every_stage(tmp_path):
    path = write_binary_stl(tmp_path / "torus.stl", torus_mesh(1.0, 0.3, 16))
    seen = []
    load_mesh_file(path, progress=lambda description, completed, total: seen.append((description, completed, total)))
    assert seen[0][1] == 0 and seen[-1][1] == seen[-1][2] and len(seen) >= 3
    assert all("torus.stl" in d for d, _, _ in seen)
    assert [c for _, c, _ in seen] == sorted(c for _, c, _ in seen)


def test_a_missing_optional_module_is_not_called_a_corrupt_file(tmp_path, monkeypatch):
    """An ImportError inside trimesh is an installation problem: said so, not reported as a bad file."""
    import trimesh

    def no_module(*args, **kwargs):
        raise ModuleNotFoundError("No module named 'charset_normalizer'", name="charset_normalizer")

    monkeypatch.setattr(trimesh, "load", no_module)
    path = write_binary_stl(tmp_path / "ok.stl", torus_mesh(1.0, 0.3, 8))
    with pytest.raises(RuntimeError, match=r"ok\.stl.*charset_normalizer.*reinstall"):
        load_mesh_file(path)


def test_corrupt_stl_needs_no_optional_module(tmp_path):
    """Regression: a binary STL whose header is not UTF-8 made trimesh import charset_normalizer (not installed)."""
    path = tmp_path / "bad.stl"
    path.write_bytes(b"\xff\xfe" + bytes(range(256)) * 3)
    with pytest.raises(MeshFileError, match=r"bad\.stl") as info:
        load_mesh_file(path)
    assert "No module named" not in str(info.value) and "ModuleNotFoundError" not in str(info.value)


def test_what_trimesh_needs_on_the_load_path_is_a_declared_dependency():
    """charset_normalizer (trimesh decodes non-UTF-8 text with it) must come with cubicbrdf[meshes], not by luck."""
    import re
    import tomllib
    from pathlib import Path

    extras = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    declared = {re.split(r"[<>=!~ ;\[]", r, maxsplit=1)[0].lower() for r in extras["meshes"]}
    assert {"trimesh", "charset-normalizer"} <= declared
    import charset_normalizer  # noqa: F401


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_a_gltf_scene_is_joined_with_its_transforms(tmp_path, suffix):
    import trimesh

    scene = trimesh.Scene()
    ball = trimesh.creation.icosphere(subdivisions=1, radius=0.5)
    scene.add_geometry(ball, node_name="a", geom_name="ball")
    mirrored = np.diag([-1.0, 1.0, 1.0, 1.0])
    mirrored[0, 3] = 5.0
    scene.add_geometry(ball, node_name="b", geom_name="ball", transform=mirrored)  # an instance, mirrored
    scene.export(tmp_path / f"two{suffix}")
    mesh = load_mesh_file(tmp_path / f"two{suffix}")
    assert mesh.faces.shape == (160, 3)
    centre = mesh.positions[mesh.faces].mean(axis=1)
    p = mesh.positions.astype(np.float64)[mesh.faces]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    # both copies wound outward, the mirrored one too
    outward = np.einsum("ij,ij->i", face_n, centre - np.where(centre[:, :1] > 2.5, [5.0, 0, 0], [0.0, 0, 0]))
    assert np.all(outward > 0)
    np.testing.assert_allclose(sorted({round(float(x)) for x in centre[:, 0]}), [0, 5])
