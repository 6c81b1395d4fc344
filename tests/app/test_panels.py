"""Each panel against a document, both directions: widget -> command -> model, model -> widget."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest

from app.cosine_editor import CosineEditor, negativity_warning
from app.curve_widget import CurveWidget
from app.global_panel import GlobalPanel
from app.inspector import FieldsEditor, InspectorPanel
from app.terminfo import half_radius
from app.poly_editor import PolynomialEditor
from app.term_list import TermListPanel


def test_global_panel_both_directions(qtbot, document, view):
    panel = GlobalPanel(document, view)
    qtbot.addWidget(panel)
    panel.max_distance.spin.setValue(250.0)
    assert document.design.max_distance == 250.0
    document.set_fields("x", max_distance=777.0)
    assert panel.max_distance.value() == 777.0
    panel.has_sky.setChecked(True)
    assert document.design.sky_distance is not None
    panel.ins_group.setChecked(True)
    assert document.design.inscattering is not None
    panel.ins_strength.spin.setValue(1.5)
    assert document.design.inscattering.strength == 1.5
    document.undo_stack.undo()
    assert panel.ins_strength.value() == 0.5
    panel.method.setCurrentIndex(panel.method.findData("pixel"))
    assert view.settings.method == "pixel"
    panel.fog_size.setCurrentIndex(panel.fog_size.findData("full"))
    assert view.settings.fog_size == "full"
    view.set_render(aa=True)
    assert panel.aa.isChecked()


def test_colour_picker_sets_the_fog_colour(qtbot, document, view, monkeypatch):
    from PySide6.QtGui import QColor
    from PySide6.QtWidgets import QColorDialog

    panel = GlobalPanel(document, view)
    qtbot.addWidget(panel)
    monkeypatch.setattr(QColorDialog, "getColor", staticmethod(lambda *a, **k: QColor.fromRgbF(1.0, 0.0, 0.0)))
    panel.fog_color.click()
    assert document.design.fog_color == (1.0, 0.0, 0.0)


def _answer_the_dialog(qtbot, key):
    """Press ``key`` in the next modal dialog, as a user does once it is up."""
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    def press():
        dialog = QApplication.activeModalWidget()
        if dialog is None:
            QTimer.singleShot(50, press)
            return
        QTest.keyClick(QApplication.focusWidget() or dialog, key)

    QTimer.singleShot(0, press)


@pytest.mark.parametrize("key", [Qt.Key_Return, Qt.Key_Escape])
def test_the_colour_picker_closed_without_a_change_edits_nothing(qtbot, document, view, key):
    """The picker holds 8 bits a channel: Enter (OK) on the colour it opened at set the fog colour
    0.82 to 0.8196, an undo step and a modified design for a look at the picker. OK without a change,
    like Esc, leaves the design as it was."""
    panel = GlobalPanel(document, view)
    qtbot.addWidget(panel)
    before, steps = document.design.fog_color, document.undo_stack.count()
    assert before == (0.82, 0.84, 0.88)
    _answer_the_dialog(qtbot, key)
    panel.fog_color.click()
    assert document.design.fog_color == before and document.undo_stack.count() == steps


def test_slider_drag_is_one_undo_step(qtbot, document, view):
    panel = GlobalPanel(document, view)
    qtbot.addWidget(panel)
    slider = panel.max_opacity.slider
    slider.setSliderDown(True)
    for v in (900, 800, 700, 600):
        slider.setValue(v)
    slider.setSliderDown(False)
    slider.sliderReleased.emit()
    assert document.undo_stack.count() == 1
    assert document.design.max_opacity == pytest.approx(0.6)
    document.undo_stack.undo()
    assert document.design.max_opacity == 1.0


def test_term_list_add_remove_reorder_enable_rename(qtbot, document, view):
    panel = TermListPanel(document, view)
    qtbot.addWidget(panel)
    assert panel.list.count() == 5
    panel.list.setCurrentRow(1)
    assert document.selected == 1
    panel.add("sphere")
    assert document.design.terms[2].type == "sphere" and panel.list.count() == 6
    panel.duplicate_button.click()
    assert document.design.terms[3].type == "sphere"
    panel.up_button.click()
    assert document.selected == 2
    panel.remove_button.click()
    assert panel.list.count() == 6
    panel.list.item(0).setCheckState(Qt.Unchecked)
    assert not document.design.terms[0].enabled
    panel.list.item(0).setText("base haze")
    assert document.design.terms[0].name == "base haze"
    document.undo_stack.undo()
    assert panel.list.item(0).text() == "constant 1"
    document.edit_term(0, enabled=True)
    assert panel.list.item(0).checkState() == Qt.Checked


def test_delete_in_the_term_list_removes_the_selected_term_undoably(qtbot, document, view):
    """The list's tooltip says Delete removes a term: typed in the list it does, one undo step."""
    panel = TermListPanel(document, view)
    qtbot.addWidget(panel)
    with qtbot.waitExposed(panel):
        panel.show()
    with qtbot.waitActive(panel):
        panel.activateWindow()
    before = document.design
    panel.list.setCurrentRow(2)
    panel.list.setFocus()
    qtbot.waitUntil(panel.list.hasFocus, timeout=5000)
    QTest.keyClick(panel.list, Qt.Key_Delete)
    assert panel.list.count() == 4 and document.design.terms == before.terms[:2] + before.terms[3:]
    document.undo_stack.undo()
    assert document.design == before


def test_inspector_common_fields_and_visibility(qtbot, document, view):
    panel = InspectorPanel(document, view)
    qtbot.addWidget(panel)
    document.select(0)
    assert "978" in panel.common.visibility_label.text()  # 3.912 / 0.004
    panel.common.visibility.spin.setValue(100.0)
    assert document.design.terms[0].weight == pytest.approx(0.03912)
    panel.common.wind.spin.setValue(0.5)
    assert document.design.terms[0].wind == 0.5
    document.edit_term(0, weight=0.3912)
    assert panel.common.weight.value() == pytest.approx(0.3912)
    assert "10.0 m" in panel.common.visibility_label.text()


@pytest.mark.parametrize("kind", ["constant", "cosine", "polynomial", "point", "line", "sphere", "height", "gaussian"])
def test_inspector_shows_an_editor_for_every_type(qtbot, document, view, kind):
    from app.term_defaults import new_term

    panel = InspectorPanel(document, view)
    qtbot.addWidget(panel)
    document.add_term(new_term(kind, view.scene))
    assert panel.current_editor().kind == kind
    assert panel.common.isVisibleTo(panel)


def test_cosine_editor(qtbot, document):
    editor = CosineEditor(document)
    qtbot.addWidget(editor)
    editor.show_term(2, document.design.terms[2])
    editor.wavelength.spin.setValue(120.0)
    assert document.design.terms[2].wavelength == 120.0
    editor.phase.spin.setValue(90.0)
    assert document.design.terms[2].phase == pytest.approx(math.pi / 2)
    editor.azimuth.spin.setValue(90.0)
    d = document.design.terms[2].direction
    assert d[2] == pytest.approx(1.0) and abs(d[0]) < 1e-6
    n = len(document.design.terms)
    editor.add_octaves.click()
    assert len(document.design.terms) == n + editor.octaves.value()
    assert document.undo_stack.count() == 4
    waves = [t.wavelength for t in document.design.terms[3:3 + editor.octaves.value()]]
    assert waves == sorted(waves, reverse=True) and waves[0] == pytest.approx(60.0)


def test_cosine_negativity_warning(document):
    assert negativity_warning(document.design) == ""
    document.edit_term(2, weight=1.0)
    assert "negative" in negativity_warning(document.design)


def test_potential_editor_half_radius(qtbot, document, view):
    editor = FieldsEditor(document, view, "point")
    qtbot.addWidget(editor)
    term = document.design.terms[4]
    editor.show_term(4, term)
    assert editor.derived[0][1].value() == pytest.approx(math.sqrt(1.0 / 0.05), rel=1e-3)
    editor.derived[0][1].spin.setValue(2.0)
    assert document.design.terms[4].d == pytest.approx(0.25)
    assert half_radius(document.design.terms[4]) == pytest.approx(2.0)
    editor.fields["center"].spins[1].setValue(7.0)
    assert document.design.terms[4].center == (10.0, 7.0, -5.0)


def test_a_sphere_half_radius_inside_its_core_is_refused_and_the_box_says_the_term_s(qtbot, document, view):
    """A sphere's density is flat inside its radius: a half-density radius there sets no d; the box
    kept the refused 3 m while the fog's stayed 11.2 m."""
    from fogcore import Sphere

    document.add_term(Sphere(weight=0.05, center=(0.0, 1.0, 0.0), radius=5.0, c=1.0, d=0.01))
    index = len(document.design.terms) - 1
    editor = FieldsEditor(document, view, "sphere")
    qtbot.addWidget(editor)
    editor.show_term(index, document.design.terms[index])
    box = editor.derived[0][1]
    shown = box.value()
    assert shown == pytest.approx(math.sqrt(25.0 + 100.0), rel=1e-3)
    steps = document.undo_stack.count()
    box.spin.setValue(3.0)
    assert document.design.terms[index].d == 0.01 and document.undo_stack.count() == steps
    assert box.value() == pytest.approx(shown)


def shown_polynomial_editor(qtbot, document, size=None):
    """A shown polynomial editor on the sample's polynomial (term 3)."""
    editor = PolynomialEditor(document)
    qtbot.addWidget(editor)
    if size:
        editor.resize(*size)
    editor.show()
    editor.show_term(3, document.design.terms[3])
    return editor


def test_polynomial_curve_drag_clamps_and_merges(qtbot, document):
    editor = shown_polynomial_editor(qtbot, document, (420, 500))
    curve = editor.curve
    handle = curve.handle_positions()[1]                    # control 0.1 (a drag that ends where it began
    below = QPointF(handle.x(), curve.height() - 2.0)       # leaves no step: control 2 is 0 already)
    qtbot.mousePress(curve, Qt.LeftButton, pos=handle.toPoint())
    qtbot.mouseMove(curve, pos=QPointF(handle.x(), handle.y() - 20).toPoint())
    qtbot.mouseMove(curve, pos=below.toPoint())
    qtbot.mouseRelease(curve, Qt.LeftButton, pos=below.toPoint())
    control = document.design.terms[3].control
    assert control[1] == 0.0  # clamped at 0 without "allow negative"
    assert document.undo_stack.count() == 1
    editor.allow_negative.setChecked(True)
    qtbot.mousePress(curve, Qt.LeftButton, pos=curve.handle_positions()[1].toPoint())
    qtbot.mouseRelease(curve, Qt.LeftButton, pos=below.toPoint())
    assert document.design.terms[3].control[1] < 0


def test_polynomial_degree_up_down_keeps_the_curve(qtbot, document):
    from fogcore import bernstein

    editor = PolynomialEditor(document)
    qtbot.addWidget(editor)
    term = document.design.terms[3]
    editor.show_term(3, term)
    q = np.linspace(-1, 1, 33)
    editor.degree_up.click()
    up = document.design.terms[3]
    assert len(up.control) == 6
    assert np.allclose(bernstein.evaluate(up.control, q), bernstein.evaluate(term.control, q))
    editor.show_term(3, up)  # the inspector does this on every change
    editor.degree_down.click()
    assert np.allclose(document.design.terms[3].control, term.control)


def test_polynomial_degree_down_gives_the_cores_values(qtbot, document):
    """The editor lowers the degree with fogcore.bernstein (the reference), not a twin of its own:
    [0.8, 0.1, 0, 0.4, 0.8] -> [0.8, -0.1619, 0.2381, 0.8] (an L2 fit with the ends kept)."""
    from fogcore import bernstein

    editor = PolynomialEditor(document)
    qtbot.addWidget(editor)
    term = document.design.terms[3]
    assert term.control == (0.8, 0.1, 0.0, 0.4, 0.8)
    editor.allow_negative.setChecked(True)
    editor.show_term(3, term)
    editor.degree_down.click()
    down = np.array(document.design.terms[3].control)
    assert np.allclose(down, bernstein.reduce_degree(term.control), atol=1e-12)
    assert down[1] == pytest.approx(-0.161905, abs=1e-6)  # the editor's old twin gave -0.165714
    editor.allow_negative.setChecked(False)  # without negatives: the same fit, clamped at 0
    document.undo_stack.undo()
    editor.show_term(3, document.design.terms[3])
    editor.degree_down.click()
    assert np.allclose(document.design.terms[3].control, np.maximum(bernstein.reduce_degree(term.control), 0.0))
    editor.show_term(3, document.design.terms[3])
    editor.degree_up.click()
    assert np.allclose(document.design.terms[3].control,
                       bernstein.elevate(np.maximum(bernstein.reduce_degree(term.control), 0.0)))


def test_polynomial_seam_warning_and_fields(qtbot, document):
    editor = shown_polynomial_editor(qtbot, document)
    assert not editor.seam.isVisible()
    document.edit_term(3, control=(0.8, 0.1, 0.0, 0.4, 0.2))
    editor.show_term(3, document.design.terms[3])
    assert editor.seam.isVisible() and "do not meet" in editor.seam.text()
    editor.half_width.spin.setValue(12.0)
    assert document.design.terms[3].half_width == (12.0,)
    editor.axis_kind.setCurrentText("z")
    assert document.design.terms[3].axes == ((0.0, 0.0, 1.0),)
    editor.tiling.setCurrentIndex(editor.tiling.findData("none"))
    assert document.design.terms[3].tiling == "none"


def test_polynomial_editor_warns_when_the_degrees_make_it_slow(qtbot, document):
    editor = PolynomialEditor(document)
    qtbot.addWidget(editor)
    editor.show()
    cube = tuple(tuple(tuple(1.0 for _ in range(12)) for _ in range(12)) for _ in range(12))
    document.edit_term(3, axes=((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)), half_width=(40.0,) * 3,
                       offset=(0.0,) * 3, control=cube)
    editor.show_term(3, document.design.terms[3])
    assert editor.seam.isVisible() and "will be slow" in editor.seam.text()
    small = tuple(tuple(tuple(1.0 for _ in range(3)) for _ in range(3)) for _ in range(3))
    document.edit_term(3, control=small)
    editor.show_term(3, document.design.terms[3])
    assert not editor.seam.isVisible()


def test_polynomial_two_axes_grid_paint_and_edit(qtbot, document):
    editor = shown_polynomial_editor(qtbot, document, (420, 600))
    editor.dims.setCurrentIndex(1)
    term = document.design.terms[3]
    assert len(term.axes) == 2 and np.asarray(term.control).shape == (5, 2)
    editor.show_term(3, term)
    grid = editor.grid
    editor.brush.setValue(2.5)
    a, b = grid.cell_pos(0, 0).toPoint(), grid.cell_pos(1, 1).toPoint()
    qtbot.mousePress(grid, Qt.LeftButton, pos=a)
    qtbot.mouseMove(grid, pos=b)
    qtbot.mouseRelease(grid, Qt.LeftButton, pos=b)
    control = np.asarray(document.design.terms[3].control)
    assert control[1, 1] == 2.5 and control[0, 0] == 2.5
    editor.show_term(3, document.design.terms[3])
    grid.selected = (4, 0)
    editor.cell.setValue(0.75)
    assert np.asarray(document.design.terms[3].control)[4, 0] == 0.75


def test_the_number_of_axes_is_one_undo_step_named_in_english(qtbot, document):
    editor = shown_polynomial_editor(qtbot, document, (420, 600))
    editor.dims.setCurrentIndex(1)
    assert document.undo_stack.undoText() == "Use 2 axes"
    editor.show_term(3, document.design.terms[3])
    editor.dims.setCurrentIndex(0)   # it read "Undo Use 1 axes" in the Edit menu
    assert document.undo_stack.undoText() == "Use 1 axis" and len(document.design.terms[3].axes) == 1


def test_curve_widget_alone(qtbot):
    curve = CurveWidget()
    qtbot.addWidget(curve)
    curve.set_curve([1, 0, 1], 10.0, 0.0, "periodic", False)
    curve.resize(300, 200)
    curve.show()
    curve.repaint()
    assert len(curve.handle_positions()) == 3


def test_terms_add_over_a_preset_adds_a_share_of_its_fog_not_a_second_fog(qtbot, view):
    """Terms > Add... over a preset fitted to the scene washed the view out: the new term had, alone,
    a visibility of the scene's width. It now gets fogcore.new_terms' share of the design's fog."""
    from app.document import Document
    from fogcore.families import family
    from fogcore.new_terms import new_term
    from fogcore.presets import instantiate
    from fogcore.scene import load_scene

    scene = load_scene(Path(__file__).resolve().parents[2] / "scenes" / "countryside.json")
    view.set_scene(scene)
    view.set_time(3.0)
    design = instantiate("valley-morning-mist", scene.bounds, scene.camera().eye)
    document = Document(design)
    panel = TermListPanel(document, view)
    qtbot.addWidget(panel)
    panel.add("constant")
    added = document.design.terms[document.selected]
    assert added == new_term("constant", scene.bounds, design, scene.camera().eye, 3.0)
    low, high = scene.bounds
    assert added.weight < family("constant").new_term((low + high) / 2, float(np.max(high - low))).weight / 4


def test_a_curve_drag_after_an_undo_took_its_term_away_edits_nothing(qtbot, window):
    """Ctrl+Z while a control point is held: the undone Duplicate took the polynomial away and the
    point term took its index; the drag's next moves raised TypeError (Point has no 'control')."""
    window.resize(1280, 800)
    with qtbot.waitExposed(window):
        window.show()
    doc = window.document
    doc.duplicate_term(3)
    assert doc.selected == 4
    curve = window.inspector.editors["polynomial"].curve
    qtbot.waitUntil(curve.isVisible)
    a = curve.handle_positions()[1].toPoint()
    qtbot.mousePress(curve, Qt.LeftButton, pos=a)
    qtbot.mouseMove(curve, pos=a + QPoint(0, -20))
    assert doc.undo_stack.count() == 2
    window.undo_action.trigger()
    window.undo_action.trigger()
    point = doc.design.terms[4]
    qtbot.mouseMove(curve, pos=a + QPoint(0, -40))
    qtbot.mouseRelease(curve, Qt.LeftButton, pos=a + QPoint(0, -40))
    assert doc.design.terms[4] == point and doc.undo_stack.index() == 0 and len(doc.design.terms) == 5


def test_refused_edits_say_why_on_the_status_bar(window):
    """A zero direction typed into a cosine, and a sphere's half-density radius inside its core, were
    put back without a word (the inspector had no way to the status line): now Document.notice says
    what was refused and what the term keeps, and the window shows it."""
    from fogcore import Sphere

    doc = window.document
    kinds = [t.type for t in doc.design.terms]
    doc.select(kinds.index("cosine"))
    before = doc.design.terms[kinds.index("cosine")].direction
    steps = doc.undo_stack.count()
    window.inspector.editors["cosine"].direction.edited.emit((0.0, 0.0, 0.0), True)
    assert doc.design.terms[kinds.index("cosine")].direction == before and doc.undo_stack.count() == steps
    message = window.statusBar().currentMessage()
    assert message.startswith("Direction: (0, 0, 0) has no direction; the term keeps (") and "refused" not in message
    doc.add_term(Sphere(weight=0.05, center=(0.0, 1.0, 0.0), radius=5.0, c=1.0, d=0.01))
    doc.select(len(doc.design.terms) - 1)
    box = window.inspector.editors["sphere"].derived[0][1]
    box.edited.emit(3.0, True)
    assert doc.design.terms[-1].d == 0.01
    assert window.statusBar().currentMessage() == ("Half-density radius 3 m refused: it must be more than the "
                                                   "sphere's radius, 5 m (inside it the density is flat)")
