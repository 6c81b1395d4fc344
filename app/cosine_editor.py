"""Cosine terms: wavelength, phase and direction (as numbers and as azimuth/elevation sliders),
a warning when the cosines can drive the density negative, and a button that adds
a layered set of random-direction cosines with an octave spectrum."""
from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSpinBox, QWidget

from fogcore import Cosine, validation

from .fields import NumberField, set_text
from .term_editor import TermEditor, number_field, tooltip


def negativity_warning(design) -> str:
    """The validator's density warning, or '' when the density stays >= 0."""
    bound = validation.density_lower_bound(design)
    if bound >= 0:
        return ""
    try:
        for warning in validation.validate(design):
            if warning.path == "/terms":
                return warning.message
    except Exception:  # noqa: BLE001 - the sampled check needs fogcore.integrals
        pass
    return (f"the density may go negative: the terms' minima sum to {bound:.4g} per unit; "
            "a constant of at least that much keeps it >= 0")


def octave_cosines(base: Cosine, count: int, seed: int | None = None) -> list[Cosine]:
    """``count`` cosines, wavelength halving and weight halving per octave, random
    horizontal-ish directions and phases; the first octave is one wavelength below ``base``."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(1, count + 1):
        azimuth = rng.uniform(0, 2 * math.pi)
        elevation = rng.uniform(-0.25, 0.25)
        d = (math.cos(elevation) * math.cos(azimuth), math.sin(elevation), math.cos(elevation) * math.sin(azimuth))
        out.append(Cosine(weight=round(base.weight / 2 ** i, 8), wind=base.wind,
                          name=f"octave {i}", direction=tuple(round(x, 6) for x in d),
                          wavelength=round(base.wavelength / 2 ** i, 6),
                          phase=round(float(rng.uniform(-math.pi, math.pi)), 6)))
    return out


class CosineEditor(TermEditor):
    kind = "cosine"

    def __init__(self, document, parent=None):
        super().__init__(document, parent)
        self.wavelength = self.number("wavelength")
        phase = self.family.field("phase")  # radians in the file, degrees here
        self.phase = number_field(phase.ui, tooltip(phase).replace("[rad]", "[deg here, rad in the file]"))
        self.phase.edited.connect(lambda v, f: self.commit("phase", f, phase=math.radians(v)))
        self.form.addRow(phase.ui.label, self.phase)
        self.azimuth = NumberField(-180, 180, 0, decimals=1, suffix=" deg")
        self.azimuth.setToolTip("The direction's heading in degrees: 0 = +x, 90 = +z (sets the direction)")
        self.azimuth.edited.connect(lambda v, f: self._on_angles(f))
        self.form.addRow("Azimuth", self.azimuth)
        self.elevation = NumberField(-90, 90, 0, decimals=1, suffix=" deg")
        self.elevation.setToolTip("The direction's angle above the horizontal in degrees (sets the direction)")
        self.elevation.edited.connect(lambda v, f: self._on_angles(f))
        self.form.addRow("Elevation", self.elevation)
        self.direction = self.vector("direction")
        self.warning = QLabel()
        self.warning.setWordWrap(True)
        self.warning.setStyleSheet("color: #b00;")
        self.form.addRow(self.warning)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        self.octaves = QSpinBox()
        self.octaves.setRange(1, 8)
        self.octaves.setValue(4)
        self.octaves.setSuffix(" octaves")
        self.octaves.valueChanged.connect(lambda n: self.octaves.setSuffix(" octave" if n == 1 else " octaves"))
        self.octaves.setToolTip("How many layered cosines the button below adds")
        self.add_octaves = QPushButton("Add layered cosines")
        self.add_octaves.setToolTip("Adds cosines in random directions, each half the wavelength and weight "
                                    "of the one before, starting from this one")
        self.add_octaves.clicked.connect(self._on_add_octaves)
        h.addWidget(self.octaves)
        h.addWidget(self.add_octaves, 1)
        self.form.addRow("Detail", row)
        self._check = QTimer(self)
        self._check.setSingleShot(True)
        self._check.setInterval(120)
        self._check.timeout.connect(self._update_warning)

    def show_term(self, index, term):
        super().show_term(index, term)
        self.wavelength.set_value(term.wavelength)
        self.phase.set_value(math.degrees(term.phase))
        x, y, z = term.direction
        self.azimuth.set_value(math.degrees(math.atan2(z, x)))
        self.elevation.set_value(math.degrees(math.asin(max(-1.0, min(1.0, y)))))
        self.direction.set_value(term.direction)
        self._check.start()

    def _update_warning(self):
        text = negativity_warning(self.document.design)
        set_text(self.warning, ("Warning: " + text) if text else "")
        self.warning.setVisible(bool(text))

    def _on_angles(self, final):
        a, e = math.radians(self.azimuth.value()), math.radians(self.elevation.value())
        d = (round(math.cos(e) * math.cos(a), 9), round(math.sin(e), 9), round(math.cos(e) * math.sin(a), 9))
        self.commit("direction", final, "Change direction", direction=d)

    def _on_add_octaves(self):
        base = self.document.design.terms[self.index]
        self.document.add_terms(octave_cosines(base, self.octaves.value()), self.index + 1,
                                f"Add {self.octaves.value()} octave cosines")
