"""The render tests' GL context: one standalone EGL context (llvmpipe here) for the session.

``ctx`` checks ``ctx.error`` before and after every test that uses it (the moderngl test suite's
habit), so a GL error is reported by the test that caused it.
"""
import moderngl
import pytest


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
