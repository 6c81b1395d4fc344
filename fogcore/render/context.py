"""The one place the renderer makes OpenGL contexts.

Headless hosts (the CLI, the tests, the benchmark) use a standalone EGL
context; the editor makes its own with ``moderngl.create_context()`` inside its
``QOpenGLWidget`` and hands it to :class:`fogcore.render.FogRenderer`.
"""
from __future__ import annotations

from functools import lru_cache

import moderngl

REQUIRED_VERSION = 330
"""The renderer's shaders are GLSL 3.30 core."""


class RenderError(RuntimeError):
    """The renderer could not do what was asked (no context, shader failed to build...)."""


def create_context(backend: str = "egl") -> moderngl.Context:
    """A standalone (offscreen) OpenGL context, EGL by default (works with no display).

    Raises :class:`RenderError` with a one-line explanation when no context
    of at least OpenGL 3.3 core can be made (for example Mesa's EGL missing).
    """
    try:
        ctx = moderngl.create_standalone_context(require=REQUIRED_VERSION, backend=backend)
    except Exception as error:  # glcontext raises bare Exceptions
        raise RenderError(
            f"cannot create an OpenGL {REQUIRED_VERSION // 100}.{REQUIRED_VERSION % 100 // 10} context "
            f"with backend {backend!r}: {error}; install Mesa's EGL (libegl1 libegl-mesa0 libgl1-mesa-dri)"
        ) from error
    return ctx


def release_thread() -> None:
    """Leave the calling thread with no EGL context current (``eglReleaseThread``).

    A standalone context stays current on the thread that made it, even after ``ctx.release()``.
    With libglvnd (Debian's GL dispatch) a thread whose current context is EGL's cannot make a GLX
    one current: Qt's viewport window then fails to ("QOpenGLWindow::beginPaint: Failed to make
    context current") and its next GL call crashes the process. So a thread that used a
    standalone context and may later run Qt's GL calls this when done with it
    (:func:`release_context` does). Without libEGL it does nothing.
    """
    egl = _libegl()
    if egl is not None:
        egl.eglReleaseThread()


def release_context(ctx: moderngl.Context) -> None:
    """Release a context made by :func:`create_context` and the calling thread's hold on EGL
    (:func:`release_thread`), that one even if the release raises."""
    try:
        ctx.release()
    finally:
        release_thread()


@lru_cache(maxsize=None)
def _libegl():
    """libEGL (loaded once; None where it cannot be)."""
    import ctypes
    import ctypes.util

    try:
        return ctypes.CDLL(ctypes.util.find_library("EGL") or "libEGL.so.1")
    except OSError:
        return None


def renderer_string(ctx: moderngl.Context) -> str:
    """``GL_RENDERER`` of ``ctx`` (e.g. ``llvmpipe (LLVM 15.0.6, 256 bits)``)."""
    return str(ctx.info.get("GL_RENDERER", "unknown"))
