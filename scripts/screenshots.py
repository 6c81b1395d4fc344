"""Screenshots of the editor for the docs: run under Xvfb (``make screenshots``).

Writes docs/images/editor-main.png (the whole window), editor-inspector-<type>.png
(the inspector for each term type) and editor-view-<view>.png (each diagnostic view).
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from PySide6.QtGui import QSurfaceFormat  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402


def settle(app, ms=300):
    from PySide6.QtCore import QElapsedTimer

    timer = QElapsedTimer()
    timer.start()
    while timer.elapsed() < ms:
        app.processEvents()


def main(out=ROOT / "docs" / "images") -> int:
    from app.mainwindow import MainWindow
    from app.term_defaults import new_term
    from app.viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    window = MainWindow()
    window.resize(1680, 1000)
    window.open_scene(ROOT / "scenes" / "countryside.json")
    window.open_design(ROOT / "scenes" / "default.json")
    window.show()
    settle(app, 1500)
    doc = window.document
    # select the first polynomial if there is one: it shows the curve widget
    kinds = [t.type for t in doc.design.terms]
    doc.select(kinds.index("cosine") if "cosine" in kinds else 0)
    settle(app, 800)
    window.grab().save(str(out / "editor-main.png"))
    written = ["editor-main.png"]

    inspector = window.inspector.parentWidget().parentWidget()  # the scroll area
    for kind in ("constant", "cosine", "polynomial", "point", "line", "sphere", "height", "gaussian"):
        kinds = [t.type for t in doc.design.terms]
        if kind in kinds:
            doc.select(kinds.index(kind))
        else:
            doc.add_term(new_term(kind, doc))
        settle(app, 200)
        name = f"editor-inspector-{kind}.png"
        inspector.grab().save(str(out / name))
        written.append(name)
    # a two-axis polynomial shows the heat map
    editor = window.inspector.editors["polynomial"]
    kinds = [t.type for t in doc.design.terms]
    doc.select(kinds.index("polynomial"))
    settle(app, 100)
    editor.dims.setCurrentIndex(1)
    settle(app, 200)
    inspector.grab().save(str(out / "editor-inspector-polynomial-2d.png"))
    written.append("editor-inspector-polynomial-2d.png")
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    doc.select(0)
    for view in ("final", "transmittance", "optical_depth", "density_slice"):
        doc.set_view(view=view, slice_value=2.0)
        settle(app, 700)
        name = f"editor-view-{view}.png"
        window.viewport.grabFramebuffer().save(str(out / name))
        written.append(name)
    doc.set_view(view="final")
    doc.undo_stack.setClean()
    window.close()
    print("\n".join(str(out / n) for n in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
