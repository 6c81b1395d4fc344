"""The viewport's picking and drag maths, without a window (no Qt; the frame painter's test, on EGL,
is tests/render/test_editor_gl.py)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.camera import CameraController
from app.handle_drag import HandleDrag
from app.picking import ground_point, handle_at, ray_line, ray_plane
from fogcore import Constant, Gaussian, Line, Point

ROOT = Path(__file__).resolve().parents[2]
W, H = 800, 600


def _camera(eye=(0.0, 0.0, 20.0), target=(0.0, 0.0, 0.0)):
    cam = CameraController()
    cam.set_look(eye, target)
    return cam


def test_the_maths_modules_load_no_qt():
    code = ("import sys; import app.picking, app.handle_drag, app.frame_painter, app.camera, app.terminfo, "
            "app.family_extras, app.term_defaults; print(sorted(m for m in sys.modules if m.startswith('PySide6')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_ray_plane_and_ray_line():
    origin, direction = np.zeros(3), np.array([0.0, 0.0, -1.0])
    assert np.allclose(ray_plane(origin, direction, (5, 5, -3), (0, 0, 1)), (0, 0, -3))
    assert ray_plane(origin, direction, (0, 0, 3), (0, 0, 1)) is None        # behind the eye
    assert ray_plane(origin, direction, (0, 0, -3), (1, 0, 0)) is None       # parallel
    # the point of the line x = 2, y = t, z = -4 nearest the ray down -z is (2, 0, -4): s = 0 from (2, 7, -4)
    s = ray_line(origin, direction, (2.0, 7.0, -4.0), np.array([0.0, 1.0, 0.0]))
    assert s == pytest.approx(-7.0)
    # against a brute-force search over both parameters for a skew line
    d = np.array([1.0, 2.0, -3.0]) / np.sqrt(14)
    axis = np.array([0.0, 0.6, 0.8])
    p = np.array([1.0, -2.0, -5.0])
    s = ray_line(origin, d, p, axis)
    ss = np.linspace(-20, 20, 4001)
    tt = np.linspace(0, 40, 4001)
    dist = np.linalg.norm((p + ss[:, None, None] * axis) - (tt[None, :, None] * d), axis=-1)
    assert s == pytest.approx(ss[np.unravel_index(dist.argmin(), dist.shape)[0]], abs=0.02)
    assert ray_line(origin, d, p, d) is None


def test_ground_point_lies_under_the_pixel():
    cam = _camera((0.0, 10.0, 10.0), (0.0, 0.0, 0.0))
    point = ground_point(cam, W / 2, H / 2, W, H)
    assert np.allclose(point, (0, 0, 0), atol=1e-9)
    assert ground_point(cam, W / 2, 0, W, H)[1] == pytest.approx(0.0)
    assert ground_point(_camera((0, 10, 10), (0, 20, 0)), W / 2, H / 2, W, H) is None  # looking up


def test_handle_at_finds_the_nearest_handle_within_reach():
    cam = _camera()
    terms = (Constant(weight=0.1), Point(weight=1, center=(0, 0, 0)), Gaussian(weight=1, center=(3, 0, 0), sigma=1),
             Line(weight=1, point=(0, 3, 0), direction=(1, 0, 0)))
    for index, world in ((1, (0, 0, 0)), (2, (3, 0, 0)), (3, (0, 3, 0))):
        x, y = cam.project(np.array(world, float), W, H)
        assert handle_at(cam, terms, x + 5, y - 5, W, H) == index
    x, y = cam.project(np.zeros(3), W, H)
    assert handle_at(cam, terms, x + 30, y, W, H) == -1  # out of reach (12 px)
    assert handle_at(cam, terms[:1], W / 2, H / 2, W, H) == -1  # a constant has no handle


def _drag(cam, start=(0.0, 0.0, 0.0)):
    x, y = cam.project(np.array(start), W, H)
    return HandleDrag(1, start, cam, x, y, W, H)


def test_a_free_drag_follows_the_mouse_on_the_camera_facing_plane():
    cam = _camera()
    drag = _drag(cam)
    x, y = cam.project(np.array([2.0, 1.0, 0.0]), W, H)
    assert np.allclose(drag.target(cam, x, y, W, H), (2, 1, 0), atol=1e-6)
    assert drag.axes() == ()
    # Ctrl: along the main axis of the move only
    assert np.allclose(drag.target(cam, x, y, W, H, dominant=True), (2, 0, 0), atol=1e-6)
    assert drag.axes() == (0,)


def test_a_grab_off_centre_keeps_its_offset():
    cam = _camera()
    gx, gy = cam.project(np.array([0.5, 0.0, 0.0]), W, H)  # grabbed half a unit right of the handle
    drag = HandleDrag(1, (0.0, 0.0, 0.0), cam, gx, gy, W, H)
    x, y = cam.project(np.array([2.5, 1.0, 0.0]), W, H)
    assert np.allclose(drag.target(cam, x, y, W, H), (2, 1, 0), atol=1e-6)


def test_locks_hold_the_drag_to_an_axis_or_a_plane():
    cam = _camera((10.0, 10.0, 10.0))
    drag = _drag(cam, (1.0, 2.0, 3.0))
    x, y = cam.project(np.array([4.0, 5.0, 0.0]), W, H)
    drag.set_lock(1)                       # along y
    assert drag.axes() == (1,)
    moved = drag.target(cam, x, y, W, H)
    assert moved[0] == pytest.approx(1.0) and moved[2] == pytest.approx(3.0) and moved[1] != pytest.approx(2.0)
    drag.set_lock(1, plane=True)           # in the plane across y
    assert drag.axes() == (0, 2)
    moved = drag.target(cam, x, y, W, H)
    assert moved[1] == pytest.approx(2.0)
    origin, direction = cam.ray(x, y, W, H)  # and on the mouse's ray
    assert np.linalg.norm(np.cross(moved - origin, direction)) == pytest.approx(0.0, abs=1e-6)
    drag.set_lock(1, plane=True)           # the same lock again frees it
    assert drag.lock is None and drag.axes() == ()


def test_framing_puts_the_whole_box_in_view():
    cam = _camera((50.0, 30.0, 80.0))
    lo, hi = np.array([-40.0, 0.0, -10.0]), np.array([60.0, 25.0, 90.0])
    cam.frame(lo, hi)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    pixels = np.array([cam.project(c, W, H) for c in corners])
    assert (pixels[:, 0] >= 0).all() and (pixels[:, 0] <= W).all() and (pixels[:, 1] >= 0).all() and (pixels[:, 1] <= H).all()
    assert np.ptp(pixels[:, 1]) > 0.3 * H  # and fills a good part of it, not a speck
    assert np.allclose(cam.target, (lo + hi) / 2)
    tall = (200, 800)  # a viewport taller than wide: the horizontal field of view is the narrower
    cam.frame(lo, hi, aspect=tall[0] / tall[1])
    pixels = np.array([cam.project(c, *tall) for c in corners])
    assert (pixels[:, 0] >= 0).all() and (pixels[:, 0] <= tall[0]).all()


def _depth(cam, point) -> float:
    """The point's normalized depth in the camera's view (-1 the near plane, 1 the far plane)."""
    clip = cam.projection_matrix(W / H) @ cam.view_matrix() @ np.append(np.asarray(point, float), 1.0)
    return float(clip[2] / clip[3])


def test_zooming_out_keeps_the_scene_inside_the_far_plane():
    """The 2 km town's default camera (3.4 km from its target, far 5.3 km): eight wheel notches out
    (x3.7) the target and the town's far corner were past the far plane, the handle and the terrain
    cut away; the far plane now follows the eye out, and the camera the renderer gets says the same."""
    cam = CameraController()
    target, corner = np.array([0.0, 37.1, 0.0]), np.array([-1000.0, 0.0, -1000.0])
    cam.set_look((2091.2, 1744.5, 2091.2), target, 50.0, 2.83, 5312.7)
    assert _depth(cam, corner) < 1.0
    cam.zoom(-8)
    assert cam.distance > 12000
    assert _depth(cam, target) < 1.0 and _depth(cam, corner) < 1.0
    assert cam.camera().far == pytest.approx(cam.far_plane) and cam.far_plane > cam.distance
    cam.zoom(8)  # back in: the far plane the camera was given
    assert cam.far_plane == pytest.approx(5312.7)


def test_flying_away_keeps_the_scene_inside_the_far_plane():
    """In fly mode the far plane stayed where the scene camera set it (5.3 km on the 2 km town): flown
    8 km back, the whole town was cut away. It follows the eye out as far as it flew, back in as it
    comes back, and the view it flew to stays whole when fly mode ends."""
    cam = CameraController()
    target, corner = np.array([0.0, 37.1, 0.0]), np.array([-1000.0, 0.0, -1000.0])
    cam.set_look((2091.2, 1744.5, 2091.2), target, 50.0, 2.83, 5312.7)
    cam.fly = True
    cam.speed = 1000.0
    cam.fly_move(-1.0, 0.0, 0.0, 8.0)                    # 8 km straight back
    assert np.linalg.norm(cam.eye - target) > 11000
    assert _depth(cam, target) < 1.0 and _depth(cam, corner) < 1.0
    assert cam.camera().far == pytest.approx(cam.far_plane)
    cam.zoom(-4)                                          # the wheel flies too (2 km further back)
    assert _depth(cam, corner) < 1.0
    cam.fly = False                                       # orbiting from there: the town still whole
    assert _depth(cam, corner) < 1.0
    cam.zoom(2)
    assert _depth(cam, corner) < 1.0
    cam.fly = True
    cam.set_look((2091.2, 1744.5, 2091.2), target, 50.0, 2.83, 5312.7)    # a scene camera: its own far
    assert cam.far_plane == pytest.approx(5312.7)
    cam.fly_move(1.0, 0.0, 0.0, 1.0)
    cam.fly_move(-1.0, 0.0, 0.0, 1.0)                    # there and back: the camera's far again
    assert cam.far_plane == pytest.approx(5312.7)


def test_a_potential_without_a_half_radius_has_no_rings():
    """d = 0 (the same density everywhere) has no half-density radius: the gizmo is its dot, not
    rings of 1 scene unit (five times a 20 cm tabletop, a speck on a 2 km town)."""
    from app.overlays import overlay_geometry
    from fogcore import FogDesign

    design = FogDesign(terms=(Point(weight=1.0, center=(0.02, 0.01, 0.0), c=1.0, d=0.0),))
    lines, points = overlay_geometry(design, 0)
    assert len(lines) == 0 and np.allclose(points[:, :3], (0.02, 0.01, 0.0))
    ringed = FogDesign(terms=(Point(weight=1.0, center=(0.0, 0.0, 0.0), c=1.0, d=1e4),))
    radii = np.linalg.norm(overlay_geometry(ringed, 0)[0][:, :3], axis=1)
    assert np.allclose(radii, 0.01)   # the half-density radius sqrt(c / d)
