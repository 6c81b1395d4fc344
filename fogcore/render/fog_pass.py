"""The fog passes and the final composite, and the programs they are built from.

* texture pass (``fog_texture.frag``): f per texel of the fog texture from the depth map,
  closed form (``fog_transmittance``) or fixed-step march (``fog_march_transmittance``),
  optionally with the depth map averaged down first (``aa``);
* buffer pass (``fog_vertex.vert`` over ``fog_sky.frag``): the paper's buffer method, f per
  vertex, interpolated into a buffer of the fog size;
* the adaptive method's cell pass (``adaptive_cells.frag``, :mod:`fogcore.adaptive`): per lattice
  cell whether it is refined; its refinement pass (``adaptive_refine.vert`` +
  ``composite.frag``): the refined cells' quads, instanced;
* composite (``composite.frag``): the fog-coloured full-screen quad over the scene with f as
  transparency, or a diagnostic view; sRGB out.

Programs that hold the design's fog library are cached by ``(structure_key, kind, defines)``
and rebuilt only when the design's structure changes.
"""
from __future__ import annotations

import moderngl
import numpy as np

from . import programs
from .context import RenderError

FOG_OUTPUTS = {"out_fog": 0, "out_world": 1}

_KINDS = {
    "texture": ("fullscreen.vert", "fog_texture.frag"),
    "sky": ("fullscreen.vert", "fog_sky.frag"),
    "vertex": ("fog_vertex.vert", "fog_vertex.frag"),
    "composite": ("fullscreen.vert", "composite.frag"),
    "cells": ("fullscreen.vert", "adaptive_cells.frag"),
    "refine": ("adaptive_refine.vert", "composite.frag"),
}
_OUTPUTS = {"composite": None, "refine": None, "cells": {"out_refine": 0}}

NO_FOG_EVAL = "1.0"
"""FOG_EVAL without a design: no fog, f = 1 (used for the auxiliary buffers of a fogless frame)."""


def fog_eval_define(march_steps: int | None, has_design: bool) -> dict:
    """The FOG_EVAL(o, p, hit) macro (closed form, march of N steps, or no fog), and
    FOG_EVAL_RAY(u, len, hit), the same f from the eye (origin) along the unit u to len."""
    if not has_design:
        return {"FOG_EVAL(o, p, h)": NO_FOG_EVAL, "FOG_EVAL_RAY(u, l, h)": NO_FOG_EVAL}
    if march_steps is None:
        return {"FOG_EVAL(o, p, h)": "fog_transmittance(o, p, h)",
                "FOG_EVAL_RAY(u, l, h)": "fog_transmittance_ray(u, l, h)"}
    n = int(march_steps)
    return {"FOG_EVAL(o, p, h)": f"fog_march_transmittance(o, p, h, {n})",
            # the sky (h false): only the direction counts, and l may be huge (1e30 |ray|)
            "FOG_EVAL_RAY(u, l, h)": f"fog_march_transmittance(vec3(0.0), (h) ? (l) * (u) : (u), h, {n})"}


class FogPasses:
    """Programs of the fog and composite passes for the current fog library."""

    #: Libraries (design structures) whose programs stay compiled: switching back to a recent
    #: structure (an editor toggling a term, a benchmark alternating designs) does not recompile.
    KEEP_LIBRARIES = 4

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.library: str | None = None
        self.structure_key = None
        self._programs: dict = {}
        self._vaos: dict = {}
        self._with_library: set = set()
        self._recent: list = []   # structure keys, most recent last
        self.builds = 0  # programs compiled so far (tests check that values do not recompile)

    # --- programs ------------------------------------------------------------

    def set_library(self, structure_key, library: str | None) -> None:
        """Use a new fog library; programs of the last few structures are kept compiled."""
        if structure_key == self.structure_key and library == self.library:
            return
        self.structure_key = structure_key
        self.library = library
        if structure_key in self._recent:
            self._recent.remove(structure_key)
        self._recent.append(structure_key)
        for old in self._recent[:-self.KEEP_LIBRARIES]:
            self._release_programs(lambda key, old=old: key[0] == old)
        self._recent = self._recent[-self.KEEP_LIBRARIES:]

    def program(self, kind: str, defines: dict) -> moderngl.Program:
        """The program of ``kind`` with ``defines``, compiled once."""
        uses_library = self.library is not None and not defines.get("FOG_NONE_LIBRARY", False)
        key = (self.structure_key if uses_library else None, kind, tuple(sorted(defines.items())), uses_library)
        prog = self._programs.get(key)
        if prog is None:
            vertex, fragment = _KINDS[kind]
            defines = {k: v for k, v in defines.items() if k != "FOG_NONE_LIBRARY"}
            outputs = _OUTPUTS.get(kind, FOG_OUTPUTS)
            prog = programs.build(self.ctx, vertex, fragment, defines,
                                  self.library if uses_library else None, fragment_outputs=outputs)
            self._programs[key] = prog
            if uses_library:
                self._with_library.add(prog.glo)
            self.builds += 1
        return prog

    def has_library(self, program: moderngl.Program) -> bool:
        """Whether ``program`` holds the fog library (its uniforms are then the design's)."""
        return program.glo in self._with_library

    def fullscreen(self, program: moderngl.Program) -> None:
        """Draw the one covering triangle with ``program``."""
        vao = self._vaos.get(program.glo)
        if vao is None:
            vao = self.ctx.vertex_array(program, [])
            self._vaos[program.glo] = vao
        vao.render(moderngl.TRIANGLES, vertices=3)

    def _release_programs(self, which=None) -> None:
        """Release the programs whose key ``which(key)`` accepts (all without ``which``)."""
        for key in [k for k in self._programs if which is None or which(k)]:
            prog = self._programs.pop(key)
            vao = self._vaos.pop(prog.glo, None)
            if vao is not None:
                vao.release()
            self._with_library.discard(prog.glo)
            prog.release()

    def release(self) -> None:
        self._release_programs()
        self._recent.clear()


def check_gl(ctx: moderngl.Context, what: str) -> None:
    """Raise :class:`RenderError` if GL reported an error during ``what``."""
    error = ctx.error
    if error != "GL_NO_ERROR":
        raise RenderError(f"OpenGL error {error} during {what}")


def density_scale(design, axis: str, value: float, bounds, t: float = 0.0) -> float:
    """A top-of-ramp extinction for the density slice: the 95th percentile of |K| on the slice.

    Samples a 48 x 48 grid of the plane ``axis = value`` over the scene's bounds
    (``bounds`` (2, 3) min, max).
    """
    b = np.asarray(bounds, dtype=np.float64).reshape(2, 3)
    k = "xyz".index(axis)
    others = [i for i in range(3) if i != k]
    a = np.linspace(b[0, others[0]], b[1, others[0]], 48)
    c = np.linspace(b[0, others[1]], b[1, others[1]], 48)
    ga, gc = np.meshgrid(a, c)
    pts = np.zeros((ga.size, 3))
    pts[:, k] = value
    pts[:, others[0]] = ga.ravel()
    pts[:, others[1]] = gc.ravel()
    try:
        dens = np.abs(design.density(pts, t))
    except Exception:  # a design the CPU cannot evaluate should not break the viewport
        return 0.01
    scale = float(np.percentile(dens, 95)) if dens.size else 0.0
    return scale if np.isfinite(scale) and scale > 0 else 0.01
