"""The command line's note for an STL or PLY read y up that nothing said the up axis of.

CAD tools and most STL and PLY exporters write z up; fogdesign reads a mesh y up unless ``--up`` or a
scene JSON's ``"up"`` says otherwise, and such a model stands on its side with no word why. The note
(one line on the standard error, never the standard output scripts parse) appears once for an STL or
PLY given bare or through a scene JSON without ``"up"``; never for glTF (y up by its specification),
OBJ, with ``--up`` (either value) or a scene JSON's ``"up"`` (either value)."""
from __future__ import annotations

import json

import pytest
import trimesh

from fogcore.cli import main

HINT = "read y up; STL and PLY files from CAD tools are often z up: if the model lies on its side, give --up z"


def _mesh(tmp_path, suffix):
    """A 4 x 1 x 2 m box written as a ``suffix`` file; the note is about the file, not the box."""
    path = tmp_path / f"part{suffix}"
    trimesh.creation.box(extents=(4.0, 1.0, 2.0)).export(path)
    return path


def _commands(tmp_path, scene):
    """Each command that takes ``--scene``, with the flags it needs besides (a design made first)."""
    design = tmp_path / "fog.json"
    assert main(["new", "--preset", "ground-fog", "--scene", str(scene), "--up", "y", "--out", str(design)]) == 0
    return {
        "new": ["new", "--preset", "ground-fog", "--out", str(tmp_path / "new.json")],
        "fit": ["fit", str(design), "--out", str(tmp_path / "fitted.json")],
        "render": ["render", str(design), "--size", "16x12", "--fog-size", "16x8", "--out", str(tmp_path / "f.png")],
        "export glsl": ["export", "glsl", str(design), "--origin", "auto", "--out", str(tmp_path / "f.glsl")],
        "export volume": ["export", "volume", str(design), "--resolution", "2", "--out", str(tmp_path / "vol")],
    }


def _notes(capsys, command, scene, *up):
    capsys.readouterr()
    assert main([*command, "--scene", str(scene), *up]) == 0
    out, err = capsys.readouterr()
    assert HINT.split(":")[0] not in out          # stdout stays the scripts' own
    return [line for line in err.splitlines() if "read y up" in line]


@pytest.mark.parametrize("suffix", [".stl", ".ply"])
def test_an_stl_or_ply_read_y_up_unasked_is_noted_once_by_each_command(tmp_path, capsys, suffix):
    mesh = _mesh(tmp_path, suffix)
    for name, command in _commands(tmp_path, mesh).items():
        assert _notes(capsys, command, mesh) == [f"fogdesign: note: {mesh}: {HINT}"], name


@pytest.mark.parametrize("up", ["y", "z"])
def test_no_note_with_up_given(tmp_path, capsys, up):
    mesh = _mesh(tmp_path, ".stl")
    for name, command in _commands(tmp_path, mesh).items():
        assert _notes(capsys, command, mesh, "--up", up) == [], name


@pytest.mark.parametrize("suffix", [".glb", ".obj"])
def test_no_note_for_gltf_or_obj(tmp_path, capsys, suffix):
    mesh = _mesh(tmp_path, suffix)
    for name, command in _commands(tmp_path, mesh).items():
        assert _notes(capsys, command, mesh) == [], name


def test_a_scene_json_without_up_gets_the_note_and_its_own_fix(tmp_path, capsys):
    mesh = _mesh(tmp_path, ".ply")
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"mesh": mesh.name}))
    assert _notes(capsys, ["new", "--preset", "ground-fog", "--out", str(tmp_path / "n.json")], scene) == [
        f'fogdesign: note: {mesh}: {HINT} (or write "up": "z" in {scene})']


@pytest.mark.parametrize("up", ["y", "z"])
def test_a_scene_json_saying_up_gets_none(tmp_path, capsys, up):
    mesh = _mesh(tmp_path, ".stl")
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"mesh": mesh.name, "up": up}))
    for name, command in _commands(tmp_path, scene).items():
        assert _notes(capsys, command, scene) == [], name
