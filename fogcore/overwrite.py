"""What a command may replace when it writes: one rule for every ``fogdesign`` output.

* A file the user names (``--out fog.glsl``, ``--out fig.png``, ``--out bridge.blend``) is theirs
  to replace: they typed its name.
* A file a command names itself, in a folder the user gives (``export volume``, ``mitsuba``,
  ``threejs``, ``render --aux``) or beside a named file (godot's ``.gdshaderinc``, blender's
  ``density.vdb`` and ``volume.json``), replaces only what an earlier export of the same kind wrote
  there, as that export's own record says: a JSON record (``volume.json``, ``aux.json``) with
  ``"creator": "fogdesign"``, the ``files`` it wrote and, for a volume baked for a scene, ``for``
  (``bridge.blend``, ``scene.xml``: another .blend's density.vdb is not this one's to replace), or
  the header a shader file or page starts with. Any other file of such a name is the user's: the command refuses with
  :class:`~fogcore.errors.UsageError` (exit 2 on the command line, a message in the editor) before it
  writes anything.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Iterable

from .errors import UsageError

CREATOR = "fogdesign"
"""The ``creator`` of every record an export writes (``volume.json``, ``aux.json``)."""


def check_replaceable(folder, names: Iterable[str], earlier: Iterable[str]) -> None:
    """:class:`UsageError` if one of ``names`` exists in ``folder`` and is not among ``earlier``,
    the names an earlier export of the same kind wrote there."""
    folder = Path(folder)
    earlier = set(earlier)
    for name in names:
        if name not in earlier and os.path.lexists(folder / name):
            raise UsageError(f"folder {str(folder)!r}: its {name} is not from an earlier fogdesign export of this "
                             f"kind and would be replaced; give a new or empty folder, or move {name} away (nothing was written)")


def record_serves_another(folder, record: str, serves: str | None = None) -> str | None:
    """The ``for`` of fogdesign's record ``folder/record`` when it names another file than ``serves`` (a
    volume baked for ``a.blend`` where ``b.blend``'s would go; ``"a volume on its own"`` for a plain bake
    where a scene's would go), else None: then the refusal can say whose the files are."""
    try:
        doc = json.loads((Path(folder) / record).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("creator") != CREATOR or doc.get("for") == serves:
        return None
    other = doc.get("for")
    return other if isinstance(other, str) else "a volume on its own"


def check_not_serving_another(folder, record: str, serves: str | None, names: Iterable[str]) -> None:
    """:class:`UsageError` naming the file an earlier export's volume serves, when one of ``names`` exists in
    ``folder`` and its record serves another file than ``serves`` (two .blend files would share one
    density.vdb): the general refusal said the files were "not from an earlier fogdesign export", untrue."""
    other = record_serves_another(folder, record, serves)
    if other is None:
        return
    taken = [name for name in names if os.path.lexists(Path(folder) / name)]
    if taken:
        whose = (f"from fogdesign's export for {other}, which reads it," if other != "a volume on its own"
                 else "from a plain fogdesign export volume")
        raise UsageError(f"folder {str(folder)!r}: its {taken[0]} is {whose} and would be replaced; give another "
                         "folder (one volume serves one file), or delete the earlier export's "
                         f"{record} and the files it lists first (nothing was written)")


def record_files(folder, record: str, serves: str | None = None) -> list[str]:
    """The names an earlier export of the same kind listed in its record ``folder/record`` (``files``:
    names, or mappings or lists of them), the record's own name included; [] when there is no such
    record, it does not parse, its ``creator`` is not fogdesign, or its ``for`` (the file the
    export's data serves, e.g. a .blend reading the .vdb; absent for data alone) is not ``serves``."""
    try:
        doc = json.loads((Path(folder) / record).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    if not isinstance(doc, dict) or doc.get("creator") != CREATOR or doc.get("for") != serves:
        return []
    return [record, *_names(doc.get("files"))]


def _names(value) -> list[str]:
    if isinstance(value, str):
        return [value] if Path(value).name == value else []    # a bare name, never a path elsewhere
    if isinstance(value, dict):
        value = list(value.values())
    if isinstance(value, list):
        return [name for item in value for name in _names(item)]
    return []


HEADER_CHARS = 65536
"""How far into a file :func:`has_header` looks: past a design's name (at most 1,000 characters, 6 each when
escaped) before the mark."""


def has_header(path, mark: str) -> bool:
    """Whether the text file ``path`` holds ``mark`` in its first :data:`HEADER_CHARS` characters (the header
    an export writes)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as stream:
            return mark in stream.read(HEADER_CHARS)
    except OSError:
        return False
