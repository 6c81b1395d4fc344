"""The live viewport: a native GL window (:class:`GLSurface`, a QOpenGLWindow in a window
container) hosting the editor's GL frame, inside the widget the main window lays out.

Why a native window and not a QOpenGLWidget: a QOpenGLWidget makes Qt compose the whole main
window with OpenGL for every frame (the widgets' backing store and the GL widget's texture drawn
again into the window, then the whole window swapped). On a software rasteriser at the first-run
window size (1728x972) that costs 25-40 ms a frame, more than the fog; a native window swaps its
own area only and the widgets around it are repainted only where they change
(``fogdesign bench-editor`` measures playback).

What is where:

* this widget: the GL host (context, framebuffer, release of every GL object when Qt's context
  goes away: ``QOpenGLContext.aboutToBeDestroyed``), the readout and notice labels and the wind
  arrow (native child windows stacked over the GL window: a plain child widget would be hidden
  under it), and the input: camera moves, handle drags, placing a term by a click. The GL window
  forwards its mouse and wheel events here and never takes the focus (keys come here as to any
  widget), so the widget is the one place input is handled (and the place tests send events to);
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
there and then and calls ``update()``, which Qt coalesces into one frame per event-loop turn.
While a continuous edit (:attr:`Document.merging`) or a camera move is in progress, and the
interactive preview is on, frames are previews; when input stops, one full-quality frame follows,
rendered exactly as without previews. paintGL records its phases in :attr:`Viewport.timings` (ms).

A frame that changes only the gizmos (a term selected, a handle hovered, a frame read back)
draws them over the last frame's fog image, kept by the painter, without a fog pass
(:attr:`FramePainter.fog_kept`); the readout keeps that fog frame's times, and no slow frame is
announced. A frame whose camera, size and scene are those of the last frame of its size (a slider or
gizmo edit changes only the fog) keeps that frame's scene pass (:attr:`Viewport.reuse_scene`,
``FogRenderer.render(..., reuse_scene=True)``): the renderer compares the camera matrices, the
size and the scene itself and redraws the pass on any change, so the image is the same to the bit.
"""
from __future__ import annotations

import atexit
import time
import weakref

import numpy as np
import shiboken6
from PySide6.QtCore import QEvent, QObject, QPointF, Qt, QTimer, Signal, Slot
from PySide6.QtGui import (QDragEnterEvent, QDragLeaveEvent, QDragMoveEvent, QDropEvent, QImage, QOffscreenSurface,
                           QOpenGLContext, QSurfaceFormat)
from PySide6.QtOpenGL import QOpenGLWindow
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from .frame_painter import FramePainter
from .overlays import AXIS_NAMES
from .preview import IDLE_MS
from .preview_scheduler import PreviewScheduler
from .viewport_input import ViewportInput

VIEW_NAMES = {"final": "final image", "transmittance": "transmittance f", "optical_depth": "optical depth",
              "density_slice": "density slice", "scene": "scene only"}


def default_format() -> QSurfaceFormat:
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.CoreProfile)
    fmt.setDepthBufferSize(24)
    return fmt


class GLResources(QObject):
    """A FramePainter and the QOpenGLContext it lives on: released when that context goes away.

    ``QOpenGLContext.aboutToBeDestroyed`` calls :meth:`release` on this object, which is apart
    from the widget (no parent; kept in :data:`_ALIVE` until then): when the widget is deleted,
    its Python side (and that of its context) is gone by the time the context is destroyed, so
    the slot takes the context from ``sender()``. The GL window's destructor makes its context
    current before it goes; otherwise (or if that is not so) it is made current on an offscreen
    surface, while one can still be had.
    """

    def __init__(self, context, painter):
        super().__init__()
        self.painter = painter
        self._context = context
        self._surface = QOffscreenSurface()
        self._surface.setFormat(context.format())
        self._surface.create()
        context.aboutToBeDestroyed.connect(self._on_context_end)
        _ALIVE.add(self)

    @Slot()
    def _on_context_end(self) -> None:
        self.release(self.sender())

    def release(self, context=None) -> None:
        """Release every GL object of the painter, its context current (once; later calls do nothing)."""
        alive = shiboken6.isValid(self._surface)
        if self.painter is not None:
            context = context or self._context
            current = QOpenGLContext.currentContext()
            if current is not None and shiboken6.getCppPointer(current) == shiboken6.getCppPointer(context):
                self.painter.release()
            elif alive and context.makeCurrent(self._surface):
                try:
                    self.painter.release()
                finally:
                    context.doneCurrent()
            # (else no surface is left to make it current on: its objects go with the context)
            self.painter = None
        if alive:
            self._surface.destroy()
        _ALIVE.discard(self)


_ALIVE: set = set()
"""The GLResources whose context is alive (they must outlive the widget that made them)."""


class GLSurface(QOpenGLWindow):
    """The viewport's native GL window: paints through its host (:class:`Viewport`) and hands it
    every mouse and wheel event, so that input has one handler (keys go to the host, which has the
    focus), and the drags of files over it.

    ``NoPartialUpdate``: every frame is drawn whole into the window's own back buffer and swapped
    (no extra framebuffer and blit); what was on screen is read again by :meth:`Viewport.read_frame`.
    """

    def __init__(self, host):
        super().__init__(QOpenGLWindow.NoPartialUpdate)
        self.setFormat(default_format())
        # Focus stays with the host widget (a click focuses it, below): keys and the window's
        # shortcuts then go the widgets' way, as for any other widget.
        self.setFlag(Qt.WindowDoesNotAcceptFocus)
        self._host = host
        self._drag_accepted = False   # the file dragged over it was accepted on entering

    def initializeGL(self):  # noqa: N802
        self._host.initializeGL()

    def resizeGL(self, w, h):  # noqa: N802
        self._host.resizeGL(w, h)

    def paintGL(self):  # noqa: N802
        self._host.paintGL()

    def mousePressEvent(self, event):  # noqa: N802
        self._host.setFocus(Qt.MouseFocusReason)
        self._host.mousePressEvent(event)

    def mouseMoveEvent(self, event):  # noqa: N802
        self._host.mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):  # noqa: N802
        self._host.mouseReleaseEvent(event)

    def wheelEvent(self, event):  # noqa: N802
        self._host.wheelEvent(event)

    def event(self, event):
        if event.type() in _DRAG_EVENTS:
            self._drag(event)
            return True
        return super().event(event)

    def _drag(self, event) -> None:
        """A file dragged over the viewport goes where it would over a widget: to the nearest
        widget up from the host that accepts drops (the main window, which opens dropped designs
        and scenes); a QWindow alone would take the drop and do nothing with it. As QWidgetWindow
        does, the target gets events of its own at its own position, and a move after an accepted
        enter starts accepted (the window system goes by the move's answer). Its handlers are called
        directly: sent through the application, the event would come back here (a window container
        hands drags on to its window)."""
        target = self._host
        while target is not None and not target.acceptDrops():
            target = target.parentWidget()
        kind = event.type()
        if target is None:
            event.ignore()
            return
        if kind == QEvent.DragLeave:
            target.dragLeaveEvent(QDragLeaveEvent())
            self._drag_accepted = False
            return
        at = QPointF(target.mapFromGlobal(self._host.mapToGlobal(event.position().toPoint())))
        args = (at, event.possibleActions(), event.mimeData(), event.buttons(), event.modifiers())
        if kind == QEvent.DragEnter:
            translated, handler = QDragEnterEvent(*args), target.dragEnterEvent
        elif kind == QEvent.DragMove:
            translated, handler = QDragMoveEvent(*args), target.dragMoveEvent
        else:
            translated, handler = QDropEvent(*args), target.dropEvent
        translated.setDropAction(event.dropAction())
        if kind == QEvent.DragMove and self._drag_accepted:
            translated.accept()
        handler(translated)
        event.setDropAction(translated.dropAction())
        event.setAccepted(translated.isAccepted())
        if kind == QEvent.DragEnter:
            self._drag_accepted = translated.isAccepted()
        elif kind == QEvent.Drop:
            self._drag_accepted = False


_DRAG_EVENTS = (QEvent.DragEnter, QEvent.DragMove, QEvent.DragLeave, QEvent.Drop)


_CONTAINERS: "weakref.WeakSet[QWidget]" = weakref.WeakSet()
"""The window containers of the GL windows alive: deleted at exit, before the application."""


@atexit.register
def _delete_containers() -> None:
    """Qt crashes when the QApplication's destructor deletes a top-level widget holding a window
    container whose window is gone (Python's teardown deletes in no set order: a main window left
    open at exit, or one a test never closed); each container goes first, and its window with it."""
    for container in list(_CONTAINERS):
        if shiboken6.isValid(container):
            shiboken6.delete(container)


RENDERING_FULL = "Rendering full quality\u2026"
"""The status bar's words before a full frame expected to be slow (:meth:`PreviewScheduler.full_is_slow`)."""


def overlay(widget: QWidget) -> QWidget:
    """Make ``widget`` (a child of the viewport) a native window stacked over the GL window."""
    widget.setAttribute(Qt.WA_NativeWindow)
    widget.raise_()
    return widget


class Viewport(ViewportInput, QWidget):
    frame_rendered = Signal(float)   # ms of the last paintGL (emitted inside it, the context current)
    frameSwapped = Signal()          # the GL window showed a new frame  # noqa: N815 (Qt's name)
    status_message = Signal(str)
    slow_frame_done = Signal(str)    # after an announced slow frame: its time ("Full quality in 1.0 s"), or ""
    camera_bookmark = Signal(str)    # the scene camera shown (its name), or "" once the view moved off it
    fly_speed_changed = Signal(float)  # scene units per second (Ctrl + wheel, a new scene's size, the box)

    def __init__(self, document, view, parent=None):
        super().__init__(parent)
        self.document = document
        self.view = view
        self.surface = GLSurface(self)
        self.surface.frameSwapped.connect(self.frameSwapped)
        self.container = QWidget.createWindowContainer(self.surface, self)
        _CONTAINERS.add(self.container)
        self.container.setFocusPolicy(Qt.NoFocus)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.container)
        self.setFocusPolicy(Qt.StrongFocus)
        self.setMinimumSize(320, 240)
        self._gl = None               # the GLResources of the current GL context
        self.scheduler = PreviewScheduler(self)
        self.scheduler.idle.connect(self._on_idle)
        self.last_frame_ms = 0.0
        self.reuse_scene = True       # fog-only changes keep the scene pass (False: redraw it every frame)
        self.last_scene_reused = False  # the last frame kept its scene pass
        self.timings = {}             # ms per phase of the last frame (design, render, blit, keep, depth, overlays)
        self.frames = 0
        self._ms = {"preview": 0.0, "full": 0.0}
        self._fog_ms = {"preview": 0.0, "full": 0.0}
        self._painting = False
        self._announced = False       # a slow full frame was announced on the status bar; its time follows
        self._init_input()
        self._readout_timer = QTimer(self)  # the readout's exact figures, once frames stop
        self._readout_timer.setSingleShot(True)
        self._readout_timer.setInterval(IDLE_MS + 100)
        self._readout_timer.timeout.connect(self._refresh_readout)

        self.notice = overlay(QLabel(self))
        self.notice.setStyleSheet("QLabel { background: #3a2a22; color: #fff; padding: 8px; }")
        self.notice.setWordWrap(True)
        self.notice.hide()
        self.readout = overlay(QLabel(self))
        self.readout.setStyleSheet("QLabel { background: #2e3238; color: #fff; padding: 2px 6px; }")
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
    def painter(self):
        """The FramePainter of the current GL context (None before the first one, or after its end)."""
        return self._gl.painter if self._gl is not None else None

    @property
    def ctx(self):
        """The moderngl context on Qt's (None without one)."""
        return self.painter.ctx if self.painter is not None else None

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

    # --- the GL window ----------------------------------------------------------

    def update(self) -> None:
        """Ask the GL window for a frame (Qt coalesces the requests of an event-loop turn)."""
        self.surface.update()

    def context(self):
        """The QOpenGLContext of the GL window (None before it is exposed)."""
        return self.surface.context()

    def defaultFramebufferObject(self) -> int:  # noqa: N802 (Qt's name)
        return self.surface.defaultFramebufferObject()

    def makeCurrent(self) -> None:  # noqa: N802
        self.surface.makeCurrent()

    def doneCurrent(self) -> None:  # noqa: N802
        self.surface.doneCurrent()

    def setCursor(self, cursor) -> None:  # noqa: N802 - the pointer is over the GL window
        super().setCursor(cursor)
        self.surface.setCursor(cursor)

    def unsetCursor(self) -> None:  # noqa: N802
        super().unsetCursor()
        self.surface.unsetCursor()

    def resizeEvent(self, event):  # noqa: N802
        super().resizeEvent(event)
        self.readout.resize(self.readout.sizeHint())   # the GL window is drawn again anyway
        self._place_notice()

    # --- frame requests, previews ----------------------------------------------

    def request_frame(self) -> None:
        """Ask for a repaint. Qt makes one frame of all the update() calls of an event-loop turn; the
        readout is set here, not in paintGL, so that the label and the frame show together. A full
        frame expected to freeze the editor (a preview's refinement, a value typed, a time jumped to)
        is announced on the status bar first."""
        quality = self._next_quality()
        if quality == "full" and not self._announced and self.scheduler.full_is_slow() and not self._keeps_fog(quality):
            self._announced = True
            self.status_message.emit(RENDERING_FULL)
        self._refresh_readout(quality)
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

    def _keeps_fog(self, quality: str) -> bool:
        """The next frame, at ``quality``, would draw its gizmos over the kept fog image (nothing of the
        design, scene, camera, size, settings or time changed since the last fog pass: a selection)."""
        painter = self.painter
        if painter is None or painter.renderer is None or self.view.scene is None or not self.reuse_scene:
            return False
        key = painter.fog_key(self.frame_size(), self.camera.camera(), self.view.settings, self.view.t, quality,
                              self.preview_scale.value)
        return painter.keeps_fog(key)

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

        if self._gl is not None:  # a new context (the widget moved to another window): the old one's go
            self._gl.release()
        self._gl = GLResources(self.context(), FramePainter(moderngl.create_context()))
        self._show_notice()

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
        quality = self._next_quality()
        if quality == "preview" and painter.design_dirty and self.document.merging:
            self.note_input()  # a slider or gizmo drag: previews until it stops
        error = painter.renderer_error
        quality, timings = self._draw(size, quality, self.preview_scale.value)
        if painter.renderer_error != error:
            self._show_notice()
        self.last_scene_reused = painter.scene_reused
        self.last_frame_ms = (time.perf_counter() - start) * 1000
        timings["total"] = self.last_frame_ms
        if quality == "preview":
            timings["scale"] = self.preview_scale.value
        self.timings = timings
        if not painter.fog_kept:   # the gizmos over the kept fog image: the readout keeps the fog frame's times
            self.scheduler.frame_done(quality, self.last_frame_ms)
            self._ms[quality] = self.last_frame_ms
            self._fog_ms[quality] = painter.fog_ms
        self.frames += 1
        self._readout_timer.start()
        if self._announced:
            self._announced = False
            self.slow_frame_done.emit(f"Full quality in {self.last_frame_ms / 1000:.1f} s" if quality == "full" else "")
        self.frame_rendered.emit(self.last_frame_ms)

    def _draw(self, size, quality: str, scale: int, overlays: bool = True):
        """One frame of the current state at ``quality`` (and preview ``scale``) into the GL
        window's back buffer; (the quality drawn, the painter's timings)."""
        fbo = self.painter.framebuffer(self.defaultFramebufferObject(), size)
        return self.painter.paint(
            fbo, size, self.camera, self.document.design, self.document.selected, self.view.scene,
            self.view.settings, self.view.t, quality, scale, self.reuse_scene, self.constraint(), overlays)

    def read_frame(self) -> np.ndarray:
        """The frame on screen, (h, w, 4) uint8 RGBA, row 0 = top.

        From a ``frame_rendered`` slot (inside paintGL): the back buffer just drawn. Outside paintGL
        the back buffer of a swapped window holds nothing defined, so the last frame is drawn there
        again, at its quality and preview scale, without swapping or counting it (its fog the kept
        image, when nothing the fog is drawn from changed): the renderer is deterministic, so these
        are the pixels on screen unless the state changed since (and then the next frame, already
        asked for, shows the same)."""
        if self._painting:
            return self._read_back(self.frame_size())
        return self._drawn_again(self.last_quality or "full", self.timings.get("scale", self.preview_scale.value))

    def clean_frame(self) -> np.ndarray:
        """The current state at full quality without the gizmos, (h, w, 4) uint8 RGBA, row 0 = top: what
        File > Export Viewport Image writes. Drawn into the back buffer outside paintGL and read there
        (never swapped: the screen keeps its frame with the gizmos)."""
        return self._drawn_again("full", self.preview_scale.value, overlays=False)

    def _drawn_again(self, quality: str, scale: int, overlays: bool = True) -> np.ndarray:
        """A frame drawn outside paintGL into the back buffer (not swapped, not counted) and read back."""
        size = self.frame_size()
        self.makeCurrent()
        try:
            self._draw(size, quality, scale, overlays)
            return self._read_back(size)
        finally:
            self.doneCurrent()

    def _read_back(self, size) -> np.ndarray:
        """The back buffer (the context current), (h, w, 4) uint8 RGBA, row 0 = top."""
        data = self.painter.read_window(self.defaultFramebufferObject(), size)
        return np.frombuffer(data, np.uint8).reshape(size[1], size[0], 4)[::-1].copy()

    def grabFramebuffer(self) -> QImage:  # noqa: N802 (Qt's name for it on its GL widgets and windows)
        """The frame on screen as an RGB888 QImage (see :meth:`read_frame`)."""
        rgb = np.ascontiguousarray(self.read_frame()[..., :3])
        h, w = rgb.shape[:2]
        return QImage(rgb.data, w, h, 3 * w, QImage.Format_RGB888).copy()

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

    def _refresh_readout(self, quality: str | None = None) -> None:
        """Set the readout's text. The label only grows (it fits its text again when the viewport
        is resized): a smaller label would uncover pixels of the GL window, and the window system
        has them repainted by an expose event, a whole frame rendered again for a label."""
        text = self.readout_text(quality)
        if text != self.readout.text():
            self.readout.setText(text)
            hint = self.readout.sizeHint()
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
