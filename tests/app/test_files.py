"""Open, save, revert, the unsaved-changes prompt, bad files, drag and drop, autosave and recovery.

Dialogs are driven by the test: QMessageBox / QFileDialog static methods are monkeypatched."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest
from PySide6.QtWidgets import QFileDialog, QMessageBox

import fogcore

from app import recovery
from app.mainwindow import MainWindow
from conftest import SCENES


class Answers:
    """Records the dialogs shown and answers them."""

    def __init__(self, monkeypatch, question=QMessageBox.Discard, save_path=""):
        self.questions, self.errors = [], []
        self.question = question
        self.save_path = save_path
        monkeypatch.setattr(QMessageBox, "question", staticmethod(self._question))
        monkeypatch.setattr(QMessageBox, "critical", staticmethod(self._critical))
        monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (self.save_path, "")))

    def _question(self, parent, title, text, *args, **kwargs):
        self.questions.append(text)
        return self.question

    def _critical(self, parent, title, text, *args, **kwargs):
        self.errors.append(text)
        return QMessageBox.Ok


def test_title_shows_name_and_modified_mark(window):
    assert window.windowTitle().startswith("valley.json")
    assert not window.isWindowModified()
    window.document.edit_term(0, weight=0.5)
    assert window.isWindowModified()
    window.document.undo_stack.undo()
    assert not window.isWindowModified()


def test_bad_design_shows_the_error_and_changes_nothing(window, tmp_path, monkeypatch):
    answers = Answers(monkeypatch)
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "fogdesign", "version": 1, "terms": [{"type": "point", "weight": 1}]}')
    before = window.document.design
    window.document.edit_term(0, weight=0.5)
    answers.question = QMessageBox.Cancel
    assert not window.open_design(bad)  # cancelled at the prompt: nothing happens
    assert not answers.errors
    answers.question = QMessageBox.Discard
    edited = window.document.design
    assert not window.open_design(bad)
    assert answers.errors and "/terms/0/center" in answers.errors[0]
    assert window.document.design == edited and window.document.is_modified()
    assert before != edited
    garbage = tmp_path / "garbage.json"
    garbage.write_bytes(b"\x00\xff not json")
    assert not window.open_design(garbage)
    assert len(answers.errors) == 2 and window.document.design == edited


def test_bad_scene_shows_the_error(window, tmp_path, monkeypatch):
    answers = Answers(monkeypatch)
    bad = tmp_path / "scene.json"
    bad.write_text('{"cameras": 3}')
    design = window.document.design
    assert not window.open_scene(bad)
    assert answers.errors
    assert window.document.design == design and window.view.scene is None


def test_save_as_then_save(window, tmp_path, monkeypatch):
    target = tmp_path / "saved"
    Answers(monkeypatch, save_path=str(target))
    window.document.edit_term(0, weight=0.25)
    assert window.save_as()
    saved = tmp_path / "saved.json"
    assert fogcore.load(saved).terms[0].weight == 0.25
    assert window.windowTitle().startswith("saved.json") and not window.isWindowModified()
    window.document.edit_term(0, weight=0.5)
    assert window.save()
    assert fogcore.load(saved).terms[0].weight == 0.5


def test_revert_asks_and_reloads(window, sample_design, monkeypatch):
    answers = Answers(monkeypatch, question=QMessageBox.No)
    window.document.edit_term(0, weight=0.25)
    window.revert()
    assert window.document.design.terms[0].weight == 0.25
    answers.question = QMessageBox.Yes
    window.revert()
    assert window.document.design == sample_design and not window.document.is_modified()


@pytest.mark.parametrize("answer, closes, saved", [(QMessageBox.Cancel, False, False),
                                                   (QMessageBox.Discard, True, False),
                                                   (QMessageBox.Save, True, True)])
def test_close_with_unsaved_changes_asks(window, sample_path, monkeypatch, answer, closes, saved):
    answers = Answers(monkeypatch, question=answer)
    window.document.edit_term(0, weight=0.125)
    assert window.close() == closes
    assert len(answers.questions) == 1
    assert (fogcore.load(sample_path).terms[0].weight == 0.125) == saved


def test_new_and_quit_without_changes_do_not_ask(window, monkeypatch):
    answers = Answers(monkeypatch)
    window.new()
    assert window.document.path == "" and window.windowTitle().startswith("untitled")
    assert not answers.questions
    assert window.close()


def test_new_says_what_it_made_in_the_status_bar(window, sample_path, tmp_path):
    """File > New left the last message up ("Opened valley.json", a file no longer open) where New
    from Preset says what it made."""
    window.open_design(sample_path)
    assert sample_path.name in window.statusBar().currentMessage()
    window.new()
    assert window.statusBar().currentMessage() == ("New design: a light haze and some ground fog, "
                                                   "at the bundled countryside's size")
    assert window.new_from_preset("ground-fog")           # no scene: it said "fitted to the scene" too
    assert window.statusBar().currentMessage() == "New design from the preset ground-fog, at the bundled countryside's size"
    assert window.open_scene(_box_scene(tmp_path, 4))
    window.document.edit_term(0, weight=0.5)
    window.document.undo_stack.setClean()
    window.new()
    assert window.statusBar().currentMessage() == "New design: a light haze and some ground fog, fitted to the scene"


def test_new_over_a_scene_too_large_for_the_starter_says_so_in_one_line(window, tmp_path, monkeypatch):
    """File > New fits the starter to the open scene; over 1e9 m its max distance leaves the format."""
    import trimesh

    answers = Answers(monkeypatch)
    mesh = tmp_path / "planet.glb"
    trimesh.creation.box(extents=(1e9, 1e8, 1e9)).export(mesh)
    assert window.open_scene(str(mesh))
    before = window.document.design
    window.new()
    assert len(answers.errors) == 1 and "planet.glb" in answers.errors[0] and "/max_distance" in answers.errors[0]
    assert "\n" not in answers.errors[0] and window.document.design is before


def _box_scene(folder, size: float):
    """A glTF box ``size`` m wide and a fifth of that high, as File > Open Scene opens it."""
    import trimesh

    path = folder / f"box-{size:g}.glb"
    trimesh.creation.box(extents=(size, size / 5, size)).export(path)
    return str(path)


def _starter_for(window):
    from fogcore.presets import starter

    scene = window.view.scene
    return starter(scene.bounds, scene.camera().eye)


def test_a_scene_opened_over_the_untouched_starter_gets_a_starter_fitted_to_it(qtbot, tmp_path, monkeypatch):
    """Opening a 50 m model over the editor's first design (the starter, unedited) kept the fog made
    for the 200 m valley: a 1000 m max distance. The starter is made again for the scene, as File >
    New there makes it: a fresh document, nothing to undo, nothing to save; File > New's starter,
    or one edited and undone back, likewise."""
    answers = Answers(monkeypatch)
    window = MainWindow()
    qtbot.addWidget(window)
    assert window.open_scene(_box_scene(tmp_path, 50))
    doc = window.document
    assert doc.design == _starter_for(window) and doc.design.max_distance < 300
    assert not doc.is_modified() and doc.undo_stack.count() == 0 and doc.path == ""
    assert "starter design fitted to it" in window.statusBar().currentMessage()
    window.new()                                              # File > New's starter, edited and undone
    doc.edit_term(0, weight=0.5)
    doc.undo_stack.undo()
    assert window.open_scene(str(SCENES / "countryside.json"))
    assert doc.design == _starter_for(window) and doc.design.max_distance == 1000
    assert not doc.is_modified() and doc.undo_stack.count() == 0
    assert not answers.questions


def test_a_scene_opened_over_an_edited_or_saved_design_keeps_it(qtbot, window, tmp_path):
    """An edited starter, or a design from a file, is the user's: a scene opened under it leaves it
    as it is (Design > Fit to Scene fits it), its undo steps and its file kept."""
    fresh = MainWindow()
    qtbot.addWidget(fresh)
    fresh.document.edit_term(0, weight=0.5)
    edited = fresh.document.design
    assert fresh.open_scene(_box_scene(tmp_path, 50))
    assert fresh.document.design is edited and fresh.document.undo_stack.count() == 1
    fresh.document.undo_stack.setClean()
    opened, path = window.document.design, window.document.path
    assert window.open_scene(_box_scene(tmp_path, 20))
    assert window.document.design is opened and window.document.path == path


def test_a_scene_too_large_for_the_starter_keeps_it_and_says_so(qtbot, tmp_path, monkeypatch):
    """Over 1e9 m the fitted starter leaves the format's bounds: the scene opens, the starter stays,
    and the status bar says why in one line (no dialog, no traceback)."""
    import trimesh

    answers = Answers(monkeypatch)
    window = MainWindow()
    qtbot.addWidget(window)
    before = window.document.design
    mesh = tmp_path / "planet.glb"
    trimesh.creation.box(extents=(1e9, 1e8, 1e9)).export(mesh)
    assert window.open_scene(str(mesh))
    message = window.statusBar().currentMessage()
    assert window.document.design is before and "starter design kept" in message and "/max_distance" in message
    assert "\n" not in message and not answers.errors


def test_drop_a_design_or_a_scene(window, tmp_path, sample_path, monkeypatch):
    answers = Answers(monkeypatch)
    other = tmp_path / "other.json"
    other.write_text(fogcore.dumps(fogcore.FogDesign(name="other")))
    assert window.open_dropped(other)
    assert window.document.design.name == "other"
    notscene = tmp_path / "scene.json"
    notscene.write_text(json.dumps({"mesh": "missing.glb"}))
    assert not window.open_dropped(notscene)  # taken as a scene; its error is shown
    assert answers.errors and window.document.design.name == "other"


def test_open_recent_lists_opened_files(window, sample_path):
    window._fill_recent()
    paths = [a.text() for a in window.recent_menu.actions()]
    assert str(sample_path.resolve()) in paths


def test_open_recent_drops_files_that_are_gone(window, sample_path, tmp_path):
    gone = tmp_path / "gone.json"
    gone.write_text(fogcore.dumps(fogcore.FogDesign(name="gone")))
    assert window.open_design(gone)
    gone.unlink()
    window._fill_recent()
    paths = [a.text() for a in window.recent_menu.actions()]
    assert str(gone.resolve()) not in paths and str(sample_path.resolve()) in paths
    assert str(gone.resolve()) not in window._recent()


def test_autosave_and_recovery(qtbot, window, sample_path, monkeypatch):
    saver = window.autosaver
    window.document.edit_term(0, weight=0.75)
    saver.write()
    assert saver.path.exists()
    # pretend the editor that wrote it crashed: rename to a dead pid
    dead = saver.path.with_name("session-999999999.json")
    os.replace(saver.path, dead)
    assert dead in recovery.orphaned_sessions()
    other = MainWindow()
    qtbot.addWidget(other)
    assert other.recover(dead)
    assert other.document.design.terms[0].weight == 0.75
    assert other.document.path == str(sample_path.resolve())
    assert other.document.is_modified()
    other.document.undo_stack.undo()
    assert other.document.design == fogcore.load(sample_path)
    other.document.undo_stack.setClean()
    dead.unlink()


def test_saving_removes_the_recovery_file(window, monkeypatch):
    window.document.edit_term(0, weight=0.75)
    window.autosaver.write()
    assert window.autosaver.path.exists()
    window.save()
    assert not window.autosaver.path.exists()


def test_autosave_timer_fires_after_changes(qtbot, document, view):
    saver = recovery.Autosaver(document, view, interval_ms=50)
    document.edit_term(0, weight=0.33)
    qtbot.waitUntil(saver.path.exists, timeout=2000)
    saved = json.loads(saver.path.read_text())
    assert saved["design"]["terms"][0]["weight"] == 0.33
    saver.discard()


def test_excepthook_shows_a_dialog(monkeypatch):
    import sys

    from app.mainwindow import install_excepthook

    shown = []
    monkeypatch.setattr(QMessageBox, "exec", lambda self: shown.append(self.text()))
    old = sys.excepthook
    try:
        install_excepthook()
        try:
            raise RuntimeError("boom")
        except RuntimeError:
            sys.excepthook(*sys.exc_info())
    finally:
        sys.excepthook = old
    assert shown and "boom" in shown[0]


def test_cli_registers_edit(monkeypatch):
    import argparse

    from app import cli

    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers()
    cli.register(sub)
    args = parser.parse_args(["edit", "x.json", "--scene", "s.json"])
    assert args.design == "x.json" and args.scene == "s.json"
    calls = []
    monkeypatch.setattr(cli, "run_editor", lambda d, s, up=None: calls.append((d, s)) or 0)
    cli._cmd_edit(parser.parse_args(["edit"]))
    design, scene = calls[0]
    assert design.endswith("fig8-point-potentials.json") and scene.endswith("countryside.json")


def test_save_of_a_design_the_loader_refuses_shows_why_and_keeps_the_file(window, sample_path, monkeypatch):
    answers = Answers(monkeypatch)
    before = sample_path.read_bytes()
    window.document.edit_term(1, falloff=-1.0)  # a value only code (not a field) can set
    assert not window.save()
    assert answers.errors and "/terms/1/falloff" in answers.errors[0] and str(sample_path.name) in answers.errors[0]
    assert sample_path.read_bytes() == before and window.document.is_modified()


def test_save_as_without_suffix_asks_before_replacing_the_json(window, tmp_path, monkeypatch):
    existing = tmp_path / "old.json"
    existing.write_text("keep me")
    answers = Answers(monkeypatch, question=QMessageBox.No, save_path=str(tmp_path / "old"))
    assert not window.save_as()
    assert answers.questions and "old.json already exists" in answers.questions[-1]
    assert existing.read_text() == "keep me"
    answers.question = QMessageBox.Yes
    assert window.save_as()
    assert fogcore.load(existing) == window.document.design


def test_window_layout_is_kept_between_sessions(qtbot):
    first = MainWindow()
    qtbot.addWidget(first)
    first.show()
    first.resize(1700, 950)
    qtbot.waitUntil(lambda: first.size().width() == 1700)
    first.close()
    second = MainWindow()
    qtbot.addWidget(second)
    assert (second.size().width(), second.size().height()) == (1700, 950)


@pytest.mark.needs_renderer
def test_open_scene_takes_the_up_axis_chosen_beside_the_file(qtbot, window, tmp_path):
    """Open Scene had no up axis, as ``--up z`` has: a CAD part (z up) lay on its side, its height
    along z. The dialog's "Up axis" box turns it y up, and the next dialog starts on that choice."""
    import trimesh
    from PySide6.QtCore import Qt, QTimer
    from PySide6.QtWidgets import QApplication, QLineEdit

    from app.scene_dialog import SceneFileDialog

    part = tmp_path / "part.stl"
    trimesh.creation.box(extents=(10, 20, 2)).export(part)     # 2 units tall along its z
    shown = []

    def answer(up_key):
        dialog = QApplication.activeModalWidget()
        shown.append((type(dialog), getattr(dialog, "up", "no box")))
        if not isinstance(dialog, SceneFileDialog):
            dialog.close()
            return
        qtbot.keyClick(dialog.up_box, up_key)                      # the box's keys: Home the file's own, End z
        dialog.setDirectory(str(tmp_path))
        name = dialog.findChild(QLineEdit, "fileNameEdit")
        qtbot.keyClicks(name, part.name)
        qtbot.keyClick(name, Qt.Key_Return)

    for up_key, extents in ((Qt.Key_End, (10, 2, 20)), (Qt.Key_Home, (10, 20, 2))):
        QTimer.singleShot(0, lambda key=up_key: answer(key))
        window.open_scene_dialog()
        bounds = window.view.scene.bounds
        assert np.allclose(bounds[1] - bounds[0], extents), (up_key, bounds)
        assert window.view.scene_path == str(part.resolve())
    assert shown == [(SceneFileDialog, None), (SceneFileDialog, "z")]   # the file's own, then z remembered


def test_bench_editor_opens_the_z_up_mesh_turned(tmp_path, monkeypatch):
    """``fogdesign bench-editor --scene part.stl`` had no --up: the sweeps drew a CAD part on its side.
    The window's scene is checked, then the bench stops (its timings are not what is tested)."""
    import trimesh

    from fogcore.cli import main

    part = tmp_path / "part.stl"
    trimesh.creation.box(extents=(10, 20, 2)).export(part)     # 2 units tall along its z
    opened = []

    def open_design(window, path):
        opened.append(window.view.scene)
        window.document.undo_stack.setClean()
        window.deleteLater()
        return False                    # measure: "cannot open", before any window is shown

    monkeypatch.setattr(MainWindow, "open_design", open_design)
    with pytest.raises(SystemExit, match="cannot open"):
        main(["bench-editor", "--scene", str(part), "--up", "z"])
    bounds = opened[0].bounds
    assert np.allclose(bounds[1] - bounds[0], (10, 2, 20)), bounds


def test_a_design_reopens_over_the_scene_it_was_saved_with(qtbot, window, tmp_path, monkeypatch):
    """Save As over one's own mesh, close, File > Open Recent: the design came back over no scene
    (a design file holds no scene). It comes back over its mesh, turned as it was (z up); a scene file
    since deleted is skipped, and a scene given as well (``fogdesign edit --scene``) is kept."""
    import trimesh

    part = tmp_path / "part.stl"
    trimesh.creation.box(extents=(10, 20, 2)).export(part)            # 2 units tall along its z
    assert window.open_scene(part, up="z")
    saved = tmp_path / "mine.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(saved), "")))
    assert window.save_as()

    again = MainWindow()
    qtbot.addWidget(again)
    again._fill_recent()
    next(a for a in again.recent_menu.actions() if a.text() == str(saved.resolve())).trigger()
    assert again.document.path and again.view.scene_path == str(part.resolve())
    bounds = again.view.scene.bounds
    assert np.allclose(bounds[1] - bounds[0], (10, 2, 20))            # turned y up, as it was saved
    assert "the scene it was last saved with" in again.statusBar().currentMessage()

    part.unlink()
    gone = MainWindow()
    qtbot.addWidget(gone)
    assert gone.open_design(saved) and gone.view.scene is None

    given = MainWindow()
    qtbot.addWidget(given)
    assert given.open_scene(SCENES / "countryside.json")
    assert given.open_design(saved, with_scene=False)
    assert given.view.scene_path == str((SCENES / "countryside.json").resolve())
