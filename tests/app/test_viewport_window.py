"""The viewport as a native GL window (app.viewport.GLSurface in a window container): input that
arrives at the GL window reaches the viewport, its shortcuts work after a click into it, the
overlays are stacked over it on screen, and a frame read outside paintGL is the frame on screen.

Events go through the window system's path here (QTest on the QWindow: QGuiApplication's delivery,
the shortcut map), not to the widget's handlers directly as in the other viewport tests.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtTest import QTest

from status_paints import record_status_paints

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.fixture
def shown(qtbot, window, show_active):
    window.open_scene(SCENES / "countryside.json")
    vp = show_active(window, (1100, 700))
    qtbot.waitUntil(lambda: vp.frames > 0 and vp.refined, timeout=20000)
    return window


def test_a_drag_on_the_gl_window_orbits_the_camera(qtbot, shown):
    vp = shown.viewport
    eye = np.array(vp.camera.camera().eye, float)
    centre = QPoint(vp.surface.width() // 2, vp.surface.height() // 2)
    QTest.mousePress(vp.surface, Qt.LeftButton, Qt.NoModifier, centre)
    for dx in range(10, 121, 10):
        QTest.mouseMove(vp.surface, centre + QPoint(dx, 0))
    QTest.mouseRelease(vp.surface, Qt.LeftButton, Qt.NoModifier, centre + QPoint(120, 0))
    moved = np.array(vp.camera.camera().eye, float)
    assert np.linalg.norm(moved - eye) > 1.0


def test_after_a_click_into_the_gl_window_the_keys_and_shortcuts_work(qtbot, shown):
    vp, player = shown.viewport, shown.timeline.player
    shown.timeline.speed.setFocus()                      # the focus somewhere else first
    QTest.mouseClick(vp.surface, Qt.LeftButton, Qt.NoModifier, QPoint(30, vp.surface.height() - 30))
    qtbot.waitUntil(vp.hasFocus, timeout=5000)             # a click focuses the viewport widget
    QTest.keyClick(shown.windowHandle(), Qt.Key_Space)       # the window's Play shortcut, as typed
    assert player.playing
    QTest.keyClick(shown.windowHandle(), Qt.Key_Space)
    assert not player.playing
    QTest.keyClick(shown.windowHandle(), Qt.Key_Tab)         # the viewport's own key: fly mode
    assert vp.camera.fly


def test_the_readout_and_the_wind_arrow_show_over_the_gl_window(qtbot, shown):
    vp = shown.viewport
    qtbot.waitUntil(lambda: vp.refined and vp.readout.text().startswith("full"), timeout=10000)
    arrow = shown.wind_overlay
    assert arrow.isVisible()                               # the sample design has wind
    qtbot.wait(200)
    screen = QGuiApplication.primaryScreen().grabWindow(vp.winId()).toImage()
    frame = vp.read_frame()

    def rgb(colour):
        return colour.red(), colour.green(), colour.blue()

    label = vp.readout.geometry()
    at = (label.x() + 2, label.y() + label.height() // 2)      # the label's padding
    assert rgb(screen.pixelColor(*at)) == (0x2e, 0x32, 0x38)
    assert tuple(int(v) for v in frame[at[1], at[0], :3]) != (0x2e, 0x32, 0x38)   # under it: the fog
    corner = arrow.geometry()
    at = (corner.x() + 2, corner.y() + 2)                      # the arrow's square
    assert rgb(screen.pixelColor(*at)) == (48, 52, 58)
    assert tuple(int(v) for v in frame[at[1], at[0], :3]) != (48, 52, 58)


def test_a_frame_read_outside_paintgl_is_the_frame_painted(qtbot, shown):
    vp = shown.viewport
    painted = []
    vp.frame_rendered.connect(lambda _ms: painted.append(vp.read_frame()))   # inside paintGL
    shown.view.set_time(0.5)
    qtbot.waitUntil(lambda: bool(painted) and vp.refined, timeout=10000)
    qtbot.wait(100)
    frames = vp.frames
    vp.makeCurrent()                     # what a swap may leave in the back buffer: anything
    vp.painter.framebuffer(vp.defaultFramebufferObject(), vp.frame_size()).use()
    vp.ctx.clear(1.0, 0.0, 1.0, 1.0)
    vp.doneCurrent()
    outside = vp.read_frame()            # so the frame is drawn again, and not counted
    assert vp.frames == frames
    assert np.array_equal(outside, painted[-1])
    image = vp.grabFramebuffer()
    assert (image.width(), image.height()) == vp.frame_size()



def test_a_design_dropped_on_the_gl_window_opens(qtbot, shown):
    """A file dragged from a file manager over the viewport reaches the main window (which opens
    it): the drag events the window system gives the GL window go the widgets' way."""
    from PySide6.QtCore import QMimeData, QPointF, QUrl
    from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
    from PySide6.QtWidgets import QApplication

    vp = shown.viewport
    design = SCENES / "fig7-polynomials.json"
    data = QMimeData()
    data.setUrls([QUrl.fromLocalFile(str(design))])
    at = QPointF(vp.surface.width() / 2, vp.surface.height() / 2)
    enter = QDragEnterEvent(at, Qt.CopyAction, data, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(vp.surface, enter)
    assert enter.isAccepted()
    move = QDragMoveEvent(at, Qt.CopyAction, data, Qt.LeftButton, Qt.NoModifier)   # as the platform does
    QApplication.sendEvent(vp.surface, move)
    assert move.isAccepted()                        # the window system drops only on an accepted move
    drop = QDropEvent(at, Qt.CopyAction, data, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(vp.surface, drop)
    assert shown.document.path == str(design)


def test_export_viewport_image_writes_the_fog_without_the_gizmos(qtbot, shown, tmp_path, monkeypatch):
    """File > Export Viewport Image: the renderer's own full-quality frame of the view (an offscreen
    FogRenderer on its own context gives the same pixels), without the rings and handles of the
    selected term that the screen shows; a failed write leaves the earlier file."""
    from PIL import Image
    from PySide6.QtWidgets import QFileDialog

    window, vp = shown, shown.viewport
    assert window.open_design(SCENES / "fig8-point-potentials.json")
    window.document.select(1)                              # a point potential: its gizmo is drawn
    qtbot.waitUntil(lambda: vp.refined and vp.readout.text().startswith("full"), timeout=20000)
    screen = vp.read_frame()[..., :3]
    (tmp_path / "export").mkdir()
    out = tmp_path / "export" / "view.png"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(out), "PNG images (*.png)"))
    window.export_image()
    exported = np.asarray(Image.open(out).convert("RGB"))

    truth = _offscreen_frame(tmp_path, window.document.design, window.view.scene.source, vp.camera.camera(),
                             vp.frame_size(), window.view.settings, window.view.t)
    assert exported.shape == truth.shape == screen.shape
    assert np.abs(exported.astype(int) - truth).max() <= 1
    assert np.count_nonzero(np.any(screen != exported, axis=-1)) > 200     # the screen has the gizmos

    errors = []
    monkeypatch.setattr(window, "show_error", lambda title, text: errors.append(text))
    monkeypatch.setattr("fogcore.render.recording.os.replace", _failing_replace)
    window.export_image()
    assert len(errors) == 1 and str(out) in errors[0]
    assert np.array_equal(np.asarray(Image.open(out).convert("RGB")), exported)
    assert sorted(p.name for p in out.parent.iterdir()) == ["view.png"]   # no temporary left


def _failing_replace(src, dst):
    raise OSError(28, "No space left on device")


_OFFSCREEN = """
import json, sys
import numpy as np
import fogcore
from fogcore.render import FogRenderer, RenderSettings, create_context
from fogcore.scene import Camera, load_scene
a = json.loads(sys.argv[1])
ctx = create_context()
renderer = FogRenderer(ctx)
renderer.set_scene(load_scene(a["scene"]))
renderer.set_design(fogcore.load(a["design"]))
renderer.render(Camera(**a["camera"]), tuple(a["size"]), RenderSettings(**a["settings"]), t=a["t"])
np.save(a["out"], renderer.read_image())
"""


def _offscreen_frame(tmp_path, design, scene_path, camera, size, settings, t) -> np.ndarray:
    """The frame a FogRenderer of its own (another process: a second GL context in the editor's process
    is not what is tested) draws of ``design`` on the scene at ``scene_path``."""
    import dataclasses
    import json
    import subprocess
    import sys

    import fogcore

    fogcore.save(design, tmp_path / "design.json")
    cam = {f.name: (np.asarray(getattr(camera, f.name)).tolist() if f.name in ("eye", "target", "up")
                    else getattr(camera, f.name)) for f in dataclasses.fields(camera)}
    args = {"scene": str(scene_path), "design": str(tmp_path / "design.json"), "camera": cam, "size": list(size),
            "settings": {k: (list(v) if isinstance(v, tuple) else v) for k, v in dataclasses.asdict(settings).items()},
            "t": float(t), "out": str(tmp_path / "truth.npy")}
    run = subprocess.run([sys.executable, "-c", _OFFSCREEN, json.dumps(args)], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    return np.load(tmp_path / "truth.npy")


def test_a_slow_full_frame_is_announced_on_the_status_bar_before_it_blocks(qtbot, shown):
    """After a slider release the full frame (about 1 s of 10 terms on llvmpipe) froze the editor
    without a word. When the last full frame was slow, "Rendering full quality..." is on the status
    bar, painted, before the frame starts; its time follows it."""
    from app.preview_scheduler import SLOW_FULL_MS
    from app.viewport import RENDERING_FULL

    vp, bar, doc = shown.viewport, shown.statusBar(), shown.document
    painted, at_frame = record_status_paints(bar), []
    vp.frame_rendered.connect(lambda _ms: at_frame.append((vp.last_quality, list(painted))))
    vp.scheduler.full_ms = SLOW_FULL_MS * 3                     # the last full frame took 0.9 s
    doc.edit_term(0, weight=0.006, merge=(0, "weight"))        # a slider drag: a preview
    qtbot.waitUntil(lambda: vp.last_quality == "preview", timeout=10000)
    doc.end_merge()                                             # released: the full frame comes
    assert bar.currentMessage() == RENDERING_FULL and painted[-1] == RENDERING_FULL
    qtbot.waitUntil(lambda: vp.refined, timeout=20000)
    full = [seen for quality, seen in at_frame if quality == "full"]
    assert full and RENDERING_FULL in full[0]                   # on screen before the frame was drawn
    assert bar.currentMessage().startswith("Full quality in ")
    vp.scheduler.full_ms = SLOW_FULL_MS / 3                     # a fast full frame: no word
    doc.edit_term(0, weight=0.007, merge=(0, "weight"))
    qtbot.waitUntil(lambda: vp.last_quality == "preview", timeout=10000)
    bar.clearMessage()
    doc.end_merge()
    assert bar.currentMessage() == ""
