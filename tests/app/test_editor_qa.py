"""Regressions found by driving the editor as an artist would (QA pass)."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt

import fogcore
from fogcore import Line, Point

from app.term_defaults import new_term


def _design_with(*terms):
    return fogcore.FogDesign(name="qa", terms=tuple(terms))


def test_inspector_editor_never_wider_than_its_box(qtbot):
    """Switching between editors of different widths left the stack at the widest one's width
    (adjustSize), so the line editor's fields ran past the inspector's right edge, clipped."""
    from app.document import Document
    from app.mainwindow import MainWindow

    design = _design_with(fogcore.Constant(weight=0.01),
                          Line(weight=0.02, point=(30.469, 1.05, -100.0), direction=(0, 0, 1), c=1, d=0.02),
                          Point(weight=0.02, center=(-45.4, 7.2, 47.4), c=1, d=0.05))
    w = MainWindow(Document(design))
    qtbot.addWidget(w)
    with qtbot.waitExposed(w):
        w.show()
    inspector = w.inspector
    for index in (0, 1, 2, 1, 0, 1):
        w.document.select(index)
        qtbot.wait(30)
        inner = inspector.details.contentsRect().width()
        assert inspector.stack.width() <= inner, (index, inspector.stack.width(), inner)
        assert inspector.stack.geometry().right() <= inspector.details.width()
    # and the box still fits the shown editor's height, not the tallest editor's
    w.document.select(0)
    qtbot.wait(30)
    assert inspector.stack.height() < inspector.editors["line"].sizeHint().height()


@pytest.mark.parametrize("kind, field", [("cosine", "wavelength"), ("sphere", "radius"), ("gaussian", "sigma"),
                                         ("point", "c"), ("line", "c")])
def test_typing_zero_never_makes_an_invalid_design(qtbot, kind, field):
    """Qt rounds a spin box's minimum to its decimals: 1e-4 shown with 3 decimals became 0, so
    typing 0 set wavelength (radius, sigma, c) to 0: a ZeroDivisionError in the renderer and a
    file that Save wrote and Open then refused."""
    from app.document import Document
    from app.inspector import InspectorPanel
    from app.view_state import ViewState

    document = Document(_design_with(new_term(kind)))
    panel = InspectorPanel(document, ViewState())
    qtbot.addWidget(panel)
    spin = panel.current_editor().fields[field].spin
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), "0")
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)
    assert getattr(document.design.terms[0], field) > 0
    fogcore.loads(fogcore.dumps(document.design))  # what Save writes, Open reads


def test_polynomial_half_width_zero_stays_valid(qtbot):
    from app.document import Document
    from app.inspector import InspectorPanel
    from app.view_state import ViewState

    document = Document(_design_with(new_term("polynomial")))
    panel = InspectorPanel(document, ViewState())
    qtbot.addWidget(panel)
    spin = panel.current_editor().half_width.spin
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), "0")
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)
    assert document.design.terms[0].half_width[0] > 0
    fogcore.loads(fogcore.dumps(document.design))


def test_making_a_line_finite_gives_it_a_real_length(qtbot):
    """Ticking "segment of finite length" on an infinite line set length = 0 (the disabled field's
    rounded minimum): the line vanished and the design could no longer be saved and reopened."""
    from app.document import Document
    from app.inspector import InspectorPanel
    from app.view_state import ViewState

    document = Document(_design_with(Line(weight=0.02, point=(0, 1, 0), direction=(0, 0, 1), c=1, d=0.02)))
    panel = InspectorPanel(document, ViewState())
    qtbot.addWidget(panel)
    editor = panel.current_editor()
    editor.toggles["length"].click()
    length = document.design.terms[0].length
    assert length is not None and length >= 1.0
    fogcore.loads(fogcore.dumps(document.design))
    document.edit_term(0, "longer", length=42.0)
    editor.toggles["length"].click()
    assert document.design.terms[0].length is None
    editor.toggles["length"].click()  # ticked again: the length it had comes back
    assert document.design.terms[0].length == 42.0


@pytest.mark.parametrize("content", ['{"mesh": "nope.glb"}', '{"format": "fogdesign"', ""])
def test_scene_errors_name_the_file_once(qtbot, tmp_path, monkeypatch, content):
    """The scene loader's messages start with the path; the editor put it in front again
    ("/x/s.json: /x/s.json: /mesh: ...")."""
    from PySide6.QtWidgets import QMessageBox

    from app.mainwindow import MainWindow

    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _p, _t, text, *a, **k: errors.append(text)))
    w = MainWindow()
    qtbot.addWidget(w)
    path = tmp_path / ("scene.json" if content else "empty.ply")
    path.write_text(content)
    assert not w.open_scene(str(path))
    assert len(errors) == 1 and errors[0].count(str(path)) == 1, errors
    assert "\n" not in errors[0]


def test_readout_names_the_view_not_a_quality(qtbot):
    """The readout ended with the view's key, so a preview frame read "preview 1/2 ... final"."""
    from app.document import Document
    from app.view_state import ViewState
    from app.viewport import Viewport

    document = Document(_design_with(fogcore.Constant(weight=0.01)))
    view = ViewState()
    vp = Viewport(document, view)
    qtbot.addWidget(vp)
    assert vp.readout_text("preview").endswith("final image")
    assert not vp.readout_text("full").endswith(" final")
    view.set_render(view="density_slice", slice_axis="x", slice_value=12.5)
    assert vp.readout_text("full").endswith("density slice x = 12.5 m")


def test_readout_refresh_alone_never_renders_a_frame(qtbot, window):
    """The readout's exact figures come in a while after the last frame; when the new text was
    shorter, the label shrank, Qt repainted the viewport under it and paintGL rendered the whole
    frame again (an extra full frame after edits, now and then: the flaky one-frame test)."""
    window.resize(900, 600)
    with qtbot.waitExposed(window):
        window.show()
    vp = window.viewport
    qtbot.waitUntil(lambda: vp.frames > 0, timeout=10000)
    vp._ms["full"] = 12345.6
    vp.request_frame()  # a frame is coming anyway: the label may take its size now
    qtbot.waitUntil(lambda: vp._ms["full"] != 12345.6, timeout=5000)
    qtbot.wait(50)
    vp._readout_timer.stop()
    frames = vp.frames
    vp._ms["full"] = 1.0  # a much shorter text, set with no frame coming
    vp._refresh_readout()
    qtbot.wait(150)
    assert vp.frames == frames
    assert "1.0 ms" in vp.readout.text()


def test_lowering_the_degree_keeps_the_curve_non_negative(qtbot):
    """Degree - on (1, 0.2, 0, 0.2, 1) gave (1, -0.03, -0.03, 1): negative density with "allow
    negative" off, and the editor then ticked "allow negative" by itself."""
    from app.document import Document
    from app.inspector import InspectorPanel
    from app.view_state import ViewState

    document = Document(_design_with(new_term("polynomial")))
    panel = InspectorPanel(document, ViewState())
    qtbot.addWidget(panel)
    editor = panel.current_editor()
    assert not editor.allow_negative.isChecked()
    for _ in range(3):
        editor.degree_down.click()
        assert min(document.design.terms[0].control) >= 0
    assert not editor.allow_negative.isChecked()
    editor.allow_negative.setChecked(True)
    for _ in range(3):
        editor.degree_up.click()
    document.undo_stack.undo()
    document.undo_stack.undo()
    document.undo_stack.undo()
    document.edit_term(0, control=(1.0, 0.2, 0.0, 0.2, 1.0))
    editor.degree_down.click()  # allowed now: the nearest curve as it is
    assert min(document.design.terms[0].control) < 0


def test_curve_axis_labels_stay_inside_the_widget(qtbot):
    """The outermost tile-boundary labels were centred on the plot's edges: '60.54' was cut off."""
    from app.curve_widget import CurveWidget

    widget = CurveWidget()
    qtbot.addWidget(widget)
    widget.resize(420, 240)
    widget.set_curve([1.0, 0.2, 0.0, 0.2, 1.0], 20.18, 0.0, "periodic", False)
    labels = widget.x_labels()
    assert [t for _r, t in labels][-1] == "60.54"
    for rect, _text in labels:
        assert rect.left() >= 0 and rect.right() <= widget.width()


def test_three_axis_polynomial_fits_the_inspector(qtbot):
    """With 3 axes the slice box sat beside brush and selected: the page's minimum width went past
    the inspector's and its right edge (fields, the seam warning) was cut off. The two seam
    warnings also ran together as "...equal.; The tiles...". """
    from app.document import Document
    from app.mainwindow import MainWindow

    design = _design_with(new_term("polynomial"))
    w = MainWindow(Document(design))
    qtbot.addWidget(w)
    with qtbot.waitExposed(w):
        w.show()
    editor = w.inspector.current_editor()
    editor.dims.setCurrentIndex(2)
    qtbot.wait(30)
    area = w.inspector.parentWidget().parentWidget()
    assert w.inspector.minimumSizeHint().width() <= area.viewport().width()
    assert w.inspector.stack.geometry().right() <= w.inspector.details.width()
    assert editor.slice.isVisible()
    editor.dims.setCurrentIndex(1)
    assert not editor.slice.isVisible()
    w.document.edit_term(0, control=((3.0, 1.0), (0.2, 0.2), (0.0, 0.0), (0.2, 0.2), (1.0, 1.0)))
    text = editor.seam.text()
    assert ".;" not in text and text.count("do not meet") == 2, text


@pytest.mark.needs_renderer
def test_dropping_a_mesh_opens_it_as_the_scene(qtbot, window, tmp_path, monkeypatch):
    """A dropped STL/OBJ/PLY/glTF was taken for a design (it is not JSON): the unsaved-changes
    prompt, then "not a fog design: binary data"; it is the scene the fog is shown on."""
    import trimesh
    from PySide6.QtWidgets import QMessageBox

    questions, errors = [], []
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: questions.append(a) or QMessageBox.Cancel))
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _p, _t, text, *a, **k: errors.append(text)))
    box = trimesh.creation.box(extents=(10, 1, 10))
    window.document.edit_term(0, weight=0.5)  # unsaved changes: a scene must not ask about them
    design = window.document.design
    for name in ("ground.stl", "ground.obj", "ground.ply"):
        path = tmp_path / name
        box.export(path)
        assert window.open_dropped(str(path)), errors
        assert window.view.scene_path == str(path.resolve())
    assert not questions and not errors
    assert window.document.design == design and window.document.is_modified()
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "fogdesign", "terms": [')
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: QMessageBox.Discard))
    assert not window.open_dropped(str(broken))
    assert len(errors) == 1 and "broken.json" in errors[0] and "JSON" in errors[0]


def test_open_scene_dialog_lists_meshes(qtbot, monkeypatch):
    """Open Scene's file dialog showed *.json only, hiding the bare meshes it can open."""
    from app.mainwindow import MainWindow
    from app.scene_dialog import SceneFileDialog

    seen = []
    monkeypatch.setattr(SceneFileDialog, "exec", lambda dialog: seen.append(dialog.nameFilters()) or 0)
    w = MainWindow()
    qtbot.addWidget(w)
    w.open_scene_dialog()
    first = seen[0][0]
    for pattern in ("*.json", "*.glb", "*.gltf", "*.obj", "*.ply", "*.stl"):
        assert pattern in first


def test_the_window_fits_a_1280x720_screen_with_room_for_the_viewport(qtbot, show_active):
    """At 1280 x 720 the window could not be narrower than 1299 px (the render method's longest
    label set the left dock's minimum width to 577 px) and the viewport was squeezed to 320 px,
    its minimum; every term's inspector now leaves the viewport a third of the width."""
    from fogcore.families import FAMILIES

    from app.document import Document
    from app.mainwindow import MainWindow

    w = MainWindow(Document(_design_with(*(new_term(kind) for kind in FAMILIES))))
    qtbot.addWidget(w)
    show_active(w, (1280, 720))
    for index, kind in enumerate(FAMILIES):
        w.document.select(index)
        qtbot.wait(30)
        assert w.minimumSizeHint().width() <= 1280 and w.width() <= 1280, kind
        assert w.viewport.width() >= 1280 / 3, (kind, w.viewport.width())


def _controls(panel):
    """The input controls of ``panel`` that it shows (its shown editor's, not the hidden ones')."""
    from PySide6.QtWidgets import (QAbstractButton, QAbstractSlider, QAbstractSpinBox, QComboBox, QLineEdit,
                                   QListWidget, QWidget)

    kinds = (QAbstractButton, QAbstractSlider, QAbstractSpinBox, QComboBox, QLineEdit, QListWidget)
    return [c for c in panel.findChildren(QWidget) if isinstance(c, kinds) and c.isVisibleTo(panel)
            and not isinstance(c.parent(), QAbstractSpinBox)]       # a spin box's own line edit: the box


def _within(control, frame) -> bool:
    """``control`` is shown, and whole inside widget ``frame`` (an ancestor)."""
    top_left = control.mapTo(frame, control.rect().topLeft())
    bottom_right = control.mapTo(frame, control.rect().bottomRight())
    return control.isVisible() and frame.rect().contains(top_left) and frame.rect().contains(bottom_right)


def _reachable(qtbot, area, control) -> bool:
    """``control`` in scroll area ``area`` can be brought into view whole by scrolling (its vertical
    scroll bar set to show its bottom edge; ensureWidgetVisible shows a spin box's text cursor only)."""
    bar = area.verticalScrollBar()
    bottom = control.mapTo(area.widget(), control.rect().bottomLeft()).y()
    bar.setValue(max(0, bottom + 1 - area.viewport().height()))
    qtbot.wait(5)
    return _within(control, area.viewport())


def _tall_terms():
    """A term of every family, a segment, and a polynomial of three axes (the tallest editor)."""
    from dataclasses import replace

    from fogcore.families import FAMILIES

    line, poly = new_term("line"), new_term("polynomial")
    ones = tuple(tuple((1.0, 1.0, 1.0) for _ in range(3)) for _ in range(3))
    return [new_term(kind) for kind in FAMILIES] + [
        replace(line, length=20.0),
        replace(poly, axes=((0.6, 0.0, 0.8), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)), half_width=(20.0,) * 3,
                offset=(0.0,) * 3, control=ones)]


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080)])
def test_the_viewport_gets_most_of_the_window_and_every_panel_stays_reachable(qtbot, monkeypatch, tmp_path,
                                                                              show_active, size):
    """The Terms and Fog settings on the left and the Inspector on the right left the viewport
    460 x 447 px of a 1280 x 720 window (36 % of its width), 908 of 1728 px at 1920 x 1080's first
    run. One column of docks on the right: the viewport is most of the width and height, and every
    control of every panel (each family's inspector, the Fog settings, the Wind, the Terms, the
    timeline) can be scrolled into view whole; a tall editor scrolls rather than clips."""
    from PySide6.QtWidgets import QDockWidget, QScrollArea

    from app import mainwindow
    from app.document import Document

    monkeypatch.setenv("FOGDESIGN_CONFIG_DIR", str(tmp_path))
    monkeypatch.setattr(mainwindow, "first_run_size", lambda w, h: size)
    terms = _tall_terms()
    w = mainwindow.MainWindow(Document(_design_with(*terms)))
    qtbot.addWidget(w)
    vp = show_active(w, size)
    qtbot.wait(50)
    assert w.size().toTuple() == size
    assert vp.width() >= 0.6 * size[0] and vp.height() >= 0.6 * size[1], (vp.width(), vp.height())
    docks = {d.objectName(): d for d in w.findChildren(QDockWidget)}
    for name in ("Terms", "Timeline"):
        for control in _controls(docks[name].widget()):
            assert _within(control, docks[name]), (name, control)
    for index, term in enumerate(terms):
        w.document.select(index)                    # the Inspector in front, its editor shown
        qtbot.wait(30)
        area = docks["Inspector"].widget()
        assert isinstance(area, QScrollArea) and not docks["Inspector"].visibleRegion().isEmpty()
        controls = _controls(w.inspector)
        assert len(controls) > 3, term.type
        for control in controls:
            assert _reachable(qtbot, area, control), (term.type, control)
    for name in ("Fog settings", "Wind"):
        docks[name].raise_()
        qtbot.wait(30)
        area = docks[name].widget()
        panel = area.widget() if isinstance(area, QScrollArea) else area
        for control in _controls(panel):
            if isinstance(area, QScrollArea):
                assert _reachable(qtbot, area, control), (name, control)
            else:
                assert _within(control, docks[name]), (name, control)
    w.document.undo_stack.setClean()


def test_every_family_s_inspector_fits_the_first_window_on_a_1920x1080_screen(qtbot, monkeypatch, tmp_path,
                                                                            show_active):
    """On a 1920 x 1080 screen (the first window 1728 x 972) the Inspector under the Terms fits every
    family's new term without a scroll bar, a segment's too (a polynomial of three axes scrolls 25 px:
    see the test above); its room for the status bar is taken before the first message."""
    from PySide6.QtWidgets import QDockWidget, QStatusBar

    from app import mainwindow
    from app.document import Document

    monkeypatch.setenv("FOGDESIGN_CONFIG_DIR", str(tmp_path))
    monkeypatch.setattr(mainwindow, "first_run_size", lambda w, h: (1728, 972))
    terms = _tall_terms()[:-1]
    w = mainwindow.MainWindow(Document(_design_with(*terms)))
    qtbot.addWidget(w)
    assert w.findChild(QStatusBar) is not None
    show_active(w, (1728, 972))
    area = w.findChild(QDockWidget, "Inspector").widget()
    for index, term in enumerate(terms):
        w.document.select(index)
        qtbot.wait(30)
        bar = area.verticalScrollBar()
        assert not bar.isVisible() and bar.maximum() == 0, (term.type, bar.maximum())
        assert w.inspector.current_editor().isVisible(), term.type
    w.document.undo_stack.setClean()


def test_position_boxes_show_their_whole_number_at_1280x720(qtbot, show_active):
    """At 1280 x 720 a centre's three boxes side by side were 63 px of text each: "x -12345.678" read
    "x -12345.6". A position's boxes are stacked, each the field's width: 1e7, their end, fits."""
    from dataclasses import replace

    from fogcore.families import FAMILIES

    from app.document import Document
    from app.mainwindow import MainWindow

    far = (-9876543.125, 98765.432, 1e7)                    # 1e7: the end of a position's boxes (its UI)
    terms = []
    for kind in FAMILIES:
        term = new_term(kind)
        positions = [f.name for f in term.family.fields if f.kind == "vec3" and f.fit == "position"]
        terms += [replace(term, **{name: far for name in positions})] if positions else []
    assert len(terms) >= 4                                  # gaussian, point, line, sphere
    w = MainWindow(Document(_design_with(*terms)))
    qtbot.addWidget(w)
    show_active(w, (1280, 720))
    for index, term in enumerate(terms):
        w.document.select(index)
        qtbot.wait(30)
        editor = w.inspector.current_editor()
        for name, field in editor.fields.items():
            if getattr(term, name) != far:
                continue
            assert tuple(spin.value() for spin in field.spins) == far, (term.type, name)
            for spin in field.spins:
                room = spin.lineEdit().width() - 4           # a line edit's own text margins
                assert spin.fontMetrics().horizontalAdvance(spin.text()) <= room, (term.type, spin.text(), room)
    assert w.viewport.width() >= 1280 / 3


def test_editing_one_component_of_a_far_position_keeps_the_others(window):
    """Editing the y of a centre at x = 5e8 (the format holds 1e9, the boxes stop at 1e7) moved it
    to the boxes' end: the field kept its value clamped to them."""
    doc = window.document
    doc.edit_term(4, center=(5e8, 2.0, -5.0))
    doc.select(4)
    field = window.inspector.current_editor().fields["center"]
    field.spins[1].setValue(3.0)
    assert doc.design.terms[4].center == (5e8, 3.0, -5.0)


def test_ctrl_z_in_a_field_undoes_the_design_not_the_text(qtbot, window, show_active):
    """Typing a weight, Enter, then Ctrl+Z (the focus still in the box) did nothing: the spin box
    took the keys for its own text. In the design's name box the line edit's undo put the old
    name back in the box while the design kept the new one (the box lied). The keys now go to
    the design's undo stack from every field."""
    show_active(window, (1600, 900))
    doc = window.document
    doc.select(0)
    before = fogcore.dumps(doc.design)
    spin = window.inspector.common.weight.spin
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, "0.25")
    qtbot.keyClick(spin, Qt.Key_Return)
    assert doc.design.terms[0].weight == 0.25
    after = fogcore.dumps(doc.design)
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    assert fogcore.dumps(doc.design) == before and spin.value() == 0.004
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert fogcore.dumps(doc.design) == after and spin.value() == 0.25
    name = window.global_panel.name
    name.setFocus()
    name.selectAll()
    qtbot.keyClicks(name, "dawn")
    qtbot.keyClick(name, Qt.Key_Return)
    assert doc.design.name == "dawn"
    qtbot.keyClick(name, Qt.Key_Z, Qt.ControlModifier)
    assert doc.design.name == "valley mist" and name.text() == "valley mist"
    assert fogcore.dumps(doc.design) == after
    term_name = window.inspector.common.name                  # and a term's name in the inspector
    term_name.setFocus()
    qtbot.keyClicks(term_name, "haze")
    qtbot.keyClick(term_name, Qt.Key_Return)
    assert doc.design.terms[0].name == "haze"
    qtbot.keyClick(term_name, Qt.Key_Z, Qt.ControlModifier)
    assert doc.design.terms[0].name is None and term_name.text() == ""


def test_slice_boxes_show_the_slice_the_viewport_draws(window):
    """The toolbar's slice axis box showed 'x' while the density slice was across y (the render
    settings' default; the readout said 'density slice y = 0 m'), and picking x there changed
    nothing, as the box already showed it. The boxes follow the render settings."""
    view = window.view
    window.view_combo.setCurrentIndex(window.view_combo.findData("density_slice"))
    assert view.settings.view == "density_slice"
    assert window.slice_axis.currentText() == view.settings.slice_axis == "y"
    window.slice_axis.setCurrentText("x")
    assert view.settings.slice_axis == "x"
    view.set_render(slice_axis="z", slice_value=12.5)       # set elsewhere (a script, a test)
    assert window.slice_axis.currentText() == "z" and window.slice_value.value() == 12.5


def test_the_slice_box_takes_what_render_slice_takes(window):
    """The box stopped at 1e6 m where ``--slice`` (and a term's centre) goes to 1e9: a slice through
    fog at 5e8 could be rendered from the command line but not placed in the editor."""
    from fogcore.families.base import MAX_LENGTH
    from fogcore.render.cli import parse_slice

    for value in (5e8, -MAX_LENGTH, MAX_LENGTH):
        assert parse_slice(f"x={value!r}", "density_slice") == ("x", value)
        window.slice_value.setValue(value)
        assert window.slice_value.value() == value == window.view.settings.slice_value
    assert (window.slice_value.minimum(), window.slice_value.maximum()) == (-MAX_LENGTH, MAX_LENGTH)


def _text_fits_combo(combo, text) -> bool:
    from PySide6.QtWidgets import QStyle, QStyleOptionComboBox

    option = QStyleOptionComboBox()
    combo.initStyleOption(option)
    field = combo.style().subControlRect(QStyle.CC_ComboBox, option, QStyle.SC_ComboBoxEditField, combo)
    return combo.fontMetrics().horizontalAdvance(text) <= field.width()


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720)])
def test_render_method_names_are_not_cut_off(qtbot, window, show_active, size):
    """Once the method box no longer set the dock's width, its long labels were cut off in the
    first-run layout: 'texture (per-pixel integrals in a fog tex'. The labels are short; the
    tooltip keeps the long description."""
    show_active(window, size)
    combo = window.global_panel.method
    for i in range(combo.count()):
        assert _text_fits_combo(combo, combo.itemText(i)), (combo.itemText(i), combo.width())


def test_a_long_design_name_shows_its_beginning(qtbot, window, show_active):
    """The name box showed the end of a long name ('t fog with point potentials on four trees'
    for figure 8): QLineEdit.setText leaves the cursor, and the view, at the end."""
    show_active(window, (1920, 1080))
    window.open_design(Path(__file__).resolve().parents[2] / "scenes" / "fig8-point-potentials.json")
    name = window.global_panel.name
    assert name.fontMetrics().horizontalAdvance(name.text()) > name.width()      # too long to show whole
    assert name.cursorPosition() == 0
    window.document.select(1)
    window.document.edit_term(1, name="a long name for the tree on the left of the house, by the road")
    assert window.inspector.common.name.cursorPosition() == 0


@pytest.mark.parametrize("screen, size", [((1280, 720), (1280, 720)), ((1366, 768), (1366, 768)),
                                          ((1920, 1080), (1728, 972)), ((3840, 2160), (1920, 1200))])
def test_first_run_size_uses_a_small_screen_whole(screen, size):
    """On a 1280 x 720 screen the first-run window was 90 % of it, 1152 x 648: the viewport got
    332 x 407 px between the docks. A screen under 1600 x 900 is used whole; larger ones keep
    the margin (90 %, at most 1920 x 1200)."""
    from app.mainwindow import first_run_size

    assert first_run_size(*screen) == size


def test_the_fog_settings_and_wind_are_tabs_behind_the_inspector_and_a_term_brings_it_back(
        qtbot, monkeypatch, tmp_path):
    """The Fog settings and the Wind are tabs behind the Inspector in the column on the right; a term
    selected while the Fog settings are in front brings the Inspector forward (its fields, not the
    settings, are what the click asked for). In the tall Wind tab the dial stays beside its fields
    (it sat half-way down). A saved layout is restored as the user left it."""
    from PySide6.QtWidgets import QDockWidget

    from app import mainwindow
    from app.mainwindow import MainWindow

    monkeypatch.setenv("FOGDESIGN_CONFIG_DIR", str(tmp_path))
    monkeypatch.setattr(mainwindow, "first_run_size", lambda w, h: (1366, 768))
    w = MainWindow()
    qtbot.addWidget(w)
    inspector, fog, wind = (w.findChild(QDockWidget, name) for name in ("Inspector", "Fog settings", "Wind"))
    assert set(w.tabifiedDockWidgets(inspector)) == {fog, wind}
    assert {w.dockWidgetArea(d) for d in (inspector, fog, wind, w.findChild(QDockWidget, "Terms"))} == {
        Qt.RightDockWidgetArea}
    w.show()
    qtbot.waitExposed(w)
    qtbot.wait(50)
    assert not inspector.visibleRegion().isEmpty() and fog.visibleRegion().isEmpty()
    fog.raise_()
    qtbot.wait(30)
    assert inspector.visibleRegion().isEmpty() and not fog.visibleRegion().isEmpty()
    w.term_list.list.setCurrentRow(1)                       # a click on the second term
    qtbot.wait(30)
    assert w.document.selected == 1
    assert not inspector.visibleRegion().isEmpty() and fog.visibleRegion().isEmpty()
    wind.raise_()                                            # the Wind tab: its dial beside its fields
    qtbot.wait(30)
    panel = w.wind_panel
    dial, key = panel.dial, panel.key_button
    assert dial.isVisible() and panel.height() > 2 * dial.height()
    assert dial.geometry().top() < key.mapTo(panel, key.rect().bottomLeft()).y()
    w.removeDockWidget(wind)                                 # the user's own layout: the wind on the left
    w.addDockWidget(Qt.LeftDockWidgetArea, wind)
    wind.show()
    inspector.raise_()
    w.resizeDocks([inspector], [560], Qt.Horizontal)         # and a wider column
    qtbot.wait(50)
    column = inspector.width()
    assert column > mainwindow.COLUMN_WIDTH + 50
    w.close()                                # the layout saved: a second window restores it
    again = MainWindow()
    qtbot.addWidget(again)
    again.show()
    qtbot.waitExposed(again)
    qtbot.wait(50)
    wind2, inspector2 = (again.findChild(QDockWidget, name) for name in ("Wind", "Inspector"))
    assert again.dockWidgetArea(wind2) == Qt.LeftDockWidgetArea and not again.tabifiedDockWidgets(wind2)
    assert abs(inspector2.width() - column) <= 2
    again.document.undo_stack.setClean()
    w.document.undo_stack.setClean()


@pytest.mark.parametrize("weight", [0.0, -0.002])
def test_set_from_visibility_never_shows_a_stale_distance(window, weight):
    """With the weight set to 0 (or negative) the box kept the last visibility (978.0 m), and
    typing that very distance did nothing: the box already showed it, so no edit came. Without
    a visibility it shows the largest (no fog from the term), and any distance typed sets the
    weight."""
    doc, common = window.document, window.inspector.common
    doc.select(0)
    assert common.visibility.value() == pytest.approx(978.0)       # 3.912 / 0.004
    common.weight.spin.setValue(weight)
    assert doc.design.terms[0].weight == weight
    assert common.visibility.value() == common.visibility.spin.maximum()
    common.visibility.spin.setValue(978.0)
    assert doc.design.terms[0].weight == pytest.approx(3.912 / 978.0)


def test_visibility_reads_and_sets_at_a_tabletop_scale(window):
    """Fitted to a 20 cm scene, the ground-fog preset's gaussians have a visibility of 4.89 cm:
    the inspector said 'visibility 0.0 m', and the box (one decimal, so at least 0.1 m) showed
    0.1 m and could not be set below it. Small distances read in three figures and set."""
    from app.terminfo import visibility_text

    assert visibility_text(3.912 / 0.0489) == "visibility 0.0489 m"
    assert visibility_text(3.912 / 3.26) == "visibility 3.26 m"
    assert visibility_text(3.912 / 1304.0) == "visibility 1304.0 m"
    doc, common = window.document, window.inspector.common
    doc.select(0)
    doc.edit_term(0, weight=3.912 / 0.0489)
    assert common.visibility_label.text() == "visibility 0.0489 m"
    assert common.visibility.value() == pytest.approx(0.0489)
    common.visibility.spin.setValue(0.02)
    assert doc.design.terms[0].weight == pytest.approx(3.912 / 0.02)
