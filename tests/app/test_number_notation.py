"""Every number box of the editor takes a number in the notation a user types or pastes: ``1e-4``,
``2.5E-3``, ``.5``, ``-2``. Qt's own box dropped the keys it did not expect, so a weight typed as
``1e-4`` became 14 and ``2.5e-3`` became 2.53, with no word (found driving the editor as a user)."""
from __future__ import annotations

import re

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox

from app.fields import NumberField, Vec3Field


def _type(qtbot, box, text):
    """Select the box's text, type ``text`` key by key and press Enter, as a user does."""
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box.lineEdit(), text)
    qtbot.keyClick(box.lineEdit(), Qt.Key_Return)


@pytest.mark.parametrize("typed, value", [("1e-4", 1e-4), ("2.5e-3", 2.5e-3), ("2.5E-3", 2.5e-3), (".5", 0.5),
                                          ("-2", -2.0), ("+3", 3.0), ("1e9", 10.0), ("-1e9", -10.0),
                                          ("abc", 0.25), ("1e", 0.25)])
def test_a_number_field_takes_float_notation(qtbot, typed, value):
    field = NumberField(-10.0, 10.0, 0.25, decimals=6)
    qtbot.addWidget(field)
    edits = []
    field.edited.connect(lambda v, final: edits.append(v))
    _type(qtbot, field.spin, typed)
    assert field.value() == pytest.approx(value)
    assert edits == ([] if value == 0.25 else [pytest.approx(value)])     # once, on Enter


def test_a_suffixed_box_takes_float_notation(qtbot):
    field = NumberField(0.0, 1000.0, 1.0, decimals=4, suffix=" m")
    qtbot.addWidget(field)
    _type(qtbot, field.spin, "2.5e2")
    assert field.value() == pytest.approx(250.0) and field.spin.text() == "250.0000 m"


def test_a_prefixed_position_box_takes_float_notation(qtbot):
    field = Vec3Field(-1e6, 1e6, decimals=4, stacked=True)
    qtbot.addWidget(field)
    _type(qtbot, field.spins[1], "1.5e-3")
    assert field.value() == pytest.approx((0.0, 1.5e-3, 0.0))


def test_the_inspector_weight_takes_a_tiny_weight(window, qtbot):
    """The artist's case: a point's weight typed as 1e-4 (a tabletop's fog), in the real inspector."""
    window.document.select(4)
    box = window.inspector.common.weight.spin
    _type(qtbot, box, "1e-4")
    assert window.document.design.terms[4].weight == pytest.approx(1e-4)


def test_every_number_box_of_the_window_takes_float_notation(window):
    """No plain Qt double spin box is left in the window (each would drop the 'e' again)."""
    from app.fields import NumberBox
    from PySide6.QtWidgets import QDoubleSpinBox

    plain = [box for box in window.findChildren(QDoubleSpinBox) if not isinstance(box, NumberBox)]
    assert plain == []
    assert all(isinstance(box, QAbstractSpinBox) for box in window.findChildren(NumberBox))


THOUSANDS = re.compile(r"\d,\d{3}")
"""A number written with a thousands separator (``1,304.0``)."""


def test_the_inspector_labels_write_numbers_as_the_boxes_do(window):
    """The inspector's line said 'visibility 1,304.0 m' beside the box's '1304.0 m'. The editor writes
    numbers one way, its boxes' (no thousands separator): the visibility line, the readouts (scale
    height, half density, peak) and the polynomial's cost line, for values in the thousands."""
    import fogcore
    from PySide6.QtWidgets import QLabel

    doc, common = window.document, window.inspector.common
    doc.select(0)
    doc.edit_term(0, weight=3.912 / 1304.0)
    assert common.visibility_label.text() == "visibility 1304.0 m" == "visibility " + common.visibility.spin.text()
    doc.edit_term(0, weight=3.912 / 250e3)
    assert common.visibility_label.text() == "visibility 250 km"
    control = [[0.1] * 17 for _ in range(17)]             # 2 axes of degree 16: 289 values x 17 nodes
    doc.apply(fogcore.from_dict({**fogcore.to_dict(doc.design), "terms": [
        {"type": "height", "weight": 0.01, "base": 0.0, "falloff": 1e-4},
        {"type": "gaussian", "weight": 0.01, "center": [0, 0, 0], "sigma": 5000.0},
        {"type": "point", "weight": 1e-4, "center": [0, 0, 0], "c": 1.0, "d": 1e-6},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": 40.0,
         "control": control}]}), "large numbers")
    expected = ["10000.00 m", "r = 5887.050 m", "(visibility 39120.0 m)", "about 4913 multiply-adds"]
    for index, text in enumerate(expected):
        doc.select(index)
        shown = [label.text() for label in window.inspector.findChildren(QLabel) if label.isVisibleTo(window.inspector)]
        assert any(text in line for line in shown), (text, shown)
        assert not [line for line in shown if THOUSANDS.search(line)]
