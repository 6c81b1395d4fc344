"""The scene pass: the meshes lit by the paper's daylight into a linear colour + depth target.

Lighting (linear RGB): ``albedo * (ambient + sun_color * intensity * max(0, n . sun))``, a
directional sun and a high ambient (the paper's section 6), the sky colour as background. Two-sided, as
the Mitsuba 3 (``twosided`` diffuse) and Blender (Cycles) exports shade a mesh: ``n`` is the mesh's
normal turned to the side of its triangle that the eye is on, whichever way the triangle is wound
(``shaders/scene.frag``), so a plane seen from below, an open shell or a leaf is lit on the side in view.

Positions are uploaded relative to the scene's centre when it is far from the world origin
(:attr:`ScenePass.origin`, float64; :meth:`ScenePass.choose_origin`) and the
view-projection is composed with that translation in float64 (:meth:`ScenePass.mesh_view_proj`):
a float32 matrix whose translation is as large as the positions it multiplies cancels them with
an error of 1e-7 times the distance from the world origin (a metre at 1e7).
"""
from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from ..scene import far_centre, points_box
from . import programs

GL_SRGB8_ALPHA8 = 0x8C43
VERTEX_FORMAT = "3f 3f 4f 2f"
VERTEX_ATTRIBUTES = ("in_position", "in_normal", "in_color", "in_uv")


@dataclass
class GpuMesh:
    """One uploaded :class:`fogcore.scene.SceneMesh`."""

    name: str
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    texture: moderngl.Texture | None
    vertex_count: int
    triangle_count: int
    vaos: dict  # program id -> VertexArray

    def vao(self, ctx: moderngl.Context, program: moderngl.Program) -> moderngl.VertexArray:
        key = program.glo
        vao = self.vaos.get(key)
        if vao is None:
            present = [name for name in VERTEX_ATTRIBUTES if program.get(name, None) is not None]
            # Attributes the program does not use become padding ("3x12": skip 12 bytes).
            fmt = " ".join(_pad(part, name in present) for part, name in zip(VERTEX_FORMAT.split(), VERTEX_ATTRIBUTES))
            vao = ctx.vertex_array(program, [(self.vbo, fmt, *present)], self.ibo, index_element_size=4)
            self.vaos[key] = vao
        return vao

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vaos.clear()
        self.vbo.release()
        self.ibo.release()
        if self.texture is not None:
            self.texture.release()


def _pad(part: str, used: bool) -> str:
    if used:
        return part
    count = int(part[:-1])
    return f"{4 * count}x"


def interleave(mesh, origin=None) -> np.ndarray:
    """(N, 12) float32 rows of position (minus ``origin``, subtracted in float64), normal, colour RGBA, uv."""
    n = len(mesh.positions)
    rows = np.zeros((n, 12), dtype=np.float32)
    positions = np.asarray(mesh.positions, dtype=np.float64)
    # in float64, rounded to float32 as each block is written (no (N, 3) float64 difference made first)
    np.subtract(positions, np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64),
                out=rows[:, 0:3], casting="same_kind")
    rows[:, 3:6] = mesh.normals if mesh.normals is not None else (0.0, 1.0, 0.0)
    colors = np.asarray(mesh.colors if mesh.colors is not None else np.ones((n, 4)), np.float32)
    rows[:, 6:6 + colors.shape[1]] = colors
    if colors.shape[1] == 3:
        rows[:, 9] = 1.0
    if mesh.uv is not None:
        rows[:, 10:12] = mesh.uv
    return rows


class ScenePass:
    """Owns the scene's GPU meshes and the lit program."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.program = programs.build(ctx, "scene.vert", "scene.frag")
        self.meshes: list[GpuMesh] = []
        self.origin = np.zeros(3)   # world point the uploaded positions are relative to

    def upload(self, scene) -> None:
        """Replace the meshes by those of ``scene`` (a :class:`fogcore.scene.Scene`)."""
        self.clear()
        self.origin = self.choose_origin(scene)
        for mesh in scene.meshes:
            # the arrays themselves, not .tobytes() copies: 290 MB less for 6 million vertices
            vbo = self.ctx.buffer(interleave(mesh, self.origin))
            ibo = self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32))
            texture = None
            if mesh.texture is not None and mesh.uv is not None:
                image = np.ascontiguousarray(mesh.texture, dtype=np.uint8)
                if image.ndim == 2:
                    image = np.repeat(image[:, :, None], 3, axis=2)
                if image.shape[2] == 3:
                    image = np.concatenate([image, np.full(image.shape[:2] + (1,), 255, np.uint8)], axis=2)
                texture = self.ctx.texture((image.shape[1], image.shape[0]), 4, image.tobytes(),
                                           internal_format=GL_SRGB8_ALPHA8)
                texture.build_mipmaps()
                texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
                texture.repeat_x = texture.repeat_y = True
            self.meshes.append(GpuMesh(mesh.name, vbo, ibo, texture, len(mesh.positions),
                                       int(np.asarray(mesh.indices).size // 3), {}))

    @staticmethod
    def choose_origin(scene) -> np.ndarray:
        """The meshes' box's :func:`~fogcore.scene.far_centre`: its centre when the box lies farther from
        the world origin than its half-diagonal (a scene placed at 1e5 or 1e7), else the world origin."""
        boxes = np.array([points_box(m.positions) for m in scene.meshes if len(m.positions)])
        if not len(boxes):
            return np.zeros(3)
        return far_centre([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])

    def mesh_view_proj(self, view_proj: np.ndarray) -> np.ndarray:
        """``view_proj`` (world -> clip) composed, in float64, with the translation from the uploaded
        positions (relative to :attr:`origin`) to the world."""
        shift = np.eye(4)
        shift[:3, 3] = self.origin
        return np.asarray(view_proj, dtype=np.float64) @ shift

    def draw(self, view_proj: np.ndarray, eye, sun_direction, sun_color, ambient) -> None:
        """Draw every mesh into the bound framebuffer (depth test on, no culling), lit on the side that
        ``eye`` (world point, scene units) sees."""
        prog = self.program
        programs.write_matrix(prog, "u_view_proj", self.mesh_view_proj(view_proj))
        programs.set_uniform(prog, "u_mesh_to_eye", self._mesh_to_eye(eye))
        programs.set_uniform(prog, "u_sun_dir", tuple(float(v) for v in sun_direction))
        programs.set_uniform(prog, "u_sun_color", tuple(float(v) for v in sun_color))
        programs.set_uniform(prog, "u_ambient", tuple(float(v) for v in ambient))
        programs.set_uniform(prog, "u_texture", 0)
        for mesh in self.meshes:
            programs.set_uniform(prog, "u_has_texture", mesh.texture is not None)
            if mesh.texture is not None:
                mesh.texture.use(0)
            mesh.vao(self.ctx, prog).render(moderngl.TRIANGLES)

    def draw_geometry(self, program: moderngl.Program, view_proj: np.ndarray, eye) -> None:
        """Draw every mesh with another program (the buffer method's per-vertex fog): it gets
        ``u_view_proj`` for the uploaded positions, ``u_mesh_to_eye`` (origin - eye, float64
        difference) to make them eye-relative and ``u_mesh_origin`` to make them world points."""
        programs.write_matrix(program, "u_view_proj", self.mesh_view_proj(view_proj))
        programs.set_uniform(program, "u_mesh_to_eye", self._mesh_to_eye(eye))
        programs.set_uniform(program, "u_mesh_origin", tuple(float(v) for v in self.origin))
        for mesh in self.meshes:
            mesh.vao(self.ctx, program).render(moderngl.TRIANGLES)

    def _mesh_to_eye(self, eye) -> tuple:
        """:attr:`origin` - ``eye``, subtracted in float64: added to an uploaded position it is eye-relative."""
        return tuple(float(v) for v in self.origin - np.asarray(eye, dtype=np.float64))

    @property
    def triangle_count(self) -> int:
        return sum(m.triangle_count for m in self.meshes)

    def clear(self) -> None:
        for mesh in self.meshes:
            mesh.release()
        self.meshes = []

    def release(self) -> None:
        self.clear()
        self.program.release()
