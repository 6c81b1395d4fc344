"""Can the editor open a window here? Checked before Qt starts, so a machine without a display gets
one line saying so and what to do, not Qt's abort (exit 134, "xcb-cursor0 ... is needed").

:func:`qt_problem` says whether Qt for Python (PySide6, the ``gui`` extra) is installed at all;
:func:`display_problem` needs no Qt (it asks libxcb whether the X server answers);
:func:`opengl_problem` runs once the QApplication exists and makes the kind of context the
viewport makes (OpenGL 3.3 core).
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys

WHAT_TO_DO = ("run it on a desktop, through xvfb-run for screenshots (xvfb-run -a fogdesign edit ...), "
              "or use fogdesign render / animate / export, which need no display")
WHAT_TO_DO_GL = ("give the display an OpenGL 3.3 driver (on Debian: bash scripts/system-deps.sh run installs "
                 "Mesa's), or use fogdesign render / animate / export, which need no display")
WHAT_TO_DO_QT = ("install it with pip install '.[gui]' in the fogdesign checkout (make run does), "
                 "or use fogdesign render / animate / export, which need no Qt")
HEADLESS_PLATFORMS = ("offscreen", "minimal", "vnc", "eglfs", "linuxfb", "vkkhrdisplay")
"""Qt platforms that need no window system (chosen on purpose through QT_QPA_PLATFORM)."""
GL_RENDERER, GL_VERSION = 0x1F01, 0x1F02


def qt_problem() -> str | None:
    """None when the editor's Qt binding (PySide6) imports, else what is missing (a phrase for
    :func:`message`): ``pip install fogdesign`` without the ``gui`` extra leaves it out."""
    try:
        import PySide6  # noqa: F401
    except ImportError:
        return "Qt for Python (PySide6) is not installed"
    return None


def display_problem(environ=None) -> str | None:
    """None when a window can open, else what is missing (a phrase for :func:`message`)."""
    env = os.environ if environ is None else environ
    platform = env.get("QT_QPA_PLATFORM", "").split(":")[0].split(";")[0]
    if platform in HEADLESS_PLATFORMS or not sys.platform.startswith("linux"):
        return None  # asked for by name, or Windows / macOS, which always have their window system
    display, wayland = env.get("DISPLAY", ""), env.get("WAYLAND_DISPLAY", "")
    if platform == "wayland" or (wayland and platform != "xcb"):
        return None if wayland else "no Wayland display (WAYLAND_DISPLAY is not set)"
    if not display:
        return "no display (DISPLAY and WAYLAND_DISPLAY are not set)"
    return _x_server_problem(display)


def _x_server_problem(display: str) -> str | None:
    """None if the X server ``display`` accepts a connection (libxcb, what Qt's xcb plugin uses)."""
    name = ctypes.util.find_library("xcb")
    if name is None:
        return "libxcb is not installed (bash scripts/system-deps.sh run installs it)"
    xcb = ctypes.CDLL(name)
    xcb.xcb_connect.restype = ctypes.c_void_p
    xcb.xcb_connect.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
    xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
    xcb.xcb_disconnect.argtypes = [ctypes.c_void_p]
    connection = xcb.xcb_connect(display.encode(), None)
    try:
        if xcb.xcb_connection_has_error(connection):
            return f"cannot connect to the X display {display!r} (no X server answers there)"
    finally:
        xcb.xcb_disconnect(connection)
    return None


def opengl_problem() -> str | None:
    """None when an OpenGL 3.3 core context can be made current on this display, else what was found.

    Needs the QApplication. Makes a context as the viewport does (its default format) on an
    offscreen surface and reads its version and GL_RENDERER.
    """
    from PySide6.QtCore import qInstallMessageHandler
    from PySide6.QtGui import QGuiApplication, QOffscreenSurface, QOpenGLContext

    from .viewport import default_format

    platform = QGuiApplication.platformName()
    if platform in HEADLESS_PLATFORMS:
        return None
    wanted = default_format()
    context = QOpenGLContext()
    context.setFormat(wanted)
    said: list[str] = []
    previous = qInstallMessageHandler(lambda _kind, _where, text: said.append(text))
    try:
        created = context.create()
    finally:
        qInstallMessageHandler(previous)
    if not created:
        why = f": {said[-1].strip()}" if said else ""
        return f"the {platform} display offers no OpenGL (Qt could not create a context{why})"
    surface = QOffscreenSurface()
    surface.setFormat(context.format())
    surface.create()
    try:
        got = context.format()
        version = (got.majorVersion(), got.minorVersion())
        if not context.makeCurrent(surface):
            return (f"the {platform} display's OpenGL {version[0]}.{version[1]} context cannot be used "
                    f"(the viewport needs OpenGL {wanted.majorVersion()}.{wanted.minorVersion()} core)")
        functions = context.functions()
        found = f"{functions.glGetString(GL_VERSION)} on {functions.glGetString(GL_RENDERER)}"
        context.doneCurrent()
        if version < (wanted.majorVersion(), wanted.minorVersion()):
            return (f"found OpenGL {found}; the viewport needs OpenGL "
                    f"{wanted.majorVersion()}.{wanted.minorVersion()} core")
    finally:
        surface.destroy()
    return None


def message(problem: str, remedy: str = WHAT_TO_DO, command: str = "fogdesign edit") -> str:
    """The one line ``command`` prints for ``problem``, ending in what to do: ``remedy`` (``WHAT_TO_DO``
    for a display, ``WHAT_TO_DO_GL`` for :func:`opengl_problem`'s, ``WHAT_TO_DO_QT`` for :func:`qt_problem`'s)."""
    return f"{command}: cannot open the editor's window: {problem}; {remedy}"
