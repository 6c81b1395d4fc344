"""The inspector: the selected term's fields, one small editor per term type.

Every term shows name, weight (with the meteorological visibility 3.912/K beside
it and a field that sets the weight from a visibility) and wind factor; the
type's own editor is below.
"""
from __future__ import annotations

import math

from PySide6.QtWidgets import (QCheckBox, QFormLayout, QGroupBox, QLabel, QLineEdit, QPushButton,
                               QStackedWidget, QVBoxLayout, QWidget)

from .document import term_label
from .fields import DocumentPanel, NumberField, Vec3Field, set_text, set_title, show_optional
from .term_defaults import scene_extent
from .terminfo import VISIBILITY, half_radius, visibility_text


class TermEditor(QWidget):
    """Base of the per-type editors: ``show_term`` fills the fields, ``commit`` pushes a command."""

    kind = ""

    def __init__(self, document, parent=None):
        super().__init__(parent)
        self.document = document
        self.index = -1
        self.form = QFormLayout(self)
        self.form.setContentsMargins(0, 0, 0, 0)

    def show_term(self, index: int, term) -> None:
        self.index = index

    def commit(self, key: str, final: bool, text: str | None = None, **fields) -> None:
        if self.index < 0:
            return
        self.document.edit_term(self.index, text, merge=(self.index, key), **fields)
        if final:
            self.document.end_merge()

    def number(self, label, key, low, high, **kw) -> NumberField:
        field = NumberField(low, high, **kw)
        field.edited.connect(lambda v, f: self.commit(key, f, **{key: v}))
        self.form.addRow(label, field)
        return field

    def vector(self, label, key, normalise=False, **kw) -> Vec3Field:
        field = Vec3Field(**kw)

        def edited(v, f):
            if normalise:
                n = math.sqrt(sum(x * x for x in v))
                if n == 0:
                    field.set_value(getattr(self.document.design.terms[self.index], key))
                    return
                v = tuple(x / n for x in v)
            self.commit(key, f, **{key: v})
        field.edited.connect(edited)
        self.form.addRow(label, field)
        return field


class ConstantEditor(TermEditor):
    kind = "constant"

    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        self.form.addRow(QLabel("The same extinction everywhere: the weight is K in 1/m."))


class HeightEditor(TermEditor):
    kind = "height"

    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        self.base = self.number("Base height (y0)", "base", -1e6, 1e6, slider_low=-100, slider_high=100,
                                decimals=2, suffix=" m")
        self.falloff = self.number("Falloff", "falloff", 0, 1e4, slider_high=1.0, decimals=5, suffix=" /m")
        self.scale = QLabel()
        self.form.addRow("Scale height", self.scale)

    def show_term(self, index, term):
        super().show_term(index, term)
        self.base.set_value(term.base)
        self.falloff.set_value(term.falloff)
        set_text(self.scale, "infinite (constant)" if term.falloff == 0 else
                 f"{1 / term.falloff:,.2f} m (density /e per this height)")


class GaussianEditor(TermEditor):
    kind = "gaussian"

    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        self.center = self.vector("Centre", "center")
        self.sigma = self.number("Sigma", "sigma", 1e-4, 1e6, log=True, slider_low=0.1, slider_high=1000,
                                 decimals=3, suffix=" m")
        self.half = QLabel()
        self.form.addRow("Half density at", self.half)
        self.place = QPushButton("Place by clicking in the viewport")
        self.place.clicked.connect(lambda: self.document.place_requested.emit(self.index))
        self.form.addRow("", self.place)

    def show_term(self, index, term):
        super().show_term(index, term)
        self.center.set_value(term.center)
        self.sigma.set_value(term.sigma)
        set_text(self.half, f"r = {term.sigma * math.sqrt(2 * math.log(2)):,.3f} m")


class PotentialEditor(TermEditor):
    """Point, line and sphere: rho = w / (c + d r^2); c and d also as the radius where density halves."""

    def __init__(self, document, kind, parent=None):
        super().__init__(document, parent)
        self.kind = kind
        self._last_length = None
        if kind == "line":
            self.position = self.vector("Point", "point")
            self.direction = self.vector("Direction", "direction", normalise=True, low=-1, high=1, step=0.05)
            self.finite = QCheckBox("segment of finite length")
            self.finite.toggled.connect(self._on_finite)
            self.form.addRow("", self.finite)
            self.length = self.number("Length", "length", 1e-4, 1e7, log=True, slider_low=0.1, slider_high=1e4,
                                      decimals=3, suffix=" m")
        else:
            self.position = self.vector("Centre", "center")
        if kind == "sphere":
            self.radius = self.number("Core radius", "radius", 1e-4, 1e7, log=True, slider_low=0.1,
                                      slider_high=1000, decimals=3, suffix=" m")
        self.c = self.number("c", "c", 1e-9, 1e9, log=True, slider_low=1e-3, slider_high=1e3, decimals=6)
        self.d = self.number("d", "d", 0, 1e9, slider=False, decimals=8)
        self.r_half = NumberField(1e-4, 1e7, 1, log=True, slider_low=0.1, slider_high=1000, decimals=3, suffix=" m")
        self.r_half.edited.connect(self._on_r_half)
        self.form.addRow("Half-density radius", self.r_half)
        self.peak = QLabel()
        self.form.addRow("Peak", self.peak)
        self.place = QPushButton("Place by clicking in the viewport")
        self.place.setToolTip("Then click a surface in the viewport; drag the handle there to move it")
        self.place.clicked.connect(lambda: self.document.place_requested.emit(self.index))
        self.form.addRow("", self.place)

    def show_term(self, index, term):
        if index != self.index:
            self._last_length = None
        super().show_term(index, term)
        if self.kind == "line":
            if term.length is not None:
                self._last_length = term.length
            self.position.set_value(term.point)
            self.direction.set_value(term.direction)
            show_optional(self.length, term.length, self.finite)
        else:
            self.position.set_value(term.center)
        if self.kind == "sphere":
            self.radius.set_value(term.radius)
        self.c.set_value(term.c)
        self.d.set_value(term.d)
        show_optional(self.r_half, half_radius(term))
        set_text(self.peak, f"K = {term.weight / term.c:.4g} /m at the centre ({visibility_text(term.weight / term.c)})")

    def _on_finite(self, on):
        length = None
        if on:  # the length this line had before it was made infinite, else a fifth of the scene
            length = self._last_length or round(scene_extent(self.document)[1] / 5, 3)
        self.commit("length", True, "Segment " + ("on" if on else "off"), length=length)

    def _on_r_half(self, r, final):
        term = self.document.design.terms[self.index]
        core = term.radius ** 2 if self.kind == "sphere" else 0.0
        if r * r <= core:
            return
        self.commit("d", final, "Change half-density radius", d=term.c / (r * r - core))


class CommonEditor(QGroupBox):
    """Name, weight (with visibility) and wind factor, for every term."""

    def __init__(self, document, parent=None):
        super().__init__("Term", parent)
        self.document = document
        self.index = -1
        form = QFormLayout(self)
        self.name = QLineEdit()
        self.name.setPlaceholderText("(unnamed)")
        self.name.setToolTip("The term's name, shown in the term list (optional)")
        self.name.editingFinished.connect(self._on_name)
        form.addRow("Name", self.name)
        self.weight = NumberField(-1e4, 1e4, 0, decimals=6, slider_low=0, slider_high=0.1)
        self.weight.setToolTip("The term's extinction at full strength (1/length, here 1/m): optical depth per "
                               "metre; visibility = 3.912 / weight")
        self.weight.edited.connect(lambda v, f: self._commit("weight", f, weight=v))
        form.addRow("Weight", self.weight)
        self.visibility_label = QLabel()
        form.addRow("", self.visibility_label)
        self.visibility = NumberField(0.01, 1e8, 1000, slider=False, decimals=1, suffix=" m")
        self.visibility.setToolTip("Set the weight from a visibility (scene units, here metres): "
                                   "weight = 3.912 / visibility")
        self.visibility.edited.connect(self._on_visibility)
        form.addRow("Set from visibility", self.visibility)
        self.wind = NumberField(0, 100, 1, decimals=3, slider_high=2)
        self.wind.setToolTip("How much the wind moves this term: 0 stays put, 1 drifts with the wind, 2 twice as "
                             "fast (no unit)")
        self.wind.edited.connect(lambda v, f: self._commit("wind", f, wind=v))
        form.addRow("Wind factor", self.wind)

    def show_term(self, index, term, reset_range: bool) -> None:
        self.index = index
        set_title(self, f"{term.type}: {term_label(term, index)}")
        if not self.name.hasFocus():
            set_text(self.name, term.name or "")
        if reset_range:
            span = max(abs(term.weight) * 4, 1e-3)
            self.weight.set_slider_range(-span if term.weight < 0 else 0.0, 0.0 if term.weight < 0 else span)
        self.weight.set_value(term.weight)
        set_text(self.visibility_label, visibility_text(term.weight))
        if term.weight > 0:
            self.visibility.set_value(VISIBILITY / term.weight)
        self.wind.set_value(term.wind)

    def _commit(self, key, final, **fields):
        if self.index >= 0:
            self.document.edit_term(self.index, None, merge=(self.index, key), **fields)
            if final:
                self.document.end_merge()

    def _on_name(self):
        if self.index >= 0:
            term = self.document.design.terms[self.index]
            name = self.name.text().strip() or None
            if name != term.name:
                self.document.edit_term(self.index, f"Rename {term_label(term, self.index)}", name=name)

    def _on_visibility(self, v, final):
        if v > 0:
            self._commit("weight", final, weight=VISIBILITY / v)


class InspectorPanel(DocumentPanel):
    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        from .cosine_editor import CosineEditor
        from .poly_editor import PolynomialEditor

        layout = self.box
        self.empty = QLabel("No term selected. Add one with the Add button of the term list.")
        self.empty.setWordWrap(True)
        layout.addWidget(self.empty)
        self.common = CommonEditor(document)
        layout.addWidget(self.common)
        self.stack = QStackedWidget()
        self.editors = {}
        for editor in (ConstantEditor(document), CosineEditor(document), PolynomialEditor(document),
                       PotentialEditor(document, "point"), PotentialEditor(document, "line"),
                       PotentialEditor(document, "sphere"), HeightEditor(document), GaussianEditor(document)):
            self.editors[editor.kind] = editor
            self.stack.addWidget(editor)
        self.details = QGroupBox("Shape")
        box = QVBoxLayout(self.details)
        box.addWidget(self.stack)
        layout.addWidget(self.details)
        layout.addStretch(1)
        self._shown = None
        document.changed.connect(lambda _d: self.refresh())
        document.selection_changed.connect(lambda _i: self.refresh())
        self.refresh()

    def current_editor(self):
        return self.stack.currentWidget()

    def refresh(self) -> None:
        index, term = self.document.selected, self.document.selected_term
        self.empty.setVisible(term is None)
        self.common.setVisible(term is not None)
        self.details.setVisible(term is not None)
        if term is None:
            self._shown = None
            return
        key = (index, term.type)
        self.common.show_term(index, term, reset_range=key != self._shown)
        editor = self.editors[term.type]
        if self.stack.currentWidget() is not editor or key != self._shown:
            from PySide6.QtWidgets import QSizePolicy

            for page in self.editors.values():  # size the stack to the shown editor only
                policy = QSizePolicy.Preferred if page is editor else QSizePolicy.Ignored
                page.setSizePolicy(policy, policy)
            self.stack.setCurrentWidget(editor)
            # the stack's size hint changed: let the box lay it out again (adjustSize() here gave the
            # stack the editor's preferred width, which the box then kept, wider than itself)
            self.stack.updateGeometry()
        set_title(self.details, f"{term.type} shape")
        editor.show_term(index, term)
        self._shown = key
