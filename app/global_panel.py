"""The design's global settings (veil colour, distances, opacity, in-scattering, wind)
and the render settings of the viewport (method, fog texture size, anti-aliasing)."""
from __future__ import annotations

import dataclasses
import math

from PySide6.QtWidgets import QCheckBox, QComboBox, QFormLayout, QGroupBox

from fogcore import Inscattering
from fogcore.format_fields import MAX_SPEED

from .camera import scene_length_precision
from .document import FOG_SETTING_LABELS
from .fields import (ColorButton, DocumentPanel, FieldRow, NumberField, TextBox, Vec3Field, figure_decimals,
                     set_text, show_optional)

FOG_SIZES = [("128 x 128", (128, 128)), ("256 x 256", (256, 256)), ("512 x 512", (512, 512)),
             ("1024 x 1024", (1024, 1024)), ("full resolution", "full")]
METHODS = [("texture (a fog texture)", "texture"),        # short: the method box's tooltip says more
           ("pixel (exact per pixel)", "pixel"),
           ("adaptive (refined lattice)", "adaptive"),
           ("vertex (per vertex)", "vertex")]

WIND_TIP = ("Wind velocity (x, y, z; scene units per second, here m/s): each term drifts with it times its "
            "wind factor")

KEYED_WIND_TIP = ("The wind has keys: this is its velocity at the current time (m/s); change it in the Wind "
                  "panel, which adds or edits the key there, and move or delete keys on the timeline")


class GlobalPanel(DocumentPanel):
    """The design's global fields (undoable, through the document) and the view state's render settings."""

    FIELDS = frozenset({"name", "fog_color", "max_distance", "sky_distance", "start_distance", "max_opacity",
                        "wind", "inscattering"})
    """The design fields this panel shows: it redraws only when one of them changed."""

    def __init__(self, document, view, parent=None):
        super().__init__(document, parent)
        self.view = view
        layout = self.box

        fog = QGroupBox("Fog")
        form = QFormLayout(fog)
        self.name = TextBox()   # Esc drops the typing
        self.name.setPlaceholderText("design name")
        self.name.setToolTip("The design's name, saved in its file (the window title shows the file's name)")
        self.name.editingFinished.connect(self._on_name_edit)
        form.addRow("Name", self.name)
        self.fog_color = ColorButton()
        self.fog_color.setToolTip("Colour of the fog veil (linear RGB, 0 to 1): what a fully fogged point turns to")
        self.fog_color.edited.connect(lambda v, f: self._set("fog_color", f, v))
        self.fog_color_row = FieldRow(self.fog_color)    # (its key button at the row's end)
        form.addRow("Colour", self.fog_color_row)
        self.max_distance = self._far_distance(
            form, "Max distance", "max_distance",
            "Beyond this distance from the eye everything is fully fogged (scene units, here metres)")
        self.has_sky = QCheckBox("sky at a distance (else fully fogged)")
        self.has_sky.setToolTip("On: the sky is fogged as a surface at the sky distance; off: the sky is the fog colour")
        self.has_sky.toggled.connect(self._on_sky_toggle)
        form.addRow("", self.has_sky)
        self.sky_distance = self._far_distance(
            form, "Sky distance", "sky_distance",
            "How far away the sky counts as, for the fog in front of it (scene units, here metres)")
        self.start_distance = NumberField(0, 1e6, 0, slider_high=500, decimals=2, suffix=" m")
        self.start_distance.setToolTip("The fog starts this far from the eye; nearer is clear (scene units, here metres)")
        self.start_distance.edited.connect(lambda v, f: self._set("start_distance", f, v))
        form.addRow("Start distance", self.start_distance)
        self.max_opacity = NumberField(0, 1, 1, decimals=3)
        self.max_opacity.setToolTip("The most the fog hides: transmittance never falls below 1 - max opacity "
                                    "(0 to 1, no unit)")
        self.max_opacity.edited.connect(lambda v, f: self._set("max_opacity", f, v))
        form.addRow("Max opacity", self.max_opacity)
        self.wind = Vec3Field(-MAX_SPEED, MAX_SPEED, decimals=4, step=0.5)    # a tabletop scene blows mm/s
        self._wind_precision = (4, 0.5)   # (decimals, step) until the scene says (_follow_scene)
        self.wind.setToolTip(WIND_TIP)
        self.wind.edited.connect(self._on_wind_edit)
        form.addRow("Wind (m/s)", self.wind)
        view.scene_changed.connect(self._follow_scene)
        self._follow_scene(view.scene)
        layout.addWidget(fog)

        self.ins_group = QGroupBox("In-scattering (glow towards the sun)")
        self.ins_group.setCheckable(True)
        self.ins_group.setToolTip("A glow in the fog towards the sun: fog colour + strength * colour * "
                                  "cos(angle to the sun)^exponent")
        self.ins_group.toggled.connect(self._on_ins_toggle)
        form = QFormLayout(self.ins_group)
        self.ins_color = ColorButton()
        self.ins_color.setToolTip("Colour of the glow towards the sun (linear RGB, 0 to 1)")
        self.ins_color.edited.connect(lambda v, f: self._set_ins("color", f, v))
        self.ins_color_row = FieldRow(self.ins_color)
        form.addRow("Colour", self.ins_color_row)
        self.ins_strength = NumberField(0, 100, 0.5, slider_high=4, decimals=3)
        self.ins_strength.setToolTip("How bright the glow is where one looks at the sun (0: none; no unit)")
        self.ins_strength.edited.connect(lambda v, f: self._set_ins("strength", f, v))
        form.addRow("Strength", self.ins_strength)
        self.ins_exponent = NumberField(0.01, 10000, 8, log=True, slider_low=0.5, slider_high=256, decimals=2)
        self.ins_exponent.setToolTip("How tight the glow is round the sun: the power of cos(angle) "
                                     "(larger: a smaller halo; no unit)")
        self.ins_exponent.edited.connect(lambda v, f: self._set_ins("exponent", f, v))
        form.addRow("Exponent", self.ins_exponent)
        layout.addWidget(self.ins_group)

        render = QGroupBox("Rendering (viewport only, not saved)")
        form = QFormLayout(render)
        self.method = QComboBox()
        self.method.setToolTip("How the viewport computes the fog: closed form per fog texel (texture), per pixel, "
                               "per pixel from a lattice refined where it would be off (adaptive), or per vertex "
                               "(the paper's 4.2 and 4.3); not saved in the design")
        for label, key in METHODS:
            self.method.addItem(label, key)
        # its longest label would set the whole left dock's minimum width
        self.method.setSizeAdjustPolicy(QComboBox.AdjustToMinimumContentsLengthWithIcon)
        self.method.setMinimumContentsLength(24)
        self.method.currentIndexChanged.connect(lambda: view.set_render(method=self.method.currentData()))
        form.addRow("Method", self.method)
        self.fog_size = QComboBox()
        self.fog_size.setToolTip("Texels of the fog texture (texture and vertex methods): larger is sharper and "
                                 "slower; not saved in the design")
        for label, key in FOG_SIZES:
            self.fog_size.addItem(label, key)
        self.fog_size.currentIndexChanged.connect(lambda: view.set_render(fog_size=self.fog_size.currentData()))
        form.addRow("Fog texture", self.fog_size)
        self.aa = QCheckBox("anti-aliasing")
        self.aa.setToolTip("Average the depth map down to the fog texture first (the paper's anti-aliasing); "
                           "not saved in the design")
        self.aa.toggled.connect(lambda on: view.set_render(aa=on))
        form.addRow("", self.aa)
        self.bilateral = QCheckBox("bilateral upsampling")
        self.bilateral.setToolTip("Depth-aware upsampling of the fog texture (no halos at silhouettes); off: plain "
                                  "bilinear; not saved in the design")
        self.bilateral.toggled.connect(lambda on: view.set_render(bilateral=on))
        form.addRow("", self.bilateral)
        self.progressive = QCheckBox("interactive preview")
        self.progressive.setToolTip("While a slider, a handle or the camera moves, draw quick frames (a quarter of "
                                    "the pixels and of the fog texels), then the full frame once input stops")
        self.progressive.toggled.connect(view.set_progressive)
        form.addRow("", self.progressive)
        layout.addWidget(render)
        layout.addStretch(1)

        document.fields_changed.connect(self._on_fields_change)
        view.settings_changed.connect(self._on_settings_change)
        view.time_changed.connect(lambda _t: self.document.design.wind.keys and self._show_wind())
        view.progressive_changed.connect(self._on_progressive_change)
        self._on_design_change(document.design)
        self._on_settings_change(view.settings)
        self._on_progressive_change(view.progressive)

    def _far_distance(self, form, label: str, name: str, tip: str) -> NumberField:
        """A row for a distance from the eye out to 1e7 scene units (a log slider, 1 to 1e5 m), editing ``name``."""
        field = NumberField(0.01, 1e7, 1000, log=True, slider_low=1, slider_high=1e5, decimals=2, suffix=" m")
        field.setToolTip(tip)
        field.edited.connect(lambda v, f: self._set(name, f, v))
        form.addRow(label, field)
        return field

    # --- model -> widgets ------------------------------------------------------

    def _on_fields_change(self, names) -> None:
        if names & self.FIELDS:
            self._on_design_change(self.document.design)

    def _on_design_change(self, design) -> None:
        if not self.name.isModified():      # not over the user's uncommitted typing
            set_text(self.name, design.name)
        self.fog_color.set_value(design.fog_color)
        self.max_distance.set_value(design.max_distance)
        show_optional(self.sky_distance, design.sky_distance, self.has_sky)
        self.start_distance.set_value(design.start_distance)
        self.max_opacity.set_value(design.max_opacity)
        self._show_wind()
        ins = design.inscattering
        self.ins_group.blockSignals(True)
        self.ins_group.setChecked(ins is not None)
        self.ins_group.blockSignals(False)
        shown = ins or Inscattering()
        self.ins_color.set_value(shown.color)
        self.ins_strength.set_value(shown.strength)
        self.ins_exponent.set_value(shown.exponent)

    def _show_wind(self) -> None:
        """The wind as the viewport draws it: with keys, the velocity at the view's time (the box
        is read-only then; the Wind panel edits the keys)."""
        wind = self.document.design.wind
        velocity = wind.velocity_at(self.view.t) if wind.keys else wind.velocity
        floor, step = self._wind_precision     # the scene's, or more where the wind needs them
        self.wind.set_precision(figure_decimals(math.hypot(*velocity), floor), step)
        self.wind.set_value(velocity)
        self.wind.setEnabled(not wind.keys)
        self.wind.setToolTip(KEYED_WIND_TIP if wind.keys else WIND_TIP)

    def _on_settings_change(self, settings) -> None:
        for combo, value in ((self.method, settings.method), (self.fog_size, settings.fog_size)):
            combo.blockSignals(True)
            index = next((i for i in range(combo.count()) if combo.itemData(i) == value), 0)
            combo.setCurrentIndex(max(index, 0))
            combo.blockSignals(False)
        for box, on in ((self.aa, settings.aa), (self.bilateral, settings.bilateral)):
            _check(box, on)

    def _on_progressive_change(self, on: bool) -> None:
        _check(self.progressive, on)

    # --- widgets -> model (commands) -----------------------------------------------

    def _set(self, name, final, value) -> None:
        """The fog setting ``name`` (a design field) set to ``value``, its undo step named as its track is."""
        self._set_fields(FOG_SETTING_LABELS[f"/{name}"], name, final, **{name: value})

    def _set_fields(self, what, key, final, **fields) -> None:
        self.document.set_fields(f"Change {what}", merge=("global", key), **fields)
        if final:
            self.document.end_merge()

    def _follow_scene(self, scene) -> None:
        """The distances and the wind (m/s) in the scene's length precision, at least 2 decimals (a
        20 cm tabletop, whose sky distance is 0.30 m and wind 1.2 mm/s: 4); the wind in more where its
        speed needs them (:func:`~app.fields.figure_decimals`)."""
        decimals, step = scene_length_precision(scene)
        for field in (self.max_distance, self.sky_distance, self.start_distance):
            field.set_decimals(max(2, decimals))
        self._wind_precision = (max(2, decimals), min(0.5, 5.0 * step))   # 1.20 m/s, a tabletop's 0.0012
        self._show_wind()

    def _on_name_edit(self) -> None:
        self.name.setModified(False)
        if self.name.text() != self.document.design.name:
            self.document.set_fields("Rename design", name=self.name.text())

    def _on_sky_toggle(self, on: bool) -> None:
        value = self.sky_distance.value() if on else None
        self.document.set_fields("Sky distance " + ("on" if on else "off"), sky_distance=value)

    def _on_wind_edit(self, velocity, final) -> None:
        wind = dataclasses.replace(self.document.design.wind, velocity=tuple(velocity))
        self.document.set_fields("Change wind", wind=wind)

    def _on_ins_toggle(self, on: bool) -> None:
        ins = Inscattering(self.ins_color.value(), self.ins_strength.value(), self.ins_exponent.value()) if on else None
        self.document.set_fields("In-scattering " + ("on" if on else "off"), inscattering=ins)

    def _set_ins(self, name, final, value) -> None:
        """In-scattering's field ``name`` (color, strength, exponent) set to ``value``."""
        ins = self.document.design.inscattering or Inscattering()
        self._set_fields(FOG_SETTING_LABELS[f"/inscattering/{name}"], "ins." + name, final,
                         inscattering=dataclasses.replace(ins, **{name: value}))


def _check(box, on) -> None:
    """Tick a check box without its signal."""
    box.blockSignals(True)
    box.setChecked(bool(on))
    box.blockSignals(False)
