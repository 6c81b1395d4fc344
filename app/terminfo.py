"""Quantities derived from a term that both the panels and the viewport show (no Qt here)."""
from __future__ import annotations

import math

VISIBILITY = 3.912
"""Koschmieder: the distance at which contrast falls to 2 % is 3.912 / K."""


def visibility_text(k: float) -> str:
    if k <= 0:
        return "no fog from this term" if k == 0 else "negative: removes fog"
    v = VISIBILITY / k
    return f"visibility {v:,.1f} m" if v < 1e5 else f"visibility {v / 1000:,.0f} km"


def half_radius(term) -> float | None:
    """Distance from the centre (line: from the line) where the density is half the peak."""
    if term.d <= 0:
        return None
    core = term.radius ** 2 if getattr(term, "type", "") == "sphere" else 0.0
    return math.sqrt(term.c / term.d + core)
