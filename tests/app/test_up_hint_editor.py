"""The editor's status line for an STL or PLY opened y up with the dialog's Up axis left on "the file's
own": one sentence saying CAD files are often z up and how to open it again turned; none once an axis
is chosen (Y up or Z up), for glTF (y up by its specification) or for a scene JSON saying ``"up"``."""
from __future__ import annotations

import json

import pytest
import trimesh

HINT = ("read y up; STL and PLY files from CAD tools are often z up: if the model lies on its side, "
        "open it again with Up axis Z up (--up z)")


def _mesh(tmp_path, suffix):
    path = tmp_path / f"part{suffix}"
    trimesh.creation.box(extents=(4.0, 1.0, 2.0)).export(path)
    return path


def _open_in_dialog(window, monkeypatch, path, up_label=None):
    """File > Open Scene on ``path``, its Up axis box left as it starts or set to the entry whose label
    begins with ``up_label``; the status line after."""
    from app.scene_dialog import SceneFileDialog

    def pick(dialog):
        dialog.selectFile(str(path))
        if up_label is not None:
            (index,) = [i for i in range(dialog.up_box.count()) if dialog.up_box.itemText(i).startswith(up_label)]
            dialog.up_box.setCurrentIndex(index)
        return 1
    monkeypatch.setattr(SceneFileDialog, "exec", pick)
    window.open_scene_dialog()
    assert window.view.scene.source == path
    return window.statusBar().currentMessage()


@pytest.mark.parametrize("suffix", [".stl", ".ply"])
def test_the_dialog_left_on_the_files_own_gives_the_hint_once(window, tmp_path, monkeypatch, suffix):
    mesh = _mesh(tmp_path, suffix)
    message = _open_in_dialog(window, monkeypatch, mesh)
    assert message.count("read y up") == 1
    assert message.endswith(f". {mesh}: {HINT}")


def test_an_axis_chosen_in_the_dialog_silences_it(window, tmp_path, monkeypatch):
    mesh = _mesh(tmp_path, ".stl")
    assert "read y up" not in _open_in_dialog(window, monkeypatch, mesh, "Y up")
    assert "read y up" not in _open_in_dialog(window, monkeypatch, mesh, "Z up")
    assert "read y up" not in _open_in_dialog(window, monkeypatch, mesh)   # the dialog starts on the last: Z
    assert "read y up" in _open_in_dialog(window, monkeypatch, mesh, "The file's own")


def test_no_hint_for_gltf_obj_or_a_scene_json_saying_up(window, tmp_path, monkeypatch):
    for suffix in (".glb", ".obj"):
        assert "read y up" not in _open_in_dialog(window, monkeypatch, _mesh(tmp_path, suffix))
    mesh = _mesh(tmp_path, ".ply")
    for up in ("y", "z"):
        scene = tmp_path / f"scene-{up}.json"
        scene.write_text(json.dumps({"mesh": mesh.name, "up": up}))
        assert "read y up" not in _open_in_dialog(window, monkeypatch, scene)


def test_a_dropped_stl_and_edit_scene_without_up_give_it(window, tmp_path):
    """A drop (and ``fogdesign edit --scene part.stl`` without --up) chooses no axis."""
    mesh = _mesh(tmp_path, ".stl")
    assert window.open_dropped(str(mesh))
    assert window.statusBar().currentMessage().count(f"{mesh}: {HINT}") == 1
    assert window.open_scene(mesh, "z")
    assert "read y up" not in window.statusBar().currentMessage()
