"""Which kind of file a path holds, for the editor's File > Open, Open Scene and drops: a fog design or
a scene (a mesh, or a scene JSON naming one), and the line for one given to the other's command.
No Qt."""
from __future__ import annotations

import json
from pathlib import Path

import fogcore.io


def json_object(path) -> dict | None:
    """The JSON object the file ``path`` holds (one the loaders would read), or None: not one."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(64).lstrip()
        if head.startswith(b"{") and Path(path).stat().st_size <= fogcore.io.MAX_FILE_BYTES:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
            return data if isinstance(data, dict) else None
    except (OSError, ValueError, UnicodeDecodeError):
        pass
    return None


def is_design(data: dict) -> bool:
    """Whether a file's JSON object is meant as a fog design (else it is taken for a scene)."""
    return data.get("format") == "fogdesign" or "terms" in data


def other_kind(path, opening: str) -> str:
    """The editor's line for a scene given to File > Open (a mesh, or a scene JSON naming one), or a
    design to File > Open Scene (``opening``: "design" or "scene"); "" for any other file. The loaders
    answered with the command line's fix (give meshes as --scene), "/format: missing" or "/mesh: missing"."""
    data = json_object(path)
    design = data is not None and is_design(data)
    if opening == "design" and (Path(path).suffix.lower() in fogcore.io.MESH_SUFFIXES
                                or (data is not None and "mesh" in data and not design)):
        return (f"{path}: is a scene, not a fog design; open it with File > Open Scene (Ctrl+Shift+O) "
                "or drop it on the window")
    if opening == "scene" and design:
        return f"{path}: is a fog design, not a scene; open it with File > Open (Ctrl+O) or drop it on the window"
    return ""
