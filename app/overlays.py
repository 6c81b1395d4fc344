"""Gizmos for the potentials (point, line, sphere, gaussian), drawn with moderngl lines
and points after the fog, on the same framebuffer; and handle picking on screen."""
from __future__ import annotations

import math

import numpy as np

from .inspector import half_radius

VERTEX = """
#version 330
uniform mat4 mvp;
uniform float point_size;
in vec3 in_pos;
in vec4 in_color;
out vec4 v_color;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    gl_PointSize = point_size;
    v_color = in_color;
}
"""
FRAGMENT = """
#version 330
in vec4 v_color;
out vec4 f_color;
void main() { f_color = v_color; }
"""

NORMAL = (0.35, 0.85, 1.0, 0.85)
SELECTED = (1.0, 0.8, 0.1, 1.0)
DISABLED = (0.6, 0.6, 0.6, 0.5)
GROUND = (1.0, 1.0, 1.0, 0.12)


def handle_position(term):
    """The world point a term is dragged by (None for terms without one)."""
    if term.type in ("point", "sphere", "gaussian"):
        return np.asarray(term.center, float)
    if term.type == "line":
        return np.asarray(term.point, float)
    return None


def handle_field(term) -> str:
    return "point" if term.type == "line" else "center"


def _circle(center, radius, axis, n=48):
    a, b = {0: (1, 2), 1: (0, 2), 2: (0, 1)}[axis]
    t = np.linspace(0, 2 * math.pi, n + 1)
    pts = np.repeat(np.asarray(center, float)[None, :], n + 1, axis=0)
    pts[:, a] += radius * np.cos(t)
    pts[:, b] += radius * np.sin(t)
    return np.stack([pts[:-1], pts[1:]], axis=1).reshape(-1, 3)


def term_lines(term, far: float = 1000.0) -> np.ndarray:
    """Line-segment vertex pairs (2N, 3) outlining a term."""
    segs = []
    if term.type in ("point", "sphere", "gaussian"):
        c = term.center
        radii = []
        if term.type == "gaussian":
            radii.append(term.sigma)
        elif term.type == "sphere":
            radii.append(term.radius)
        r = half_radius(term) if term.type != "gaussian" else None
        if r is not None:
            radii.append(r)
        if not radii:
            radii.append(1.0)
        for radius in radii:
            for axis in range(3):
                segs.append(_circle(c, radius, axis))
    elif term.type == "line":
        p = np.asarray(term.point, float)
        d = np.asarray(term.direction, float)
        if term.length is not None:
            a, b = p, p + term.length * d
        else:
            a, b = p - far * d, p + far * d
        segs.append(np.array([a, b]))
        r = half_radius(term)
        if r is not None:
            # rings at the handle (and the far end of a segment) around the line
            helper = np.array([0, 1.0, 0]) if abs(d[1]) < 0.9 else np.array([1.0, 0, 0])
            u = np.cross(d, helper)
            u /= np.linalg.norm(u)
            v = np.cross(d, u)
            t = np.linspace(0, 2 * math.pi, 33)
            for centre in ([a, b] if term.length is not None else [p]):
                ring = centre + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
                segs.append(np.stack([ring[:-1], ring[1:]], axis=1).reshape(-1, 3))
    return np.concatenate(segs) if segs else np.zeros((0, 3))


def ground_grid(center, size: float, lines: int = 21) -> np.ndarray:
    half = size / 2
    c = np.asarray(center, float)
    out = []
    for s in np.linspace(-half, half, lines):
        out += [[c[0] + s, 0, c[2] - half], [c[0] + s, 0, c[2] + half],
                [c[0] - half, 0, c[2] + s], [c[0] + half, 0, c[2] + s]]
    return np.array(out, float)


class OverlayRenderer:
    """Owns its moderngl program; call :meth:`draw` with the context current."""

    def __init__(self, ctx):
        import moderngl

        self.ctx = ctx
        self.moderngl = moderngl
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)

    def draw(self, framebuffer, mvp: np.ndarray, design, selected: int, grid=None) -> None:
        lines, line_colors, points, point_colors = [], [], [], []
        if grid is not None:
            lines.append(grid)
            line_colors.append(np.tile(GROUND, (len(grid), 1)))
        for i, term in enumerate(design.terms):
            pos = handle_position(term)
            if pos is None:
                continue
            color = SELECTED if i == selected else (NORMAL if term.enabled else DISABLED)
            seg = term_lines(term, far=design.max_distance)
            lines.append(seg)
            line_colors.append(np.tile(color, (len(seg), 1)))
            points.append(pos[None, :])
            point_colors.append(np.array([color]))
        framebuffer.use()
        ctx = self.ctx
        ctx.disable(self.moderngl.DEPTH_TEST | self.moderngl.CULL_FACE)
        ctx.enable(self.moderngl.BLEND | self.moderngl.PROGRAM_POINT_SIZE)
        ctx.blend_func = self.moderngl.SRC_ALPHA, self.moderngl.ONE_MINUS_SRC_ALPHA
        self.program["mvp"].write(np.ascontiguousarray(mvp.T, dtype="f4").tobytes())
        for verts, colors, mode, size in ((lines, line_colors, self.moderngl.LINES, 1.0),
                                          (points, point_colors, self.moderngl.POINTS, 11.0)):
            if not verts:
                continue
            data = np.hstack([np.concatenate(verts), np.concatenate(colors)]).astype("f4")
            vbo = ctx.buffer(data.tobytes())
            vao = ctx.vertex_array(self.program, [(vbo, "3f 4f", "in_pos", "in_color")])
            self.program["point_size"].value = size
            vao.render(mode)
            vao.release()
            vbo.release()
        ctx.disable(self.moderngl.BLEND)

    def release(self) -> None:
        self.program.release()
