"""Assembling the renderer's GLSL programs from the template files in ``shaders/``.

A program's source is ``#version 330 core``, its ``#define`` lines, the shared
helpers (``common.glsl``), optionally the fog library generated from the design
(:class:`fogcore.shader.glsl.FogShader`), then the pass's own file. Structure lives in
defines and in the library; values go through uniforms, so changing a design's
numbers never recompiles.
"""
from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources

import moderngl

from .context import RenderError

GLSL_VERSION = "#version 330 core\n"


@lru_cache(maxsize=None)
def template(name: str) -> str:
    """The text of ``shaders/<name>`` shipped with the package."""
    return resources.files(__package__).joinpath("shaders").joinpath(name).read_text(encoding="utf-8")


#: A body's ``#extension`` lines, which :func:`assemble` puts right after the version (GLSL wants them
#: before any other token).
_EXTENSION = re.compile(r"^#extension[^\n]*$", re.M)


def _strip_version(source: str) -> str:
    return re.sub(r"^\s*#version[^\n]*\n", "", source, count=1)


def assemble(body: str, defines: dict[str, object] | None = None, library: str | None = None) -> str:
    """One stage's full source: version, defines, common helpers, fog library, ``body`` (a file name)."""
    text = template(body)
    lines = [GLSL_VERSION, *(m.group(0) + "\n" for m in _EXTENSION.finditer(text))]   # before any other token
    for key, value in (defines or {}).items():
        lines.append(f"#define {key} {'' if value is None or value is True else value}\n")
    lines.append(template("common.glsl"))
    if library:
        lines.append("\n// ---- fog library (fogcore.shader.glsl) ----\n")
        lines.append(_strip_version(library))
        lines.append("\n// ---- end of fog library ----\n")
    lines.append("#line 1 1\n")
    lines.append(_EXTENSION.sub("", text))     # moved up, their lines left empty: the numbers stay
    return "".join(lines)


def build(ctx: moderngl.Context, vertex: str, fragment: str, defines=None, library=None,
          fragment_outputs=None) -> moderngl.Program:
    """Compile and link; a failure raises :class:`RenderError` naming the files and the GL log."""
    vs = assemble(vertex, defines, library)
    fs = assemble(fragment, defines, library)
    try:
        return ctx.program(vertex_shader=vs, fragment_shader=fs, fragment_outputs=fragment_outputs)
    except Exception as error:  # moderngl.Error carries the compiler log
        log = " ".join(str(error).split())
        raise RenderError(f"building shaders {vertex} + {fragment} failed: {log[:2000]}") from error


def set_uniform(program: moderngl.Program, name: str, value) -> None:
    """Set ``name`` if the linker kept it (unused uniforms are optimised out)."""
    member = program.get(name, None) if hasattr(program, "get") else None
    if member is None:
        try:
            member = program[name]
        except KeyError:
            return
    member.value = value


def write_matrix(program: moderngl.Program, name: str, matrix) -> None:
    """Upload a row-major numpy matrix (4x4 or 3x3) as GLSL's column-major mat."""
    import numpy as np

    try:
        member = program[name]
    except KeyError:
        return
    member.write(np.ascontiguousarray(np.asarray(matrix, dtype=np.float64).T, dtype="f4").tobytes())


def write_uniforms(program: moderngl.Program, values: dict) -> None:
    """Set the fog library's uniforms from a dict computed once per frame (names optimised out are
    skipped, arrays written up to the length kept): :func:`fogcore.shader.glsl.write_uniforms`, the one
    implementation shared with :meth:`fogcore.shader.glsl.FogShader.apply`."""
    from ..shader.glsl import write_uniforms as write

    write(program, values)
