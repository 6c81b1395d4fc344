"""New terms scaled to the scene and to the fog the design already has (:mod:`fogcore.new_terms`), no Qt."""
from __future__ import annotations

import numpy as np

from fogcore import new_terms

NO_SCENE_BOUNDS = ((-50.0, -50.0, -50.0), (50.0, 50.0, 50.0))
"""The box (metres) new terms are sized for when no scene is open."""


def scene_extent(scene) -> tuple[np.ndarray, float]:
    """(centre (3,), size) of the scene's bounds, or of a 100 m box when there is no scene."""
    low, high = (np.asarray(b, dtype=float) for b in _bounds(scene))
    return (low + high) / 2, float(np.max(high - low))


def _bounds(scene):
    bounds = getattr(scene, "bounds", None) if scene is not None else None
    if bounds is not None:
        try:
            low, high = (np.asarray(b, dtype=float).reshape(3) for b in bounds)
            return low, high
        except (TypeError, ValueError):
            pass
    return NO_SCENE_BOUNDS


def new_term(kind: str, scene=None, design=None, t: float = 0.0):
    """A sensible new term of type ``kind`` for ``scene`` (a fogcore.scene.Scene, or None), added to
    ``design`` at time ``t`` (seconds; None: as if to an empty design): seen from the scene's
    default camera, at most a share of the fog the design already has (:func:`fogcore.new_terms.new_term`)."""
    camera = getattr(scene, "camera", None) if scene is not None else None
    eye = camera().eye if callable(camera) else None
    return new_terms.new_term(kind, _bounds(scene), design, eye, t)
