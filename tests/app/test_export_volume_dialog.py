"""File > Export > Volume...: the grid dialog (cells, time, box), the bake behind a progress dialog, the window
stays live, Cancel writes nothing."""
from __future__ import annotations

import json

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QFileDialog, QMessageBox, QProgressDialog, QPushButton

import fogcore
from app import export_dialogs
from fogcore.export import volume
from fogcore.export.extent import design_extent
from fogcore.export.grid import BakeGrid
from fogcore.scene import load_scene

from conftest import SCENES

FINITE = {"format": "fogdesign", "version": 1, "name": "puff",
          "terms": [{"type": "gaussian", "weight": 0.5, "center": [1.0, 2.0, 0.0], "sigma": 2.0}]}
BLOWN = dict(FINITE, name="blown", wind={"velocity": [2.0, 0.0, -1.0]})
"""The puff carried by the wind: at time t its centre is (1 + 2 t, 2, -t)."""


def accept_with(monkeypatch, edit=lambda dialog: None):
    """The grid dialog, when opened, gets ``edit(dialog)`` (what the user types) and OK clicked if OK is enabled;
    returns the list the dialogs opened are appended to."""
    opened = []

    def exec_(dialog):
        opened.append(dialog)
        edit(dialog)
        ok = dialog.buttons.button(QDialogButtonBox.Ok)
        if ok.isEnabled():
            ok.click()                  # as the user does: the dialog's accept() keeps its choices
            return dialog.result()
        return QDialog.Rejected
    monkeypatch.setattr(export_dialogs.VolumeExportDialog, "exec", exec_)
    return opened


def type_box(dialog, low, high) -> None:
    """Type the box's corners into its spin boxes, as a user does."""
    for corner, values in ((dialog.low, low), (dialog.high, high)):
        for spin, value in zip(corner.spins, values):
            spin.setValue(value)


def open_design(window, tmp_path, document) -> None:
    path = tmp_path / f"{document['name']}.json"
    path.write_text(json.dumps(document))
    assert window.open_design(path)


def test_menu_exports_the_design_into_the_chosen_folder(window, tmp_path, monkeypatch):
    open_design(window, tmp_path, FINITE)
    out = tmp_path / "out"
    out.mkdir()
    accept_with(monkeypatch, lambda dialog: dialog.cells.setValue(12))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))
    menu_texts = [a.text() for a in window.menuBar().actions()[0].menu().actions()]
    assert "E&xport" in menu_texts
    window.export_volume_action.trigger()
    assert sorted(p.name for p in out.iterdir()) == ["density.npy", "density.vdb", "density.vol", "volume.json"]
    doc = json.loads((out / "volume.json").read_text())
    assert doc["design"]["file"] == str((tmp_path / f"{FINITE['name']}.json").resolve())
    grid = BakeGrid(tuple(map(tuple, doc["bounds"])), tuple(doc["resolution"]))
    z, y, x = np.meshgrid(grid.centers(2), grid.centers(1), grid.centers(0), indexing="ij")
    truth = fogcore.from_dict(FINITE).density(np.stack([x.ravel(), y.ravel(), z.ravel()], 1))
    np.testing.assert_allclose(np.load(out / "density.npy").ravel(), truth, rtol=1e-5)


def test_a_design_that_fills_space_without_a_scene_says_why_and_takes_a_typed_box(window, tmp_path, monkeypatch):
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a: errors.append(text)))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path / "out")))
    opened = accept_with(monkeypatch)
    window.export_volume_action.trigger()
    note = opened[0].note.text()
    assert "(constant) fills all space" in note and "give the box" in note and "open a scene" in note
    assert list(tmp_path.iterdir()) == [tmp_path / "valley.json"] and errors == []     # OK was not enabled
    accept_with(monkeypatch, lambda dialog: (dialog.cells.setValue(4), type_box(dialog, (-5, 0, -5), (5, 2, 5))))
    window.export_volume_action.trigger()
    doc = json.loads((tmp_path / "out" / "volume.json").read_text())
    assert doc["bounds"] == [[-5, 0, -5], [5, 2, 5]] and errors == []


def test_the_grid_starts_at_the_editors_time_and_the_automatic_box(window, tmp_path, monkeypatch):
    """The time field starts at the editor's time; the box at fogcore's box of the fog at that time, following
    the time until the user types a box (a scene's bounds instead when a scene is open)."""
    open_design(window, tmp_path, BLOWN)
    window.view.set_time(1.5)
    design = window.document.design
    dialog = export_dialogs.VolumeExportDialog(design, window.view.scene, window.view.t, window)
    assert dialog.time.value() == 1.5
    low, high = design_extent(design, [1.5])
    assert dialog.low.value() == pytest.approx(low, abs=1e-4) and dialog.high.value() == pytest.approx(high, abs=1e-4)
    middle = (np.array(dialog.low.value()) + dialog.high.value()) / 2
    assert middle == pytest.approx((1.0 + 2.0 * 1.5, 2.0, -1.5), abs=1e-3)     # the puff where the wind took it
    dialog.time.setValue(2.5)
    low, high = design_extent(design, [2.5])
    assert dialog.low.value() == pytest.approx(low, abs=1e-4) and dialog.high.value() == pytest.approx(high, abs=1e-4)
    type_box(dialog, (-1, -1, -1), (1, 1, 1))
    dialog.time.setValue(0.5)                               # a typed box stays
    assert dialog.low.value() == (-1, -1, -1) and dialog.high.value() == (1, 1, 1)
    scene = load_scene(SCENES / "countryside.json")
    dialog = export_dialogs.VolumeExportDialog(design, scene, 0.0, window)
    assert dialog.low.value() == pytest.approx(scene.bounds[0], abs=1e-4)
    assert dialog.high.value() == pytest.approx(scene.bounds[1], abs=1e-4)


def test_the_baked_file_has_the_dialogs_time_and_box(window, tmp_path, monkeypatch):
    open_design(window, tmp_path, BLOWN)
    window.view.set_time(1.5)
    out = tmp_path / "out"
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))
    low, high = (-2.0, -1.5, -6.0), (12.0, 5.5, 3.0)

    def edit(dialog):
        dialog.cells.setValue(10)
        dialog.time.setValue(2.5)
        type_box(dialog, low, high)
    accept_with(monkeypatch, edit)
    window.export_volume_action.trigger()
    doc = json.loads((out / "volume.json").read_text())
    # 10 cells along the 14-unit side, the 7 and 9 ones in proportion: cells of 1.4 x 1.4 x 1.5
    assert doc["time"] == 2.5 and doc["bounds"] == [list(low), list(high)] and doc["resolution"] == [10, 5, 6]
    grid = BakeGrid((low, high), (10, 5, 6))
    z, y, x = np.meshgrid(grid.centers(2), grid.centers(1), grid.centers(0), indexing="ij")
    centre = np.array([1.0 + 2.0 * 2.5, 2.0, -2.5])           # where the wind has carried the puff at 2.5 s
    r2 = (x - centre[0]) ** 2 + (y - centre[1]) ** 2 + (z - centre[2]) ** 2
    np.testing.assert_allclose(np.load(out / "density.npy"), 0.5 * np.exp(-r2 / (2 * 2.0 ** 2)), rtol=1e-5,
                               atol=1e-9)


def test_cancel_from_the_progress_dialog_writes_nothing_and_the_window_stays_live(window, tmp_path, monkeypatch):
    monkeypatch.setattr(volume, "SLAB_POINTS", 64 * 64)            # one layer a slab: 400 slabs
    ticks, seen = [], []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(1))                  # the GUI thread's event loop keeps running
    timer.start(5)

    def cancel_when_running():
        dialog = window.findChild(QProgressDialog)
        if dialog is not None and dialog.value() >= 3 and len(ticks) >= 3:   # the loop ran during the bake
            seen.append(dialog.value())
            dialog.findChild(QPushButton).click()               # what the user does: the Cancel button
        else:
            QTimer.singleShot(5, cancel_when_running)
    QTimer.singleShot(5, cancel_when_running)
    grid = BakeGrid(((-50, -50, -50), (50, 50, 50)), (64, 64, 400))
    files = export_dialogs.run_export(window, window.document.design, tmp_path / "out", grid)
    timer.stop()
    assert files == [] and seen and seen[0] < 400
    assert not (tmp_path / "out").exists()


def test_a_folder_with_the_users_density_npy_is_refused_in_a_message_and_kept(window, tmp_path, monkeypatch):
    """The folder picked holds a density.npy of the user's (not listed by an earlier export's volume.json): a
    message names the folder and the fix, and the file and the folder stay as they were."""
    open_design(window, tmp_path, FINITE)
    out = tmp_path / "mine"
    out.mkdir()
    (out / "density.npy").write_bytes(b"the user's own")
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a: errors.append(text)))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))
    accept_with(monkeypatch, lambda dialog: dialog.cells.setValue(4))
    window.export_volume_action.trigger()
    assert len(errors) == 1 and "Traceback" not in errors[0]
    assert f"folder {str(out)!r}: its density.npy is not from an earlier fogdesign export of this kind" in errors[0]
    assert "give a new or empty folder" in errors[0]
    assert [p.name for p in out.iterdir()] == ["density.npy"] and (out / "density.npy").read_bytes() == b"the user's own"
    (out / "density.npy").unlink()
    window.export_volume_action.trigger()                    # an empty folder, then its own export again
    window.export_volume_action.trigger()
    assert len(errors) == 1 and len(list(out.iterdir())) == 4


def test_the_dialog_says_the_grid_its_cells_and_its_memory(qtbot):
    """Beside the cells along the longest side: the grid they give over the box typed, its cell and what one
    float32 grid of it takes (a 384 bake wrote 626 MB in three files without a word of its size)."""
    dialog = export_dialogs.VolumeExportDialog(fogcore.from_dict(FINITE), None, 0.0)
    qtbot.addWidget(dialog)
    dialog.cells.setValue(10)
    type_box(dialog, (0, 0, 0), (14, 7, 9))
    assert dialog.shape.text() == "10 x 5 x 6 cells of 1.4 x 1.4 x 1.5 (1.17 KiB a grid)"
    type_box(dialog, (-100, -1.848, -101.242), (100, 27.292, 100.562))       # the countryside's box
    dialog.cells.setValue(384)
    assert dialog.shape.text() == "381 x 55 x 384 cells of 0.525 x 0.53 x 0.526 (30.7 MiB a grid)"
    type_box(dialog, (0, 0, 0), (0, 7, 9))
    assert dialog.shape.text() == "" and not dialog.buttons.button(QDialogButtonBox.Ok).isEnabled()


def test_the_dialogs_cells_and_the_command_lines_resolution_give_one_grid(qtbot, tmp_path):
    """128 in the dialog over a flat 200 x 30 x 200 box and ``fogdesign export volume --bounds ... --resolution
    128`` over the same box: both 128 x 19 x 128 (30 / 200 x 128 = 19.2, rounded), where the command line baked
    128^3, cells 6.7 times taller than wide."""
    from fogcore.cli import main

    dialog = export_dialogs.VolumeExportDialog(fogcore.from_dict(FINITE), None, 0.0)
    qtbot.addWidget(dialog)
    dialog.cells.setValue(128)
    type_box(dialog, (-100, 0, -100), (100, 30, 100))
    assert dialog.grid().resolution == (128, 19, 128) and dialog.shape.text().startswith("128 x 19 x 128 cells of")
    design, out = tmp_path / "puff.json", tmp_path / "bake"
    design.write_text(json.dumps(FINITE))
    assert main(["export", "volume", str(design), "--out", str(out), "--bounds", "-100,0,-100,100,30,100",
                 "--resolution", "128", "--format", "npy"]) == 0
    assert json.loads((out / "volume.json").read_text())["resolution"] == [128, 19, 128]


def test_enter_in_a_box_is_ok_with_the_box_typed_and_the_labels_read_as_the_other_forms(qtbot):
    """Enter in a box of the grid dialog presses OK (the default), not 'Automatic box', which would put
    the computed box back over the one typed; its labels have no colon, as the editor's other forms
    ('Cells per axis:' beside the Record dialog's 'Frames per second')."""
    from PySide6.QtCore import Qt
    from PySide6.QtWidgets import QFormLayout, QLabel

    dialog = export_dialogs.VolumeExportDialog(fogcore.from_dict(FINITE), None, 0.0)
    qtbot.addWidget(dialog)
    with qtbot.waitExposed(dialog):
        dialog.show()
    box = dialog.low.spins[0]
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box, "-20")
    qtbot.keyClick(box, Qt.Key_Return)
    assert dialog.result() == QDialog.Accepted and dialog.grid().bounds[0][0] == -20.0
    form = dialog.findChild(QFormLayout)
    labels = [form.itemAt(row, QFormLayout.LabelRole).widget() for row in range(form.rowCount())
              if form.itemAt(row, QFormLayout.LabelRole) is not None]
    assert [w.text() for w in labels if isinstance(w, QLabel)] == ["Cells along the longest side", "Files", "Time", "Box min",
                                                                "Box max"]


def test_a_flat_ground_starts_with_a_box_that_holds_the_fog_and_bakes(window, tmp_path, monkeypatch, flat_ground):
    """A scene that is one quad at y = 0 (bounds 0 high): the automatic box was 0 high and OK stayed disabled;
    now it is the scene's x and z and the puff's 1% region in y, the note says so, and the bake runs."""
    assert window.open_design(flat_ground.puff) and window.open_scene(flat_ground.scene)
    out = tmp_path / "out"
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))
    opened = accept_with(monkeypatch, lambda dialog: dialog.cells.setValue(4))
    window.export_volume_action.trigger()
    assert "the scene is flat in y" in opened[0].note.text()
    (x0, y0, z0), (x1, y1, z1) = json.loads((out / "volume.json").read_text())["bounds"]
    assert (x0, z0, x1, z1) == pytest.approx((-50, -50, 50, 50))
    low, high = design_extent(window.document.design, [0.0])
    assert (y0, y1) == pytest.approx((low[1], high[1]), abs=1e-4) and y0 < 0 < 5 < y1    # the puff at 5 inside


def test_the_dialog_writes_the_files_ticked_and_keeps_the_choice(window, tmp_path, monkeypatch):
    """Files: .npy, .vol, .vdb ticked by default; the .vdb alone writes it and volume.json; none ticked, OK waits
    with a word; the next dialog starts at the files last written."""
    open_design(window, tmp_path, FINITE)
    out = tmp_path / "out"
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))

    def vdb_only(dialog):
        assert all(box.isChecked() for box in dialog.format_boxes.values())
        dialog.cells.setValue(6)
        for fmt in ("npy", "vol"):
            dialog.format_boxes[fmt].setChecked(False)
    accept_with(monkeypatch, vdb_only)
    window.export_volume_action.trigger()
    assert sorted(p.name for p in out.iterdir()) == ["density.vdb", "volume.json"]
    seen = []

    def none_ticked(dialog):
        seen.append({fmt: box.isChecked() for fmt, box in dialog.format_boxes.items()})
        dialog.format_boxes["vdb"].setChecked(False)
        seen.append((dialog.buttons.button(QDialogButtonBox.Ok).isEnabled(), dialog.note.text()))
    accept_with(monkeypatch, none_ticked)
    window.export_volume_action.trigger()
    assert seen == [{"npy": False, "vol": False, "vdb": True},
                    (False, "Tick one kind of file at least (.npy, .vol or .vdb) to write.")]
    assert sorted(p.name for p in out.iterdir()) == ["density.vdb", "volume.json"]     # nothing new written
