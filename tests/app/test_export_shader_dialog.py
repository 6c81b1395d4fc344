"""File > Export offers the shader formats and writes what `fogdesign export` writes."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from PySide6.QtWidgets import QFileDialog, QMessageBox

from fogcore.scene import load_scene

from conftest import SCENES


def export_menu(window):
    file_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&File")
    return next(a.menu() for a in file_menu.actions() if a.menu() is not None and a.menu().title().replace("&", "") == "Export")


def test_file_export_lists_the_five_shader_formats(window):
    texts = [a.text().replace("&", "") for a in export_menu(window).actions() if not a.isSeparator()]
    for word in ("GLSL", "HLSL", "WGSL", "Godot", "three.js"):
        assert any(word in t for t in texts), texts


def test_each_export_s_file_dialog_is_titled_as_its_menu_item(window, monkeypatch):
    """The file dialog's title was the format's name in capitals: 'Export GODOT'. It says what the
    menu item said."""
    titles = []
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda _w, title, *a, **k: titles.append(title)
                                                                      or ("", "")))
    for fmt in ("glsl", "hlsl", "wgsl", "godot"):
        window.shader_export_actions[fmt].trigger()
    assert titles == ["Export GLSL (three.js, WebGL 2, OpenGL)", "Export HLSL (Unity, Unreal)",
                      "Export WGSL (WebGPU, Bevy)", "Export Godot 4 Fog Shader"]


def test_exporting_glsl_writes_the_command_lines_file_and_says_where(window, tmp_path, monkeypatch):
    out = tmp_path / "editor.glsl"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(out), "")))
    window.shader_export_actions["glsl"].trigger()
    assert str(out) in window.statusBar().currentMessage()
    cli = tmp_path / "cli.glsl"
    run = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "glsl", window.document.path, "--out", str(cli)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert out.read_text() == cli.read_text()
    assert "fog design 'valley mist'" in out.read_text()


def test_godot_writes_both_files_and_threejs_needs_a_scene(window, tmp_path, monkeypatch):
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda *a, **k: errors.append(a[2]) or QMessageBox.Ok))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "fog"), "")))
    window.shader_export_actions["godot"].trigger()
    assert sorted(p.name for p in tmp_path.glob("fog*")) == ["fog.gdshader", "fog.gdshaderinc"]
    window.shader_export_actions["threejs"].trigger()
    assert errors and "open one first" in errors[-1]
    window.view.set_scene(load_scene(SCENES / "countryside.json"), str(SCENES / "countryside.json"))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path)))
    window.shader_export_actions["threejs"].trigger()
    page = tmp_path / "valley-threejs"
    assert sorted(p.name for p in page.iterdir()) == ["fog.glsl", "index.html", "main.js", "scene.glb"]
    assert str(page) in window.statusBar().currentMessage()
    # the command to serve it, ready to paste (it said "-d FOLDER", leaving the folder to the user)
    assert f"python3 -m http.server -d {page}, then open http://127.0.0.1:8000/" in \
        window.statusBar().currentMessage()


def _page_config(page) -> dict:
    """The CONFIG object the page's main.js starts from."""
    text = (page / "main.js").read_text()
    start = text.index("const CONFIG = ") + len("const CONFIG = ")
    return json.JSONDecoder().raw_decode(text[start:])[0]


def test_the_threejs_page_starts_from_the_viewports_camera(window, tmp_path, monkeypatch):
    """Not the scene's default camera: the view the user has moved to (eye, target, field of view)."""
    scene = load_scene(SCENES / "countryside.json")
    window.view.set_scene(scene, str(SCENES / "countryside.json"))
    eye, target, fov = (37.0, 21.5, -48.0), (-6.0, 3.0, 12.0), 33.0
    window.view.camera.set_look(eye, target, fov_y=fov)
    default = scene.camera(None)
    assert not np.allclose(default.eye, eye) and default.fov_y != fov     # the test would tell them apart
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path)))
    window.shader_export_actions["threejs"].trigger()
    camera = _page_config(tmp_path / "valley-threejs")["camera"]
    assert camera["eye"] == pytest.approx(eye, abs=1e-9)
    assert camera["target"] == pytest.approx(target, abs=1e-9)
    assert camera["fov_y"] == pytest.approx(fov)
    assert camera["up"] == [0.0, 1.0, 0.0]


def test_a_far_scenes_page_names_its_world_point_in_the_status_bar(window, tmp_path, monkeypatch):
    """As the command's line does (tests/export/test_far_from_origin.py renders such a page): a ball 5e6 east
    is written relative to (5000000, 301, -4000000), which main.js places the glTF scene at."""
    import trimesh

    ball = trimesh.Scene()
    ball.add_geometry(trimesh.creation.icosphere(2, radius=1.0),
                      transform=trimesh.transformations.translation_matrix((5e6 + 0.3, 301.0, -4e6 - 0.2)))
    ball.export(tmp_path / "site.glb")
    window.view.set_scene(load_scene(tmp_path / "site.glb"), str(tmp_path / "site.glb"))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path)))
    window.shader_export_actions["threejs"].trigger()
    assert ("; positions are relative to the world point (5000000, 301, -4000000) (scene units): add it to get world "
            "coordinates; to see it: python3 -m http.server") in window.statusBar().currentMessage()
    assert _page_config(tmp_path / "valley-threejs")["origin"] == [5000000.0, 301.0, -4000000.0]


def test_a_users_file_the_export_would_replace_is_a_message_and_kept(window, tmp_path, monkeypatch):
    """godot's .gdshaderinc beside the file named, the three.js page's folder: a file of the user's there is
    refused in a message (no traceback), and stays."""
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda *a, **k: errors.append(a[2]) or QMessageBox.Ok))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "fog"), "")))
    (tmp_path / "fog.gdshaderinc").write_text("// the user's own\n")
    window.shader_export_actions["godot"].trigger()
    assert len(errors) == 1 and "its fog.gdshaderinc is not from an earlier fogdesign export of this kind" in errors[0]
    assert not (tmp_path / "fog.gdshader").exists()
    assert (tmp_path / "fog.gdshaderinc").read_text() == "// the user's own\n"
    window.view.set_scene(load_scene(SCENES / "countryside.json"), str(SCENES / "countryside.json"))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", staticmethod(lambda *a, **k: str(tmp_path)))
    (tmp_path / "valley-threejs").mkdir()
    (tmp_path / "valley-threejs" / "notes.txt").write_text("keep")
    window.shader_export_actions["threejs"].trigger()
    assert len(errors) == 2 and "its notes.txt is not from an earlier fogdesign export of this kind" in errors[1]
    assert [p.name for p in (tmp_path / "valley-threejs").iterdir()] == ["notes.txt"]


def _far_ball(tmp_path):
    """A ball 5e6 east (test_far_from_origin's), saved as site.glb: its scene's local origin is (5000000, 301,
    -4000000)."""
    import trimesh

    ball = trimesh.Scene()
    ball.add_geometry(trimesh.creation.icosphere(2, radius=1.0),
                      transform=trimesh.transformations.translation_matrix((5e6 + 0.3, 301.0, -4e6 - 0.2)))
    ball.export(tmp_path / "site.glb")
    return tmp_path / "site.glb"


FAR_WORDS = ("the fog takes positions relative to the world point (5000000, 301, -4000000) (scene units): subtract it "
             "from the eye and every p, in float64, before they become float32")


@pytest.mark.parametrize("fmt, suffix", [("wgsl", ".wgsl"), ("godot", ".gdshaderinc")])
def test_over_a_far_scene_the_shader_export_offers_its_local_frame_as_origin_auto(window, tmp_path, monkeypatch, fmt,
                                                                                   suffix):
    """Yes writes what ``--origin auto --scene`` writes and the status bar says what to subtract; No writes the
    plain export (world coordinates); Cancel writes nothing."""
    site = _far_ball(tmp_path)
    window.view.set_scene(load_scene(site), str(site))
    stem = "fog" + (".gdshader" if fmt == "godot" else suffix)
    questions, answers = [], []
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda _w, title, text, *a: questions.append(text)
                                                              or answers.pop(0)))
    for answer, flags in ((QMessageBox.Yes, ["--origin", "auto", "--scene", str(site)]), (QMessageBox.No, [])):
        folder = tmp_path / str(len(questions))
        folder.mkdir()
        monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(folder / stem), "")))
        answers.append(answer)
        window.shader_export_actions[fmt].trigger()
        assert "(5000000, 301, -4000000)" in questions[-1]
        assert (FAR_WORDS in window.statusBar().currentMessage()) == bool(flags)
        run = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", fmt, window.document.path,
                              "--out", str(tmp_path / stem), *flags], capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert (folder / stem).with_suffix(suffix).read_text() == (tmp_path / stem).with_suffix(suffix).read_text()
    (tmp_path / "c").mkdir()
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "c" / stem), "")))
    answers.append(QMessageBox.Cancel)
    window.shader_export_actions[fmt].trigger()
    assert not answers and not list((tmp_path / "c").iterdir())


def test_over_a_z_up_far_scene_the_question_and_the_status_bar_name_the_files_own_point(window, tmp_path,
                                                                                         monkeypatch):
    """A georeferenced model is z up: the point offered and the one to subtract are in fogdesign's y-up axes
    (north is -z), and given as the file's east, north and height too (the numbers it was written at)."""
    import trimesh

    site = trimesh.creation.box(extents=(40.0, 30.0, 10.0))
    site.apply_translation((500000.0, 5400000.0, 300.0))
    site.export(tmp_path / "site.obj")
    window.view.set_scene(load_scene(tmp_path / "site.obj", up="z"), str(tmp_path / "site.obj"))
    questions = []
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda _w, title, text, *a: questions.append(text)
                                                              or QMessageBox.Yes))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "fog.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    words = "(500000, 300, -5400000) (scene units, fogdesign's y-up axes; (500000, 5400000, 300) in the z-up file's own"
    assert words in questions[0]
    assert f"the fog takes positions relative to the world point {words}): " in window.statusBar().currentMessage()
    header = (tmp_path / "fog.glsl").read_text().split("\n\n", 1)[0]
    assert f"the fog takes positions relative to the world point {words}): " in " ".join(
        line.lstrip("/ ") for line in header.splitlines()), header                # the file's header too


def test_a_design_a_local_frame_cannot_carry_is_not_offered_one_and_the_status_bar_says_why(window, tmp_path,
                                                                                            monkeypatch):
    site = _far_ball(tmp_path)
    layers = tmp_path / "layers.json"
    layers.write_text(json.dumps({"format": "fogdesign", "version": 1, "name": "layers", "animation": {
        "duration": 4.0, "tracks": [{"target": "/terms/0/wavelength", "keys": [{"t": 0, "value": 2.0},
                                                                             {"t": 4, "value": 3.0}]}]},
        "terms": [{"type": "cosine", "weight": 0.5, "direction": [0, 1, 0], "wavelength": 2.0}]}))
    window.open_design(str(layers))
    window.view.set_scene(load_scene(site), str(site))
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a: pytest.fail("a local frame was offered")))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(tmp_path / "fog.glsl"), "")))
    window.shader_export_actions["glsl"].trigger()
    assert window.statusBar().currentMessage().endswith(
        "fog.glsl; the fog stays in world coordinates, as coarse as float32 is there: its track /terms/0/wavelength "
        "turns layers anchored at the world origin, which a local frame cannot carry")
    assert "Local frame" not in (tmp_path / "fog.glsl").read_text()
