"""WGSL (WebGPU, Bevy) from the tree of :mod:`.dialect`.

WGSL differs most: ``var name: type`` declarations, ``fn`` headers, immutable parameters (a
parameter the body assigns is copied into a ``var`` first), no overloading (overloads get their
parameter types appended to the name), no ternary (``select``, which like llvmpipe evaluates both
sides), ``array<T, N>(...)``, explicit ``f32(i)`` conversions, and parentheses around mixed
``&&`` / ``||``.
"""
from __future__ import annotations

from . import dialect as d
from .emit_base import Emitter

_SCALAR = {"float": "f32", "int": "i32", "bool": "bool"}


class WgslEmitter(Emitter):
    reserved = frozenset({"mod", "smooth", "filter", "target", "type", "self", "set", "get", "match", "move",
                          "ref", "use", "where", "with", "yield", "static", "common", "meta", "module",
                          "sample", "layout", "fn", "let", "var", "loop", "override", "enable", "ptr",
                          "array", "struct", "alias", "const", "final", "impl", "mut", "of", "pass", "priv",
                          "pub", "do", "from", "new", "null", "this", "union", "active", "precise",
                          "shared", "patch", "partition", "resource", "unless", "auto", "async", "await",
                          "macro", "package", "attribute", "export", "import", "demote", "signed", "unsigned"})
    renamed = {"inversesqrt": "inverseSqrt"}
    compare_operators = True

    def type_name(self, t: str) -> str:
        if t in d.VECTORS:
            scalar, n = d.VECTORS[t]
            return f"vec{n}<{_SCALAR[scalar]}>"
        return _SCALAR.get(t, t)

    def declared_type(self, decl: d.Decl) -> str:
        base = self.type_name(decl.type)
        return f"array<{base}, {decl.size}>" if decl.size is not None else base

    def struct(self, item: d.Struct) -> str:
        members = "".join(f"    {self.ident(m.name)}: {self.declared_type(m)},\n" for m in item.members)
        return f"struct {item.name} {{\n{members}}};"

    def global_decl(self, item: d.Global) -> str:
        keyword = "const" if item.qualifier == "const" else "var<private>"
        return self.declaration(item.decl, keyword=keyword) + ";"

    def declaration(self, decl: d.Decl, local: bool = False, keyword: str = "var") -> str:
        text = f"{keyword} {self.ident(decl.name)}: {self.declared_type(decl)}"
        if decl.init is not None:
            text += f" = {self.expr(decl.init)}"
        return text

    def function_name(self, name: str, param_types) -> str:
        if len(self.module_scope.functions.get(name, ())) > 1:
            return name + "_" + "_".join(param_types)
        return name

    def function_header(self, fn: d.Function) -> str:
        assigned = self._assigned(fn)
        params = ", ".join(f"{self.ident(n)}{'_in' if n in assigned else ''}: {self.type_name(t)}"
                           for t, n in fn.params)
        ret = "" if fn.ret == "void" else f" -> {self.type_name(fn.ret)}"
        return f"fn {self.function_name(fn.name, [t for t, _ in fn.params])}({params}){ret}"

    def function_prologue(self, fn: d.Function) -> list[str]:
        assigned = self._assigned(fn)
        return [f"var {self.ident(n)} = {self.ident(n)}_in;" for _, n in fn.params if n in assigned]

    @staticmethod
    def _assigned(fn: d.Function) -> set[str]:
        names = set()
        for node in d.walk(fn.body):
            if isinstance(node, d.Assign):
                target = node.target
                while isinstance(target, (d.Member, d.Index)):
                    target = target.base
                names.add(target.id)
        return names & {n for _, n in fn.params}

    def for_header(self, stmt: d.For) -> str:
        return f"for ({self.declaration(stmt.init)}; {self.expr(stmt.cond)}; {self.assign_text(stmt.step)})"

    def assign_text(self, stmt: d.Assign) -> str:
        if stmt.op in ("+=", "-=") and isinstance(stmt.value, d.Num) and stmt.value.text == "1" \
                and self.type_of(stmt.target) == "int":
            return f"{self.expr(stmt.target)}{'++' if stmt.op == '+=' else '--'}"
        return super().assign_text(stmt)

    def array_ctor(self, expr: d.ArrayCtor) -> str:
        return f"array<{self.type_name(expr.type)}, {expr.size}>({', '.join(self.args(expr))})"

    def ternary(self, expr: d.Ternary) -> str:
        return f"select({self.expr(expr.other)}, {self.expr(expr.then)}, {self.expr(expr.cond)})"

    def expr(self, e, context: int = -1) -> str:
        if isinstance(e, d.Binary) and e.op in ("&&", "||", "==", "!=", "<", ">", "<=", ">="):
            # WGSL refuses a && b || c and a < b == c without parentheses: bracket every such operand
            left = self.expr(e.left, 99 if _is_logic(e.left) else 5)
            right = self.expr(e.right, 99 if _is_logic(e.right) else 5)
            text = f"{left} {e.op} {right}"
            return f"({text})" if context > 0 else text
        return super().expr(e, context)

    def select(self, if_false: str, if_true: str, cond: str) -> str:
        return f"select({if_false}, {if_true}, {cond})"

    def builtin_name(self, name: str, arg_count: int) -> str:
        return "atan2" if name == "atan" and arg_count == 2 else super().builtin_name(name, arg_count)


def _is_logic(e) -> bool:
    return isinstance(e, d.Binary) and e.op in ("&&", "||", "==", "!=", "<", ">", "<=", ">=")
