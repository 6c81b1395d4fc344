"""What every shader-language emitter shares: walking the tree of :mod:`.dialect` and printing it.

An emitter subclasses :class:`Emitter` and overrides the hooks where its language differs from
GLSL: type names, declarations, function headers, constructors, built-in calls, the ternary.
Scopes are tracked while printing so that a hook can ask the type of any expression
(:meth:`Emitter.type_of`).
"""
from __future__ import annotations

from . import dialect as d

_PRECEDENCE = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4, "<=": 4, ">=": 4,
               "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY = 7
_TERNARY = 0

#: GLSL's component-wise comparison functions, as the operators HLSL and WGSL write them with
COMPARE = {"notEqual": "!=", "equal": "==", "lessThan": "<", "lessThanEqual": "<=",
           "greaterThan": ">", "greaterThanEqual": ">="}


class Emitter:
    """Prints a :class:`~.dialect.Program` as GLSL; subclasses print other languages."""

    #: identifiers the language reserves; a name in the code that is one of them gets a trailing "_"
    reserved: frozenset = frozenset()
    indent_unit = "    "
    #: built-in function name -> this language's name for it
    renamed: dict = {}
    #: print notEqual(a, b) and the other component-wise comparisons as operators (a != b)
    compare_operators = False

    def __init__(self, program: d.Program):
        self.program = program
        self.module_scope = d.scope_of(program)
        self.scope = self.module_scope

    # ----------------------------------------------------------------- entry
    def emit(self) -> str:
        out = []
        for item in self.program.items:
            if isinstance(item, d.Comment):
                out.append(f"//{item.text}" if item.text.startswith(" ") or not item.text else f"// {item.text}")
            elif isinstance(item, d.Function):
                out.append(self.function(item))
            elif isinstance(item, d.Global):
                out.append(self.global_decl(item))
            elif isinstance(item, d.Struct):
                out.append(self.struct(item))
        return "\n".join(out) + "\n"

    def type_of(self, expr) -> str:
        return d.infer(expr, self.scope)

    def ident(self, name: str) -> str:
        return name + "_" if name in self.reserved else name

    # ----------------------------------------------------------------- language hooks (GLSL here)
    def type_name(self, t: str) -> str:
        return t

    def struct(self, item: d.Struct) -> str:
        members = "".join(f"    {self.declaration(m)};\n" for m in item.members)
        return f"struct {item.name} {{\n{members}}};"

    def global_decl(self, item: d.Global) -> str:
        prefix = f"{item.qualifier} " if item.qualifier else ""
        return prefix + self.declaration(item.decl) + ";"

    def declaration(self, decl: d.Decl, local: bool = False) -> str:
        """``type name[size] = init`` without the semicolon."""
        text = f"{self.type_name(decl.type)} {self.ident(decl.name)}"
        if decl.size is not None:
            text += f"[{decl.size}]"
        if decl.init is not None:
            text += f" = {self.expr(decl.init)}"
        return ("const " if decl.const and local else "") + text

    def function_header(self, fn: d.Function) -> str:
        params = ", ".join(f"{self.type_name(t)} {self.ident(n)}" for t, n in fn.params)
        return f"{self.type_name(fn.ret)} {self.function_name(fn.name, [t for t, _ in fn.params])}({params})"

    def function_prologue(self, fn: d.Function) -> list[str]:
        """Statements printed first in the body (WGSL copies parameters the body assigns)."""
        return []

    def function_name(self, name: str, param_types) -> str:
        return name

    def for_header(self, stmt: d.For) -> str:
        init = self.declaration(stmt.init, local=True)
        return f"for ({init}; {self.expr(stmt.cond)}; {self.assign_text(stmt.step)})"

    def call(self, expr: d.Call) -> str:
        args = self.args(expr)
        if expr.fn in d.TYPES or expr.fn in self.module_scope.structs:
            return self.constructor(expr.fn, args)
        if self.compare_operators and expr.fn in COMPARE:
            return f"({args[0]} {COMPARE[expr.fn]} {args[1]})"
        if expr.fn == "mix" and d.components(self.type_of(expr.args[2]))[0] == "bool":
            return self.select(args[0], args[1], args[2])
        if expr.fn in self.module_scope.functions:
            name = self.function_name(expr.fn, [self.type_of(a) for a in expr.args])
        else:
            name = self.builtin_name(expr.fn, len(args))
        return f"{name}({', '.join(args)})"

    def constructor(self, type_name: str, args: list[str]) -> str:
        return f"{self.type_name(type_name)}({', '.join(args)})"

    def select(self, if_false: str, if_true: str, cond: str) -> str:
        """Component-wise choice by a boolean vector (GLSL: ``mix`` with a ``bvec``)."""
        return f"mix({if_false}, {if_true}, {cond})"

    def builtin_name(self, name: str, arg_count: int) -> str:
        return self.renamed.get(name, name)

    def array_ctor(self, expr: d.ArrayCtor) -> str:
        args = ", ".join(self.expr(a) for a in expr.args)
        return f"{self.type_name(expr.type)}[{expr.size}]({args})"

    def ternary(self, expr: d.Ternary) -> str:
        return (f"{self.expr(expr.cond, _TERNARY + 1)} ? {self.expr(expr.then, _TERNARY + 1)} : "
                f"{self.expr(expr.other, _TERNARY)}")

    def number(self, expr: d.Num) -> str:
        return expr.text

    # ----------------------------------------------------------------- statements
    def function(self, fn: d.Function) -> str:
        outer = self.scope
        self.scope = self.module_scope.child()
        for t, n in fn.params:
            self.scope.variables[n] = (t, None)
        lines = [self.function_header(fn) + " {"]
        lines += [self.indent_unit + line for line in self.function_prologue(fn)]
        lines += self.statements(fn.body, 1)
        lines.append("}")
        self.scope = outer
        return "\n".join(lines) + "\n"

    def statements(self, body: list, depth: int) -> list[str]:
        lines = []
        pad = self.indent_unit * depth
        for stmt in body:
            if isinstance(stmt, d.Comment):
                lines.append(f"{pad}//{stmt.text}" if stmt.text.startswith(" ") else f"{pad}// {stmt.text}")
            elif isinstance(stmt, d.Decl):
                lines.append(pad + self.declaration(stmt, local=True) + ";")
                self.scope.variables[stmt.name] = (stmt.type, stmt.size)
            elif isinstance(stmt, d.Assign):
                lines.append(pad + self.assign_text(stmt) + ";")
            elif isinstance(stmt, d.ExprStmt):
                lines.append(pad + self.expr(stmt.expr) + ";")
            elif isinstance(stmt, d.Return):
                lines.append(pad + ("return;" if stmt.value is None else f"return {self.expr(stmt.value)};"))
            elif isinstance(stmt, d.Break):
                lines.append(pad + "break;")
            elif isinstance(stmt, d.If):
                lines.append(f"{pad}if ({self.expr(stmt.cond)}) {{")
                lines += self.block(stmt.then, depth + 1)
                if stmt.other:
                    lines.append(f"{pad}}} else {{")
                    lines += self.block(stmt.other, depth + 1)
                lines.append(pad + "}")
            elif isinstance(stmt, d.For):
                outer = self.scope
                self.scope = self.scope.child()
                self.scope.variables[stmt.init.name] = (stmt.init.type, None)
                lines.append(f"{pad}{self.for_header(stmt)} {{")
                lines += self.statements(stmt.body, depth + 1)
                lines.append(pad + "}")
                self.scope = outer
            else:
                raise d.DialectError(f"cannot print statement {stmt!r}")
        return lines

    def block(self, body: list, depth: int) -> list[str]:
        outer = self.scope
        self.scope = self.scope.child()
        lines = self.statements(body, depth)
        self.scope = outer
        return lines

    def assign_text(self, stmt: d.Assign) -> str:
        return f"{self.expr(stmt.target)} {stmt.op} {self.expr(stmt.value)}"

    # ----------------------------------------------------------------- expressions
    def expr(self, e, context: int = -1) -> str:
        """``e`` printed, parenthesised when its precedence is below ``context``."""
        if isinstance(e, d.Num):
            return self.number(e)
        if isinstance(e, d.Name):
            return self.ident(e.id)
        if isinstance(e, d.Call):
            return self.call(e)
        if isinstance(e, d.ArrayCtor):
            return self.array_ctor(e)
        if isinstance(e, d.Index):
            return f"{self.expr(e.base, 99)}[{self.expr(e.index)}]"
        if isinstance(e, d.Member):
            return f"{self.expr(e.base, 99)}.{e.name}"
        if isinstance(e, d.Unary):
            text = f"{e.op}{self.expr(e.operand, _UNARY)}"
            return f"({text})" if context > _UNARY else text
        if isinstance(e, d.Binary):
            p = _PRECEDENCE[e.op]
            text = f"{self.expr(e.left, p)} {e.op} {self.expr(e.right, p + 1)}"
            return f"({text})" if context > p else text
        if isinstance(e, d.Ternary):
            text = self.ternary(e)
            return f"({text})" if context > _TERNARY else text
        raise d.DialectError(f"cannot print expression {e!r}")

    def args(self, expr: d.Call) -> list[str]:
        return [self.expr(a) for a in expr.args]
