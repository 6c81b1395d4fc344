"""File > Export > Mitsuba 3 Scene... and Blender Scene (.blend)...: the open scene with the fog baked in.

The same files as ``fogdesign export mitsuba`` (:func:`fogcore.export.mitsuba.write_mitsuba`: scene.xml,
meshes/, density.vol, volume.json in the folder picked) and ``fogdesign export blender``
(:func:`fogcore.export.blender.write_blend`: the .blend named, density.vdb and volume.json beside it),
baked over the scene's bounds at the dialog's cells (along the longest side, cells about cubic) and time (default: the editor's). The camera
is the scene camera the view sits at (the toolbar's Camera box names it), exactly as ``--camera NAME``
exports it, or the view itself once it has moved off every scene camera (eye, target, field of view as
the viewport shows them). The bake runs behind the volume export's cancellable progress dialog
(:func:`app.export_dialogs.run_job`); Blender runs in a child process
(:func:`~fogcore.export.blender.write_blend_apart`: ``bpy`` crashes when a thread drives it). A refused overwrite, a missing ``bpy`` or a write error is one
line in an error dialog, nothing written; the status bar says where the files went. Their ``volume.json`` names the design's file, as the command
line's does (null for a design never saved).
"""
from __future__ import annotations

from pathlib import Path

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDialog, QFileDialog, QLabel

from fogcore.export.extent import scene_bake_box, scene_box_clause

from .export_dialogs import (VolumeExportDialog, export_folder, export_stem, remember_export_folder, replace_earlier,
                             run_job)

NO_SCENE = "{what} is the open scene with the fog in it: open one first (File > Open Scene)."


class SceneExportDialog(VolumeExportDialog):
    """:class:`VolumeExportDialog`'s cells along the longest side and time, without its box: a scene export bakes over the
    scene's bounds (a flat scene's given the fog's height, the note says how), as the command line does. :meth:`resolution` and :meth:`time_s` are what the bake gets."""

    def __init__(self, design, scene, t: float, title: str, parent=None):
        super().__init__(design, scene, t, parent)
        self.setWindowTitle(title)
        form = self.layout()
        for row in (self.low, self.high, self.files_row):      # the box and the files are the scene export's
            form.setRowVisible(row, False)
        form.labelForField(self.note).hide()           # "Automatic box": the box is the scene's bounds
        form.insertRow(form.getWidgetPosition(self.time)[0] + 1,       # where the box was
                       QLabel("The fog is baked over the open scene's bounds."))

    def _check(self, *_) -> None:
        """As the volume dialog's, and the note's row shown only when it has a word (a flat scene's box):
        empty, it was a blank row above OK."""
        super()._check()
        self.layout().setRowVisible(self.note, bool(self.note.text()))

    def bake_box(self) -> tuple:
        """The box the scene export bakes over (:func:`~fogcore.export.extent.scene_bake_box` at the dialog's
        time), which the cells along the longest side are counted on."""
        return tuple(scene_bake_box(self._design, self.times(), self._scene)[0])

    def time_s(self) -> float:
        return self.times()[0]


def export_camera(window):
    """The camera to export: the name of the scene camera the view is at, else the view's own camera."""
    return window.viewport.shown_camera or window.view.camera.camera()


def _camera_text(camera) -> str:
    return f"camera {camera!r}" if isinstance(camera, str) else "the view's camera"


def _ask_grid(window, title: str, what: str):
    """The grid dialog over the open scene: the accepted :class:`SceneExportDialog`, or None (no scene: said why)."""
    scene = window.view.scene
    if scene is None:
        window.show_error(f"Cannot export the {what}", NO_SCENE.format(what=f"The {what}"))
        return None
    dialog = SceneExportDialog(window.document.design, scene, window.view.t, title, window)
    return dialog if dialog.exec() == QDialog.Accepted else None


def _bake(window, what: str, title: str, bake, target, grid: str) -> list[str]:
    """``bake(progress, cancel)`` writing ``target`` behind the progress dialog (:func:`app.export_dialogs.run_job`),
    which says the ``grid`` (the grid dialog's words for it); the paths it wrote, or [] after saying why: a failure
    in an error dialog, a cancel on the status bar."""
    try:
        files = run_job(window, bake, target, title, f"Baking the fog into the {what}, {grid}...")
    except RuntimeError as error:
        window.show_error(f"Cannot export the {what}", error)
        return []
    if not files:
        window.statusBar().showMessage("Export cancelled; nothing was written", 5000)
    return files


def _bake_scene(window, what: str, title: str, dialog, write, target):
    """Bake the open design over the open scene into ``target`` with ``write`` (``write_mitsuba`` or
    ``write_blend_apart``) at the dialog's cells and time, from the view's camera (:func:`_bake`).

    Returns (the paths written, [] when cancelled or failed; the camera; the flat scene's box clause;
    the far scene's local frame clause), the last two as the command line's summary says them. A
    design never saved gets null as volume.json's file."""
    from fogcore.export.local_frame import frame_clause

    design, scene, camera = window.document.design, window.view.scene, export_camera(window)
    resolution, t, design_file = dialog.resolution(), dialog.time_s(), window.document.path or None
    files = _bake(window, what, title, lambda progress, cancel: write(
        design, scene, target, camera=camera, resolution=resolution, t=t, progress=progress, cancel=cancel,
        design_file=design_file), target, dialog.shape.text())
    return files, camera, scene_box_clause(design, [t], scene), frame_clause(scene.bounds, scene.up)


def export_mitsuba_dialog(window) -> list[str]:
    """Ask for the grid and the folder, write the Mitsuba 3 scene there; returns the paths written."""
    from fogcore.export.mitsuba import render_hint, write_mitsuba

    what, title = "Mitsuba 3 scene", "Export Mitsuba 3 scene"
    dialog = _ask_grid(window, title, what)
    if dialog is None:
        return []
    folder = QFileDialog.getExistingDirectory(window, "Export the Mitsuba 3 scene into folder",
                                              export_folder(window, "mitsuba"))
    if not folder or not replace_earlier(window, folder, "volume.json", what):
        return []
    files, camera, box, frame = _bake_scene(window, what, title, dialog, write_mitsuba, folder)
    if not files:
        return []
    remember_export_folder("mitsuba", folder)
    window.statusBar().showMessage(f"Exported the Mitsuba 3 scene ({_camera_text(camera)}) to {folder}{box}; "
                                   f"{frame}{render_hint(Path(folder) / 'scene.xml')}", 15000)
    return files


def export_blender_dialog(window) -> list[str]:
    """Ask for the grid and the .blend, write it (density.vdb and volume.json beside it); returns the paths."""
    from fogcore.export.blender import INSTALL_HINT, bpy_available, write_blend_apart

    what, title = "Blender scene", "Export Blender scene"
    if window.view.scene is not None and not bpy_available():
        window.show_error(f"Cannot export the {what}", INSTALL_HINT)
        return []
    dialog = _ask_grid(window, title, what)
    if dialog is None:
        return []
    stem = export_stem(window)
    path, _ = QFileDialog.getSaveFileName(window, title, str(Path(export_folder(window, "blender")) / f"{stem}.blend"),
                                          "Blender (*.blend)")
    if not path:
        return []
    if Path(path).suffix.lower() != ".blend":
        path += ".blend"
    files, camera, box, frame = _bake_scene(window, what, title, dialog, write_blend_apart, path)
    if not files:
        return []
    remember_export_folder("blender", Path(path).parent)
    window.statusBar().showMessage(f"Exported the Blender scene ({_camera_text(camera)}) to {path}, density.vdb "
                                   f"and volume.json beside it{box}; {frame}open it in Blender and render with Cycles",
                                   15000)
    return files


def add_scene_export_menu(window, menu) -> None:
    """Add Mitsuba 3 Scene... and Blender Scene (.blend)... to the Export ``menu``."""
    for attribute, text, tip, run in (
            ("export_mitsuba_action", "&Mitsuba 3 Scene...",
             "The open scene with the fog baked in, ready to render in Mitsuba 3", export_mitsuba_dialog),
            ("export_blender_action", "&Blender Scene (.blend)...",
             "The open scene with the fog baked in, ready to render in Blender (Cycles)", export_blender_dialog)):
        action = QAction(text, window)
        action.setStatusTip(tip)
        action.triggered.connect(lambda _=False, r=run: r(window))
        menu.addAction(action)
        setattr(window, attribute, action)
