"""Godot 4 shading language from the tree of :mod:`.dialect`.

Godot's language is GLSL ES 3.00 with its own rules; the ones that matter here: no global
variables besides uniforms, varyings and constants (the export keeps none), constant arrays
written ``const float NAME[N] = {...}``, and the engine's upper-case built-ins (``TIME``,
``DENSITY``, ...) are never used as names (fogcore's names are lower-case or ``FOG_``-prefixed).
"""
from __future__ import annotations

from . import dialect as d
from .emit_glsl import GlslEmitter


class GodotEmitter(GlslEmitter):
    reserved = GlslEmitter.reserved | {"uniform", "varying", "instance", "global", "group_uniforms",
                                       "render_mode", "shader_type", "discard", "lowp", "mediump", "highp"}

    def array_ctor(self, expr: d.ArrayCtor) -> str:
        return "{" + ", ".join(self.args(expr)) + "}"
