"""A new user's first hour in the editor: New from preset (the gallery), Design > Fit to scene (one undo
step), Help > Quick start, and a tooltip on every control."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import (QAbstractButton, QAbstractItemView, QAbstractSlider, QAbstractSpinBox, QApplication,
                               QComboBox, QLineEdit, QMessageBox, QScrollBar, QTabBar, QWidget)

import fogcore
from fogcore.presets import PRESETS, instantiate

from app.preset_gallery import THUMBNAIL_SIZE, PresetGallery, thumbnail_path
from app.quick_start import STEPS, quick_start_html

SCENES = Path(__file__).resolve().parents[2] / "scenes"
CONTROLS = (QAbstractButton, QAbstractSpinBox, QComboBox, QAbstractSlider, QLineEdit, QAbstractItemView)
COMPOSITES = ("NumberField", "Vec3Field")
"""Fields made of several controls (a slider and a spin box...): one tooltip on the field covers its parts."""


@pytest.fixture
def small_scene(tmp_path):
    """A 20 cm box as the scene file (a product shot)."""
    path = tmp_path / "product.stl"
    trimesh.creation.box(extents=(0.2, 0.2, 0.2)).export(path)
    return path


def test_gallery_shows_every_preset_with_its_thumbnail(qtbot):
    gallery = PresetGallery("the test scene")
    qtbot.addWidget(gallery)
    names = [gallery.list.item(i).data(Qt.UserRole) for i in range(gallery.list.count())]
    assert names == list(PRESETS)
    for i, name in enumerate(names):
        assert thumbnail_path(name).exists(), f"{thumbnail_path(name)}: run scripts/preset_thumbnails.py"
        icon = gallery.list.item(i).icon()
        assert not icon.isNull() and icon.availableSizes()[0].width() >= THUMBNAIL_SIZE.width()
        assert gallery.list.item(i).toolTip() == PRESETS[name].summary
    gallery.list.setCurrentRow(2)
    assert gallery.chosen() == names[2] and PRESETS[names[2]].summary in gallery.summary.text()


def test_new_from_preset_is_fitted_to_the_open_scene(window, small_scene, monkeypatch):
    assert window.open_scene(small_scene)
    bounds = window.view.scene.bounds
    monkeypatch.setattr(PresetGallery, "exec", lambda self: (self.list.setCurrentRow(3), PresetGallery.Accepted)[1])
    assert window.new_from_preset()
    name = list(PRESETS)[3]
    assert window.document.design == instantiate(name, bounds, window.view.scene.camera().eye)   # seen from it
    assert window.document.path == "" and window.document.undo_stack.count() == 0
    # Fit to scene right after is nothing to do: the preset already fits
    window.fit_to_scene()
    assert window.document.undo_stack.count() == 0
    assert "already fits" in window.statusBar().currentMessage()


def test_cancelling_the_gallery_keeps_the_design(window, monkeypatch):
    before = window.document.design
    monkeypatch.setattr(PresetGallery, "exec", lambda self: PresetGallery.Rejected)
    assert not window.new_from_preset()
    assert window.document.design is before


def _fit_through_the_menu(window) -> str:
    """Design > Fit to Scene as the user picks it (the menu's action), the status bar's message after."""
    design_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&Design")
    next(a for a in design_menu.actions() if a.text() == "&Fit to Scene").trigger()
    QTest.qWait(0)
    return window.statusBar().currentMessage()


def test_fit_to_scene_says_when_the_max_distance_walls_off_the_scene(window, tmp_path):
    """Figure 7 (patterns alone, max distance 1000) over a site 40 000 units wide (millimetres) "already fits":
    a pattern may be as fine as it likes. But beyond 1000 units everything is the fog's colour, a wall of
    fog over most of the site, and the message said nothing of it. Now it says so and changes nothing;
    with the max distance raised past the site's width the note goes."""
    path = tmp_path / "site.stl"
    trimesh.creation.box(extents=(40000.0, 3000.0, 40000.0)).export(path)
    assert window.open_design(SCENES / "fig7-polynomials.json") and window.open_scene(path)
    design = window.document.design
    message = _fit_through_the_menu(window)
    assert message == ("The design already fits the scene; its max distance (1000) is under the scene's width "
                       "(4e+04), so everything farther is fully fogged: raise Max distance in the Fog settings if "
                       "that is not meant")
    assert window.document.design is design and window.document.undo_stack.count() == 0
    window.document.apply(replace(design, max_distance=50000.0), "max distance")
    assert _fit_through_the_menu(window) == "The design already fits the scene"


def test_fit_to_scene_twice_is_one_undo_step_and_the_second_changes_nothing(window, small_scene, tmp_path):
    """The sample design (tens of metres of fog) over a 20 cm box: the first fit maps it (one undo step),
    the second finds it fits and says so, pushing nothing; saved and reopened it still fits."""
    original = window.document.design
    assert window.open_scene(small_scene)
    bounds = window.view.scene.bounds
    fitted = fogcore.fit_design(original, bounds)
    assert fitted != original
    assert "lengths x" in _fit_through_the_menu(window)
    assert window.document.design == fitted and window.document.undo_stack.count() == 1
    assert window.document.undo_stack.undoText() == "Fit to scene"
    current = window.document.design
    assert "already fits the scene" in _fit_through_the_menu(window)
    assert window.document.design is current and window.document.undo_stack.count() == 1
    window.document.undo_stack.undo()
    assert window.document.design is original
    _fit_through_the_menu(window)  # the undone design is the original again: the same fit
    assert window.document.design == fitted and window.document.undo_stack.count() == 1
    window.document.undo_stack.undo()
    window.document.undo_stack.redo()
    assert window.document.design == fitted
    # no memory of the fit is needed: the saved file, reopened over the scene, already fits
    window.document.save(tmp_path / "fitted.json")
    assert window.open_design(tmp_path / "fitted.json")
    assert "already fits the scene" in _fit_through_the_menu(window)
    assert window.document.undo_stack.count() == 0 and window.document.design == fitted


def test_fit_to_scene_without_a_scene_says_what_to_do(window):
    before = window.document.design
    window.fit_action.trigger()
    assert window.document.design is before and "Open a scene first" in window.statusBar().currentMessage()


def test_quick_start_shows_five_steps(window, qtbot):
    assert len(STEPS) == 5
    html = quick_start_html()
    for words in ("Open Scene", "New from Preset", "Fit to Scene", "Inspector", "Save", "Export"):
        assert words in html
    shown = []

    def close_it():
        box = QApplication.activeModalWidget()
        shown.append(box.text() if isinstance(box, QMessageBox) else None)
        box.close()

    QTimer.singleShot(100, close_it)
    window.quick_start_action.trigger()
    assert shown == [html]


def test_quick_start_says_how_a_z_up_model_stands_up():
    """Its first step said "OBJ, PLY and STL work too" and nothing of the up axis: a CAD part or an
    STL opened so lies on its side under a height fog across it. It names the Open Scene dialog's
    box and the choice as the dialog shows them."""
    from app.scene_dialog import UP_CHOICES, SceneFileDialog

    dialog = SceneFileDialog(None, "", "")
    label = dialog.layout().itemAtPosition(dialog.layout().rowCount() - 1, 0).widget().text().rstrip(":")
    z_up = next(text for text, up in UP_CHOICES if up == "z").split(" (")[0]
    assert f"{label} to {z_up}" in quick_start_html()          # "Up axis to Z up"


def controls_without_tooltips(root: QWidget, skip: QWidget | None = None) -> list[str]:
    """Controls under ``root`` with no tooltip of their own nor of the field they are part of, or a
    tooltip that only repeats their label. Not counted: Qt's own parts of widgets (object names
    ``qt_*``: a spin box's line edit, a dock's float button), scroll bars, the parts of a combo box,
    spin box or tab bar (its popup list, its line edit; the scroll arrows of the docks' tabs), and
    everything under ``skip``."""
    missing = []
    for widget in root.findChildren(QWidget):
        if (not isinstance(widget, CONTROLS) or isinstance(widget, QScrollBar)
                or widget.objectName().startswith("qt_")):
            continue
        parents, parent = [], widget.parentWidget()
        while parent is not None and parent is not root:
            parents.append(parent)
            parent = parent.parentWidget()
        if skip is not None and skip in parents or any(isinstance(p, (QComboBox, QAbstractSpinBox, QTabBar))
                                                            for p in parents):
            continue
        tip = widget.toolTip() or next((p.toolTip() for p in parents if type(p).__name__ in COMPOSITES
                                        and p.toolTip()), "")
        label = widget.text() if hasattr(widget, "text") and callable(widget.text) else ""
        if not tip.strip() or tip.strip() == str(label).strip():
            missing.append(f"{type(widget).__name__} {label!r} in {' < '.join(type(p).__name__ for p in parents[:4])}")
    return missing


def test_every_control_of_the_main_window_has_a_tooltip(window):
    """The term inspector's per-family fields included: they get theirs from the field registry."""
    window.show()
    assert controls_without_tooltips(window) == []
    assert len(window.findChildren(QAbstractSpinBox)) > 20  # the walk sees the panels' fields


def test_the_tooltip_check_finds_a_control_without_one(window):
    window.global_panel.max_opacity.setToolTip("")
    assert controls_without_tooltips(window, skip=window.inspector.stack) != []


def test_gallery_controls_have_tooltips(qtbot):
    gallery = PresetGallery("the test scene")
    qtbot.addWidget(gallery)
    assert controls_without_tooltips(gallery) == []


def test_presets_thumbnails_are_renders_of_the_bundled_scene():
    """Each thumbnail is an image of the countryside with fog: not blank, not one colour."""
    from PIL import Image

    for name in PRESETS:
        image = np.asarray(Image.open(thumbnail_path(name)).convert("RGB"), dtype=float)
        assert image.shape[0] >= THUMBNAIL_SIZE.height() and image.std() > 5


def test_fit_to_a_scene_too_large_for_the_format_says_why_and_changes_nothing(window, tmp_path):
    """A scene 1e12 units wide would put the fog's lengths beyond the format's bounds (1e9)."""
    path = tmp_path / "planet.stl"
    trimesh.creation.box(extents=(1e12, 1e10, 1e12)).export(path)
    window.open_scene(path)
    before, steps = window.document.design, window.document.undo_stack.count()
    window.fit_action.trigger()
    message = window.statusBar().currentMessage()
    assert window.document.design is before and window.document.undo_stack.count() == steps
    assert message.startswith("Cannot fit the design: ") and "it must be" in message and "fit scales lengths" in message


def test_new_from_preset_on_a_scene_too_large_for_the_format_says_why_in_one_line(window, tmp_path, monkeypatch):
    """Design > New from Preset on a 1e12-unit scene raised a DesignError out of the menu action; now one
    error box names the scene and the bound (Fit to Scene's and ``fogdesign new``'s words) and the design stays."""
    path = tmp_path / "planet.stl"
    trimesh.creation.box(extents=(1e12, 1e10, 1e12)).export(path)
    window.open_scene(path)
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a: shown.append((title, text))))
    before = window.document.design
    assert window.new_from_preset(next(iter(PRESETS))) is False
    assert window.document.design is before
    assert len(shown) == 1, shown
    title, text = shown[0]
    assert title == "Cannot make a design from the preset" and "\n" not in text, text
    assert text.startswith("planet.stl: ") and "it must be" in text and "fit scales lengths" in text, text
