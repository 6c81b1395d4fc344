"""Fit a fog design to another scene: the same fog relative to the scene's size and height range.

A scene's *frame* (:class:`SceneFrame`) is its bounding box's anchor, the centre of its floor
``(centre x, min y, centre z)``, its width ``W = max(dx, dz)`` and its height range
``H = max(dy, W / 100)``. Fitting a design from one frame to another applies the map

    x' = anchor' + A (x - anchor),   A = diag(h, v, h),   h = W' / W,   v = H' / H

and divides every extinction by ``h``, so that along mapped horizontal paths the optical
depth, hence the visibility relative to the scene's width, stays. Field by field
(:data:`TERM_FIELD_KINDS`):

* positions (centres, a line's point, a height fog's ``base``) are mapped;
* every ``weight`` (extinction, 1/length) is divided by ``h``, a height fog's ``falloff``
  (1/height) by ``v``;
* a cosine's wave vector ``k = 2 pi / wavelength * direction`` and a polynomial's axes
  become ``A^-T k`` (directions and wavelengths, half widths, offsets and phase follow), so
  their layers keep their place and tilt relative to the scene;
* the radial families (point, line, sphere, gaussian) stay round: their lengths (``sigma``,
  ``radius``, ``1 / sqrt(d)``) scale with ``h``; a line's direction and length are mapped;
* the wind's velocities are mapped by ``A`` (length per second); ``max_distance``,
  ``sky_distance`` and ``start_distance`` (view distances) scale with ``h``;
* times, control values, colours, ``max_opacity``, ``c`` and the wind factors stay;
* an animation track's keys are mapped as the field they target is.

:func:`fit_design` (Design > Fit to Scene) reads where the design's own fog is
(:class:`fogcore.fit_extent.FogExtent`) instead of assuming the scene it was made for. A design
*fits* a scene when its positioned parts lie within the scene's frame box (``W`` square, ``H``
high, from the floor), give or take :data:`FIT_MARGIN` of its size, no axis group (horizontal,
vertical) is larger than the box plus those margins, and one is at least :data:`FIT_SMALLEST` of
it. A design that fits is returned as it is; any other is mapped by the similarity (``h == v``)
that makes its extent fill the box on its tighter group: the horizontal centre onto the box's, the
lowest positioned height onto the floor, about the origin on axes where nothing has a place. The
result fits, so a second fit is the identity.

When the scene is scaled the same way in all three axes (``h == v``) the fit is a similarity
and exact for every term: the transmittance image seen by a camera mapped the same way is
unchanged. Otherwise it is exact for the constant, cosine, polynomial and height terms
(their density is ``K(x) / h``), and the radial terms keep their round shape instead of being
squashed. A cosine's or polynomial's values that depend on one another (its phase or offsets
on its direction or axes) are fitted from the design's still values, so a track animating a
cosine's direction or a polynomial's axes is fitted approximately while the anchor moves.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from . import io
from .animation import pointer_tokens
from .design import FogDesign
from .errors import DesignError
from .families import COMMON_FIELDS, FAMILIES
from .fit_extent import FogExtent

TERM_FIELD_KINDS = {
    kind: {f.name: f.fit for f in COMMON_FIELDS + family.fields if f.fit is not None}
    for kind, family in FAMILIES.items()
}
"""How each term field changes under the fit (see :meth:`SceneFit.value`), from the fields'
descriptions (``Field.fit``); fields without one stay."""
TOP_FIELD_KINDS = {"max_distance": "length", "sky_distance": "length", "start_distance": "length"}
FIT_MARGIN = 0.25
"""How far past the scene's frame box (a fraction of its width, or height) a design that fits may reach."""
FIT_SMALLEST = 1.0 / 20.0
"""A design with a positioned part whose every axis group is smaller than this fraction of the scene's
is scaled up to fill the scene."""


@dataclass(frozen=True)
class SceneFrame:
    """A scene's anchor (the centre of its floor, (3,)), width and height range, in scene units."""

    anchor: tuple[float, float, float]
    width: float
    height: float

    @classmethod
    def of(cls, bounds) -> "SceneFrame":
        """The frame of a bounding box ``bounds`` ((2, 3): min, max); ValueError for an empty or
        non-finite box."""
        b = np.asarray(bounds, dtype=np.float64).reshape(2, 3)
        if not np.all(np.isfinite(b)):
            raise ValueError(f"scene bounds {b.tolist()} are not finite; give a box with finite corners")
        dx, dy, dz = b[1] - b[0]
        width = max(dx, dz) if max(dx, dz) > 0 else dy
        if not width > 0:
            raise ValueError(f"scene bounds {b.tolist()} have no size; give a box with min < max")
        centre = b.mean(axis=0)
        return cls(anchor=(float(centre[0]), float(b[0, 1]), float(centre[2])), width=float(width),
                   height=float(max(dy, width / 100.0)))

    @property
    def size(self) -> float:
        """The diagonal of the frame's box (width, height, width), scene units."""
        return math.sqrt(2.0 * self.width ** 2 + self.height ** 2)


@dataclass(frozen=True)
class SceneFit:
    """``x' = to_anchor + scale * (x - from_anchor)`` with ``scale = (h, v, h)``: what
    :func:`fit_to_scene` applies. ``why``: what set the scale, in words, for a message ("" if nothing
    but the two scenes' frames did)."""

    from_anchor: np.ndarray
    to_anchor: np.ndarray
    scale: np.ndarray
    why: str = ""

    @classmethod
    def between(cls, from_bounds, to_bounds) -> "SceneFit":
        a, b = SceneFrame.of(from_bounds), SceneFrame.of(to_bounds)
        h, v = b.width / a.width, b.height / a.height
        return cls(np.array(a.anchor), np.array(b.anchor), np.array([h, v, h]))

    @property
    def horizontal(self) -> float:
        """h: the factor of horizontal lengths (and of all lengths of the radial terms)."""
        return float(self.scale[0])

    @property
    def uniform(self) -> bool:
        """True for a similarity (the same factor on every axis)."""
        return bool(self.scale[0] == self.scale[1])

    def point(self, x) -> np.ndarray:
        """Map points (..., 3)."""
        return self.to_anchor + self.scale * (np.asarray(x, dtype=np.float64) - self.from_anchor)

    def _wave(self, direction) -> tuple[np.ndarray, float]:
        """(unit A^-T d, |A^-T d|) for a unit direction d: a plane wave's new direction and the factor
        its wave number is multiplied by."""
        d = np.asarray(direction, dtype=np.float64)
        if self.uniform:  # a similarity turns no direction (and renormalising would change last digits)
            return d, 1.0 / self.horizontal
        b = d / self.scale
        n = float(np.linalg.norm(b))
        return b / n, n

    def _unit_wave(self, direction) -> list[float]:
        return self._wave(direction)[0].tolist()

    def _unit_waves(self, axes) -> list[list[float]]:
        return [self._unit_wave(a) for a in axes]

    def _line_direction(self, direction) -> list[float]:
        if self.uniform:
            return list(direction)
        mapped = np.asarray(direction, dtype=np.float64) * self.scale
        return (mapped / np.linalg.norm(mapped)).tolist()

    # --- one value of a field of the given kind ------------------------------------

    def value(self, kind: str, value, rest: list[str], term: dict | None):
        """The fitted ``value`` of a field of ``kind``; ``rest``: the pointer's tokens below the
        field (a component, an axis); ``term``: the term's original document."""
        if value is None:
            return None
        h, v = self.horizontal, float(self.scale[1])
        if kind == "length":
            return _map(value, lambda x: x * h)
        if kind == "extinction":
            return _map(value, lambda x: x / h)
        if kind == "per_area":
            return _map(value, lambda x: x / (h * h))
        if kind == "per_height":
            return value / v
        if kind == "height":
            return float(self.to_anchor[1] + v * (value - self.from_anchor[1]))
        if kind == "position":
            if rest:
                k = int(rest[0])
                return float(self.to_anchor[k] + self.scale[k] * (value - self.from_anchor[k]))
            return self.point(value).tolist()
        if kind == "wave_direction":  # a cosine's direction, each of a polynomial's axes
            field, fit = ("direction", self._unit_wave) if term["type"] == "cosine" else ("axes", self._unit_waves)
            return _substituted(term[field], rest, value, fit)
        if kind == "wavelength":
            return value / self._wave(term["direction"])[1]
        if kind == "phase":
            k = 2.0 * math.pi / term["wavelength"] * np.asarray(term["direction"], dtype=np.float64)
            shift = float(k @ self.from_anchor - (k / self.scale) @ self.to_anchor)
            return value + math.remainder(shift, 2.0 * math.pi)
        if kind in ("half_width", "offset"):
            axes = np.asarray(term["axes"], dtype=np.float64)
            fitted = [self._wave(a) for a in axes]
            if kind == "half_width":
                per_axis = lambda k, hw: hw / fitted[k][1]  # noqa: E731
            else:  # off' = a'.o' + (off - a.o) / n  (q keeps its value at mapped points)
                per_axis = lambda k, off: float(  # noqa: E731
                    fitted[k][0] @ self.to_anchor + (off - axes[k] @ self.from_anchor) / fitted[k][1])
            if rest:
                return per_axis(int(rest[0]), value)
            return [per_axis(k, x) for k, x in enumerate(value)]
        if kind == "line_direction":
            return _substituted(term["direction"], rest, value, self._line_direction)
        if kind == "line_length":
            return value * float(np.linalg.norm(np.asarray(term["direction"], dtype=np.float64) * self.scale))
        raise ValueError(f"unknown field kind {kind!r}")


def _substituted(whole, rest: list[str], value, fit):
    """The part ``rest`` of ``fit(whole with value at rest)``: fits one component of a vector (a track
    that animates ``/terms/0/direction/1``) as part of the whole vector."""
    if not rest:
        return fit(value)
    whole = copy.deepcopy(whole)
    node = whole
    for token in rest[:-1]:
        node = node[int(token)]
    node[int(rest[-1])] = value
    fitted = fit(whole)
    for token in rest:
        fitted = fitted[int(token)]
    return fitted


def _map(value, fn):
    if isinstance(value, list):
        return [_map(x, fn) for x in value]
    return fn(value)


def field_kind(document: dict, tokens: list[str]) -> tuple[str | None, list[str], dict | None]:
    """(kind, tokens below the field, the term's document or None) for a pointer's ``tokens``
    into a complete design document; kind None: the value stays."""
    if len(tokens) >= 3 and tokens[0] == "terms":
        term = document["terms"][int(tokens[1])]
        return TERM_FIELD_KINDS.get(term.get("type"), {}).get(tokens[2]), tokens[3:], term
    if len(tokens) == 1 and tokens[0] in TOP_FIELD_KINDS:
        return TOP_FIELD_KINDS[tokens[0]], [], None
    if tokens[:2] == ["wind", "velocity"]:
        return "position_delta", tokens[2:], None
    if len(tokens) >= 4 and tokens[0] == "wind" and tokens[1] == "keys" and tokens[3] == "velocity":
        return "position_delta", tokens[4:], None
    return None, [], None


def fit_design(design: FogDesign, bounds) -> FogDesign:
    """``design`` fitted to a scene of ``bounds`` ((2, 3): min, max) from its own extent (module
    docstring): ``design`` itself when it already fits, so ``fit_design(fit_design(d, b), b)`` is
    ``fit_design(d, b)``."""
    fit = design_fit(design, bounds)
    return design if fit is None else apply_fit(design, fit)


def design_fit(design: FogDesign, bounds) -> SceneFit | None:
    """The similarity :func:`fit_design` applies to ``design`` for a scene of ``bounds``; None when the
    design already fits the scene."""
    frame, extent = SceneFrame.of(bounds), FogExtent.of(design)
    groups = [(size, placed, scene) for (size, placed), scene in ((extent.horizontal_size(), frame.width),
                                                                   (extent.vertical_size(), frame.height)) if size]
    if _fits(extent, frame, groups):
        return None
    scale, why = min(((scene / size, f"the design's fog is {size:.3g} {word} and the scene {scene:.3g}")
                      for (size, _, scene), word in zip(groups, ("across", "high"))), default=(1.0, ""))
    x, y, z = extent.intervals
    centre = np.array(frame.anchor)
    from_anchor = [0.5 * (x[0] + x[1]) if x else 0.0, y[0] if y else 0.0, 0.5 * (z[0] + z[1]) if z else 0.0]
    to_anchor = [centre[0] if x else 0.0, centre[1] if y else 0.0, centre[2] if z else 0.0]
    return SceneFit(np.array(from_anchor), np.array(to_anchor), np.full(3, scale), why)


def short_view_note(design: FogDesign, bounds, fix: str = "raise Max distance in the Fog settings") -> str | None:
    """A line for a design whose ``max_distance`` is under the width ``W`` of a scene of ``bounds``
    (its :class:`SceneFrame`), else None. Everything farther than it is the fog's colour, so across such
    a scene the far side is a wall of fog. A design of patterns alone fits any scene as it is (its view
    distances unscaled), so Fit to Scene says this instead of changing it (a short view may be meant).
    ``fix``: how to raise it where the line is read (the editor's words by default)."""
    width = SceneFrame.of(bounds).width
    if not design.max_distance < width:
        return None
    return (f"its max distance ({design.max_distance:.4g}) is under the scene's width ({width:.4g}), so everything "
            f"farther is fully fogged: {fix} if that is not meant")


def _fits(extent: FogExtent, frame: SceneFrame, groups) -> bool:
    """True when the positioned parts lie in the frame's box (within the margins), no group's size
    is over 1 + 2 FIT_MARGIN of the scene's and, where something has a place, one group is at least
    FIT_SMALLEST of it (a pattern alone may be as fine as it likes). Any design :func:`design_fit`
    maps passes: its largest group is then the scene's size."""
    ratios = [size / scene for size, _, scene in groups]
    if any(r > 1.0 + 2.0 * FIT_MARGIN for r in ratios):
        return False
    if any(placed for _, placed, _ in groups) and max(ratios) < FIT_SMALLEST:
        return False
    cx, floor, cz = frame.anchor
    w, h = frame.width, frame.height
    boxes = ((cx - w / 2, cx + w / 2, w), (floor, floor + h, h), (cz - w / 2, cz + w / 2, w))
    return all(interval is None or (low - FIT_MARGIN * size <= interval[0] and interval[1] <= high + FIT_MARGIN * size)
               for interval, (low, high, size) in zip(extent.intervals, boxes))


def fit_to_scene(design: FogDesign, from_bounds, to_bounds) -> FogDesign:
    """``design`` (made for a scene of ``from_bounds``) refitted to a scene of ``to_bounds``
    ((2, 3) boxes, min and max): see the module docstring for what changes and why."""
    return apply_fit(design, SceneFit.between(from_bounds, to_bounds))


def apply_fit(design: FogDesign, fit: SceneFit) -> FogDesign:
    """``design`` with ``fit`` applied to its positions, lengths and extinctions (module docstring)."""
    source = f"<{design.name or 'design'} fitted to the scene>"
    if not np.all(np.isfinite(fit.scale)):               # a fog 1e-323 across: the scale overflows float64
        raise DesignError([f"{source}: the fit would scale lengths by {fit.horizontal:.4g}"
                           f"{f', as {fit.why}' if fit.why else ''}; fit the design to a scene nearer its own size"])
    try:
        return io.from_dict(fitted_document(design, fit), source=source)
    except DesignError as error:
        # a valid design leaves the format's bounds only for a scene of an extreme size (1e12 units), or a
        # design whose fog is of one (a sigma of 1e-150, a d of 5e-324): ``why`` says which
        cause = f", as {fit.why}" if fit.why else ""
        raise DesignError([f"{problem} (the fit scales lengths by {fit.horizontal:.4g}{cause}); fit the design to a "
                           "scene nearer its own size" for problem in error.problems]) from None


def fitted_document(design: FogDesign, fit: SceneFit) -> dict:
    """The design document (``io.to_dict(complete=True)``'s) of ``design`` with ``fit`` applied, not yet
    loaded: its numbers may leave the format's bounds."""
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
            parent[tokens[-1]] = _value(fit, kind, parent[tokens[-1]], rest, term)
    for track in fitted.get("animation", {}).get("tracks", []):
        kind, rest, term = field_kind(original, pointer_tokens(track["target"]))
        if kind is not None:
            for key in track["keys"]:
                key["value"] = _value(fit, kind, key["value"], rest, term)
    return fitted


def _value(fit: SceneFit, kind, value, rest, term):
    if kind == "position_delta":  # a velocity: mapped by A without the anchors
        if rest:
            return value * float(fit.scale[int(rest[0])])
        return (np.asarray(value, dtype=np.float64) * fit.scale).tolist()
    return fit.value(kind, value, rest, term)
