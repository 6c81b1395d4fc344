"""Where a design's fog has a place and a size of its own: what Fit to Scene compares with the scene.

:meth:`FogExtent.of` reads the design's enabled terms with a weight (still values, tracks and wind
not applied) and collects, per axis, the interval its *positioned* parts cover, in scene units:

* point, sphere, gaussian: the centre; in x and z also +- the half-density radius (the
  family's ``half_radius``); only the centre in y, so a half-buried blob does not lower the floor;
* line with a ``length``: the segment's ends (+- the half-density radius in x and z); an infinite
  line: its point on the axes its direction does not run along;
* polynomial with ``tiling: none``: the exact range of each axis over its tile, where the tile
  bounds it (a slab across y bounds only y);
* height: ``base`` to ``base + 1 / falloff`` (one scale height; none beyond MAX_LENGTH).

Constants, cosines and periodic polynomials have no place; their *periods* (a cosine's wavelength,
``2 half_width`` of a periodic axis) give a size for an axis group (horizontal: x and z; vertical: y)
where nothing is positioned: the group the period's direction runs most along.

Every part is a point set or length that a similarity ``x' = a' + s (x - a)`` maps exactly, so the
extent of a uniformly fitted design is the fitted extent (what makes Fit to Scene idempotent).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .design import FogDesign
from .families.base import MAX_LENGTH

Interval = tuple[float, float]


@dataclass(frozen=True)
class FogExtent:
    """Per axis (0 x, 1 y, 2 z) the interval the positioned parts cover, or None; and the largest
    period with no place, per group (horizontal, vertical), or None. Scene units."""

    intervals: tuple[Interval | None, Interval | None, Interval | None]
    horizontal_period: float | None
    vertical_period: float | None

    @classmethod
    def of(cls, design: FogDesign) -> "FogExtent":
        parts: list[list[Interval]] = [[], [], []]
        periods: list[list[float]] = [[], []]
        for term in design.terms:
            if term.enabled and term.weight != 0:
                _collect(term, parts, periods)
        return cls(tuple((min(a for a, _ in p), max(b for _, b in p)) if p else None for p in parts),
                   max(periods[0], default=None), max(periods[1], default=None))

    def horizontal_size(self) -> tuple[float | None, bool]:
        """(the wider of the x and z intervals, True), else (the horizontal period, False); None: neither."""
        widths = [i[1] - i[0] for i in (self.intervals[0], self.intervals[2]) if i is not None]
        return (max(widths), True) if widths else (self.horizontal_period, False)

    def vertical_size(self) -> tuple[float | None, bool]:
        """(the y interval's height, True), else (the vertical period, False); None: neither."""
        y = self.intervals[1]
        return (y[1] - y[0], True) if y is not None else (self.vertical_period, False)


def _collect(term, parts: list[list[Interval]], periods: list[list[float]]) -> None:
    kind = term.type
    if kind in ("point", "sphere", "gaussian"):
        r = term.family.half_radius(term)
        c = term.center
        parts[1].append((c[1], c[1]))
        if r is not None:
            for k in (0, 2):
                parts[k].append((c[k] - r, c[k] + r))
    elif kind == "line":
        r = term.family.half_radius(term) or 0.0
        p = np.asarray(term.point, dtype=np.float64)
        if term.length is not None:
            q = p + term.length * np.asarray(term.direction, dtype=np.float64)
            for k in range(3):
                grow = 0.0 if k == 1 else r
                parts[k].append((float(min(p[k], q[k])) - grow, float(max(p[k], q[k])) + grow))
        else:
            for k in range(3):
                if term.direction[k] == 0:
                    grow = 0.0 if k == 1 else r
                    parts[k].append((float(p[k]) - grow, float(p[k]) + grow))
    elif kind == "height":
        if term.falloff > 1.0 / MAX_LENGTH:     # a scale height beyond 1e9 (1 / 5e-324 is inf) is a haze, no place
            parts[1].append((term.base, term.base + 1.0 / term.falloff))
    elif kind == "polynomial":
        axes = np.asarray(term.axes, dtype=np.float64)
        half = np.broadcast_to(np.asarray(term.half_width, dtype=np.float64), (len(axes),))
        if term.tiling == "none":
            offset = np.broadcast_to(np.asarray(term.offset, dtype=np.float64), (len(axes),))
            for k in range(3):
                interval = _tile_range(axes, offset, half, k)
                if interval is not None:
                    parts[k].append(interval)
        else:
            for a, h in zip(axes, half):
                periods[_group(a)].append(2.0 * float(h))
    elif kind == "cosine":
        periods[_group(term.direction)].append(float(term.wavelength))


def _group(direction) -> int:
    """0 for a direction that runs more across than up (|y| < 1/sqrt 2 of a unit vector), else 1."""
    return 0 if abs(direction[1]) < math.sqrt(0.5) else 1


def _tile_range(axes: np.ndarray, offset: np.ndarray, half: np.ndarray, k: int) -> Interval | None:
    """The range of coordinate ``k`` over ``|axes[j] . x - offset[j]| <= half[j]`` for all j, or None
    where it is unbounded (e_k is not a combination of the axes)."""
    e = np.eye(3)[k]
    weights, *_ = np.linalg.lstsq(axes.T, e, rcond=None)
    if not np.allclose(axes.T @ weights, e, atol=1e-9):
        return None
    middle, spread = float(weights @ offset), float(np.abs(weights) @ half)
    return middle - spread, middle + spread
