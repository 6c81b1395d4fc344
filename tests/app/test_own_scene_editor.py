"""The editor over an artist's own mesh: ``fogdesign edit --scene model.stl --up z`` opens a z-up
mesh turned to y up, as :func:`fogcore.scene.load_scene` does for the command line
(tests/render/test_own_scene.py), a crashed session comes back so, and flying keeps to the scene's scale."""
from __future__ import annotations

import argparse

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


def _box_file(tmp_path, name, extents, offset=(0.0, 0.0, 0.0)):
    box = trimesh.creation.box(extents=extents)
    box.apply_translation(offset)
    path = tmp_path / name
    box.export(path)
    return path


def test_fly_speed_follows_the_scene_size(qtbot, window, tmp_path):
    """A fixed 10 m/s crossed a 20 cm tabletop in 20 ms (one 16 ms fly step moved 80 % of it, and
    the toolbar's floor of 0.1 m/s still crossed it in 2 s); a 50 km region took 80 minutes."""
    vp = window.viewport
    for extents, offset, speed in (((0.2, 0.05, 0.15), (0, 0, 0), 0.01),
                                   ((50_000.0, 800.0, 30_000.0), (1e6, 0, 1e6), 2500.0)):
        assert window.open_scene(_box_file(tmp_path, f"box{speed}.stl", extents, offset))
        assert vp.camera.speed == pytest.approx(speed)
        assert window.speed.value() == pytest.approx(speed)      # the toolbar shows it
        eye = vp.camera.eye.copy()
        vp.set_fly(True)
        vp.camera.fly_move(1, 0, 0, 1.0)                           # one second forward
        assert np.linalg.norm(vp.camera.eye - eye) == pytest.approx(max(extents) / 20)
        vp.set_fly(False)
    vp.set_fly_speed(vp.camera.speed * 1.25)                       # Ctrl + wheel: the toolbar follows
    assert window.speed.value() == pytest.approx(2500.0 * 1.25)
    window.speed.setValue(0.0003)                                  # the toolbar drives the camera
    assert vp.camera.speed == pytest.approx(0.0003)
