"""Seamless loops: the wind with which the fog at t = duration is the fog at t = 0.

A term with wind factor ``s`` is the field translated by ``s D(t)``
(:mod:`fogcore.wind`). Over a loop of T seconds it comes back to itself when
``s D(T)`` is a period of its field:

* a cosine when ``s (direction . D(T)) / wavelength`` is a whole number,
* a periodic polynomial when ``s (axes[k] . D(T)) / (2 half_width[k])`` is
  one for every axis k (its period is 2 in every q_k),
* a constant always, a height term when D(T) has no y, an infinite line when
  D(T) runs along it, a boxed polynomial when D(T) is across all its axes,
  and a point, sphere, gaussian or segment only when it does not move.

:func:`plan_loop` finds, for a duration, the nearest wind (``mode="speed"``:
every velocity times one factor) or the nearest duration (``mode="duration"``:
the wind as it is) with which every cosine and periodic polynomial moved by
the wind returns to its start, and names the terms that cannot loop (no wind
of that direction brings them back). The periods are the terms' as the tracks
have them at 0 s, where the loop starts again. Given the frame rate a loop will
be recorded at, the loop is a whole number of frames, so that the frame after a
recording's last is its first. :func:`loop_mismatch` is the check: the
largest difference of the density at t = 0 and t = T over sample points.
Phases are counted in periods, times in seconds, lengths in scene units.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .animation import Animation
from .design import FogDesign
from .format_fields import MAX_SPEED, MAX_TIME
from .wind import Wind, WindKey, check_time

MODES = ("speed", "duration")


@dataclass(frozen=True)
class LoopPlan:
    """What :func:`plan_loop` found.

    ``duration``: the loop's length (s); ``wind``: the wind to blow; ``scale``:
    ``wind`` is the design's wind times this (1 in duration mode);
    ``phase_error``: the largest distance, in periods, of a cosine or periodic
    polynomial from a whole period at the end of the loop (0 when exact);
    ``blockers``: one line per term that cannot loop, saying why; ``jumps``:
    the tracks whose value at the end is not their value at the start.
    """

    duration: float
    wind: Wind
    scale: float
    phase_error: float
    blockers: tuple[str, ...] = ()
    jumps: tuple[str, ...] = ()

    def seamless(self, tolerance: float = 1e-6) -> bool:
        """True when nothing blocks the loop and every phase is whole within ``tolerance`` periods."""
        return not self.blockers and not self.jumps and self.phase_error <= tolerance

    def apply(self, design: FogDesign) -> FogDesign:
        """``design`` with this wind and a looping animation of this duration (tracks kept)."""
        animation = design.animation or Animation(duration=self.duration)
        return replace(design, wind=self.wind, animation=replace(animation, duration=self.duration, loop=True))


def plan_loop(design: FogDesign, duration: float, mode: str = "speed", tolerance: float = 1e-6,
              search: tuple[float, float] = (0.5, 2.0), fps: float | None = None,
              track_name: Callable[[str], str] | None = None,
              term_name: Callable[[int], str] | None = None) -> LoopPlan:
    """The nearest loop of about ``duration`` seconds.

    ``mode="speed"`` keeps the duration and scales the wind by a factor in
    ``search``; ``mode="duration"`` keeps the wind and picks a duration in
    ``search`` times ``duration``; either within the format's speeds and times
    (MAX_SPEED per component, MAX_TIME). Of the candidates that bring every phase to
    a whole period within ``tolerance`` the one nearest the present wind or
    duration wins; when none does (periods whose ratios are not rational
    along this wind) the one with the smallest ``phase_error``.

    With ``fps`` (frames per second of the recording to come) the loop is a whole number of
    frames, at least one: a recording of it (frame k at k / fps, ``round(T fps)`` frames) then
    ends one frame before its start comes round again, and a GIF or MP4 of it plays on without a
    seam. By speed the duration is first moved to the nearest frame; by duration only frame
    times are candidates (the largest miss is then seldom 0: by speed the loop is exact).

    The periods are those of the terms as the tracks have them at 0 s, where a loop starts
    again (a keyed wind factor, wavelength or tile).

    ``track_name(target)`` is what a line of ``jumps`` calls a track (an editor's label for it, as
    its key strip shows it); by default ``track /terms/4/control``. ``term_name(i)`` is what a line of
    ``blockers`` calls term ``i`` (an editor's term list label, ``point 2``); by default
    ``term 1 (point)``, with its name if it has one, numbered from 0 as the file's /terms/1.
    """
    duration = check_time(duration)
    if duration <= 0:
        raise ValueError(f"loop duration {duration:g} s: give a positive number of seconds")
    if mode not in MODES:
        raise ValueError(f"loop mode {mode!r}: choose one of {', '.join(MODES)}")
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise ValueError(f"loop fps {fps!r}: give a positive number of frames per second")
    lo, hi = search
    start = design.at(0.0)
    rows = _phase_rows(start)
    wind = design.wind
    if mode == "speed":
        if fps is not None:
            duration = _nearest_frame(duration, fps)
        phases = rows @ wind.displacement(duration)
        fastest = max((abs(c) for v in [wind.velocity] + [k.velocity for k in wind.keys] for c in v), default=0.0)
        if fastest > 0:                    # the scaled wind stays within the format's speeds
            hi = min(hi, MAX_SPEED / fastest)
        candidates = _whole_multiples(_with_pairs(phases), min(lo, hi), hi)
        scale, error = _nearest(candidates, lambda c: _miss(c * phases), 1.0, tolerance)
        wind = _scaled(wind, scale)
    else:                                  # the loop stays within the format's times
        t_lo, t_hi = min(duration * lo, MAX_TIME), min(duration * hi, MAX_TIME)
        candidates = _whole_times(_with_pairs(rows), wind, t_lo, t_hi)
        if fps is not None:
            candidates = _frame_times(candidates, fps, t_lo, t_hi)
            duration = _nearest_frame(duration, fps)
        duration, error = _nearest(candidates, lambda t: _miss(rows @ wind.displacement(t)), duration, tolerance)
        scale = 1.0
    shift = wind.displacement(duration)
    return LoopPlan(duration=duration, wind=wind, scale=scale, phase_error=error,
                    blockers=_blockers(start, shift, term_name), jumps=_jumps(design, duration, track_name))


def loop_mismatch(design: FogDesign, points=None, duration: float | None = None, samples: int = 512,
                  seed: int = 0) -> float:
    """max |K(x, 0) - K(x, T)| (1/length) over ``points`` (N, 3), or ``samples`` random points in a
    box of 200 x 40 x 200 scene units around the origin; T is ``duration`` or the animation's."""
    if duration is None:
        if design.animation is None:
            raise ValueError("the design has no animation: give the loop's duration")
        duration = design.animation.duration
    if points is None:
        rng = np.random.default_rng(seed)
        points = rng.uniform((-100.0, -5.0, -100.0), (100.0, 35.0, 100.0), (samples, 3))
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return float(np.max(np.abs(design.density(points, 0.0) - design.density(points, duration)), initial=0.0))


# --- the conditions ------------------------------------------------------------

def _phase_rows(design: FogDesign) -> np.ndarray:
    """(M, 3): one row per period condition; row . D(T) is a phase in periods that must be whole."""
    rows = []
    for term in design.terms:
        if not term.enabled or term.wind == 0:
            continue
        if term.type == "cosine":
            rows.append(term.wind * np.asarray(term.direction) / term.wavelength)
        elif term.type == "polynomial" and term.tiling == "periodic":
            for axis, half_width in zip(term.axes, term.half_width):
                rows.append(term.wind * np.asarray(axis) / (2.0 * half_width))
    return np.array(rows, dtype=np.float64).reshape(-1, 3)


def _with_pairs(rows: np.ndarray) -> np.ndarray:
    """``rows`` and the sums and differences of every two of them. Where one phase is whole the miss
    has a corner, and where two misses are equal (c (x_i +- x_j) whole) the largest can be least:
    together these are the places where the largest miss can have its minimum."""
    i, j = np.triu_indices(len(rows), 1)
    return np.concatenate([rows, rows[i] + rows[j], rows[i] - rows[j]])


def _miss(phases: np.ndarray) -> float:
    """The largest distance of ``phases`` from whole numbers (periods)."""
    return float(np.max(np.abs(phases - np.round(phases)), initial=0.0))


def _nearest(candidates, miss, present: float, tolerance: float) -> tuple[float, float]:
    """(value, its miss): the candidate nearest ``present`` among those that miss by at most
    ``tolerance``, else the one that misses least (``present`` is a candidate too)."""
    scored = [(miss(c), abs(c - present), c) for c in [present, *candidates]]
    good = [s for s in scored if s[0] <= tolerance]
    best = min(good, key=lambda s: s[1]) if good else min(scored)
    return float(best[2]), best[0]


def _whole_multiples(phases: np.ndarray, lo: float, hi: float, limit: int = 200_000) -> list[float]:
    """Factors c in [lo, hi] that make one of ``phases`` whole (c = n / phase), and the ends."""
    found = [lo, hi]
    for x in np.abs(phases[np.abs(phases) > 1e-12]):
        first, last = max(1, int(np.ceil(lo * x))), int(np.floor(hi * x))
        found.extend(n / x for n in range(first, min(last, first + limit) + 1))
    return found


def _whole_times(rows: np.ndarray, wind: Wind, t_lo: float, t_hi: float, steps: int = 4096) -> list[float]:
    """Times T in [t_lo, t_hi] at which one of the phases rows . D(T) is whole (roots between samples),
    and the ends."""
    from scipy.optimize import brentq

    if not len(rows):
        return []
    knots = [k.t for k in wind.keys if t_lo < k.t < t_hi]
    ts = np.unique(np.concatenate([np.linspace(t_lo, t_hi, steps), knots]))
    phases = np.array([rows @ wind.displacement(t) for t in ts])         # (S, M)
    found = [t_lo, t_hi]
    for j in range(rows.shape[0]):
        x = phases[:, j]
        for i in np.nonzero(np.floor(x[1:]) != np.floor(x[:-1]))[0]:
            for n in range(int(np.floor(min(x[i], x[i + 1]))) + 1, int(np.floor(max(x[i], x[i + 1]))) + 1):
                found.append(brentq(lambda t: rows[j] @ wind.displacement(t) - n, ts[i], ts[i + 1],
                                    xtol=1e-14, rtol=4 * np.finfo(float).eps))
    return found


def _nearest_frame(t: float, fps: float) -> float:
    """The frame time n / fps nearest ``t`` seconds: at least one frame, at most MAX_TIME."""
    return min(max(1, round(t * fps)), math.floor(MAX_TIME * fps)) / fps


def _frame_times(times, fps: float, t_lo: float, t_hi: float) -> list[float]:
    """The frame times n / fps (n >= 1) either side of each of ``times``, within [t_lo, t_hi]."""
    found = []
    for t in times:
        n = math.floor(t * fps)
        found.extend(k / fps for k in (n, n + 1) if k >= 1 and t_lo <= k / fps <= t_hi)
    return found


def _scaled(wind: Wind, factor: float) -> Wind:
    scale = lambda v: tuple(float(factor * c) for c in v)
    return Wind(velocity=scale(wind.velocity), keys=tuple(WindKey(k.t, scale(k.velocity)) for k in wind.keys))


def _blockers(design: FogDesign, shift: np.ndarray, term_name=None) -> tuple[str, ...]:
    """The terms that the loop's displacement ``shift`` does not bring back, one line each, each named
    by ``term_name(i)`` (default ``term 4 'rolling wall' (polynomial)``)."""
    eps = 1e-9 * (1.0 + float(np.linalg.norm(shift)))
    out = []
    for i, term in enumerate(design.terms):
        if not term.enabled or term.wind == 0 or term.type == "cosine":
            continue
        delta = term.wind * shift
        label = term_name(i) if term_name else f"term {i}{f' {term.name!r}' if term.name else ''} ({term.type})"
        if term.type == "constant":
            continue
        if term.type == "polynomial":
            across = np.abs(np.asarray(term.axes) @ delta)
            if term.tiling == "periodic" or np.all(across <= eps):
                continue
            out.append(f"{label}: boxed (tiling none), so the wind carries it away; "
                       "make it periodic or set its wind to 0")
        elif term.type == "height":
            if abs(delta[1]) > eps:
                out.append(f"{label}: the wind moves it in y; take y out of the wind or set its wind to 0")
        elif term.type == "line" and term.length is None:
            direction = np.asarray(term.direction)
            if np.linalg.norm(delta - (delta @ direction) * direction) > eps:
                out.append(f"{label}: the wind moves it across its line; blow along the line or set its wind to 0")
        elif np.linalg.norm(delta) > eps:
            out.append(f"{label}: it has no period, so the wind carries it away; set its wind to 0")
    return tuple(out)


def _jumps(design: FogDesign, duration: float, track_name=None) -> tuple[str, ...]:
    """Tracks whose value at ``duration`` (read without wrapping) differs from their value at 0, each
    named by ``track_name(target)`` (default ``track <target>``)."""
    if design.animation is None:
        return ()
    name = track_name or (lambda target: f"track {target}")
    return tuple(f"{name(track.target)}: its value at {duration:g} s is not its value at 0 s, "
                 "so it jumps where the loop starts again"
                 for track in design.animation.tracks
                 if not np.allclose(track.value_at(duration), track.value_at(0.0), rtol=1e-12, atol=0.0))
