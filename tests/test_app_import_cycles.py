"""No import cycle between the modules of a package, lazy (function-level) imports included:
a lazy import hides a cycle from Python, not from the reader. Static: read from the source.

(Parametrized over packages; fogcore's check is written beside the loader's work.)
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported(source: str, module: str, is_package: bool, known: set[str]) -> set[str]:
    """The modules of ``known`` that ``module``'s source imports, anywhere in it."""
    package = module if is_package else module.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                prefix = ".".join(base + ([node.module] if node.module else []))
            else:
                prefix = node.module
            names = [prefix] + [f"{prefix}.{alias.name}" for alias in node.names]  # from x import submodule
        else:
            continue
        for name in names:
            while name and name not in known:  # a.b.c -> the deepest known module a.b
                name = name.rpartition(".")[0]
            if name and name != module:
                out.add(name)
    return out


def import_graph(package: str) -> dict[str, set[str]]:
    top = ROOT / package
    files = {module_name(p, ROOT): p for p in top.rglob("*.py")}
    known = set(files)
    return {m: imported(p.read_text(encoding="utf-8"), m, p.name == "__init__.py", known) for m, p in files.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


@pytest.mark.parametrize("package", ["app"])
def test_no_import_cycles(package):
    graph = import_graph(package)
    assert len(graph) > 5 and any(graph.values())  # it read the package's modules and their imports
    assert cycles(graph) == []


def test_the_check_sees_a_lazy_cycle():
    sources = {
        "pkg.a": "from .b import B\n",
        "pkg.b": "def f():\n    from .c import C\n",
        "pkg.c": "def g():\n    from pkg import a\n",
        "pkg.d": "import pkg.a\n",
    }
    known = set(sources)
    graph = {m: imported(s, m, False, known) for m, s in sources.items()}
    assert graph["pkg.c"] == {"pkg.a"} and graph["pkg.d"] == {"pkg.a"}
    assert cycles(graph) == [["pkg.a", "pkg.b", "pkg.c"]]
