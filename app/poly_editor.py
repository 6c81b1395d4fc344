"""Polynomial terms: the curve (one axis) or heat map (two or three axes) of the control
values (``fields["control"]``: the row above them, where the key button of the whole control
array goes), degree up/down, per-axis direction, half width and offset, tiling."""
from __future__ import annotations

import math

import numpy as np
from PySide6.QtWidgets import (QCheckBox, QComboBox, QHBoxLayout, QLabel, QPushButton,
                               QSpinBox, QStackedWidget, QWidget)

from fogcore import bernstein, validation
from fogcore.families.polynomial import MAX_DEGREE

from .curve_widget import CurveWidget
from .fields import NumberBox, Vec3Field, set_spin, set_text
from .grid_widget import GridWidget
from .term_editor import TermEditor, number_field, tooltip

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def axis_name(v) -> str:
    for name, a in AXES.items():
        if all(abs(p - q) < 1e-9 for p, q in zip(v, a)):
            return name
    return "direction"


def to_nested(array) -> tuple:
    """A numpy array as the nested tuple of floats a Polynomial stores."""
    a = np.asarray(array, dtype=np.float64)
    if a.ndim == 1:
        return tuple(float(round(v, 12)) for v in a)
    return tuple(to_nested(row) for row in a)


def change_dimensions(control: np.ndarray, k: int) -> np.ndarray:
    """Control values with ``k`` axes: new axes constant (same density), removed axes averaged."""
    c = np.asarray(control, dtype=np.float64)
    while c.ndim < k:
        c = np.repeat(c[..., None], 2, axis=-1)
    while c.ndim > k:
        c = c.mean(axis=-1)
    return c


class PolynomialEditor(TermEditor):
    kind = "polynomial"
    PER_AXIS = ("half_width", "offset")
    """The fields (lists, a value per axis) whose box shows the value of the axis picked, not the list."""

    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        top = QWidget()
        h = QHBoxLayout(top)
        h.setContentsMargins(0, 0, 0, 0)
        self.dims = QComboBox()
        self.dims.addItems(["1 axis (curve)", "2 axes (grid)", "3 axes (grid slices)"])
        self.dims.setToolTip("How many projections the polynomial varies along: a curve (1), a grid (2), "
                             "grid slices (3)")
        self.dims.currentIndexChanged.connect(self._on_dims)
        h.addWidget(self.dims)
        self.tiling = QComboBox()
        self.tiling.addItem("periodic tiling", "periodic")
        self.tiling.addItem("zero outside", "none")
        self.tiling.setToolTip("Periodic: the tile repeats over all space; zero outside: fog only inside the box")
        self.tiling.currentIndexChanged.connect(
            lambda: self.commit("tiling", True, "Change tiling", tiling=self.tiling.currentData()))
        h.addWidget(self.tiling)
        self.form.addRow(top)

        self.views = QStackedWidget()
        self.curve = CurveWidget()
        self.curve.control_edited.connect(lambda c, f: self.commit("control", f, "Edit curve", control=tuple(c)))
        self.grid = GridWidget()
        self.grid.control_edited.connect(self._on_grid_edit)
        self.grid.cell_selected.connect(lambda i, j: self._show_cell())
        self.views.addWidget(self.curve)
        self.views.addWidget(self.grid)
        self.views.setToolTip(tooltip(self.family.field("control")) + "; keyed as one value, the whole curve "
                              "or grid at once")
        control_row = QWidget()     # the curve or grid; app/keying.py puts its key button at the row's end,
        h = QHBoxLayout(control_row)  # in the column of the other fields' (a row of its own cost 29 px)
        h.setContentsMargins(0, 0, 0, 0)
        h.addWidget(self.views, 1)
        self.fields["control"] = control_row
        self.form.addRow(control_row)

        grid_tools = QWidget()
        g = QHBoxLayout(grid_tools)
        g.setContentsMargins(0, 0, 0, 0)
        self.slice = QSpinBox()  # a row of its own: beside brush and selected it made the 3-axis page too wide
        self.slice.setToolTip("Which control slice of the third axis the grid shows and paints")
        self.slice.valueChanged.connect(lambda _v: self._show_grid())
        g.addWidget(QLabel("brush"))
        self.brush = NumberBox()
        self.brush.setRange(-1e6, 1e6)
        self.brush.setDecimals(3)
        self.brush.setValue(1.0)
        self.brush.setToolTip("The control value a click or drag on the grid paints (no unit: times the weight)")
        self.brush.valueChanged.connect(lambda v: setattr(self.grid, "brush", v))
        g.addWidget(self.brush)
        g.addWidget(QLabel("selected"))
        self.cell = NumberBox()
        self.cell.setRange(-1e6, 1e6)
        self.cell.setDecimals(4)
        self.cell.setKeyboardTracking(False)
        self.cell.setToolTip("The selected grid cell's control value (no unit: times the weight)")
        self.cell.valueChanged.connect(self._on_cell_edit)
        g.addWidget(self.cell)
        self.grid_tools = grid_tools
        self.form.addRow(grid_tools)
        self.form.addRow("Axis-3 slice", self.slice)

        self.allow_negative = QCheckBox("allow negative control values")
        self.allow_negative.setToolTip("Let control points go below 0 (fog that subtracts from other terms); "
                                       "off: they stop at 0")
        self.allow_negative.toggled.connect(lambda _on: self._refresh_views())
        self.form.addRow(self.allow_negative)
        self.seam = QLabel()
        self.seam.setWordWrap(True)
        self.seam.setStyleSheet("color: #b00;")
        self.form.addRow(self.seam)

        row = QWidget()             # which axis, and along what: one row
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        self.axis_pick = QComboBox()
        self.axis_pick.setToolTip("Which of the polynomial's axes the fields below edit")
        self.axis_pick.currentIndexChanged.connect(lambda _i: self._show_axis())
        h.addWidget(self.axis_pick, 1)
        along = QLabel("along")
        h.addWidget(along)
        self.axis_kind = QComboBox()
        self.axis_kind.addItems(["x", "y", "z", "direction"])
        self.axis_kind.setToolTip("The world axis this polynomial axis projects on, or a direction of your own")
        along.setBuddy(self.axis_kind)
        self.axis_kind.currentTextChanged.connect(self._on_axis_kind)
        h.addWidget(self.axis_kind, 1)
        self.form.addRow("Edit axis", row)
        self.axis_dir = Vec3Field(-1, 1, step=0.05)
        self.axis_dir.setToolTip("The axis's direction (normalised), when Along is 'direction'")
        self.axis_dir.edited.connect(lambda v, f: self._set_axis(v))
        self.form.addRow("Direction", self.axis_dir)   # shown while the axis is along a direction of its own
        self.half_width, self.offset = (self._per_axis(name) for name in self.PER_AXIS)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        self.degree = QLabel()
        self.degree_down = QPushButton("Degree -")
        self.degree_down.setToolTip("One control value fewer on this axis, keeping the curve as close as it can")
        self.degree_down.clicked.connect(lambda: self._change_degree(-1))
        self.degree_up = QPushButton("Degree +")
        self.degree_up.setToolTip("One control value more on this axis; the curve is unchanged (exact)")
        self.degree_up.clicked.connect(lambda: self._change_degree(+1))
        h.addWidget(self.degree, 1)
        h.addWidget(self.degree_down)
        h.addWidget(self.degree_up)
        self.form.addRow("Degree", row)
        self.term = None

    def _per_axis(self, name):
        """A row for per-axis field ``name``: the value of the axis being edited."""
        spec = self.family.field(name)
        field = number_field(spec.ui, tooltip(spec))
        field.edited.connect(lambda v, f: self._set_per_axis(name, v, f))
        self.form.addRow(spec.ui.label, field)
        self.fields[name] = field
        return field

    # --- model -> widgets ------------------------------------------------------

    def show_term(self, index, term):
        super().show_term(index, term)
        self.term = term
        k = len(term.axes)
        for combo, value in ((self.dims, k - 1), (self.tiling, self.tiling.findData(term.tiling))):
            combo.blockSignals(True)
            combo.setCurrentIndex(value)
            combo.blockSignals(False)
        self.axis_pick.blockSignals(True)
        current = self.axis_pick.currentIndex()
        if self.axis_pick.count() != k:
            self.axis_pick.clear()
            self.axis_pick.addItems([f"axis {i + 1}" for i in range(k)])
        self.axis_pick.setCurrentIndex(min(max(current, 0), k - 1))
        self.axis_pick.blockSignals(False)
        control = term.control_array
        if control.min() < 0 and not self.allow_negative.isChecked():
            self.allow_negative.blockSignals(True)
            self.allow_negative.setChecked(True)
            self.allow_negative.blockSignals(False)
        self.slice.blockSignals(True)
        self.slice.setRange(0, control.shape[2] - 1 if k == 3 else 0)
        self.slice.blockSignals(False)
        self.slice.setSuffix(f" of 0-{control.shape[2] - 1}" if k == 3 else "")
        self.form.setRowVisible(self.slice, k == 3)
        self._refresh_views()
        self._show_axis()
        jumps = validation.seam_jumps(term) if term.tiling == "periodic" else []
        lines = [f"The tiles do not meet along axis {a + 1} (the ends differ by {j:.3g}): "
                 "make the first and last control values equal." for a, j in jumps]
        if k > 1 and validation.polynomial_cost(term) > validation.POLYNOMIAL_COST_WARNING:
            lines.append(f"These degrees cost about {validation.polynomial_cost(term)} multiply-adds per tile "
                         "a ray crosses: the viewport will be slow. Lower the degree.")
        set_text(self.seam, "\n".join(lines))
        self.seam.setVisible(bool(lines))

    def _refresh_views(self):
        term = self.term
        if term is None:
            return
        k = len(term.axes)
        self.views.setCurrentWidget(self.curve if k == 1 else self.grid)
        self.grid_tools.setVisible(k > 1)
        if k == 1:
            self.curve.set_curve(term.control_array, term.half_width[0], term.offset[0], term.tiling,
                                 self.allow_negative.isChecked())
        else:
            self._show_grid()

    def _show_grid(self):
        control = self.term.control_array
        if control.ndim == 3:
            control = control[:, :, self.slice.value()]
        self.grid.set_grid(control)
        self._show_cell()

    def _show_cell(self):
        i, j = self.grid.selected
        set_spin(self.cell, float(self.grid.control[i, j]))

    def _show_axis(self):
        term = self.term
        a = max(self.axis_pick.currentIndex(), 0)
        direction = term.axes[a]
        self.axis_kind.blockSignals(True)
        self.axis_kind.setCurrentText(axis_name(direction))
        self.axis_kind.blockSignals(False)
        self.axis_dir.set_value(direction)
        self.form.setRowVisible(self.axis_dir, axis_name(direction) == "direction")
        self.half_width.set_value(term.half_width[a])
        self.offset.set_value(term.offset[a])
        n = term.control_array.shape[a] - 1
        set_text(self.degree, f"{n} ({n + 1} values)")
        self.degree_down.setEnabled(n > 0)
        self.degree_up.setEnabled(n < MAX_DEGREE)
        exact = bernstein.reduction_is_exact(term.control_array, a)
        self.degree_down.setToolTip("exact: the curve is unchanged" if exact else
                                    "approximate: the nearest curve of one degree less (ends kept)")

    # --- widgets -> model ------------------------------------------------------

    def _control(self, array):
        array = np.asarray(array, dtype=np.float64)
        if not self.allow_negative.isChecked():
            array = np.maximum(array, 0.0)
        return to_nested(array)

    def _on_grid_edit(self, grid, final):
        control = self.term.control_array.copy()
        if control.ndim == 3:
            control[:, :, self.slice.value()] = grid
        else:
            control = np.asarray(grid)
        self.commit("control", final, "Paint control values", control=self._control(control))

    def _on_cell_edit(self, value):
        i, j = self.grid.selected
        control = self.term.control_array.copy()
        if control.ndim == 3:
            control[i, j, self.slice.value()] = value
        else:
            control[i, j] = value
        self.commit("cell", True, "Edit control value", control=self._control(control))

    def _on_dims(self, index):
        k = index + 1
        term = self.term
        axes = list(term.axes)[:k]
        for name in "xyz":
            if len(axes) >= k:
                break
            if AXES[name] not in axes:
                axes.append(AXES[name])
        hw = (list(term.half_width) + [term.half_width[-1]] * 3)[:k]
        off = (list(term.offset) + [0.0] * 3)[:k]
        control = change_dimensions(term.control_array, k)
        text = "Use 1 axis" if k == 1 else f"Use {k} axes"
        self.commit("dims", True, text, axes=tuple(axes), half_width=tuple(hw), offset=tuple(off),
                    control=to_nested(control))

    def _on_axis_kind(self, name):
        if name in AXES:
            self._set_axis(AXES[name])
        else:
            self.form.setRowVisible(self.axis_dir, True)

    def _set_axis(self, v):
        n = math.sqrt(sum(x * x for x in v))
        if n == 0:
            return
        a = self.axis_pick.currentIndex()
        axes = list(self.term.axes)
        axes[a] = tuple(x / n for x in v)
        self.commit("axes", True, "Change axis", axes=tuple(axes))

    def _set_per_axis(self, key, value, final):
        a = self.axis_pick.currentIndex()
        values = list(getattr(self.term, key))
        values[a] = value
        self.commit(key, final, None, **{key: tuple(values)})

    def _change_degree(self, step):
        a = self.axis_pick.currentIndex()
        control = self.term.control_array
        new = bernstein.elevate(control, axis=a) if step > 0 else bernstein.reduce_degree(control, axis=a)
        # the nearest curve of one degree less can dip below 0: clamped like any edit unless negatives are allowed
        self.commit("degree", True, "Raise degree" if step > 0 else "Lower degree", control=self._control(new))
