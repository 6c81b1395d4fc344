"""The render tests' GL context: one standalone EGL context (llvmpipe here) for the session.

It is current only inside ``ctx`` (``with``): Qt's GLX context cannot be made current on a thread
that holds an EGL one (fogcore.render.context.release_thread), so the editor tests can run after these.

``ctx`` checks ``ctx.error`` before and after every test that uses it (the moderngl test suite's
habit), so a GL error is reported by the test that caused it.
"""
from pathlib import Path

import moderngl
import pytest

from fogcore.render.context import release_context

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.fixture(scope="session")
def gl_context():
    try:
        context = moderngl.create_standalone_context(backend="egl")
    except Exception as error:  # no EGL / no Mesa: a broken set-up, not a reason to skip
        pytest.fail(f"no standalone EGL context ({error}); `make test` installs Mesa's EGL "
                    "(scripts/system-deps.sh)", pytrace=False)
    yield context
    release_context(context)


@pytest.fixture
def ctx(gl_context):
    """The session context, made current for the test (an editor test in between may have left the
    thread without it: tests/app/conftest.py releases it before each of those)."""
    with gl_context:
        assert gl_context.error == "GL_NO_ERROR", "a GL error was left by an earlier test"
        yield gl_context
        assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture(scope="session")
def countryside():
    """The bundled countryside scene (loaded once: tests do not modify a Scene)."""
    from fogcore.scene import load_scene

    return load_scene(SCENES / "countryside.json")


@pytest.fixture
def renderer(ctx):
    """A FogRenderer on the session context, released after the test, leaving no GL error."""
    from fogcore.render import FogRenderer

    r = FogRenderer(ctx)
    yield r
    r.release()
    assert ctx.error == "GL_NO_ERROR"


class GLObjects:
    """Every GL object made through ``ctx`` while tracking, to count those never released.

    moderngl's ``ctx.objects`` cannot see a leak: it is empty unless ``gc_mode`` is
    ``"context_gc"``, and then it lists wrappers that Python collected, released or not. This
    wraps the context's factories instead (``ctx.buffer``, ``ctx.texture``, ``ctx.program``, ...)
    and calls an object live while its ``mglo`` is not moderngl's ``InvalidObject`` (what
    ``release()`` leaves).
    """

    FACTORIES = ("buffer", "texture", "texture_array", "texture3d", "texture_cube", "depth_texture",
                 "depth_texture_cube", "vertex_array", "simple_vertex_array", "program", "query", "scope",
                 "simple_framebuffer", "framebuffer", "empty_framebuffer", "renderbuffer", "depth_renderbuffer",
                 "compute_shader", "sampler")

    def __init__(self, ctx):
        self.ctx = ctx
        self.made: list = []

    def _wrap(self, name):
        make = getattr(type(self.ctx), name)

        def tracked(*args, **kwargs):
            obj = make(self.ctx, *args, **kwargs)
            self.made.append(obj)
            return obj
        return tracked

    def __enter__(self) -> "GLObjects":
        for name in self.FACTORIES:
            setattr(self.ctx, name, self._wrap(name))
        return self

    def __exit__(self, *exc) -> None:
        for name in self.FACTORIES:
            delattr(self.ctx, name)

    def live(self) -> list:
        """The tracked objects not released yet (each once)."""
        unique = {id(obj): obj for obj in self.made}.values()
        return [obj for obj in unique if not isinstance(obj.mglo, moderngl.InvalidObject)]


@pytest.fixture
def gl_objects(ctx):
    """A :class:`GLObjects` tracking what ``ctx`` makes during the test."""
    with GLObjects(ctx) as tracker:
        yield tracker
