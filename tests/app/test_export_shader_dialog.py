"""File > Export offers the shader formats and writes what `fogdesign export` writes."""
from __future__ import annotations

import subprocess
import sys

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
