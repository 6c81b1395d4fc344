"""Fixtures every test folder may use."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from types import SimpleNamespace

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


@pytest.fixture
def flat_ground(tmp_path):
    """A scene that is one flat plane, the first scene a user makes: ``plane.obj``, a 100 x 100 quad at y = 0
    (its bounds 0 high), and two designs over it: ``haze.json``, a height fog (fills space, no extent of its
    own) and ``puff.json``, a gaussian (sigma 3) centred 5 above the ground. Paths in a namespace."""
    folder = tmp_path / "ground"
    folder.mkdir()
    (folder / "plane.obj").write_text("v -50 0 -50\nv 50 0 -50\nv 50 0 50\nv -50 0 50\nf 1 2 3\nf 1 3 4\n")
    designs = {"haze": {"type": "height", "weight": 0.05, "base": 0.0, "falloff": 0.2},
               "puff": {"type": "gaussian", "weight": 0.4, "center": [0.0, 5.0, 0.0], "sigma": 3.0}}
    for name, term in designs.items():
        (folder / f"{name}.json").write_text(json.dumps({"format": "fogdesign", "version": 1, "name": name,
                                                         "terms": [term]}))
    return SimpleNamespace(scene=folder / "plane.obj", haze=folder / "haze.json", puff=folder / "puff.json")

