"""Morph: the animation tracks that carry one design into another of the same structure.

The paper interpolates between two designed fog shapes (its polynomial
morphs); in the file format that is a set of tracks (format section
"Animation"). :func:`morph` compares two designs value by value and gives one
track per numeric field that differs (``/terms/4/control``, ``/fog_color``,
``/terms/1/direction`` ...), keyed at ``t0`` with a's value and at ``t1`` with
b's. A track holds its first key's value before ``t0`` and its last after
``t1``, so ``design.at(t0)`` has a's values and ``design.at(t1)`` b's, exactly.

"Same structure" means what tracks cannot change is the same: the number,
order and types of the terms, polynomial axes and degrees, tiling, ``enabled``,
whether ``sky_distance``, ``inscattering`` or a segment ``length`` is given.
Names are not compared (the morph keeps a's). The wind is not a track (it
moves by its own keys) and is not morphed: the result keeps a's wind.
Times are seconds.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .animation import INTERPOLATIONS, Animation, Key, Track, is_direction_target, opposite_directions
from .design import FogDesign
from .errors import DesignError
from .keyframes import frozen_value

#: Top-level fields that tracks do not reach (format section "Animation").
_NOT_MORPHED = ("format", "version", "wind", "animation", "name")


class StructureError(DesignError):
    """The two designs differ in something a track cannot change; the message names the first place."""


def morph(a: FogDesign, b: FogDesign, t0: float, t1: float,
          interpolation: str = "linear") -> tuple[Track, ...]:
    """The tracks that carry ``a`` (at ``t0`` seconds) into ``b`` (at ``t1`` > ``t0``).

    One track per numeric field whose values differ, in file order. Raises
    :class:`StructureError` naming the first structural difference, and
    ValueError for a bad time span or interpolation, or for a direction that
    would pass through zero on the way (a and b opposite).
    """
    from . import io
    from .wind import check_time

    t0, t1 = check_time(t0), check_time(t1)
    if not t1 > t0:
        raise ValueError(f"morph from {t0:g} s to {t1:g} s: the end must be after the start")
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation {interpolation!r}: choose one of {', '.join(INTERPOLATIONS)}")
    da, db = io.to_dict(a, complete=True), io.to_dict(b, complete=True)
    for key in _NOT_MORPHED:
        da.pop(key, None)
        db.pop(key, None)
    tracks = []
    for pointer, va, vb in _numeric_pairs(da, db, ""):
        if np.array_equal(va, vb):
            continue
        if is_direction_target(pointer):
            _check_no_zero_direction(pointer, va, vb)
        tracks.append(Track(target=pointer, interpolation=interpolation,
                            keys=(Key(t0, frozen_value(va)), Key(t1, frozen_value(vb)))))
    return tuple(tracks)


def with_morph(a: FogDesign, b: FogDesign, t0: float, t1: float, interpolation: str = "linear") -> FogDesign:
    """``a`` with the morph tracks into ``b`` added to its animation.

    A track of ``a`` on a field the morph animates is replaced by the morph's;
    the animation lasts at least until ``t1`` (a new one lasts ``t1`` seconds, no loop).
    """
    tracks = morph(a, b, t0, t1, interpolation)
    old = a.animation or Animation(duration=t1)
    morphed = {track.target for track in tracks}
    kept = tuple(track for track in old.tracks if track.target not in morphed)
    return replace(a, animation=replace(old, duration=max(old.duration, t1), tracks=kept + tracks))


def _numeric_pairs(va, vb, pointer: str):
    """(pointer, a value, b value) for every numeric field, deepest pointer that holds a number or
    a list of numbers; StructureError at the first place the two documents differ otherwise."""
    where = pointer or "/"
    if isinstance(va, dict) and isinstance(vb, dict):
        for key in va:
            if key not in vb:
                raise StructureError(f"{where}: a has {key!r} and b does not; a morph needs two designs "
                                     "of the same structure")
        for key in vb:
            if key not in va:
                raise StructureError(f"{where}: b has {key!r} and a does not; a morph needs two designs "
                                     "of the same structure")
        for key in va:
            if key == "name" and pointer.startswith("/terms/"):
                continue
            token = str(key).replace("~", "~0").replace("/", "~1")      # RFC 6901
            yield from _numeric_pairs(va[key], vb[key], f"{pointer}/{token}")
        return
    if _is_numeric(va) and _is_numeric(vb):
        sa, sb = np.shape(va), np.shape(vb)
        if sa != sb:
            raise StructureError(f"{where}: {_shape_text(sa)} in a, {_shape_text(sb)} in b (a polynomial's degree "
                                 "or number of axes); a morph needs the same shape")
        yield pointer, np.asarray(va, dtype=np.float64), np.asarray(vb, dtype=np.float64)
        return
    if isinstance(va, list) and isinstance(vb, list):
        if len(va) != len(vb):
            what = "terms" if pointer == "/terms" else "entries"
            raise StructureError(f"{where}: {len(va)} {what} in a, {len(vb)} in b; a morph needs the same number")
        for i, (ia, ib) in enumerate(zip(va, vb)):
            yield from _numeric_pairs(ia, ib, f"{pointer}/{i}")
        return
    if va != vb or type(va) is not type(vb):
        raise StructureError(f"{where}: {va!r} in a, {vb!r} in b; tracks cannot change it, so a morph needs "
                             "the same value in both designs")


def _is_numeric(value) -> bool:
    """A number (not a bool) or a non-empty nested list of numbers."""
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    return isinstance(value, list) and bool(value) and all(_is_numeric(v) for v in value)


def _check_no_zero_direction(pointer: str, va: np.ndarray, vb: np.ndarray) -> None:
    """Directions are interpolated component by component; opposite ones would meet at zero."""
    if opposite_directions(va, vb):
        raise ValueError(f"{pointer}: a's and b's directions are opposite, so the morph would pass through "
                         "a zero direction; turn one of them a little")


def _shape_text(shape) -> str:
    if not shape:
        return "a number"
    return "x".join(str(n) for n in shape) + " values"
