"""The first fog over a user's own mesh lets the mesh be seen: the starter (File > New, ``fogdesign new``
without ``--preset``) and every preset, fitted as ``fogdesign new --scene`` fits them, over meshes framed
from outside by their default camera.

Before, the fit kept the visibility relative to the scene's width, but a framing camera sees the mesh's
surfaces 1.3 to 1.6 widths away where the valley camera the presets are drawn for sees its own at a third
of one, and over a scene taller for its width than the valley a height fog was stretched up: the starter's mean
transmittance over a 0.3 m tabletop object was 0.30 (0.64 over the valley), city-haze's 0.08 (its
floor, 1 - max_opacity: a brown wall) and 0.16 over a 10 x 3 x 8 m room.

The truth here is independent of the renderer and of the fix: the meshes are unions of boxes, the rays
of the default camera's image are intersected with them in closed form, and f is the numpy model's
exact transmittance from the eye to each hit (``FogDesign.transmittance``).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from fogcore.presets import PRESETS, instantiate, starter
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
STARTER_BAND = (0.55, 0.85)
"""The starter's mean f over the scene's pixels: the valley's is 0.64 (the bundled default camera)."""
PRESET_FLOOR = 0.3
"""No preset's mean f over the scene's pixels under this (none is meant to be a white-out; city-haze, the
heaviest, has 0.43 over the valley)."""

TO_Z_UP = trimesh.transformations.rotation_matrix(np.pi / 2, (1, 0, 0))   # y up -> z up, as CAD writes it


def _boxes(name: str) -> np.ndarray:
    """The mesh as boxes (K, 2, 3): min, max corners, metres, y up."""
    def box(size, centre):
        size, centre = np.asarray(size, float), np.asarray(centre, float)
        return np.stack([centre - size / 2, centre + size / 2])

    if name == "room":                        # a closed 10 x 3 x 8 m box
        return np.array([box((10, 3, 8), (0, 1.5, 0))])
    if name == "city":                        # 200 x 60 x 200 m: a street level and 5 x 5 blocks
        heights = [12, 25, 40, 18, 33, 55, 9, 28, 47, 21, 36, 14, 60, 30, 44, 19, 52, 26, 11, 38, 23, 49, 16, 31, 42]
        blocks = [box((28, h, 28), (-80 + 40 * (k // 5), h / 2, -80 + 40 * (k % 5))) for k, h in enumerate(heights)]
        return np.array([box((200, 0.4, 200), (0, 0.2, 0)), *blocks])
    if name == "tabletop":                    # a 0.3 m plate, a cube and a post on it
        return np.array([box((0.3, 0.01, 0.2), (0, 0.005, 0)), box((0.06, 0.08, 0.06), (0.05, 0.05, 0.02)),
                         box((0.03, 0.15, 0.03), (-0.08, 0.085, -0.04))])
    raise ValueError(name)


def _scene(tmp_path: Path, name: str):
    """The mesh written as a user brings it (the tabletop as a z-up STL, loaded with up z) and loaded."""
    mesh = trimesh.util.concatenate([trimesh.creation.box(bounds=b) for b in _boxes(name)])
    if name == "tabletop":
        mesh.apply_transform(TO_Z_UP)
        path = tmp_path / f"{name}.stl"
        mesh.export(path)
        return load_scene(path, up="z")
    path = tmp_path / f"{name}.glb"
    mesh.export(path)
    return load_scene(path)


def _hits(scene, boxes: np.ndarray, size=(80, 60)) -> tuple[np.ndarray, np.ndarray]:
    """(eye (3,), the first points (N, 3) where the default camera's pixel-centre rays meet the boxes)."""
    camera = scene.camera()
    right, up, forward = camera.basis()
    w, h = size
    tan = math.tan(math.radians(camera.fov_y) / 2)
    x = ((np.arange(w) + 0.5) / w * 2 - 1) * tan * w / h
    y = ((np.arange(h) + 0.5) / h * 2 - 1) * tan
    gx, gy = np.meshgrid(x, y)
    d = forward + gx[..., None] * right + gy[..., None] * up
    d = (d / np.linalg.norm(d, axis=-1, keepdims=True)).reshape(-1, 1, 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (boxes[None, :, 0] - camera.eye) / d, (boxes[None, :, 1] - camera.eye) / d
    near, far = np.nanmax(np.minimum(t1, t2), axis=2), np.nanmin(np.maximum(t1, t2), axis=2)
    t = np.where((near <= far) & (near > 0), near, np.inf).min(axis=1)
    seen = np.isfinite(t)
    return camera.eye, camera.eye + t[seen, None] * d[seen, 0]


def _designs(scene):
    bounds, eye = scene.bounds, scene.camera().eye
    return {"starter": starter(bounds, eye), **{name: instantiate(name, bounds, eye) for name in PRESETS}}


@pytest.fixture(scope="module", params=["room", "city", "tabletop"])
def seen(request, tmp_path_factory):
    """(mesh name, eye, hit points, the designs fitted as ``fogdesign new --scene`` fits them)."""
    scene = _scene(tmp_path_factory.mktemp(request.param), request.param)
    eye, hits = _hits(scene, _boxes(request.param))
    assert len(hits) > 500, "the default camera must see the mesh"
    assert not np.all((scene.bounds[0] <= eye) & (eye <= scene.bounds[1])), "framed from outside"
    return request.param, eye, hits, _designs(scene)


def _mean_f(design, eye, hits) -> float:
    return float(design.transmittance(np.broadcast_to(eye, hits.shape), hits).mean())


def test_the_starter_shows_the_mesh_through_a_light_fog(seen):
    name, eye, hits, designs = seen
    f = _mean_f(designs["starter"], eye, hits)
    assert STARTER_BAND[0] <= f <= STARTER_BAND[1], f"the starter over the {name}: mean f {f:.3f}"


@pytest.mark.parametrize("preset", list(PRESETS))
def test_no_preset_walls_the_mesh_off(seen, preset):
    name, eye, hits, designs = seen
    f = _mean_f(designs[preset], eye, hits)
    assert f >= PRESET_FLOOR, f"{preset} over the {name}: mean f {f:.3f}"


@pytest.mark.parametrize("preset", ["ground-fog", "fog-in-hollows"])
def test_a_ground_fog_stays_dense_near_the_floor(seen, preset):
    """Made lighter, a ground fog keeps its character: what lies on the floor is seen through much
    more fog than what stands above half the scene's height, and hidden as the valley's ground is."""
    name, eye, hits, designs = seen
    low, high = hits[:, 1].min(), hits[:, 1].max()
    f = designs[preset].transmittance(np.broadcast_to(eye, hits.shape), hits)
    floor, above = f[hits[:, 1] <= low + 0.02 * (high - low)], f[hits[:, 1] >= (low + high) / 2]
    assert floor.mean() < min(0.3, 0.6 * above.mean()), f"{preset} over the {name}: {floor.mean():.3f} vs {above.mean():.3f}"
