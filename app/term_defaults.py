"""New terms scaled to the scene (``Family.new_term`` of the registry), no Qt."""
from __future__ import annotations

import numpy as np

from fogcore.families import family


def scene_extent(scene) -> tuple[np.ndarray, float]:
    """(centre (3,), size) of the scene's bounds, or of a 100 m box when there is no scene."""
    bounds = getattr(scene, "bounds", None) if scene is not None else None
    if bounds is not None:
        try:
            lo, hi = (np.asarray(b, dtype=float) for b in bounds)
            return (lo + hi) / 2, float(np.max(hi - lo))
        except (TypeError, ValueError):
            pass
    return np.zeros(3), 100.0


def new_term(kind: str, scene=None):
    """A sensible new term of type ``kind`` for ``scene`` (a fogcore.scene.Scene, or None)."""
    return family(kind).new_term(*scene_extent(scene))
