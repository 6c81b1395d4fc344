"""Fixtures every test folder may use."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def editor_windows():
    """benchmarks/editor_windows.py as a module: ``GLObjects`` (counts the GL objects made through a
    moderngl context until their release), ``open_and_close`` and ``report``."""
    spec = importlib.util.spec_from_file_location("editor_windows", ROOT / "benchmarks" / "editor_windows.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
