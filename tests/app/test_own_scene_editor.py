"""The editor over an artist's own mesh: ``fogdesign edit --scene model.stl --up z`` opens a z-up
mesh turned to y up, as :func:`fogcore.scene.load_scene` does for the command line
(tests/render/test_own_scene.py), and a crashed session comes back so."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from fogcore.scene import load_scene


def _z_up_box(tmp_path):
    """A 4 x 1 x 2 m box standing on y = 0 (y up), written z up (+90 degrees about x)."""
    box = trimesh.creation.box(extents=(4.0, 1.0, 2.0))
    box.apply_translation((1.0, 0.5, -3.0))
    y_path, z_path = tmp_path / "y.stl", tmp_path / "z.stl"
    box.export(y_path)
    box.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (1, 0, 0)))
    box.export(z_path)
    return y_path, z_path


def test_edit_passes_up_to_the_window(window, tmp_path, monkeypatch):
    from app import cli

    y_path, z_path = _z_up_box(tmp_path)
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["edit", "--scene", str(z_path), "--up", "z"])
    calls = []
    monkeypatch.setattr(cli, "run_editor", lambda design, scene, up=None: calls.append((design, scene, up)) or 0)
    assert cli._cmd_edit(args) == 0
    assert calls == [(None, str(z_path), "z")]
    assert window.open_scene(z_path, up="z")
    np.testing.assert_allclose(window.view.scene.bounds, load_scene(y_path).bounds, atol=1e-6)
    np.testing.assert_allclose(window.view.scene.bounds, [[-1.0, 0.0, -4.0], [3.0, 1.0, -2.0]], atol=1e-6)


def test_recovery_reopens_a_z_up_scene_turned(qtbot, window, tmp_path):
    """The autosave keeps the scene's up axis: a crashed session's z-up mesh comes back standing."""
    from app import recovery
    from app.mainwindow import MainWindow

    y_path, z_path = _z_up_box(tmp_path)
    assert window.open_scene(z_path, up="z")
    window.document.edit_term(0, weight=0.75)
    window.autosaver.write()
    dead = window.autosaver.path.with_name("session-999999998.json")
    window.autosaver.path.replace(dead)
    assert dead in recovery.orphaned_sessions()
    other = MainWindow()
    qtbot.addWidget(other)
    assert other.recover(dead)
    np.testing.assert_allclose(other.view.scene.bounds, load_scene(y_path).bounds, atol=1e-6)
    other.document.undo_stack.setClean()
    window.document.undo_stack.setClean()
    dead.unlink()



def test_open_scene_of_a_broken_mesh_shows_the_loaders_line_and_keeps_the_scene(window, tmp_path, monkeypatch):
    """File > Open Scene (and ``edit --scene``) over a GLB cut short, or one the system will not let us
    read, shows the loader's one line with its fix; the scene on screen stays."""
    whole = tmp_path / "whole.glb"
    trimesh.creation.box().export(whole)
    cut = tmp_path / "cut.glb"
    cut.write_bytes(whole.read_bytes()[:100])
    locked = tmp_path / "locked.glb"
    locked.write_bytes(whole.read_bytes())
    real_open = Path.open

    def refuse(self, *args, **kwargs):    # what opening a mode-000 file gives anyone but root
        if self == locked:
            raise PermissionError(13, "Permission denied", str(locked))
        return real_open(self, *args, **kwargs)
    monkeypatch.setattr(Path, "open", refuse)
    shown = window.view.scene
    errors = []
    monkeypatch.setattr(window, "show_error", lambda title, text: errors.append((title, str(text))))
    assert not window.open_scene(cut)
    assert not window.open_scene(locked)
    assert errors == [
        ("Cannot open the scene", f"{cut}: is cut short: its header gives {whole.stat().st_size} bytes, "
                                  "the file has 100; copy or download it again whole, or export it again"),
        ("Cannot open the scene", f"{locked}: cannot be read (Permission denied); check the path and "
                                  "permissions")]
    assert window.view.scene is shown


def test_open_scene_says_which_texture_is_missing(window, tmp_path):
    """An OBJ whose texture was not copied with it loads in its material colour; the status line says
    which file is missing and where it was looked for."""
    from PIL import Image

    box = trimesh.creation.box()
    image = Image.fromarray(np.full((4, 4, 3), 200, np.uint8))
    box.visual = trimesh.visual.TextureVisuals(uv=np.zeros((len(box.vertices), 2)), image=image)
    path = tmp_path / "box.obj"
    box.export(path)
    (texture,) = [p for p in tmp_path.iterdir() if p.suffix == ".png"]
    texture.unlink()
    assert window.open_scene(path)
    assert window.statusBar().currentMessage().endswith(
        f". Note: {path}: its texture {texture.name!r} is missing (looked for {texture}); the mesh is drawn "
        "in its material colour: put it there, or export the model again with its materials")


def test_a_point_placed_on_a_z_up_scene_says_whose_axes_its_numbers_are(qtbot, window, tmp_path):
    """Placed on a z-up mesh, the point is in the design's y-up axes, not the file's: the status line says so
    (as opening the scene says it was turned); on a y-up one it says the point alone."""
    from PySide6.QtCore import QPoint, Qt

    y_path, z_path = _z_up_box(tmp_path)
    window.show()
    qtbot.waitExposed(window)
    vp = window.viewport
    for path, up, axes in ((z_path, "z", " in fogdesign's y-up axes (the scene's z up turned to y up)"),
                           (y_path, "y", "")):
        assert window.open_scene(path, up=up)
        vp.frame_all()
        window.document.select(4)                                                # the point term
        window.inspector.editors["point"].place.click()
        qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(vp.width() // 2, vp.height() // 2))
        value = window.document.design.terms[4].center
        assert window.statusBar().currentMessage() == f"Placed point 5 at {value}{axes}"


def test_edit_with_a_mesh_where_the_design_goes_opens_it_as_the_scene(qtbot, tmp_path, monkeypatch):
    """``fogdesign edit part.stl`` (no --scene) was refused with "is a scene, not a fog design" and left
    an empty view; it opens the mesh as the scene, under the starter fitted to it, as a drop does."""
    from PySide6.QtWidgets import QMessageBox

    from app import cli
    from fogcore.presets import starter

    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda parent, title, text, *a, **k: errors.append(text)))
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)            # start_editor installs its own
    y_path, _ = _z_up_box(tmp_path)
    window = cli.start_editor(str(y_path), None)
    qtbot.addWidget(window)
    assert errors == []
    scene = window.view.scene
    np.testing.assert_allclose(scene.bounds, [[-1.0, 0.0, -4.0], [3.0, 1.0, -2.0]], atol=1e-6)
    assert window.document.design == starter(scene.bounds, scene.camera().eye) and window.document.path == ""


def _handle_free(window) -> bool:
    """The selected term's weight slider has its handle where a fresh span puts it (a quarter along): room to
    drag either way, not pinned at an end."""
    slider = window.inspector.common.weight.slider
    return 0.15 * slider.maximum() <= slider.value() <= 0.3 * slider.maximum()


def test_the_weight_slider_follows_a_design_made_for_the_scene(window, tmp_path):
    """The sample's haze (0.004) gave the weight slider 0 .. 0.016; File > New over a 4 m room made a
    haze of 0.1 and the slider kept that span, its handle pinned at the end, so any drag dropped the fog
    to a tenth; over a 2 km block (0.0002) the handle sat at the very start. Fit to Scene likewise, to a
    smaller scene and to a larger one (the weight far under the span it had)."""
    window.document.select(0)
    for size in (4.0, 2000.0):
        path = tmp_path / f"box-{size:g}.stl"
        trimesh.creation.box(extents=(size, size / 5, size)).export(path)
        assert window.open_scene(path)
        window.document.undo_stack.setClean()
        window.new()
        assert window.document.selected == 0 and window.document.design.terms[0].type == "constant"
        assert _handle_free(window), size
    fig8 = tmp_path / "fig8.json"       # a copy: the window remembers which scene a design file was seen over
    fig8.write_bytes((Path(__file__).resolve().parents[2] / "scenes" / "fig8-point-potentials.json").read_bytes())
    window.open_design(fig8, with_scene=False)
    assert window.open_scene(tmp_path / "box-4.stl")
    before = window.document.design.terms[0].weight
    window.fit_to_scene()
    assert window.document.design.terms[0].weight > 4 * before      # the haze thickens with the 50x smaller scene
    assert _handle_free(window)
    assert window.open_scene(tmp_path / "box-2000.stl")            # and the other way: the room's haze to a block
    window.fit_to_scene()
    assert window.document.design.terms[0].weight < before / 4
    assert _handle_free(window)                                     # it sat at 0 of 1000, a step 9 times it
    slider = window.inspector.common.weight.slider
    span = window.inspector.common.weight.slider_high
    slider.setValue(20)                                             # a drag to near 0 keeps the slider's span
    assert window.inspector.common.weight.slider_high == span and 0 < slider.value() < 50
    assert window.document.design.terms[0].weight == pytest.approx(0.02 * span, rel=0.1)

