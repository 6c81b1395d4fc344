"""A graphics artist's first hour in the editor, second pass: Place mode and the selection, a slow
full-quality frame after a typed value, a preset design and a scene opened after it."""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from fogcore.terms import Sphere

from conftest import SCENES
from status_paints import record_status_paints


def test_place_mode_places_the_term_selected_now_and_ends_on_one_without_a_position(qtbot, window):
    """Place pressed on one term, another selected in the term list: the click still placed the first
    one, which the list and the inspector no longer showed. Place mode follows the selection, as a
    Blender or Maya tool acts on what is selected; a term with nothing to place ends it."""
    doc, vp = window.document, window.viewport
    doc.add_term(Sphere(weight=0.05, center=(0.0, 1.0, 0.0), radius=2.0))        # term 5, selected
    window.show()
    qtbot.waitExposed(window)
    doc.select(4)
    window.inspector.editors["point"].place.click()                             # Place the point...
    doc.select(5)                                                                # ...then the sphere chosen
    assert "sphere 6" in window.statusBar().currentMessage()
    sphere, point = doc.design.terms[5].center, doc.design.terms[4].center
    click = QPoint(vp.width() // 3, int(vp.height() * 0.8))
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)
    assert doc.design.terms[4].center == point                                   # the point untouched
    assert doc.design.terms[5].center != sphere
    assert np.allclose(doc.design.terms[5].center, vp.pick(click.x(), click.y()), atol=1e-3)
    assert window.statusBar().currentMessage().startswith("Placed sphere 6 at")
    window.inspector.editors["sphere"].place.click()
    doc.select(0)                                                                # the constant: no position
    assert window.statusBar().currentMessage() == "Placing ended: constant 1 has no position to place"
    before = doc.design
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)                               # an orbit click, no place
    assert doc.design is before and vp._place_index == -1


def test_a_typed_value_or_a_time_jumped_to_announces_a_slow_full_frame(qtbot, window, show_active):
    """Only the refinement after previews said "Rendering full quality...": a value typed into a box
    (no preview before it) or a time jumped to (Home, End, a key) froze the editor for the slow full
    frame without a word. Any full frame expected to be slow is announced, painted before it starts;
    its time follows, and a message the edit itself showed is not overwritten by it."""
    from app.preview_scheduler import SLOW_FULL_MS
    from app.viewport import RENDERING_FULL

    window.open_scene(SCENES / "countryside.json")
    vp = show_active(window, (1100, 700))
    qtbot.waitUntil(lambda: vp.frames > 0 and vp.refined, timeout=20000)
    bar, doc = window.statusBar(), window.document
    painted, at_frame = record_status_paints(bar), []
    vp.frame_rendered.connect(lambda _ms: at_frame.append(list(painted)))
    for edit in (lambda: doc.edit_term(0, weight=0.006),            # typed: Enter in the weight box
                 lambda: window.view.set_time(3.0)):                # a time jumped to
        vp.scheduler.full_ms = SLOW_FULL_MS * 3                    # the last full frame took 0.9 s
        bar.clearMessage()
        at_frame.clear()
        frames = vp.frames
        edit()
        assert bar.currentMessage() == RENDERING_FULL and painted[-1] == RENDERING_FULL
        qtbot.waitUntil(lambda: vp.frames > frames and vp.refined, timeout=20000)
        assert RENDERING_FULL in at_frame[0]                        # on screen before the frame was drawn
        assert bar.currentMessage().startswith("Full quality in ")
    vp.scheduler.full_ms = SLOW_FULL_MS * 3
    frames = vp.frames
    doc.edit_term(0, weight=0.007)
    bar.showMessage("Placed point 5 at (1.0, 2.0, 3.0)")            # the edit's own words, after the notice
    qtbot.waitUntil(lambda: vp.frames > frames and vp.refined, timeout=20000)
    assert bar.currentMessage() == "Placed point 5 at (1.0, 2.0, 3.0)"


def test_a_scene_opened_over_an_untouched_preset_design_gets_the_preset_fitted_to_it(qtbot, window, tmp_path):
    """File > New from Preset, then File > Open Scene on one's own model (the order a first hour
    takes): the preset stayed fitted to the countryside, a fog 1,000 times too large over a 20 cm
    product, while the untouched starter was made again. An untouched preset design is too (nothing of
    the user's is in it); an edited one is the user's and is kept."""
    import trimesh

    from fogcore.presets import PRESETS, instantiate

    name = list(PRESETS)[1]
    assert window.new_from_preset(name)
    mesh = tmp_path / "product.stl"
    trimesh.creation.box(extents=(0.2, 0.2, 0.2)).export(mesh)
    assert window.open_scene(mesh, "y")           # an axis chosen: the status line ends with the fit
    doc, scene = window.document, window.view.scene
    assert doc.design == instantiate(name, scene.bounds, scene.camera().eye)
    assert not doc.is_modified() and doc.undo_stack.count() == 0 and doc.path == ""
    assert window.statusBar().currentMessage().endswith(f", the preset {name} fitted to it")
    doc.edit_term(0, weight=doc.design.terms[0].weight * 2)                     # now it is the user's
    edited = doc.design
    assert window.open_scene(SCENES / "countryside.json")
    assert doc.design is edited and doc.undo_stack.count() == 1


def test_a_direction_box_shows_the_direction_the_term_keeps(qtbot, window, show_active):
    """0.5 typed into the x box of a cosine along (1, 0, 0) is the same direction once normalised: no
    edit, and the box went on showing "x 0.500" (and the field kept it: y typed next made the
    direction of (0.5, 1, 0), not of (1, 1, 0)). The boxes show the normalised direction."""
    from PySide6.QtTest import QTest

    from fogcore.terms import Cosine

    doc = window.document
    doc.add_term(Cosine(weight=0.003, direction=(1.0, 0.0, 0.0), wavelength=60.0, phase=0.0))
    show_active(window, (1600, 1000))
    field = window.inspector.editors["cosine"].direction
    design = doc.design

    def type_into(spin, text):
        spin.setFocus()
        spin.lineEdit().selectAll()
        QTest.keyClicks(spin.lineEdit(), text)
        QTest.keyClick(spin.lineEdit(), Qt.Key_Return)

    type_into(field.spins[0], "0.5")
    assert doc.design is design and field.spins[0].text() == "x 1.000" and field.value() == (1.0, 0.0, 0.0)
    type_into(field.spins[1], "1")
    assert np.allclose(doc.design.terms[-1].direction, (2 ** -0.5, 2 ** -0.5, 0.0))
    assert field.spins[0].text() == "x 0.707"


def test_keying_a_polynomial_s_half_width_shows_the_axis_value_at_the_time(qtbot, window):
    """The key button beside a polynomial's half width keys its list (a value per axis), and showing
    the animated value put that list into the one-number box: a TypeError in every refresh after it
    (the editor's error dialog, the other key buttons not updated). The box shows the picked axis's
    value at the current time."""
    doc = window.document
    doc.select(3)                                                  # the polynomial, half width 40 m
    editor = window.inspector.editors["polynomial"]
    button = editor.half_width.layout().itemAt(editor.half_width.layout().count() - 1).widget()
    button.click()                                                 # a key at 0 s
    assert [tr.target for tr in doc.design.animation.tracks] == ["/terms/3/half_width"]
    assert button.text() == "◆"
    window.view.set_time(2.0)
    editor.half_width.spin.setValue(30.0)                          # auto-key: a key at 2 s
    assert [tuple(k.value) for k in doc.design.animation.tracks[0].keys] == [(40.0,), (30.0,)]
    window.view.set_time(1.0)
    assert editor.half_width.value() == 35.0 and button.text() == "◇"


def test_tab_in_a_box_goes_to_the_next_box_and_in_the_viewport_toggles_fly_mode(qtbot, window, show_active):
    """View > Fly Mode's shortcut, Tab, took the key from every widget: Tab typed in a position's x
    box (to go on to y, as in any form) turned fly mode on and left the focus in x. Only the
    viewport takes Tab for fly mode."""
    vp = show_active(window, (1600, 1000))
    window.document.select(4)                                       # the point: x, y and z boxes
    x, y, _z = window.inspector.editors["point"].fields["center"].spins
    x.setFocus()
    qtbot.waitUntil(lambda: x.hasFocus())
    qtbot.keyClick(window.windowHandle(), Qt.Key_Tab)               # typed, through the window
    assert not vp.camera.fly and y.hasFocus()
    vp.setFocus()
    qtbot.waitUntil(lambda: vp.hasFocus())
    qtbot.keyClick(window.windowHandle(), Qt.Key_Tab)
    assert vp.camera.fly and window.fly_action.isChecked()


def test_export_viewport_image_without_suffix_asks_before_replacing_the_png(qtbot, window, show_active, tmp_path,
                                                                           monkeypatch):
    """"view" typed in File > Export Viewport Image's dialog over an earlier view.png: the dialog asked
    about "view", which is not there, and the export then replaced view.png without a word. It asks,
    as Save As does for a design's .json."""
    from PySide6.QtWidgets import QFileDialog, QMessageBox

    show_active(window, (1100, 700))
    earlier = tmp_path / "view.png"
    earlier.write_bytes(b"an earlier render")
    asked = []
    answer = [QMessageBox.No]
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(tmp_path / "view"), ""))
    monkeypatch.setattr(QMessageBox, "question", lambda _w, _t, text, *a: asked.append(text) or answer[0])
    window.export_image()
    assert asked == [f"{earlier} already exists. Replace it?"] and earlier.read_bytes() == b"an earlier render"
    answer[0] = QMessageBox.Yes
    window.export_image()
    assert earlier.read_bytes().startswith(b"\x89PNG")


def test_the_place_prompt_and_its_end_stay_on_the_status_bar_when_the_frame_is_slow(qtbot, window, show_active):
    """With full frames over SLOW_FULL_MS, "Rendering full quality..." of the frame that Place asked for
    replaced the prompt to click before it was read, and its time then replaced that; "Placing
    cancelled" likewise. The viewport's own lines come after the frame's notice and stay."""
    from PySide6.QtCore import QEvent
    from PySide6.QtGui import QKeyEvent

    from app.preview_scheduler import SLOW_FULL_MS

    vp = show_active(window, (1100, 700))
    qtbot.waitUntil(lambda: vp.frames > 0)
    bar = window.statusBar()
    window.document.select(4)                                   # the point
    vp.scheduler.full_ms = SLOW_FULL_MS * 3
    window.inspector.editors["point"].place.click()
    prompt = "Click a surface in the viewport to place point 5 (Esc cancels)"
    assert bar.currentMessage() == prompt
    frames = vp.frames
    qtbot.waitUntil(lambda: vp.frames > frames)
    assert bar.currentMessage() == prompt
    vp.scheduler.full_ms = SLOW_FULL_MS * 3
    vp.keyPressEvent(QKeyEvent(QEvent.KeyPress, Qt.Key_Escape, Qt.NoModifier))
    frames = vp.frames
    qtbot.waitUntil(lambda: vp.frames > frames)
    assert bar.currentMessage() == "Placing cancelled"


def test_opening_another_design_ends_place_mode(qtbot, window, tmp_path):
    """Place pressed, then File > Open (or New, Open Recent, a drop) of a design whose first term is a
    point: the next click, meant to orbit the new design's view, moved that point there. Place mode
    ends with a line saying so."""
    import fogcore
    from fogcore.terms import Point

    other = tmp_path / "trees.json"
    other.write_text(fogcore.dumps(fogcore.FogDesign(terms=(Point(weight=0.05, center=(1.0, 2.0, 3.0), c=1.0,
                                                                  d=0.05),))))
    doc, vp = window.document, window.viewport
    window.show()
    qtbot.waitExposed(window)
    doc.select(4)
    window.inspector.editors["point"].place.click()
    assert window.open_design(other)                              # its point is selected, term 1
    assert vp._place_index == -1
    before = doc.design
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(vp.width() // 3, int(vp.height() * 0.8)))
    assert doc.design is before and doc.undo_stack.count() == 0


@pytest.mark.parametrize("name", ["product.stl", "scene.json"])
def test_a_scene_given_to_file_open_says_to_open_it_as_the_scene(window, tmp_path, monkeypatch, name):
    """File > Open on one's model (or its scene JSON) answered with the command line's fix, "give
    meshes as --scene ... fogdesign new ...", or "format: missing". The editor's line names its own
    way: File > Open Scene, or a drop."""
    import trimesh
    from PySide6.QtWidgets import QMessageBox

    trimesh.creation.box(extents=(0.2, 0.2, 0.2)).export(tmp_path / "product.stl")
    (tmp_path / "scene.json").write_text('{"mesh": "product.stl"}')
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", lambda _w, _t, text, *a: errors.append(text))
    before = window.document.design
    assert not window.open_design(tmp_path / name)
    assert errors == [f"{tmp_path / name}: is a scene, not a fog design; open it with File > Open Scene "
                      "(Ctrl+Shift+O) or drop it on the window"]
    assert window.document.design is before


def test_a_design_given_to_open_scene_says_to_open_it_as_the_design(window, monkeypatch):
    """File > Open Scene on a fog design answered "/mesh: missing; name the mesh file"."""
    from PySide6.QtWidgets import QMessageBox

    errors = []
    monkeypatch.setattr(QMessageBox, "critical", lambda _w, _t, text, *a: errors.append(text))
    design = SCENES / "fig8-point-potentials.json"
    assert not window.open_scene(design) and window.view.scene is None
    assert errors == [f"{design}: is a fog design, not a scene; open it with File > Open (Ctrl+O) or drop it "
                      "on the window"]


def test_curve_axis_labels_never_overlap(qtbot):
    """Figure 10's rolling wall in the inspector at 1280 x 720: the last two tile-boundary labels,
    both pushed inside the right edge, were drawn over each other ("95.188125.188"). A label that
    would touch one nearer the centre is left out; the central tile's are always there."""
    from app.curve_widget import CurveWidget

    widget = CurveWidget()
    qtbot.addWidget(widget)
    widget.resize(366, 240)
    widget.set_curve([0.0, 1.0, 0.5, 0.8, 0.0], 30.0, 35.188, "periodic", False)
    labels = widget.x_labels()
    texts = [t for _r, t in labels]
    assert {"5.188", "35.188", "65.188"} <= set(texts)
    for (a, _ta), (b, _tb) in zip(labels, labels[1:]):
        assert a.right() < b.left()


def test_a_rename_to_the_same_name_with_spaces_shows_the_name(window):
    """"haze " typed over "haze" in the term list is no rename (the name is stripped), and the row
    kept showing "haze " with its space; it shows the name the term has."""
    doc, rows = window.document, window.term_list.list
    doc.edit_term(0, name="haze")
    rows.item(0).setText("haze ")
    assert doc.design.terms[0].name == "haze" and rows.item(0).text() == "haze"
    assert doc.undo_stack.count() == 1


def test_one_octave_is_not_one_octaves(window):
    box = window.inspector.editors["cosine"].octaves
    box.setValue(1)
    assert box.text() == "1 octave"
    box.setValue(3)
    assert box.text() == "3 octaves"


def test_a_scene_file_that_cannot_be_read_is_one_line_with_the_fix(window, tmp_path, monkeypatch):
    """A scene JSON the user may not read (another user's, a mount gone) showed Python's
    "[Errno 13] Permission denied: '...'"; it is the file, what is wrong and what to do, as a design's."""
    from pathlib import Path

    from PySide6.QtWidgets import QMessageBox

    scene = tmp_path / "scene.json"
    scene.write_text('{"mesh": "model.glb"}')
    real = Path.read_bytes

    def denied(self):
        if self == scene:
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", denied)
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: denied(self).decode())
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", lambda _w, _t, text, *a: errors.append(text))
    assert not window.open_scene(scene)
    assert errors == [f"{scene}: cannot be read (Permission denied); check the path and permissions"]
