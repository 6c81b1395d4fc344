"""The editor reads the family registry: the inspector's labels, limits and tooltips are the
fields' own; a family added to the registry alone gets an inspector editor, an Add-menu entry,
a new-term default and a gizmo, with no change to app/."""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from fogcore import FogDesign
from fogcore.families import FAMILIES, UI, Family, Field
from fogcore.terms import Term

from app.document import Document
from app.inspector import CUSTOM_EDITORS, InspectorPanel
from app.overlays import overlay_geometry
from app.term_defaults import new_term
from app.term_list import TermListPanel
from app.terminfo import handle_position


def _rows(editor):
    """(label text, widget) of each row of an editor's form."""
    form = editor.form
    out = {}
    for name, widget in editor.fields.items():
        label = form.labelForField(widget)
        out[name] = (label.text() if label is not None else "", widget)
    return out


@pytest.mark.parametrize("kind", list(FAMILIES))
def test_every_field_shows_its_label_limits_and_meaning(qtbot, document, view, kind):
    panel = InspectorPanel(document, view)
    qtbot.addWidget(panel)
    editor = panel.editors[kind]
    rows = _rows(editor)
    shown = [f for f in FAMILIES[kind].fields if f.ui is not None]
    if kind not in CUSTOM_EDITORS:
        assert {f.name for f in shown} == set(rows)  # every described field, nothing else
    for spec in shown:
        if spec.name not in rows:
            continue  # a custom editor may show a field its own way (the polynomial's direction)
        label, widget = rows[spec.name]
        assert label == spec.ui.label
        assert spec.meaning in widget.toolTip() and (spec.unit == "" or spec.unit in widget.toolTip())
        if spec.kind == "number" and spec.name != "phase":  # (phase: radians stored, degrees shown)
            assert widget.spin.maximum() == spec.ui.high
            assert widget.spin.minimum() == pytest.approx(max(spec.ui.low, 10 ** -spec.ui.decimals)
                                                          if 0 < spec.ui.low < 10 ** -spec.ui.decimals else spec.ui.low)
            assert widget.spin.suffix() == spec.ui.suffix and widget.spin.decimals() == spec.ui.decimals
            assert (widget.slider is not None) == spec.ui.slider


def test_the_common_fields_come_from_the_registry(qtbot, document, view):
    from fogcore.families import COMMON_FIELDS

    panel = InspectorPanel(document, view)
    qtbot.addWidget(panel)
    common = {f.name: f for f in COMMON_FIELDS}
    assert panel.common.weight.spin.maximum() == common["weight"].ui.high
    assert panel.common.wind.spin.maximum() == common["wind"].ui.high
    assert common["wind"].meaning in panel.common.wind.toolTip()


@dataclass(frozen=True)
class Blob(Term):
    """A family the editor has never heard of."""

    type: ClassVar[str] = "blob"
    center: tuple = (0.0, 0.0, 0.0)
    size: float = 1.0


BLOB = Family(
    type="blob", term=Blob, formula="rho = w inside a ball of radius size",
    fields=(Field("center", "vec3", "the blob's centre", "m", ui=UI("Middle")),
            Field("size", "number", "the blob's radius", "m", low=0.0, low_open=True,
                  ui=UI("Size", 0.01, 500.0, 0.1, 100.0, log=True, suffix=" m"))),
    density=lambda term, x: np.zeros(len(x)), kernel=lambda term: None, minimum=lambda term: 0.0,
    new_term=lambda centre, size: Blob(weight=0.5, center=tuple(float(v) for v in centre), size=size / 10),
    handle="center", half_radius=lambda term: term.size,
)


def test_a_family_added_to_the_registry_alone_is_editable(qtbot, monkeypatch, view):
    monkeypatch.setitem(FAMILIES, "blob", BLOB)
    term = new_term("blob")
    assert term == Blob(weight=0.5, center=(0.0, 0.0, 0.0), size=10.0)
    document = Document(FogDesign(terms=(term,)))
    panel = InspectorPanel(document, view)
    qtbot.addWidget(panel)
    editor = panel.current_editor()
    assert editor.kind == "blob" and set(_rows(editor)) == {"center", "size"}
    assert _rows(editor)["size"][0] == "Size" and editor.place is not None
    editor.fields["size"].spin.setValue(42.0)
    assert document.design.terms[0].size == 42.0
    editor.fields["center"].spins[2].setValue(3.0)
    assert document.design.terms[0].center == (0.0, 0.0, 3.0)
    assert np.allclose(handle_position(document.design.terms[0]), (0, 0, 3))
    lines, points = overlay_geometry(document.design, 0)
    radii = np.linalg.norm(lines[:, :3] - (0, 0, 3), axis=1)
    assert len(points) == 1 and np.allclose(radii, 42.0)  # rings at its half radius around its handle
    terms = TermListPanel(document, view)
    qtbot.addWidget(terms)
    assert "blob - rho = w inside a ball of radius size" in [a.text() for a in terms.add_actions.values()]
