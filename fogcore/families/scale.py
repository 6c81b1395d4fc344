"""Helpers the family records share: the visibility scale of a new term."""
from __future__ import annotations

VISIBILITY = 3.912
"""Koschmieder: the distance at which contrast falls to 2 % is 3.912 / K."""


def scene_extinction(size: float) -> float:
    """The extinction (1/m) that gives a visibility about the scene's size."""
    return VISIBILITY / max(float(size), 1.0)
