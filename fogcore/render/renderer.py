"""FogRenderer: one renderer class for both hosts (standalone EGL and the editor's QOpenGLWidget).

A frame is (paper section 4.4)::

    scene pass      meshes -> linear colour + depth (full resolution)
    fog pass        per fog texel: depth -> world point -> f in closed form (or per vertex,
                    or a march), into a float fog texture of its own size
    composite       C = f C_in + (1 - f) C_fog(u) per pixel (depth-guided upsampling of f), sRGB:
                    the pass that encodes the scene to sRGB anyway; without fog it is just that

The scene pass also writes 1 / view depth into the colour's alpha (gl_FragCoord.w, free): the
composite's guide for upsampling the fog texture, so a fogged frame's final pass reads the scene
colour and one bilinear tap of the fog texture, and no depth.

Reusing the scene pass (opt-in, ``render(..., reuse_scene=True)``, for an editor whose slider changes
only the fog): the scene pass depends on the scene's meshes (a version that :meth:`FogRenderer.set_scene`
bumps), its sun, ambient and sky colour, the view and projection matrices and the image size, and on
nothing of the design, the settings or t. Each image size has its own scene targets (the last
:attr:`FogRenderer.KEEP_SCENE_TARGETS` sizes while frames reuse, so an editor's full-size frames and
its previews at each scale keep theirs) stamped with the key of the pass drawn into them; a frame
that asks for reuse and finds its key there skips the pass (``Frame.scene_reused``), otherwise it
draws it. Without the flag every frame draws the scene pass and only one size's targets are kept,
as benchmarks need (``fogdesign bench`` never passes it). The fog pass is always drawn: what it
derives from depth alone (the view ray, the point) is a few instructions per texel, cheaper to redo
than to fetch from a kept texture.

Everything that does not depend on the pixel (matrices, eye, the camera's ray basis, the
design's uniforms) is computed once per frame on the CPU and passed as uniforms.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import moderngl
import numpy as np

from .. import adaptive
from . import programs
from .context import RenderError
from .fog_pass import FogPasses, check_gl, density_scale, fog_eval_define
from .scene_pass import ScenePass
from .settings import RenderSettings


def refined_runs(flags: np.ndarray) -> np.ndarray:
    """(n, 3) float32 (i, j, length) of the runs of True along each row of ``flags`` (rows, columns):
    the refinement pass draws one quad per run (llvmpipe sets up each triangle at a cost, so runs
    of cells rather than single cells)."""
    padded = np.zeros((flags.shape[0], flags.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = flags
    change = np.diff(padded, axis=1)
    rows, starts = np.nonzero(change == 1)
    _, ends = np.nonzero(change == -1)      # row-major order: each row's starts and ends pair up
    return np.stack([starts, rows, ends - starts], axis=1).astype(np.float32)


class SceneTargets:
    """The scene pass's targets at one image size (linear colour + 1 / depth, depth) and the
    internal output, with the key of the scene pass last drawn into them (None: none valid)."""

    def __init__(self, ctx: moderngl.Context, size):
        self.size = size
        self.color = ctx.texture(size, 4, dtype="f2")
        self.color.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.color.repeat_x = self.color.repeat_y = False   # the cell pass's gathers clamp at the edge
        self.depth = ctx.depth_texture(size)
        self.depth.compare_func = ""
        self.depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.fbo = ctx.framebuffer([self.color], self.depth)
        self.out_color = ctx.renderbuffer(size, 4)
        self.out_fbo = ctx.framebuffer([self.out_color])
        self.key = None

    def release(self) -> None:
        for obj in (self.fbo, self.color, self.depth, self.out_fbo, self.out_color):
            obj.release()
        self.key = None


@dataclass
class Frame:
    """What the last :meth:`FogRenderer.render` used (for readback, picking and the aux buffers)."""

    size: tuple[int, int]
    fog_size: tuple[int, int]
    settings: RenderSettings
    t: float
    view: np.ndarray
    projection: np.ndarray
    view_proj: np.ndarray
    inv_view_proj: np.ndarray
    eye: np.ndarray
    framebuffer: moderngl.Framebuffer
    targets: SceneTargets | None = None  # the scene pass's colour and depth of this frame
    scene_reused: bool = False    # the scene pass was not drawn: the targets held it already
    fog_uniforms: dict | None = None  # the design's library uniforms at t, relative to the eye
    fog_valid: bool = False       # the fog texture holds this frame's f
    world_valid: bool = False     # the world texture holds this frame's world points


def _camera_uniforms(view: np.ndarray, proj: np.ndarray, eye, size) -> dict:
    if abs(proj[3, 2] + 1.0) > 1e-9 or abs(proj[3, 3]) > 1e-9:
        raise RenderError("only perspective projections are supported (projection[3] must be [0, 0, -1, 0])")
    a, b = float(proj[2, 2]), float(proj[2, 3])
    near = b / (a - 1.0) if a != 1.0 else math.inf
    far = b / (a + 1.0) if a != -1.0 else math.inf
    if not (0.0 < near < far < math.inf):
        raise RenderError(f"the camera's depth range cannot be drawn (near {near:.3g}, far {far:.3g} from the "
                          "projection): give 0 < near < far with far / near at most about 1e6")
    # view_ray(pixel_ndc(.)) of common.glsl composed into an affine map of the window position
    # (x, y) = pixel + 0.5: ray = R ((2 x / W - 1 + P02) / P00, (2 y / H - 1 + P12) / P11, -1)
    rot = np.linalg.inv(view)[:3, :3]
    w, h = float(size[0]), float(size[1])
    dx = rot[:, 0] * (2.0 / (w * proj[0, 0]))
    dy = rot[:, 1] * (2.0 / (h * proj[1, 1]))
    ray0 = rot[:, 0] * ((proj[0, 2] - 1.0) / proj[0, 0]) + rot[:, 1] * ((proj[1, 2] - 1.0) / proj[1, 1]) - rot[:, 2]
    return {
        "u_ray0": tuple(float(v) for v in ray0),
        "u_ray_dx": tuple(float(v) for v in dx),
        "u_ray_dy": tuple(float(v) for v in dy),
        "u_eye": tuple(float(v) for v in eye),
        "u_proj": (float(proj[0, 0]), float(proj[1, 1]), float(proj[0, 2]), float(proj[1, 2])),
        "u_near_far": (float(near), float(far)),
    }


class FogRenderer:
    """Renders a scene with a fog design; see the package docstring for the API."""

    #: Image sizes whose scene targets (and scene pass) are kept while frames pass ``reuse_scene``:
    #: an editor's full size and its previews at 1/2, 1/3 and 1/4 each side (together 1.4 full sizes).
    KEEP_SCENE_TARGETS = 4

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.scene = None
        self.design = None
        self.shader = None
        self.scene_pass = ScenePass(ctx)
        self.fog = FogPasses(ctx)
        self.last_frame_ms = 0.0
        self.profile_passes = False   # True: finish after each pass and time it into last_pass_ms
        self.last_pass_ms: dict = {}
        self.last_refined = None      # the adaptive method's refined fraction of its cells, last frame
        self._mark_time = 0.0
        self._cells = None                # the adaptive method's cell textures and their framebuffer
        self._refine_buffer = None        # its runs of refined cells, (i, j, n) float32 per instance
        self._refine_vaos: dict = {}      # refinement program -> its vertex array over that buffer
        self._refined = 0
        self._frame: Frame | None = None
        self._scene_targets: dict = {}    # image size -> SceneTargets, most recently used last
        self._scene_version = 0           # bumped by set_scene: part of the scene pass's key
        self.scene_passes = 0             # scene passes drawn so far (tests check reuse with it)
        self._fog_size = None
        self._fog_tex = self._world_tex = self._fog_depth = self._fog_fbo = self._fog_only_fbo = None
        self._density_scales: dict = {}

    # --- inputs --------------------------------------------------------------

    def set_scene(self, scene) -> None:
        """Upload the meshes of ``scene`` (a :class:`fogcore.scene.Scene`), replacing the last one."""
        self._scene_version += 1
        for targets in self._scene_targets.values():
            targets.key = None
        self.scene_pass.upload(scene)
        self.scene = scene
        self._density_scales.clear()
        self._frame = None

    def set_design(self, design) -> None:
        """Use ``design`` (a :class:`fogcore.FogDesign`, or None for no fog).

        Cheap: the programs are rebuilt only when the design's structure key changes;
        otherwise only the uniform values are new.
        """
        self._density_scales.clear()
        self._frame = None
        if design is None:
            self.design = None
            self.shader = None
            return
        from ..shader.glsl import FogShader

        shader = FogShader.from_design(design)
        try:
            shader.check_limits(self.ctx)
        except ValueError as error:
            raise RenderError(str(error)) from None
        self.fog.set_library(shader.structure_key, shader.source)
        self.design = design
        self.shader = shader

    # --- targets -------------------------------------------------------------

    def _ensure_targets(self, size, fog_size, keep: int = 1) -> SceneTargets:
        """The scene targets of ``size`` (made if new), keeping those of ``keep`` sizes in all."""
        # New objects are made before the old ones are released: moderngl rebinds the framebuffer
        # that was bound when it makes one, and rebinding a deleted one is GL_INVALID_OPERATION.
        ctx = self.ctx
        old = []
        targets = self._scene_targets.pop(size, None)
        if targets is None:
            targets = SceneTargets(ctx, size)
        self._scene_targets[size] = targets   # most recently used last
        while len(self._scene_targets) > keep:
            old.append(self._scene_targets.pop(next(iter(self._scene_targets))))
        if self._fog_size != fog_size:
            old += [self._fog_fbo, self._fog_only_fbo, self._fog_tex, self._world_tex, self._fog_depth]
            self._fog_tex = ctx.texture(fog_size, 4, dtype="f4")
            self._fog_tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._fog_tex.repeat_x = self._fog_tex.repeat_y = False
            self._world_tex = ctx.texture(fog_size, 4, dtype="f4")
            self._world_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._fog_depth = ctx.depth_renderbuffer(fog_size)
            self._fog_fbo = ctx.framebuffer([self._fog_tex, self._world_tex], self._fog_depth)
            self._fog_only_fbo = ctx.framebuffer([self._fog_tex], self._fog_depth)
            self._fog_size = fog_size
        if old:
            targets.fbo.use()
            for obj in old:
                if obj is not None:
                    obj.release()
        return targets

    # --- per-frame uniforms --------------------------------------------------

    def _sun(self):
        sun = getattr(self.scene, "sun", None)
        if sun is None:
            return np.array([0.55, 0.62, 0.42]) / np.linalg.norm([0.55, 0.62, 0.42]), np.ones(3)
        direction = np.asarray(sun.direction, dtype=np.float64)
        direction = direction / np.linalg.norm(direction)
        return direction, np.asarray(sun.color, dtype=np.float64) * float(sun.intensity)

    def _frame_uniforms(self, frame: Frame) -> dict:
        values = _camera_uniforms(frame.view, frame.projection, frame.eye, frame.size)
        values["u_image_size"] = tuple(int(v) for v in frame.size)
        values["u_fog_size"] = tuple(int(v) for v in frame.fog_size)
        values["u_inv_twice_fog_size"] = tuple(0.5 / float(v) for v in frame.fog_size)
        design = self.design
        values["u_sky_distance"] = float(design.sky_distance) if design is not None and design.sky_distance else -1.0
        s = frame.settings
        values["u_slice_axis"] = axis = "xyz".index(s.slice_axis)
        # eye-relative, as the fog is: two float32 coordinates near 1e9 differ by steps of 64 m
        values["u_slice_offset"] = float(s.slice_value) - float(frame.eye[axis])
        values["u_bilateral_sigma"] = float(s.bilateral_sigma)
        if s.view == "density_slice" and design is not None:
            scale = s.density_scale
            if scale is None:
                key = (s.slice_axis, float(s.slice_value), float(frame.t))
                if key not in self._density_scales:
                    bounds = getattr(self.scene, "bounds", np.array([[-100, -10, -100], [100, 50, 100]]))
                    self._density_scales[key] = density_scale(design, s.slice_axis, s.slice_value, bounds, frame.t)
                scale = self._density_scales[key]
            values["u_density_scale"] = float(scale)
        return values

    def _prepare(self, program: moderngl.Program, frame: Frame, values: dict) -> None:
        for name, value in values.items():
            programs.set_uniform(program, name, value)
        programs.write_matrix(program, "u_cam_to_world", np.linalg.inv(frame.view)[:3, :3])
        programs.write_matrix(program, "u_view_proj", frame.view_proj)
        if frame.fog_uniforms and self.fog.has_library(program):
            programs.write_uniforms(program, frame.fog_uniforms)

    def _fog_uniforms(self, frame: Frame) -> dict:
        """The design's uniforms for this frame (origin = eye), once per frame.

        An animation may change the design's structure over time (a track that toggles
        ``enabled``): then the library of the design at this time is built.
        """
        if self.design is None:
            return {}
        sun = self._sun()[0]
        try:
            return self.shader.uniforms(self.design, frame.t, sun, origin=frame.eye)
        except ValueError:
            from ..shader.glsl import FogShader

            self.shader = FogShader.from_design(self.design.at(frame.t))
            self.fog.set_library(self.shader.structure_key, self.shader.source)
            return self.shader.uniforms(self.design, frame.t, sun, origin=frame.eye)

    # --- rendering -----------------------------------------------------------

    def _scene_key(self, view, proj, sun_dir, sun_color, ambient, sky) -> tuple:
        """Everything the scene pass depends on, besides the image size (each size has its targets)."""
        return (self._scene_version, view.tobytes(), proj.tobytes(), sun_dir.tobytes(), sun_color.tobytes(),
                float(ambient), sky.tobytes())

    def render(self, camera, size, settings: RenderSettings | None = None, t: float = 0.0,
               framebuffer: moderngl.Framebuffer | None = None, reuse_scene: bool = False) -> None:
        """Draw one frame of ``camera`` at ``size`` (w, h) pixels into ``framebuffer`` (or an internal one).

        ``reuse_scene``: skip the scene pass when the targets of this size hold one drawn with the same
        camera matrices, scene (version) and lighting (see the module docstring); the image is the same
        to the bit. Off (the default), every frame draws it, as a frame time must include it.
        """
        if self.scene is None:
            raise RenderError("no scene: call set_scene(scene) before render()")
        settings = settings or RenderSettings()
        w, h = int(size[0]), int(size[1])
        if w < 1 or h < 1:
            raise RenderError(f"image size {w}x{h}: both sides must be >= 1")
        ctx = self.ctx
        start = time.perf_counter()
        self.last_pass_ms = {}
        self._mark_time = start
        view = np.asarray(camera.view_matrix(), dtype=np.float64)
        proj = np.asarray(camera.projection_matrix(w / h), dtype=np.float64)
        view_proj = proj @ view
        fog_size = settings.resolved_fog_size((w, h))
        targets = self._ensure_targets((w, h), fog_size, self.KEEP_SCENE_TARGETS if reuse_scene else 1)
        out = framebuffer if framebuffer is not None else targets.out_fbo
        frame = Frame(size=(w, h), fog_size=fog_size, settings=settings, t=float(t), view=view,
                      projection=proj, view_proj=view_proj, inv_view_proj=np.linalg.inv(view_proj),
                      eye=np.asarray(camera.eye, dtype=np.float64), framebuffer=out, targets=targets)
        self._frame = frame
        frame.fog_uniforms = self._fog_uniforms(frame)
        values = self._frame_uniforms(frame)

        # 1. the scene: linear colour and depth (or the same pass, kept from an earlier frame)
        sun_dir, sun_color = self._sun()
        ambient = float(getattr(self.scene, "ambient", 0.55))
        sky = np.asarray(getattr(self.scene, "sky_color", (0.4, 0.58, 0.81)), dtype=np.float64)
        key = self._scene_key(view, proj, sun_dir, sun_color, ambient, sky)
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)   # the later passes count on this state too
        if reuse_scene and targets.key == key:
            frame.scene_reused = True
        else:
            targets.key = None            # until the pass is drawn (a failed draw leaves nothing to reuse)
            targets.fbo.use()
            targets.fbo.viewport = (0, 0, w, h)
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "<"
            targets.fbo.clear(float(sky[0]), float(sky[1]), float(sky[2]), 0.0, depth=1.0)  # alpha: 1 / depth
            self.scene_pass.draw(view_proj, frame.eye, sun_dir, sun_color, (ambient, ambient, ambient))
            targets.key = key
            self.scene_passes += 1
            self._mark("scene")

        # 2. the fog texture (or nothing: the pixel method evaluates in the composite)
        has_design = self.design is not None
        view_kind = settings.view
        if not has_design or view_kind == "scene":
            composite = {"FOG_NONE": True, "VIEW_SCENE": True, "FOG_NONE_LIBRARY": True}
        elif view_kind == "density_slice":
            composite = {"FOG_NONE": True, "VIEW_DENSITY_SLICE": True}
        elif settings.method == "pixel" or (settings.method == "adaptive" and not self._lattice_pays(settings)):
            composite = {"FOG_INLINE": True, f"VIEW_{view_kind.upper()}": True, **fog_eval_define(None, True)}
            if settings.method == "adaptive":
                self.last_refined = 1.0       # every pixel exact: the pixel method's frame
        elif settings.method == "adaptive":
            self._fog_pass(frame, values)
            self._mark("lattice")
            values["u_adaptive_tolerance"] = (float(settings.adaptive_tolerance), float(adaptive.DEPTH_TOLERANCE))
            self._cell_pass(frame, values)
            self._mark("cells")
            shift = settings.adaptive_step.bit_length() - 1
            composite = {"FOG_ADAPTIVE": True, "FOG_LATTICE_SHIFT": shift, f"VIEW_{view_kind.upper()}": True}
            refine = {"FOG_INLINE": True, f"VIEW_{view_kind.upper()}": True, **fog_eval_define(None, True)}
        else:
            self._fog_pass(frame, values, optical_depth=view_kind == "optical_depth")
            self._mark("fog")
            composite = {"FOG_TEXTURE": True, f"VIEW_{view_kind.upper()}": True}
            if settings.bilateral and fog_size != (w, h):
                composite["FOG_BILATERAL"] = True

        if has_design and view_kind == "final" and self._flat_fog_color(frame, values):
            composite["FOG_FLAT_COLOR"] = True
            values["u_fog_rgb"] = tuple(frame.fog_uniforms.get("fog_color_rgb", self.design.fog_color))

        # 3. composite into the output
        prog = self.fog.program("composite", composite)
        out.use()
        out.viewport = (0, 0, w, h)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        targets.color.use(0)
        targets.depth.use(1)
        adaptive_frame = "FOG_ADAPTIVE" in composite
        if self._fog_tex is not None:
            self._fog_tex.use(2)
        inputs = dict(values, u_color=0, u_depth=1, u_fog=2)
        self._prepare(prog, frame, inputs)
        self.fog.fullscreen(prog)
        if adaptive_frame:
            self._refine(frame, refine, inputs)
        ctx.finish()
        end = time.perf_counter()
        if self.profile_passes:   # (the adaptive method's last pass is its refinement)
            self.last_pass_ms["refine" if adaptive_frame else "composite"] = (end - self._mark_time) * 1000.0
        self.last_frame_ms = (end - start) * 1000.0
        check_gl(ctx, "render")

    def _lattice_pays(self, settings: RenderSettings) -> bool:
        """The adaptive method takes its lattice (else it evaluates every pixel, :func:`fogcore.adaptive.lattice_pays`);
        never for the optical-depth view, which shows tau and the lattice holds f."""
        if settings.view == "optical_depth":
            return False
        return settings.adaptive_lattice == "always" or adaptive.lattice_pays(self.shader.description.key)

    def _cell_pass(self, frame: Frame, values: dict) -> None:
        """The adaptive method's cells (``adaptive_cells.frag``) from its lattice in the fog texture:
        which are refined, read back as runs into the instance buffer of the refinement pass."""
        ctx = self.ctx
        lattice = frame.fog_size
        size = (lattice[0] - 1, lattice[1] - 1)
        if self._cells is None or self._cells[0].size != size:
            self._release_cells()
            refine = ctx.texture(size, 1, dtype="f1")
            refine.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._cells = [refine, ctx.framebuffer([refine])]
        fbo = self._cells[1]
        fbo.use()
        fbo.viewport = (0, 0, size[0], size[1])
        self._fog_tex.use(2)
        frame.targets.color.use(0)
        prog = self.fog.program("cells", {"FOG_NONE_LIBRARY": True,
                                          "FOG_LATTICE_SHIFT": frame.settings.adaptive_step.bit_length() - 1})
        self._prepare(prog, frame, dict(values, u_fog=2, u_color=0))
        self.fog.fullscreen(prog)
        flags = np.frombuffer(self._cells[0].read(alignment=1), dtype=np.uint8).reshape(size[1], size[0]) > 127
        self.last_refined = float(flags.mean())
        runs = refined_runs(flags)
        self._refined = len(runs)
        if self._refined:
            if self._refine_buffer is None or self._refine_buffer.size < runs.nbytes:
                if self._refine_buffer is not None:
                    self._refine_buffer.release()
                    for vao in self._refine_vaos.values():
                        vao.release()
                    self._refine_vaos.clear()
                self._refine_buffer = ctx.buffer(reserve=max(runs.nbytes, 6 * size[0] * size[1]))
            self._refine_buffer.write(runs.tobytes())

    def _refine(self, frame: Frame, defines: dict, inputs: dict) -> None:
        """The adaptive method's second pass: the closed form over the quads of the refined cells' runs."""
        self._mark("interpolate")
        if not self._refined:
            return
        shift = frame.settings.adaptive_step.bit_length() - 1
        prog = self.fog.program("refine", dict(defines, FOG_LATTICE_SHIFT=shift))
        self._prepare(prog, frame, inputs)
        vao = self._refine_vaos.get(prog.glo)
        if vao is None:
            vao = self._refine_vaos[prog.glo] = self.ctx.vertex_array(prog, [(self._refine_buffer, "3f/i", "in_run")])
        vao.render(moderngl.TRIANGLES, vertices=6, instances=self._refined)

    def _release_cells(self) -> None:
        if self._cells is not None:
            (next(iter(self._scene_targets.values())).fbo if self._scene_targets
             else self.ctx.detect_framebuffer(0)).use()
            for obj in reversed(self._cells):
                obj.release()
        self._cells = None

    def _mark(self, name: str) -> None:
        """With ``profile_passes``: wait for the GPU and record the time since the last mark as ``name``."""
        if not self.profile_passes:
            return
        self.ctx.finish()
        now = time.perf_counter()
        self.last_pass_ms[name] = (now - self._mark_time) * 1000.0
        self._mark_time = now

    def _flat_fog_color(self, frame: Frame, values: dict) -> bool:
        """True when C_fog is the same for every pixel this frame: no glow, or the sun at least 90
        degrees from every view ray (the glow max(0, u . sun)^exponent is then exactly 0 everywhere).
        The rays of the image are the positive combinations of its four corner rays, so
        u . sun <= 0 at the four corners means u . sun <= 0 at every pixel."""
        uniforms = frame.fog_uniforms or {}
        glow = uniforms.get("fog_inscatter")
        if glow is None or not any(float(v) for v in tuple(glow)[:3]):
            return True
        sun = np.asarray(uniforms.get("fog_sun", (0.0, 1.0, 0.0)), dtype=np.float64)
        ray0, dx, dy = (np.asarray(values[k], dtype=np.float64) for k in ("u_ray0", "u_ray_dx", "u_ray_dy"))
        w, h = frame.size
        corners = [ray0 + x * dx + y * dy for x in (0.0, w) for y in (0.0, h)]
        return all(float(c @ sun) <= 0.0 for c in corners)

    def _fog_pass(self, frame: Frame, values: dict, optical_depth: bool = False, world: bool = False) -> None:
        """Fill the fog texture (f, tau, hit, view depth) for ``frame``, and with ``world`` the
        world-point texture too (only :meth:`read_aux` needs it: a frame skips that write)."""
        ctx = self.ctx
        s = frame.settings
        has_design = self.design is not None
        fw, fh = frame.fog_size
        fbo = self._fog_fbo if world else self._fog_only_fbo
        fbo.use()
        fbo.viewport = (0, 0, fw, fh)
        ctx.disable(moderngl.BLEND)
        method = s.method if s.method != "pixel" else "texture"
        defines = dict(fog_eval_define(s.march_steps, has_design))
        if method == "adaptive":
            defines["FOG_LATTICE_SHIFT"] = s.adaptive_step.bit_length() - 1
        if world:
            defines["FOG_WRITE_WORLD"] = True
        if optical_depth and has_design:
            defines["VIEW_OPTICAL_DEPTH"] = True
        if not has_design:
            defines["FOG_NONE_LIBRARY"] = True
        values = dict(values, u_depth=1)
        if method == "vertex":
            # the geometry's interpolated per-vertex f, then the sky's f where nothing was drawn
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "<"
            fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            prog = self.fog.program("vertex", defines)
            self._prepare(prog, frame, values)
            self.scene_pass.draw_geometry(prog, frame.view_proj, frame.eye)
            ctx.depth_func = "<="
            sky = self.fog.program("sky", defines)
            self._prepare(sky, frame, values)
            self.fog.fullscreen(sky)
            ctx.depth_func = "<"
            ctx.disable(moderngl.DEPTH_TEST)
        else:
            if s.aa and method != "adaptive":
                defines["FOG_AA"] = True
            ctx.disable(moderngl.DEPTH_TEST)
            frame.targets.depth.use(1)
            prog = self.fog.program("texture", defines)
            self._prepare(prog, frame, values)
            self.fog.fullscreen(prog)
        frame.fog_valid = True
        frame.world_valid = world

    # --- readback ------------------------------------------------------------

    @property
    def frame(self) -> Frame | None:
        """What the last frame used (matrices, eye, sizes, settings), or None before the first."""
        return self._frame

    def _need_frame(self) -> Frame:
        if self._frame is None:
            raise RenderError("nothing rendered yet: call render() first")
        return self._frame

    def read_image(self) -> np.ndarray:
        """The last frame as (h, w, 3) uint8 sRGB, row 0 = top of the image."""
        frame = self._need_frame()
        w, h = frame.size
        data = frame.framebuffer.read(viewport=(0, 0, w, h), components=3, alignment=1)
        return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()

    def read_depth(self) -> np.ndarray:
        """The last frame's window depth (h, w) float32 in [0, 1] (1: nothing hit), row 0 = top."""
        frame = self._need_frame()
        w, h = frame.size
        data = frame.targets.depth.read(alignment=4)
        return np.frombuffer(data, dtype=np.float32).reshape(h, w)[::-1].copy()

    def read_aux(self) -> dict:
        """The last frame's fog texture: ``fog_world`` (fh, fw, 3) float32 (NaN where no hit),
        ``fog_transmittance`` (fh, fw) float32 and ``eye`` (3,) float32; row 0 = top.

        For a frame that drew no fog texture (the pixel method, the scene and slice views)
        it is computed now from the frame's depth map, with the same closed form.
        """
        frame = self._need_frame()
        if not frame.world_valid:
            self._fog_pass(frame, self._frame_uniforms(frame), world=True)
            self.ctx.finish()
        fw, fh = frame.fog_size
        fog = np.frombuffer(self._fog_tex.read(alignment=4), dtype=np.float32).reshape(fh, fw, 4)[::-1]
        world = np.frombuffer(self._world_tex.read(alignment=4), dtype=np.float32).reshape(fh, fw, 4)[::-1]
        points = np.where(world[..., 3:4] > 0.5, world[..., :3], np.nan).astype(np.float32)
        return {"fog_world": points.copy(), "fog_transmittance": fog[..., 0].copy(),
                "eye": frame.eye.astype(np.float32)}

    def pick(self, x: int, y: int):
        """The world point (3,) float64 under pixel (x, y) (from the top-left) of the last frame, or None (sky)."""
        frame = self._need_frame()
        w, h = frame.size
        if not (0 <= x < w and 0 <= y < h):
            return None
        gl_y = h - 1 - int(y)
        data = frame.targets.fbo.read(viewport=(int(x), gl_y, 1, 1), components=1, attachment=-1, dtype="f4")
        d = float(np.frombuffer(data, dtype=np.float32)[0])
        if d >= 1.0:
            return None
        ndc = np.array([(x + 0.5) / w * 2 - 1, (gl_y + 0.5) / h * 2 - 1, 2 * d - 1, 1.0])
        p = frame.inv_view_proj @ ndc
        return p[:3] / p[3]

    # --- lifetime ------------------------------------------------------------

    def release(self) -> None:
        """Free every GL object (call with the context current).

        Framebuffer 0 is bound first: moderngl rebinds the last framebuffer used when it
        makes a new one, which must not be one of ours once they are deleted.
        """
        self._release_cells()
        for vao in self._refine_vaos.values():
            vao.release()
        self._refine_vaos.clear()
        if self._refine_buffer is not None:
            self._refine_buffer.release()
            self._refine_buffer = None
        if self._scene_targets:
            self.ctx.detect_framebuffer(0).use()
        for targets in self._scene_targets.values():
            targets.release()
        self._scene_targets.clear()
        for obj in (self._fog_fbo, self._fog_only_fbo, self._fog_tex, self._world_tex, self._fog_depth):
            if obj is not None:
                obj.release()
        self._fog_fbo = self._fog_only_fbo = self._fog_tex = self._world_tex = self._fog_depth = None
        self._fog_size = None
        self.scene_pass.release()
        self.fog.release()
        self._frame = None
