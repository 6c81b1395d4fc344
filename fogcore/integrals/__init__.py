"""Density and exact optical depth of every term type, vectorised over points / segments.

Each family's record (:mod:`fogcore.families`) names its two functions, which
live in the submodules here:

* ``family.density(term, points)``: ``points`` (N, 3) float64 -> (N,) extinction
  (optical depth per unit length), weight included (``term.density(points)``);
* ``family.kernel(term)``: the closed-form optical depth of the term, a
  function of a block of segments (below); ``term.optical_depth(origins, ends)``
  runs it: (N, 3), (N, 3) -> (N,) the line integral of the density along each
  straight segment, by arc length, weight included; a zero-length segment gives
  exactly 0.

Neither applies the term's wind nor looks at ``enabled``: the caller shifts
the points by ``-term.wind * D(t)`` and sums only enabled terms.

Every family is integrated in closed form (see the format's "Closed forms"
section). The one exception is the 2- and 3-axis polynomial: its segment is cut
where it crosses a tile boundary of any axis and each piece, on which the
density is a polynomial in arc length, is integrated by Gauss-Legendre with
enough nodes to be exact. The number of crossings per segment is bounded by
:data:`MAX_TILE_CROSSINGS`; beyond it a :class:`ValueError` is raised (never a
silent truncation). The 1-axis polynomial counts whole periods instead and has
no bound.

Notation used below: a segment is ``O + s u``, ``s in [0, L]``, ``u`` unit.
For a centre ``m``, ``q = O - m``, ``g(s) = q.u + s`` is the signed distance
along the ray from the closest approach and ``h2 = |q - (q.u) u|^2`` the squared
distance of the closest approach. Everything is computed relative to the
term's own centre / origin, which keeps coordinates of 1e5 accurate.

Evaluation layout (speed only; every result is a row-wise function of its own
segment, so it does not depend on how rows are grouped): segments are handled
in blocks of :data:`segments.BLOCK` rows that stay in the CPU cache, as coordinate
rows (``O[0]`` is the x of every origin, contiguous). A term's optical depth
is a *kernel* ``kernel(seg) -> tau`` made once per term (constants prepared)
and applied to one block ``seg`` (:class:`_Segments`); a design builds L, u
and ``live`` once per block and shares them between its terms
(:func:`design_optical_depth`, :func:`block_optical_depth`); a wind shift
only moves O and P (:meth:`_Segments.shifted`). Rows that are exactly zero
(an axis-aligned direction, a centre coordinate 0) are skipped, not computed.

Requires scipy (``scipy.special.erfc/erfcx``, gaussian term only).
"""
from __future__ import annotations

import numpy as np

from . import segments
from .polynomial import MAX_TILE_CROSSINGS
from .projections import HEIGHT_EXPONENT_CAP
from .segments import _Segments, _vec

__all__ = ["MAX_TILE_CROSSINGS", "HEIGHT_EXPONENT_CAP", "kernels", "block_optical_depth", "design_optical_depth",
           "design_density"]


def kernels(pairs):
    """``[(kernel, shift or None)]`` of ``(term, shift)`` pairs: the per-block work of a design.

    A zero shift becomes None (the block's own segments are used, unshifted).
    """
    out = []
    for term, shift in pairs:
        shift = _vec(shift).reshape(3)
        out.append((term.family.kernel(term), shift if np.any(shift) else None))
    return out


def block_optical_depth(prepared, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Sum of the prepared terms' optical depths over one block of (n, 3) segments.

    L, u and live are computed once and shared by every term; a term with a
    shift sees the segments moved by ``-shift``.
    """
    seg = _Segments.from_rows(origins, ends)
    total = np.zeros(seg.n)
    for kernel, shift in prepared:
        total += kernel(seg if shift is None else seg.shifted(shift))
    return total


def design_optical_depth(pairs, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """``sum over (term, shift) of term.optical_depth(origins - shift, ends - shift)``, by blocks."""
    prepared = kernels(pairs)
    n = origins.shape[0]
    out = np.empty(n)
    for lo in range(0, n, segments.BLOCK):
        hi = min(lo + segments.BLOCK, n)
        out[lo:hi] = block_optical_depth(prepared, origins[lo:hi], ends[lo:hi])
    return out


def design_density(pairs, points: np.ndarray) -> np.ndarray:
    """``sum over (term, shift) of term.density(points - shift)``, by blocks of :data:`segments.BLOCK` points."""
    pairs = [(term, None if not np.any(shift) else _vec(shift)) for term, shift in pairs]
    n = points.shape[0]
    out = np.empty(n)
    for lo in range(0, n, segments.BLOCK):
        x = points[lo:lo + segments.BLOCK]
        total = np.zeros(x.shape[0])
        for term, shift in pairs:
            total += term.density(x if shift is None else x - shift)
        out[lo:lo + segments.BLOCK] = total
    return out
