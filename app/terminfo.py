"""Quantities derived from a term that both the panels and the viewport show (no Qt here).

The per-family facts come from the registry (:mod:`fogcore.families`): which vec3 field a
gizmo drags (``Family.handle``) and where the density is half its peak (``Family.half_radius``).
"""
from __future__ import annotations

import numpy as np

from fogcore.families import family
from fogcore.families.scale import VISIBILITY

__all__ = ["VISIBILITY", "visibility_text", "handle_field", "handle_position", "half_radius"]


def visibility_text(k: float) -> str:
    """The meteorological visibility 3.912 / K of an extinction K (1/m), in words."""
    if k <= 0:
        return "no fog from this term" if k == 0 else "negative: removes fog"
    v = VISIBILITY / k
    if v < 10:          # three figures: a tabletop scene's fog is seen over centimetres
        return f"visibility {v:.3g} m"
    return f"visibility {v:,.1f} m" if v < 1e5 else f"visibility {v / 1000:,.0f} km"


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
