"""The live viewport: a QOpenGLWidget driving fogcore.render through moderngl on Qt's context.

Until :mod:`fogcore.render` is importable it shows a ground grid, the potentials'
gizmos and a "renderer not available" notice (with the import error) instead.
Mouse: left drag orbits (in fly mode: looks), middle or shift+left pans, wheel
zooms; left-drag a gizmo's handle moves it on a camera-facing plane (hold Ctrl
to keep to the main world axis of the move). F frames the scene, Tab toggles
fly mode, WASD/QE fly.
"""
from __future__ import annotations

import time
import traceback

import numpy as np
from PySide6.QtCore import QElapsedTimer, Qt, QTimer, Signal
from PySide6.QtGui import QSurfaceFormat
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QLabel

from .camera import CameraController
from .document import term_label
from .overlays import OverlayRenderer, ground_grid, handle_field, handle_position

FLY_KEYS = {Qt.Key_W: (1, 0, 0), Qt.Key_S: (-1, 0, 0), Qt.Key_D: (0, 1, 0), Qt.Key_A: (0, -1, 0),
            Qt.Key_E: (0, 0, 1), Qt.Key_Q: (0, 0, -1)}
HANDLE_PIXELS = 12


def default_format() -> QSurfaceFormat:
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.CoreProfile)
    fmt.setDepthBufferSize(24)
    return fmt


class Viewport(QOpenGLWidget):
    frame_rendered = Signal(float)   # ms of the last render call
    status_message = Signal(str)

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
        self.last_frame_ms = 0.0
        self.frames = 0
        self._design_dirty = True
        self._scene_dirty = True
        self._place_index = -1
        self._drag = None
        self._last_pos = None
        self._keys = set()
        self._fly_clock = QElapsedTimer()
        self._fly_timer = QTimer(self)
        self._fly_timer.setInterval(16)
        self._fly_timer.timeout.connect(self._fly_step)

        self.notice = QLabel(self)
        self.notice.setStyleSheet("QLabel { background: rgba(0,0,0,150); color: #fff; padding: 8px; }")
        self.notice.setWordWrap(True)
        self.notice.hide()
        self.readout = QLabel(self)
        self.readout.setStyleSheet("QLabel { background: rgba(0,0,0,110); color: #fff; padding: 2px 6px; }")
        self.readout.move(6, 6)

        document.changed.connect(self._on_design_change)
        document.scene_changed.connect(self._on_scene_change)
        document.selection_changed.connect(lambda _i: self.update())
        document.view_changed.connect(lambda _v: self.update())
        document.place_requested.connect(self.begin_place)
        if document.scene is not None:
            self.frame_scene()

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
        self._design_dirty = self._scene_dirty = True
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
        from fogcore.render import RenderSettings

        v = self.document.view
        return RenderSettings(method=v["method"], fog_size=v["fog_size"], aa=v["aa"], bilateral=v["bilateral"],
                              view=v["view"], slice_axis=v["slice_axis"], slice_value=v["slice_value"])

    def paintGL(self) -> None:  # noqa: N802
        start = time.perf_counter()
        fbo = self.ctx.detect_framebuffer(self.defaultFramebufferObject())
        fbo.use()
        ratio = self.devicePixelRatioF()
        size = (max(int(self.width() * ratio), 1), max(int(self.height() * ratio), 1))
        cam = self.camera.camera()
        grid = None
        rendered = False
        if self.renderer is not None:
            try:
                if self._scene_dirty and self.document.scene is not None:
                    self.renderer.set_scene(self.document.scene)
                self._scene_dirty = False
                if self._design_dirty:
                    self.renderer.set_design(self.document.design)
                    self._design_dirty = False
                self.renderer.render(cam, size, self.render_settings(), t=self.document.view.get("t", 0.0),
                                     framebuffer=fbo)
                rendered = True
                if self.renderer_error:
                    self.renderer_error = ""
                    self._show_notice()
            except Exception as error:  # noqa: BLE001
                message = f"{type(error).__name__}: {error}"
                if message != self.renderer_error:
                    self.renderer_error = message
                    traceback.print_exc()
                    self._show_notice()
        if not rendered:
            c = self.document.design.fog_color
            self.ctx.clear(c[0] * 0.5, c[1] * 0.5, c[2] * 0.55, 1.0, depth=1.0)
            grid = ground_grid(self.camera.target * np.array([1, 0, 1]), max(self.camera.distance * 2, 10))
        fbo.use()
        aspect = size[0] / size[1]
        mvp = self.camera.projection_matrix(aspect) @ self.camera.view_matrix()
        self.overlays.draw(fbo, mvp, self.document.design, self.document.selected, grid)
        self.last_frame_ms = (time.perf_counter() - start) * 1000
        gpu_ms = getattr(self.renderer, "last_frame_ms", None) if rendered else None
        self.frames += 1
        text = f"{self.last_frame_ms:.1f} ms"
        if gpu_ms:
            text += f" (fog {gpu_ms:.1f} ms)"
        text += f"  {self.document.view['view']}"
        if self.camera.fly:
            text += f"  fly {self.camera.speed:g} m/s"
        if self._place_index >= 0:
            text += "  click a surface to place"
        self.readout.setText(text)
        self.readout.adjustSize()
        self.frame_rendered.emit(self.last_frame_ms)

    # --- model -----------------------------------------------------------------

    def _on_design_change(self, _design) -> None:
        self._design_dirty = True
        self.update()

    def _on_scene_change(self, _scene) -> None:
        self._scene_dirty = True
        self.frame_scene()
        self.update()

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
        self.update()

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
        self.update()

    def go_to_camera(self, cam) -> None:
        self.camera.set_look(cam.eye, cam.target, getattr(cam, "fov_y", None), getattr(cam, "near", None),
                             getattr(cam, "far", None))
        self.update()

    # --- picking -----------------------------------------------------------------

    def pick(self, x: float, y: float):
        """World point under widget pixel (x, y): the renderer's depth, else the ground plane y = 0."""
        if self.renderer is not None and not self.renderer_error:
            ratio = self.devicePixelRatioF()
            try:
                self.makeCurrent()
                point = self.renderer.pick(int(x * ratio), int(y * ratio))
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
        self.update()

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
                self._drag = (hit, start, normal, grab)

    def mouseMoveEvent(self, event):  # noqa: N802
        pos = event.position()
        if self._last_pos is None:
            return
        dx, dy = pos.x() - self._last_pos.x(), pos.y() - self._last_pos.y()
        self._last_pos = pos
        buttons = event.buttons()
        if self._drag is not None and buttons & Qt.LeftButton:
            self._drag_to(pos.x(), pos.y(), bool(event.modifiers() & Qt.ControlModifier), False)
        elif buttons & Qt.MiddleButton or (buttons & Qt.LeftButton and event.modifiers() & Qt.ShiftModifier):
            self.camera.pan(dx, dy, self.height())
            self.update()
        elif buttons & Qt.LeftButton:
            self.camera.orbit(dx, dy)
            self.update()
        elif buttons & Qt.RightButton:
            self.camera.zoom(-dy / 20)
            self.update()

    def mouseReleaseEvent(self, event):  # noqa: N802
        if self._drag is not None:
            self._drag_to(event.position().x(), event.position().y(),
                          bool(event.modifiers() & Qt.ControlModifier), True)
            self._drag = None
        self._last_pos = None

    def wheelEvent(self, event):  # noqa: N802
        steps = event.angleDelta().y() / 120
        if self.camera.fly and event.modifiers() & Qt.ControlModifier:
            self.set_fly_speed(self.camera.speed * (1.25 ** steps))
        else:
            self.camera.zoom(steps)
        self.update()

    def set_fly_speed(self, speed: float) -> None:
        self.camera.speed = float(min(max(speed, 0.1), 10000))
        self.update()

    def set_fly(self, on: bool) -> None:
        self.camera.fly = bool(on)
        self.update()

    def keyPressEvent(self, event):  # noqa: N802
        key = event.key()
        if key == Qt.Key_Escape and self._place_index >= 0:
            self._place_index = -1
            self.unsetCursor()
            self.update()
        elif key == Qt.Key_F:
            self.frame_all()
        elif key == Qt.Key_Tab:
            self.set_fly(not self.camera.fly)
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
        if not self._keys:
            self._fly_timer.stop()

    def _fly_step(self) -> None:
        dt = min(self._fly_clock.restart() / 1000.0, 0.1)
        move = np.sum([FLY_KEYS[k] for k in self._keys], axis=0) if self._keys else np.zeros(3)
        from PySide6.QtWidgets import QApplication

        fast = 4.0 if QApplication.keyboardModifiers() & Qt.ShiftModifier else 1.0
        self.camera.fly_move(move[0] * fast, move[1] * fast, move[2] * fast, dt)
        self.update()

    # --- edits ---------------------------------------------------------------------

    def _place(self, x, y) -> None:
        index = self._place_index
        self._place_index = -1
        self.unsetCursor()
        point = self.pick(x, y)
        terms = self.document.design.terms
        if point is None or not (0 <= index < len(terms)):
            self.status_message.emit("Nothing there to place on")
            self.update()
            return
        term = terms[index]
        value = tuple(round(float(v), 4) for v in point)
        self.document.edit_term(index, f"Place {term_label(term, index)}", **{handle_field(term): value})
        self.status_message.emit(f"Placed {term_label(term, index)} at {value}")

    def _drag_to(self, x, y, axis_only: bool, final: bool) -> None:
        index, start, normal, grab = self._drag
        origin, direction = self.camera.ray(x, y, self.width(), self.height())
        hit = _ray_plane(origin, direction, start, normal)
        if hit is None:
            return
        new = hit - grab
        if axis_only:
            delta = new - start
            axis = int(np.argmax(np.abs(delta)))
            new = start.copy()
            new[axis] += delta[axis]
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
