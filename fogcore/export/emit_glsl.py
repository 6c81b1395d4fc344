"""GLSL 3.30 / GLSL ES 3.00 (WebGL 2) from the tree of :mod:`.dialect`: the tree's own language.

The code uses nothing that differs between the two (no ``#version``, no precision statement:
a WebGL 2 caller's ``precision highp float;`` covers it).
"""
from __future__ import annotations

from .emit_base import Emitter


class GlslEmitter(Emitter):
    """GLSL as written by fogcore's templates (printed back from the tree)."""

    reserved = frozenset({"sample", "input", "output", "filter", "common", "partition", "active"})
