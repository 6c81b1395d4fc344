"""The editor's File > New, File > New from Preset and a mesh opened over the untouched starter make, over a
user's own mesh, the very design ``fogdesign new --scene MESH [--up z] [--preset NAME]`` writes: both fit the
starter or the preset to the mesh's bounds seen from its default camera (a framing camera outside the box,
from which each term is made lighter, :func:`fogcore.presets._seen_as_authored`). The truth is the command
line's file, read back; the editor's design is compared with it field by field (``fogcore.dumps``)."""
from __future__ import annotations

import numpy as np
import pytest
import trimesh

import fogcore
from fogcore.cli import main
from fogcore.presets import PRESETS, starter


@pytest.fixture(params=["room", "tabletop"])
def mesh(request, tmp_path):
    """(file, up): a 10 x 3 x 8 m room as a GLB (y up), or a 0.3 m tabletop object as a z-up STL."""
    if request.param == "room":
        path = tmp_path / "room.glb"
        trimesh.creation.box(bounds=((-5, 0, -4), (5, 3, 4))).export(path)
        return path, None
    path = tmp_path / "tabletop.stl"
    trimesh.util.concatenate([trimesh.creation.box(bounds=((-0.15, -0.1, 0), (0.15, 0.1, 0.01))),
                              trimesh.creation.box(bounds=((0.02, -0.01, 0.01), (0.08, 0.05, 0.09)))]).export(path)
    return path, "z"


def _command_lines(tmp_path, path, up, preset=None) -> str:
    """The design ``fogdesign new`` writes for the mesh, as ``fogcore.dumps`` gives it."""
    out = tmp_path / f"cli-{preset or 'starter'}.json"
    argv = ["new", "--scene", str(path), "--out", str(out), *(["--up", up] if up else []),
            *(["--preset", preset] if preset else [])]
    assert main(argv) == 0
    return fogcore.dumps(fogcore.load(out))


def test_file_new_over_a_mesh_is_fogdesign_new(window, mesh, tmp_path):
    path, up = mesh
    assert window.open_scene(path, up)
    window.document.undo_stack.setClean()
    window.new()
    scene = window.view.scene
    assert not np.all((scene.bounds[0] <= scene.camera().eye) & (scene.camera().eye <= scene.bounds[1]))
    assert fogcore.dumps(starter(scene.bounds)) != _command_lines(tmp_path, path, up)   # the eye matters here
    assert fogcore.dumps(window.document.design) == _command_lines(tmp_path, path, up)


@pytest.mark.parametrize("name", list(PRESETS))
def test_new_from_preset_over_a_mesh_is_fogdesign_new_preset(window, mesh, tmp_path, name):
    path, up = mesh
    assert window.open_scene(path, up)
    window.document.undo_stack.setClean()
    assert window.new_from_preset(name)
    assert fogcore.dumps(window.document.design) == _command_lines(tmp_path, path, up, name)


def test_a_mesh_opened_over_the_untouched_starter_gives_fogdesign_news_design(qtbot, mesh, tmp_path):
    """A fresh window (its first design the starter, untouched) opening the mesh makes the starter again for
    it, as File > New there would: the command line's design."""
    from app.mainwindow import MainWindow

    path, up = mesh
    window = MainWindow()
    qtbot.addWidget(window)
    assert window.open_scene(path, up)
    assert "the starter design fitted to it" in window.statusBar().currentMessage()
    assert fogcore.dumps(window.document.design) == _command_lines(tmp_path, path, up)
