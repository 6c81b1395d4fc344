"""File > Export > Volume...: the bake runs behind a progress dialog, the window stays live, Cancel writes nothing."""
from __future__ import annotations

import json

import numpy as np
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QFileDialog, QInputDialog, QMessageBox, QProgressDialog, QPushButton

import fogcore
from app import export_dialogs
from fogcore.export import volume
from fogcore.export.grid import BakeGrid

FINITE = {"format": "fogdesign", "version": 1, "name": "puff",
          "terms": [{"type": "gaussian", "weight": 0.5, "center": [1.0, 2.0, 0.0], "sigma": 2.0}]}


def test_menu_exports_the_design_into_the_chosen_folder(window, tmp_path, monkeypatch):
    design_path = tmp_path / "puff.json"
    design_path.write_text(json.dumps(FINITE))
    assert window.open_design(design_path)
    out = tmp_path / "out"
    out.mkdir()
    monkeypatch.setattr(QInputDialog, "getInt", staticmethod(lambda *a, **k: (12, True)))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(out)))
    menu_texts = [a.text() for a in window.menuBar().actions()[0].menu().actions()]
    assert "E&xport" in menu_texts
    window.export_volume_action.trigger()
    assert sorted(p.name for p in out.iterdir()) == ["density.npy", "density.vdb", "density.vol", "volume.json"]
    doc = json.loads((out / "volume.json").read_text())
    grid = BakeGrid(tuple(map(tuple, doc["bounds"])), tuple(doc["resolution"]))
    z, y, x = np.meshgrid(grid.centers(2), grid.centers(1), grid.centers(0), indexing="ij")
    truth = fogcore.from_dict(FINITE).density(np.stack([x.ravel(), y.ravel(), z.ravel()], 1))
    np.testing.assert_allclose(np.load(out / "density.npy").ravel(), truth, rtol=1e-5)


def test_a_design_that_fills_space_without_a_scene_says_why(window, tmp_path, monkeypatch):
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a: errors.append(text)))
    monkeypatch.setattr(QInputDialog, "getInt", staticmethod(lambda *a, **k: (16, True)))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path)))
    window.export_volume_action.trigger()
    assert len(errors) == 1 and "(constant) fills all space" in errors[0] and "Open a scene" in errors[0]
    assert list(tmp_path.iterdir()) == [tmp_path / "valley.json"]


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
