"""The scene each design was last edited over, and the view it was seen at, kept in the editor's
settings (no Qt).

A design file holds the fog, not the scene it was made for, so a design saved over the artist's own
mesh and opened again (File > Open Recent, the next day) came back over no scene at all. The editor
remembers, per design file, the scene open when it was opened or saved there, and opens it again
with the design; the settings keep the last :data:`KEPT` designs.

The view goes with it (the design file format has no place for a camera, and other renderers read
that format): :func:`kept_view` is the camera's state, the scene camera the view is at, and the scene
file it was seen over; :func:`view_over` gives it back only over that very file, unchanged since
(and the mesh file a scene JSON names, and every file the mesh loads, its .bin and textures, unchanged
too).
The views are a table of their own (:data:`VIEWS_KEY`), so that an editor of an earlier version,
sharing these settings, still reads the scenes' table as it wrote it.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from fogcore.scene import mesh_files

KEY = "design_scenes"
VIEWS_KEY = "design_views"
KEPT = 50


def _table(store, key: str) -> dict:
    try:
        table = json.loads(store.value(key, "") or "{}")
    except (TypeError, ValueError):
        return {}
    return table if isinstance(table, dict) else {}


def _put(store, key: str, design_path, value) -> None:
    """``value`` for the design at ``design_path`` in the table ``key``, its newest entry (the oldest
    past :data:`KEPT` go)."""
    design = str(Path(design_path).resolve())
    table = {k: v for k, v in _table(store, key).items() if k != design}
    table[design] = value
    store.setValue(key, json.dumps(dict(list(table.items())[-KEPT:])))


def remember(store, design_path, scene_path: str, up: str | None, view: dict | None = None) -> None:
    """Note that the design at ``design_path`` is shown over ``scene_path`` (its mesh's ``up`` axis),
    at ``view`` (a :func:`kept_view`; None: none kept)."""
    _put(store, KEY, design_path, [str(scene_path), up or ""])
    _put(store, VIEWS_KEY, design_path, view)


def recall(store, design_path) -> tuple[str, str | None] | None:
    """(scene path, up axis or None) the design was last shown over, when that file still exists."""
    entry = _table(store, KEY).get(str(Path(design_path).resolve()))
    if not (isinstance(entry, list) and len(entry) == 2 and all(isinstance(e, str) for e in entry)):
        return None
    scene_path, up = entry
    return (scene_path, up or None) if Path(scene_path).is_file() else None


def recall_view(store, design_path):
    """The :func:`kept_view` the design was last seen at, as stored (:func:`view_over` checks it); None
    if there is none."""
    return _table(store, VIEWS_KEY).get(str(Path(design_path).resolve()))


def scene_file(path, up: str | None, mesh=None) -> list | None:
    """What tells the scene file ``path`` read with mesh axis ``up`` from any other, or from itself
    changed: [its resolved path, "y" or "z", its modification time (ns), its size (bytes)], then, for
    each other file the scene is loaded from, its path, modification time and size: the mesh file
    ``mesh`` a scene JSON names (resolved; the artist's mesh, exported again as the work goes on), and
    every file the mesh reads (:func:`fogcore.scene.mesh_files`, named from the mesh's resolved folder:
    a .gltf's .bin buffers and texture images, an OBJ's .mtl, each of which can be written again with
    the mesh file untouched), one of those that is missing or cannot be looked at with None, None.
    None for no path, or ``path`` or ``mesh`` that cannot be looked at."""
    if not path:
        return None
    files = [Path(path).resolve(), Path(mesh or path).resolve()]
    try:
        stats = [os.stat(file) for file in files]
    except OSError:
        return None
    found = [str(files[0]), up or "y", stats[0].st_mtime_ns, stats[0].st_size]
    if files[1] != files[0]:
        found += [str(files[1]), stats[1].st_mtime_ns, stats[1].st_size]
    for file in mesh_files(files[1])[1:]:
        try:
            stat = os.stat(file)
            found += [str(file), stat.st_mtime_ns, stat.st_size]
        except (OSError, ValueError):          # missing, unreachable, a name no file has (a NUL in it)
            found += [str(file), None, None]
    return found


def kept_view(camera, camera_name: str, scene: list | None) -> dict | None:
    """The view to keep: ``camera``'s state (:meth:`app.camera.CameraController.state`), the name of the
    scene camera it is at ("" for none) and the :func:`scene_file` it is seen over; None without one."""
    if scene is None:
        return None
    return {"scene": list(scene), "camera": camera.state(), "camera_name": camera_name}


def view_over(kept, scene: list | None) -> tuple[dict, str] | None:
    """(camera state, scene camera name) of ``kept`` (a :func:`kept_view` as stored, any value) if it
    was kept over the :func:`scene_file` ``scene``; None for another scene, that file changed since,
    or anything that is not a kept view. The camera state is checked where it is restored."""
    if not (isinstance(kept, dict) and scene is not None and kept.get("scene") == list(scene)):
        return None
    name = kept.get("camera_name")
    return kept.get("camera"), name if isinstance(name, str) else ""
