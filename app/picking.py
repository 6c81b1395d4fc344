"""Picking for the viewport (no Qt): rays against planes and lines, the handle under the cursor,
the ground point under it. Pixels are widget pixels, origin top-left; ``camera`` is an
:class:`app.camera.CameraController` (``ray``, ``project``)."""
from __future__ import annotations

import numpy as np

from .terminfo import handle_position

HANDLE_PIXELS = 12
"""A click this close (pixels) to a handle grabs it."""


def ray_plane(origin, direction, point, normal):
    """Where the ray meets the plane through ``point`` across ``normal`` (None: parallel or behind)."""
    denom = float(np.dot(direction, normal))
    if abs(denom) < 1e-9:
        return None
    t = float(np.dot(np.asarray(point) - origin, normal)) / denom
    return origin + t * direction if t > 0 else None


def ray_line(origin, direction, point, axis):
    """Parameter s of the point ``point + s axis`` nearest the ray (unit vectors); None if they are parallel."""
    b = float(np.dot(axis, direction))
    denom = 1.0 - b * b
    if denom < 1e-6:
        return None
    w = np.asarray(point, float) - origin
    return (b * float(np.dot(direction, w)) - float(np.dot(axis, w))) / denom


def ground_point(camera, x, y, w, h):
    """The point of the ground plane y = 0 under pixel (x, y), or None (the ray misses it)."""
    origin, direction = camera.ray(x, y, w, h)
    if abs(direction[1]) > 1e-9:
        t = -origin[1] / direction[1]
        if t > 0:
            return origin + t * direction
    return None


def handle_at(camera, terms, x, y, w, h, selected: int = -1, pixels: float = HANDLE_PIXELS) -> int:
    """Index of the term whose handle is nearest pixel (x, y) within ``pixels`` (-1: none); the
    selected term wins a tie within reach, and a later term one at the same distance."""
    best, best_d = -1, pixels ** 2
    for i, term in enumerate(terms):
        pos = handle_position(term)
        if pos is None:
            continue
        screen = camera.project(pos, w, h)
        if screen is None:
            continue
        d = (screen[0] - x) ** 2 + (screen[1] - y) ** 2
        if d <= best_d or (i == selected and d <= pixels ** 2):
            best, best_d = i, d
    return best
