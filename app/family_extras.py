"""What the editor shows of a term family beyond its fields (no Qt here).

The inspector builds a family's editor from its :class:`fogcore.families.Field` records (labels,
limits, tooltips), the gizmos read ``Family.handle`` and ``Family.half_radius``, a new term is
``Family.new_term``. What the registry does not say, the editor's own words and read-outs, is
here, per family, and is optional: a family missing from these tables gets the defaults (its
formula in the Add menu, no read-outs, rings at its half-density radius). So adding a family
touches this file at most (a family with a widget of its own, like the polynomial's curve, also
names its editor in ``app/inspector.py``'s ``CUSTOM_EDITORS``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from fogcore.families import UI, family

from .terminfo import half_radius, visibility_text

ADD_HELP = {
    "constant": "the same density everywhere",
    "cosine": "waves along a direction",
    "polynomial": "a drawn profile (Bernstein curve), tiled",
    "point": "a blob around a point",
    "line": "a sheet around a line or segment",
    "sphere": "a ball with a flat core",
    "height": "exponential height fog",
    "gaussian": "a soft radial blob",
}
"""The Add menu's words for each type (default: its formula)."""

NOTES = {"constant": "The same extinction everywhere: the weight is K in 1/m."}
"""A line the inspector shows above a family's fields."""


def add_help(kind: str) -> str:
    return ADD_HELP.get(kind) or family(kind).formula


@dataclass(frozen=True)
class Toggle:
    """A check box that turns a nullable field on and off: its text, the undo text's first word,
    and the value the field gets when turned on with no earlier value (from the scene's size, m)."""

    text: str
    undo: str
    default: Callable[[float], float]
    tip: str = ""


TOGGLES = {("line", "length"): Toggle("segment of finite length", "Segment", lambda size: round(size / 5, 3),
                                      "On: a segment from the point along the direction, of the length below; "
                                      "off: an infinite line")}


@dataclass(frozen=True)
class Derived:
    """An editable quantity derived from a term's fields: shown with ``get(term)`` (None: disabled),
    edited through ``fields(term, value)`` (the fields to change, or why the value is refused: a
    clause that follows "it", as "must be more than the sphere's radius, 5 m").
    ``fit``: how it scales with the scene, as a :class:`fogcore.families.Field`'s ``fit`` ("length":
    its box follows the scene's size like the fields' lengths)."""

    ui: UI
    get: Callable
    fields: Callable
    undo: str
    tip: str = ""
    fit: str | None = None


def _d_for_half_radius(term, r):
    core = term.radius ** 2 if term.type == "sphere" else 0.0
    if r * r <= core:
        return f"must be more than the sphere's radius, {term.radius:g} m (inside it the density is flat)"
    return {"d": term.c / (r * r - core)}


_HALF = Derived(UI("Half-density radius", 1e-4, 1e7, 0.1, 1000.0, log=True, suffix=" m"), half_radius,
                _d_for_half_radius, "Change half-density radius",
                "Distance from the centre (a line: from the line) where the density is half its peak, in scene "
                "units (here metres); setting it sets d", fit="length")
DERIVED = {"point": (_HALF,), "line": (_HALF,), "sphere": (_HALF,)}


def _scale_height(term) -> str:
    return "infinite (constant)" if term.falloff == 0 else f"{1 / term.falloff:.2f} m (density /e per this height)"


def _peak(term) -> str:
    return f"K = {term.weight / term.c:.4g} /m at the centre ({visibility_text(term.weight / term.c)})"


_PEAK = (("Peak", _peak),)
READOUTS = {
    "height": (("Scale height", _scale_height),),
    "gaussian": (("Half density at", lambda term: f"r = {term.sigma * math.sqrt(2 * math.log(2)):.3f} m"),),
    "point": _PEAK, "line": _PEAK, "sphere": _PEAK,
}
"""Read-only lines (label, term -> text) below a family's fields, their numbers without a thousands separator
as the boxes above them write theirs."""

RINGS = {"gaussian": ("sigma",), "sphere": ("radius", None)}
"""The gizmo's rings: field names whose values are radii, None for the half-density radius
(default: the half-density radius alone)."""


def gizmo_radii(term) -> list[float]:
    """The radii (m) of the rings drawn around a term's handle."""
    out = []
    for name in RINGS.get(term.type, (None,)):
        r = half_radius(term) if name is None else getattr(term, name)
        if r is not None:
            out.append(float(r))
    return out
