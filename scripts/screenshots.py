"""Screenshots of the editor for the docs: run under Xvfb (``make screenshots``).

Writes docs/images/editor-main.png (the whole window, 1920x1080), editor-timeline.png, editor-inspector-<type>.png
(the inspector for each term type, cropped to its content) and editor-view-<view>.png (each
diagnostic view, the viewport alone at 1280x720). Every image is taken once the viewport has
refined its frame to full quality (no interactive preview in the docs).
"""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
# The docs show the first-run layout, not whatever this user's saved window layout is.
os.environ["FOGDESIGN_CONFIG_DIR"] = tempfile.mkdtemp(prefix="fogdesign-screenshots-")

from PySide6.QtCore import QRect  # noqa: E402
from PySide6.QtGui import QSurfaceFormat  # noqa: E402
from PySide6.QtWidgets import QApplication, QDockWidget  # noqa: E402


def settle(app, ms=300):
    from PySide6.QtCore import QElapsedTimer

    timer = QElapsedTimer()
    timer.start()
    while timer.elapsed() < ms:
        app.processEvents()


def settle_frame(app, window, ms=300):
    """Wait ``ms``, then until the viewport's last frame is the full-quality one."""
    from app.preview import IDLE_MS

    settle(app, max(ms, IDLE_MS + 100))
    vp = window.viewport
    for _ in range(100):
        if vp.refined:
            return
        settle(app, 50)


def screen_grab(window):
    """The window as the X server shows it (the GL viewport and its overlays included)."""
    from PySide6.QtGui import QGuiApplication

    return QGuiApplication.primaryScreen().grabWindow(window.winId())


def viewport_size(app, window, size):
    """Resize the window so that the viewport is ``size`` (w, h) pixels."""
    vp = window.viewport
    for _ in range(20):
        if (vp.width(), vp.height()) == tuple(size):
            return
        window.resize(window.width() + size[0] - vp.width(), window.height() + size[1] - vp.height())
        settle(app, 100)


def main(out=ROOT / "docs" / "images") -> int:
    from app.mainwindow import MainWindow
    from app.term_defaults import new_term
    from app.viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    window = MainWindow()
    window.resize(1920, 1080)
    window.open_scene(ROOT / "scenes" / "countryside.json")
    window.open_design(ROOT / "scenes" / "default.json")
    window.show()
    settle(app, 1500)
    doc = window.document
    # select the first polynomial if there is one: it shows the curve widget
    kinds = [t.type for t in doc.design.terms]
    doc.select(kinds.index("cosine") if "cosine" in kinds else 0)
    settle_frame(app, window, 800)
    # from the screen: window.grab() paints the widgets alone, and the viewport is a native GL window
    screen_grab(window).save(str(out / "editor-main.png"))
    written = ["editor-main.png"]

    inspector = window.inspector.parentWidget().parentWidget()  # the scroll area

    def grab_inspector(name):
        # the inspector's content, not the empty rest of its dock
        height = min(inspector.height(), window.inspector.sizeHint().height() + 6)
        inspector.grab(QRect(0, 0, inspector.width(), height)).save(str(out / name))
        written.append(name)
    for kind in ("constant", "cosine", "polynomial", "point", "line", "sphere", "height", "gaussian"):
        kinds = [t.type for t in doc.design.terms]
        if kind in kinds:
            doc.select(kinds.index(kind))
        else:
            doc.add_term(new_term(kind, window.view.scene))
        settle(app, 200)
        grab_inspector(f"editor-inspector-{kind}.png")
    # a two-axis polynomial shows the heat map
    editor = window.inspector.editors["polynomial"]
    kinds = [t.type for t in doc.design.terms]
    doc.select(kinds.index("polynomial"))
    settle(app, 100)
    editor.dims.setCurrentIndex(1)
    settle(app, 200)
    grab_inspector("editor-inspector-polynomial-2d.png")
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    doc.select(0)
    docks = [d for d in window.findChildren(QDockWidget) if d.isVisible()]
    for dock in docks:  # the viewport alone, at a screen's proportions
        dock.hide()
    viewport_size(app, window, (1280, 720))
    window.viewport.frame_scene()
    for view in ("final", "transmittance", "optical_depth", "density_slice"):
        window.view.set_render(view=view, slice_value=2.0)
        settle_frame(app, window, 700)
        name = f"editor-view-{view}.png"
        window.viewport.grabFramebuffer().save(str(out / name))
        written.append(name)
    window.view.set_render(view="final")
    for dock in docks:
        dock.show()
    doc.undo_stack.setClean()
    written.append(timeline_shot(app, window, out))
    window.close()
    print("\n".join(str(out / n) for n in written))
    return 0


def timeline_shot(app, window, out: Path) -> str:
    """editor-timeline.png: figure 10's wind and tracks on the bridge from its ``wind`` camera at 6 s,
    the rolling wall's key at 10 s selected (its curve under the strip), the whole window at 1728x972."""
    from fogcore.keyframes import all_keys

    window.resize(1728, 972)
    window.open_scene(ROOT / "scenes" / "bridge.json")
    window.open_design(ROOT / "scenes" / "fig10-bridge-wind.json")
    window.viewport.go_to_camera(window.view.scene.cameras["wind"])
    doc = window.document
    names = [t.name for t in doc.design.terms]
    doc.select(names.index("river mist") if "river mist" in names else 0)
    strip = window.timeline.strip
    keys = [ref for ref, t in all_keys(doc.design) if ref.kind == "track" and ref.track == 0 and abs(t - 10.0) < 1e-9]
    strip.select(keys[0] if keys else None)
    window.view.set_time(6.0)
    settle_frame(app, window, 1500)
    screen_grab(window).save(str(out / "editor-timeline.png"))
    doc.undo_stack.setClean()
    return "editor-timeline.png"


if __name__ == "__main__":
    sys.exit(main())
