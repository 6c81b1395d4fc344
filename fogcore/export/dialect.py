"""The shader code of an export as a syntax tree: a parser of the GLSL subset fogcore writes.

fogcore's shader code (the family templates of :mod:`fogcore.shader.glsl` and the export's own
functions) is written in a small, regular subset of GLSL 3.30: typed declarations, functions
(overloads allowed), ``if`` / ``for`` / ``return`` / ``break``, the usual operators and the
ternary, constructors, swizzles, arrays and structs. :func:`parse` turns such code into a tree
of the plain dataclasses below; each language's emitter (``fogcore.export.emit_*``) prints that
tree, so one description of the maths becomes GLSL, HLSL, WGSL or Godot code without a second
hand-written copy. :func:`infer` gives an expression's type (what WGSL needs to pick an
overload or to turn ``mix(a, b, bvec)`` into ``select``).

Comments on lines of their own are kept (before the statement or function that follows); a comment
that ends a line of code is dropped. Anything outside the subset raises :class:`DialectError` naming the line, so a template that
grows a new construct fails loudly in the export tests, not silently in a user's renderer.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

__all__ = ["DialectError", "parse", "infer", "Program", "Function", "Global", "Struct"]


class DialectError(ValueError):
    """Shader code outside the subset the emitters understand."""


# --------------------------------------------------------------------------- tree


@dataclass
class Num:
    text: str

    @property
    def is_float(self) -> bool:
        return any(c in self.text for c in ".eE")


@dataclass
class Name:
    id: str


@dataclass
class Call:
    fn: str
    args: list


@dataclass
class ArrayCtor:
    type: str
    size: int
    args: list


@dataclass
class Index:
    base: object
    index: object


@dataclass
class Member:
    base: object
    name: str


@dataclass
class Unary:
    op: str
    operand: object


@dataclass
class Binary:
    op: str
    left: object
    right: object


@dataclass
class Ternary:
    cond: object
    then: object
    other: object


@dataclass
class Decl:
    """``type name[size] = init;`` (one declarator; ``a, b;`` lists are split)."""

    type: str
    name: str
    size: int | None = None
    init: object = None
    const: bool = False


@dataclass
class Assign:
    target: object
    op: str          # "=", "+=", "-=", "*=", "/="
    value: object


@dataclass
class ExprStmt:
    expr: object


@dataclass
class If:
    cond: object
    then: list
    other: list | None = None


@dataclass
class For:
    init: Decl
    cond: object
    step: Assign
    body: list


@dataclass
class Return:
    value: object = None


@dataclass
class Break:
    pass


@dataclass
class Comment:
    text: str


@dataclass
class Function:
    ret: str
    name: str
    params: list          # [(type, name)]
    body: list


@dataclass
class Global:
    """A module-scope ``const`` / ``uniform`` / plain variable."""

    qualifier: str        # "const", "uniform" or ""
    decl: Decl


@dataclass
class Struct:
    name: str
    members: list         # [Decl]


@dataclass
class Program:
    items: list = field(default_factory=list)      # Function | Global | Struct | Comment

    def functions(self) -> list[Function]:
        return [item for item in self.items if isinstance(item, Function)]


# --------------------------------------------------------------------------- types

SCALARS = ("float", "int", "bool")
VECTORS = {f"{p}vec{n}": (s, n) for p, s in (("", "float"), ("i", "int"), ("b", "bool")) for n in (2, 3, 4)}
TYPES = set(SCALARS) | set(VECTORS) | {"void"}


def vector_type(scalar: str, n: int) -> str:
    if n == 1:
        return scalar
    return {"float": "", "int": "i", "bool": "b"}[scalar] + f"vec{n}"


def components(type_name: str) -> tuple[str, int]:
    """(scalar type, component count) of a scalar or vector type."""
    if type_name in SCALARS:
        return type_name, 1
    if type_name in VECTORS:
        return VECTORS[type_name]
    raise DialectError(f"not a scalar or vector type: {type_name}")


# --------------------------------------------------------------------------- tokens

_TOKEN = re.compile(r"""
    (?P<comment>//[^\n]*)
  | (?P<space>\s+)
  | (?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)
  | (?P<id>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\+\+|--|\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||[-+*/<>=!?:;,.(){}\[\]%])
""", re.VERBOSE)


@dataclass
class _Tok:
    kind: str
    text: str
    line: int


def _tokens(source: str) -> list[_Tok]:
    out, pos, line = [], 0, 1
    while pos < len(source):
        match = _TOKEN.match(source, pos)
        if match is None:
            raise DialectError(f"line {line}: unexpected character {source[pos]!r}")
        kind, text = match.lastgroup, match.group()
        if kind == "comment":
            # a comment ending a line of code is dropped: a tree has no place for it beside its line
            if not out or out[-1].kind == "comment" or out[-1].line != line:
                out.append(_Tok("comment", text[2:].rstrip(), line))
        elif kind != "space":
            out.append(_Tok(kind, text, line))
        line += text.count("\n")
        pos = match.end()
    out.append(_Tok("end", "", line))
    return out


# --------------------------------------------------------------------------- parser

_BINARY = [("||",), ("&&",), ("==", "!="), ("<", ">", "<=", ">="), ("+", "-"), ("*", "/", "%")]


class _Parser:
    def __init__(self, source: str):
        self.toks = _tokens(source)
        self.i = 0
        self.struct_names: set[str] = set()

    # ---- helpers
    def peek(self, k: int = 0) -> _Tok:
        j, seen = self.i, -1
        while True:
            if self.toks[j].kind != "comment":
                seen += 1
                if seen == k:
                    return self.toks[j]
            j += 1

    def skip_comments(self) -> list[Comment]:
        found = []
        while self.toks[self.i].kind == "comment":
            found.append(Comment(self.toks[self.i].text))
            self.i += 1
        return found

    def next(self) -> _Tok:
        self.skip_comments()
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def expect(self, text: str) -> _Tok:
        tok = self.next()
        if tok.text != text:
            raise DialectError(f"line {tok.line}: expected {text!r}, found {tok.text!r}")
        return tok

    def accept(self, text: str) -> bool:
        if self.peek().text == text:
            self.next()
            return True
        return False

    def is_type(self, text: str) -> bool:
        return text in TYPES or text in self.struct_names

    # ---- top level
    def program(self) -> Program:
        prog = Program()
        while True:
            prog.items.extend(self.skip_comments())
            tok = self.peek()
            if tok.kind == "end":
                return prog
            if tok.text == "struct":
                prog.items.append(self.struct())
                continue
            qualifier = ""
            if tok.text in ("const", "uniform"):
                qualifier = self.next().text
            type_name = self.type_name()
            name = self.next()
            if name.kind != "id":
                raise DialectError(f"line {name.line}: expected a name after {type_name}")
            if self.peek().text == "(":
                if qualifier:
                    raise DialectError(f"line {name.line}: {qualifier} function")
                prog.items.append(self.function(type_name, name.text))
            else:
                for decl in self.declarators(type_name, name.text, const=qualifier == "const"):
                    prog.items.append(Global(qualifier, decl))

    def struct(self) -> Struct:
        self.expect("struct")
        name = self.next().text
        self.struct_names.add(name)
        self.expect("{")
        members = []
        while not self.accept("}"):
            type_name = self.type_name()
            members.extend(self.declarators(type_name, self.next().text))
        self.expect(";")
        return Struct(name, members)

    def type_name(self) -> str:
        tok = self.next()
        if not self.is_type(tok.text):
            raise DialectError(f"line {tok.line}: expected a type, found {tok.text!r}")
        return tok.text

    def function(self, ret: str, name: str) -> Function:
        self.expect("(")
        params = []
        while not self.accept(")"):
            if params:
                self.expect(",")
            params.append((self.type_name(), self.next().text))
        return Function(ret, name, params, self.block())

    def declarators(self, type_name: str, first: str, const: bool = False) -> list[Decl]:
        decls, name = [], first
        while True:
            size = None
            if self.accept("["):
                size = int(self.next().text)
                self.expect("]")
            init = self.expression() if self.accept("=") else None
            decls.append(Decl(type_name, name, size, init, const))
            if self.accept(";"):
                return decls
            self.expect(",")
            name = self.next().text

    # ---- statements
    def block(self) -> list:
        self.expect("{")
        body = []
        while True:
            body.extend(self.skip_comments())
            if self.accept("}"):
                return body
            stmt = self.statement()
            body.extend(stmt if isinstance(stmt, list) else [stmt])

    def body(self) -> list:
        if self.peek().text == "{":
            return self.block()
        stmt = self.statement()
        return stmt if isinstance(stmt, list) else [stmt]

    def statement(self):
        tok = self.peek()
        if tok.text == "if":
            self.next()
            self.expect("(")
            cond = self.expression()
            self.expect(")")
            then = self.body()
            other = self.body() if self.accept("else") else None
            return If(cond, then, other)
        if tok.text == "for":
            self.next()
            self.expect("(")
            type_name = self.type_name()
            init = self.declarators(type_name, self.next().text)
            cond = self.expression()
            self.expect(";")
            step = self.step()
            self.expect(")")
            return For(init[0], cond, step, self.body())
        if tok.text == "return":
            self.next()
            value = None if self.peek().text == ";" else self.expression()
            self.expect(";")
            return Return(value)
        if tok.text == "break":
            self.next()
            self.expect(";")
            return Break()
        if tok.text == "{":
            raise DialectError(f"line {tok.line}: bare blocks are outside the subset")
        const = self.accept("const")
        if self.is_type(tok.text if not const else self.peek().text) and self.peek(1).kind == "id":
            type_name = self.type_name()
            decls = self.declarators(type_name, self.next().text, const)
            return decls[0] if len(decls) == 1 else decls
        stmt = self.simple()
        self.expect(";")
        return stmt

    def step(self):
        if self.peek().text in ("++", "--"):
            op = self.next().text
            return Assign(self.postfix(), "+=" if op == "++" else "-=", Num("1"))
        return self.simple()

    def simple(self):
        target = self.expression()
        tok = self.peek()
        if tok.text in ("=", "+=", "-=", "*=", "/="):
            self.next()
            return Assign(target, tok.text, self.expression())
        if tok.text in ("++", "--"):
            self.next()
            return Assign(target, "+=" if tok.text == "++" else "-=", Num("1"))
        return ExprStmt(target)

    # ---- expressions
    def expression(self):
        cond = self.binary(0)
        if self.accept("?"):
            then = self.expression()
            self.expect(":")
            return Ternary(cond, then, self.expression())
        return cond

    def binary(self, level: int):
        if level == len(_BINARY):
            return self.unary()
        left = self.binary(level + 1)
        while self.peek().text in _BINARY[level]:
            op = self.next().text
            left = Binary(op, left, self.binary(level + 1))
        return left

    def unary(self):
        if self.peek().text in ("-", "!", "+"):
            op = self.next().text
            operand = self.unary()
            return operand if op == "+" else Unary(op, operand)
        return self.postfix()

    def postfix(self):
        expr = self.primary()
        while True:
            if self.accept("."):
                expr = Member(expr, self.next().text)
            elif self.accept("["):
                expr = Index(expr, self.expression())
                self.expect("]")
            else:
                return expr

    def arguments(self) -> list:
        self.expect("(")
        args = []
        while not self.accept(")"):
            if args:
                self.expect(",")
            args.append(self.expression())
        return args

    def primary(self):
        tok = self.next()
        if tok.kind == "num":
            return Num(tok.text)
        if tok.text == "(":
            expr = self.expression()
            self.expect(")")
            return expr
        if tok.kind == "id":
            if self.is_type(tok.text) and self.peek().text == "[":
                self.expect("[")
                size = int(self.next().text)
                self.expect("]")
                return ArrayCtor(tok.text, size, self.arguments())
            if self.peek().text == "(":
                return Call(tok.text, self.arguments())
            if tok.text in ("true", "false"):
                return Name(tok.text)
            return Name(tok.text)
        raise DialectError(f"line {tok.line}: unexpected {tok.text!r}")


def parse(source: str) -> Program:
    """The tree of ``source`` (GLSL subset); :class:`DialectError` naming the line otherwise."""
    return _Parser(source).program()


# --------------------------------------------------------------------------- types of expressions

_FLOAT_RESULT = {"dot", "length", "distance"}
_BOOL_RESULT = {"all", "any"}
_COMPARE = {"notEqual", "equal", "lessThan", "lessThanEqual", "greaterThan", "greaterThanEqual"}


@dataclass
class Scope:
    """What :func:`infer` needs: variable types, struct members, function signatures."""

    variables: dict                      # name -> (type, array size or None)
    structs: dict                        # struct name -> {member: (type, size)}
    functions: dict                      # name -> [(param types tuple, return type)]

    def child(self) -> "Scope":
        return replace(self, variables=dict(self.variables))


def scope_of(program: Program) -> Scope:
    """The module scope of ``program``: its globals, structs and functions."""
    scope = Scope({"true": ("bool", None), "false": ("bool", None)}, {}, {})
    for item in program.items:
        if isinstance(item, Global):
            scope.variables[item.decl.name] = (item.decl.type, item.decl.size)
        elif isinstance(item, Struct):
            scope.structs[item.name] = {m.name: (m.type, m.size) for m in item.members}
        elif isinstance(item, Function):
            scope.functions.setdefault(item.name, []).append((tuple(t for t, _ in item.params), item.ret))
    return scope


def resolve_overload(scope: Scope, name: str, arg_types: list[str]):
    """(index, return type) of the overload of ``name`` taking ``arg_types``."""
    candidates = scope.functions[name]
    for index, (params, ret) in enumerate(candidates):
        if list(params) == list(arg_types):
            return index, ret
    if len(candidates) == 1:
        return 0, candidates[0][1]
    raise DialectError(f"no overload of {name} takes ({', '.join(arg_types)})")


def infer(expr, scope: Scope) -> str:
    """The type name of ``expr`` (arrays: their element type when indexed)."""
    if isinstance(expr, Num):
        return "float" if expr.is_float else "int"
    if isinstance(expr, Name):
        if expr.id not in scope.variables:
            raise DialectError(f"unknown name {expr.id}")
        return scope.variables[expr.id][0]
    if isinstance(expr, ArrayCtor):
        return expr.type
    if isinstance(expr, Index):
        base = _base_info(expr.base, scope)
        if base[1] is not None:
            return base[0]
        return components(base[0])[0]
    if isinstance(expr, Member):
        base_type = infer(expr.base, scope)
        if base_type in scope.structs:
            return scope.structs[base_type][expr.name][0]
        scalar, _ = components(base_type)
        return vector_type(scalar, len(expr.name))
    if isinstance(expr, Unary):
        return infer(expr.operand, scope)
    if isinstance(expr, Binary):
        if expr.op in ("==", "!=", "<", ">", "<=", ">=", "&&", "||"):
            return "bool"
        left, right = infer(expr.left, scope), infer(expr.right, scope)
        return left if components(left)[1] >= components(right)[1] else right
    if isinstance(expr, Ternary):
        return infer(expr.then, scope)
    if isinstance(expr, Call):
        if expr.fn in TYPES or expr.fn in scope.structs:
            return expr.fn
        if expr.fn in scope.functions:
            return resolve_overload(scope, expr.fn, [infer(a, scope) for a in expr.args])[1]
        if expr.fn in _FLOAT_RESULT:
            return "float"
        if expr.fn in _BOOL_RESULT:
            return "bool"
        if expr.fn == "cross":
            return "vec3"
        types = [infer(a, scope) for a in expr.args]
        if expr.fn in _COMPARE:
            return vector_type("bool", components(types[0])[1])
        return max(types, key=lambda t: components(t)[1])
    raise DialectError(f"cannot type {expr!r}")


def _base_info(expr, scope: Scope):
    """(type, array size) of an indexed expression's base."""
    if isinstance(expr, Name):
        return scope.variables[expr.id]
    if isinstance(expr, Member):
        base_type = infer(expr.base, scope)
        if base_type in scope.structs:
            return scope.structs[base_type][expr.name]
    return infer(expr, scope), None


def walk(node):
    """Every node under ``node`` (statements, lists and expressions), depth first."""
    yield node
    if isinstance(node, list):
        for child in node:
            yield from walk(child)
        return
    if hasattr(node, "__dataclass_fields__"):
        for name in node.__dataclass_fields__:
            value = getattr(node, name)
            if isinstance(value, (list, tuple)) and not (name == "params"):
                for child in value:
                    yield from walk(child)
            elif hasattr(value, "__dataclass_fields__"):
                yield from walk(value)
