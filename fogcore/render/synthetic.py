"""Small synthetic scenes (a test card) for the renderer's tests and quick checks.

They are :class:`fogcore.scene.Scene` objects built from numpy, no file: flat
quads whose world points and per-vertex values are known exactly.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..scene import Camera, Scene, SceneMesh, Sun


def quad_mesh(name: str, corners, color=(0.5, 0.5, 0.5, 1.0)) -> SceneMesh:
    """Two triangles over four corners (counter-clockwise seen from the front)."""
    p = np.asarray(corners, dtype=np.float32).reshape(4, 3)
    n = np.cross(p[1] - p[0], p[2] - p[0]).astype(np.float64)
    n = n / np.linalg.norm(n)
    return SceneMesh(name=name, positions=p, normals=np.tile(n, (4, 1)).astype(np.float32),
                     indices=np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32),
                     colors=np.tile(np.asarray(color, np.float32), (4, 1)),
                     base_color=np.asarray(color, np.float32))


def scene_from_meshes(meshes, cameras: dict, sky_color=(0.4, 0.58, 0.81), ambient: float = 0.55) -> Scene:
    lo = np.min([m.positions.min(axis=0) for m in meshes], axis=0).astype(np.float64)
    hi = np.max([m.positions.max(axis=0) for m in meshes], axis=0).astype(np.float64)
    return Scene(meshes=list(meshes), cameras=cameras, default_camera=next(iter(cameras)), sun=Sun(),
                 ambient=ambient, sky_color=np.asarray(sky_color, dtype=np.float64),
                 bounds=np.array([lo, hi]), landmarks={}, source=Path("<synthetic>"))


def top_band_scene() -> Scene:
    """A red wall seen only in the top part of the default camera's image; sky below it.

    The camera looks along -z from the origin; the wall spans y in [2, 10] at z = -10, so it
    covers the upper part of the picture (fov 60 degrees: the top of the view is y = 5.77 at
    that distance) and nothing is below the horizon.
    """
    wall = quad_mesh("wall", [(-20, 2, -10), (20, 2, -10), (20, 10, -10), (-20, 10, -10)], (0.8, 0.05, 0.05, 1))
    cam = Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), fov_y=60.0, near=0.1, far=100.0)
    return scene_from_meshes([wall], {"default": cam})


def flat_world_scene() -> Scene:
    """A ground plane (y = 0) 400 m wide, a tall wall at z = -80 and thin posts at z = -20 in front of it
    (near silhouettes against a far background), all big flat triangles; cameras at several heights."""
    ground = quad_mesh("ground", [(-200, 0, 200), (200, 0, 200), (200, 0, -200), (-200, 0, -200)], (0.3, 0.5, 0.2, 1))
    wall = quad_mesh("wall", [(-60, 0, -80), (60, 0, -80), (60, 40, -80), (-60, 40, -80)], (0.7, 0.7, 0.65, 1))
    posts = [quad_mesh(f"post{i}", [(x, 0, -20), (x + 1.5, 0, -20), (x + 1.5, 12, -20), (x, 12, -20)],
                       (0.5, 0.35, 0.2, 1)) for i, x in enumerate(range(-24, 24, 6))]
    cams = {
        "default": Camera(eye=(0, 6, 60), target=(0, 4, 0), fov_y=55.0, near=0.5, far=1000.0),
        "low": Camera(eye=(-30, 1.5, 20), target=(10, 3, -60), fov_y=45.0, near=0.2, far=800.0),
        "posts": Camera(eye=(0, 5, 0), target=(0, 5, -30), fov_y=60.0, near=0.1, far=600.0),
    }
    return scene_from_meshes([ground, wall, *posts], cams)
