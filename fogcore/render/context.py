"""The one place the renderer makes OpenGL contexts.

Headless hosts (the CLI, the tests, the benchmark) use a standalone EGL
context; the editor makes its own with ``moderngl.create_context()`` inside its
``QOpenGLWidget`` and hands it to :class:`fogcore.render.FogRenderer`.
"""
from __future__ import annotations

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


def renderer_string(ctx: moderngl.Context) -> str:
    """``GL_RENDERER`` of ``ctx`` (e.g. ``llvmpipe (LLVM 15.0.6, 256 bits)``)."""
    return str(ctx.info.get("GL_RENDERER", "unknown"))
