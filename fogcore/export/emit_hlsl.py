"""HLSL (shader model 5 and later; Unity, Unreal, and glslang's HLSL front end) from :mod:`.dialect`.

Differences from GLSL handled here: ``floatN`` / ``boolN`` types, ``static const`` globals with
brace initialisers, one-argument constructors as casts (HLSL has no ``float3(x)`` splat), and the
built-ins ``lerp`` / ``atan2`` / ``frac`` / ``rsqrt``; ``mix`` with a boolean selector and the
component-wise comparisons become HLSL's per-component ``?:`` and operators.
"""
from __future__ import annotations

from . import dialect as d
from .emit_base import Emitter

_RENAMED = {"mix": "lerp", "fract": "frac", "inversesqrt": "rsqrt", "mod": "fmod"}
_COMPARE = {"notEqual": "!=", "equal": "==", "lessThan": "<", "lessThanEqual": "<=",
            "greaterThan": ">", "greaterThanEqual": ">="}


class HlslEmitter(Emitter):
    reserved = frozenset({"line", "point", "triangle", "lineadj", "triangleadj", "linear", "centroid",
                          "sample", "precise", "shared", "static", "vector", "matrix", "string", "half",
                          "register", "pass", "technique", "texture", "in", "out", "inout", "snorm",
                          "unorm", "nointerpolation", "noperspective", "groupshared", "uniform", "dword"})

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

    def call(self, expr: d.Call) -> str:
        args = self.args(expr)
        if expr.fn in d.TYPES and len(args) == 1:
            return f"(({self.type_name(expr.fn)})({args[0]}))"
        if expr.fn in d.TYPES:
            return f"{self.type_name(expr.fn)}({', '.join(args)})"
        if expr.fn in _COMPARE:
            return f"({args[0]} {_COMPARE[expr.fn]} {args[1]})"
        if expr.fn == "mix" and d.components(self.type_of(expr.args[2]))[0] == "bool":
            return f"({args[2]} ? {args[1]} : {args[0]})"
        if expr.fn == "atan" and len(args) == 2:
            return f"atan2({args[0]}, {args[1]})"
        name = _RENAMED.get(expr.fn, self.call_name(expr))
        return f"{name}({', '.join(args)})"
