"""The gizmos of a design far from the world origin (a georeferenced scene, 5e6 units out) are drawn as
near it: their vertices go to the GPU relative to the scene pass's world point, as the meshes do. In
float32 world coordinates a 5 m point's rings stepped by 0.5 units at z = -5.4e6 and wobbled on screen."""
from __future__ import annotations

import numpy as np

import fogcore
from app.overlays import OverlayRenderer
from fogcore.render.context import create_context, release_context
from fogcore.scene import Camera

FAR = np.array([500077.724, 305.9654, -5399923.0407])   # E 500000, N 5400000 turned to y up, and a bit


def _design(centre) -> fogcore.Design:
    return fogcore.loads('{"format": "fogdesign", "version": 1, "max_distance": 100, "terms": [{"type": "point", '
                         f'"weight": 1, "center": {list(map(float, centre))}, "c": 1, "d": 0.05}}]}}')


def _gizmo_image(ctx, centre, origin) -> np.ndarray:
    """The selected point's gizmo at ``centre`` seen from 15, 6, 15 units off, drawn with ``origin`` (RGB)."""
    camera = Camera(eye=centre + (15.0, 6.0, 15.0), target=centre, up=(0.0, 1.0, 0.0), fov_y=50.0, near=0.1,
                    far=1000.0)
    size = (320, 240)
    target = ctx.framebuffer([ctx.renderbuffer(size, 4)])
    target.use()
    ctx.clear(0.0, 0.0, 0.0, 1.0)
    renderer = OverlayRenderer(ctx)
    mvp = np.asarray(camera.projection_matrix(size[0] / size[1]), float) @ np.asarray(camera.view_matrix(), float)
    renderer.draw(target, mvp, _design(centre), 0, size=size, near_far=(camera.near, camera.far), origin=origin)
    pixels = np.frombuffer(target.read(components=3), np.uint8).reshape(size[1], size[0], 3)
    renderer.release()
    target.release()
    return pixels.astype(int)


def test_a_far_point_s_rings_are_drawn_as_the_same_point_s_near_the_origin():
    ctx = create_context()
    try:
        near = _gizmo_image(ctx, np.array([0.077724, 5.9654, 0.0593]), None)
        far = _gizmo_image(ctx, FAR, FAR.round(-2))
    finally:
        release_context(ctx)
    drawn = near.sum(axis=2) > 0
    moved = np.abs(far - near).max(axis=2) > 40
    assert drawn.sum() > 500                          # the rings are there
    assert moved.sum() < 0.05 * drawn.sum()           # and in the same place (float32 at 5e6: 96% moved)
