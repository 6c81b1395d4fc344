"""Autosave to a recovery file while there are unsaved changes; offer it after a crash.

One file per running editor, ``session-<host>-<pid>.json`` in the recovery folder
(``$FOGDESIGN_RECOVERY_DIR``, else QStandardPaths AppLocalData/recovery, e.g.
~/.local/share/fogdesign/recovery). It is written a few seconds after a change
and removed when the work is saved or the editor closes normally; a file of this
machine whose process is gone, or that was written before the machine last started
(its pid since taken by another process), is what a crash left behind. Another
machine's files (a home folder shared over the network) are left to that machine:
its editor may be running. (A ``session-<pid>.json`` of earlier versions is this
machine's.)
"""
from __future__ import annotations

import json
import os
import re
import socket
import time
from pathlib import Path
from typing import NamedTuple

from PySide6.QtCore import QObject, QStandardPaths, QTimer, Signal

import fogcore
from fogcore import DesignError, FogDesign
from fogcore.format_fields import VERSION

from . import design_scenes, environment
from .json_number import finite_number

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


def _host() -> str:
    """This machine's name as a session file's name holds it (no '-', no '/')."""
    return re.sub(r"[^A-Za-z0-9.]", "_", socket.gethostname()) or "localhost"


def _boot() -> str:
    """This boot's id (Linux; "" elsewhere): a session written under another one was a crash."""
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text(encoding="ascii").strip()
    except OSError:
        return ""


def _orphaned(path: Path) -> bool:
    """Whether the session file ``path`` is this machine's and its editor is gone; ValueError for
    another name."""
    host, _, pid = path.stem[len("session-"):].rpartition("-")
    pid = int(pid)
    if host and host != _host():
        return False
    if not _alive(pid):
        return True
    try:
        boot = json.loads(path.read_text(encoding="utf-8")).get("boot", "")
    except (OSError, ValueError, AttributeError):   # unreadable: read_session says why when it is offered
        boot = ""
    return bool(boot) and boot != _boot()


def orphaned_sessions() -> list[Path]:
    """Recovery files of editors of this machine that did not close normally, newest first."""
    found = []
    for path in recovery_dir().glob("session-*.json"):
        try:
            if _orphaned(path):
                found.append((path.stat().st_mtime, path))
        except (ValueError, OSError):   # another name; or removed meanwhile (another editor starting)
            continue
    return [path for _mtime, path in sorted(found, reverse=True)]


def remove(path: Path) -> None:
    """Remove the recovery file ``path`` if it is there (a read-only folder leaves it: best effort)."""
    try:
        Path(path).unlink(missing_ok=True)
    except OSError:
        pass


class RecoveryError(ValueError):
    """A recovery file this editor cannot open; ``str()`` is one line naming the file, what is wrong and
    what to do. ``newer``: it holds a design of a newer format (a newer fogdesign can recover it)."""

    def __init__(self, message: str, newer: bool = False):
        super().__init__(message)
        self.newer = newer


class Session(NamedTuple):
    """What a recovery file holds: the unsaved design, the file it came from and the scene it was shown
    on ("" for none), the scene mesh's up axis ("y", "z" or None), when it was written (seconds since
    the epoch, 0.0 if it does not say), the timeline's time then (seconds) and the view then (a
    :func:`app.design_scenes.kept_view` as written, checked where it is restored; None in a file of
    an earlier version, or written with no scene open)."""

    design: FogDesign
    path: str
    scene: str
    scene_up: str | None
    saved: float
    t: float
    view: dict | None = None


def read_session(path: Path) -> Session:
    """The :class:`Session` in a recovery file; raises :class:`RecoveryError` for any file it cannot read
    (not JSON, not a session, a design that is bad or from a newer format)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        raise RecoveryError(f"{path}: cannot be read ({getattr(error, 'strerror', None) or error})") from None
    except ValueError as error:
        raise RecoveryError(f"{path}: not JSON ({error}); it was cut short, nothing in it can be recovered") from None
    if not isinstance(data, dict) or not isinstance(data.get("design"), dict):
        raise RecoveryError(f"{path}: holds no autosaved design (not a fogdesign recovery file)")
    newer = isinstance(data["design"].get("version"), int) and data["design"]["version"] > VERSION
    try:
        design = fogcore.from_dict(data["design"], source=f"{path} (its design)")
    except DesignError as error:
        raise RecoveryError(str(error), newer) from None
    original, scene = (value if isinstance(value, str) else "" for value in (data.get("path"), data.get("scene")))
    up = data.get("scene_up") if data.get("scene_up") in ("y", "z") else None
    return Session(design, original, scene, up, finite_number(data.get("time")) or 0.0,
                   finite_number(data.get("t")) or 0.0, data.get("view"))


class Autosaver(QObject):
    """Writes the document's unsaved design (and the view's scene file, time and camera) to this editor's
    recovery file: a few seconds after an edit, and while the work is unsaved, again when the view moved
    or the timeline's time did (looked at every ``interval_ms``). ``kept_view()``: the view to write (a
    :func:`app.design_scenes.kept_view`; None: the view state's camera, naming no scene camera).

    ``failed(str)``: a write failed (a full disk, a read-only recovery folder), the line saying so and
    that the work is not safe from a crash until saved; once, until a write succeeds again."""

    failed = Signal(str)

    def __init__(self, document, view, parent=None, interval_ms: int = AUTOSAVE_MS, kept_view=None):
        super().__init__(parent)
        self._failing = False
        self.document = document
        self.view = view
        self.kept_view = kept_view or (lambda: design_scenes.kept_view(view.camera, "", view.scene_file))
        self._written = None   # (view, time) the last autosave wrote
        self.path = recovery_dir() / f"session-{_host()}-{os.getpid()}.json"
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.write)
        self.watch = QTimer(self)     # while the work is unsaved: the view or time moved since the last autosave?
        self.watch.setInterval(interval_ms)
        self.watch.timeout.connect(self._on_watch)
        document.undo_stack.indexChanged.connect(self._on_change)
        document.modified_changed.connect(self._on_modified)

    def _on_change(self, _index) -> None:
        try:
            if self.document.is_modified() and not self.timer.isActive():
                self.timer.start()
        except RuntimeError:  # the window is being destroyed
            pass

    def _on_modified(self, modified: bool) -> None:
        if modified:
            self.watch.start()
        else:
            self.discard()

    def _on_watch(self) -> None:
        """A camera move or a time scrubbed to changes no design: an autosave for it too, unless one is due
        anyway."""
        if not self.timer.isActive() and (self.kept_view(), self.view.t) != self._written:
            self.write()

    def write(self) -> None:
        if not self.document.is_modified():
            return
        view, t = self.kept_view(), self.view.t
        data = {"path": self.document.path, "scene": self.view.scene_path,
                "scene_up": getattr(self.view.scene, "up", "y"), "time": time.time(), "boot": _boot(),
                "t": t, "view": view,
                "design": fogcore.to_dict(self.document.design)}
        tmp = self.path.with_suffix(".tmp")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_text(json.dumps(data), encoding="utf-8")
            os.replace(tmp, self.path)
        except OSError as error:   # best effort: the user still has the open document, and is told
            remove(tmp)
            if not self._failing:
                self.failed.emit(f"Autosave failed: {self.path.parent}: {error.strerror or error}; the unsaved "
                                 "work is not safe from a crash until you save it")
            self._failing = True
            return
        self._failing = False
        self._written = (view, t)

    def discard(self) -> None:
        """No recovery file, and none to come from an autosave already due (the work was saved, or
        discarded as the window closed)."""
        self.timer.stop()
        self.watch.stop()
        remove(self.path)
