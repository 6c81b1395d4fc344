"""File > Export as a technical artist uses it again and again: each export's dialog starts where that
export last wrote and the grid at the cells last used; a write that fails says where and what to do."""
from __future__ import annotations

import errno
import json
from pathlib import Path

from PySide6.QtWidgets import QDialog, QDialogButtonBox, QFileDialog, QMessageBox

from app import export_dialogs, export_scene_dialogs
from fogcore.scene import load_scene

COUNTRYSIDE = Path(__file__).resolve().parents[2] / "scenes" / "countryside.json"
"""(Not conftest's SCENES: a run with tests/export too imports that folder's conftest.)"""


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


def test_a_kept_cells_value_that_is_no_number_opens_the_dialog_at_128(window):
    """editor.ini edited by hand (or by another tool) to ``cells=lots``: the grid dialog raised ValueError
    (int('lots')) and File > Export > Volume... opened nothing; it opens at the default."""
    from app.editor_settings import settings

    design, scene = window.document.design, open_scene(window)
    for kept in ("lots", "", "64.5"):
        settings().setValue(export_dialogs.CELLS_KEY, kept)
        assert export_dialogs.VolumeExportDialog(design, scene, 0.0, window).cells.value() == 128, kept
    settings().setValue(export_dialogs.CELLS_KEY, "64")
    assert export_dialogs.VolumeExportDialog(design, scene, 0.0, window).cells.value() == 64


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


def test_a_blend_that_cannot_be_written_names_the_blend_and_the_fix(window, tmp_path, monkeypatch):
    """Blender writes in a child process, whose write error came back as text: "[Errno 30] Read-only file
    system: '.../.density.vdb.qthrllw9.part'". Here the .blend's folder is a file (a real error, root or not)."""
    said = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _parent, _title, text, *a: said.append(text)))
    (tmp_path / "renders").write_text("not a folder")
    blend = tmp_path / "renders" / "valley.blend"
    open_scene(window)
    monkeypatch.setattr(export_scene_dialogs.SceneExportDialog, "exec", lambda dialog: (dialog.cells.setValue(4),
                                                                                      QDialog.Accepted)[1])
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(blend), "")))
    window.export_blender_action.trigger()
    assert len(said) == 1 and said[0].startswith(f"{blend}: cannot write the export ("), said
    assert said[0].endswith("; a file has the folder's name: export to another folder") and "[Errno" not in said[0]
    assert (tmp_path / "renders").read_text() == "not a folder"


def test_a_design_the_shader_cannot_carry_is_named_not_the_file_it_would_write(window, tmp_path, monkeypatch,
                                                                             sample_path):
    """A track on the sky distance was reported under the output's name ("out/sky.glsl: track /sky_distance:
    ...") as if that file were wrong; the command line names the design, and so does the editor now. A
    refused overwrite names its own file once (it was "x.gdshader: folder '...': its x.gdshaderinc ...")."""
    said = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _parent, _title, text, *a: said.append(text)))
    design = json.loads(sample_path.read_text())
    design["sky_distance"] = 250.0
    design["animation"] = {"duration": 10.0, "tracks": [{"target": "/sky_distance", "interpolation": "linear",
                                                          "keys": [{"t": 0.0, "value": 200.0},
                                                                   {"t": 10.0, "value": 300.0}]}]}
    path = tmp_path / "sky.json"
    path.write_text(json.dumps(design))
    assert window.open_design(path)
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "out.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    assert said[-1].startswith(f"{path}: track /sky_distance: "), said
    assert not (tmp_path / "out.glsl").exists()

    (tmp_path / "fog.gdshaderinc").write_text("// mine\n")
    assert window.open_design(sample_path)          # the sample: nothing it cannot carry
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "fog.gdshader"),
                                                                                      "")))
    window.shader_export_actions["godot"].trigger()
    assert said[-1].startswith(f"folder {str(tmp_path)!r}: its fog.gdshaderinc is not from"), said


def test_the_shader_messages_name_the_format_as_the_menu_does(window, tmp_path, monkeypatch):
    """Titles and status said the command line's ids: "Cannot export glsl", "Exported threejs to ..."."""
    titles = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _parent, title, *a: titles.append(title)))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "x.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    assert window.statusBar().currentMessage().startswith(f"Exported GLSL to {tmp_path / 'x.glsl'}")
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "x.wgsl"), "")))
    window.shader_export_actions["godot"].trigger()          # the other export's suffix: refused
    open_scene(window)
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path / "gone")))
    window.shader_export_actions["threejs"].trigger()
    assert titles == ["Cannot export Godot 4 Fog Shader", "Cannot export three.js Page"]


def _stamps(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


def test_a_folder_export_asks_before_it_replaces_an_earlier_one(window, tmp_path, monkeypatch):
    """The volume, Mitsuba and three.js exports, made again into the folder of an earlier one, replaced it
    without a word (the file exports' Save dialogs ask). They ask now: Cancel leaves it as it was, Replace
    writes the new one; a first export into a folder asks nothing."""
    open_scene(window)
    asked = []
    answer = [QMessageBox.Cancel]

    def question(_parent, title, text, *_a):
        asked.append((title, text))
        return answer[0]
    monkeypatch.setattr(QMessageBox, "question", staticmethod(question))
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _p, _t, text, *a: asked.append(("error", text))))
    for dialog in (export_dialogs.VolumeExportDialog, export_scene_dialogs.SceneExportDialog):
        monkeypatch.setattr(dialog, "exec", lambda d: (d.cells.setValue(4), QDialog.Accepted)[1])
    folders = {"volume": tmp_path / "bake", "mitsuba": tmp_path / "mitsuba", "threejs": tmp_path / "web"}
    for folder in folders.values():
        folder.mkdir()
    actions = {"volume": window.export_volume_action, "mitsuba": window.export_mitsuba_action,
               "threejs": window.shader_export_actions["threejs"]}
    marks = {"volume": "volume.json", "mitsuba": "volume.json", "threejs": "valley-threejs/index.html"}
    for kind, action in actions.items():
        folder = folders[kind]
        monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, f=folder: str(f)))
        answer[0] = QMessageBox.Cancel
        action.trigger()                                  # the first: nothing to ask
        assert asked == [] and (folder / marks[kind]).is_file(), (kind, asked)
        before = _stamps(folder)
        action.trigger()                                  # again: asked, and Cancel keeps the earlier one
        assert len(asked) == 1 and asked[0][0].startswith("Replace the earlier") and marks[kind] in asked[0][1]
        assert _stamps(folder) == before, kind
        answer[0] = QMessageBox.Yes
        action.trigger()                                  # Replace: written again
        assert len(asked) == 2 and _stamps(folder)[marks[kind]] != before[marks[kind]], kind
        asked.clear()


def test_a_failed_export_takes_the_last_ones_message_off_the_status_line(window, tmp_path, monkeypatch):
    """After a failed export the status line still said the one before's "Exported GLSL to ...", beside the
    error: it is cleared as the error shows."""
    said = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _p, _t, text, *a: said.append(text)))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a: (str(tmp_path / "mist.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    assert window.statusBar().currentMessage().startswith("Exported GLSL to ") and said == []
    monkeypatch.setattr(QFileDialog, "getSaveFileName",
                        staticmethod(lambda *a: (str(tmp_path / "gone" / "mist.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    assert len(said) == 1 and window.statusBar().currentMessage() == ""


def test_the_progress_dialog_says_the_grid_and_where(window, tmp_path, monkeypatch):
    """It said "Baking the fog volume..." alone: now the grid (as the grid dialog gave it) and the place."""
    from PySide6.QtWidgets import QProgressDialog

    labels = []

    class Recorded(QProgressDialog):
        def __init__(self, label, *args):
            labels.append(label)
            super().__init__(label, *args)
    monkeypatch.setattr(export_dialogs, "QProgressDialog", Recorded)
    open_scene(window)
    for dialog in (export_dialogs.VolumeExportDialog, export_scene_dialogs.SceneExportDialog):
        monkeypatch.setattr(dialog, "exec", lambda d: (d.cells.setValue(8), QDialog.Accepted)[1])
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a: str(tmp_path)))
    window.export_volume_action.trigger()
    (tmp_path / "mitsuba").mkdir()
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a: str(tmp_path / "mitsuba")))
    window.export_mitsuba_action.trigger()
    grid = "8 x 4 x 8 cells of 25 x 7.29 x 25.2 (1 KiB a grid)"     # the countryside's 200 x 29.1 x 201.8 box
    assert labels == [f"Baking the fog volume, {grid}...\ninto {tmp_path}",
                      f"Baking the fog into the Mitsuba 3 scene, {grid}...\ninto {tmp_path / 'mitsuba'}"]


def test_the_threejs_folder_picker_says_the_page_is_a_folder_made_in_it(window, tmp_path, monkeypatch):
    """The picker said "Export the three.js page into folder"; the page went into valley-threejs inside the
    folder picked, which only the status line said afterwards."""
    open_scene(window)
    titles = []
    monkeypatch.setattr(QFileDialog, "getExistingDirectory",
                        staticmethod(lambda _w, title, _start: titles.append(title) or str(tmp_path)))
    window.shader_export_actions["threejs"].trigger()
    assert titles == ["Export the three.js page: pick the folder to make valley-threejs in"]
    assert (tmp_path / "valley-threejs" / "index.html").is_file()
