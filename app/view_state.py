"""What the editor shows apart from the design: render settings, camera, time, scene.

The :class:`~app.document.Document` holds what is saved and undone (the design, its path,
the undo stack, the selection); a :class:`ViewState` holds how it is looked at, none of it
saved in the design nor undoable:

* ``settings``: one :class:`fogcore.render.RenderSettings`, the full-quality frame's settings
  (method, fog texture size, anti-aliasing, diagnostic view, density slice);
* ``progressive``: the interactive preview (reduced-quality frames while input is live);
* ``camera``: the viewport's :class:`~app.camera.CameraController`;
* ``t``: the time (seconds) the design is rendered at (its wind and animation tracks);
* ``scene``: the :class:`fogcore.scene.Scene` the fog is shown on (or None), its file's path and
  ``scene_file``, what tells that file (and the mesh file a scene JSON names, and the files the mesh
  loads: a .gltf's .bin and images, an OBJ's .mtl) as it was read from any other
  (:func:`app.design_scenes.scene_file`: a view kept over it comes back only over it).

Each field has its own signal, emitted only when its value really changed, so a panel
connects to the fields it shows. ``place_requested(i)``: a panel asks the viewport to
place term i by a click.
"""
from __future__ import annotations

import dataclasses

from PySide6.QtCore import QObject, Signal

from fogcore.render import RenderSettings

from .camera import CameraController
from .design_scenes import scene_file


class ViewState(QObject):
    """Signals: ``settings_changed(RenderSettings)``, ``progressive_changed(bool)``,
    ``time_changed(float)``, ``scene_changed(object)``, ``place_requested(int)``."""

    settings_changed = Signal(object)
    progressive_changed = Signal(bool)
    time_changed = Signal(float)
    scene_changed = Signal(object)
    place_requested = Signal(int)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.settings = RenderSettings()
        self.progressive = True
        self.t = 0.0
        self.camera = CameraController()
        self.scene = None
        self.scene_path = ""
        self.scene_file = None

    def set_render(self, **fields) -> None:
        """Change RenderSettings fields (method=..., view=...); raises ValueError for a bad value."""
        settings = dataclasses.replace(self.settings, **fields)
        if settings != self.settings:
            self.settings = settings
            self.settings_changed.emit(settings)

    def set_progressive(self, on: bool) -> None:
        if bool(on) != self.progressive:
            self.progressive = bool(on)
            self.progressive_changed.emit(self.progressive)

    def set_time(self, t: float) -> None:
        if float(t) != self.t:
            self.t = float(t)
            self.time_changed.emit(self.t)

    def set_scene(self, scene, path: str = "") -> None:
        self.scene = scene
        self.scene_path = str(path) if path else ""
        self.scene_file = (scene_file(self.scene_path, getattr(scene, "up", None), getattr(scene, "mesh_source", None))
                           if scene is not None else None)
        self.scene_changed.emit(scene)

    def request_place(self, index: int) -> None:
        self.place_requested.emit(index)
