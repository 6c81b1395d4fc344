"""Quantities derived from a term that both the panels and the viewport show (no Qt here).

The per-family facts come from the registry (:mod:`fogcore.families`): which vec3 field a
gizmo drags (``Family.handle``) and where the density is half its peak (``Family.half_radius``).
:func:`shown_design` is the design as the viewport's gizmos show it at a time: where its fog is then.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from fogcore.families import family
from fogcore.families.scale import VISIBILITY

__all__ = ["VISIBILITY", "visibility_text", "handle_field", "handle_position", "half_radius", "shown_design",
           "wind_shift"]


def visibility_text(k: float) -> str:
    """The meteorological visibility 3.912 / K of an extinction K (1/m), in words: ``visibility 1304.0 m``,
    without a thousands separator, as the editor's number boxes write their numbers (the label said
    1,304.0 m beside the box's 1304.0 m)."""
    if k <= 0:
        return "no fog from this term" if k == 0 else "negative: removes fog"
    v = VISIBILITY / k
    if v < 10:          # three figures: a tabletop scene's fog is seen over centimetres
        return f"visibility {v:.3g} m"
    return f"visibility {v:.1f} m" if v < 1e5 else f"visibility {v / 1000:.0f} km"


def handle_field(term) -> str | None:
    """The name of the vec3 field a viewport gizmo drags (None: the term has no handle)."""
    return family(term.type).handle


def handle_position(term):
    """The world point (3,) a term is dragged by, or None for terms without a handle."""
    name = handle_field(term)
    return None if name is None else np.asarray(getattr(term, name), float)


def half_radius(term) -> float | None:
    """Distance (m) from the handle (a line: from the line) where the density is half its peak;
    None where the family has none or it is infinite."""
    fn = family(term.type).half_radius
    return None if fn is None else fn(term)


def wind_shift(design, index: int, t: float) -> np.ndarray:
    """How far (3,) the wind has moved term ``index`` at time ``t`` (seconds): its wind factor then
    times D(t). A handle shown at P stands for the field value P minus this."""
    return design.at(t).terms[index].wind * design.wind_displacement(t)


def shown_design(design, t: float):
    """``design`` with its terms as they are at time ``t`` (seconds), each handle moved by the wind:
    the tracks' values written in (:meth:`~fogcore.FogDesign.at`, no animation left) and the handle
    field plus the term's wind shift, so that a gizmo stands where its fog is. ``design`` itself when
    nothing moves."""
    if (design.animation is None or not design.animation.tracks) and design.wind.is_calm:
        return design
    still = design.at(t)
    displacement = still.wind_displacement(t)
    terms = []
    for term in still.terms:
        name = handle_field(term)
        if name is not None and term.wind and displacement.any():
            term = replace(term, **{name: tuple(float(v) for v in np.add(getattr(term, name),
                                                                         term.wind * displacement))})
        terms.append(term)
    return replace(still, terms=tuple(terms))
