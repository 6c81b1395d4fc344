"""File > Export > Mitsuba 3 Scene... and Blender Scene (.blend)...: the command line's files for the open scene,
the view's camera and the dialog's time and cells; Cancel and a refused overwrite leave the folder as it was."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QFileDialog, QMessageBox, QProgressDialog, QPushButton

from app import export_scene_dialogs
from fogcore.export import blender

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"          # (conftest's own: a run with tests/export too imports that folder's conftest)
DESIGN = SCENES / "fig10-bridge-wind.json"
"""Fig. 10's fog blown by the wind: what is baked depends on the time."""
SCENE = SCENES / "countryside.json"


def python(*args, timeout=300):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture
def scene_window(window):
    """The window with fig. 10's design over the countryside, the view at its camera 'house', at 1.5 s."""
    assert window.open_design(DESIGN) and window.open_scene(SCENE)
    window.viewport.go_to_camera(window.view.scene.cameras["house"])
    window.view.set_time(1.5)
    return window


@pytest.fixture
def errors(monkeypatch):
    said = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a: said.append(text)))
    return said


def accept_with(monkeypatch, cells, edit=lambda dialog: None):
    """The grid dialog, when opened, gets ``cells`` per axis and ``edit(dialog)``, then OK; returns the dialogs."""
    opened = []

    def exec_(dialog):
        opened.append(dialog)
        dialog.cells.setValue(cells)
        edit(dialog)
        ok = dialog.buttons.button(QDialogButtonBox.Ok).isEnabled()
        return QDialog.Accepted if ok else QDialog.Rejected
    monkeypatch.setattr(export_scene_dialogs.SceneExportDialog, "exec", exec_)
    return opened


def pick_folder(monkeypatch, folder) -> None:
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(folder)))


def pick_file(monkeypatch, path) -> None:
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(path), "Blender (*.blend)")))


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative name -> bytes)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def cancel_when_running(window, seen) -> None:
    """Click the progress dialog's Cancel once it has shown 3 slabs done."""
    dialog = window.findChild(QProgressDialog)
    if dialog is not None and dialog.isVisible() and dialog.value() >= 3:
        seen.append((dialog.value(), dialog.maximum()))
        dialog.findChild(QPushButton).click()
    else:
        QTimer.singleShot(5, lambda: cancel_when_running(window, seen))


def test_the_menu_has_both_scene_exports(window):
    menu = next(a.menu() for a in window.menuBar().actions()[0].menu().actions() if a.text() == "E&xport")
    texts = [a.text() for a in menu.actions()]
    assert window.export_mitsuba_action in menu.actions() and window.export_blender_action in menu.actions()
    assert "&Mitsuba 3 Scene..." in texts and "&Blender Scene (.blend)..." in texts


def assert_about_cubic(doc, longest: int) -> None:
    """The grid volume.json describes has ``longest`` cells along its box's longest side and, along the others,
    as many cells of that size as fit, rounded, at least 4 (cubic cells but for the rounding and the floor)."""
    size = np.subtract(doc["bounds"][1], doc["bounds"][0])
    assert doc["resolution"] == [max(4, int(round(longest * s / size.max()))) for s in size], doc


def test_mitsuba_export_is_the_command_lines_and_loads_in_mitsuba(scene_window, tmp_path, monkeypatch, errors):
    """The editor at camera 'house', 1.5 s, 6 cells along the longest side: the same files, byte for byte, as
    ``fogdesign export mitsuba --camera house --time 1.5 --resolution 6`` (about cubic cells, 6 along the
    longest side, in both: the command line's 6 was 6^3); the status bar says the command the command line
    prints."""
    out, cli = tmp_path / "editor", tmp_path / "cli"
    opened = accept_with(monkeypatch, 6)
    pick_folder(monkeypatch, out)
    scene_window.export_mitsuba_action.trigger()
    assert errors == [] and opened[0].time.value() == 1.5
    assert_about_cubic(json.loads((out / "volume.json").read_text()), 6)
    result = python("-m", "fogcore.cli", "export", "mitsuba", DESIGN, "--scene", SCENE, "--camera", "house",
                    "--time", "1.5", "--resolution", "6", "--out", cli)
    assert result.returncode == 0, result.stderr
    mine, theirs = tree(out), tree(cli)
    assert sorted(mine) == sorted(theirs) and "scene.xml" in mine and "density.vol" in mine
    assert all(mine[name] == theirs[name] for name in theirs), [n for n in theirs if mine[n] != theirs[n]]
    assert json.loads(mine["volume.json"])["design"]["file"] == str(DESIGN)
    hint = result.stdout.split("; ", 1)[1].strip().replace(str(cli), str(out))
    assert scene_window.statusBar().currentMessage().endswith(hint) and "camera 'house'" in \
        scene_window.statusBar().currentMessage()
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    loaded = mi.load_file(str(out / "scene.xml"))
    assert len(loaded.shapes()) == 1 + len(list((out / "meshes").iterdir()))


def test_a_never_saved_design_is_recorded_without_a_file(window, tmp_path, monkeypatch, errors):
    """File > New over a scene, then a scene export: the design has no file, and volume.json says so (null)."""
    assert window.open_scene(SCENE)
    window.new()
    assert window.document.path == ""
    accept_with(monkeypatch, 4)
    pick_folder(monkeypatch, tmp_path)
    window.export_mitsuba_action.trigger()
    assert errors == [] and json.loads((tmp_path / "volume.json").read_text())["design"]["file"] is None


def test_a_view_off_every_scene_camera_is_the_exported_camera(scene_window, tmp_path, monkeypatch, errors):
    """Moved off the scene cameras (Frame All), the export looks from where the viewport does."""
    scene_window.viewport.frame_all()
    assert scene_window.viewport.shown_camera == ""
    view = scene_window.view.camera.camera()
    accept_with(monkeypatch, 4)
    pick_folder(monkeypatch, tmp_path)
    scene_window.export_mitsuba_action.trigger()
    sensor = ET.parse(tmp_path / "scene.xml").getroot().find("sensor")
    lookat = sensor.find("transform/lookat").attrib
    for key, truth in (("origin", view.eye), ("target", view.target)):
        assert np.fromstring(lookat[key], sep=",") == pytest.approx(truth, rel=1e-8)
    fov = float(sensor.find("float[@name='fov']").attrib["value"])
    assert errors == [] and fov == pytest.approx(view.fov_y, rel=1e-8)
    assert not np.allclose(view.eye, scene_window.view.scene.cameras["house"].eye)


CHECK_BLEND = """
import sys, json, numpy as np, bpy
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
fog = bpy.data.objects["fog"]
fog.data.grids.load()
print(json.dumps({"grids": [g.name for g in fog.data.grids], "file": fog.data.filepath,
                  "camera": list(bpy.context.scene.camera.location), "engine": bpy.context.scene.render.engine}))
"""


@pytest.mark.skipif(not blender.bpy_available(), reason=blender.INSTALL_HINT)
def test_the_blend_opens_in_blender_with_the_fog_volume(scene_window, tmp_path, monkeypatch, errors):
    import json

    tmp_path = tmp_path / "out"            # beside the window's own design file
    tmp_path.mkdir()
    accept_with(monkeypatch, 6)
    pick_file(monkeypatch, tmp_path / "bridge")                  # the suffix is added
    scene_window.export_blender_action.trigger()
    assert errors == [] and sorted(p.name for p in tmp_path.iterdir()) == ["bridge.blend", "density.vdb",
                                                                          "volume.json"]
    doc = json.loads((tmp_path / "volume.json").read_text())
    assert doc["time"] == 1.5 and doc["for"] == "bridge.blend"
    assert_about_cubic(doc, 6)
    assert doc["design"]["file"] == str(DESIGN)          # through the child process that runs Blender
    script = tmp_path.parent / "check_blend.py"
    script.write_text(CHECK_BLEND)
    result = python(script, tmp_path / "bridge.blend")
    assert result.returncode == 0, result.stderr[-2000:]
    seen = json.loads(result.stdout.strip().splitlines()[-1])
    assert seen["grids"] == ["density"] and seen["file"] == "//density.vdb" and seen["engine"] == "CYCLES"
    eye = scene_window.view.scene.cameras["house"].eye                 # y up -> Blender's z up: (x, -z, y)
    assert seen["camera"] == pytest.approx([eye[0], -eye[2], eye[1]], rel=1e-5)
    assert str(tmp_path / "bridge.blend") in scene_window.statusBar().currentMessage()


@pytest.mark.parametrize("fmt", ["mitsuba", "blender"])
def test_cancel_leaves_the_folder_as_it_was(scene_window, tmp_path, monkeypatch, errors, fmt):
    if fmt == "blender" and not blender.bpy_available():
        pytest.skip(blender.INSTALL_HINT)
    (tmp_path / "notes.txt").write_text("the user's")
    before = tree(tmp_path)
    accept_with(monkeypatch, 400)                                   # one layer a slab: 400 slabs
    pick_folder(monkeypatch, tmp_path)
    pick_file(monkeypatch, tmp_path / "bridge.blend")
    seen = []
    QTimer.singleShot(5, lambda: cancel_when_running(scene_window, seen))
    getattr(scene_window, f"export_{fmt}_action").trigger()
    assert seen and seen[0][0] < seen[0][1], seen                    # cancelled part way through the bake
    assert errors == [] and tree(tmp_path) == before
    assert "cancelled" in scene_window.statusBar().currentMessage()


@pytest.mark.parametrize("fmt, own", [("mitsuba", "scene.xml"), ("blender", "density.vdb")])
def test_a_refused_overwrite_is_one_line_and_leaves_the_folder(scene_window, tmp_path, monkeypatch, errors, fmt,
                                                               own):
    if fmt == "blender" and not blender.bpy_available():
        pytest.skip(blender.INSTALL_HINT)
    (tmp_path / own).write_text("the user's own")
    before = tree(tmp_path)
    accept_with(monkeypatch, 4)
    pick_folder(monkeypatch, tmp_path)
    pick_file(monkeypatch, tmp_path / "bridge.blend")
    getattr(scene_window, f"export_{fmt}_action").trigger()
    assert len(errors) == 1 and "\n" not in errors[0] and "Traceback" not in errors[0]
    assert f"folder {str(tmp_path)!r}: its {own} is not from an earlier fogdesign export of this kind" in errors[0]
    assert tree(tmp_path) == before


def test_without_a_scene_the_actions_say_why(window, monkeypatch, errors):
    opened = accept_with(monkeypatch, 4)
    window.export_mitsuba_action.trigger()
    window.export_blender_action.trigger()
    assert opened == [] and len(errors) == 2
    assert all("open one first (File > Open Scene)" in text for text in errors), errors


def test_a_missing_bpy_says_how_to_install_it(scene_window, tmp_path, monkeypatch, errors):
    monkeypatch.setattr(blender, "bpy_available", lambda: False)
    opened = accept_with(monkeypatch, 4)
    (tmp_path / "out").mkdir()
    pick_file(monkeypatch, tmp_path / "out" / "bridge.blend")
    scene_window.export_blender_action.trigger()
    assert errors == [blender.INSTALL_HINT] and opened == [] and list((tmp_path / "out").iterdir()) == []


@pytest.mark.parametrize("fmt", ["mitsuba", "blender"])
def test_a_far_scene_is_exported_about_a_world_point_the_status_bar_names(window, tmp_path, monkeypatch, errors,
                                                                          fmt):
    """A ball 5e6 units east (UTM): Mitsuba and Cycles compute in float32, 0.5 units apart there, so the files
    hold positions relative to a rounded world point, the view's eye among them, and the status bar names it
    as the command line does (tests/export/test_far_from_origin.py renders both against the same ball near
    the origin)."""
    import json

    import trimesh

    if fmt == "blender" and not blender.bpy_available():
        pytest.skip(blender.INSTALL_HINT)
    ball = trimesh.Scene()
    ball.add_geometry(trimesh.creation.icosphere(2, radius=1.0),
                      transform=trimesh.transformations.translation_matrix((5e6, 300.0, -4e6)))
    ball.export(tmp_path / "far.glb")
    assert window.open_design(DESIGN) and window.open_scene(tmp_path / "far.glb")
    window.viewport.frame_all()
    eye = window.view.camera.camera().eye
    out = tmp_path / "out"
    out.mkdir()
    accept_with(monkeypatch, 4)
    pick_folder(monkeypatch, out)
    pick_file(monkeypatch, out / "far.blend")
    getattr(window, f"export_{fmt}_action").trigger()
    assert errors == []
    assert ("; positions are relative to the world point (5000000, 300, -4000000) (scene units): add it to get "
            "world coordinates; ") in window.statusBar().currentMessage()
    assert json.loads((out / "volume.json").read_text())["origin"] == [5e6, 300.0, -4e6]
    if fmt == "mitsuba":
        lookat = ET.parse(out / "scene.xml").getroot().find("sensor/transform/lookat").attrib
        assert np.fromstring(lookat["origin"], sep=",") == pytest.approx(eye - (5e6, 300.0, -4e6), abs=1e-6)


def test_a_flat_ground_exports_to_mitsuba_with_the_fog_above_it(window, tmp_path, monkeypatch, errors, flat_ground):
    """One quad at y = 0 under a height fog: the export failed ("the max corner must exceed the min corner");
    now the files are the command line's, the fog box 25 high, and the dialog and the status bar say the box."""
    assert window.open_design(flat_ground.haze) and window.open_scene(flat_ground.scene)
    out, cli = tmp_path / "editor", tmp_path / "cli"
    opened = accept_with(monkeypatch, 4)
    pick_folder(monkeypatch, out)
    window.export_mitsuba_action.trigger()
    assert export_scene_dialogs.export_camera(window) == "default"
    assert errors == [] and "the scene is flat in y" in opened[0].note.text()
    assert json.loads((out / "volume.json").read_text())["bounds"] == [[-50, 0, -50], [50, 25, 50]]
    assert "; box (-50, 0, -50) to (50, 25, 50): the scene is flat in y" in window.statusBar().currentMessage()
    result = python("-m", "fogcore.cli", "export", "mitsuba", flat_ground.haze, "--scene", flat_ground.scene,
                    "--resolution", "4", "--out", cli)       # the view at the scene's camera, 'default'
    assert result.returncode == 0, result.stderr
    mine, theirs = tree(out), tree(cli)
    assert sorted(mine) == sorted(theirs) and all(mine[n] == theirs[n] for n in ("density.vol", "scene.xml"))
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    assert mi.load_file(str(out / "scene.xml")).bbox().max.y == pytest.approx(25.0)


def test_the_grid_dialog_has_no_blank_row_and_a_flat_scenes_note(qtbot, flat_ground):
    """The scene exports' grid dialog hides the volume dialog's box and its button: the note's row stayed, a
    blank row above OK. It shows only with a note (a flat scene's box grown), and then says it."""
    import fogcore
    from fogcore.scene import load_scene

    design = fogcore.load(flat_ground.haze)
    for scene, noted in ((load_scene(SCENE), False), (load_scene(flat_ground.scene), True)):
        dialog = export_scene_dialogs.SceneExportDialog(design, scene, 0.0, "Export Mitsuba 3 scene")
        qtbot.addWidget(dialog)
        assert dialog.note.isVisibleTo(dialog) == noted and bool(dialog.note.text()) == noted, dialog.note.text()


def test_the_scene_bounds_line_comes_after_the_time_where_the_box_was(qtbot):
    """The scene exports' dialog says "The fog is baked over the open scene's bounds." where the volume dialog
    has its box, after the time: inserted at a fixed row, the volume dialog's new Files row moved it up,
    between the cells and the time."""
    import fogcore
    from PySide6.QtWidgets import QFormLayout
    from fogcore.scene import load_scene

    dialog = export_scene_dialogs.SceneExportDialog(fogcore.load(DESIGN), load_scene(SCENE), 0.0, "Export")
    qtbot.addWidget(dialog)
    form = dialog.layout()
    (line,) = [form.itemAt(row, QFormLayout.SpanningRole).widget() for row in range(form.rowCount())
               if form.itemAt(row, QFormLayout.SpanningRole) is not None
               and "open scene's bounds" in getattr(form.itemAt(row, QFormLayout.SpanningRole).widget(), "text",
                                                    lambda: "")()]
    assert form.getWidgetPosition(line)[0] == form.getWidgetPosition(dialog.time)[0] + 1
