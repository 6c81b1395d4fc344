"""Autosave to a recovery file while there are unsaved changes; offer it after a crash.

One file per running editor, ``session-<pid>.json`` in the recovery folder
(``$FOGDESIGN_RECOVERY_DIR``, else QStandardPaths AppLocalData/recovery, e.g.
~/.local/share/fogdesign/recovery). It is written a few seconds after a change
and removed when the work is saved or the editor closes normally; a file whose
process is gone is what a crash left behind.
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

from PySide6.QtCore import QObject, QStandardPaths, QTimer

import fogcore

from . import environment

AUTOSAVE_MS = 3000


def recovery_dir() -> Path:
    chosen = environment.recovery_dir()
    if chosen is not None:
        return chosen
    base = QStandardPaths.writableLocation(QStandardPaths.AppLocalDataLocation)
    if not base:
        base = str(Path.home() / ".local" / "share" / "fogdesign")
    elif Path(base).name != "fogdesign":
        base = str(Path(base).parent / "fogdesign")
    return Path(base) / "recovery"


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def orphaned_sessions() -> list[Path]:
    """Recovery files of editors that did not close normally, newest first."""
    folder = recovery_dir()
    out = []
    for path in folder.glob("session-*.json"):
        try:
            pid = int(path.stem.split("-", 1)[1])
        except ValueError:
            continue
        if not _alive(pid):
            out.append(path)
    return sorted(out, key=lambda p: p.stat().st_mtime, reverse=True)


def read_session(path: Path):
    """(design, original path, scene path, the scene mesh's up axis, saved time) from a recovery file;
    raises DesignError/OSError."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    design = fogcore.from_dict(data["design"], source=str(path))
    up = data.get("scene_up") if data.get("scene_up") in ("y", "z") else None
    return design, data.get("path", ""), data.get("scene", ""), up, data.get("time", 0.0)


class Autosaver(QObject):
    """Writes the document's unsaved design (and the view's scene file) to this editor's recovery file."""

    def __init__(self, document, view, parent=None, interval_ms: int = AUTOSAVE_MS):
        super().__init__(parent)
        self.document = document
        self.view = view
        self.path = recovery_dir() / f"session-{os.getpid()}.json"
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.write)
        document.undo_stack.indexChanged.connect(self._on_change)
        document.modified_changed.connect(self._on_modified)

    def _on_change(self, _index) -> None:
        try:
            if self.document.is_modified() and not self.timer.isActive():
                self.timer.start()
        except RuntimeError:  # the window is being destroyed
            pass

    def _on_modified(self, modified: bool) -> None:
        if not modified:
            self.timer.stop()
            self.discard()

    def write(self) -> None:
        if not self.document.is_modified():
            return
        data = {"path": self.document.path, "scene": self.view.scene_path,
                "scene_up": getattr(self.view.scene, "up", "y"), "time": time.time(),
                "design": fogcore.to_dict(self.document.design)}
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp = self.path.with_suffix(".tmp")
            tmp.write_text(json.dumps(data), encoding="utf-8")
            os.replace(tmp, self.path)
        except OSError:
            pass  # autosave is best effort; the user still has the open document

    def discard(self) -> None:
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
        except OSError:
            pass
