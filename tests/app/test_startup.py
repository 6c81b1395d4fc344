"""The recovery prompt at startup, end to end, through the code path of ``fogdesign edit``.

A crashed editor is simulated by what it leaves behind: its autosave, written by the
real Autosaver, under the name of a process that has exited. ``cli.start_editor`` is
everything ``fogdesign edit`` does before Qt's event loop; the prompt is answered by
a monkeypatched QMessageBox.question.
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox

import fogcore

from app import cli, recovery
from app.document import Document
from app.view_state import ViewState

REAL_QUESTION = QMessageBox.question
"""Qt's own prompt, taken before the tests' fixture answers every question with Discard."""


def _dead_pid() -> int:
    """The pid of a process that has exited (so no editor owns a session file of that name)."""
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True)
    pid = int(proc.stdout)
    assert not recovery._alive(pid)
    return pid


@pytest.fixture
def crashed_session(tmp_path, monkeypatch, sample_path):
    """(session file, the unsaved design in it): an edit of sample_path that was autosaved, then a crash."""
    monkeypatch.setenv("FOGDESIGN_RECOVERY_DIR", str(tmp_path / "recovery"))
    doc = Document()
    doc.load_file(sample_path)
    doc.edit_term(0, weight=0.0125)
    doc.set_fields("Rename design", name="recovered mist")
    saver = recovery.Autosaver(doc, ViewState())
    saver.write()
    assert saver.path.exists()
    session = saver.path.with_name(f"session-{_dead_pid()}.json")
    os.replace(saver.path, session)
    doc.undo_stack.setClean()
    return session, doc.design


class Prompt:
    def __init__(self, monkeypatch, answer):
        self.asked = []
        self.answer = answer
        monkeypatch.setattr(QMessageBox, "question", staticmethod(self._question))
        monkeypatch.setattr(sys, "excepthook", sys.excepthook)  # start_editor installs its own

    def _question(self, parent, title, text, *args, **kwargs):
        self.asked.append((parent, title))
        return self.answer


def test_startup_recovers_a_crashed_session_and_undo_gives_the_file_back(qtbot, monkeypatch, sample_path,
                                                                         crashed_session):
    session, unsaved = crashed_session
    assert recovery.orphaned_sessions() == [session]
    prompt = Prompt(monkeypatch, QMessageBox.Yes)
    window = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(window)
    assert [title for _parent, title in prompt.asked] == ["Recover unsaved work?"]
    assert prompt.asked[0][0] is window and window.isVisible()
    doc = window.document
    # the recovered design is what the window shows
    assert doc.design == unsaved
    assert doc.path == str(sample_path.resolve())
    assert window.isWindowModified() and window.windowTitle().startswith("valley.json")
    assert window.global_panel.name.text() == "recovered mist"
    assert window.term_list.list.count() == len(unsaved.terms)
    doc.select(0)
    assert window.inspector.common.weight.value() == pytest.approx(0.0125)
    assert not session.exists() and recovery.orphaned_sessions() == []
    # one undo step back to the file's contents
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == fogcore.dumps(fogcore.load(sample_path))
    assert not window.isWindowModified()
    assert window.global_panel.name.text() == "valley mist"
    doc.undo_stack.setClean()


def test_declining_the_prompt_keeps_the_file_and_discards_the_session(qtbot, monkeypatch, sample_path,
                                                                      crashed_session):
    session, _unsaved = crashed_session
    prompt = Prompt(monkeypatch, QMessageBox.No)
    window = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(window)
    assert len(prompt.asked) == 1
    assert window.document.design == fogcore.load(sample_path)
    assert not window.isWindowModified() and not window.document.undo_stack.canUndo()
    assert not session.exists()


def test_no_prompt_without_a_crashed_session(qtbot, monkeypatch, tmp_path, sample_path):
    monkeypatch.setenv("FOGDESIGN_RECOVERY_DIR", str(tmp_path / "recovery"))
    live = tmp_path / "recovery" / f"session-{os.getppid()}.json"  # a running process: not a crash
    live.parent.mkdir()
    live.write_text("{}")
    prompt = Prompt(monkeypatch, QMessageBox.Yes)
    window = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(window)
    assert prompt.asked == [] and live.exists()
    assert window.document.design == fogcore.load(sample_path)


def test_edit_with_a_scene_and_no_design_starts_from_the_starter_fitted_to_it(qtbot, monkeypatch, tmp_path):
    """``fogdesign edit --scene model.glb`` (the scene opened over the window's untouched starter) opened the starter
    authored for the 200 m valley: a 1000 m max distance and a haze for 200 m over a 50 m model."""
    import trimesh

    from fogcore.presets import starter
    from fogcore.scene import load_scene

    monkeypatch.setenv("FOGDESIGN_RECOVERY_DIR", str(tmp_path / "recovery"))
    Prompt(monkeypatch, QMessageBox.No)
    mesh = tmp_path / "model.glb"
    trimesh.creation.box(extents=(50, 10, 50)).export(mesh)
    window = cli.start_editor(None, str(mesh))
    qtbot.addWidget(window)
    scene = load_scene(mesh)
    assert window.document.design == starter(scene.bounds, scene.camera().eye)
    assert window.document.design.max_distance < 300
    assert not window.document.is_modified() and window.document.path == ""


def test_esc_on_the_prompt_keeps_the_session_for_the_next_start(qtbot, monkeypatch, sample_path, crashed_session):
    """The prompt's No was its Esc too: a prompt closed with Esc deleted the autosaved work for good.
    Esc (the prompt's Cancel) opens the file as it is and keeps the session, offered at the next start."""
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from when_shown import when_shown

    session, unsaved = crashed_session
    monkeypatch.setattr(QMessageBox, "question", REAL_QUESTION)        # the real prompt, answered by a key
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)            # start_editor installs its own
    seen = []

    def press_esc(box):
        seen.append(box.windowTitle())
        QTest.keyClick(box, Qt.Key_Escape)

    when_shown(QApplication.activeModalWidget, press_esc)
    window = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(window)
    assert seen == ["Recover unsaved work?"]
    assert window.document.design == fogcore.load(sample_path) and not window.isWindowModified()
    assert session.exists() and recovery.orphaned_sessions() == [session]
    prompt = Prompt(monkeypatch, QMessageBox.Yes)                     # the next start offers it again
    again = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(again)
    assert len(prompt.asked) == 1 and again.document.design == unsaved and not session.exists()
    again.document.undo_stack.setClean()
