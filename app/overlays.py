"""Gizmos for the terms with a handle (``Family.handle``: point, line, sphere, gaussian), drawn with
moderngl lines and points after the fog, on the same framebuffer, depth-tested against the scene
(occluded parts dimmed, app/shaders/gizmo.*); the axis guides of a constrained drag.

A term whose family has a ``direction`` field is drawn as its line (a segment when it has a
length); the others as rings around the handle at the radii of :func:`app.family_extras.gizmo_radii` (none where
there is no finite radius, as for d = 0: the handle's dot alone)."""
from __future__ import annotations

import math

import numpy as np

from fogcore.families import family

from .family_extras import gizmo_radii
from .gl_programs import program
from .terminfo import half_radius, handle_position


NORMAL = (0.35, 0.85, 1.0, 0.85)
SELECTED = (1.0, 0.8, 0.1, 1.0)
DISABLED = (0.6, 0.6, 0.6, 0.5)
GROUND = (1.0, 1.0, 1.0, 0.12)
AXIS_COLORS = ((1.0, 0.3, 0.3, 0.95), (0.4, 1.0, 0.4, 0.95), (0.35, 0.55, 1.0, 0.95))
HIDDEN_ALPHA = 0.3
"""Occluded gizmo parts are drawn with this fraction of their alpha (dimmed, not hidden)."""
AXIS_NAMES = "xyz"


def _circle(center, radius, axis, n=48):
    a, b = {0: (1, 2), 1: (0, 2), 2: (0, 1)}[axis]
    t = np.linspace(0, 2 * math.pi, n + 1)
    pts = np.repeat(np.asarray(center, float)[None, :], n + 1, axis=0)
    pts[:, a] += radius * np.cos(t)
    pts[:, b] += radius * np.sin(t)
    return np.stack([pts[:-1], pts[1:]], axis=1).reshape(-1, 3)


def term_lines(term, far: float = 1000.0) -> np.ndarray:
    """Line-segment vertex pairs (2N, 3) outlining a term (none for a term without a handle)."""
    record = family(term.type)
    if record.handle is None:
        return np.zeros((0, 3))
    names = {f.name for f in record.fields}
    if "direction" in names:
        return _line_lines(term, np.asarray(getattr(term, record.handle), float), far)
    segs = [_circle(getattr(term, record.handle), radius, axis)
            for radius in gizmo_radii(term) for axis in range(3)]
    return np.concatenate(segs) if segs else np.zeros((0, 3))


def _line_lines(term, p, far: float) -> np.ndarray:
    """The line (or segment) from ``p`` along the term's direction, and rings of its half radius."""
    d = np.asarray(term.direction, float)
    length = getattr(term, "length", None)
    a, b = (p, p + length * d) if length is not None else (p - far * d, p + far * d)
    segs = [np.array([a, b])]
    r = half_radius(term)
    if r is not None:
        # rings at the handle (and the far end of a segment) around the line
        helper = np.array([0, 1.0, 0]) if abs(d[1]) < 0.9 else np.array([1.0, 0, 0])
        u = np.cross(d, helper)
        u /= np.linalg.norm(u)
        v = np.cross(d, u)
        t = np.linspace(0, 2 * math.pi, 33)
        for centre in ([a, b] if length is not None else [p]):
            ring = centre + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
            segs.append(np.stack([ring[:-1], ring[1:]], axis=1).reshape(-1, 3))
    return np.concatenate(segs)


def ground_grid(center, size: float, lines: int = 21) -> np.ndarray:
    half = size / 2
    c = np.asarray(center, float)
    out = []
    for s in np.linspace(-half, half, lines):
        out += [[c[0] + s, 0, c[2] - half], [c[0] + s, 0, c[2] + half],
                [c[0] - half, 0, c[2] + s], [c[0] + half, 0, c[2] + s]]
    return np.array(out, float)


def constraint_lines(origin, axes, length: float) -> np.ndarray:
    """Vertex pairs of the constraint guides: a line through ``origin`` along each world axis in ``axes``."""
    out = []
    for axis in axes:
        d = np.zeros(3)
        d[axis] = length
        out += [np.asarray(origin, float) - d, np.asarray(origin, float) + d]
    return np.array(out, float).reshape(-1, 3)


def overlay_geometry(design, selected: int, grid=None, constraint=None, origin=None):
    """(line vertices+colours (N, 7), point vertices+colours (M, 7)) float32 of every gizmo.

    ``constraint``: (origin, axes) of a constrained drag, drawn as axis-coloured lines. ``origin`` ((3,) scene
    units, None: the world origin): the world point the vertices are given relative to, subtracted in float64
    before they become float32, as the scene pass uploads a far scene (5e6 units out, float32 steps 0.5 units:
    a 5 m ring drawn as a wobble).
    """
    shift = np.zeros(3) if origin is None else np.asarray(origin, float)
    lines, points = [], []

    def add(target, verts, color):
        verts = np.asarray(verts, float).reshape(-1, 3) - shift
        if len(verts):
            target.append(np.hstack([verts, np.tile(color, (len(verts), 1))]))

    if grid is not None:
        add(lines, grid, GROUND)
    for i, term in enumerate(design.terms):
        pos = handle_position(term)
        if pos is None:
            continue
        color = SELECTED if i == selected else (NORMAL if term.enabled else DISABLED)
        add(lines, term_lines(term, far=design.max_distance), color)
        add(points, pos[None, :], color)
    if constraint is not None:
        origin, axes = constraint
        for axis in axes:
            add(lines, constraint_lines(origin, [axis], design.max_distance), AXIS_COLORS[axis])

    def pack(parts):
        return np.concatenate(parts).astype("f4") if parts else np.zeros((0, 7), "f4")
    return pack(lines), pack(points)


class OverlayRenderer:
    """Owns its moderngl program and buffers; call :meth:`draw` with the context current.

    The gizmos are depth-tested against the scene's depth map (``set_scene_depth``):
    where terrain is in front they are drawn dimmed. Their geometry is rebuilt only
    when the design, the selection, the grid or the constraint changes. The blending
    keeps the framebuffer's alpha at 1, so the frame is opaque wherever it is shown (a
    compositing window manager blends a window with its alpha; screenshots read it too).
    """

    def __init__(self, ctx):
        import moderngl

        self.ctx = ctx
        self.moderngl = moderngl
        self.program = program(ctx, "gizmo")
        self._no_depth = ctx.texture((1, 1), 1, np.ones(1, "f4").tobytes(), dtype="f4")
        self._no_depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self._depth = None
        self._depth_key = None
        self._key = None
        self._buffers = {}  # mode -> (vbo, vao, count)
        self.builds = 0  # geometry rebuilds (the tests check that frames reuse it)

    # --- scene depth -----------------------------------------------------------

    def set_scene_depth(self, depth, key=None) -> None:
        """The scene's window depth (h, w) float32, row 0 = top (``FogRenderer.read_depth()``), or None.

        With ``key`` (hashable), a call with the key of the last upload does nothing.
        """
        if key is not None and key == self._depth_key:
            return
        self._depth_key = key
        if depth is None:
            if self._depth is not None:
                self._depth.release()
            self._depth = None
            return
        depth = np.ascontiguousarray(np.asarray(depth, "f4")[::-1])
        h, w = depth.shape
        if self._depth is None or self._depth.size != (w, h):
            if self._depth is not None:
                self._depth.release()
            self._depth = self.ctx.texture((w, h), 1, dtype="f4")
            self._depth.filter = (self.moderngl.NEAREST, self.moderngl.NEAREST)
            self._depth.repeat_x = self._depth.repeat_y = False
        self._depth.write(depth.tobytes())

    def depth_key(self):
        return self._depth_key

    # --- drawing ---------------------------------------------------------------

    def _geometry(self, design, selected, grid, constraint, origin):
        grid_key = None if grid is None else (grid.shape, grid[0].tobytes(), grid[-1].tobytes())
        c_key = None if constraint is None else (tuple(np.round(constraint[0], 6)), tuple(constraint[1]))
        key = (id(design), design, selected, grid_key, c_key, origin.tobytes())
        if key == self._key:
            return
        self._key = key
        self.builds += 1
        for vbo, vao, _n in self._buffers.values():
            vao.release()
            vbo.release()
        self._buffers = {}
        lines, points = overlay_geometry(design, selected, grid, constraint, origin)
        for mode, data in ((self.moderngl.LINES, lines), (self.moderngl.POINTS, points)):
            if len(data):
                vbo = self.ctx.buffer(data.tobytes())
                vao = self.ctx.vertex_array(self.program, [(vbo, "3f 4f", "in_pos", "in_color")])
                self._buffers[mode] = (vbo, vao, len(data))

    def draw(self, framebuffer, mvp: np.ndarray, design, selected: int, grid=None, *, size=None,
             near_far=(0.1, 1000.0), constraint=None, origin=None) -> None:
        """Draw the gizmos over ``framebuffer`` (``size``: its (w, h); default its viewport). ``mvp``: world to
        clip; ``origin`` ((3,) scene units, None: the world origin): the world point the vertices are uploaded
        relative to (the scene pass's), composed with ``mvp`` in float64."""
        origin = np.zeros(3) if origin is None else np.asarray(origin, float)
        self._geometry(design, selected, grid, constraint, origin)
        shift = np.eye(4)
        shift[:3, 3] = origin
        mvp = np.asarray(mvp, float) @ shift
        framebuffer.use()
        ctx = self.ctx
        mgl = self.moderngl
        if size is None:
            size = framebuffer.viewport[2:]
        framebuffer.viewport = (0, 0, int(size[0]), int(size[1]))
        ctx.disable(mgl.DEPTH_TEST | mgl.CULL_FACE)
        ctx.enable(mgl.BLEND | mgl.PROGRAM_POINT_SIZE)
        # colour: over; alpha: over too, so an opaque framebuffer stays opaque (alpha 1)
        ctx.blend_func = mgl.SRC_ALPHA, mgl.ONE_MINUS_SRC_ALPHA, mgl.ONE, mgl.ONE_MINUS_SRC_ALPHA
        prog = self.program
        prog["mvp"].write(np.ascontiguousarray(mvp.T, dtype="f4").tobytes())
        (self._depth or self._no_depth).use(0)
        prog["u_scene_depth"].value = 0
        prog["u_target_size"].value = (float(size[0]), float(size[1]))
        prog["u_near_far"].value = (float(near_far[0]), float(near_far[1]))
        prog["u_hidden_alpha"].value = HIDDEN_ALPHA
        for mode, point_size, rounded in ((mgl.LINES, 1.0, False), (mgl.POINTS, 11.0, True)):
            if mode in self._buffers:
                _vbo, vao, count = self._buffers[mode]
                prog["point_size"].value = point_size
                prog["u_round"].value = rounded
                vao.render(mode, vertices=count)
        ctx.disable(mgl.BLEND)
        ctx.blend_func = mgl.SRC_ALPHA, mgl.ONE_MINUS_SRC_ALPHA

    def release(self) -> None:
        for vbo, vao, _n in self._buffers.values():
            vao.release()
            vbo.release()
        self._buffers = {}
        for obj in (self._depth, self._no_depth, self.program):
            if obj is not None:
                obj.release()
        self._depth = self._no_depth = self.program = None
