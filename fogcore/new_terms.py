"""A new term's default weight, from the fog the design already has (numpy only, no Qt).

A family's ``new_term(centre, size)`` makes a term that *alone* has a visibility about the scene's
size: a clearly visible fog in an empty design. Added to a design that already has fog (a preset
fitted to the scene) it doubled the fog or more, and the view washed out to the fog colour.

:func:`new_term` keeps that rule for a design with no fog along the view and otherwise scales the
term's weight down until its *peak* optical depth over the default view's rays is :data:`SHARE` of
the design's optical depth along a *typical* (the median) one of them. So along every view ray the
transmittance falls by at most the factor ``exp(-SHARE * typical)``: the new term shows where it is,
but the look the design had stays. A term that is already weaker than that keeps its weight.

A term that subtracts somewhere (a cosine: half of each wave is negative) added to a design whose
density has a floor above 0 (a haze: :func:`fogcore.validation.density_lower_bound`) is kept above
it: its weight at most what leaves the density >= 0 everywhere, so adding one never brings up the
editor's "the density may go negative" warning (over a fitted preset a cosine's peak optical depth
cancels along long rays, and the share rule kept it at 5 to 10 times the haze). Over a design with no
floor (no constant) it keeps the share rule: any ripple there goes negative somewhere.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .design import FogDesign
from .families import family
from .families.term import Term
from .scene import Camera
from .validation import density_lower_bound, term_minimum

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
        return _kept_non_negative(term, design)
    return _kept_non_negative(replace(term, weight=_digits(term.weight * SHARE * typical / peak)), design)


def _kept_non_negative(term: Term, design: FogDesign) -> Term:
    """``term`` with its weight lowered, where it subtracts, until ``design`` with it keeps a density
    >= 0 everywhere, when ``design``'s own floor is above 0 (module docstring)."""
    floor, dip = density_lower_bound(design), -term_minimum(term)
    if not (floor > 0 and dip > floor and np.isfinite(dip)):
        return term
    weight = term.weight * floor / dip
    shown = _digits(weight)
    if shown > weight:                   # rounded up past the floor: one step of the 4th digit down
        shown = float(f"{shown - 10.0 ** (np.floor(np.log10(shown)) - 3):.4g}")
    return replace(term, weight=shown)


def _digits(weight: float) -> float:
    """``weight`` to 4 significant digits (what a new term's weight shows in the inspector)."""
    return float(f"{weight:.4g}")
