"""The live viewport: a QOpenGLWidget hosting the editor's GL frame on Qt's context.

What is where:

* this widget: the GL host (context, framebuffer, release of every GL object when Qt's context
  goes away: ``QOpenGLContext.aboutToBeDestroyed``), the readout and notice labels, and the
  input: camera moves, handle drags, placing a term by a click;
* :mod:`app.frame_painter` (no Qt): one frame on the context (fog, preview path, gizmos);
* :mod:`app.preview_scheduler`: previews while input is live, the full frame when it stops;
* :mod:`app.picking` and :mod:`app.handle_drag` (no Qt): rays, the handle under the cursor, the
  drag maths; :mod:`app.camera` (no Qt): the camera.

It draws the document's design as the view state (:mod:`app.view_state`) says: render settings,
time, scene and camera. Controls are in app/CONTROLS.md: left drag orbits (in fly mode: looks),
middle or shift+left pans, wheel zooms; left-drag a gizmo's handle moves it on a camera-facing
plane (X/Y/Z while dragging: along that axis, Shift+X/Y/Z: in the plane across it, Ctrl: along
the main axis of the move, Esc: cancel). F frames the scene, Tab toggles fly mode, WASD/QE fly,
1-9 go to the scene's cameras.

Frames: every repaint request goes through :meth:`Viewport.request_frame`: it sets the readout
there and then (a label changed inside paintGL would make Qt compose the whole window a second
time) and calls ``update()``, which Qt coalesces into one frame per event-loop turn, together
with the panels' repaints. While a continuous edit (:attr:`Document.merging`) or a camera move
is in progress, and the interactive preview is on, frames are previews; when input stops, one
full-quality frame follows, rendered exactly as without previews. paintGL records its phases
in :attr:`Viewport.timings` (ms).

A frame whose camera, size and scene are those of the last frame of its size (a slider or
gizmo edit changes only the fog) keeps that frame's scene pass (:attr:`Viewport.reuse_scene`,
``FogRenderer.render(..., reuse_scene=True)``): the renderer compares the camera matrices, the
size and the scene itself and redraws the pass on any change, so the image is the same to the bit.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
from PySide6.QtCore import QElapsedTimer, Qt, QTimer, Signal
from PySide6.QtGui import QSurfaceFormat
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QApplication, QLabel

from .document import term_label
from .frame_painter import FramePainter
from .handle_drag import HandleDrag
from .overlays import AXIS_NAMES
from .picking import ground_point, handle_at
from .preview import IDLE_MS
from .preview_scheduler import PreviewScheduler
from .terminfo import handle_field, handle_position

FLY_KEYS = {Qt.Key_W: (1, 0, 0), Qt.Key_S: (-1, 0, 0), Qt.Key_D: (0, 1, 0), Qt.Key_A: (0, -1, 0),
            Qt.Key_E: (0, 0, 1), Qt.Key_Q: (0, 0, -1)}
AXIS_KEYS = {Qt.Key_X: 0, Qt.Key_Y: 1, Qt.Key_Z: 2}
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

    def __init__(self, document, view, parent=None):
        super().__init__(parent)
        self.setFormat(default_format())
        self.document = document
        self.view = view
        self.setFocusPolicy(Qt.StrongFocus)
        self.setMinimumSize(320, 240)
        self.ctx = None
        self.painter = None           # the FramePainter while a GL context exists
        self._gl_context = None       # the QOpenGLContext whose end releases the painter
        self.gl_releases = 0          # times the painter's GL objects were released
        self.scheduler = PreviewScheduler(self)
        self.scheduler.idle.connect(self._on_idle)
        self.last_frame_ms = 0.0
        self.reuse_scene = True       # fog-only changes keep the scene pass (False: redraw it every frame)
        self.last_scene_reused = False  # the last frame kept its scene pass
        self.timings = {}             # ms per phase of the last frame (design, render, blit, depth, overlays)
        self.frames = 0
        self._ms = {"preview": 0.0, "full": 0.0}
        self._fog_ms = {"preview": 0.0, "full": 0.0}
        self._place_index = -1
        self._drag = None             # the HandleDrag in progress
        self._last_pos = None
        self._camera_drag = False
        self._keys = set()
        self._painting = False
        self._fly_clock = QElapsedTimer()
        self._fly_timer = QTimer(self)
        self._fly_timer.setInterval(16)
        self._fly_timer.timeout.connect(self._fly_step)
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
        document.selection_changed.connect(lambda _i: self.request_frame())
        document.edit_finished.connect(self.end_input)
        view.scene_changed.connect(self._on_scene_change)
        view.settings_changed.connect(lambda _s: self.request_frame())
        view.progressive_changed.connect(lambda _on: self.request_frame())
        view.time_changed.connect(lambda _t: self.request_frame())
        view.place_requested.connect(self.begin_place)
        if view.scene is not None:
            self.frame_scene()

    @property
    def camera(self):
        """The view state's camera (app.camera.CameraController)."""
        return self.view.camera

    @property
    def renderer(self):
        """The fogcore.render.FogRenderer (None: no GL context yet, or it failed to start)."""
        return self.painter.renderer if self.painter is not None else None

    @property
    def renderer_error(self) -> str:
        return self.painter.renderer_error if self.painter is not None else ""

    @property
    def overlays(self):
        return self.painter.overlays if self.painter is not None else None

    # --- frame requests, previews ----------------------------------------------

    def request_frame(self) -> None:
        """Ask for a repaint. Qt makes one frame of all the update() calls of an event-loop turn; the
        readout is set here, not in paintGL, so that the label and the frame are composed together."""
        self._refresh_readout(self._next_quality(), frame_coming=True)
        self.update()

    @property
    def progressive(self) -> bool:
        return self.view.progressive

    @property
    def last_quality(self) -> str:
        return self.scheduler.last_quality

    @property
    def preview_scale(self):
        return self.scheduler.scale

    def _next_quality(self) -> str:
        can_preview = self.renderer is not None and self.view.scene is not None and self.progressive
        editing = self.painter is not None and self.painter.design_dirty and self.document.merging
        return self.scheduler.next_quality(can_preview, editing)

    @property
    def refined(self) -> bool:
        """The frame on screen is the full-quality one and no input is live (nothing more will come)."""
        return self.scheduler.refined

    def note_input(self) -> None:
        """Interactive input (a continuous edit, a camera move): previews until IDLE_MS without input."""
        self.scheduler.note_input()

    def end_input(self) -> None:
        """The drag or edit ended: the full-quality frame now (if the last one was a preview)."""
        self.scheduler.end_input()

    def _on_idle(self) -> None:
        if self.last_quality == "preview":
            self.request_frame()
        else:
            self._refresh_readout(self._next_quality())

    # --- GL ------------------------------------------------------------------

    def initializeGL(self) -> None:  # noqa: N802
        import moderngl

        self._release_gl()  # a new context (the widget moved to another window): the old one's objects
        self.ctx = moderngl.create_context()
        self.painter = FramePainter(self.ctx)
        context = self.context()
        if context is not self._gl_context:
            self._gl_context = context
            context.aboutToBeDestroyed.connect(self._release_gl)
        self._show_notice()

    def _release_gl(self) -> None:
        """Release every GL object of the painter, with its context current (Qt's context is going away)."""
        if self.painter is None:
            return
        self.makeCurrent()
        try:
            self.painter.release()
        finally:
            self.doneCurrent()
        self.painter = None
        self.ctx = None
        self.gl_releases += 1

    def _show_notice(self) -> None:
        if self.painter is not None and self.renderer is None:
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
        """The full-quality frame's RenderSettings (the view state's)."""
        return self.view.settings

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
        size = self.frame_size()
        painter = self.painter
        fbo = painter.framebuffer(self.defaultFramebufferObject(), size)
        quality = self._next_quality()
        if quality == "preview" and painter.design_dirty and self.document.merging:
            self.note_input()  # a slider or gizmo drag: previews until it stops
        error = painter.renderer_error
        quality, timings = painter.paint(
            fbo, size, self.camera, self.document.design, self.document.selected, self.view.scene,
            self.view.settings, self.view.t, quality, self.preview_scale.value, self.reuse_scene,
            self.constraint())
        if painter.renderer_error != error:
            self._show_notice()
        self.last_scene_reused = painter.scene_reused
        self.last_frame_ms = (time.perf_counter() - start) * 1000
        timings["total"] = self.last_frame_ms
        if quality == "preview":
            timings["scale"] = self.preview_scale.value
        self.timings = timings
        self.scheduler.frame_done(quality, self.last_frame_ms)
        self._ms[quality] = self.last_frame_ms
        self._fog_ms[quality] = painter.fog_ms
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
            fbo = self.painter.framebuffer(self.defaultFramebufferObject(), size)
            data = fbo.read(viewport=(0, 0, size[0], size[1]), components=4, alignment=1)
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
        settings = self.view.settings
        text += f"  {VIEW_NAMES.get(settings.view, settings.view)}"  # the view, not "final" quality
        if settings.view == "density_slice":
            text += f" {settings.slice_axis} = {settings.slice_value:g} m"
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
        if self.painter is not None:
            self.painter.design_dirty = True
        self.request_frame()

    def _on_scene_change(self, _scene) -> None:
        if self.painter is not None:
            self.painter.scene_dirty = True
        self.frame_scene()
        self.request_frame()

    def frame_scene(self) -> None:
        scene = self.view.scene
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
        scene = self.view.scene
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
        cameras = list((getattr(self.view.scene, "cameras", None) or {}).items())
        if 0 <= index < len(cameras):
            name, cam = cameras[index]
            self.go_to_camera(cam)
            self.camera_bookmark.emit(name)
            return True
        return False

    # --- picking -----------------------------------------------------------------

    def pick(self, x: float, y: float):
        """World point under widget pixel (x, y): the renderer's depth, else the ground plane y = 0."""
        renderer = self.renderer
        if renderer is not None and not self.renderer_error and renderer.frame is not None:
            fw, fh = renderer.frame.size  # a preview frame is smaller than the widget
            try:
                self.makeCurrent()
                point = self.painter.pick(int(x * fw / max(self.width(), 1)), int(y * fh / max(self.height(), 1)))
            finally:
                self.doneCurrent()
            if point is not None:
                return np.asarray(point, float)
        return ground_point(self.camera, x, y, self.width(), self.height())

    def begin_place(self, index: int) -> None:
        self._place_index = index
        self.setCursor(Qt.CrossCursor)
        self.status_message.emit("Click a surface in the viewport to place the term (Esc cancels)")
        self.request_frame()

    def handle_at(self, x, y) -> int:
        return handle_at(self.camera, self.document.design.terms, x, y, self.width(), self.height(),
                         self.document.selected)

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
                start = handle_position(self.document.design.terms[hit])
                self._drag = HandleDrag(hit, start, self.camera, pos.x(), pos.y(), self.width(), self.height())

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
        return self._drag.axes() if self._drag is not None else ()

    def constraint(self):
        """(origin, axes) of the guides to draw for the current drag, or None."""
        axes = self.constraint_axes()
        return (self._drag.start, axes) if axes else None

    def set_drag_lock(self, axis: int, plane: bool = False) -> None:
        """During a drag: hold it to ``axis`` (or, with ``plane``, to the plane across it); again: free."""
        drag = self._drag
        if drag is None:
            return
        drag.set_lock(axis, plane)
        self._drag_to(*drag.pos, False, False)
        self._refresh_readout()
        self.request_frame()

    def cancel_drag(self) -> None:
        """Esc during a drag: the handle goes back and the drag leaves no undo step."""
        drag = self._drag
        if drag is None:
            return
        index = drag.index
        term = self.document.design.terms[index]
        value = tuple(float(v) for v in drag.start)
        terms = list(self.document.design.terms)
        terms[index] = dataclasses.replace(term, **{handle_field(term): value})
        self.document.cancel_edit(dataclasses.replace(self.document.design, terms=tuple(terms)),
                                  f"Move {term_label(term, index)}", (index, "drag"))
        self._drag = None
        self.request_frame()

    def drag_target(self, x, y, dominant: bool):
        """Where the dragged handle goes for the mouse at (x, y), under the drag's constraint."""
        return self._drag.target(self.camera, x, y, self.width(), self.height(), dominant)

    def _drag_to(self, x, y, axis_only: bool, final: bool) -> None:
        drag = self._drag
        new = self.drag_target(x, y, axis_only)
        if new is not None:
            index = drag.index
            term = self.document.design.terms[index]
            value = tuple(round(float(v), 4) for v in new)
            self.document.edit_term(index, f"Move {term_label(term, index)}", merge=(index, "drag"),
                                    **{handle_field(term): value})
        if final:
            self.document.end_merge()
