"""fogcore knows nothing of Qt; its numpy core imports no GL either."""
import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def imported_modules(path):
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module


def test_no_qt_anywhere_in_fogcore():
    offenders = [(str(p.relative_to(ROOT)), m) for p in (ROOT / "fogcore").rglob("*.py")
                 for m in imported_modules(p) if m.split(".")[0] in ("PySide6", "PyQt5", "PyQt6", "shiboken6", "app")]
    assert offenders == []


def test_importing_the_core_loads_no_gl_and_no_qt():
    code = ("import sys, fogcore, fogcore.io, fogcore.validation; fogcore.loads("
            "'{\"format\": \"fogdesign\", \"version\": 1, \"terms\": []}');"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('moderngl', 'PySide6', 'OpenGL', 'trimesh')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
