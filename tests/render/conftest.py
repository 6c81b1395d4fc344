"""The render tests' GL context: one standalone EGL context (llvmpipe here) for the session.

``ctx`` checks ``ctx.error`` before and after every test that uses it (the moderngl test suite's
habit), so a GL error is reported by the test that caused it.
"""
from pathlib import Path

import moderngl
import pytest

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.fixture(scope="session")
def gl_context():
    try:
        context = moderngl.create_standalone_context(backend="egl")
    except Exception as error:  # no EGL / no Mesa: a broken set-up, not a reason to skip
        pytest.fail(f"no standalone EGL context ({error}); `make test` installs Mesa's EGL "
                    "(scripts/system-deps.sh)", pytrace=False)
    yield context
    context.release()


@pytest.fixture
def ctx(gl_context):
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
