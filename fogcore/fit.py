"""Fit a fog design to another scene: the same fog relative to the scene's size.

A scene's *frame* is its bounding box's anchor, the centre of its floor
``(centre x, min y, centre z)``, and its size, the length of the box's diagonal.
Fitting a design from one frame to another applies the similarity

    x' = anchor' + s (x - anchor),   s = size' / size

to everything in the design that is a position or a length, and keeps every
optical depth: along the mapped ray a mapped fog has ``K'(x') = K(x) / s``, so
``tau`` over a scaled path, the transmittance image seen by a camera mapped
the same way and the fog's look relative to the scene are unchanged. Field by
field (see :data:`TERM_FIELD_KINDS`):

* positions (centres, a line's point) are mapped; a height fog's ``base`` too (its y);
* lengths (wavelength, sigma, radius, half widths, a segment's length, the
  design's ``max_distance``, ``sky_distance`` and ``start_distance``) times ``s``;
* a height fog's ``falloff`` (1/length) and every ``weight`` (extinction, 1/length)
  divided by ``s``; a potential's ``d`` (1/length^2) by ``s^2``; ``c`` stays;
* a cosine's ``phase`` and a polynomial's ``offset`` move with the anchor, so the
  waves and boxes stay over the same part of the scene;
* the wind's velocities (length per second) times ``s``; times, directions, axes,
  control values, colours, ``max_opacity`` and the wind factors stay;
* an animation track's keys are mapped as the field they target is.

A cosine's phase shift and a polynomial's offsets depend on its direction and
wavelength (its axes): they are computed from the design's still values, so a
track that animates a cosine's direction or wavelength (or a polynomial's axes)
while the anchor moves is fitted only approximately (the only inexact case).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from . import io
from .animation import pointer_tokens
from .design import FogDesign

COMMON_FIELD_KINDS = {"weight": "per_length"}
TERM_FIELD_KINDS = {
    "constant": {},
    "cosine": {"wavelength": "length", "phase": "phase"},
    "polynomial": {"half_width": "length", "offset": "offset"},
    "point": {"center": "position", "d": "per_area"},
    "line": {"point": "position", "length": "length", "d": "per_area"},
    "sphere": {"center": "position", "radius": "length", "d": "per_area"},
    "height": {"base": "height", "falloff": "per_length"},
    "gaussian": {"center": "position", "sigma": "length"},
}
"""How each term field changes under the fit: ``position`` mapped, ``height`` its y mapped,
``length`` times s, ``per_length`` divided by s, ``per_area`` divided by s^2, ``phase`` and
``offset`` moved with the anchor; fields not named stay as they are."""
TOP_FIELD_KINDS = {"max_distance": "length", "sky_distance": "length", "start_distance": "length"}


@dataclass(frozen=True)
class SceneFrame:
    """A scene's anchor (the centre of its floor, (3,)) and size (its bounds' diagonal), scene units."""

    anchor: tuple[float, float, float]
    size: float

    @classmethod
    def of(cls, bounds) -> "SceneFrame":
        """The frame of a bounding box ``bounds`` ((2, 3): min, max); ValueError for an empty or
        non-finite box."""
        b = np.asarray(bounds, dtype=np.float64).reshape(2, 3)
        size = float(np.linalg.norm(b[1] - b[0]))
        if not np.all(np.isfinite(b)) or not size > 0:
            raise ValueError(f"scene bounds {b.tolist()} have no size; give a box with min < max")
        centre = b.mean(axis=0)
        return cls(anchor=(float(centre[0]), float(b[0, 1]), float(centre[2])), size=size)


@dataclass(frozen=True)
class Similarity:
    """``x' = to_anchor + scale (x - from_anchor)``: what :func:`fit_to_scene` applies."""

    from_anchor: np.ndarray
    to_anchor: np.ndarray
    scale: float

    @classmethod
    def between(cls, from_bounds, to_bounds) -> "Similarity":
        a, b = SceneFrame.of(from_bounds), SceneFrame.of(to_bounds)
        return cls(np.array(a.anchor), np.array(b.anchor), b.size / a.size)

    def point(self, x) -> np.ndarray:
        """Map points (..., 3)."""
        return self.to_anchor + self.scale * (np.asarray(x, dtype=np.float64) - self.from_anchor)

    # --- one value of a field of the given kind ------------------------------------

    def value(self, kind: str, value, rest: list[str], term: dict | None):
        """The fitted ``value`` of a field of ``kind``; ``rest``: the pointer's tokens below the
        field (a component of a vector); ``term``: the term's original document."""
        if value is None:
            return None
        s = self.scale
        if kind == "length":
            return _map(value, lambda v: v * s)
        if kind == "per_length":
            return _map(value, lambda v: v / s)
        if kind == "per_area":
            return _map(value, lambda v: v / (s * s))
        if kind == "height":
            return self.to_anchor[1] + s * (value - self.from_anchor[1])
        if kind == "position":
            if rest:
                k = int(rest[0])
                return float(self.to_anchor[k] + s * (value - self.from_anchor[k]))
            return self.point(value).tolist()
        if kind == "phase":
            d = np.asarray(term["direction"], dtype=np.float64)
            shift = 2.0 * math.pi / term["wavelength"] * float(d @ (self.from_anchor - self.to_anchor / s))
            return value + math.remainder(shift, 2.0 * math.pi)
        if kind == "offset":
            axes = np.asarray(term["axes"], dtype=np.float64)
            fixed = axes @ self.to_anchor - s * (axes @ self.from_anchor)  # off' = a.o' + s (off - a.o)
            if rest:
                k = int(rest[0])
                return float(fixed[k] + s * value)
            return (fixed + s * np.asarray(value, dtype=np.float64)).tolist()
        raise ValueError(f"unknown field kind {kind!r}")


def _map(value, fn):
    if isinstance(value, list):
        return [_map(v, fn) for v in value]
    return fn(value)


def field_kind(document: dict, tokens: list[str]) -> tuple[str | None, list[str], dict | None]:
    """(kind, tokens below the field, the term's document or None) for a pointer's ``tokens``
    into a complete design document; kind None: the value stays."""
    if len(tokens) >= 3 and tokens[0] == "terms":
        term = document["terms"][int(tokens[1])]
        kinds = {**COMMON_FIELD_KINDS, **TERM_FIELD_KINDS.get(term.get("type"), {})}
        return kinds.get(tokens[2]), tokens[3:], term
    if len(tokens) == 1 and tokens[0] in TOP_FIELD_KINDS:
        return TOP_FIELD_KINDS[tokens[0]], [], None
    if tokens[:2] == ["wind", "velocity"]:
        return "length", tokens[2:], None
    if len(tokens) >= 4 and tokens[0] == "wind" and tokens[1] == "keys" and tokens[3] == "velocity":
        return "length", tokens[4:], None
    return None, [], None


def fit_to_scene(design: FogDesign, from_bounds, to_bounds) -> FogDesign:
    """``design`` (made for a scene of ``from_bounds``) refitted to a scene of ``to_bounds``
    ((2, 3) boxes, min and max): see the module docstring for what changes and why."""
    return apply_similarity(design, Similarity.between(from_bounds, to_bounds))


def apply_similarity(design: FogDesign, similarity: Similarity) -> FogDesign:
    """``design`` with ``similarity`` applied to its positions and lengths (module docstring)."""
    original = io.to_dict(design, complete=True)
    fitted = copy.deepcopy(original)
    pointers = [["terms", str(i), name] for i, term in enumerate(original["terms"]) for name in term]
    pointers += [[name] for name in TOP_FIELD_KINDS]
    if "wind" in original:
        pointers.append(["wind", "velocity"])
        pointers += [["wind", "keys", str(k), "velocity"] for k in range(len(original["wind"].get("keys", [])))]
    for tokens in pointers:
        kind, rest, term = field_kind(original, tokens)
        if kind is not None:
            parent = fitted
            for token in tokens[:-1]:
                parent = parent[int(token) if isinstance(parent, list) else token]
            parent[tokens[-1]] = similarity.value(kind, parent[tokens[-1]], rest, term)
    for track in fitted.get("animation", {}).get("tracks", []):
        kind, rest, term = field_kind(original, pointer_tokens(track["target"]))
        if kind is not None:
            for key in track["keys"]:
                key["value"] = similarity.value(kind, key["value"], rest, term)
    return io.from_dict(fitted, source=f"<{design.name or 'design'} fitted to the scene>")
