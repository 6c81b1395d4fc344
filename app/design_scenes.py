"""The scene each design was last edited over, kept in the editor's settings (no Qt).

A design file holds the fog, not the scene it was made for, so a design saved over the artist's own
mesh and opened again (File > Open Recent, the next day) came back over no scene at all. The editor
remembers, per design file, the scene open when it was opened or saved there, and opens it again
with the design; the settings keep the last :data:`KEPT` designs.
"""
from __future__ import annotations

import json
from pathlib import Path

KEY = "design_scenes"
KEPT = 50


def _table(store) -> dict:
    try:
        table = json.loads(store.value(KEY, "") or "{}")
    except (TypeError, ValueError):
        return {}
    return table if isinstance(table, dict) else {}


def remember(store, design_path, scene_path: str, up: str | None) -> None:
    """Note that the design at ``design_path`` is shown over ``scene_path`` (its mesh's ``up`` axis)."""
    key = str(Path(design_path).resolve())
    table = {k: v for k, v in _table(store).items() if k != key}
    table[key] = [str(scene_path), up or ""]
    store.setValue(KEY, json.dumps(dict(list(table.items())[-KEPT:])))


def recall(store, design_path) -> tuple[str, str | None] | None:
    """(scene path, up axis or None) the design was last shown over, when that file still exists."""
    entry = _table(store).get(str(Path(design_path).resolve()))
    if not (isinstance(entry, list) and len(entry) == 2 and all(isinstance(e, str) for e in entry)):
        return None
    scene_path, up = entry
    return (scene_path, up or None) if Path(scene_path).is_file() else None
