"""Import directions inside app/ (fogcore never importing app or Qt is tests/test_layering.py).

    core      no Qt at all: camera, maths, term quantities, the GL overlays and previews
    model     QtCore/QtGui only (no widgets): the document and its undo stack, autosave
    controls  reusable input widgets; they know nothing of documents or panels
    panels    one dock or the viewport each; a panel never imports another panel
              (the inspector's per-type editors are the inspector's own family)
    shell     the main window, its export dialogs, the CLI, the latency benchmark: the only ones that
              assemble panels

and app uses fogcore's public API only: ``fogcore.render`` as a package (its modules are the
renderer's internals, which change under it), never ``fogcore.shader`` or a private module.
Every module of app/ must be in a layer, so a new one is placed deliberately.
"""
from __future__ import annotations

import ast
from pathlib import Path

APP = Path(__file__).resolve().parents[2] / "app"

LAYERS = {
    "core": {"camera", "environment", "terminfo", "term_defaults", "family_extras", "overlays", "preview",
             "gl_programs", "frame_painter", "picking", "handle_drag", "file_kinds", "literal_text", "key_marks",
             "json_number"},
    "model": {"document", "recovery", "view_state", "preview_scheduler", "scene_fit", "recording_job",
              "term_clipboard", "design_scenes", "editor_settings"},
    "controls": {"fields", "curve_widget", "grid_widget"},
    "panels": {"term_list", "global_panel", "inspector", "term_editor", "cosine_editor", "poly_editor", "viewport",
               "viewport_input", "preset_gallery", "quick_start", "timeline", "wind_panel", "wind_overlay", "keying"},
    "shell": {"mainwindow", "cli", "bench_latency", "bench_playback", "display_check", "export_dialogs", "export_scene_dialogs",
              "export_shader_dialog", "animation_menu", "scene_dialog", "__init__"},
}
ORDER = ["core", "model", "controls", "panels", "shell"]
MAY_IMPORT = {  # layer -> the app layers its modules may import
    "core": {"core"},
    "model": {"core", "model"},
    "controls": {"core", "controls"},
    "panels": {"core", "model", "controls", "panels"},
    "shell": set(ORDER),
}
QT_ALLOWED = {  # layer -> the PySide6 modules it may import (None: any)
    "core": set(),
    "model": {"PySide6.QtCore", "PySide6.QtGui"},
    "controls": None, "panels": None, "shell": None,
}
PANEL_FAMILIES = [{"inspector", "term_editor", "cosine_editor", "poly_editor"}, {"term_list"}, {"global_panel"},
                  {"viewport", "viewport_input"}, {"preset_gallery"}, {"quick_start"}, {"timeline"}, {"wind_panel"},
                  {"wind_overlay"}, {"keying"}]
FOGCORE_INTERNAL = ("fogcore.render.", "fogcore.shader")


def layer_of(module: str) -> str | None:
    return next((name for name, members in LAYERS.items() if module in members), None)


def imports(source: str, filename: str = "<source>"):
    """(line, absolute module name) of every import in ``source``, written as in app/ (relative: 'app.x')."""
    tree = ast.parse(source, filename)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                yield node.lineno, node.module
                if node.module in ("fogcore", "app"):  # from fogcore import render: a module too
                    for alias in node.names:
                        yield node.lineno, f"{node.module}.{alias.name}"
            elif node.level == 1:
                if node.module:
                    yield node.lineno, f"app.{node.module}"
                else:
                    for alias in node.names:
                        yield node.lineno, f"app.{alias.name}"


def violations(module: str, source: str) -> list[str]:
    """What ``module`` (a name in app/) breaks of the rules, one line each."""
    layer = layer_of(module)
    if layer is None:
        return [f"{module}: in no layer (add it to LAYERS)"]
    out = []
    for line, name in imports(source, module):
        where = f"{module}:{line}: imports {name}"
        top = name.split(".")[0]
        if top == "app":
            target = name.split(".")[1] if "." in name else "__init__"
            if not (APP / f"{target}.py").exists():
                continue  # from app import <something that is not a module>
            target_layer = layer_of(target)
            if target_layer is None:
                out.append(f"{where}, which is in no layer")
            elif target_layer not in MAY_IMPORT[layer]:
                out.append(f"{where}: a {layer} module may not import the {target_layer} layer")
            elif layer == target_layer == "panels" and not any(
                    module in family and target in family for family in PANEL_FAMILIES):
                out.append(f"{where}: panels do not import each other (the main window assembles them)")
        elif top in ("PySide6", "shiboken6"):
            allowed = QT_ALLOWED[layer]
            if allowed is not None and name not in allowed:
                out.append(f"{where}: the {layer} layer may use only {sorted(allowed) or 'no Qt'}")
        elif top == "fogcore":
            if name.startswith(FOGCORE_INTERNAL) or any(part.startswith("_") for part in name.split(".")):
                out.append(f"{where}: use fogcore's public API (fogcore.render, not its modules)")
        elif top in ("PyQt5", "PyQt6"):
            out.append(f"{where}: the editor is PySide6")
    return out


def app_modules():
    return {p.stem: p.read_text(encoding="utf-8") for p in sorted(APP.glob("*.py"))}


def test_every_app_module_keeps_to_its_layer():
    problems = [v for module, source in app_modules().items() for v in violations(module, source)]
    assert problems == []


def test_the_layers_name_only_existing_modules():
    modules = set(app_modules())
    named = set().union(*LAYERS.values())
    assert named - modules == set()
    assert sum(len(m) for m in LAYERS.values()) == len(named)  # no module in two layers


def test_the_rules_see_the_real_imports():
    """The parser finds the imports the app is known to have (a checker that saw none would pass anything)."""
    found = {m: {name for _line, name in imports(s)} for m, s in app_modules().items()}
    assert {"app.viewport", "app.inspector", "app.document"} <= found["mainwindow"]
    assert "app.frame_painter" in found["viewport"] and "app.term_editor" in found["cosine_editor"]
    assert "PySide6.QtCore" in found["document"] and "fogcore.render" in found["frame_painter"]


def test_the_rules_reject_what_they_forbid():
    cases = {
        ("overlays", "from .inspector import half_radius\n"): "may not import the panels layer",
        ("camera", "from PySide6.QtCore import QPointF\n"): "no Qt",
        ("document", "from PySide6.QtWidgets import QWidget\n"): "may use only",
        ("fields", "from .document import Document\n"): "may not import the model layer",
        ("term_list", "from .inspector import InspectorPanel\n"): "panels do not import each other",
        ("viewport", "from . import global_panel\n"): "panels do not import each other",
        ("document", "from .mainwindow import MainWindow\n"): "may not import the shell layer",
        ("viewport", "from fogcore.render.renderer import FogRenderer\n"): "public API",
        ("viewport", "import fogcore.shader.glsl\n"): "public API",
        ("preview", "from fogcore import _private\n"): "public API",
        ("new_module", "import numpy\n"): "in no layer",
    }
    for (module, source), expected in cases.items():
        found = violations(module, source)
        assert len(found) == 1 and expected in found[0], (module, source, found)
    # and what they allow
    assert violations("poly_editor", "from .term_editor import TermEditor\nfrom .fields import NumberField\n") == []
    assert violations("viewport", "from fogcore.render import FogRenderer\nimport numpy as np\n") == []
    assert violations("mainwindow", "from .viewport import Viewport\nfrom .recovery import Autosaver\n") == []
