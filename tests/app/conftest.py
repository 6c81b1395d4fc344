"""pytest-qt fixtures for the editor: an isolated settings and recovery folder, sample designs."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest
from PySide6.QtGui import QSurfaceFormat

import fogcore
from app import environment

# The tests' own settings and recovery folders, whatever the developer's environment names
# (set over any value, given back and removed when the session ends).
_TMP = Path(tempfile.mkdtemp(prefix="fogdesign-app-tests-"))
_FOLDERS = {environment.RECOVERY_DIR: _TMP / "recovery", environment.CONFIG_DIR: _TMP / "config"}
_SAVED = {name: os.environ.get(name) for name in _FOLDERS}
os.environ.update({name: str(path) for name, path in _FOLDERS.items()})

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"

SAMPLE = """{
  "format": "fogdesign", "version": 1, "name": "valley mist",
  "fog_color": [0.82, 0.84, 0.88], "max_distance": 400.0, "sky_distance": null,
  "wind": {"velocity": [1.5, 0.0, 0.3]},
  "terms": [
    {"type": "constant", "weight": 0.004},
    {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.15, "wind": 0.0},
    {"type": "cosine", "weight": 0.003, "direction": [1, 0, 0.2], "wavelength": 60.0, "phase": 0.0},
    {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 40.0,
     "control": [0.8, 0.1, 0.0, 0.4, 0.8], "tiling": "periodic"},
    {"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.0, "d": 0.05, "wind": 0.0}
  ]
}
"""


def pytest_configure(config):
    from app.viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    config.addinivalue_line("markers", "needs_renderer: draws through fogcore.render on the bundled scene")


def pytest_unconfigure(config):
    for name, value in _SAVED.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
    shutil.rmtree(_TMP, ignore_errors=True)


@pytest.fixture(autouse=True)
def _no_egl_context_current():
    """Qt's viewport cannot make its GLX context current on a thread that holds a standalone EGL
    one (an earlier render or export test's): give the thread back first."""
    from fogcore.render.context import release_thread

    release_thread()


@pytest.fixture
def sample_path(tmp_path) -> Path:
    path = tmp_path / "valley.json"
    path.write_text(SAMPLE, encoding="utf-8")
    return path


@pytest.fixture
def sample_design():
    return fogcore.loads(SAMPLE)


@pytest.fixture
def document(sample_design):
    from app.document import Document

    return Document(sample_design)


@pytest.fixture
def view(qtbot):
    """A view state (render settings, camera, time, scene) for panels built without a window."""
    from app.view_state import ViewState

    return ViewState()


@pytest.fixture
def window(qtbot, sample_path, monkeypatch):
    """A main window with the sample design open (no scene)."""
    from app.mainwindow import MainWindow

    w = MainWindow()
    qtbot.addWidget(w)
    w.open_design(sample_path)
    yield w
    # never block on the unsaved-changes prompt at teardown
    w.document.undo_stack.setClean()


@pytest.fixture
def show_active(qtbot):
    """``show_active(window, (w, h))``: the window at that size, shown, exposed and the active one
    (keys and shortcuts go to it)."""
    def show(window, size):
        window.resize(*size)
        # pytest-qt's waitExposed / waitActive are context managers: called alone they wait for nothing
        with qtbot.waitExposed(window):
            window.show()
        with qtbot.waitActive(window):
            window.activateWindow()
        return window.viewport
    return show


@pytest.fixture(autouse=True)
def fresh_window_layout():
    """Each test's window starts at the first-run layout: a window closed by an earlier test
    (resized, say) saved its geometry and docks into the shared test settings; and its exports at
    the design's folder and the default cells, not where an earlier test's export went."""
    from app.mainwindow import settings

    settings().remove("window")
    settings().remove("export")
    yield


@pytest.fixture(autouse=True)
def no_blocking_dialogs(monkeypatch):
    """No test may hang on a modal dialog: unanswered questions discard, errors are recorded."""
    from PySide6.QtWidgets import QMessageBox

    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: QMessageBox.Discard))
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda *a, **k: QMessageBox.Ok))
    yield
