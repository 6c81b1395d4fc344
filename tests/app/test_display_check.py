"""``fogdesign edit`` without a usable display or OpenGL: one line saying so and what to do, exit 1.

Run as a user would, in a subprocess: with no DISPLAY; with a DISPLAY where no X server answers; and on
the test session's X server (Xvfb) with OpenGL made unusable in two honest ways: Qt's xcb plugin without
a GL integration (QT_XCB_GL_INTEGRATION=none: neither GLX nor EGL) and Mesa told to offer only
OpenGL 2.1 (MESA_GL_VERSION_OVERRIDE, as an old driver does).
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from app import display_check

ROOT = display_check.__file__.rsplit("/app/", 1)[0]


def edit(**env_changes):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    env.update({k: v for k, v in env_changes.items() if v is not None})
    env["PYTHONPATH"] = ROOT
    return subprocess.run([sys.executable, "-m", "fogcore.cli", "edit"], capture_output=True, text=True,
                          env=env, timeout=120, cwd=ROOT)


def one_line(result) -> str:
    assert result.returncode == 1, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert lines[0].startswith("fogdesign edit: cannot open the editor's window: ")
    assert "fogdesign render / animate / export" in lines[0]
    return lines[0]


def test_no_display_says_so_and_what_to_do():
    line = one_line(edit())
    assert "no display (DISPLAY and WAYLAND_DISPLAY are not set)" in line
    assert "run it on a desktop" in line and "xvfb-run" in line


def test_a_display_where_no_x_server_answers():
    line = one_line(edit(DISPLAY=":4711"))
    assert "cannot connect to the X display ':4711'" in line


@pytest.mark.parametrize("env, found", [
    ({"QT_XCB_GL_INTEGRATION": "none"}, ["offers no OpenGL (Qt could not create a context: QXcbIntegration"]),
    ({"MESA_GL_VERSION_OVERRIDE": "2.1"}, ["found OpenGL 2.1 Mesa", "the viewport needs OpenGL 3.3 core"]),
])
def test_a_display_without_working_opengl_names_what_was_found(env, found):
    assert os.environ.get("DISPLAY"), "the app tests run under xvfb-run"
    line = one_line(edit(DISPLAY=os.environ["DISPLAY"], **env))
    assert all(text in line for text in found) and "give the display an OpenGL 3.3 driver" in line


def test_the_test_display_is_usable():
    """No false alarm: on the session's Xvfb with Mesa the checks find nothing wrong. Run in a fresh
    process, as ``fogdesign edit`` runs them first thing (in this one the render tests' EGL context
    may be current, and Qt cannot make another current on top of it)."""
    code = ("import sys; from PySide6.QtWidgets import QApplication; from app import display_check as d; "
            "print(d.display_problem()); app = QApplication(sys.argv[:1]); print(d.opengl_problem())")
    env = dict(os.environ, PYTHONPATH=ROOT)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120,
                            cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["None", "None"]


def test_headless_platforms_asked_for_by_name_are_not_refused():
    assert display_check.display_problem({"QT_QPA_PLATFORM": "offscreen"}) is None
    assert display_check.display_problem({"WAYLAND_DISPLAY": "wayland-0"}) is None
    assert "no Wayland display" in display_check.display_problem({"QT_QPA_PLATFORM": "wayland"})


@pytest.mark.parametrize("command", ["edit", "bench-editor"])
def test_without_pyside6_it_says_to_install_the_gui_extra(command):
    """``pip install fogdesign`` without the ``gui`` extra: the editor's commands name what to install
    (they said "internal error ... please report it", exit 3). PySide6 is hidden from a fresh process
    as an uninstalled package is (the import fails), on the session's display."""
    code = ("import sys; sys.modules['PySide6'] = None; from fogcore.cli import main; "
            f"sys.exit(main([{command!r}]))")
    env = dict(os.environ, PYTHONPATH=ROOT)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120,
                            cwd=ROOT)
    assert result.returncode == 1, result.stderr
    assert result.stderr.strip() == (f"fogdesign {command}: cannot open the editor's window: Qt for Python "
                                     "(PySide6) is not installed; " + display_check.WHAT_TO_DO_QT)
