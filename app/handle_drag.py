"""The maths of dragging a term's handle in the viewport (no Qt).

A drag starts on a handle at ``start`` and moves it on the camera-facing plane through it,
keeping the offset between the handle and the point grabbed. Constraints: ``set_lock(axis)``
holds it to a world axis through the start, ``set_lock(axis, plane=True)`` to the plane across
that axis through the grabbed point, and ``dominant`` (Ctrl) to the main axis of the move.
"""
from __future__ import annotations

import numpy as np

from .picking import ray_line, ray_plane


class HandleDrag:
    """One drag of term ``index``'s handle, grabbed at pixel (x, y) of a (w, h) view of ``camera``."""

    def __init__(self, index: int, start, camera, x, y, w, h):
        self.index = index
        self.start = np.asarray(start, float)
        self.normal = -camera.back
        origin, direction = camera.ray(x, y, w, h)
        hit = ray_plane(origin, direction, self.start, self.normal)
        self.grab = (hit - self.start) if hit is not None else np.zeros(3)
        self.lock = None        # (axis, plane) or None
        self.dominant = None    # the axis a Ctrl-drag holds to, once known
        self.pos = (x, y)       # the last mouse position

    def set_lock(self, axis: int, plane: bool = False) -> None:
        """Hold the drag to ``axis`` (or the plane across it); the same lock again frees it."""
        self.lock = None if self.lock == (axis, plane) else (axis, plane)

    def axes(self) -> tuple:
        """The world axes the drag is held to: (a,) along an axis, (a, b) in a plane, () free."""
        if self.lock is not None:
            axis, plane = self.lock
            return tuple(a for a in range(3) if a != axis) if plane else (axis,)
        return (self.dominant,) if self.dominant is not None else ()

    def target(self, camera, x, y, w, h, dominant: bool = False):
        """Where the handle goes for the mouse at (x, y) under the constraint (None: nowhere)."""
        self.pos = (x, y)
        start, grab = self.start, self.grab
        origin, direction = camera.ray(x, y, w, h)
        self.dominant = None
        if self.lock is not None:
            axis, plane = self.lock
            a = np.zeros(3)
            a[axis] = 1.0
            if plane:  # the plane through the grabbed point across the axis
                hit = ray_plane(origin, direction, start + grab, a)
                return None if hit is None else hit - grab
            s = ray_line(origin, direction, start + grab, a)
            return None if s is None else start + s * a
        hit = ray_plane(origin, direction, start, self.normal)
        if hit is None:
            return None
        new = hit - grab
        if dominant:
            delta = new - start
            axis = int(np.argmax(np.abs(delta)))
            self.dominant = axis
            new = start.copy()
            new[axis] += delta[axis]
        return new
