"""The viewport: frames, gizmo dragging, placing a term by a click (r.pick), diagnostic views."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def _image(viewport) -> np.ndarray:
    img = viewport.grabFramebuffer().convertToFormat(viewport.grabFramebuffer().format().Format_RGB888)
    w, h = img.width(), img.height()
    data = np.frombuffer(img.constBits(), np.uint8, count=img.bytesPerLine() * h).reshape(h, img.bytesPerLine())
    return data[:, : 3 * w].reshape(h, w, 3).astype(int)


def _shown(qtbot, window):
    window.resize(1280, 800)
    with qtbot.waitExposed(window):
        window.show()
    qtbot.waitUntil(lambda: window.viewport.frames > 0, timeout=10000)
    return window.viewport


def test_viewport_draws_and_moves_a_gizmo_by_dragging(qtbot, window):
    vp = _shown(qtbot, window)
    image = _image(vp)
    assert image.std() > 1.0  # not a blank frame
    doc = window.document
    doc.select(4)  # the point potential
    w, h = vp.width(), vp.height()
    vp.camera.set_look((10, 40, 60), (10, 2, -5))
    vp.update()
    start = vp.camera.project(np.array(doc.design.terms[4].center), w, h)
    a = QPoint(int(start[0]), int(start[1]))
    b = a + QPoint(60, 0)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    for step in range(1, 7):
        qtbot.mouseMove(vp, pos=a + QPoint(10 * step, 0))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=b)
    moved = np.array(doc.design.terms[4].center)
    assert moved[0] > 10.5 and doc.undo_stack.count() == 1  # one drag, one undo step
    doc.undo_stack.undo()
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)


def test_place_a_point_by_clicking(qtbot, window):
    """The click lands on the terrain under the cursor: the renderer's depth gives the point (r.pick)."""
    window.open_scene(SCENES / "countryside.json")
    vp = _shown(qtbot, window)
    doc = window.document
    doc.select(4)
    window.inspector.editors["point"].place.click()
    assert vp._place_index == 4
    qtbot.wait(50)
    click = QPoint(vp.width() // 2, int(vp.height() * 0.7))
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)
    center = np.array(doc.design.terms[4].center)
    assert not np.allclose(center, (10, 2, -5))
    assert vp.renderer is not None and not vp.renderer_error
    fw, fh = vp.renderer.frame.size
    vp.makeCurrent()
    try:  # the renderer's own depth under the click, not the viewport's y = 0 fallback
        on_terrain = vp.renderer.pick(int(click.x() * fw / vp.width()), int(click.y() * fh / vp.height()))
    finally:
        vp.doneCurrent()
    assert on_terrain is not None and np.allclose(center, on_terrain, atol=1e-2)
    doc.undo_stack.undo()
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)


def test_camera_fly_and_frame(qtbot, window):
    vp = _shown(qtbot, window)
    vp.setFocus()
    vp.set_fly(True)
    eye = vp.camera.eye.copy()
    vp.camera.fly_move(1, 0, 0, 1.0)
    assert np.linalg.norm(vp.camera.eye - eye) == pytest.approx(vp.camera.speed)
    window.speed.setValue(50.0)
    assert vp.camera.speed == 50.0
    vp.camera.set_look((400.0, 300.0, -250.0), (300.0, 0.0, 0.0))  # looking away from the terms
    vp.frame_all()  # no scene: frames the handles (the point at (10, 2, -5)) with 10 m around them
    assert _framed(vp, np.array([0.0, -8.0, -15.0]), np.array([20.0, 12.0, 5.0]))


def _framed(vp, lo, hi) -> bool:
    """Every corner of the box lo..hi is inside the viewport, and the box is not a speck in it."""
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    w, h = vp.width(), vp.height()
    pixels = [vp.camera.project(c, w, h) for c in corners]
    if any(p is None for p in pixels):  # behind the eye
        return False
    pixels = np.array(pixels)
    inside = (pixels[:, 0] >= 0).all() and (pixels[:, 0] <= w).all() and (pixels[:, 1] >= 0).all() \
        and (pixels[:, 1] <= h).all()
    return bool(inside and max(np.ptp(pixels[:, 0]) / w, np.ptp(pixels[:, 1]) / h) > 0.3)


@pytest.mark.needs_renderer
def test_frame_frames_the_scene(qtbot, window):
    window.open_scene(SCENES / "countryside.json")
    vp = _shown(qtbot, window)
    vp.camera.set_look((0.0, 5.0, 0.0), (0.0, 5.0, -1.0))  # somewhere inside, looking at a corner
    lo, hi = (np.asarray(b, float) for b in window.view.scene.bounds)
    assert not _framed(vp, lo, hi)
    qtbot.keyClick(vp, Qt.Key_F)
    assert _framed(vp, lo, hi)


@pytest.mark.needs_renderer
def test_frame_changes_when_a_slider_moves(qtbot, window):
    window.open_scene(SCENES / "countryside.json")
    vp = _shown(qtbot, window)
    qtbot.waitUntil(lambda: vp.renderer is not None and not vp.renderer_error and vp.frames > 1, timeout=10000)
    before = _image(vp)
    assert before.std() > 1.0
    window.document.select(0)  # the constant
    slider = window.inspector.common.weight.slider
    frames = vp.frames
    slider.setSliderDown(True)
    slider.setValue(slider.maximum())
    slider.setSliderDown(False)
    qtbot.waitUntil(lambda: vp.frames > frames, timeout=5000)
    after = _image(vp)
    assert np.abs(after - before).mean() > 1.0


@pytest.mark.needs_renderer
@pytest.mark.parametrize("view", ["transmittance", "optical_depth", "density_slice", "scene"])
def test_diagnostic_views_render(qtbot, window, view):
    window.open_scene(SCENES / "countryside.json")
    vp = _shown(qtbot, window)
    final = _image(vp)
    frames = vp.frames
    window.view_combo.setCurrentIndex(window.view_combo.findData(view))
    assert window.view.settings.view == view
    qtbot.waitUntil(lambda: vp.frames > frames, timeout=5000)
    assert not vp.renderer_error
    assert np.abs(_image(vp) - final).mean() > 0.5


@pytest.mark.needs_renderer
def test_number_keys_go_to_the_scene_cameras(qtbot, window):
    window.open_scene(SCENES / "countryside.json")
    vp = _shown(qtbot, window)
    cameras = list(window.view.scene.cameras.values())
    vp.setFocus()
    vp.camera.set_look((500, 500, 500), (0, 0, 0))
    qtbot.keyClick(vp, Qt.Key_1)
    assert np.allclose(vp.camera.eye, cameras[0].eye, atol=1e-6)
    qtbot.keyClick(vp, Qt.Key_2)
    assert np.allclose(vp.camera.eye, cameras[1].eye, atol=1e-6)
    assert window.camera_combo.currentText() == list(window.view.scene.cameras)[1]  # the toolbar follows
    assert not vp.go_to_camera_index(len(cameras))  # no such camera: nothing happens


def test_controls_document_the_viewport_keys():
    from app.viewport_input import AXIS_KEYS, FLY_KEYS

    text = (Path(__file__).resolve().parents[2] / "app" / "CONTROLS.md").read_text(encoding="utf-8")
    for key in list(FLY_KEYS) + list(AXIS_KEYS):
        name = Qt.Key(key).name.removeprefix("Key_")
        assert f"`{name}`" in text, name
    for words in ("orbit", "pan", "zoom", "fly", "speed", "frame", "cameras", "select", "drag", "Esc", "place"):
        assert words.lower() in text.lower()


def test_esc_while_placing_says_so_and_places_nothing(qtbot, window):
    """Esc after "Place by clicking": the prompt to click gives way to "Placing cancelled", and a click
    then selects or orbits as usual instead of moving the term."""
    vp = _shown(qtbot, window)
    doc = window.document
    doc.select(4)
    window.inspector.editors["point"].place.click()
    assert "Click a surface" in window.statusBar().currentMessage()
    qtbot.keyClick(vp, Qt.Key_Escape)
    assert vp._place_index == -1 and window.statusBar().currentMessage() == "Placing cancelled"
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(vp.width() // 2, int(vp.height() * 0.7)))
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0) and doc.undo_stack.count() == 0


def test_a_placed_or_dragged_value_has_no_negative_zero():
    from app.viewport_input import field_value

    value = field_value((0.07612, -0.00001, -0.02109))
    assert value == (0.0761, 0.0, -0.0211) and str(value) == "(0.0761, 0.0, -0.0211)"


def test_an_undo_while_dragging_ends_the_drag(qtbot, window):
    """Ctrl+Z with the button held: the drag ends there. The moves until the release wrote the handle
    into whatever term the undo left at its place (a traceback on one without a handle, and on a removed
    term, an editor crash); now they do nothing, and the undo stays as the undo left it."""
    vp = _shown(qtbot, window)
    doc = window.document
    vp.camera.set_look((10, 40, 60), (10, 2, -5))
    doc.duplicate_term(4)   # the copy, term 5, is dragged; undoing the copy removes it mid-drag
    assert doc.selected == 5 and doc.undo_stack.count() == 1
    w, h = vp.width(), vp.height()
    start = vp.camera.project(np.array(doc.design.terms[5].center), w, h)
    a = QPoint(int(start[0]), int(start[1]))
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    qtbot.mouseMove(vp, pos=a + QPoint(20, 0))
    qtbot.mouseMove(vp, pos=a + QPoint(40, 0))
    assert doc.design.terms[5].center != (10.0, 2.0, -5.0) and doc.undo_stack.count() == 2
    window.undo_action.trigger()   # Ctrl+Z: the move so far
    window.undo_action.trigger()   # and the duplicate: term 5 is gone
    assert len(doc.design.terms) == 5 and doc.undo_stack.index() == 0
    eye = vp.camera.eye.copy()
    for step in range(3, 7):
        qtbot.mouseMove(vp, pos=a + QPoint(20 * step, 0))
    qtbot.keyClick(vp, Qt.Key_Escape)
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(120, 0))
    assert len(doc.design.terms) == 5
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)   # the term that took index 4's place is untouched
    assert np.allclose(vp.camera.eye, eye) and doc.undo_stack.index() == 0 and doc.undo_stack.count() == 2
    assert window.statusBar().currentMessage() == "Drag ended: an undo or redo changed the term"
    doc.undo_stack.redo()
    doc.undo_stack.redo()   # the move as far as it went before the undo
    assert len(doc.design.terms) == 6 and doc.design.terms[5].center != (10.0, 2.0, -5.0)


def test_a_click_to_place_after_the_term_was_undone_away_places_nothing(qtbot, window):
    """Place, then Ctrl+Z of the term's Add, then the click: index 5 held no term (and, with a term
    after it, one without a handle: a traceback that took the editor down); now a one-line message."""
    vp = _shown(qtbot, window)
    doc = window.document
    doc.duplicate_term(4)
    window.inspector.editors["point"].place.click()
    assert vp._place_index == 5
    window.undo_action.trigger()     # the selection goes back to the constant: Place mode follows it, and ends
    assert len(doc.design.terms) == 5
    assert window.statusBar().currentMessage() == "Placing ended: constant 1 has no position to place"
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(vp.width() // 2, int(vp.height() * 0.7)))
    assert len(doc.design.terms) == 5 and doc.undo_stack.index() == 0 and vp._place_index == -1
    doc.move_term(4, 0)   # the point first; undone, the constant (no handle) is term 0 again
    doc.select(0)
    window.inspector.editors["point"].place.click()
    window.undo_action.trigger()
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(vp.width() // 2, int(vp.height() * 0.7)))
    assert window.statusBar().currentMessage() == "Nothing to place: an undo or redo removed the term"
    assert doc.design.terms[0].type == "constant" and doc.undo_stack.index() == 0
