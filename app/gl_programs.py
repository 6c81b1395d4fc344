"""The editor's own GLSL programs, read from the files in app/shaders/ (no Qt here).

``<name>.vert`` and ``<name>.frag`` beside each other make the program ``<name>``; they
ship with the package (pyproject's package data).
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

SHADERS = Path(__file__).resolve().parent / "shaders"


@lru_cache(maxsize=None)
def shader_source(filename: str) -> str:
    """The text of app/shaders/<filename>."""
    return (SHADERS / filename).read_text(encoding="utf-8")


def program(ctx, name: str):
    """The moderngl program of app/shaders/<name>.vert and <name>.frag, on ``ctx``."""
    return ctx.program(vertex_shader=shader_source(f"{name}.vert"), fragment_shader=shader_source(f"{name}.frag"))
