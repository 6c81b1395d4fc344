"""Small input controls the panels are built from.

Each control shows a value set with ``set_value`` (which never echoes a signal, and
leaves the widget alone when it already shows that value: a panel refreshed on
every design change repaints only what changed) and emits ``edited(value, final)`` when the user changes it; ``final`` is False
while a slider is being dragged and True when the change is complete, so a
panel can merge a drag into one undo step.
"""
from __future__ import annotations

import math
import re

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor, QValidator
from PySide6.QtWidgets import (QColorDialog, QDoubleSpinBox, QHBoxLayout, QLineEdit, QPushButton, QSlider,
                               QVBoxLayout, QWidget)

from .literal_text import menu_text

SLIDER_STEPS = 1000


def _shown_low(low: float, decimals: int) -> float:
    """The minimum a box with ``decimals`` can hold for a field whose minimum is ``low``: Qt rounds
    the range to the shown decimals, so a minimum of 1e-4 shown with 3 decimals would become 0 and
    let the user type 0 where the model needs > 0 (wavelength, length...)."""
    return 10 ** -decimals if 0 < low < 10 ** -decimals else low


def figure_decimals(value: float, floor: int, most: int = 4, figures: int = 3) -> int:
    """The decimals that show ``|value|`` to ``figures`` significant figures, at least ``floor`` (the
    open scene's) and at most ``most``: a valley's 2794.3 m visibility takes the floor, a 20 cm
    tabletop design's 0.0489 m takes 4 over any scene (a box of the valley's one decimal showed it as
    0.1 and could not be set below)."""
    v = abs(float(value))
    if not math.isfinite(v) or v == 0.0:
        return floor
    return int(min(max(floor, figures - 1 - math.floor(math.log10(v))), max(floor, most)))


class NumberField(QWidget):
    """A spin box with an optional slider beside it; log scale for positive ranges spanning decades."""

    edited = Signal(float, bool)

    def __init__(self, low: float, high: float, value: float = 0.0, *, decimals: int = 4,
                 slider: bool = True, log: bool = False, suffix: str = "", step: float | None = None,
                 slider_low: float | None = None, slider_high: float | None = None, parent=None):
        super().__init__(parent)
        self.log = log
        self._asked_low = low
        low = _shown_low(low, decimals)
        self.low, self.high = low, high
        self.slider_low = low if slider_low is None else slider_low
        self.slider_high = high if slider_high is None else slider_high
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.spin = NumberBox()
        self.spin.setRange(low, high)
        self.spin.setDecimals(decimals)
        self.spin.setKeyboardTracking(False)
        self.spin.setSuffix(suffix)
        self.spin.setSingleStep(step if step is not None else _nice_step(self.slider_high - self.slider_low))
        if log:
            self.spin.setStepType(QDoubleSpinBox.AdaptiveDecimalStepType)
        self.spin.setMinimumWidth(84)
        self.slider = None
        if slider:
            self.slider = QSlider(Qt.Horizontal)
            self.slider.setRange(0, SLIDER_STEPS)
            self.slider.setMinimumWidth(60)
            layout.addWidget(self.slider, 1)
            self.slider.valueChanged.connect(self._on_slider)
            self.slider.sliderReleased.connect(self._on_slider_released)
        layout.addWidget(self.spin)
        self.spin.valueChanged.connect(self._on_spin)
        self._exact = value         # the value set or edited, unrounded by the box's decimals
        self.set_value(value)

    def value(self) -> float:
        return self.spin.value()

    def set_decimals(self, decimals: int) -> None:
        """Show ``decimals`` decimals (a tabletop scene's lengths need more than a valley's): the value
        last set or edited, not the old decimals' rounding of it; the design is left as it is (no signal)."""
        if decimals == self.spin.decimals():
            return
        self.low = _shown_low(self._asked_low, decimals)
        self.spin.blockSignals(True)
        self.spin.setDecimals(decimals)
        self.spin.setMinimum(self.low)
        self.spin.setValue(self._exact)
        self.spin.blockSignals(False)

    def set_slider_range(self, low: float, high: float) -> None:
        """Change the range the slider covers (the spin box keeps its own limits)."""
        if high > low:
            self.slider_low, self.slider_high = low, high
            self._sync_slider(self.spin.value())

    def set_value(self, value: float) -> None:
        self._exact = value
        set_spin(self.spin, value)
        self._sync_slider(value)

    def _sync_slider(self, value):
        if self.slider is not None:
            position = self._to_slider(value)
            if position != self.slider.value():
                self.slider.blockSignals(True)
                self.slider.setValue(position)
                self.slider.blockSignals(False)

    def _to_slider(self, value: float) -> int:
        lo, hi = self.slider_low, self.slider_high
        if self.log:
            value = max(value, lo)
            frac = math.log(value / lo) / math.log(hi / lo)
        else:
            frac = (value - lo) / (hi - lo) if hi != lo else 0.0
        return int(round(min(max(frac, 0.0), 1.0) * SLIDER_STEPS))

    def _from_slider(self, position: int) -> float:
        frac = position / SLIDER_STEPS
        lo, hi = self.slider_low, self.slider_high
        return lo * (hi / lo) ** frac if self.log else lo + frac * (hi - lo)

    def _on_slider(self, position: int) -> None:
        value = self._from_slider(position)
        self.spin.blockSignals(True)
        self.spin.setValue(value)
        self.spin.blockSignals(False)
        dragging = self.slider.isSliderDown()
        self._exact = self.spin.value()
        self.edited.emit(self._exact, not dragging)

    def _on_slider_released(self) -> None:
        self.edited.emit(self.spin.value(), True)

    def _on_spin(self, value: float) -> None:
        value = min(max(value, self.low), self.high)
        self._exact = value
        self._sync_slider(value)
        self.edited.emit(value, True)


class NumberBox(QDoubleSpinBox):
    """A spin box that takes a number in any float notation a user types or pastes (``0.5``, ``.5``,
    ``-2``, ``1e-4``, ``2.5E-3``), shown with its decimals, prefix and suffix. Qt's own box drops
    the keys it does not expect: ``1e-4`` typed in a weight became 14 and ``2.5e-3`` became 2.53,
    without a word. A number beyond the range stops at its end when Enter is pressed or the focus
    leaves (Qt's would silently keep the value before); text that is no number keeps the value."""

    PARTIAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d*)?|[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d*")
    """A number being typed: ``""``, ``"-"``, ``"."``, ``"2."``, ``"1e"``, ``"1e-"``."""

    def valueFromText(self, text: str) -> float:  # noqa: N802 (Qt's name)
        try:
            return float(self._number(text))
        except ValueError:
            return super().valueFromText(text)        # the locale's own notation ("0,5")

    def validate(self, text: str, pos: int):
        number = self._number(text)
        try:
            value = float(number)
        except ValueError:   # a number being typed ("1e", ".", "-", "") or the locale's notation
            if self.PARTIAL.fullmatch(number) is not None:
                return QValidator.Intermediate, text, pos
            return super().validate(text, pos)
        if not math.isfinite(value):
            return QValidator.Invalid, text, pos
        return (QValidator.Acceptable if self.minimum() <= value <= self.maximum()
                else QValidator.Intermediate), text, pos

    def fixup(self, text: str) -> str:
        """A number beyond the range becomes the range's end."""
        try:
            value = float(self._number(text))
        except ValueError:
            return super().fixup(text)
        if not math.isfinite(value):
            return text
        return self.prefix() + self.textFromValue(min(max(value, self.minimum()), self.maximum())) + self.suffix()

    def keyPressEvent(self, event):  # noqa: N802 (Qt's name)
        """Esc drops what was typed: the box shows its value again, and nothing is applied (a box that
        applies each key, keyboard tracking, has nothing left to drop). The key goes on: a dialog closes."""
        if event.key() == Qt.Key_Escape and self.lineEdit().isModified() and not self.keyboardTracking():
            self.lineEdit().setText(self.prefix() + self.textFromValue(self.value()) + self.suffix())
            self.selectAll()
        super().keyPressEvent(event)

    def _number(self, text: str) -> str:
        text = text.strip()
        for affix, cut in ((self.prefix().strip(), str.removeprefix), (self.suffix().strip(), str.removesuffix)):
            if affix:
                text = cut(text, affix).strip()
        return text


class TextBox(QLineEdit):
    """A line edit that a panel commits on Enter or leaving it (``editingFinished``), whose Esc drops
    what was typed: it shows again the text set, or last committed, and nothing is applied (the typing
    was applied when the focus left, after Esc too). The key goes on: a dialog closes."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self._shown = ""
        self.editingFinished.connect(self._keep)

    def setText(self, text: str) -> None:  # noqa: N802 (Qt's name)
        super().setText(text)
        self._shown = text

    def _keep(self) -> None:
        self._shown = self.text()       # committed: what Esc goes back to

    def keyPressEvent(self, event):  # noqa: N802 (Qt's name)
        if event.key() == Qt.Key_Escape and self.isModified():
            self.setText(self._shown)
            self.selectAll()
        super().keyPressEvent(event)


def being_typed(box) -> bool:
    """The user is typing in the spin box ``box`` (it has the focus and its text changed since it was
    last set): what follows the time while playing leaves that text alone until Enter or leaving the
    box commits it (each tick set it, and wiped the keys typed between two ticks). :func:`set_spin`
    leaves such a box alone, so every field shown through it keeps what is typed."""
    return box.hasFocus() and box.lineEdit().isModified()


class DecadesSpinBox(NumberBox):
    """A number box for a value that spans many decades (the fly speed: 0.1 mm/s to 10 km/s): shown
    with four significant digits (``0.005``, ``2500``, ``1e+06``), typed in any float notation
    (``.5``, ``1e-3``), set when Enter is pressed or the focus leaves (a value beyond the range stops
    at its end), stepped by a tenth of its own decade."""

    SIGNIFICANT = 4

    def __init__(self, low: float, high: float, parent=None):
        super().__init__(parent)
        self.setDecimals(12)                    # what it holds: the shown digits come from textFromValue
        self.setRange(low, high)
        self.setStepType(QDoubleSpinBox.AdaptiveDecimalStepType)
        self.setKeyboardTracking(False)         # "0.5" is not 0, then 0.5

    def textFromValue(self, value: float) -> str:  # noqa: N802 (Qt's name)
        return f"{value:.{self.SIGNIFICANT}g}"


class Vec3Field(QWidget):
    """Three spin boxes (x, y, z). It keeps the value set exactly: an edit of one box changes that
    component alone (the others are not read back rounded to the boxes' decimals, which turned a
    tabletop scene's 0.0016 m/s wind into 0 when another component was edited).

    ``stacked``: the boxes one under another, each the field's whole width (a position's
    "x -12345.678" was cut to "x -12345.6" by three boxes in a row in the inspector at 1280x720,
    as Blender stacks a location's X, Y and Z); else side by side (directions, speeds: short).
    Either way ``layout()`` is a row, so a widget added to it (a key button) goes on the right."""

    edited = Signal(tuple, bool)

    def __init__(self, low=-1e6, high=1e6, decimals=3, step=0.1, parent=None, stacked=False):
        super().__init__(parent)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        boxes = layout
        if stacked:
            boxes = QVBoxLayout()
            layout.addLayout(boxes)
        self.spins = []
        for i, axis in enumerate("xyz"):
            spin = NumberBox()
            spin.setRange(low, high)
            spin.setDecimals(decimals)
            spin.setSingleStep(step)
            spin.setKeyboardTracking(False)
            spin.setPrefix(f"{axis} ")
            spin.setMinimumWidth(62)
            spin.valueChanged.connect(lambda v, i=i: self._on_change(i, v))
            boxes.addWidget(spin)
            self.spins.append(spin)
        self._value = self._shown()

    def _shown(self) -> tuple:
        return tuple(float(s.value()) for s in self.spins)

    def set_precision(self, decimals: int, step: float) -> None:
        """Show ``decimals`` decimals and step by ``step`` (a tabletop scene's positions need finer
        boxes than a valley's); the value kept and the design are left as they are (no signal)."""
        for spin, v in zip(self.spins, self._value):
            spin.blockSignals(True)
            spin.setDecimals(decimals)
            spin.setSingleStep(step)
            spin.setValue(v)
            spin.blockSignals(False)

    def value(self) -> tuple:
        return self._value

    def set_value(self, value) -> None:
        for spin, v in zip(self.spins, value):
            set_spin(spin, float(v))
        # kept as given, beyond the boxes' ends too: an edit of y moved a centre at x = 5e8 to the box's 1e6
        self._value = tuple(float(v) for v in value)

    def _on_change(self, i: int, v: float) -> None:
        self._value = self._value[:i] + (float(v),) + self._value[i + 1:]
        self.edited.emit(self._value, True)


class ColorButton(QPushButton):
    """A swatch; clicking opens the colour picker. Colours are (r, g, b) in [0, 1]."""

    edited = Signal(tuple, bool)

    def __init__(self, color=(1.0, 1.0, 1.0), parent=None):
        super().__init__(parent)
        self.setMinimumWidth(64)
        self._color = tuple(color)
        self.clicked.connect(self._pick)
        self.set_value(color)

    def value(self) -> tuple:
        return self._color

    def set_value(self, color) -> None:
        color = tuple(float(c) for c in color)
        if color == self._color and self.text():
            return  # a style sheet set again re-polishes and relays out the whole panel
        self._color = color
        q = QColor.fromRgbF(*[min(max(c, 0.0), 1.0) for c in self._color])
        self.setText(q.name())
        text = "#000" if q.lightnessF() > 0.5 else "#fff"
        self.setStyleSheet(f"QPushButton {{ background: {q.name()}; color: {text}; }}")

    def _pick(self) -> None:
        initial = QColor.fromRgbF(*[min(max(c, 0.0), 1.0) for c in self._color])
        chosen = QColorDialog.getColor(initial, self, "Choose a colour")
        # the picker holds 8 bits a channel: OK on the colour it opened at is no edit (it made 0.66 0.6588,
        # an undo step and an unsaved design for a look at the picker)
        if chosen.isValid() and chosen.rgb() != initial.rgb():
            color = (round(chosen.redF(), 4), round(chosen.greenF(), 4), round(chosen.blueF(), 4))
            if color != self._color:
                self.set_value(color)
                self.edited.emit(color, True)


class FieldRow(QWidget):
    """A field with no layout of its own (a colour swatch) in a row that has one, where app/keying.py
    puts its key button; it shows a value through the field's ``set_value``."""

    def __init__(self, field, parent=None):
        super().__init__(parent)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(field, 1)
        self.field = field

    def set_value(self, value) -> None:
        self.field.set_value(value)


class DocumentPanel(QWidget):
    """Base of the dock panels: the document they edit and a vertical layout with the panels' margins."""

    def __init__(self, document, parent=None):
        super().__init__(parent)
        self.document = document
        self.box = QVBoxLayout(self)
        self.box.setContentsMargins(4, 4, 4, 4)


def show_optional(field, value, check=None) -> None:
    """Show an optional number (None: off): ``check`` ticked when it is set (without a signal),
    ``field`` enabled then and showing it (left as it was while off, to come back when ticked)."""
    if check is not None and check.isChecked() != (value is not None):
        check.blockSignals(True)
        check.setChecked(value is not None)
        check.blockSignals(False)
    field.setEnabled(value is not None)
    if value is not None:
        field.set_value(value)


def set_spin(spin, value: float) -> None:
    """Show ``value`` in a spin box without a signal; nothing at all if it shows that value already, or
    while the user types in it (:func:`being_typed`: a keyed field follows the time while playing, and
    each refresh wiped the keys typed between two refreshes; Enter commits what is typed)."""
    if being_typed(spin):
        return
    if spin.value() == round(float(value), spin.decimals()) and spin.minimum() <= value <= spin.maximum():
        return
    spin.blockSignals(True)
    spin.setValue(value)
    spin.blockSignals(False)


def set_text(widget, text: str) -> None:
    """setText only when the text differs (a label or line edit set again repaints, and may relayout);
    a line edit then shows the text's beginning (setText leaves the cursor, and the view, at its end)."""
    if widget.text() != text:
        widget.setText(text)
        if isinstance(widget, QLineEdit):
            widget.setCursorPosition(0)


def set_title(box, title: str) -> None:
    """setTitle only when it differs (a group box's new title relays out everything in it). ``title``
    as written: an ``&`` (a term named 'R&D') is shown, not taken for an Alt letter ('point: RD', and
    Alt+D, the Design menu's, went to the group box)."""
    title = menu_text(title)
    if box.title() != title:
        box.setTitle(title)


def _nice_step(span: float) -> float:
    if span <= 0 or not math.isfinite(span):
        return 0.1
    return 10 ** math.floor(math.log10(span / 100))
