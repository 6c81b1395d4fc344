"""No lost work: every way of replacing the design asks first and Cancel keeps everything; a save that
fails leaves the file byte for byte as it was; another program's changes are not overwritten unasked;
crashed sessions are offered, never thrown away unoffered, and a bad recovery file never blocks startup.

Dialogs are answered by the test (QMessageBox / QFileDialog monkeypatched); a crash is a real SIGKILL
of an editor running in a subprocess (on this test's display)."""
from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDropEvent
from PySide6.QtWidgets import QFileDialog, QMessageBox

import fogcore
from fogcore.presets import PRESETS

from app import cli, recovery
from conftest import ROOT, SCENES


class Dialogs:
    """Answers the questions (``answer``, or each of ``answers`` in turn) and records every dialog."""

    def __init__(self, monkeypatch, answer=QMessageBox.Cancel, save_path="", open_path=""):
        self.questions, self.errors = [], []
        self.answer, self.save_path, self.open_path = answer, save_path, open_path
        monkeypatch.setattr(QMessageBox, "question", staticmethod(self._question))
        monkeypatch.setattr(QMessageBox, "critical", staticmethod(self._critical))
        monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (self.save_path, "")))
        monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (self.open_path, "")))
        monkeypatch.setattr(sys, "excepthook", sys.excepthook)  # start_editor installs its own

    def _question(self, parent, title, text, *args, **kwargs):
        self.questions.append((title, text))
        return self.answer

    def _critical(self, parent, title, text, *args, **kwargs):
        self.errors.append((title, text))
        return QMessageBox.Ok


def everything(window):
    """What the user would lose: the design, its undo history, file, selection, title, scene and time."""
    doc = window.document
    history = [doc.undo_stack.text(i) for i in range(doc.undo_stack.count())]
    return (fogcore.dumps(doc.design), history, doc.undo_stack.index(), doc.path, doc.selected,
            window.windowTitle(), window.isWindowModified(), window.view.scene_path, window.view.t)


def _drop(window, path):
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(path))])
    window.dropEvent(QDropEvent(QPointF(10, 10), Qt.CopyAction, mime, Qt.LeftButton, Qt.NoModifier))


def _open_recent(window, path):
    window._add_recent(path)
    window._fill_recent()
    [action] = [a for a in window.recent_menu.actions() if a.text() == str(Path(path).resolve())]
    action.trigger()


WAYS = {
    "close": lambda w, other: w.close(),
    "quit": lambda w, other: w.quit_action.trigger(),
    "new": lambda w, other: w.new_action.trigger(),
    "open": lambda w, other: w.open_action.trigger(),
    "open recent": _open_recent,
    "new from preset": lambda w, other: w.new_from_preset(next(iter(PRESETS))),
    "drop": _drop,
}


@pytest.mark.parametrize("way", WAYS)
def test_every_way_to_replace_the_design_asks_and_cancel_keeps_everything(window, monkeypatch, tmp_path, way):
    other = tmp_path / "other.json"
    other.write_text(fogcore.dumps(fogcore.FogDesign(name="other")))
    dialogs = Dialogs(monkeypatch, QMessageBox.Cancel, open_path=str(other))
    assert window.open_scene(str(SCENES / "countryside.json"))
    window.document.edit_term(0, weight=0.5)
    window.document.set_fields("Rename", name="mine")
    window.document.select(2)
    window.view.set_time(3.25)
    before = everything(window)
    WAYS[way](window, other)
    assert [title for title, _text in dialogs.questions] == ["Unsaved changes"]
    assert everything(window) == before and window.document.undo_stack.count() == 2
    assert not dialogs.errors


def _failing_save(kind, monkeypatch, folder: Path):
    """Make the next save of a file in ``folder`` fail as ``kind`` does."""
    if kind == "read-only folder":   # (tests may run as root, whom a chmod does not stop)
        def refuse(*args, **kwargs):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(folder))
        monkeypatch.setattr(tempfile, "mkstemp", refuse)
        return "read-only", "Permission denied"
    if kind == "disk full":           # the data fills the disk: the write (or its flush to disk) fails
        def full(fd):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        monkeypatch.setattr(os, "fsync", full)
        return "free some space", "No space left on device"
    raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["read-only folder", "disk full", "a folder at the path"])
def test_a_save_that_fails_keeps_the_file_byte_for_byte_and_says_what_to_do(window, monkeypatch, sample_path,
                                                                             capfd, kind):
    dialogs = Dialogs(monkeypatch)
    before = sample_path.read_bytes()
    window.document.edit_term(0, weight=0.5)
    if kind == "a folder at the path":   # the file was replaced by a folder of its name meanwhile
        sample_path.unlink()
        sample_path.mkdir()
        (sample_path / "inside.txt").write_text("keep")
        fix, reason = "a folder has that name", "Is a directory"
        assert not window.save()
    else:
        with monkeypatch.context() as failing:
            fix, reason = _failing_save(kind, failing, sample_path.parent)
            assert not window.save()
    [(title, text)] = dialogs.errors
    assert title == "Cannot save" and "\n" not in text
    assert text.startswith(f"{sample_path.resolve()}: {reason}; ") and fix in text and "File > Save As" in text
    if kind == "a folder at the path":
        assert [p.name for p in sample_path.iterdir()] == ["inside.txt"]
    else:
        assert sample_path.read_bytes() == before
    assert sorted(p.name for p in sample_path.parent.iterdir()) == ["valley.json"]   # no temporary left
    assert window.document.is_modified() and window.isWindowModified()
    assert "Traceback" not in capfd.readouterr().err
    window.document.undo_stack.setClean()


def test_save_as_into_a_folder_that_is_not_there_names_it(window, monkeypatch, tmp_path, sample_path):
    dialogs = Dialogs(monkeypatch, save_path=str(tmp_path / "gone" / "fog.json"))
    window.document.edit_term(0, weight=0.5)
    assert not window.save_as()
    [(_title, text)] = dialogs.errors
    assert f"the folder {tmp_path / 'gone'} is not there" in text
    assert window.document.path == str(sample_path.resolve()) and window.document.is_modified()
    window.document.undo_stack.setClean()


def test_save_over_a_file_another_program_changed_asks_and_no_keeps_theirs(window, monkeypatch, sample_path):
    dialogs = Dialogs(monkeypatch, QMessageBox.No)
    window.document.edit_term(0, weight=0.5)
    theirs = fogcore.dumps(fogcore.FogDesign(name="their edit")).encode()
    sample_path.write_bytes(theirs)
    assert not window.save()
    [(title, text)] = dialogs.questions
    assert title == "File changed on disk" and str(sample_path.resolve()) in text and "Save As" in text
    assert sample_path.read_bytes() == theirs and window.document.is_modified()
    dialogs.answer = QMessageBox.Yes
    assert window.save() and len(dialogs.questions) == 2
    assert fogcore.load(sample_path) == window.document.design and not window.document.is_modified()
    # saved here: the next save asks nothing; a file deleted meanwhile is written again unasked
    window.document.edit_term(0, weight=0.25)
    assert window.save() and len(dialogs.questions) == 2
    window.document.edit_term(0, weight=0.125)
    sample_path.unlink()
    assert window.save() and len(dialogs.questions) == 2
    assert fogcore.load(sample_path).terms[0].weight == 0.125


@pytest.mark.parametrize("other", ["scene.json", "picture.png"])
def test_save_as_over_a_file_that_is_not_a_design_asks_again(window, monkeypatch, tmp_path, sample_path, other):
    target = tmp_path / other
    target.write_bytes(json.dumps({"mesh": "terrain.glb"}).encode() if other.endswith(".json")
                       else b"\x89PNG\r\n\x1a\n not a design")
    before = target.read_bytes()
    dialogs = Dialogs(monkeypatch, QMessageBox.No, save_path=str(target))
    assert not window.save_as()
    [(title, text)] = dialogs.questions
    assert title == "Replace a file that is not a design?" and str(target) in text
    assert ("is a scene" in text) == other.endswith(".json")
    assert target.read_bytes() == before and window.document.path == str(sample_path.resolve())
    dialogs.answer = QMessageBox.Yes
    assert window.save_as()
    assert fogcore.load(target) == window.document.design and window.document.path == str(target.resolve())


def test_a_slider_taken_back_to_where_it_was_saved_is_not_modified(window):
    doc = window.document
    start = doc.design.terms[0].weight
    for weight in (0.5, 0.6, start):   # one drag (merged), back to the saved value
        doc.edit_term(0, merge="weight", weight=weight)
    doc.end_merge()
    assert doc.undo_stack.count() == 0
    assert not doc.is_modified() and not window.isWindowModified()
    doc.edit_term(0, merge="weight", weight=0.5)   # a drag away from it is one step, and modified
    assert doc.undo_stack.count() == 1 and window.isWindowModified()


# --- recovery ------------------------------------------------------------------------------------------


@pytest.fixture
def recovery_folder(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "recovery"
    folder.mkdir()
    monkeypatch.setenv("FOGDESIGN_RECOVERY_DIR", str(folder))
    return folder


def _dead_pids(count: int) -> list[int]:
    """Pids of processes that have exited (no editor owns a session file of those names)."""
    pids = []
    for _ in range(count):
        proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                              text=True, check=True)
        pids.append(int(proc.stdout))
    assert not any(recovery._alive(pid) for pid in pids)
    return pids


EDITOR = """
import json, sys, time
from PySide6.QtWidgets import QMessageBox
QMessageBox.question = staticmethod(lambda *a, **k: QMessageBox.No)
from app import cli
window = cli.start_editor(sys.argv[1], sys.argv[2])
window.document.edit_term(0, weight=float(sys.argv[3]))
window.document.set_fields("Rename", name=sys.argv[4])
window.view.set_time(100 * float(sys.argv[3]))   # the timeline's time: 1.25 s, 2.5 s
window.view.camera.orbit(4000 * float(sys.argv[3]), 0)   # a view of its own: 50 px, 100 px of orbit
window.autosaver.write()        # what the autosave timer does 3 s after the edit
print(window.autosaver.path, flush=True)
print(json.dumps(window.view.camera.view_matrix().tolist()), flush=True)
while True:
    time.sleep(1)
"""


def _editor_killed_after_an_edit(design: Path, weight: float, name: str) -> subprocess.Popen:
    """An editor process (``fogdesign edit DESIGN --scene countryside``) that edited the design, orbited,
    autosaved it and is still running; the caller kills it. It prints its recovery file's path, then its
    view matrix (JSON)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-c", EDITOR, str(design), str(SCENES / "countryside.json"),
                             str(weight), name], stdout=subprocess.PIPE, text=True, env=env, cwd=ROOT)


def test_two_editors_killed_with_unsaved_work_both_are_offered(qtbot, monkeypatch, recovery_folder, tmp_path,
                                                               sample_path):
    """Two editors at once, each its own recovery file; SIGKILL both; the next start offers one, at the
    view it was at, keeps the other for the start after, which offers it."""
    second = tmp_path / "second.json"
    second.write_bytes(sample_path.read_bytes())
    editors = [_editor_killed_after_an_edit(sample_path, 0.0125, "first mist"),
               _editor_killed_after_an_edit(second, 0.025, "second mist")]
    sessions, views = [], {}
    for editor, name in zip(editors, ("first mist", "second mist")):
        sessions.append(Path(editor.stdout.readline().strip()))
        views[name] = np.array(json.loads(editor.stdout.readline()))
        assert sessions[-1].name == f"session-{recovery._host()}-{editor.pid}.json"
    for editor in editors:
        editor.send_signal(signal.SIGKILL)
        editor.wait()
        editor.stdout.close()
    assert sorted(recovery.orphaned_sessions()) == sorted(sessions)
    dialogs = Dialogs(monkeypatch, QMessageBox.Yes)
    window = cli.start_editor(None, None)
    qtbot.addWidget(window)
    [(title, text)] = dialogs.questions
    doc = window.document
    recovered = {"first mist": sample_path, "second mist": second}[doc.design.name]
    assert title == "Recover unsaved work?" and recovered.name in text
    assert doc.path == str(recovered.resolve()) and window.isWindowModified()
    assert doc.design.terms[0].weight == {"first mist": 0.0125, "second mist": 0.025}[doc.design.name]
    assert window.view.scene_path == str((SCENES / "countryside.json").resolve())
    assert window.view.t == 100 * doc.design.terms[0].weight
    assert np.array_equal(window.view.camera.view_matrix(), views[doc.design.name])
    left = recovery.orphaned_sessions()
    assert len(left) == 1 and "1 more autosave" in window.statusBar().currentMessage()
    # the recovered work is autosaved at once under this editor's name
    autosaved = recovery.read_session(window.autosaver.path)
    assert autosaved.design == doc.design and autosaved.path == doc.path and autosaved.t == window.view.t
    assert autosaved.scene == window.view.scene_path
    doc.undo_stack.setClean()
    window.close()
    dialogs.questions.clear()
    again = cli.start_editor(None, None)
    qtbot.addWidget(again)
    [(_title, text)] = dialogs.questions
    other = second if recovered == sample_path else sample_path
    assert other.name in text and again.document.path == str(other.resolve())
    assert np.array_equal(again.view.camera.view_matrix(), views[again.document.design.name])
    assert recovery.orphaned_sessions() == []
    again.document.undo_stack.setClean()


def test_declining_the_newest_crashed_session_offers_the_next(qtbot, monkeypatch, recovery_folder, sample_path):
    older, newer = (recovery_folder / f"session-{pid}.json" for pid in _dead_pids(2))
    for path, name, stamp in ((older, "older", 1000), (newer, "newer", 2000)):
        path.write_text(json.dumps({"path": "", "scene": "", "time": stamp,
                                    "design": fogcore.to_dict(fogcore.FogDesign(name=name))}))
        os.utime(path, (stamp, stamp))
    dialogs = Dialogs(monkeypatch, QMessageBox.No)
    window = cli.start_editor(None, None)
    qtbot.addWidget(window)
    assert ["'newer'" in text for _t, text in dialogs.questions] == [True, False]
    assert "'older'" in dialogs.questions[1][1] and list(recovery_folder.iterdir()) == []


def test_only_this_machines_crashes_are_offered(qtbot, monkeypatch, recovery_folder):
    """A home folder shared by two machines: the other's editors may be running (their pids mean nothing
    here); a file of this machine written before it last started was a crash, whatever now has its pid."""
    dead = _dead_pids(1)[0]
    design = fogcore.to_dict(fogcore.FogDesign(name="work"))
    elsewhere = recovery_folder / f"session-other_host.lan-{dead}.json"
    elsewhere.write_text(json.dumps({"path": "", "design": design, "boot": "another boot"}))
    before_reboot = recovery_folder / f"session-{recovery._host()}-{os.getppid()}.json"  # a live pid now
    before_reboot.write_text(json.dumps({"path": "", "design": design, "boot": "before the reboot"}))
    assert recovery._boot() not in ("", "before the reboot")   # (Linux: the test machine's boot id)
    assert recovery.orphaned_sessions() == [before_reboot]
    dialogs = Dialogs(monkeypatch, QMessageBox.No)
    window = cli.start_editor(None, None)
    qtbot.addWidget(window)
    assert len(dialogs.questions) == 1 and elsewhere.exists() and not before_reboot.exists()
    # this editor's own file says its boot, and is never another's orphan
    window.document.edit_term(0, weight=0.5)
    window.autosaver.write()
    assert json.loads(window.autosaver.path.read_text())["boot"] == recovery._boot()
    assert recovery.orphaned_sessions() == []
    window.document.undo_stack.setClean()


BAD_SESSIONS = {
    "cut short": ('{"path": "", "design": {"form', "not JSON", False),
    "a list": ("[1, 2]", "holds no autosaved design", False),
    "no design": ('{"path": "/x.json"}', "holds no autosaved design", False),
    "bad names": ('{"path": 5, "scene": [], '
                  '"design": {"format": "fogdesign", "version": 1, "name": "x", "terms": []}}', None, False),
    "newer format": ('{"path": "", "design": {"format": "fogdesign", "version": 9, "terms": []}}',
                     "/version: the file comes from a newer fogdesign", True),
    "times past a float": ('{"path": "", "time": 1' + "0" * 400 + ', "t": -1' + "0" * 400 + ', '
                           '"design": {"format": "fogdesign", "version": 1, "name": "x", "terms": []}}', None, False),
}


@pytest.mark.parametrize("case", BAD_SESSIONS)
def test_a_bad_recovery_file_is_one_line_and_never_blocks_startup(qtbot, monkeypatch, recovery_folder, capfd,
                                                                   sample_path, case):
    text, words, kept = BAD_SESSIONS[case]
    session = recovery_folder / f"session-{_dead_pids(1)[0]}.json"
    session.write_text(text)
    dialogs = Dialogs(monkeypatch, QMessageBox.Yes)
    window = cli.start_editor(str(sample_path), None)
    qtbot.addWidget(window)
    assert window.isVisible()
    err = capfd.readouterr().err
    if words is None:    # paths that are not text, times that are not floats, are taken as none: the design is
        # offered and recovered
        assert len(dialogs.questions) == 1 and not session.exists() and err == ""
        assert window.document.path == "" and window.isWindowModified()
        window.document.undo_stack.setClean()
        return
    assert dialogs.questions == [] and dialogs.errors == [] and "Traceback" not in err
    assert window.document.path == str(sample_path.resolve()) and not window.isWindowModified()
    [line] = err.splitlines()
    assert line.startswith(f"fogdesign: cannot recover {session}") and words in line
    assert line.endswith("kept for the newer fogdesign to recover" if kept else "removed")
    assert session.exists() == kept and window.statusBar().currentMessage() == line


def test_recovery_of_work_whose_file_is_gone_keeps_the_work_untitled_and_says_so(qtbot, monkeypatch,
                                                                                 recovery_folder, tmp_path,
                                                                                 sample_path):
    """The original moved (saved elsewhere, then removed) or replaced by a folder after the crash."""
    session = recovery_folder / f"session-{_dead_pids(1)[0]}.json"
    unsaved = fogcore.FogDesign(name="unsaved")
    session.write_text(json.dumps({"path": str(sample_path), "scene": "", "design": fogcore.to_dict(unsaved)}))
    sample_path.unlink()
    sample_path.mkdir()
    Dialogs(monkeypatch, QMessageBox.Yes)
    window = cli.start_editor(None, None)
    qtbot.addWidget(window)
    assert window.document.design == unsaved and window.document.path == "" and window.isWindowModified()
    message = window.statusBar().currentMessage()
    assert f"its file {sample_path} cannot be opened now" in message and "Save asks where" in message
    window.document.undo_stack.setClean()


def test_an_autosave_that_fails_says_so_once(window, monkeypatch, tmp_path):
    """The recovery folder cannot be made (a file has its name): the status bar says the work is not safe
    from a crash, once; no temporary is left; the next autosave that works clears the state."""
    blocked = tmp_path / "blocked"
    blocked.write_text("a file, not a folder")
    saver = window.autosaver
    monkeypatch.setattr(saver, "path", blocked / "session.json")
    lines = []
    saver.failed.connect(lines.append)
    window.document.edit_term(0, weight=0.5)
    saver.write()
    saver.write()
    assert len(lines) == 1 and window.statusBar().currentMessage() == lines[0]
    assert lines[0].startswith(f"Autosave failed: {blocked}: ") and "not safe from a crash" in lines[0]
    assert blocked.read_text() == "a file, not a folder"
    monkeypatch.setattr(saver, "path", tmp_path / "recovery-ok" / "session.json")
    saver.write()
    assert recovery.read_session(saver.path).design == window.document.design
    monkeypatch.setattr(saver, "path", blocked / "session.json")
    saver.write()
    assert len(lines) == 2
    window.document.undo_stack.setClean()


def test_changes_discarded_at_close_leave_no_recovery_file_to_come(window, monkeypatch):
    """An autosave due when the window closes with Discard would have left a file that the next start
    offers as a crash."""
    Dialogs(monkeypatch, QMessageBox.Discard)
    window.document.edit_term(0, weight=0.5)
    saver = window.autosaver
    assert saver.timer.isActive()
    assert window.close()
    assert not saver.timer.isActive() and not saver.path.exists()
    window.document.undo_stack.setClean()


def test_recovery_after_save_as_elsewhere_comes_back_on_the_new_file(qtbot, window, monkeypatch, tmp_path,
                                                                     sample_path):
    """Opened valley.json, saved as copy.json, edited on, crashed: the work comes back on copy.json, and
    undo gives copy.json's contents, not valley.json's."""
    from app.mainwindow import MainWindow

    copy = tmp_path / "copy.json"
    Dialogs(monkeypatch, QMessageBox.Discard, save_path=str(copy))
    window.document.edit_term(0, weight=0.5)
    assert window.save_as()
    saved = copy.read_bytes()
    window.document.edit_term(0, weight=0.25)
    window.autosaver.write()
    crashed = window.autosaver.path.with_name(f"session-{_dead_pids(1)[0]}.json")
    os.replace(window.autosaver.path, crashed)
    window.document.undo_stack.setClean()
    other = MainWindow()
    qtbot.addWidget(other)
    assert other.recover(crashed)
    assert other.document.path == str(copy.resolve()) and other.document.design.terms[0].weight == 0.25
    other.document.undo_stack.undo()
    assert fogcore.dumps(other.document.design).encode() == saved and not other.isWindowModified()
    assert sample_path.read_text() != saved.decode()
    crashed.unlink()
    other.autosaver.discard()
