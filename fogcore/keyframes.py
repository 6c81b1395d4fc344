"""Editing keys: the track keys and wind keys of a design, as new designs (no Qt).

A key is named by a :class:`KeyRef`: ``("track", i, j)`` is key j of animation
track i, ``("wind", -1, j)`` key j of the wind. Every function returns a new
:class:`~fogcore.design.FogDesign` (designs are frozen), which the editor pushes
on its undo stack. Keys stay in strictly increasing time: a key dragged past a
neighbour stops :data:`MIN_GAP` seconds before it. Times are seconds.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .animation import INTERPOLATIONS, Animation, Key, Track, opposite_key, pointer_tokens
from .design import FogDesign
from .format_fields import MAX_TIME
from .wind import WindKey

MIN_GAP = 1e-3
"""Seconds kept between two keys of one track."""
SAME_TIME = 1e-6
"""Keys closer than this (seconds) are at the same time."""
DEFAULT_DURATION = 10.0
"""Seconds of the animation made for a design's first key (or the key's time if later)."""


@dataclass(frozen=True)
class KeyRef:
    """Which key: ``kind`` "track" (``track`` its index) or "wind" (``track`` -1), ``key`` its index."""

    kind: str
    track: int
    key: int


def all_keys(design: FogDesign) -> list[tuple[KeyRef, float]]:
    """Every key of the design with its time: the wind's first, then each track's."""
    found = [(KeyRef("wind", -1, j), k.t) for j, k in enumerate(design.wind.keys)]
    if design.animation is not None:
        for i, track in enumerate(design.animation.tracks):
            found += [(KeyRef("track", i, j), k.t) for j, k in enumerate(track.keys)]
    return found


def key_time(design: FogDesign, ref: KeyRef) -> float:
    return _keys(design, ref)[ref.key].t


@dataclass(frozen=True)
class KeyIdentity:
    """Which key a :class:`KeyRef` names, told apart from its indices (which shift when a track or
    a key before it goes): its track's ``target`` ("wind" for the wind), its time ``t`` (s), and its
    ``index`` among the ``count`` keys of that track. A term's track (``/terms/i/...``) also keeps
    ``term``, the Term itself, and ``terms``, how many the design had: designs are frozen, and moving a
    term (or undoing that) keeps the very object, so the track is found where the term went although
    its index, and its target, changed (:func:`fogcore.retarget.follow_terms`)."""

    target: str
    t: float
    index: int
    count: int
    term: object = field(default=None, compare=False)
    terms: int = 0


def key_identity(design: FogDesign, ref: KeyRef) -> KeyIdentity:
    keys = _keys(design, ref)
    target = "wind" if ref.kind == "wind" else design.animation.tracks[ref.track].target
    tokens = pointer_tokens(target) if ref.kind == "track" else ()
    term = design.terms[int(tokens[1])] if len(tokens) > 1 and tokens[0] == "terms" else None
    return KeyIdentity(target, keys[ref.key].t, ref.key, len(keys), term, len(design.terms))


def _followed_target(design: FogDesign, key: KeyIdentity) -> str | None:
    """``key``'s track target in ``design``: a term's moved with the term (found as the same object);
    where the term is no longer there (edited: a new object at its place) the same target while the
    design has as many terms, else None (the term gone, its index another term's)."""
    if key.term is None:
        return key.target
    index = pointer_tokens(key.target)[1]
    if int(index) < len(design.terms) and design.terms[int(index)] is key.term:
        return key.target
    now = next((i for i, term in enumerate(design.terms) if term is key.term), None)
    if now is None:
        return key.target if len(design.terms) == key.terms else None
    return f"/terms/{now}" + key.target[len(f"/terms/{index}"):]


def find_key(design: FogDesign, key: KeyIdentity) -> KeyRef | None:
    """The ref of ``key`` in ``design`` (after an edit, an undo): the key of the same track (a term's
    track where the term went, a move) at the same time, else the one at the same place among as many
    keys (the key moved in time: a drag, or its undo), else None (the key or its track is gone, or it
    cannot be told which it is)."""
    target = _followed_target(design, key)
    if key.target == "wind":
        i, keys = -1, design.wind.keys
    else:
        i = -1 if target is None else track_index(design, target)
        if i < 0:
            return None
        keys = design.animation.tracks[i].keys
    kind = "wind" if i < 0 else "track"
    j = next((j for j, k in enumerate(keys) if abs(k.t - key.t) <= SAME_TIME), None)
    if j is None and len(keys) == key.count:
        j = key.index
    return None if j is None else KeyRef(kind, i, j)


def move_key(design: FogDesign, ref: KeyRef, t: float, fps: float | None = None) -> FogDesign:
    """The key at time ``t`` (s), held between its neighbours and within the format's times (+-MAX_TIME);
    a track's key at or after 0 s stops at 0 s (one already before 0 moves from where it is). With
    ``fps`` (frames per second) it lands on the whole frame (k / fps s) nearest ``t`` of those between
    the neighbours; where no frame lies between them, held as without."""
    keys = list(_keys(design, ref))
    floor = 0.0 if ref.kind == "track" and keys[ref.key].t >= 0.0 else -MAX_TIME
    low = keys[ref.key - 1].t + MIN_GAP if ref.key > 0 else floor
    high = keys[ref.key + 1].t - MIN_GAP if ref.key + 1 < len(keys) else MAX_TIME
    if fps is not None:
        first, last = np.ceil(low * fps), np.floor(high * fps)
        if first <= last:
            t = min(max(np.round(t * fps), first), last) / fps
    keys[ref.key] = replace(keys[ref.key], t=float(min(max(t, low), high)))
    return _with_keys(design, ref, keys)


def delete_key(design: FogDesign, ref: KeyRef) -> FogDesign:
    """Without the key; a track left with no key goes, and a wind left with none blows the
    deleted key's velocity."""
    keys = list(_keys(design, ref))
    gone = keys.pop(ref.key)
    if ref.kind == "wind":
        wind = replace(design.wind, keys=tuple(keys), velocity=design.wind.velocity if keys else gone.velocity)
        return replace(design, wind=wind)
    tracks = list(design.animation.tracks)
    if keys:
        tracks[ref.track] = replace(tracks[ref.track], keys=tuple(keys))
    else:
        tracks.pop(ref.track)
    return replace(design, animation=replace(design.animation, tracks=tuple(tracks)))


def set_interpolation(design: FogDesign, track: int, interpolation: str) -> FogDesign:
    """Track ``track`` interpolating by ``interpolation`` (linear, step or smooth)."""
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation {interpolation!r}: choose one of {', '.join(INTERPOLATIONS)}")
    tracks = list(design.animation.tracks)
    tracks[track] = replace(tracks[track], interpolation=interpolation)
    return replace(design, animation=replace(design.animation, tracks=tuple(tracks)))


def track_key_time(design: FogDesign, t: float) -> float:
    """The time on the tracks' keys that preview time ``t`` (seconds) shows: ``t`` modulo the duration
    when the animation loops (the tracks read their keys there), else ``t``. A key made or changed at
    ``t`` goes there, so that it changes what is shown at ``t``."""
    return design.animation.track_time(t) if design.animation is not None else float(t)


def adjacent_key_time(design: FogDesign, t: float, step: int, target: str | None = None) -> float | None:
    """The time (s) of the nearest key after preview time ``t`` (``step`` +1) or before it (-1), or None:
    among the keys of the track on ``target`` ("wind": the wind's keys), or of every key when None.
    A track's keys are where the tracks read them: in a loop each repeats every duration, so at 25 s
    of a 20 s loop the key at 7 s is at 27 s, and the one before 25 s may be the last of the loop
    before; repeats before 0 s are left out (the first key is where jumping back stops). The wind's
    keys stay at their times (the wind does not loop)."""
    animation = design.animation
    offset = t - track_key_time(design, t)
    loops = (-1, 0, 1) if animation is not None and animation.loop else (0,)
    times = []
    for ref, key_t in all_keys(design):
        if target is not None and (ref.kind == "wind") != (target == "wind"):
            continue
        if ref.kind == "wind":
            times.append(key_t)
            continue
        if target is not None and animation.tracks[ref.track].target != target:
            continue
        repeats = [key_t + offset + n * animation.duration for n in loops]
        times += [c for n, c in zip(loops, repeats) if n == 0 or 0.0 <= c <= MAX_TIME]
    ahead = [c for c in times if (c - t) * step > SAME_TIME]
    return (min(ahead) if step > 0 else max(ahead)) if ahead else None


def track_index(design: FogDesign, target: str) -> int:
    """The index of the track on ``target`` (a JSON Pointer), or -1."""
    if design.animation is None:
        return -1
    return next((i for i, tr in enumerate(design.animation.tracks) if tr.target == target), -1)


def key_at(design: FogDesign, target: str, t: float) -> KeyRef | None:
    """The key of ``target``'s track at time ``t``, if there is one."""
    i = track_index(design, target)
    if i < 0:
        return None
    j = next((j for j, k in enumerate(design.animation.tracks[i].keys) if abs(k.t - t) <= SAME_TIME), None)
    return None if j is None else KeyRef("track", i, j)


def set_key(design: FogDesign, target: str, t: float, value) -> FogDesign:
    """``target`` keyed to ``value`` at time ``t``: that key changed, or a key added (the track and the
    animation made when missing; an animation shorter than ``t`` is lengthened). In a looping animation
    0 s and the duration are one moment: a key set at one also changes the track's key at the other,
    if it has one (so the loop does not jump where it starts again)."""
    frozen = frozen_value(np.asarray(value, dtype=np.float64))
    animation = design.animation or Animation(duration=max(DEFAULT_DURATION, t))
    if t > animation.duration:
        animation = replace(animation, duration=float(t))
    tracks = list(animation.tracks)
    i = track_index(replace(design, animation=animation), target)
    if i < 0:
        tracks.append(Track(target=target, keys=(Key(float(t), frozen),)))
    else:
        keys = _placed(tracks[i].keys, Key(float(t), frozen))
        twin = _loop_twin(t, animation.duration) if animation.loop else None
        if twin is not None:
            keys = tuple(replace(k, value=frozen) if abs(k.t - twin) <= SAME_TIME else k for k in keys)
        tracks[i] = replace(tracks[i], keys=keys)
    return replace(design, animation=replace(animation, tracks=tuple(tracks)))


def _loop_twin(t: float, duration: float) -> float | None:
    """The other end of a loop for a time at one of its ends (0 s or the duration), else None."""
    if abs(t) <= SAME_TIME:
        return float(duration)
    return 0.0 if abs(t - duration) <= SAME_TIME else None


def remove_key_at(design: FogDesign, target: str, t: float) -> FogDesign:
    """Without ``target``'s key at ``t`` (the design itself if there is none). In a looping animation
    0 s and the duration are one moment, as for :func:`set_key`: the track's key at the other end
    goes too (left alone, its value would be where the loop runs into its start)."""
    ref = key_at(design, target, t)
    if ref is None:
        return design
    twin = _loop_twin(t, design.animation.duration) if design.animation.loop else None
    design = delete_key(design, ref)
    other = key_at(design, target, twin) if twin is not None else None
    return design if other is None else delete_key(design, other)


def wind_key_at(design: FogDesign, t: float) -> KeyRef | None:
    j = next((j for j, k in enumerate(design.wind.keys) if abs(k.t - t) <= SAME_TIME), None)
    return None if j is None else KeyRef("wind", -1, j)


def set_wind_key(design: FogDesign, t: float, velocity) -> FogDesign:
    """The wind keyed to ``velocity`` (m/s) at time ``t``: that key changed or one added."""
    key = WindKey(float(t), tuple(float(v) for v in velocity))
    return replace(design, wind=replace(design.wind, keys=_placed(design.wind.keys, key)))


def _placed(keys, key):
    """``keys`` with ``key`` in time order, replacing one at the same time."""
    kept = [k for k in keys if abs(k.t - key.t) > SAME_TIME]
    return tuple(sorted(kept + [key], key=lambda k: k.t))


def _keys(design: FogDesign, ref: KeyRef):
    return design.wind.keys if ref.kind == "wind" else design.animation.tracks[ref.track].keys


def _with_keys(design: FogDesign, ref: KeyRef, keys) -> FogDesign:
    if ref.kind == "wind":
        return replace(design, wind=replace(design.wind, keys=tuple(keys)))
    tracks = list(design.animation.tracks)
    tracks[ref.track] = replace(tracks[ref.track], keys=tuple(keys))
    return replace(design, animation=replace(design.animation, tracks=tuple(tracks)))


def frozen_value(value: np.ndarray):
    """A key's value as the loader keeps it: a float, or nested tuples of floats."""
    return float(value) if value.ndim == 0 else tuple(frozen_value(v) for v in value)


def zero_direction(design: FogDesign) -> tuple[str, float, float] | None:
    """(target, t0, t1) of the first direction track with neighbouring keys at t0 and t1 seconds that
    point opposite ways (:func:`~fogcore.animation.opposite_key`), so that between them the direction
    passes through zero and :meth:`FogDesign.at` refuses the time; None when there is none."""
    tracks = design.animation.tracks if design.animation is not None else ()
    for track in tracks:
        j = opposite_key(track)
        if j is not None:
            return track.target, track.keys[j - 1].t, track.keys[j].t
    return None
