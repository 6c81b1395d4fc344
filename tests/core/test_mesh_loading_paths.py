"""fogcore.scene's mesh loading on the paths a scan or a city block of millions of triangles takes,
checked on small meshes against plain-Python references: the smooth-by-angle normals, the flat
shading of unshared meshes (no crease search), the bounds, and the vectorised helpers they use."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

import fogcore.scene as scene_module
from fogcore.scene import CREASE_ANGLE, load_scene, points_box


def _terrain(n=12, seed=3):
    """A noisy heightfield of n x n quads folded sharply along x = 5 (a ridge over the crease angle),
    with one face that repeats a vertex (no area) and one vertex no face uses (the last)."""
    rng = np.random.default_rng(seed)
    x, z = np.meshgrid(np.linspace(0, 10, n + 1), np.linspace(0, 10, n + 1))
    y = 2.5 * np.abs(x - 5) + rng.normal(0, 0.05, x.shape)
    V = np.c_[x.ravel(), y.ravel(), z.ravel()]
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    a, b, c, d = i, i + 1, i + n + 1, i + n + 2
    F = np.r_[np.c_[a.ravel(), c.ravel(), b.ravel()], np.c_[b.ravel(), c.ravel(), d.ravel()], [[5, 5, 6]]]
    return np.r_[V, [[50.0, 50.0, 50.0]]], F


def _reference_corner_normals(V, F, crease_degrees):
    """Unit normal at each corner (M, 3, 3), corner by corner in plain Python: the faces of each edge
    in the order they come, each joined to the next across it unless the edge is sharp (a face with
    no area joins any); corners joined this way are one vertex, whose normal is the sum of its faces'
    normals times their areas."""
    parent = list(range(3 * len(F)))

    def root(c):
        while parent[c] != c:
            parent[c] = parent[parent[c]]
            c = parent[c]
        return c

    faces = [np.cross(V[f[1]] - V[f[0]], V[f[2]] - V[f[0]]) for f in F]
    edges = {}
    for fi, f in enumerate(F):
        for k in range(3):
            u, v = int(f[k]), int(f[(k + 1) % 3])
            if u != v:
                cu, cv = 3 * fi + k, 3 * fi + (k + 1) % 3
                edges.setdefault((min(u, v), max(u, v)), []).append((fi, cu if u < v else cv, cv if u < v else cu))
    cos = math.cos(math.radians(crease_degrees))
    for side in edges.values():
        for (f, f_low, f_high), (g, g_low, g_high) in zip(side, side[1:]):
            af, ag = np.linalg.norm(faces[f]), np.linalg.norm(faces[g])
            if af == 0 or ag == 0 or np.dot(faces[f], faces[g]) / (af * ag) >= cos:
                parent[root(f_low)] = root(g_low)
                parent[root(f_high)] = root(g_high)
    sums = {}
    for c in range(3 * len(F)):
        sums[root(c)] = sums.get(root(c), 0) + faces[c // 3]
    out = np.array([sums[root(c)] for c in range(3 * len(F))]).reshape(len(F), 3, 3)
    length = np.linalg.norm(out, axis=2, keepdims=True)
    return out / np.where(length > 0, length, 1), len(sums)


@pytest.mark.parametrize("name", ["terrain.ply", "terrain.off", "terrain.obj"])
def test_smooth_by_angle_matches_a_corner_by_corner_reference(tmp_path, name):
    path = tmp_path / name
    options = {"include_normals": False} if name.endswith(".obj") else {}
    trimesh.Trimesh(*_terrain(), process=False).export(path, **options)
    read = trimesh.load(path, process=False)                            # the vertices as the file gives them
    V, F = np.asarray(read.vertices, np.float64), np.asarray(read.faces, np.int64)
    unused = np.setdiff1d(np.arange(len(V)), F)                          # the OBJ reader drops the unused one
    (mesh,) = load_scene(path).meshes
    expect, fans = _reference_corner_normals(V, F, CREASE_ANGLE)
    assert mesh.vertex_count == fans + len(unused)                      # one vertex a fan, and the unused
    np.testing.assert_array_equal(mesh.positions[mesh.indices], V[F])    # every corner where it was
    np.testing.assert_array_equal(mesh.positions[fans:], V[unused])
    np.testing.assert_allclose(mesh.normals[mesh.indices], expect, atol=1e-6)
    ridge = np.isclose(mesh.positions[:, 0], 5.0, atol=1e-4)
    assert ridge.sum() == 2 * 13                                        # the fold: each of its vertices twice


@pytest.fixture
def crease_calls(monkeypatch):
    """How many times the loader searched a mesh's edges for creases."""
    calls = []
    real = scene_module._creased_normals

    def spy(*args, **kwargs):
        calls.append(len(args[1]))
        return real(*args, **kwargs)
    monkeypatch.setattr(scene_module, "_creased_normals", spy)
    return calls


def _unshared_files(tmp_path):
    """Meshes whose every corner is a vertex of its own once loaded: a glTF without normals (shaded flat),
    a PLY with face colours, an STL."""
    V, F = _terrain()
    plain = trimesh.Trimesh(V, F, process=False)
    plain.export(tmp_path / "flat.glb")
    plain.export(tmp_path / "soup.stl")
    coloured = trimesh.Trimesh(V, F, process=False)
    coloured.visual.face_colors = np.random.default_rng(1).integers(0, 255, (len(F), 4), dtype=np.uint8)
    coloured.export(tmp_path / "faces.ply")
    return [tmp_path / "flat.glb", tmp_path / "faces.ply", tmp_path / "soup.stl"]


def test_unshared_meshes_are_flat_without_a_crease_search(tmp_path, crease_calls):
    """A face's own three vertices share no edge: their normals are the face's, as the crease search
    found them (to the bit), without sorting the edges of millions of faces."""
    for path in _unshared_files(tmp_path):
        (mesh,) = load_scene(path).meshes
        assert crease_calls == [], path.name
        assert mesh.vertex_count == 3 * mesh.triangle_count
        P = mesh.positions                           # the files place the meshes unmoved: the loader's own V
        keep, F, N = scene_module._creased_normals(P, mesh.indices.astype(np.int64), CREASE_ANGLE)
        np.testing.assert_array_equal(keep, np.arange(len(P)))
        np.testing.assert_array_equal(F, mesh.indices)
        np.testing.assert_array_equal(mesh.normals, scene_module._normalize(N).astype(np.float32))
        crease_calls.clear()
    V, F = _terrain()
    trimesh.Trimesh(V, F, process=False).export(tmp_path / "shared.ply")
    load_scene(tmp_path / "shared.ply")
    assert crease_calls == [len(F)]                  # the shared one is searched, once


def test_bounds_are_the_box_of_every_mesh(tmp_path):
    """Two nodes, one moved, turned and scaled: each mesh's bounds and the scene's are the min and max
    of the positions."""
    sc = trimesh.Scene()
    sc.add_geometry(trimesh.creation.icosphere(2), node_name="ball")
    moved = trimesh.transformations.rotation_matrix(0.6, [0, 1, 0]) @ np.diag([3.0, 1.0, 0.5, 1.0])
    moved[:3, 3] = [-40.0, 7.0, 1e5]
    sc.add_geometry(trimesh.creation.capsule(), node_name="capsule", transform=moved)
    sc.export(tmp_path / "two.glb")
    scene = load_scene(tmp_path / "two.glb")
    everything = np.vstack([m.positions for m in scene.meshes])
    np.testing.assert_array_equal(scene.bounds, [everything.min(axis=0), everything.max(axis=0)])
    for mesh in scene.meshes:
        np.testing.assert_array_equal(mesh.bounds, [mesh.positions.min(axis=0), mesh.positions.max(axis=0)])
    assert scene.bounds.dtype == np.float64


def test_points_box_cross_and_norms_are_numpys():
    """The column-by-column helpers give numpy's own results to the bit (float64 and float32)."""
    rng = np.random.default_rng(5)
    for dtype in (np.float64, np.float32):
        a = ((rng.random((1000, 3)) - 0.5) * 10.0 ** rng.integers(-3, 7, (1000, 1))).astype(dtype)
        b = (rng.random((1000, 3)) - 0.5).astype(dtype)
        np.testing.assert_array_equal(points_box(a), [a.min(axis=0), a.max(axis=0)])
        assert points_box(a).dtype == np.float64
        np.testing.assert_array_equal(scene_module._cross(a, b), np.cross(a, b))
        np.testing.assert_array_equal(scene_module._row_norms(a), np.linalg.norm(a, axis=1))
