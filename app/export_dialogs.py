"""File > Export > Volume...: bake the design into density.npy / .vol / .vdb without freezing the editor.

The bake is :func:`fogcore.export.volume.export_volume` run on a worker
thread; a window-modal :class:`QProgressDialog` shows its slabs and its
Cancel sets the flag that the bake's ``cancel`` callback polls, so a cancelled
export writes nothing. The event loop keeps running meanwhile (the viewport
repaints, the window moves). :class:`VolumeExportDialog` asks for the grid: the cells
along the box's longest side (as ``fogdesign export --resolution N`` counts them), the time (default: the
editor's) and the box (default: the one ``fogdesign export volume`` bakes without ``--bounds``, editable).
Each export's file dialog starts in the folder that kind of export last wrote to (:func:`export_folder`),
and the grid dialogs at the cells along the longest side last exported: both kept in the editor's settings.
"""
from __future__ import annotations

import errno
import threading
from pathlib import Path

import numpy as np
from PySide6.QtCore import QEventLoop, QObject, Qt, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QCheckBox, QDialog, QDialogButtonBox, QFileDialog, QFormLayout, QHBoxLayout, QLabel,
                               QMessageBox, QProgressDialog, QPushButton, QSpinBox)

from fogcore.export.grid import BakeGrid, GridError, cells_text, resolution_along_longest
from fogcore.export.volume import FORMATS, Cancelled, export_volume, size_text
from fogcore.families.base import MAX_LENGTH
from fogcore.format_fields import MAX_TIME

from .editor_settings import settings
from .fields import NumberBox, Vec3Field


FORMATS_KEY = "export/volume_formats"
"""The settings key of the volume files (``npy,vol,vdb``) the last volume dialog was accepted with."""
FORMAT_LABELS = {"npy": ".npy (numpy)", "vol": ".vol (Mitsuba)", "vdb": ".vdb (OpenVDB: Blender, Houdini)"}
CELLS_KEY = "export/cells"
"""The settings key of the cells along the box's longest side the last grid dialog was accepted with."""


def kept_cells() -> int:
    """The cells along the longest side the last grid dialog was accepted with (:data:`CELLS_KEY`), 128 at first
    or where the settings hold no whole number there (an editor.ini edited by hand)."""
    try:
        return int(str(settings().value(CELLS_KEY, 128)))
    except ValueError:
        return 128


def export_folder(window, kind: str) -> str:
    """The folder the file dialog of the export ``kind`` ("glsl", "volume", "blender", ...) starts in: the one
    that kind last wrote to, while it is there, else the design's (the editor's other file dialogs' folder)."""
    last = settings().value(f"export/folder/{kind}") or ""
    return last if last and Path(last).is_dir() else window._folder()


def export_stem(window) -> str:
    """The name an export's files start from: the design file's stem (``bridge`` for bridge.json), ``fog`` for
    a design never saved."""
    return Path(window.document.path).stem if window.document.path else "fog"


def remember_export_folder(kind: str, folder) -> None:
    """Keep ``folder`` (where the export ``kind`` just wrote) for that kind's next file dialog."""
    settings().setValue(f"export/folder/{kind}", str(Path(folder).resolve()))


def write_failure(place, error: OSError) -> str:
    """The line for an export that could not write at ``place`` (the file or folder the user picked): the
    system's words and what to do (the OSError itself names a temporary file beside it, or nothing)."""
    if error.errno in (errno.ENOSPC, errno.EDQUOT):
        fix = "free some space on that disk, or export to a folder on another"
    elif error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        fix = "the folder is read-only: export to one you can write to"
    elif error.errno == errno.ENOENT:
        fix = "the folder is not there (moved or deleted?): export to one that is"
    elif error.errno in (errno.EEXIST, errno.ENOTDIR):
        fix = "a file has the folder's name: export to another folder"
    else:
        fix = "export to another folder"
    return f"{place}: cannot write the export ({error.strerror or error}); {fix}"


class ExportJob(QObject):
    """One bake on a worker thread: ``bake(progress, cancel)`` returns the files written, calls
    ``progress(done, total)`` as it goes and polls ``cancel()``, raising
    :class:`~fogcore.export.volume.Cancelled` when it turns true (as :func:`~fogcore.export.volume.export_volume`
    and the scene exports built on it do). Emits ``progress(done, total)`` then ``finished(files)`` or
    ``failed(text)`` ("" when cancelled); ``place`` is the file or folder the bake writes, which a
    write error's line names (:func:`write_failure`)."""

    progress = Signal(int, int)
    finished = Signal(list)
    failed = Signal(str)

    def __init__(self, bake, place, parent=None):
        super().__init__(parent)
        self.cancel_requested = threading.Event()
        self._bake, self._place = bake, place
        self._thread = threading.Thread(target=self._run, name="export", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def cancel(self) -> None:
        self.cancel_requested.set()

    def wait(self, timeout=None) -> None:
        self._thread.join(timeout)

    def _run(self) -> None:
        try:
            files = self._bake(self.progress.emit, self.cancel_requested.is_set)
        except Cancelled:
            self.failed.emit("")
        except OSError as error:
            self.failed.emit(write_failure(self._place, error))
        except Exception as error:  # OSError, a refused overwrite, a missing OpenVDB: shown in a dialog, one line
            self.failed.emit(" ".join(str(error).split()))
        else:
            self.finished.emit([str(f) for f in files])


def run_job(parent, bake, place, title: str = "Export volume", label: str = "Baking the fog volume...") -> list[str]:
    """Run ``bake`` (see :class:`ExportJob`; ``place``: the file or folder it writes) behind a cancellable progress
    dialog titled ``title`` that says ``label`` and, under it, ``place`` (it said "Baking the fog volume..." alone);
    return the files, [] if cancelled, or raise RuntimeError with the one-line reason it failed."""
    dialog = QProgressDialog(f"{label}\ninto {place}", "Cancel", 0, 1, parent)
    dialog.setWindowTitle(title)
    dialog.setWindowModality(Qt.WindowModal)
    dialog.setMinimumDuration(0)
    job = ExportJob(bake, place)
    outcome = {}
    loop = QEventLoop()

    def on_progress(done, total):
        dialog.setMaximum(total)
        dialog.setValue(done)

    def on_end(key, value):
        outcome[key] = value
        loop.quit()

    job.progress.connect(on_progress, Qt.QueuedConnection)
    job.finished.connect(lambda files: on_end("files", files), Qt.QueuedConnection)
    job.failed.connect(lambda text: on_end("error", text), Qt.QueuedConnection)
    dialog.canceled.connect(job.cancel)
    job.start()
    loop.exec()
    job.wait()
    dialog.reset()
    dialog.deleteLater()
    if outcome.get("error"):
        raise RuntimeError(outcome["error"])
    return outcome.get("files", [])


def run_export(parent, design, out_dir, grid: BakeGrid, times=(0.0,), design_file=None, formats=FORMATS):
    """:func:`run_job` of :func:`~fogcore.export.volume.export_volume`: the design on ``grid`` at ``times`` into
    ``out_dir``, its ``formats`` (and volume.json); ``design_file`` is the design's file that ``volume.json`` names
    (None, written null: a design never saved)."""
    return run_job(parent, lambda progress, cancel: export_volume(design, out_dir, grid, list(times),
                                                                  formats=formats, design_file=design_file,
                                                                  progress=progress, cancel=cancel), out_dir,
                   label=f"Baking the fog volume, {grid_text(grid)}...")


def automatic_bounds(design, scene, t: float):
    """((2, 3) box, note): the box ``fogdesign export volume`` bakes without ``--bounds``
    (:func:`fogcore.export.extent.default_box` at time ``t``), the note saying how a flat scene's box grew ("" for
    any other); ValueError saying why there is none."""
    from fogcore.export.extent import default_box

    try:
        return default_box(design, [t], scene)
    except ValueError as error:
        raise ValueError(f"The design's {error}: give the box, or open a scene (File > Open Scene) to bake over "
                         "its bounds.") from None


class VolumeExportDialog(QDialog):
    """The bake's grid: cells along the box's longest side (the others in proportion, cells about cubic:
    :func:`~fogcore.export.grid.resolution_along_longest`; the line under it gives the grid, the cell and the
    memory a grid takes), the time (s) and the box (min and max corner, scene units).

    The time starts at ``t`` (the editor's), the box at :func:`automatic_bounds` for that time, and
    follows the time until the user edits it ("Automatic box" brings it back); the note under it says how a
    flat scene's box was given a height. Without an automatic
    box (a design that fills all space, no scene) the box starts empty and says why; OK waits for a
    valid grid. :meth:`grid` and :meth:`times` are what the bake gets.
    """

    def __init__(self, design, scene, t: float, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Export volume")
        self._design, self._scene, self._box_edited = design, scene, False
        self.cells = QSpinBox()
        self.cells.setRange(4, 1024)
        self.cells.setValue(kept_cells())
        self.cells.setToolTip("Cells along the box's longest side; the other sides get cells of about the same "
                              "size (as fogdesign export --resolution N counts them; NX,NY,NZ sets each axis)")
        self.shape = QLabel()
        kept = str(settings().value(FORMATS_KEY, ",".join(FORMATS))).split(",")
        self.format_boxes = {fmt: QCheckBox(label) for fmt, label in FORMAT_LABELS.items()}
        for fmt, box in self.format_boxes.items():
            box.setChecked(fmt in kept or not any(f in FORMATS for f in kept))
            box.toggled.connect(self._check)
        self.time = NumberBox()
        self.time.setRange(-MAX_TIME, MAX_TIME)
        self.time.setDecimals(3)
        self.time.setSuffix(" s")
        self.time.setValue(float(t))
        self.low, self.high = (Vec3Field(-MAX_LENGTH, MAX_LENGTH, decimals=4, step=1.0) for _ in range(2))
        self.note = QLabel()
        self.note.setWordWrap(True)
        automatic = QPushButton("Automatic box")
        self.buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
        form = QFormLayout(self)
        cells = QHBoxLayout()
        cells.addWidget(self.cells)
        cells.addWidget(self.shape, 1)
        form.addRow("Cells along the longest side", cells)   # no colons: as the editor's other forms
        files = QHBoxLayout()
        for box in self.format_boxes.values():
            files.addWidget(box)
        files.addStretch(1)
        self.files_row = files
        form.addRow("Files", files)
        form.addRow("Time", self.time)
        form.addRow("Box min", self.low)
        form.addRow("Box max", self.high)
        form.addRow(automatic, self.note)
        form.addRow(self.buttons)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        automatic.clicked.connect(self.fill_automatic_box)
        self.time.valueChanged.connect(lambda _: self._box_edited or self.fill_automatic_box())
        for corner in (self.low, self.high):
            corner.edited.connect(self._on_box_edited)
        self.cells.valueChanged.connect(self._check)
        self.fill_automatic_box()

    def fill_automatic_box(self) -> None:
        """Show :func:`automatic_bounds` at the dialog's time (or why there is none)."""
        self._box_edited = False
        try:
            (low, high), self._flat = automatic_bounds(self._design, self._scene, self.time.value())
        except ValueError as error:
            low, high, self._reason, self._flat = (0.0,) * 3, (0.0,) * 3, str(error), ""
        else:
            self._reason = ""
        self.low.set_value(low)
        self.high.set_value(high)
        self._check()

    def _on_box_edited(self, *_) -> None:
        self._box_edited = True
        self._reason = ""
        self._check()

    def accept(self) -> None:
        """OK: the cells along the longest side (and the volume files) are kept for the next grid dialog."""
        settings().setValue(CELLS_KEY, self.cells.value())
        if self.formats():
            settings().setValue(FORMATS_KEY, ",".join(self.formats()))
        super().accept()

    def bake_box(self) -> tuple:
        """The box (min, max corner, scene units) the bake covers: the fields'."""
        return self.low.value(), self.high.value()

    def resolution(self) -> tuple[int, int, int]:
        """(nx, ny, nz): the cells along :meth:`bake_box`'s longest side, the others in proportion."""
        return resolution_along_longest(self.bake_box(), self.cells.value())

    def grid(self) -> BakeGrid:
        """The grid the fields describe (:class:`GridError` if the box is empty or reversed)."""
        return BakeGrid(self.bake_box(), self.resolution())

    def formats(self) -> tuple[str, ...]:
        """The volume files ticked, in :data:`~fogcore.export.volume.FORMATS`' order (volume.json comes with any)."""
        return tuple(fmt for fmt, box in self.format_boxes.items() if box.isChecked())

    def times(self) -> list[float]:
        return [float(self.time.value())]

    def _check(self, *_) -> None:
        try:
            grid = self.grid()
        except GridError as error:
            self.shape.setText("")
            self.note.setText(self._reason or str(error))
            self.buttons.button(QDialogButtonBox.Ok).setEnabled(False)
            return
        self.shape.setText(grid_text(grid))
        if not self.formats():
            self.note.setText("Tick one kind of file at least (.npy, .vol or .vdb) to write.")
        else:
            self.note.setText("" if self._box_edited else self._flat)
        self.buttons.button(QDialogButtonBox.Ok).setEnabled(bool(self.formats()))


def grid_text(grid: BakeGrid) -> str:
    """``127 x 18 x 128 cells of 1.57 x 1.62 x 1.58 (1.12 MiB a grid)``: the grid's shape, its cell (scene
    units) and the memory of one float32 grid (each file a bake writes holds about one per time)."""
    cell = " x ".join(f"{d:.3g}" for d in grid.cell_size)
    memory = size_text(4.0 * float(np.prod(grid.resolution)), ".3g")
    return f"{cells_text(grid.resolution)} of {cell} ({memory} a grid)"


def replace_earlier(window, folder, mark: str, what: str) -> bool:
    """Before an export into ``folder`` replaces an earlier one there, known by its file ``mark`` (relative to
    ``folder``: the ``volume.json`` every bake writes, a page's ``index.html``): ask, as the file exports' Save
    dialogs ask before replacing a file (the folder exports replaced an earlier one without a word). True to
    go on: no earlier export there, or Replace pressed. A folder holding the user's own files is refused by
    the export itself (:mod:`fogcore.overwrite`), in a message."""
    if not (Path(folder) / mark).is_file():
        return True
    answer = QMessageBox.question(window, f"Replace the earlier {what}?",
                                  f"{folder} holds an earlier {what} ({mark}). Replace it with the new export?",
                                  QMessageBox.Yes | QMessageBox.Cancel, QMessageBox.Cancel)
    return answer == QMessageBox.Yes


def export_volume_dialog(window) -> None:
    """Ask for the grid and the folder, then export with a progress dialog; report the outcome."""
    document = window.document
    dialog = VolumeExportDialog(document.design, window.view.scene, window.view.t, window)
    if dialog.exec() != QDialog.Accepted:
        return
    grid, times = dialog.grid(), dialog.times()
    folder = QFileDialog.getExistingDirectory(window, "Export volume into folder", export_folder(window, "volume"))
    if not folder or not replace_earlier(window, folder, "volume.json", "volume export"):
        return
    try:
        files = run_export(window, document.design, folder, grid, times, document.path or None, dialog.formats())
    except RuntimeError as error:
        window.show_error("Cannot export the volume", error)
        return
    if files:
        remember_export_folder("volume", folder)
    window.statusBar().showMessage(f"Exported {len(files)} files to {folder}" if files else "Export cancelled", 5000)


def add_export_menu(window, file_menu):
    """File > Export > Volume...; returns the Export menu."""
    menu = file_menu.addMenu("E&xport")
    action = QAction("&Volume (OpenVDB, Mitsuba, numpy)...", window)
    action.setStatusTip("Bake the fog's density on a grid for offline renderers")
    action.triggered.connect(lambda: export_volume_dialog(window))
    menu.addAction(action)
    window.export_volume_action = action
    return menu
