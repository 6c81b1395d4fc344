"""The inspector: the selected term's fields, one editor per term family.

Every term shows name, weight (with the meteorological visibility 3.912/K beside it and a
field that sets the weight from a visibility) and wind factor; the family's own editor is
below. A family's editor is built from its registry record (:mod:`fogcore.families`: the
fields' labels, limits, tooltips) with the extras of :mod:`app.family_extras` (a note, a
check box for a nullable field, derived quantities, read-outs, the "place by clicking" button
of a family with a handle); a family with widgets of its own is in ``CUSTOM_EDITORS``.
"""
from __future__ import annotations

from PySide6.QtWidgets import (QCheckBox, QFormLayout, QGroupBox, QLabel, QPushButton, QSizePolicy,
                               QStackedWidget, QVBoxLayout)

from fogcore.families import COMMON_FIELDS, FAMILIES

from .camera import scene_length_precision
from .cosine_editor import CosineEditor
from .document import term_label
from .family_extras import DERIVED, NOTES, READOUTS, TOGGLES
from .fields import DocumentPanel, NumberField, TextBox, figure_decimals, set_text, set_title, show_optional
from .poly_editor import PolynomialEditor
from .term_defaults import scene_extent
from .term_editor import ROW_SPACING, SCENE_LENGTH_FITS, TermEditor, number_field, tooltip
from .terminfo import VISIBILITY, visibility_text

CUSTOM_EDITORS = {"cosine": CosineEditor, "polynomial": PolynomialEditor}
"""Families whose editor has widgets of its own (built with the document); the others get a FieldsEditor."""
SPAN_LOW = 0.025
"""A weight set from elsewhere than its field below this share of the slider's span gets a span of its own."""


class FieldsEditor(TermEditor):
    """A family's fields in file order (numbers, vectors, directions; a nullable number with a check
    box), then its derived quantities and read-outs, then the place button if it has a handle.

    ``toggles``: the check box of each nullable field; ``derived``: the derived quantities' fields.
    """

    def __init__(self, document, view, kind, parent=None):
        super().__init__(document, parent)
        self.kind = kind
        self.view = view
        self.toggles = {}
        self.derived = []
        self._readouts = []
        self._last = {}   # a nullable field's value before it was turned off
        if kind in NOTES:
            self.form.addRow(QLabel(NOTES[kind]))
        for spec in self.family.fields:
            toggle = TOGGLES.get((kind, spec.name))
            if toggle is not None:
                box = QCheckBox(toggle.text)
                box.setToolTip(toggle.tip)
                box.toggled.connect(lambda on, s=spec, t=toggle: self._on_toggle(s.name, t, on))
                self.form.addRow("", box)
                self.toggles[spec.name] = box
            if spec.kind == "number":
                self.number(spec.name)
            elif spec.kind in ("vec3", "direction"):
                self.vector(spec.name)
        for derived in DERIVED.get(kind, ()):
            field = number_field(derived.ui, derived.tip)
            field.edited.connect(lambda v, f, d=derived, box=field: self._on_derived(d, v, f, box))
            self.form.addRow(derived.ui.label, field)
            self.derived.append((derived, field))
        for label, text in READOUTS.get(kind, ()):
            shown = QLabel()
            self.form.addRow(label, shown)
            self._readouts.append((shown, text))
        self.place = None
        if self.family.handle is not None:
            self.place = QPushButton("Place by clicking in the viewport")
            self.place.setToolTip("Then click a surface in the viewport; drag the handle there to move it")
            self.place.clicked.connect(lambda: self.view.request_place(self.index))
            self.form.addRow("", self.place)

    def show_term(self, index, term):
        if index != self.index:
            self._last = {}
        super().show_term(index, term)
        for name, field in self.fields.items():
            value = getattr(term, name)
            if name in self.toggles:
                if value is not None:
                    self._last[name] = value
                show_optional(field, value, self.toggles[name])
            else:
                field.set_value(value)
        for derived, field in self.derived:
            show_optional(field, derived.get(term))
        for shown, text in self._readouts:
            set_text(shown, text(term))

    def set_length_precision(self, decimals: int, step: float) -> None:
        super().set_length_precision(decimals, step)
        for derived, field in self.derived:          # the half-density radius is a length too
            if derived.fit in SCENE_LENGTH_FITS:
                field.set_decimals(max(decimals, derived.ui.decimals))

    def _on_toggle(self, name, toggle, on):
        value = None
        if on:  # the value it had before it was turned off, else one for the scene's size
            value = self._last.get(name) or toggle.default(scene_extent(self.view.scene)[1])
        self.commit(name, True, f"{toggle.undo} " + ("on" if on else "off"), **{name: value})

    def _on_derived(self, derived, value, final, field):
        term = self.current_term()
        if term is None:
            return
        fields = derived.fields(term, value)
        if isinstance(fields, str):   # refused (a sphere's half-density radius inside its core)
            if final:                 # the box shows the term's again, the status bar says why
                show_optional(field, derived.get(term))
                self.document.notice.emit(f"{derived.ui.label} {value:g}{derived.ui.suffix} refused: it {fields}")
            return
        self.commit(next(iter(fields)), final, derived.undo, **fields)


class CommonEditor(QGroupBox):
    """Name, weight (with visibility) and wind factor, for every term (the registry's common fields)."""

    def __init__(self, document, parent=None):
        super().__init__("Term", parent)
        self.document = document
        self.index = -1
        common = {f.name: f for f in COMMON_FIELDS}
        form = QFormLayout(self)
        form.setVerticalSpacing(ROW_SPACING)
        self.name = TextBox()   # Esc drops the typing
        self.name.setPlaceholderText("(unnamed)")
        self.name.setToolTip(tooltip(common["name"]))
        self.name.editingFinished.connect(self._on_name)
        form.addRow("Name", self.name)
        self.weight = number_field(common["weight"].ui, tooltip(common["weight"]))
        self.weight.edited.connect(lambda v, f: self._commit("weight", f, weight=v))
        form.addRow(common["weight"].ui.label, self.weight)
        self.visibility_label = QLabel()
        form.addRow("", self.visibility_label)
        self.visibility = NumberField(1e-4, 1e8, 1000, slider=False, decimals=4, suffix=" m")   # down to 0.1 mm
        self._scene_decimals = 1
        self.visibility.setToolTip("Set the weight from a visibility (scene units, here metres): "
                                   "weight = 3.912 / visibility")
        self.visibility.edited.connect(self._on_visibility)
        form.addRow("Set from visibility", self.visibility)
        self.wind = number_field(common["wind"].ui, tooltip(common["wind"]))
        self.wind.edited.connect(lambda v, f: self._commit("wind", f, wind=v))
        form.addRow(common["wind"].ui.label, self.wind)

    def set_length_precision(self, decimals: int) -> None:
        """The visibility box in the scene's length decimals, at least 1, or more where the value needs
        them (:func:`~app.fields.figure_decimals`: 2794.3 m over the valley, 0.0489 m over a 20 cm
        tabletop: 4), not always the 0.1 mm a tabletop needs."""
        self._scene_decimals = max(1, decimals)
        self.visibility.set_decimals(figure_decimals(self.visibility.value(), self._scene_decimals))

    def show_term(self, index, term, reset_range: bool) -> None:
        """Show ``term``; the weight slider spans 0 .. 4 x its weight (0 .. 0.001 for a weight of 0) when
        ``reset_range`` (another term, a new document), when the weight has left the slider's span (Fit to
        Scene, a typed value), or when it came from elsewhere than the field itself (Fit to a larger scene,
        an undo) to under :data:`SPAN_LOW` of the span, where one slider step was more than the weight. A
        drag of the slider towards 0 keeps its span (the field holds the weight it set)."""
        self.index = index
        set_title(self, f"{term.type}: {term_label(term, index)}")
        if not self.name.isModified():      # not over the user's uncommitted typing
            set_text(self.name, term.name or "")
        low, high = self.weight.slider_low, self.weight.slider_high
        elsewhere = term.weight != self.weight.value()
        lost = elsewhere and abs(term.weight) < SPAN_LOW * max(abs(low), abs(high))
        if reset_range or not low <= term.weight <= high or lost:
            span = abs(term.weight) * 4 if term.weight != 0 else 1e-3
            self.weight.set_slider_range(-span if term.weight < 0 else 0.0, 0.0 if term.weight < 0 else span)
        self.weight.set_value(term.weight)
        set_text(self.visibility_label, visibility_text(term.weight))
        # no visibility (weight <= 0): the largest, not the last one shown, which typing again would not set
        visibility = VISIBILITY / term.weight if term.weight > 0 else self.visibility.high
        self.visibility.set_decimals(figure_decimals(visibility, self._scene_decimals))
        self.visibility.set_value(visibility)
        self.wind.set_value(term.wind)

    def _commit(self, key, final, **fields):
        if self.index >= 0:
            self.document.edit_term(self.index, None, merge=(self.index, key), **fields)
            if final:
                self.document.end_merge()

    def _on_name(self):
        self.name.setModified(False)
        if self.index >= 0:
            term = self.document.design.terms[self.index]
            name = self.name.text().strip() or None
            if name != term.name:
                self.document.edit_term(self.index, f"Rename {term_label(term, self.index)}", name=name)

    def _on_visibility(self, v, final):
        if v > 0:
            self._commit("weight", final, weight=VISIBILITY / v)


class InspectorPanel(DocumentPanel):
    """It redraws when the selection or the design's terms change (not for global fields)."""

    def __init__(self, document, view, parent=None):
        super().__init__(document, parent)
        layout = self.box
        self.empty = QLabel("No term selected. Add one with the Add button of the term list.")
        self.empty.setWordWrap(True)
        layout.addWidget(self.empty)
        self.common = CommonEditor(document)
        layout.addWidget(self.common)
        self.stack = QStackedWidget()
        self.editors = {}
        for kind in FAMILIES:
            custom = CUSTOM_EDITORS.get(kind)
            editor = custom(document) if custom is not None else FieldsEditor(document, view, kind)
            self.editors[kind] = editor
            self.stack.addWidget(editor)
        self.details = QGroupBox("Shape")
        box = QVBoxLayout(self.details)
        margins = box.contentsMargins()
        box.setContentsMargins(margins.left(), ROW_SPACING, margins.right(), ROW_SPACING)
        box.addWidget(self.stack)
        layout.addWidget(self.details)
        layout.addStretch(1)
        self._shown = None
        document.fields_changed.connect(lambda names: "terms" in names and self.refresh())
        document.selection_changed.connect(lambda _i: self.refresh())
        document.replaced.connect(self._forget_shown)
        view.scene_changed.connect(self._follow_scene)
        self._follow_scene(view.scene)
        self.refresh()

    def _follow_scene(self, scene) -> None:
        """Positions and lengths in as many decimals as the scene's size needs (a 20 cm tabletop: 0.1 mm)."""
        precision = scene_length_precision(scene)
        for editor in self.editors.values():
            editor.set_length_precision(*precision)
        self.common.set_length_precision(precision[0])

    def _forget_shown(self) -> None:
        """A new document (open, File > New, a preset, a scene opened over the starter): its first term gets
        a weight slider of its own range even where it is the same family as the last design's (a 4 m room's
        haze, 0.096, was shown on the countryside's 0 .. 0.008, the handle pinned at the end)."""
        self._shown = None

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
