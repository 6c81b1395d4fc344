"""HLSL (shader model 5 and later; Unity, Unreal, and glslang's HLSL front end) from :mod:`.dialect`.

Differences from GLSL handled here: ``floatN`` / ``boolN`` types, ``static const`` globals with
brace initialisers, one-argument constructors as casts (HLSL has no ``float3(x)`` splat), and the
built-ins ``lerp`` / ``atan2`` / ``frac`` / ``rsqrt``; ``mix`` with a boolean selector and the
component-wise comparisons become HLSL's per-component ``?:`` and operators.
"""
from __future__ import annotations

from . import dialect as d
from .emit_base import Emitter


class HlslEmitter(Emitter):
    reserved = frozenset({"line", "point", "triangle", "lineadj", "triangleadj", "linear", "centroid",
                          "sample", "precise", "shared", "static", "vector", "matrix", "string", "half",
                          "register", "pass", "technique", "texture", "in", "out", "inout", "snorm",
                          "unorm", "nointerpolation", "noperspective", "groupshared", "uniform", "dword"})
    renamed = {"mix": "lerp", "fract": "frac", "inversesqrt": "rsqrt"}   # (GLSL mod has no HLSL twin: fmod truncates)
    compare_operators = True

    def type_name(self, t: str) -> str:
        if t in d.VECTORS:
            scalar, n = d.VECTORS[t]
            return f"{scalar}{n}"
        return t

    def global_decl(self, item: d.Global) -> str:
        qualifier = "static const " if item.qualifier == "const" else "static "
        if item.qualifier == "uniform":
            qualifier = "uniform "
        return qualifier + self.declaration(item.decl) + ";"

    def array_ctor(self, expr: d.ArrayCtor) -> str:
        return "{" + ", ".join(self.args(expr)) + "}"

    def constructor(self, type_name: str, args: list[str]) -> str:
        if len(args) == 1:                       # a splat or a conversion: HLSL writes it as a cast
            return f"(({self.type_name(type_name)})({args[0]}))"
        return super().constructor(type_name, args)

    def select(self, if_false: str, if_true: str, cond: str) -> str:
        return f"({cond} ? {if_true} : {if_false})"

    def builtin_name(self, name: str, arg_count: int) -> str:
        return "atan2" if name == "atan" and arg_count == 2 else super().builtin_name(name, arg_count)
