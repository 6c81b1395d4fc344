"""File > Export > GLSL / HLSL / WGSL / Godot / three.js: the shader exports of ``fogdesign export``.

The same files as the command line (:mod:`fogcore.export.shader_cli`, :mod:`fogcore.export.threejs`),
written atomically; the status bar says where they went, a dialog says why not. The three.js page
(a folder ``NAME-threejs`` in the folder picked) needs the open scene, starts from the viewport's
camera as it is now (eye, target, field of view; the command line takes a scene camera) and loads
three.js from its CDN (the command line's ``--three`` copies it). With a scene open far from the origin
(georeferenced, 5e6 units out) the GLSL, HLSL, WGSL and Godot exports offer the scene's local frame, as
``--origin auto --scene SCENE`` does: the functions then take positions relative to the point the status bar names.
"""
from __future__ import annotations

import shlex
from pathlib import Path

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QMessageBox

#: format -> (menu text, status tip, file dialog filter; None: a folder)
ENTRIES = {
    "glsl": ("&GLSL (three.js, WebGL 2, OpenGL)...", "GLSL functions of the fog: fog_apply and friends",
             "GLSL (*.glsl)"),
    "hlsl": ("&HLSL (Unity, Unreal)...", "HLSL functions for a custom function node or expression", "HLSL (*.hlsl)"),
    "wgsl": ("&WGSL (WebGPU, Bevy)...", "WGSL functions of the fog", "WGSL (*.wgsl)"),
    "godot": ("G&odot 4 Fog Shader...", "A FogVolume shader and a .gdshaderinc of the functions",
              "Godot shader (*.gdshader)"),
    "threejs": ("&three.js Page...", "A folder with a page showing the fog over the scene, animated", None),
}


def add_shader_export_menu(window, menu) -> None:
    """Add the shader formats to the Export ``menu``."""
    menu.addSeparator()
    window.shader_export_actions = {}
    for fmt, (text, tip, _) in ENTRIES.items():
        action = QAction(text, window)
        action.setStatusTip(tip)
        action.triggered.connect(lambda _=False, f=fmt: export_shader(window, f))
        menu.addAction(action)
        window.shader_export_actions[fmt] = action


def format_name(fmt: str) -> str:
    """The format as its menu item names it ("GLSL", "Godot 4 Fog Shader", "three.js Page"), for the messages:
    they said "glsl" and "threejs", the command line's words."""
    return ENTRIES[fmt][0].replace("&", "").removesuffix("...").split(" (")[0]


def _ask_path(window, fmt: str) -> str:
    from .export_dialogs import export_folder, export_stem

    stem = export_stem(window)
    folder = Path(export_folder(window, fmt))
    _, _, file_filter = ENTRIES[fmt]
    if file_filter is None:
        return QFileDialog.getExistingDirectory(            # the page is a folder of its own in the one picked
            window, f"Export the three.js page: pick the folder to make {stem}-threejs in", str(folder))
    from fogcore.export.shader_cli import SUFFIXES

    title = "Export " + ENTRIES[fmt][0].replace("&", "").removesuffix("...")     # the menu's words, not 'GODOT'
    path, _ = QFileDialog.getSaveFileName(window, title, str(folder / (stem + SUFFIXES[fmt])), file_filter)
    if path and not Path(path).suffix:
        path += SUFFIXES[fmt]
    return path


def _ask_origin(window):
    """For an open scene far from the origin: its local origin ((3,) scene units) if the user takes the offered
    local frame, None for world coordinates (a scene round the origin, a design whose tracks a local frame cannot
    carry, or the user's No), False for Cancel."""
    from fogcore.export.local_frame import is_world, local_origin, origin_text, units_words, unmovable_tracks

    scene = window.view.scene
    origin = None if scene is None else local_origin(scene.bounds)
    if origin is None or is_world(origin) or unmovable_tracks(window.document.design):
        return None
    answer = QMessageBox.question(
        window, "Export in the scene's local frame?",
        f"The open scene lies far from the world origin, where float32 world positions step by as much as the fog "
        f"changes. Export the fog relative to {origin_text(origin)} ({units_words(origin, scene.up)}; the point the "
        "scene exports use)? Your shader then passes the eye and every point minus it, as an engine with a "
        "large-world or floating origin does.\n\n"
        "No: world coordinates.",
        QMessageBox.Yes | QMessageBox.No | QMessageBox.Cancel, QMessageBox.Yes)
    return {QMessageBox.Yes: origin, QMessageBox.No: None}.get(answer, False)


def export_shader(window, fmt: str) -> list[str]:
    """Ask where, write ``fmt`` for the window's design, and say where it went; returns the paths written."""
    from fogcore.export.local_frame import frame_clause, world_kept_clause
    from fogcore.export.shader_cli import origin_clause, shader_files, write_atomically
    from fogcore.export.threejs import page_frame_clause, write_page
    from fogcore.errors import UsageError
    from fogcore.export.timeline import ExportError

    from .export_dialogs import export_stem, remember_export_folder, replace_earlier, write_failure

    document = window.document
    if fmt == "threejs" and window.view.scene is None:
        window.show_error("Cannot export the three.js page", "The page shows the fog over a scene: open one first "
                          "(File > Open Scene).")
        return []
    path = _ask_path(window, fmt)
    stem = export_stem(window)
    if not path or fmt == "threejs" and not replace_earlier(window, path, f"{stem}-threejs/index.html",
                                                                 "three.js page"):
        return []
    origin = None if fmt == "threejs" else _ask_origin(window)
    if origin is False:
        return []
    up = window.view.scene.up if origin is not None else "y"      # the axes the header names the point in too
    source = document.path or "an unsaved design"
    try:
        if fmt == "threejs":
            out = Path(path) / f"{stem}-threejs"
            camera = window.view.camera.camera()        # what the viewport shows now, not the scene's default
            write_page(document.design, window.view.scene, camera, out, (960, 540), source)
            written = [str(out)]
        else:
            files = shader_files(fmt, document.design, Path(path), source, origin=origin, up=up)
            write_atomically(files)
            written = [str(p) for p in files]
    except OSError as error:
        problem = write_failure(path, error)
    except ExportError as error:            # what the design holds that the export cannot carry
        problem = f"{source}: {error}"
    except UsageError as error:             # a refused overwrite or name: the line names its file
        problem = str(error)
    except ValueError as error:
        problem = f"{path}: {error}"
    else:
        problem = ""
    if problem:
        window.show_error(f"Cannot export {format_name(fmt)}", problem)
        return []
    remember_export_folder(fmt, path if fmt == "threejs" else Path(path).parent)
    far = window.view.scene is not None and frame_clause(window.view.scene.bounds)
    kept = world_kept_clause(document.design) if far else ""       # why no local frame was offered
    hint = origin_clause(origin, up) or (f"; {kept.removesuffix('; ')}" if kept else "")
    if fmt == "threejs":     # browsers refuse module scripts on file://: the command to paste, not a FOLDER to fill in
        scene = window.view.scene
        hint = (f"; {page_frame_clause(document.design, scene.bounds, scene.up)}to see it: python3 -m http.server -d "
                f"{shlex.quote(written[0])}, then open http://127.0.0.1:8000/")
    window.statusBar().showMessage(f"Exported {format_name(fmt)} to {', '.join(written)}{hint}", 10000)
    return written
