"""The base of the inspector's per-family editors: a form of the family's fields, read from the
registry (:mod:`fogcore.families`): each row's label, limits, slider, format and tooltip come
from its :class:`~fogcore.families.Field` (``ui``, ``meaning``, ``unit``)."""
from __future__ import annotations

import math

from PySide6.QtWidgets import QFormLayout, QWidget

from fogcore.families import family

from .fields import NumberField, Vec3Field


#: The fields' ``fit`` kinds that hold scene lengths (positions, sizes): their boxes follow the
#: scene's size (:meth:`TermEditor.set_length_precision`); directions, factors and extinctions do not.
SCENE_LENGTH_FITS = frozenset({"position", "length", "half_width", "height", "offset", "line_length",
                               "wavelength"})


ROW_SPACING = 4
"""Pixels between the inspector's form rows (the style's 6 left a 3-axis polynomial along a direction
of its own a scroll bar at 1280 x 720)."""


POSITION_DECIMALS = 3
"""A position's box at least: 1 mm (a Vec3Field's default)."""


def tooltip(field) -> str:
    """A field's meaning and unit, as its widget's tooltip."""
    return f"{field.meaning} [{field.unit}]" if field.unit else field.meaning


def number_field(ui, tip: str = "") -> NumberField:
    """The NumberField a :class:`fogcore.families.UI` describes."""
    field = NumberField(ui.low, ui.high, decimals=ui.decimals, slider=ui.slider, log=ui.log, suffix=ui.suffix,
                        slider_low=ui.slider_low, slider_high=ui.slider_high)
    field.setToolTip(tip)
    return field


class TermEditor(QWidget):
    """Base of the per-type editors: ``show_term`` fills the fields, ``commit`` pushes a command.

    ``fields``: the widget of each field shown, by field name.
    """

    kind = ""

    def __init__(self, document, parent=None):
        super().__init__(parent)
        self.document = document
        self.index = -1
        self.fields = {}
        self.form = QFormLayout(self)
        self.form.setContentsMargins(0, 0, 0, 0)
        self.form.setVerticalSpacing(ROW_SPACING)

    @property
    def family(self):
        return family(self.kind)

    def show_term(self, index: int, term) -> None:
        self.index = index

    def current_term(self):
        """The term this editor shows, or None once an undo took it away (a curve point or slider
        still held: the term now at its index has not this family's fields)."""
        terms = self.document.design.terms
        if 0 <= self.index < len(terms) and terms[self.index].type == self.kind:
            return terms[self.index]
        return None

    def commit(self, key: str, final: bool, text: str | None = None, **fields) -> None:
        if self.current_term() is None:
            return
        self.document.edit_term(self.index, text, merge=(self.index, key), **fields)
        if final:
            self.document.end_merge()

    def number(self, name: str) -> NumberField:
        """A row for number field ``name`` of the family, edited as it is stored."""
        spec = self.family.field(name)
        field = number_field(spec.ui, tooltip(spec))
        field.edited.connect(lambda v, f: self.commit(name, f, **{name: v}))
        return self._row(spec, field)

    def vector(self, name: str) -> Vec3Field:
        """A row for a vec3 or direction field ``name`` (a direction is normalised; zero is refused)."""
        spec = self.family.field(name)
        ui = spec.ui
        if spec.kind == "direction":
            field = Vec3Field(ui.low, ui.high, step=0.05)
        else:
            field = Vec3Field(ui.low, ui.high, stacked=True)   # the registry's range for the box, as a number's

        def edited(v, f):
            if spec.kind == "direction":
                n = math.sqrt(sum(x * x for x in v))
                if n == 0:
                    term = self.current_term()
                    if term is not None:
                        field.set_value(getattr(term, name))
                        if f:
                            self.document.notice.emit(f"{spec.ui.label}: (0, 0, 0) has no direction; the term "
                                                      f"keeps ({', '.join(f'{x:.4g}' for x in getattr(term, name))})")
                    return
                v = tuple(x / n for x in v)
                if f:   # the boxes show the direction the term gets: 0.5 typed into (1, 0, 0) is (1, 0, 0) still
                    field.set_value(v)
            self.commit(name, f, **{name: v})
        field.edited.connect(edited)
        field.setToolTip(tooltip(spec))
        return self._row(spec, field)

    def set_length_precision(self, decimals: int, step: float) -> None:
        """Show the scene-length fields with ``decimals`` decimals where that is finer than their own
        (positions, 3, also stepping by ``step``): :func:`app.camera.length_precision` of the open scene."""
        for name, field in self.fields.items():
            spec = self.family.field(name)
            if spec.fit not in SCENE_LENGTH_FITS:
                continue
            if isinstance(field, Vec3Field):
                field.set_precision(max(decimals, POSITION_DECIMALS), step)
            else:
                field.set_decimals(max(decimals, spec.ui.decimals))

    def _row(self, spec, field):
        self.fields[spec.name] = field
        self.form.addRow(spec.ui.label, field)
        return field
