"""Sensible new terms, scaled to the scene when one is loaded."""
from __future__ import annotations

import numpy as np

from fogcore import TERM_TYPES


def scene_extent(document) -> tuple[np.ndarray, float]:
    """(centre (3,), size) of the scene's bounds, or of a 100 m box when there is no scene."""
    scene = getattr(document, "scene", None)
    bounds = getattr(scene, "bounds", None) if scene is not None else None
    if bounds is not None:
        try:
            lo, hi = (np.asarray(b, dtype=float) for b in bounds)
            return (lo + hi) / 2, float(np.max(hi - lo))
        except (TypeError, ValueError):
            pass
    return np.zeros(3), 100.0


def new_term(kind: str, document=None):
    centre, size = scene_extent(document)
    c = tuple(float(v) for v in centre)
    cls = TERM_TYPES[kind]
    k = 3.912 / max(size, 1.0)  # visibility about the scene's size
    if kind == "constant":
        return cls(weight=round(k, 6))
    if kind == "cosine":
        return cls(weight=round(k / 2, 6), direction=(1.0, 0.0, 0.0), wavelength=round(size / 4, 3), phase=0.0)
    if kind == "polynomial":
        return cls(weight=round(k, 6), axes=((0.0, 1.0, 0.0),), half_width=(round(size / 10, 3),), offset=(0.0,),
                   control=(1.0, 0.2, 0.0, 0.2, 1.0), tiling="periodic")
    r = size / 20
    if kind == "point":
        return cls(weight=round(4 * k, 6), center=c, c=1.0, d=round(1.0 / r ** 2, 8))
    if kind == "line":
        return cls(weight=round(4 * k, 6), point=c, direction=(1.0, 0.0, 0.0), c=1.0, d=round(1.0 / r ** 2, 8))
    if kind == "sphere":
        return cls(weight=round(4 * k, 6), center=c, radius=round(r, 3), c=1.0, d=round(1.0 / r ** 2, 8))
    if kind == "height":
        return cls(weight=round(4 * k, 6), base=round(float(centre[1]) - size / 10, 3), falloff=round(20 / size, 5))
    if kind == "gaussian":
        return cls(weight=round(4 * k, 6), center=c, sigma=round(r, 3))
    return cls(weight=k)
