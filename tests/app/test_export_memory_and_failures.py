"""File > Export as a technical artist uses it again and again: each export's dialog starts where that
export last wrote and the grid at the cells last used; a write that fails says where and what to do."""
from __future__ import annotations

import errno
from pathlib import Path

from PySide6.QtWidgets import QDialog, QDialogButtonBox, QFileDialog, QMessageBox

from app import export_dialogs, export_scene_dialogs
from fogcore.scene import load_scene

from conftest import SCENES

COUNTRYSIDE = SCENES / "countryside.json"


def open_scene(window):
    """The countryside under the sample design (which fills space: its box is the scene's)."""
    window.view.set_scene(load_scene(COUNTRYSIDE), str(COUNTRYSIDE))
    return window.view.scene


def test_each_export_starts_in_the_folder_it_last_wrote_to(window, tmp_path, monkeypatch):
    """It started in the design's folder every time: a Unity project's Assets/Fog, picked once, was
    looked for again at each export. The name stays the design's; another kind keeps its own folder."""
    out, bake = tmp_path / "Assets" / "Fog", tmp_path / "bake"
    out.mkdir(parents=True)
    bake.mkdir()
    open_scene(window)
    offered = []

    def save_as(_window, _title, start, _filter):
        offered.append(start)
        return str(out / "mist.glsl"), ""
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(save_as))
    window.shader_export_actions["glsl"].trigger()
    window.shader_export_actions["glsl"].trigger()
    assert offered == [str(tmp_path / "valley.glsl"), str(out / "valley.glsl")]
    window.shader_export_actions["hlsl"].trigger()
    assert offered[-1] == str(tmp_path / "valley.hlsl")

    folders = []
    monkeypatch.setattr(export_dialogs.VolumeExportDialog, "exec", lambda dialog: (dialog.cells.setValue(4),
                                                                                 QDialog.Accepted)[1])
    monkeypatch.setattr(QFileDialog, "getExistingDirectory",
                        staticmethod(lambda _w, _title, start: folders.append(start) or str(bake)))
    window.export_volume_action.trigger()
    window.export_volume_action.trigger()
    assert folders == [str(tmp_path), str(bake)]


def test_the_grid_dialogs_start_at_the_cells_last_exported(window):
    """It was 128 each time, a 48-cell draft or a 512-cell final typed again at every export; Cancel keeps none."""
    design, scene = window.document.design, open_scene(window)
    first = export_dialogs.VolumeExportDialog(design, scene, 0.0, window)
    assert first.cells.value() == 128
    first.cells.setValue(48)
    first.buttons.button(QDialogButtonBox.Ok).click()
    second = export_scene_dialogs.SceneExportDialog(design, scene, 0.0, "Export Mitsuba 3 scene", window)
    assert second.cells.value() == 48
    second.cells.setValue(300)
    second.reject()
    assert export_dialogs.VolumeExportDialog(design, scene, 0.0, window).cells.value() == 48


def test_a_bake_that_cannot_write_names_the_folder_and_the_fix(window, tmp_path, monkeypatch):
    """The dialog said "[Errno 30] Read-only file system: '.../.density.npy.j3nv4e5u.part'" (a temporary the user
    never sees) and, for a full disk under the Mitsuba scene, "[Errno 28] No space left on device" (no place)."""
    said = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _parent, _title, text, *a: said.append(text)))
    folder = tmp_path / "bake"
    folder.mkdir()
    open_scene(window)

    def read_only(directory, prefix, suffix):
        raise OSError(errno.EROFS, "Read-only file system", str(Path(directory) / f"{prefix}j3nv4e5u{suffix}"))
    monkeypatch.setattr("fogcore.export.volume.temporary_beside", read_only)
    monkeypatch.setattr(export_dialogs.VolumeExportDialog, "exec", lambda dialog: (dialog.cells.setValue(4),
                                                                                 QDialog.Accepted)[1])
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a: str(folder)))
    window.export_volume_action.trigger()
    assert said == [f"{folder}: cannot write the export (Read-only file system); the folder is read-only: export to "
                    "one you can write to"]

    def full(*_a, **_k):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr("fogcore.export.mitsuba.write_ply", full)
    monkeypatch.setattr(export_scene_dialogs.SceneExportDialog, "exec", lambda dialog: (dialog.cells.setValue(4),
                                                                                      QDialog.Accepted)[1])
    window.export_mitsuba_action.trigger()
    assert said[-1] == (f"{folder}: cannot write the export (No space left on device); free some space on that disk, "
                        "or export to a folder on another")
    assert list(folder.iterdir()) == []
