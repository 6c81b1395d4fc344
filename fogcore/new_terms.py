"""A new term's default weight, from the fog the design already has (numpy only, no Qt).

A family's ``new_term(centre, size)`` makes a term that *alone* has a visibility about the scene's
size: a clearly visible fog in an empty design. Added to a design that already has fog (a preset
fitted to the scene) it doubled the fog or more, and the view washed out to the fog colour.

:func:`new_term` keeps that rule for a design with no fog along the view and otherwise scales the
term's weight down until its *peak* optical depth over the default view's rays is :data:`SHARE` of
the design's optical depth along a *typical* (the median) one of them. So along every view ray the
transmittance falls by at most the factor ``exp(-SHARE * typical)``: the new term shows where it is,
but the look the design had stays. A term that is already weaker than that keeps its weight.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .design import FogDesign
from .families import family
from .families.term import Term
from .scene import Camera

SHARE = 0.5
"""The new term's peak optical depth over the view rays, as a share of the design's median one."""

LATTICE = (9, 4, 9)
"""Points per axis (x, y, z) of the lattice over the scene's box the view rays end at."""


def view_rays(bounds, eye=None) -> tuple[np.ndarray, np.ndarray]:
    """(origins (N, 3), ends (N, 3)): rays from ``eye`` (scene units; None: the camera that frames
    ``bounds``, as a mesh scene's default camera does) to a lattice of points over the box ``bounds``
    ((2, 3): min, max), which stands for what the scene's default view sees."""
    low, high = (np.asarray(b, dtype=np.float64) for b in bounds)
    eye = Camera.frame_bounds((low, high)).eye if eye is None else np.asarray(eye, dtype=np.float64)
    axes = [np.linspace(low[i], high[i], n) for i, n in enumerate(LATTICE)]
    ends = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return np.broadcast_to(eye, ends.shape), ends


def new_term(kind: str, bounds, design: FogDesign | None = None, eye=None, t: float = 0.0) -> Term:
    """A new term of type ``kind`` for a scene of ``bounds`` ((2, 3), scene units) seen from ``eye``
    (its default camera; None: one framing the box), added to ``design`` as it is at time ``t``
    (seconds; None or a design with no fog along the view: the family's own default, see the module
    docstring)."""
    low, high = (np.asarray(b, dtype=np.float64) for b in bounds)
    term = family(kind).new_term((low + high) / 2, float(np.max(high - low)))
    if design is None:
        return term
    origins, ends = view_rays((low, high), eye)
    typical = float(np.median(design.optical_depth(origins, ends, t)))
    peak = float(np.max(term.optical_depth(origins, ends)))
    if typical <= 0 or peak <= SHARE * typical:
        return term
    return replace(term, weight=float(f"{term.weight * SHARE * typical / peak:.4g}"))
