"""Interactive previews and refinement, one frame per change, gizmo depth and axis constraints.

No test asserts a timing: frames are counted and their quality ("preview" / "full")
and pixels compared; waits only bound how long a condition may take to come true.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from app import overlays
from app.preview import IDLE_MS, PreviewScale, preview_settings, preview_size

SCENES = Path(__file__).resolve().parents[2] / "scenes"


needs_renderer = pytest.mark.needs_renderer


class Frames:
    """Every frame the viewport paints: its quality and its pixels (read inside paintGL)."""

    def __init__(self, vp, pixels=True):
        self.vp = vp
        self.pixels = pixels
        self.qualities, self.images = [], []
        vp.frame_rendered.connect(self._on_frame)

    def _on_frame(self, _ms):
        self.qualities.append(self.vp.last_quality)
        self.images.append(self.vp.read_frame() if self.pixels else None)

    def clear(self):
        self.qualities.clear()
        self.images.clear()


def _shown(qtbot, window, scene=True):
    if scene:
        window.open_scene(SCENES / "countryside.json")
    window.resize(1100, 700)
    window.show()
    qtbot.waitExposed(window)
    vp = window.viewport
    qtbot.waitUntil(lambda: vp.frames > 0 and vp.last_quality == "full", timeout=10000)
    if scene:
        assert vp.renderer is not None and not vp.renderer_error
    return vp


# --- the policy, no GL --------------------------------------------------------------


def test_preview_is_a_quarter_of_the_pixels_and_of_the_fog_texels():
    from fogcore.render import RenderSettings

    assert preview_size((1280, 720)) == (640, 360)
    assert preview_size((1281, 1)) == (641, 1)
    s = RenderSettings(fog_size=(512, 256))
    assert preview_settings(s).fog_size == (256, 128)
    assert preview_settings(s).method == s.method and preview_settings(s).view == s.view
    full = RenderSettings(fog_size="full")
    assert preview_settings(full) is full  # follows the (smaller) preview image already


def test_the_preview_gets_coarser_while_it_is_slow_and_finer_when_it_is_fast():
    scale = PreviewScale(budget_ms=10)
    assert scale.value == 2
    assert [scale.update(ms) for ms in (16, 14, 30, 30, 30)] == [3, 3, 4, 4, 4]  # over 15 ms: coarser, to 4
    assert [scale.update(ms) for ms in (9, 6, 4, 4, 4)] == [4, 4, 3, 2, 2]       # under 5 ms: finer, to 2


def test_document_reports_continuous_edits(document, qtbot):
    finished = []
    document.edit_finished.connect(lambda: finished.append(True))
    document.edit_term(0, merge=(0, "weight"), weight=0.1)
    assert document.merging
    document.edit_term(0, merge=(0, "weight"), weight=0.2)
    document.end_merge()
    assert not document.merging and finished == [True]
    document.end_merge()
    assert finished == [True]  # nothing was open
    document.edit_term(0, weight=0.3)
    assert not document.merging


def test_constraint_guides_are_axis_coloured_lines():
    import fogcore

    design = fogcore.loads('{"format": "fogdesign", "version": 1, "max_distance": 100, "terms": '
                           '[{"type": "point", "weight": 1, "center": [1, 2, 3], "c": 1, "d": 1}]}')
    plain, _points = overlays.overlay_geometry(design, 0)
    lines, points = overlays.overlay_geometry(design, 0, constraint=(np.array([1.0, 2, 3]), (1,)))
    assert len(points) == 1 and len(lines) == len(plain) + 2
    guide = lines[-2:]
    assert np.allclose(guide[:, 3:], overlays.AXIS_COLORS[1])
    assert np.allclose(guide[:, [0, 2]], [[1, 3], [1, 3]]) and guide[0, 1] < 2 < guide[1, 1]


# --- previews and the refined frame -------------------------------------------------


@needs_renderer
def test_slider_drag_previews_and_the_release_renders_exactly_the_full_frame(qtbot, window):
    vp = _shown(qtbot, window)
    frames = Frames(vp)
    window.document.select(0)
    slider = window.inspector.common.weight.slider
    slider.setSliderDown(True)
    slider.setValue(slider.value() + 150)
    qtbot.waitUntil(lambda: "preview" in frames.qualities, timeout=5000)
    assert vp.renderer.frame.size == preview_size(vp.frame_size(), vp.timings["scale"])
    assert vp.timings["scale"] >= 2
    assert "preview" in vp.readout.text()
    preview = frames.images[frames.qualities.index("preview")]
    frames.clear()
    slider.setSliderDown(False)  # ends the edit: the full frame at once, no idle wait needed
    qtbot.waitUntil(lambda: "full" in frames.qualities, timeout=5000)
    assert frames.qualities[0] == "full"
    refined = frames.images[0]
    assert vp.renderer.frame.size == vp.frame_size()
    qtbot.waitUntil(lambda: vp.readout.text().startswith("full"), timeout=5000)
    assert window.document.undo_stack.count() == 1

    # the same state with previews switched off, drawn afresh (not the kept image): the very same pixels
    frames.clear()
    vp.reuse_scene = False
    window.view.set_progressive(False)
    qtbot.waitUntil(lambda: bool(frames.qualities), timeout=5000)
    assert frames.qualities == ["full"]
    assert np.array_equal(frames.images[0], refined)
    assert np.abs(preview.astype(int) - refined.astype(int)).max() > 0  # the preview was coarser
    assert (refined[..., 3] == 255).all()  # opaque: a compositing window manager would blend with alpha


@needs_renderer
def test_a_slider_held_still_is_refined_after_the_idle_time(qtbot, window):
    vp = _shown(qtbot, window)
    frames = Frames(vp, pixels=False)
    window.document.select(0)
    slider = window.inspector.common.weight.slider
    slider.setSliderDown(True)
    slider.setValue(slider.value() - 150)
    qtbot.waitUntil(lambda: "full" in frames.qualities, timeout=IDLE_MS + 10000)
    assert frames.qualities[0] == "preview" and frames.qualities[-1] == "full"
    assert slider.isSliderDown() and window.document.merging
    slider.setSliderDown(False)


@needs_renderer
def test_previews_can_be_switched_off_in_the_rendering_settings(qtbot, window):
    vp = _shown(qtbot, window)
    box = window.global_panel.progressive
    assert box.isChecked()
    box.setChecked(False)
    assert window.view.progressive is False
    frames = Frames(vp, pixels=False)
    window.document.select(0)
    slider = window.inspector.common.weight.slider
    slider.setSliderDown(True)
    for v in (100, 200, 300):  # the slider starts at 500
        slider.setValue(v)
        qtbot.waitUntil(lambda n=len(frames.qualities): len(frames.qualities) > n, timeout=5000)
    slider.setSliderDown(False)
    assert set(frames.qualities) == {"full"}


@needs_renderer
def test_one_frame_and_one_set_design_per_change(qtbot, window, monkeypatch):
    vp = _shown(qtbot, window)
    qtbot.wait(IDLE_MS * 2)
    calls = []
    original = vp.renderer.set_design
    monkeypatch.setattr(vp.renderer, "set_design", lambda d: calls.append(d) or original(d))
    frames = Frames(vp, pixels=False)
    doc = window.document
    for w in (0.001, 0.002, 0.003):  # three edits in one event-loop turn
        doc.edit_term(0, weight=w)
    qtbot.waitUntil(lambda: bool(frames.qualities), timeout=5000)
    qtbot.wait(IDLE_MS * 2)
    assert frames.qualities == ["full"]  # not continuous: no preview, and one frame for the three
    assert len(calls) == 1 and calls[0] is doc.design


@needs_renderer
def test_orbiting_previews_without_new_design_or_gizmo_geometry(qtbot, window, monkeypatch):
    vp = _shown(qtbot, window)
    qtbot.wait(IDLE_MS * 2)
    calls = []
    monkeypatch.setattr(vp.renderer, "set_design", lambda d: calls.append(d))
    builds = vp.overlays.builds
    frames = Frames(vp, pixels=False)
    a = QPoint(40, vp.height() - 40)  # no handle there
    assert vp.handle_at(a.x(), a.y()) < 0
    eye = vp.camera.eye.copy()
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    for step in range(1, 5):
        qtbot.mouseMove(vp, pos=a + QPoint(8 * step, 0))
        qtbot.waitUntil(lambda n=step: len(frames.qualities) >= n, timeout=5000)
    assert not np.allclose(vp.camera.eye, eye)
    assert "preview" in frames.qualities
    frames.clear()
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(32, 0))
    qtbot.waitUntil(lambda: "full" in frames.qualities, timeout=5000)
    assert calls == [] and vp.overlays.builds == builds


@needs_renderer
def test_a_selection_redraws_the_gizmos_over_the_kept_fog_and_a_design_edit_renders_it(qtbot, window,
                                                                                    monkeypatch):
    """Clicking another term drew the whole fog frame again (about 1 s on llvmpipe) though only the
    gizmos' selection colour changed. The gizmos are drawn over the last frame's fog image, kept:
    no call to the renderer, no slow frame announced, and the pixels those of a frame drawn afresh;
    a weight change (the design) still renders the fog, once."""
    from app.viewport import RENDERING_FULL

    vp = _shown(qtbot, window)
    doc = window.document
    vp.camera.set_look((10, 30, 50), (10, 2, -5))      # the point term's handle in view
    vp.request_frame()
    qtbot.wait(IDLE_MS * 2)
    qtbot.waitUntil(lambda: vp.last_quality == "full", timeout=10000)
    renders = []
    original = vp.renderer.render
    monkeypatch.setattr(vp.renderer, "render", lambda *a, **k: renders.append(k) or original(*a, **k))
    messages = []
    vp.status_message.connect(messages.append)
    vp.scheduler.full_ms = 1000.0                       # full frames are slow (as on llvmpipe): announced
    frames = Frames(vp)
    ratio = vp.devicePixelRatioF()
    xy = np.asarray(vp.camera.project(np.array(doc.design.terms[4].center), vp.width(), vp.height())[:2]) * ratio

    def next_frame(action):
        frames.clear()
        action()
        qtbot.waitUntil(lambda: bool(frames.qualities), timeout=10000)
        qtbot.wait(50)
        return frames.images[-1]

    assert doc.selected == 0
    before = next_frame(vp.request_frame)
    assert renders == []                                # nothing changed: the kept fog image too
    selected = next_frame(lambda: window.term_list.list.setCurrentRow(4))     # the point term
    assert doc.selected == 4 and renders == [] and messages == []
    assert vp.last_quality == "full" and frames.qualities == ["full"]
    assert np.abs(_pixel(selected, xy) - _pixel(before, xy)).max() > 30   # its handle in the selection colour

    edited = next_frame(lambda: doc.edit_term(0, weight=0.02))             # the design: the fog again
    assert len(renders) == 1 and messages == [RENDERING_FULL] and frames.qualities == ["full"]
    assert np.abs(edited.astype(int) - selected.astype(int)).max() > 0
    renders.clear()
    deselected = next_frame(lambda: window.term_list.list.setCurrentRow(0))
    assert renders == [] and np.abs(_pixel(deselected, xy) - _pixel(edited, xy)).max() > 30
    vp.reuse_scene = False                              # nothing kept: the fog drawn again, the same pixels
    fresh = next_frame(vp.request_frame)
    assert len(renders) == 1 and np.array_equal(fresh, deselected)


def test_the_kept_fog_image_is_whole_after_a_frame_into_a_stale_window_buffer(qtbot, window, monkeypatch):
    """In the first frame after a resize the window's back buffer can still have its old size (the
    window system resizes it later): the kept image was copied from it, so every later frame of that
    key (a selection, a hover) showed a black band where the buffer had been short (12 px at the
    right of the README's timeline screenshot). The image is drawn into a texture of its own and
    copied to the window, so a frame drawn into a short buffer leaves the kept image whole."""
    vp = _shown(qtbot, window)
    doc = window.document
    painter = vp.painter
    real = painter.framebuffer
    stale = []

    def short_buffer(glo, size):        # the window's buffer 12 px narrower than the frame, this once
        if not stale:
            ctx = painter.ctx
            stale.append(ctx.framebuffer([ctx.texture((size[0] - 12, size[1]), 4)]))
        return stale[0]

    frames = Frames(vp, pixels=False)
    monkeypatch.setattr(painter, "framebuffer", short_buffer)
    doc.edit_term(0, weight=0.02)                      # the design: a full fog frame, into the short buffer
    qtbot.waitUntil(lambda: "full" in frames.qualities, timeout=10000)
    monkeypatch.setattr(painter, "framebuffer", real)
    window.term_list.list.setCurrentRow(4)             # a kept frame: no fog pass
    qtbot.wait(IDLE_MS)
    kept = vp.read_frame()
    assert painter.fog_kept
    vp.reuse_scene = False                             # nothing kept: the same frame drawn afresh
    fresh = vp.read_frame()
    assert not painter.fog_kept
    assert np.array_equal(kept, fresh), np.argwhere(np.any(kept != fresh, axis=-1))[[0, -1]]


# --- gizmos: depth, alpha, constraints ------------------------------------------------


def _pixel(image, xy):
    x, y = int(round(xy[0])), int(round(xy[1]))
    return image[y - 1:y + 2, x - 1:x + 2, :3].astype(int).mean(axis=(0, 1))


@needs_renderer
def test_gizmos_behind_the_terrain_are_dimmed_not_hidden(qtbot, window, monkeypatch):
    vp = _shown(qtbot, window)
    doc = window.document
    vp.camera.set_look((0, 40, 120), (0, 0, 0))
    doc.select(4)  # the point potential: its handle is drawn in the selection colour
    ratio = vp.devicePixelRatioF()
    default = overlays.HIDDEN_ALPHA

    def handle_pixels(center):
        doc.edit_term(4, center=center)
        qtbot.wait(IDLE_MS * 2)
        images = {}
        for alpha in (0.0, default, 1.0):
            monkeypatch.setattr(overlays, "HIDDEN_ALPHA", alpha)
            frames = Frames(vp)
            vp.request_frame()
            qtbot.waitUntil(lambda f=frames: bool(f.qualities), timeout=5000)
            xy = vp.camera.project(np.array(center), vp.width(), vp.height())
            images[alpha] = _pixel(frames.images[0], (xy[0] * ratio, xy[1] * ratio))
        monkeypatch.setattr(overlays, "HIDDEN_ALPHA", default)
        return images

    buried = handle_pixels((0.0, -60.0, 0.0))   # under the ground: the terrain is in front
    hidden, dimmed, undimmed = buried[0.0], buried[default], buried[1.0]
    assert np.abs(dimmed - undimmed).max() > 20  # the terrain in front dims it
    assert np.abs(dimmed - hidden).max() > 5     # and it is still there
    airborne = handle_pixels((0.0, 36.0, 90.0))  # 30 m from the eye, in the open: nothing in front
    assert np.abs(airborne[0.0] - airborne[1.0]).max() < 1


def test_frames_stay_opaque_where_gizmos_blend(qtbot, window):
    vp = _shown(qtbot, window, scene=False)  # the ground grid and the point gizmo, any renderer
    frames = Frames(vp)
    vp.request_frame()
    qtbot.waitUntil(lambda: bool(frames.images), timeout=5000)
    assert (frames.images[0][..., 3] == 255).all()


def _drag_setup(qtbot, window):
    vp = _shown(qtbot, window, scene=False)
    doc = window.document
    doc.select(4)  # the point at (10, 2, -5)
    vp.camera.set_look((10, 40, 60), (10, 2, -5))
    vp.request_frame()
    start = vp.camera.project(np.array(doc.design.terms[4].center), vp.width(), vp.height())
    return vp, doc, QPoint(int(start[0]), int(start[1]))


def test_axis_keys_hold_a_drag_to_an_axis_or_a_plane(qtbot, window):
    vp, doc, a = _drag_setup(qtbot, window)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    qtbot.keyClick(vp, Qt.Key_Y)
    assert vp.constraint_axes() == (1,) and "along y" in vp.readout.text()
    for step in range(1, 5):
        qtbot.mouseMove(vp, pos=a + QPoint(15 * step, -10 * step))
    x, y, z = doc.design.terms[4].center
    assert (x, z) == (10.0, -5.0) and y > 2.5  # only up, though the mouse went right too
    qtbot.keyClick(vp, Qt.Key_Y, Qt.ShiftModifier)  # the plane across y: the ground's
    assert vp.constraint_axes() == (0, 2) and "in xz" in vp.readout.text()
    qtbot.mouseMove(vp, pos=a + QPoint(80, -40))
    x2, y2, z2 = doc.design.terms[4].center
    assert y2 == 2.0 and (x2, z2) != (10.0, -5.0)  # a constraint holds the whole move from the start
    qtbot.keyClick(vp, Qt.Key_Y, Qt.ShiftModifier)  # the same key again: free
    assert vp.constraint_axes() == ()
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(80, -40))
    assert doc.undo_stack.count() == 1 and vp.constraint_axes() == ()
    doc.undo_stack.undo()
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)


def test_ctrl_drag_keeps_to_the_main_axis_and_shows_it(qtbot, window):
    vp, doc, a = _drag_setup(qtbot, window)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    qtbot.keyPress(vp, Qt.Key_Control)
    vp._drag_to(a.x() + 50, a.y() + 4, True, False)  # QTest.mouseMove carries no modifiers
    axes = vp.constraint_axes()
    assert axes == (0,)
    x, y, z = doc.design.terms[4].center
    assert x > 10.5 and (y, z) == (2.0, -5.0)
    assert vp.constraint() is not None
    qtbot.mouseRelease(vp, Qt.LeftButton, Qt.ControlModifier, a + QPoint(50, 4))
    assert doc.undo_stack.count() == 1 and vp.constraint() is None


def test_escape_cancels_a_drag_without_an_undo_step(qtbot, window):
    vp, doc, a = _drag_setup(qtbot, window)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    qtbot.mouseMove(vp, pos=a + QPoint(40, 0))
    assert doc.design.terms[4].center != (10.0, 2.0, -5.0)
    qtbot.keyClick(vp, Qt.Key_Escape)
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(40, 0))
    assert doc.design.terms[4].center == (10.0, 2.0, -5.0)
    assert not doc.undo_stack.canUndo()


def test_a_weight_edit_repaints_only_the_inspector(qtbot, window):
    """Panels refreshed on every design change leave the widgets whose value did not change alone."""
    from PySide6.QtCore import QEvent, QObject
    from PySide6.QtWidgets import QApplication

    _shown(qtbot, window, scene=False)
    qtbot.wait(IDLE_MS)

    class Paints(QObject):
        def __init__(self):
            super().__init__()
            self.widgets = []

        def eventFilter(self, obj, event):  # noqa: N802
            if event.type() == QEvent.Paint:
                self.widgets.append(obj)
            return False

    paints = Paints()
    QApplication.instance().installEventFilter(paints)
    try:
        window.document.select(0)
        slider = window.inspector.common.weight.slider
        slider.setSliderDown(True)
        slider.setValue(slider.value() + 100)
        slider.setSliderDown(False)
        qtbot.wait(100)
    finally:
        QApplication.instance().removeEventFilter(paints)
    panel = window.global_panel
    repainted = [w for w in paints.widgets if w is panel or panel.isAncestorOf(w)]
    assert repainted == []
    assert any(window.inspector.isAncestorOf(w) for w in paints.widgets)


# --- the scene pass is kept while only the fog changes ------------------------------------


@needs_renderer
def test_fog_edits_keep_the_scene_pass_and_camera_moves_redraw_it(qtbot, window):
    vp = _shown(qtbot, window)
    qtbot.wait(IDLE_MS * 2)
    doc = window.document
    renderer = vp.renderer
    assert vp.reuse_scene
    frames = Frames(vp)

    def next_frame(action):
        frames.clear()
        passes = renderer.scene_passes
        action()
        qtbot.waitUntil(lambda: bool(frames.qualities), timeout=5000)
        return frames.qualities[0], frames.images[0], renderer.scene_passes - passes

    # a design edit (not continuous: one full frame): the scene pass is kept, the pixels are a fresh frame's
    quality, kept, drawn = next_frame(lambda: doc.edit_term(0, weight=0.02))
    assert quality == "full" and drawn == 0 and vp.last_scene_reused
    vp.reuse_scene = False
    quality, fresh, drawn = next_frame(vp.request_frame)
    assert quality == "full" and drawn == 1 and not vp.last_scene_reused
    assert np.array_equal(kept, fresh)
    vp.reuse_scene = True

    # the camera moves: drawn again; then still: kept
    quality, moved, drawn = next_frame(lambda: (vp.camera.orbit(12, 0), vp.request_frame()))
    assert drawn == 1 and not vp.last_scene_reused and not np.array_equal(moved, fresh)
    quality, _image, drawn = next_frame(lambda: doc.edit_term(0, weight=0.03))
    assert quality == "full" and drawn == 0

    # a slider drag: previews keep their own scene pass, and the refined frame keeps the full one's
    doc.select(0)
    slider = window.inspector.common.weight.slider
    slider.setSliderDown(True)
    kept_previews = []
    for step in range(4):
        frames.clear()
        slider.setValue(int(slider.maximum() * (0.3 + 0.05 * step)))
        qtbot.waitUntil(lambda: bool(frames.qualities), timeout=5000)
        if frames.qualities[0] == "preview":
            kept_previews.append(vp.last_scene_reused)
    # the first preview at a scale draws its pass; the next ones at that scale keep it
    assert len(kept_previews) >= 2 and any(kept_previews[1:])
    quality, _image, drawn = next_frame(lambda: slider.setSliderDown(False))
    assert quality == "full" and drawn == 0 and vp.last_scene_reused


@needs_renderer
def test_the_adaptive_method_draws_the_pixel_methods_image_in_the_viewport(qtbot, window):
    """Fog settings > Method > adaptive: the viewport shows the pixel method's image (within the
    8-bit rounding of values 1/255 apart)."""
    vp = _shown(qtbot, window)
    frames = Frames(vp)
    combo = window.global_panel.method

    def full_frame_with(method):
        frames.clear()
        combo.setCurrentIndex(combo.findData(method))
        assert window.view.settings.method == method
        qtbot.waitUntil(lambda: "full" in frames.qualities, timeout=10000)
        return frames.images[frames.qualities.index("full")]

    pixel = full_frame_with("pixel")
    adaptive = full_frame_with("adaptive")
    texture = full_frame_with("texture")
    assert np.abs(adaptive.astype(int) - pixel.astype(int)).max() <= 2
    assert np.abs(texture.astype(int) - pixel.astype(int)).max() > 2   # the check can tell methods apart
