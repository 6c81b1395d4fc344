"""fogcore.render.scene_pass: a scene's meshes go to the GPU once, as float32 positions relative to an
origin near them (the float64 world positions stay on the CPU), whatever the frames that follow."""
from __future__ import annotations

import numpy as np
import trimesh

import fogcore.render.scene_pass as scene_pass
from fogcore.scene import Camera, load_scene


def _georeferenced(tmp_path):
    """A noisy 1 km terrain placed 5e6 m east (its vertices in an OBJ's text, exact in float64)."""
    rng = np.random.default_rng(2)
    n = 40
    x, z = np.meshgrid(np.linspace(0, 1000, n + 1), np.linspace(0, 1000, n + 1))
    V = np.c_[x.ravel() + 5e6, rng.normal(300, 5, x.size), z.ravel() - 4e6]
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    F = np.r_[np.c_[i.ravel(), (i + n + 1).ravel(), (i + 1).ravel()],
              np.c_[(i + 1).ravel(), (i + n + 1).ravel(), (i + n + 2).ravel()]]
    trimesh.Trimesh(V, F, process=False).export(tmp_path / "far.obj", include_normals=False)
    return load_scene(tmp_path / "far.obj")


def test_the_meshes_go_up_once_as_float32_about_an_origin(renderer, tmp_path, monkeypatch):
    scene = _georeferenced(tmp_path)
    made = []
    real = scene_pass.interleave
    monkeypatch.setattr(scene_pass, "interleave", lambda *a, **k: made.append(1) or real(*a, **k))
    renderer.set_scene(scene)
    origin = renderer.scene_pass.origin
    np.testing.assert_array_equal(origin, scene.bounds.mean(axis=0))
    (gpu,), (mesh,) = renderer.scene_pass.meshes, scene.meshes
    rows = np.frombuffer(gpu.vbo.read(), np.float32).reshape(-1, 12)
    np.testing.assert_array_equal(rows[:, 0:3], (mesh.positions - origin).astype(np.float32))
    np.testing.assert_array_equal(rows[:, 3:6], mesh.normals)
    np.testing.assert_array_equal(rows[:, 6:10], mesh.colors)
    np.testing.assert_array_equal(np.frombuffer(gpu.ibo.read(), np.uint32).reshape(-1, 3), mesh.indices)
    assert np.abs(rows[:, 0:3]).max() < 1000           # small numbers: float32 steps of 6e-5 m, not 0.5 m
    assert mesh.positions.dtype == np.float64
    cam = scene.camera()
    for turn in (0.0, 0.4, 0.8):                        # an orbit: new cameras, no new upload
        eye = cam.target + np.array([np.cos(turn), 0.6, np.sin(turn)]) * np.linalg.norm(cam.eye - cam.target)
        renderer.render(Camera(eye=eye, target=cam.target, near=cam.near, far=cam.far), (64, 48))
    assert made == [1]
    assert renderer.read_depth().min() < 1.0           # the terrain was drawn
