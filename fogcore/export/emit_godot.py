"""Godot 4 shading language from the tree of :mod:`.dialect`.

Godot's language is GLSL ES 3.00 with its own rules; the ones that matter here: no global
variables besides uniforms, varyings and constants (the export keeps none: the frame is a local
struct), its own reserved words, and the engine's upper-case built-ins (``TIME``, ``DENSITY``,
...) never used as names (fogcore's names are lower-case or ``FOG_``-prefixed). Constant arrays
keep the ``float[N](...)`` constructor form, which Godot and GLSL ES both accept.
"""
from __future__ import annotations

from .emit_glsl import GlslEmitter


class GodotEmitter(GlslEmitter):
    reserved = GlslEmitter.reserved | {"uniform", "varying", "instance", "global", "group_uniforms",
                                       "render_mode", "shader_type", "discard", "lowp", "mediump", "highp"}
