"""The wind panel: a compass dial for the direction, the speed and the vertical part, at the current time.

Conventions: the dial's angle is the heading the wind blows towards in the ground
plane, 0 degrees along +x and 90 degrees along +z (clockwise seen from above, y
up); the dial draws 0 at its bottom, labelled ``+x``, and 90 on its left, labelled ``+z``
(QDial's minimum is at the bottom, its values clockwise). ``speed`` is the ground-plane speed
sqrt(vx^2 + vz^2) in m/s and ``up`` the vertical velocity vy. The panel shows the velocity at the view state's time.

Editing: with no wind keys the edit changes ``wind.velocity``; with keys it
changes the key at the current time, or adds one there (auto-key on; off: it
asks). The key button adds or removes a key at the current time, marked as the fields' key buttons
(◆ a key here, ◇ keys elsewhere, + none). Every change
is a command on the document's undo stack (a dial or spin drag is one step).
"""
from __future__ import annotations

import dataclasses
import math

from PySide6.QtCore import QEvent, QPointF, QRectF, Qt
from PySide6.QtGui import QPainter
from PySide6.QtWidgets import (QDial, QFormLayout, QHBoxLayout, QLabel, QMessageBox, QPushButton, QStyle,
                               QStyleOptionSlider, QWidget)

from fogcore.format_fields import MAX_SPEED
from fogcore.keyframes import delete_key, set_wind_key, wind_key_at

from .camera import scene_length_precision
from .fields import NumberBox, being_typed, figure_decimals, set_spin
from .key_marks import key_mark

MAX_GROUND_SPEED = MAX_SPEED * math.sqrt(2.0)
"""The fastest ground speed a design holds (m/s): both horizontal components at the format's bound."""


def heading_speed_up(velocity) -> tuple[float, float, float]:
    """(heading degrees in [0, 360), ground speed, vertical speed) of a velocity (vx, vy, vz)."""
    vx, vy, vz = (float(v) for v in velocity)
    return math.degrees(math.atan2(vz, vx)) % 360.0, math.hypot(vx, vz), vy


def velocity_of(heading: float, speed: float, up: float) -> tuple[float, float, float]:
    """The velocity (vx, vy, vz) of a heading (degrees), ground speed and vertical speed, to a
    nanometre per second: cos(90 deg) is 6e-17 in floating point, and the file showed it. Each
    component stops at the format's bound, +-MAX_SPEED (as a box typed past its range does)."""
    a = math.radians(heading)
    vx, vz = (min(max(round(speed * f(a), 9), -MAX_SPEED), MAX_SPEED) + 0.0 for f in (math.cos, math.sin))
    return vx, float(up), vz


DIAL_SIZE = 96
"""The compass dial's face, px across."""
AXES = (("+x", 0), ("+z", 90))
"""The dial's axis labels and the headings (degrees) they stand at."""


class CompassDial(QDial):
    """A wrapping QDial of headings 0 to 359 degrees, its face DIAL_SIZE px across with the axes' labels
    (AXES) outside it, where the dial points at their headings: its heading reads without the tooltip."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setRange(0, 359)
        self.setWrapping(True)
        self.setNotchesVisible(True)
        self._margin = max(self.fontMetrics().horizontalAdvance(text) for text, _h in AXES) + 4
        self.setFixedSize(DIAL_SIZE + 2 * self._margin, DIAL_SIZE + 2 * self._margin)

    def axis_labels(self) -> list[tuple[str, QRectF]]:
        """(text, rect) of each axis label: centred on the line from the dial's centre through where
        the dial points at its heading, in the margin around the face. The face is centred in the
        widget, as QDial reads a press by its angle about the centre, so the mouse is as before."""
        centre, out = QRectF(self.rect()).center(), []
        radius = DIAL_SIZE / 2 + self._margin / 2
        metrics = self.fontMetrics()
        for text, heading in AXES:
            a = 2 * math.pi * (heading - self.minimum()) / (self.maximum() - self.minimum())
            at = centre + QPointF(-math.sin(a), math.cos(a)) * radius      # the minimum down, clockwise
            w, h = metrics.horizontalAdvance(text) + 2, metrics.height()
            out.append((text, QRectF(at.x() - w / 2, at.y() - h / 2, w, h)))
        return out

    def paintEvent(self, event):  # noqa: N802 - Qt's name
        option = QStyleOptionSlider()
        self.initStyleOption(option)
        m = self._margin
        option.rect = self.rect().adjusted(m, m, -m, -m)
        p = QPainter(self)
        self.style().drawComplexControl(QStyle.CC_Dial, option, p, self)
        p.setPen(self.palette().text().color())
        for text, rect in self.axis_labels():
            p.drawText(rect, Qt.AlignCenter, text)
        p.end()


class WindPanel(QWidget):
    """Direction dial, speed, vertical speed, and a key button; reads and edits the wind at ``view.t``."""

    def __init__(self, document, view, auto_key=None, parent=None):
        super().__init__(parent)
        self.document, self.view = document, view
        self.auto_key = auto_key          # a QCheckBox (the timeline's), or None: always add keys
        layout = QHBoxLayout(self)
        self.dial = CompassDial()
        self.dial.setToolTip("Heading the wind blows towards: 0 = +x, 90 = +z (seen from above)")
        layout.addWidget(self.dial, 0, Qt.AlignTop)   # beside its fields in a tall tab, not half-way down
        form = QFormLayout()
        self.heading = QLabel()
        self._still_heading = None   # the dial's heading while there is no horizontal wind to hold it
        form.addRow("Heading", self.heading)
        self.speed = _spin(0.0, MAX_GROUND_SPEED, " m/s")
        self.speed.setToolTip("Horizontal wind speed at the current time (scene units per second, here m/s)")
        form.addRow("Speed", self.speed)
        self.up = _spin(-MAX_SPEED, MAX_SPEED, " m/s")
        self.up.setToolTip("Vertical wind speed at the current time (scene units per second, + is up)")
        self._scene_decimals = 4          # until the scene says (_follow_scene)
        form.addRow("Vertical", self.up)
        self.key_button = QPushButton()       # its text: refresh
        self.key_button.setCheckable(True)
        self.key_button.clicked.connect(self._on_key_button)
        form.addRow("", self.key_button)
        layout.addLayout(form)
        self._dial_held = False           # the mouse is down on the dial: its edits are one drag
        self._drag_answer = None          # auto-key off: the answer to "add a key?" for this dial drag
        self.dial.installEventFilter(self)
        self.dial.valueChanged.connect(lambda v: self._edit(not self._dial_held, heading=v))
        self.dial.sliderReleased.connect(self._on_dial_released)
        self.speed.valueChanged.connect(lambda v: self._edit(True, speed=v))
        self.up.valueChanged.connect(lambda v: self._edit(True, up=v))
        document.fields_changed.connect(lambda names: "wind" in names and self.refresh())
        view.time_changed.connect(lambda _t: self.refresh())
        view.scene_changed.connect(self._follow_scene)
        self._follow_scene(view.scene)

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 - Qt's name
        """A press on the dial starts a drag before QDial moves to the point pressed (it says
        sliderPressed only after that first move, which was an undo step of its own)."""
        if watched is self.dial and event.type() == QEvent.MouseButtonPress and event.button() == Qt.LeftButton:
            self._dial_held, self._drag_answer = True, None
        return False

    def _on_dial_released(self) -> None:
        self._dial_held = False
        self.document.end_merge()

    def _follow_scene(self, scene) -> None:
        """The speeds in the scene's length decimals, at least 2, or more where the wind needs them
        (:func:`~app.fields.figure_decimals` of its speed: 1.24 m/s over the valley, a 20 cm
        tabletop's 0.0012 m/s: 4, over any scene); the design is left as it is (no signal)."""
        self._scene_decimals = max(2, scene_length_precision(scene)[0])
        self.refresh()

    def _velocity_with(self, heading=None, speed=None, up=None) -> tuple[float, float, float]:
        """The design's velocity at the view's time with only the part given changed: the boxes
        show it rounded (and the dial in whole degrees), so rebuilding it from all of them would
        also change the parts not edited (a 2 mm/s wind shown as 0.00 became 0)."""
        vx, vy, vz = (float(v) for v in self.document.design.wind.velocity_at(self.view.t))
        if up is not None:
            return vx, float(up), vz
        old_heading, old_speed, _ = heading_speed_up((vx, vy, vz))
        if old_speed == 0.0 and self._still_heading is not None:
            old_heading = self._still_heading           # the heading turned to before the speed was given
        return velocity_of(old_heading if heading is None else heading, old_speed if speed is None else speed, vy)

    def refresh(self) -> None:
        wind = self.document.design.wind
        heading, speed, up = heading_speed_up(wind.velocity_at(self.view.t))
        if speed == 0.0 and self._still_heading is not None:
            heading = self._still_heading
        elif speed != 0.0:
            self._still_heading = None
        decimals = figure_decimals(math.hypot(speed, up), self._scene_decimals)
        self.dial.blockSignals(True)
        self.dial.setValue(int(round(heading)) % 360)
        self.dial.blockSignals(False)
        for box, value in ((self.speed, speed), (self.up, up)):
            if not being_typed(box):          # (set_spin leaves a box being typed in alone too)
                box.blockSignals(True)
                box.setDecimals(decimals)
                box.blockSignals(False)
            set_spin(box, value)
        self.heading.setText(f"{heading:.0f} deg" + ("  (keyed)" if wind.keys else ""))
        keyed = wind_key_at(self.document.design, self.view.t) is not None
        self.key_button.setChecked(keyed)     # marked as the fields' key buttons: checked alone hardly showed
        self.key_button.setText(f"{key_mark(keyed, bool(wind.keys))} Key")
        self.key_button.setToolTip(("Remove the wind key at" if keyed else "Add a wind key at") + " the current time")

    def _edit(self, final: bool, **part) -> None:
        """Apply an edit of one part of the wind. Turning the dial with no horizontal wind changes no
        velocity: the panel keeps the heading (dial and label) for the speed given next."""
        design, t = self.document.design, self.view.t
        if "heading" in part and heading_speed_up(design.wind.velocity_at(t))[1] == 0.0:
            self._still_heading = float(part["heading"])
            self.refresh()
            return
        velocity = self._velocity_with(**part)
        merge = None if final else "wind-dial"
        if not design.wind.keys:
            new = dataclasses.replace(design, wind=dataclasses.replace(design.wind, velocity=velocity))
            self.document.apply(new, "Change wind", merge=merge)
            return
        if wind_key_at(design, t) is None and not self._may_add_key(t):
            self.refresh()
            return
        self.document.apply(set_wind_key(design, t, velocity), f"Wind key at {t:g} s", merge=merge)

    def _may_add_key(self, t: float) -> bool:
        """Auto-key on, or the user says yes; asked once per dial drag (each step of it asked again)."""
        if self.auto_key is None or self.auto_key.isChecked():
            return True
        if self._dial_held and self._drag_answer is not None:
            return self._drag_answer
        answer = QMessageBox.question(self, "Add a wind key?", f"The wind has no key at {t:g} s. Add one?",
                                      QMessageBox.Yes | QMessageBox.No, QMessageBox.Yes) == QMessageBox.Yes
        if self._dial_held:
            self._drag_answer = answer
        return answer

    def _on_key_button(self) -> None:
        design, t = self.document.design, self.view.t
        ref = wind_key_at(design, t)
        if ref is not None:
            self.document.apply(delete_key(design, ref), f"Remove wind key at {t:g} s")
        else:
            self.document.apply(set_wind_key(design, t, design.wind.velocity_at(t)), f"Wind key at {t:g} s")


def _spin(low: float, high: float, suffix: str) -> NumberBox:
    spin = NumberBox()
    spin.setRange(low, high)
    spin.setDecimals(4)                   # until the scene says (WindPanel._follow_scene): a tabletop's is mm/s
    spin.setStepType(NumberBox.AdaptiveDecimalStepType)
    spin.setSuffix(suffix)
    spin.setKeyboardTracking(False)
    return spin
