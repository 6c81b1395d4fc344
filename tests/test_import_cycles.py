"""No two modules of a package import each other, directly or round a longer loop.

Read statically (ast), every import counts, those inside functions too (a lazy
import hides a cycle from Python, not from this test). ``import a.b`` and
``from a import b`` (b a module) depend on ``a.b``; ``from a import name`` (name
not a module) depends on ``a`` itself, its ``__init__``. The implicit import of a
parent package by its submodules is not counted: every package would be a loop.
"""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ["fogcore", "app"]


def module_files(package: str) -> dict[str, Path]:
    """``{dotted module name: file}`` of every module of ``package``."""
    out = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports_of(name: str, path: Path, modules) -> set[str]:
    """The modules of ``modules`` that module ``name`` (file ``path``) imports, anywhere in its code."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text("utf-8"), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(base + ([node.module] if node.module else []))
            else:
                base = node.module
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base
                       for alias in node.names]
        else:
            continue
        for target in targets:
            while target and target not in modules:  # import a.b.c where only a.b is ours: a.b
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def find_cycle(graph: dict[str, set[str]]):
    """One cycle of ``graph`` as a list of modules (first repeated last), or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                cycle = visit(nxt)
                if cycle:
                    return cycle
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def import_graph(package: str) -> dict[str, set[str]]:
    modules = module_files(package)
    return {name: imports_of(name, path, modules) for name, path in modules.items()}


@pytest.mark.parametrize("package", PACKAGES)
def test_no_import_cycle(package):
    graph = import_graph(package)
    assert len(graph) > 5
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_reader_sees_lazy_and_relative_imports():
    graph = import_graph("fogcore")
    assert "fogcore.integrals" in graph["fogcore.design"]          # `from . import integrals` inside methods
    assert "fogcore.bernstein" in graph["fogcore.integrals.polynomial"]  # `from .. import bernstein`
    assert "fogcore.families" in graph["fogcore.io"]               # `from .families import FAMILIES` (__init__)
    app = import_graph("app")
    assert {"app.cosine_editor", "app.poly_editor", "app.term_editor"} <= app["app.inspector"]
    assert "app.term_editor" in app["app.cosine_editor"]           # the editors' base, not the inspector
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
