"""A graphics artist's first hour in the editor, second pass: Place mode and the selection, a slow
full-quality frame after a typed value, a preset design and a scene opened after it."""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPoint, Qt

from fogcore.terms import Sphere


def test_place_mode_places_the_term_selected_now_and_ends_on_one_without_a_position(qtbot, window):
    """Place pressed on one term, another selected in the term list: the click still placed the first
    one, which the list and the inspector no longer showed. Place mode follows the selection, as a
    Blender or Maya tool acts on what is selected; a term with nothing to place ends it."""
    doc, vp = window.document, window.viewport
    doc.add_term(Sphere(weight=0.05, center=(0.0, 1.0, 0.0), radius=2.0))        # term 5, selected
    window.show()
    qtbot.waitExposed(window)
    doc.select(4)
    window.inspector.editors["point"].place.click()                             # Place the point...
    doc.select(5)                                                                # ...then the sphere chosen
    assert "sphere 6" in window.statusBar().currentMessage()
    sphere, point = doc.design.terms[5].center, doc.design.terms[4].center
    click = QPoint(vp.width() // 3, int(vp.height() * 0.8))
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)
    assert doc.design.terms[4].center == point                                   # the point untouched
    assert doc.design.terms[5].center != sphere
    assert np.allclose(doc.design.terms[5].center, vp.pick(click.x(), click.y()), atol=1e-3)
    assert window.statusBar().currentMessage().startswith("Placed sphere 6 at")
    window.inspector.editors["sphere"].place.click()
    doc.select(0)                                                                # the constant: no position
    assert window.statusBar().currentMessage() == "Placing ended: constant 1 has no position to place"
    before = doc.design
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)                               # an orbit click, no place
    assert doc.design is before and vp._place_index == -1
