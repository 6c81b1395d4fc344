"""The local frame a scene is exported in for a renderer that computes in float32 (Mitsuba 3, Cycles, WebGL).

A georeferenced scene (UTM, 5e6 m east) written with world positions would move in steps of 0.5 m in
float32 there, its 1 m ball drawn as blocks and its fog volume shifted by as much. As DCC tools do, the
exports then write every position (vertices, the camera's eye and target, the fog's box) relative to one
world point, :func:`local_origin`, and say which (:func:`origin_words`). A scene round the world origin
is written as it is: its origin is (0, 0, 0), and the files do not change. The three.js page moves the design
itself into the frame (:func:`local_design`), as its shader evaluates it in float32, and so do the plain shader
exports when given a point (``--origin``), which the caller subtracts from what it passes (:func:`input_words`).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..animation import pointer_tokens
from ..scene import Z_UP_TO_Y_UP, Camera, far_centre

UNMOVABLE_KINDS = ("wave_direction", "wavelength")
"""The fields (:data:`fogcore.fit.TERM_FIELD_KINDS`) whose track a design moved into a local frame cannot follow
exactly: a cosine's direction and wavelength, a polynomial's axes. Their layers' phase is anchored at the world
origin, so the phase at the local origin changes with them over time, which no constant (nor track) can hold."""


def local_origin(bounds) -> np.ndarray:
    """The world point (3,) float64, scene units, that an export subtracts from every position of a scene whose
    box is ``bounds`` ((2, 3), min then max): (0, 0, 0) for a box round the world origin, else its centre
    (:func:`~fogcore.scene.far_centre`) rounded to a whole power of ten no larger than the box's half-diagonal
    (5000000, 301, -4000000 for a 5 m scene there), so that the offset is a short number a user can read and
    type, and the local positions stay within two half-diagonals of the local origin."""
    centre = far_centre(bounds)
    if not np.any(centre):
        return centre
    lo, hi = np.asarray(bounds, np.float64)
    exponent = math.floor(math.log10(0.5 * float(np.linalg.norm(hi - lo))))
    return np.array([float(f"{round(v / 10.0 ** exponent)}e{exponent}") for v in centre])


def is_world(origin) -> bool:
    """Whether ``origin`` is the world origin: positions are written as they are."""
    return not np.any(origin)


def origin_text(origin) -> str:
    """``(5000000, 301, -4000000)``: each coordinate in the fewest digits that read back as it."""
    return "(" + ", ".join(np.format_float_positional(float(v), trim="-") for v in origin) + ")"


def file_point(origin, up: str = "y") -> np.ndarray:
    """``origin`` ((3,) scene units, fogdesign's y-up axes) in the axes of the scene's mesh file whose up axis is
    ``up``: as it is for y up; for z up (turned to y up on loading, :data:`~fogcore.scene.Z_UP_TO_Y_UP`) the
    coordinates the file itself gives that point, a georeferenced model's east, north and height."""
    origin = np.asarray(origin, np.float64)
    return origin if up != "z" else Z_UP_TO_Y_UP[:3, :3].T @ origin + 0.0


def units_words(origin, up: str = "y") -> str:
    """How to read ``origin`` ((3,) in fogdesign's axes, y up): ``scene units``, and for a scene whose mesh file is z
    up (``up``, turned to y up on loading), the point in the file's own axes as well (:func:`file_point`):
    ``scene units, fogdesign's y-up axes; (500000, 5400000, 300) in the z-up file's own``, so that a georeferenced
    model's east, north and height are recognisable."""
    if up != "z":
        return "scene units"
    return f"scene units, fogdesign's y-up axes; {origin_text(file_point(origin, up))} in the z-up file's own"


def source_axes(origin, up: str = "y") -> dict:
    """What ``volume.json`` adds beside its ``"origin"`` (fogdesign's y-up axes) for a scene whose mesh file is z
    up: ``{"origin_source_axes": {"up": "z", "origin": [500000, 5400000, 300]}}``, the point in the file's own
    axes (:func:`file_point`, scene units); nothing for a y-up one."""
    return {} if up != "z" else {"origin_source_axes": {"up": up, "origin": file_point(origin, up).tolist()}}


def origin_words(origin, up: str = "y") -> str:
    """The clause the exports add where a user looks (the one line they print, the scene file's comment):
    ``positions are relative to the world point (5000000, 301, -4000000) (scene units): add it to get world
    coordinates`` (``up``: the scene's mesh file's up axis, see :func:`units_words`)."""
    return (f"positions are relative to the world point {origin_text(origin)} ({units_words(origin, up)}): add it "
            "to get world coordinates")


def input_words(origin, up: str = "y") -> str:
    """The clause the shader exports of a design moved into a local frame add to their one line and header:
    ``the fog takes positions relative to the world point (5000000, 301, -4000000) (scene units): subtract it from
    the eye and every p, in float64, before they become float32`` (``up``: as :func:`origin_words`)."""
    return (f"the fog takes positions relative to the world point {origin_text(origin)} ({units_words(origin, up)}): "
            "subtract it from the eye and every p, in float64, before they become float32")


def frame_clause(bounds, up: str = "y") -> str:
    """``positions are relative to the world point (...) ...; `` for a scene of box ``bounds`` (its mesh file's up
    axis ``up``) that the exports write in a local frame, else nothing: what the one line of the command line and
    of the editor's status bar says before the rest."""
    origin = local_origin(bounds)
    return "" if is_world(origin) else f"{origin_words(origin, up)}; "


def world_kept_clause(design) -> str:
    """Why a far export keeps ``design``'s fog in world coordinates (its first :func:`unmovable_tracks`), ending in
    ``; ``, or nothing when it has none: what the three.js page's line and the editor's shader export say."""
    blockers = unmovable_tracks(design)
    return (f"the fog stays in world coordinates, as coarse as float32 is there: its track {blockers[0]} turns layers "
            "anchored at the world origin, which a local frame cannot carry; ") if blockers else ""


def local_camera(camera: Camera, origin) -> Camera:
    """``camera`` with ``origin`` subtracted (float64) from its eye and target; its up, field of view and clip
    distances as they are."""
    origin = np.asarray(origin, np.float64)
    return dataclasses.replace(camera, eye=camera.eye - origin, target=camera.target - origin)


def unmovable_tracks(design) -> list[str]:
    """The targets of ``design``'s tracks on :data:`UNMOVABLE_KINDS` (e.g. ``/terms/1/wavelength``): none, and
    :func:`local_design` is exact."""
    from ..fit import field_kind
    from ..io import to_dict

    if design.animation is None:
        return []
    document = to_dict(design, complete=True)
    return [track.target for track in design.animation.tracks
            if field_kind(document, pointer_tokens(track.target))[0] in UNMOVABLE_KINDS]


def local_design(design, origin):
    """``design`` moved by ``-origin`` ((3,) scene units, float64): a translation by :func:`fogcore.fit.apply_fit`,
    its centres, points, bases, phases and offsets and their tracks' keys with it, so that its fog at ``x - origin``
    is ``design``'s at ``x`` at every time, the wind included (f within 1e-9 by the numpy model). That holds for a
    design without :func:`unmovable_tracks`; with one, the moved layers' phase is the one of the field's value in
    the design file, not of the track's. ``design`` itself for the world origin. DesignError, each problem
    naming the point, where a moved value leaves the format's bounds (a point 1e30 away)."""
    from .. import io
    from ..fit import SceneFit, fitted_document

    if is_world(origin):
        return design
    moved = fitted_document(design, SceneFit(np.asarray(origin, np.float64), np.zeros(3), np.ones(3)))
    return io.from_dict(moved, source=f"relative to the world point {origin_text(origin)}")
