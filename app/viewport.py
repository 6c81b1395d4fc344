"""The live viewport: a QOpenGLWidget driving fogcore.render through moderngl on Qt's context.

Until :mod:`fogcore.render` is importable it shows a ground grid, the potentials'
gizmos and a "renderer not available" notice (with the import error) instead.
Controls are in app/CONTROLS.md: left drag orbits (in fly mode: looks), middle or
shift+left pans, wheel zooms; left-drag a gizmo's handle moves it on a
camera-facing plane (X/Y/Z while dragging: along that axis, Shift+X/Y/Z: in the
plane across it, Ctrl: along the main axis of the move, Esc: cancel). F frames the
scene, Tab toggles fly mode, WASD/QE fly, 1-9 go to the scene's cameras.

Frames: every repaint request goes through :meth:`Viewport.request_frame`: it sets
the readout there and then (a label changed inside paintGL would make Qt compose the
whole window a second time) and calls ``update()``, which Qt coalesces into one
frame per event-loop turn, together with the panels' repaints. While a continuous
edit (:attr:`Document.merging`) or a camera move is in progress, and the
"interactive preview" view setting is on, frames are previews (:mod:`app.preview`);
when input stops, one full-quality frame follows, rendered exactly as without
previews. paintGL records its phases in :attr:`Viewport.timings` (ms).

A frame whose camera, size and scene are those of the last frame of its size (a slider or
gizmo edit changes only the fog) keeps that frame's scene pass (:attr:`Viewport.reuse_scene`,
``FogRenderer.render(..., reuse_scene=True)``): the renderer compares the camera matrices, the
size and the scene itself and redraws the pass on any change, so the image is the same to the bit.
"""
from __future__ import annotations

import dataclasses
import time
import traceback

import numpy as np
from PySide6.QtCore import QElapsedTimer, Qt, QTimer, Signal
from PySide6.QtGui import QSurfaceFormat
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QApplication, QLabel

from .camera import CameraController
from .document import term_label
from .overlays import AXIS_NAMES, OverlayRenderer, ground_grid, handle_field, handle_position
from .preview import IDLE_MS, PreviewBuffer, PreviewScale, preview_settings, preview_size

FLY_KEYS = {Qt.Key_W: (1, 0, 0), Qt.Key_S: (-1, 0, 0), Qt.Key_D: (0, 1, 0), Qt.Key_A: (0, -1, 0),
            Qt.Key_E: (0, 0, 1), Qt.Key_Q: (0, 0, -1)}
AXIS_KEYS = {Qt.Key_X: 0, Qt.Key_Y: 1, Qt.Key_Z: 2}
HANDLE_PIXELS = 12
VIEW_NAMES = {"final": "final image", "transmittance": "transmittance f", "optical_depth": "optical depth",
              "density_slice": "density slice", "scene": "scene only"}


def default_format() -> QSurfaceFormat:
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.CoreProfile)
    fmt.setDepthBufferSize(24)
    return fmt


class Viewport(QOpenGLWidget):
    frame_rendered = Signal(float)   # ms of the last paintGL (emitted inside it, the context current)
    status_message = Signal(str)
    camera_bookmark = Signal(str)    # the name of the scene camera a number key went to

    def __init__(self, document, parent=None):
        super().__init__(parent)
        self.setFormat(default_format())
        self.document = document
        self.camera = CameraController()
        self.setFocusPolicy(Qt.StrongFocus)
        self.setMinimumSize(320, 240)
        self.ctx = None
        self.renderer = None
        self.renderer_error = ""
        self.overlays = None
        self.preview = None
        self.preview_scale = PreviewScale()
        self.last_frame_ms = 0.0
        self.last_quality = ""        # "preview" or "full": the last frame painted
        self.reuse_scene = True       # fog-only changes keep the scene pass (False: redraw it every frame)
        self.last_scene_reused = False  # the last frame kept its scene pass
        self.timings = {}             # ms per phase of the last frame (design, render, blit, depth, overlays)
        self.frames = 0
        self._ms = {"preview": 0.0, "full": 0.0}
        self._fog_ms = {"preview": 0.0, "full": 0.0}
        self._design_dirty = True
        self._scene_dirty = True
        self._scene_serial = 0
        self._settings_key = self._settings = None
        self._fbo_key = self._fbo = None
        self._place_index = -1
        self._drag = None
        self._last_pos = None
        self._camera_drag = False
        self._keys = set()
        self._live = False            # interactive input within the last IDLE_MS: previews
        self._painting = False
        self._fly_clock = QElapsedTimer()
        self._fly_timer = QTimer(self)
        self._fly_timer.setInterval(16)
        self._fly_timer.timeout.connect(self._fly_step)
        self._idle_timer = QTimer(self)    # input stopped: the full-quality frame
        self._idle_timer.setSingleShot(True)
        self._idle_timer.setInterval(IDLE_MS)
        self._idle_timer.timeout.connect(self._on_idle)
        self._readout_timer = QTimer(self)  # the readout's exact figures, once frames stop
        self._readout_timer.setSingleShot(True)
        self._readout_timer.setInterval(IDLE_MS + 100)
        self._readout_timer.timeout.connect(self._refresh_readout)

        self.notice = QLabel(self)
        self.notice.setStyleSheet("QLabel { background: rgba(0,0,0,150); color: #fff; padding: 8px; }")
        self.notice.setWordWrap(True)
        self.notice.hide()
        self.readout = QLabel(self)
        self.readout.setStyleSheet("QLabel { background: rgba(0,0,0,110); color: #fff; padding: 2px 6px; }")
        self.readout.move(6, 6)

        document.changed.connect(self._on_design_change)
        document.scene_changed.connect(self._on_scene_change)
        document.selection_changed.connect(lambda _i: self.request_frame())
        document.view_changed.connect(lambda _v: self.request_frame())
        document.place_requested.connect(self.begin_place)
        document.edit_finished.connect(self.end_input)
        if document.scene is not None:
            self.frame_scene()

    # --- frame requests, previews ----------------------------------------------

    def request_frame(self) -> None:
        """Ask for a repaint. Qt makes one frame of all the update() calls of an event-loop turn; the
        readout is set here, not in paintGL, so that the label and the frame are composed together."""
        self._refresh_readout(self._next_quality(), frame_coming=True)
        self.update()

    @property
    def progressive(self) -> bool:
        return bool(self.document.view.get("progressive", True))

    def _next_quality(self) -> str:
        """What the next frame will be: a preview while input is live or a continuous edit changes
        the design (a slider or gizmo drag, :attr:`Document.merging`), else full quality."""
        if self.renderer is None or self.document.scene is None or not self.progressive:
            return "full"
        return "preview" if self._live or (self._design_dirty and self.document.merging) else "full"

    @property
    def refined(self) -> bool:
        """The frame on screen is the full-quality one and no input is live (nothing more will come)."""
        return self.last_quality == "full" and not self._live

    def note_input(self) -> None:
        """Interactive input (a continuous edit, a camera move): previews until IDLE_MS without input."""
        self._live = True
        self._idle_timer.start()

    def end_input(self) -> None:
        """The drag or edit ended: the full-quality frame now (if the last one was a preview)."""
        self._idle_timer.stop()
        self._on_idle()

    def _on_idle(self) -> None:
        self._live = False
        if self.last_quality == "preview":
            self.request_frame()
        else:
            self._refresh_readout(self._next_quality())

    # --- GL ------------------------------------------------------------------

    def initializeGL(self) -> None:  # noqa: N802
        import moderngl

        self.ctx = moderngl.create_context()
        try:
            from fogcore.render import FogRenderer

            self.renderer = FogRenderer(self.ctx)
        except Exception as error:  # noqa: BLE001 - any failure must leave a usable editor
            self.renderer = None
            self.renderer_error = f"{type(error).__name__}: {error}"
        self.overlays = OverlayRenderer(self.ctx)
        self.preview = PreviewBuffer(self.ctx)
        self._design_dirty = self._scene_dirty = True
        self._fbo_key = None
        self._show_notice()

    def _show_notice(self) -> None:
        if self.renderer is None:
            self.notice.setText("Renderer not available: the fog is not drawn (the design can still be edited, "
                                f"and the gizmos are shown over a ground grid).\n{self.renderer_error}")
            self.notice.show()
        elif self.renderer_error:
            self.notice.setText(f"Render failed: {self.renderer_error}")
            self.notice.show()
        else:
            self.notice.hide()
        self._place_notice()

    def _place_notice(self) -> None:
        self.notice.setFixedWidth(max(self.width() - 24, 100))
        self.notice.adjustSize()
        self.notice.move(12, self.height() - self.notice.height() - 12)

    def resizeGL(self, w, h) -> None:  # noqa: N802
        self._place_notice()

    def render_settings(self):
        """The full-quality RenderSettings of the view settings (made, and validated, once per change)."""
        from fogcore.render import RenderSettings

        v = self.document.view
        key = (v["method"], v["fog_size"], v["aa"], v["bilateral"], v["view"], v["slice_axis"], v["slice_value"])
        if key != self._settings_key:
            self._settings = RenderSettings(method=key[0], fog_size=key[1], aa=key[2], bilateral=key[3],
                                            view=key[4], slice_axis=key[5], slice_value=key[6])
            self._settings_key = key
        return self._settings

    def _framebuffer(self, size):
        key = (self.defaultFramebufferObject(), size)
        if key != self._fbo_key:
            self._fbo = self.ctx.detect_framebuffer(key[0])
            self._fbo_key = key
        return self._fbo

    def frame_size(self) -> tuple[int, int]:
        ratio = self.devicePixelRatioF()
        return max(int(self.width() * ratio), 1), max(int(self.height() * ratio), 1)

    def paintGL(self) -> None:  # noqa: N802
        self._painting = True
        try:
            self._paint()
        finally:
            self._painting = False

    def _paint(self) -> None:
        start = time.perf_counter()
        timings = {}
        size = self.frame_size()
        fbo = self._framebuffer(size)
        fbo.use()
        cam = self.camera.camera()
        quality = self._next_quality()
        if quality == "preview" and self._design_dirty and self.document.merging:
            self.note_input()  # a slider or gizmo drag: previews until it stops
        grid = None
        rendered = False
        if self.renderer is not None and self.document.scene is not None:
            try:
                if self._scene_dirty and self.document.scene is not None:
                    self.renderer.set_scene(self.document.scene)
                    self._scene_serial += 1
                self._scene_dirty = False
                if self._design_dirty:
                    t = time.perf_counter()
                    self.renderer.set_design(self.document.design)
                    self._design_dirty = False
                    timings["design"] = (time.perf_counter() - t) * 1000
                settings = self.render_settings()
                t_now = self.document.view.get("t", 0.0)
                t = time.perf_counter()
                if quality == "preview":
                    scale = self.preview_scale.value
                    small = preview_size(size, scale)
                    target = self.preview.target(small)
                    self.renderer.render(cam, small, preview_settings(settings, scale), t=t_now,
                                         framebuffer=target, reuse_scene=self.reuse_scene)
                    timings["render"] = (time.perf_counter() - t) * 1000
                    t = time.perf_counter()
                    self.preview.blit(fbo, size)
                    timings["blit"] = (time.perf_counter() - t) * 1000
                else:
                    self.renderer.render(cam, size, settings, t=t_now, framebuffer=fbo,
                                         reuse_scene=self.reuse_scene)
                    timings["render"] = (time.perf_counter() - t) * 1000
                rendered = True
                self.last_scene_reused = self.renderer.frame.scene_reused
                if self.renderer_error:
                    self.renderer_error = ""
                    self._show_notice()
            except Exception as error:  # noqa: BLE001
                message = f"{type(error).__name__}: {error}"
                if message != self.renderer_error:
                    self.renderer_error = message
                    traceback.print_exc()
                    self._show_notice()
        t = time.perf_counter()
        if not rendered:
            self.last_scene_reused = False
        if rendered:
            # the scene's depth for the gizmos: read again only when the camera, size or scene changed
            key = (self.renderer.frame.size, tuple(cam.eye), tuple(cam.target), cam.fov_y, cam.near, cam.far,
                   self._scene_serial)
            if key != self.overlays.depth_key():
                self.overlays.set_scene_depth(self.renderer.read_depth(), key)
        else:
            quality = "full"
            self.overlays.set_scene_depth(None)
            c = self.document.design.fog_color
            fbo.use()
            fbo.viewport = (0, 0, size[0], size[1])
            self.ctx.clear(c[0] * 0.5, c[1] * 0.5, c[2] * 0.55, 1.0, depth=1.0)
            grid = ground_grid(self.camera.target * np.array([1, 0, 1]), max(self.camera.distance * 2, 10))
        timings["depth"] = (time.perf_counter() - t) * 1000
        t = time.perf_counter()
        aspect = size[0] / size[1]
        mvp = np.asarray(cam.projection_matrix(aspect), float) @ np.asarray(cam.view_matrix(), float)
        self.overlays.draw(fbo, mvp, self.document.design, self.document.selected, grid, size=size,
                           near_far=(cam.near, cam.far), constraint=self.constraint())
        timings["overlays"] = (time.perf_counter() - t) * 1000
        self.last_frame_ms = (time.perf_counter() - start) * 1000
        timings["total"] = self.last_frame_ms
        self.timings = timings
        self.last_quality = quality
        if quality == "preview":
            timings["scale"] = self.preview_scale.value
            self.preview_scale.update(self.last_frame_ms)
        self._ms[quality] = self.last_frame_ms
        self._fog_ms[quality] = getattr(self.renderer, "last_frame_ms", 0.0) if rendered else 0.0
        self.frames += 1
        self._readout_timer.start()
        self.frame_rendered.emit(self.last_frame_ms)

    def read_frame(self) -> np.ndarray:
        """The last frame as painted, (h, w, 4) uint8 RGBA, row 0 = top; unlike grabFramebuffer()
        it does not render again. Callable from a ``frame_rendered`` slot or outside paintGL."""
        size = self.frame_size()
        inside = self._painting
        if not inside:
            self.makeCurrent()
        try:
            data = self._framebuffer(size).read(viewport=(0, 0, size[0], size[1]), components=4, alignment=1)
        finally:
            if not inside:
                self.doneCurrent()
        return np.frombuffer(data, np.uint8).reshape(size[1], size[0], 4)[::-1].copy()

    def readout_text(self, quality: str | None = None) -> str:
        quality = quality or self.last_quality or "full"
        text = f"{quality}  {self._ms[quality]:.1f} ms"
        if quality == "preview":
            text = f"preview 1/{self.preview_scale.value}  {self._ms[quality]:.1f} ms"
        if self._fog_ms[quality]:
            text += f" (render {self._fog_ms[quality]:.1f} ms)"
        view = self.document.view
        text += f"  {VIEW_NAMES.get(view['view'], view['view'])}"  # the view, not "final" quality
        if view["view"] == "density_slice":
            text += f" {view['slice_axis']} = {view['slice_value']:g} m"
        if self.camera.fly:
            text += f"  fly {self.camera.speed:g} m/s"
        if self._place_index >= 0:
            text += "  click a surface to place"
        axes = self.constraint_axes()
        if axes:
            text += "  along " + AXIS_NAMES[axes[0]] if len(axes) == 1 else \
                "  in " + "".join(AXIS_NAMES[a] for a in axes)
        return text

    def _refresh_readout(self, quality: str | None = None, frame_coming: bool = False) -> None:
        """Set the readout (outside paintGL: a label changed there would compose the window twice).

        The label shrinks only when a frame is coming anyway: a smaller label uncovers viewport
        pixels, and Qt repaints them by calling paintGL, a whole frame rendered again for a label."""
        text = self.readout_text(quality)
        if text != self.readout.text():
            self.readout.setText(text)
            hint = self.readout.sizeHint()
            if frame_coming:
                self.readout.resize(hint)
            else:
                self.readout.resize(max(hint.width(), self.readout.width()), max(hint.height(), self.readout.height()))

    # --- model -----------------------------------------------------------------

    def _on_design_change(self, _design) -> None:
        self._design_dirty = True
        self.request_frame()

    def _on_scene_change(self, _scene) -> None:
        self._scene_dirty = True
        self.frame_scene()
        self.request_frame()

    def frame_scene(self) -> None:
        scene = self.document.scene
        bounds = getattr(scene, "bounds", None) if scene is not None else None
        default = getattr(scene, "default_camera", None) if scene is not None else None
        if default is not None and isinstance(default, str):
            default = getattr(scene, "cameras", {}).get(default)
        if default is not None:
            self.go_to_camera(default)
        elif bounds is not None:
            lo, hi = (np.asarray(b, float) for b in bounds)
            self.camera.frame(lo, hi)
        self.request_frame()

    def frame_all(self) -> None:
        """Frame the scene's bounds (or the potentials when there is no scene)."""
        scene = self.document.scene
        bounds = getattr(scene, "bounds", None) if scene is not None else None
        if bounds is not None:
            lo, hi = (np.asarray(b, float) for b in bounds)
        else:
            pts = [handle_position(t) for t in self.document.design.terms]
            pts = [p for p in pts if p is not None] or [np.zeros(3)]
            lo, hi = np.min(pts, axis=0) - 10, np.max(pts, axis=0) + 10
        self.camera.frame(lo, hi)
        self.request_frame()

    def go_to_camera(self, cam) -> None:
        self.camera.set_look(cam.eye, cam.target, getattr(cam, "fov_y", None), getattr(cam, "near", None),
                             getattr(cam, "far", None))
        self.request_frame()

    def go_to_camera_index(self, index: int) -> bool:
        """Jump to the scene's index-th camera (keys 1-9); False if there is none."""
        cameras = list((getattr(self.document.scene, "cameras", None) or {}).items())
        if 0 <= index < len(cameras):
            name, cam = cameras[index]
            self.go_to_camera(cam)
            self.camera_bookmark.emit(name)
            return True
        return False

    # --- picking -----------------------------------------------------------------

    def pick(self, x: float, y: float):
        """World point under widget pixel (x, y): the renderer's depth, else the ground plane y = 0."""
        if self.renderer is not None and not self.renderer_error and self.renderer.frame is not None:
            fw, fh = self.renderer.frame.size  # a preview frame is smaller than the widget
            try:
                self.makeCurrent()
                point = self.renderer.pick(int(x * fw / max(self.width(), 1)), int(y * fh / max(self.height(), 1)))
            finally:
                self.doneCurrent()
            if point is not None:
                return np.asarray(point, float)
        origin, direction = self.camera.ray(x, y, self.width(), self.height())
        if abs(direction[1]) > 1e-9:
            t = -origin[1] / direction[1]
            if t > 0:
                return origin + t * direction
        return None

    def begin_place(self, index: int) -> None:
        self._place_index = index
        self.setCursor(Qt.CrossCursor)
        self.status_message.emit("Click a surface in the viewport to place the term (Esc cancels)")
        self.request_frame()

    def handle_at(self, x, y) -> int:
        best, best_d = -1, HANDLE_PIXELS ** 2
        for i, term in enumerate(self.document.design.terms):
            pos = handle_position(term)
            if pos is None:
                continue
            screen = self.camera.project(pos, self.width(), self.height())
            if screen is None:
                continue
            d = (screen[0] - x) ** 2 + (screen[1] - y) ** 2
            if d <= best_d or (i == self.document.selected and d <= HANDLE_PIXELS ** 2):
                best, best_d = i, d
        return best

    # --- mouse and keys ------------------------------------------------------------

    def mousePressEvent(self, event):  # noqa: N802
        pos = event.position()
        self._last_pos = pos
        if event.button() == Qt.LeftButton and self._place_index >= 0:
            self._place(pos.x(), pos.y())
            return
        if event.button() == Qt.LeftButton and not event.modifiers() & Qt.ShiftModifier:
            hit = self.handle_at(pos.x(), pos.y())
            if hit >= 0:
                self.document.select(hit)
                term = self.document.design.terms[hit]
                start = handle_position(term)
                normal = -self.camera.back
                origin, direction = self.camera.ray(pos.x(), pos.y(), self.width(), self.height())
                hit_point = _ray_plane(origin, direction, start, normal)
                grab = (hit_point - start) if hit_point is not None else np.zeros(3)
                self._drag = {"index": hit, "start": start, "normal": normal, "grab": grab,
                              "lock": None, "dominant": None, "pos": (pos.x(), pos.y())}

    def mouseMoveEvent(self, event):  # noqa: N802
        pos = event.position()
        if self._last_pos is None:
            return
        dx, dy = pos.x() - self._last_pos.x(), pos.y() - self._last_pos.y()
        self._last_pos = pos
        buttons = event.buttons()
        if self._drag is not None and buttons & Qt.LeftButton:
            self._drag_to(pos.x(), pos.y(), bool(event.modifiers() & Qt.ControlModifier), False)
            return
        if buttons & Qt.MiddleButton or (buttons & Qt.LeftButton and event.modifiers() & Qt.ShiftModifier):
            self.camera.pan(dx, dy, self.height())
        elif buttons & Qt.LeftButton:
            self.camera.orbit(dx, dy)
        elif buttons & Qt.RightButton:
            self.camera.zoom(-dy / 20)
        else:
            return
        self._camera_drag = True
        self.note_input()
        self.request_frame()

    def mouseReleaseEvent(self, event):  # noqa: N802
        if self._drag is not None:
            self._drag_to(event.position().x(), event.position().y(),
                          bool(event.modifiers() & Qt.ControlModifier), True)
            self._drag = None
            self.request_frame()
        if self._camera_drag:
            self._camera_drag = False
            self.end_input()
        self._last_pos = None

    def wheelEvent(self, event):  # noqa: N802
        steps = event.angleDelta().y() / 120
        if self.camera.fly and event.modifiers() & Qt.ControlModifier:
            self.set_fly_speed(self.camera.speed * (1.25 ** steps))
        else:
            self.camera.zoom(steps)
            self.note_input()
        self.request_frame()

    def set_fly_speed(self, speed: float) -> None:
        self.camera.speed = float(min(max(speed, 0.1), 10000))
        self.request_frame()

    def set_fly(self, on: bool) -> None:
        self.camera.fly = bool(on)
        self.request_frame()

    def keyPressEvent(self, event):  # noqa: N802
        key = event.key()
        if key == Qt.Key_Escape and self._drag is not None:
            self.cancel_drag()
        elif key == Qt.Key_Escape and self._place_index >= 0:
            self._place_index = -1
            self.unsetCursor()
            self.request_frame()
        elif key in AXIS_KEYS and self._drag is not None and not event.isAutoRepeat():
            plane = bool(event.modifiers() & Qt.ShiftModifier)
            self.set_drag_lock(AXIS_KEYS[key], plane)
        elif key == Qt.Key_F:
            self.frame_all()
        elif key == Qt.Key_Tab:
            self.set_fly(not self.camera.fly)
        elif Qt.Key_1 <= key <= Qt.Key_9 and not event.modifiers() & (Qt.ControlModifier | Qt.AltModifier):
            if not self.go_to_camera_index(key - Qt.Key_1):
                super().keyPressEvent(event)
        elif key in FLY_KEYS and self.camera.fly and not event.isAutoRepeat():
            self._keys.add(key)
            if not self._fly_timer.isActive():
                self._fly_clock.start()
                self._fly_timer.start()
        else:
            super().keyPressEvent(event)

    def focusNextPrevChild(self, _next):  # noqa: N802 - keep Tab for fly mode
        return False

    def keyReleaseEvent(self, event):  # noqa: N802
        if not event.isAutoRepeat():
            self._keys.discard(event.key())
        if not self._keys and self._fly_timer.isActive():
            self._fly_timer.stop()
            self.end_input()

    def _fly_step(self) -> None:
        dt = min(self._fly_clock.restart() / 1000.0, 0.1)
        move = np.sum([FLY_KEYS[k] for k in self._keys], axis=0) if self._keys else np.zeros(3)
        fast = 4.0 if QApplication.keyboardModifiers() & Qt.ShiftModifier else 1.0
        self.camera.fly_move(move[0] * fast, move[1] * fast, move[2] * fast, dt)
        self.note_input()
        self.request_frame()

    # --- edits ---------------------------------------------------------------------

    def _place(self, x, y) -> None:
        index = self._place_index
        self._place_index = -1
        self.unsetCursor()
        point = self.pick(x, y)
        terms = self.document.design.terms
        if point is None or not (0 <= index < len(terms)):
            self.status_message.emit("Nothing there to place on")
            self.request_frame()
            return
        term = terms[index]
        value = tuple(round(float(v), 4) for v in point)
        self.document.edit_term(index, f"Place {term_label(term, index)}", **{handle_field(term): value})
        self.status_message.emit(f"Placed {term_label(term, index)} at {value}")

    def constraint_axes(self) -> tuple:
        """The world axes the current drag is held to: (a,) along an axis, (a, b) in a plane, () free."""
        drag = self._drag
        if drag is None:
            return ()
        if drag["lock"] is not None:
            axis, plane = drag["lock"]
            return tuple(a for a in range(3) if a != axis) if plane else (axis,)
        return (drag["dominant"],) if drag["dominant"] is not None else ()

    def constraint(self):
        """(origin, axes) of the guides to draw for the current drag, or None."""
        axes = self.constraint_axes()
        return (self._drag["start"], axes) if axes else None

    def set_drag_lock(self, axis: int, plane: bool = False) -> None:
        """During a drag: hold it to ``axis`` (or, with ``plane``, to the plane across it); again: free."""
        drag = self._drag
        if drag is None:
            return
        drag["lock"] = None if drag["lock"] == (axis, plane) else (axis, plane)
        self._drag_to(*drag["pos"], False, False)
        self._refresh_readout()
        self.request_frame()

    def cancel_drag(self) -> None:
        """Esc during a drag: the handle goes back and the drag leaves no undo step."""
        drag = self._drag
        if drag is None:
            return
        index = drag["index"]
        term = self.document.design.terms[index]
        value = tuple(float(v) for v in drag["start"])
        terms = list(self.document.design.terms)
        terms[index] = dataclasses.replace(term, **{handle_field(term): value})
        self.document.cancel_edit(dataclasses.replace(self.document.design, terms=tuple(terms)),
                                  f"Move {term_label(term, index)}", (index, "drag"))
        self._drag = None
        self.request_frame()

    def drag_target(self, x, y, dominant: bool):
        """Where the dragged handle goes for the mouse at (x, y), under the drag's constraint."""
        drag = self._drag
        start, grab = drag["start"], drag["grab"]
        origin, direction = self.camera.ray(x, y, self.width(), self.height())
        drag["dominant"] = None
        if drag["lock"] is not None:
            axis, plane = drag["lock"]
            a = np.zeros(3)
            a[axis] = 1.0
            if plane:  # the plane through the grabbed point across the axis
                hit = _ray_plane(origin, direction, start + grab, a)
                return None if hit is None else hit - grab
            s = _ray_line(origin, direction, start + grab, a)
            return None if s is None else start + s * a
        hit = _ray_plane(origin, direction, start, drag["normal"])
        if hit is None:
            return None
        new = hit - grab
        if dominant:
            delta = new - start
            axis = int(np.argmax(np.abs(delta)))
            drag["dominant"] = axis
            new = start.copy()
            new[axis] += delta[axis]
        return new

    def _drag_to(self, x, y, axis_only: bool, final: bool) -> None:
        drag = self._drag
        drag["pos"] = (x, y)
        new = self.drag_target(x, y, axis_only)
        if new is not None:
            index = drag["index"]
            term = self.document.design.terms[index]
            value = tuple(round(float(v), 4) for v in new)
            self.document.edit_term(index, f"Move {term_label(term, index)}", merge=(index, "drag"),
                                    **{handle_field(term): value})
        if final:
            self.document.end_merge()


def _ray_plane(origin, direction, point, normal):
    denom = float(np.dot(direction, normal))
    if abs(denom) < 1e-9:
        return None
    t = float(np.dot(np.asarray(point) - origin, normal)) / denom
    return origin + t * direction if t > 0 else None


def _ray_line(origin, direction, point, axis):
    """Parameter s of the point ``point + s axis`` nearest the ray (unit vectors); None if they are parallel."""
    b = float(np.dot(axis, direction))
    denom = 1.0 - b * b
    if denom < 1e-6:
        return None
    w = np.asarray(point, float) - origin
    return (b * float(np.dot(direction, w)) - float(np.dot(axis, w))) / denom
