"""OpenVDB's Python module: installed on its own, or the one inside Blender's ``bpy`` wheel.

The ``bpy`` wheel from PyPI (the ``blender`` extra) ships OpenVDB 12's
nanobind module ``openvdb`` in ``bpy/<version>/python/lib/python3.X/site-packages``,
a folder that is not on ``sys.path``; it is loaded from there by file name
(only that one module: the folder's other packages are not put on the path)
and needs no ``import bpy``.
"""
from __future__ import annotations

import importlib.util
import sys
from functools import lru_cache
from pathlib import Path

INSTALL_HINT = "pip install '.[blender]' in the fogdesign checkout (Blender's bpy wheel ships OpenVDB's Python module)"


class MissingOpenVDB(ImportError):
    """No OpenVDB Python module; the message says what to install."""


@lru_cache(maxsize=1)
def openvdb():
    """The ``openvdb`` module, or :class:`MissingOpenVDB` naming the extra to install."""
    try:
        import openvdb as module
        return module
    except ImportError:
        pass
    spec = importlib.util.find_spec("bpy")
    roots = list(spec.submodule_search_locations or []) if spec is not None else []
    for root in roots:
        for path in sorted(Path(root).glob("*/python/lib/python3.*/site-packages/openvdb*.so")):
            module_spec = importlib.util.spec_from_file_location("openvdb", path)
            module = importlib.util.module_from_spec(module_spec)
            module_spec.loader.exec_module(module)
            sys.modules["openvdb"] = module
            return module
    raise MissingOpenVDB(f"writing .vdb needs OpenVDB's Python module: {INSTALL_HINT}")
