"""Regressions found by driving the editor as an artist would (QA pass)."""
from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

import fogcore
from fogcore import Line, Point

from app.term_defaults import new_term


def _design_with(*terms):
    return fogcore.FogDesign(name="qa", terms=tuple(terms))


def test_inspector_editor_never_wider_than_its_box(qtbot):
    """Switching between editors of different widths left the stack at the widest one's width
    (adjustSize), so the line editor's fields ran past the inspector's right edge, clipped."""
    from app.document import Document
    from app.mainwindow import MainWindow

    design = _design_with(fogcore.Constant(weight=0.01),
                          Line(weight=0.02, point=(30.469, 1.05, -100.0), direction=(0, 0, 1), c=1, d=0.02),
                          Point(weight=0.02, center=(-45.4, 7.2, 47.4), c=1, d=0.05))
    w = MainWindow(Document(design))
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    inspector = w.inspector
    for index in (0, 1, 2, 1, 0, 1):
        w.document.select(index)
        qtbot.wait(30)
        inner = inspector.details.contentsRect().width()
        assert inspector.stack.width() <= inner, (index, inspector.stack.width(), inner)
        assert inspector.stack.geometry().right() <= inspector.details.width()
    # and the box still fits the shown editor's height, not the tallest editor's
    w.document.select(0)
    qtbot.wait(30)
    assert inspector.stack.height() < inspector.editors["line"].sizeHint().height()

