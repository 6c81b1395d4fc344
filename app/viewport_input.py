"""The viewport's input: camera moves (mouse, wheel, fly keys, the scene's cameras, Frame),
dragging a term's handle and placing a term by a click (app/CONTROLS.md lists them).

A mixin of :class:`app.viewport.Viewport` (its ``document``, ``view``, ``camera``, ``painter``,
``request_frame``, ``note_input``, ``end_input``, and the ``status_message`` / ``camera_bookmark`` /
``fly_speed_changed`` signals); the maths is in :mod:`app.picking`, :mod:`app.handle_drag` and :mod:`app.camera`.
"""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import QElapsedTimer, Qt, QTimer
from PySide6.QtWidgets import QApplication

from .camera import FLY_SPEED_RANGE, fly_speed_for
from .document import term_label
from .handle_drag import HandleDrag
from .picking import ground_point, handle_at
from .terminfo import handle_field, handle_position, shown_design, wind_shift

FLY_KEYS = {Qt.Key_W: (1, 0, 0), Qt.Key_S: (-1, 0, 0), Qt.Key_D: (0, 1, 0), Qt.Key_A: (0, -1, 0),
            Qt.Key_E: (0, 0, 1), Qt.Key_Q: (0, 0, -1)}
AXIS_KEYS = {Qt.Key_X: 0, Qt.Key_Y: 1, Qt.Key_Z: 2}


def field_value(point) -> tuple:
    """A handle's world point as the vec3 a term's field holds: to 0.1 mm, and 0.0 where rounding
    left -0.0 (it read "(0.0761, -0.0, -0.0211)" in the status line and the saved file)."""
    return tuple(round(float(v), 4) + 0.0 for v in point)


class ViewportInput:
    """Mouse, wheel and keys of the viewport (call :meth:`_init_input` from the widget's __init__)."""

    def _init_input(self) -> None:
        self.shown_camera = ""        # the name of the scene camera the view is at ("": moved off it, or none)
        self._place_index = -1        # the term a click places (-1: none)
        self._drag = None             # the HandleDrag in progress
        self._drag_shift = np.zeros(3)  # the dragged term's wind shift: its gizmo is drawn that far from its value
        self._drag_from = None        # the design when the drag began (Esc goes back to it)
        self._drag_term = None        # the dragged term as the drag last left it (another: an undo came between)
        self._last_pos = None
        self._camera_drag = False
        self._keys = set()
        self._fly_clock = QElapsedTimer()
        self._fly_timer = QTimer(self)
        self._fly_timer.setInterval(16)
        self._fly_timer.timeout.connect(self._fly_step)
        self.document.selection_changed.connect(self._place_follows)
        self.document.replaced.connect(
            lambda: self._place_index >= 0 and self._end_place("Placing ended: another design was opened"))

    # --- camera ------------------------------------------------------------------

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
            self.camera.frame(lo, hi, self.width() / max(self.height(), 1))
        if bounds is not None:   # a tabletop and a valley need fly speeds 2,000 times apart
            self.set_fly_speed(fly_speed_for(*bounds))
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
        self.camera.frame(lo, hi, self.width() / max(self.height(), 1))
        self._moved_off_camera()
        self.request_frame()

    def go_to_camera(self, cam) -> None:
        """Look through ``cam``; a camera of the scene's (the toolbar, View > Cameras, keys 1 to 9, the
        scene's default when it opens) is named by ``camera_bookmark``, which the toolbar's box follows."""
        self.camera.set_look(cam.eye, cam.target, getattr(cam, "fov_y", None), getattr(cam, "near", None),
                             getattr(cam, "far", None))
        cameras = getattr(self.view.scene, "cameras", None) or {}
        self._show_camera(next((name for name, scene_cam in cameras.items() if scene_cam is cam), ""))
        self.request_frame()

    def restore_view(self, state, name: str = "") -> bool:
        """Back to a view the camera's :meth:`~app.camera.CameraController.state` kept (a design reopened
        over its scene, a recovered session), fly speed included; ``name``: the scene camera it was at,
        named in the toolbar's box if the scene has one of that name. False, and the view left as it is
        (the scene's default camera), for a state that is not a camera's (NaN, out of range, corrupt)."""
        if not self.camera.restore(state):
            return False
        cameras = getattr(self.view.scene, "cameras", None) or {}
        self._show_camera(name if name in cameras else "")
        self.fly_speed_changed.emit(self.camera.speed)
        self.request_frame()
        return True

    def _show_camera(self, name: str) -> None:
        if name != self.shown_camera:
            self.shown_camera = name
            self.camera_bookmark.emit(name)

    def _moved_off_camera(self) -> None:
        """An orbit, pan, zoom, fly or Frame: the view is no scene camera's any more."""
        self._show_camera("")

    def go_to_camera_index(self, index: int) -> bool:
        """Jump to the scene's index-th camera (keys 1-9); False if there is none."""
        cameras = list((getattr(self.view.scene, "cameras", None) or {}).items())
        if 0 <= index < len(cameras):
            self.go_to_camera(cameras[index][1])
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
        """Place mode: the next click on a surface moves term ``index`` (and whichever term is selected
        next: :meth:`_place_follows`) there."""
        self._place_index = index
        self.setCursor(Qt.CrossCursor)
        self.setFocus(Qt.OtherFocusReason)   # Esc, the prompt's cancel, comes here (the Place button kept it)
        self._place_prompt()

    def _place_prompt(self) -> None:
        term = self.document.design.terms[self._place_index]
        self._say(f"Click a surface in the viewport to place {term_label(term, self._place_index)} (Esc cancels)")

    def _place_follows(self, index: int) -> None:
        """The selection changed in Place mode: the click places the term selected now, as a Blender or
        Maya tool acts on the selection (it placed the first one, which the term list no longer showed);
        a term with nothing to place, or none, ends Place mode with a line saying so."""
        if self._place_index < 0 or index == self._place_index:
            return
        terms = self.document.design.terms
        if 0 <= index < len(terms) and handle_field(terms[index]) is not None:
            self._place_index = index
            self._place_prompt()
            return
        self._end_place(f"Placing ended: {term_label(terms[index], index)} has no position to place"
                        if 0 <= index < len(terms) else "Placing ended: no term is selected")

    def _end_place(self, message: str) -> None:
        self._place_index = -1
        self.unsetCursor()
        self._say(message)  # not the prompt to click, left standing

    def _say(self, message: str) -> None:
        """A frame (the readout changed) and ``message`` on the status bar, in that order: the frame's
        "Rendering full quality..." (when it is slow) would hide a message shown before it."""
        self.request_frame()
        self.status_message.emit(message)

    def handle_at(self, x, y) -> int:
        """The term whose gizmo is under (x, y), where it is drawn: at the current time, moved by the wind."""
        return handle_at(self.camera, shown_design(self.document.design, self.view.t).terms, x, y, self.width(),
                         self.height(), self.document.selected)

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
                start = handle_position(shown_design(self.document.design, self.view.t).terms[hit])
                self._drag = HandleDrag(hit, start, self.camera, pos.x(), pos.y(), self.width(), self.height())
                self._drag_shift = wind_shift(self.document.design, hit, self.view.t)
                self._drag_from = self.document.design
                self._drag_term = self.document.design.terms[hit]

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
        self._moved_off_camera()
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
            self._moved_off_camera()
            self.note_input()
        self.request_frame()

    def set_fly_speed(self, speed: float) -> None:
        """Set the fly speed (scene units per second, kept within FLY_SPEED_RANGE); emits fly_speed_changed."""
        self.camera.speed = float(min(max(speed, FLY_SPEED_RANGE[0]), FLY_SPEED_RANGE[1]))
        self.fly_speed_changed.emit(self.camera.speed)
        self.request_frame()

    def set_fly(self, on: bool) -> None:
        self.camera.fly = bool(on)
        self.request_frame()

    def keyPressEvent(self, event):  # noqa: N802
        key = event.key()
        if key == Qt.Key_Escape and self._drag is not None:
            self.cancel_drag()
        elif key == Qt.Key_Escape and self._place_index >= 0:
            self._end_place("Placing cancelled")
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
        if move.any():
            self._moved_off_camera()
        self.note_input()
        self.request_frame()

    # --- edits ---------------------------------------------------------------------

    def _place(self, x, y) -> None:
        index = self._place_index
        self._place_index = -1
        self.unsetCursor()
        terms = self.document.design.terms
        if not (0 <= index < len(terms)) or handle_field(terms[index]) is None:
            # an undo or redo since "Place" removed the term (its index: one without a handle, or none)
            self._say("Nothing to place: an undo or redo removed the term")
            return
        point = self.pick(x, y)
        if point is None:
            self._say("Nothing there to place on")
            return
        term = terms[index]
        value = field_value(point - wind_shift(self.document.design, index, self.view.t))
        self.document.edit_term(index, f"Place {term_label(term, index)}", **{handle_field(term): value})
        scene = self.view.scene          # a z-up file's numbers differ from the design's: say whose these are
        axes = " in fogdesign's y-up axes (the scene's z up turned to y up)" if scene and scene.up == "z" else ""
        self.status_message.emit(f"Placed {term_label(term, index)} at {value}{axes}")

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
        """Esc during a drag: the design as it was when the drag began (a key the drag added at the
        current time goes too, not only the handle's value) and no undo step left."""
        drag = self._drag
        if drag is None or not self._drag_intact():
            return
        label = term_label(self.document.design.terms[drag.index], drag.index)
        self.document.cancel_edit(self._drag_from, f"Move {label}", (drag.index, "drag"))
        self._drag = self._drag_from = self._drag_term = None
        self.request_frame()

    def _drag_intact(self) -> bool:
        """Whether the dragged term is as the drag left it. An undo or redo (Ctrl+Z while the button
        is held) that changed or removed it ends the drag here: the moves until the button is let go do
        nothing (they wrote the handle into whichever term took its place, or raised on one without a
        handle), and Esc does not bring back the design the undo left."""
        terms = self.document.design.terms
        index = self._drag.index
        if index < len(terms) and terms[index] == self._drag_term:
            return True
        self._drag = self._drag_from = self._drag_term = None
        self._last_pos = None
        self.document.end_merge()
        self._say("Drag ended: an undo or redo changed the term")
        return False

    def _drag_to(self, x, y, axis_only: bool, final: bool) -> None:
        drag = self._drag
        if not self._drag_intact():
            return
        new = drag.target(self.camera, x, y, self.width(), self.height(), axis_only)
        if new is not None:
            index = drag.index
            term = self.document.design.terms[index]
            value = field_value(new - self._drag_shift)
            self.document.edit_term(index, f"Move {term_label(term, index)}", merge=(index, "drag"),
                                    **{handle_field(term): value})
            self._drag_term = self.document.design.terms[index]   # as the edit (and any auto-key) left it
        if final:
            self.document.end_merge()
