"""File > Export > Volume...: bake the design into density.npy / .vol / .vdb without freezing the editor.

The bake is :func:`fogcore.export.volume.export_volume` run on a worker
thread; a window-modal :class:`QProgressDialog` shows its slabs and its
Cancel sets the flag that the bake's ``cancel`` callback polls, so a cancelled
export writes nothing. The event loop keeps running meanwhile (the viewport
repaints, the window moves). The grid is the scene's bounds when a scene is
open, else the box of the design's fog (refused, with the reason, when the
design fills all space).
"""
from __future__ import annotations

import threading

from PySide6.QtCore import QEventLoop, QObject, Qt, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QInputDialog, QProgressDialog

from fogcore.export.grid import BakeGrid
from fogcore.export.volume import Cancelled, export_volume


class ExportJob(QObject):
    """One export on a worker thread; emits ``progress(done, total)`` then ``finished(files)`` or ``failed(text)``."""

    progress = Signal(int, int)
    finished = Signal(list)
    failed = Signal(str)

    def __init__(self, design, out_dir, grid: BakeGrid, times, parent=None):
        super().__init__(parent)
        self.cancel_requested = threading.Event()
        self._args = (design, out_dir, grid, list(times))
        self._thread = threading.Thread(target=self._run, name="volume-export", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def cancel(self) -> None:
        self.cancel_requested.set()

    def wait(self, timeout=None) -> None:
        self._thread.join(timeout)

    def _run(self) -> None:
        design, out_dir, grid, times = self._args
        try:
            files = export_volume(design, out_dir, grid, times, progress=self.progress.emit,
                                  cancel=self.cancel_requested.is_set)
        except Cancelled:
            self.failed.emit("")
        except Exception as error:  # OSError, a missing OpenVDB: shown in a dialog, one line
            self.failed.emit(" ".join(str(error).split()))
        else:
            self.finished.emit([str(f) for f in files])


def run_export(parent, design, out_dir, grid: BakeGrid, times=(0.0,)):
    """Run the export behind a cancellable progress dialog; return the files, [] if cancelled, or raise
    RuntimeError with the one-line reason it failed."""
    dialog = QProgressDialog("Baking the fog volume...", "Cancel", 0, 1, parent)
    dialog.setWindowTitle("Export volume")
    dialog.setWindowModality(Qt.WindowModal)
    dialog.setMinimumDuration(0)
    job = ExportJob(design, out_dir, grid, times)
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


def grid_for(design, scene, resolution: int) -> BakeGrid:
    """The scene's bounds if a scene is open, else the design's own box (ValueError saying why there is none)."""
    from fogcore.export.extent import design_extent

    if scene is not None:
        bounds = scene.bounds
    else:
        try:
            bounds = design_extent(design, [0.0])
        except ValueError as error:
            raise ValueError(f"The design {error}. Open a scene (File > Open Scene) to bake over its bounds.") \
                from None
    return BakeGrid(tuple(map(tuple, bounds)), (resolution,) * 3)


def export_volume_dialog(window) -> None:
    """Ask for the grid and the folder, then export with a progress dialog; report the outcome."""
    document = window.document
    resolution, ok = QInputDialog.getInt(window, "Export volume", "Cells per axis:", 128, 4, 1024)
    if not ok:
        return
    try:
        grid = grid_for(document.design, window.view.scene, resolution)
    except ValueError as error:
        window.show_error("Cannot export the volume", error)
        return
    folder = QFileDialog.getExistingDirectory(window, "Export volume into folder", window._folder())
    if not folder:
        return
    try:
        files = run_export(window, document.design, folder, grid)
    except RuntimeError as error:
        window.show_error("Cannot export the volume", error)
        return
    window.statusBar().showMessage(f"Exported {len(files)} files to {folder}" if files else "Export cancelled", 5000)


def add_export_menu(window, file_menu) -> None:
    """File > Export > Volume..."""
    menu = file_menu.addMenu("E&xport")
    action = QAction("&Volume (OpenVDB, Mitsuba, numpy)...", window)
    action.setStatusTip("Bake the fog's density on a grid for offline renderers")
    action.triggered.connect(lambda: export_volume_dialog(window))
    menu.addAction(action)
    window.export_volume_action = action
