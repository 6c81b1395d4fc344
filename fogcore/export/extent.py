"""Where a design's fog is: the box that holds every point denser than a fraction of its peak.

How the box is found, in closed form per term (no sampling that could miss a
thin term). With ``n`` enabled terms and the design's peak ``P`` (the largest
of the design density at every term's centre and of each term's own peak),
a point where the sum exceeds ``fraction * P`` has at least one term above
``e = fraction * P / n``; so the union of the per-term regions
``|rho_i| >= e`` contains the wanted region. Those regions are:

* point ``w / (c + d r^2)``: a ball of ``r^2 = (w / e - c) / d``;
* sphere: the same with ``radius^2`` added; gaussian: ``r^2 = 2 sigma^2 ln(w / e)``;
* line with a ``length``: the capsule of the point's radius round its segment;
* polynomial with ``tiling: none`` over 3 independent axes: its parallelepiped.

Constant, cosine, height, infinite lines, periodic or 1- and 2-axis
polynomials fill all space (or an infinite slab): such a design has no finite
extent and :class:`UnboundedError` names the first such term. The box is taken
at each of the given times (tracks and wind applied) and their union returned.
"""
from __future__ import annotations

import numpy as np

from ..design import FogDesign
from ..integrals.potentials import DENSITY_CAP


MAX_REACH = 1e12
"""Farthest a term's box reaches from its centre (scene units): a thousand times the format's largest length
(fogcore.families.base.MAX_LENGTH), where a grid's cells would be 1e10 across; a term beyond it (a point of
d = 5e-324 reaches 4e162, a gaussian of the largest sigma, 1e9, only 3e9) fills all space."""


class UnboundedError(ValueError):
    """The design fills space without limit; the message names the term and the fix."""


def term_peak(term) -> float:
    """The largest |rho| of one term (weight included), 1/length."""
    w = abs(term.weight)
    if term.type in ("point", "line", "sphere"):
        return min(w / term.c, DENSITY_CAP)           # the density's own cap (c = 5e-324: w / c is inf)
    if term.type == "polynomial":
        return w * float(np.max(np.abs(term.control_array)))
    if term.type == "height":
        return np.inf
    return w                                        # constant, cosine, gaussian


def _centre(term, shift) -> np.ndarray | None:
    for name in ("center", "point"):
        if hasattr(term, name):
            return np.asarray(getattr(term, name), float) + shift
    return None


def _term_box(term, shift, ratio: float) -> np.ndarray | None:
    """(2, 3) box holding ``|rho| >= e`` for one term at wind shift ``shift``, where ``ratio = |w| / e``
    (the caller forms it without dividing by e, which is 0 for a design of weight 5e-324); None where it
    is empty; raises :class:`UnboundedError` when it is not finite or reaches beyond :data:`MAX_REACH`."""
    if term.type in ("point", "sphere", "line", "gaussian"):
        if term.type == "gaussian":
            if ratio < 1.0:
                return None
            r = term.sigma * np.sqrt(2.0 * np.log(ratio))         # no sigma^2 (0 below 1e-162)
        else:
            if ratio < term.c:                                     # its peak w / c is under e
                return None
            if term.d <= 0 or (term.type == "line" and term.length is None):
                raise UnboundedError("fills all space")
            # r^2 = (w / e - c) / d (+ radius^2): square roots first, (w / e) / 5e-324 overflowed
            r = np.hypot(np.sqrt(ratio - term.c) / np.sqrt(term.d), term.radius if term.type == "sphere" else 0.0)
        if r > MAX_REACH:
            raise UnboundedError(f"reaches {r:.3g} from its centre, beyond {MAX_REACH:g}: it fills all space")
        a = _centre(term, shift)
        b = a + term.length * np.asarray(term.direction, float) if term.type == "line" else a
        return np.array([np.minimum(a, b) - r, np.maximum(a, b) + r])
    if term.type == "polynomial" and term.tiling == "none" and len(term.axes) == 3:
        axes = np.asarray(term.axes, float)
        if abs(np.linalg.det(axes)) > 1e-12:
            inverse = np.linalg.inv(axes)             # x = inverse @ (offset + q * half_width)
            q = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1], indexing="ij")).reshape(3, -1).T
            corners = (np.asarray(term.offset) + q * np.asarray(term.half_width)) @ inverse.T + shift
            return np.array([corners.min(axis=0), corners.max(axis=0)])
    raise UnboundedError("fills all space" if term.type != "polynomial" else
                         "is an infinite slab or repeats without end (periodic, or fewer than 3 axes)")


def design_extent(design: FogDesign, times, fraction: float = 0.01) -> np.ndarray:
    """(2, 3) box holding every point where K(x, t) > ``fraction`` of its peak, for each t in ``times``.

    Raises :class:`UnboundedError` (one line, naming the term) when the design
    has no finite extent, or ValueError when it has no fog at all.
    """
    boxes = []
    for t in times:
        still = design.at(t)
        displacement = still.wind_displacement(t)
        live = [(i, term) for i, term in enumerate(still.terms) if term.enabled and term.weight != 0]
        if not live:
            raise UnboundedError("has no enabled term with a weight: there is no fog to bake")
        centres = [c for c in (_centre(term, term.wind * displacement) for _, term in live) if c is not None]
        peak = max(max(term_peak(term) for _, term in live),
                   float(np.max(np.abs(still.density(np.array(centres), t)))) if centres else 0.0)
        if not peak > 0:                              # weights x control values that underflow (5e-324 x 5e-324)
            raise UnboundedError("has a density of 0 everywhere (its weights are below what float64 holds): "
                                 "there is no fog to bake")
        share = fraction / len(live)                  # e = share * peak
        for i, term in live:
            try:
                box = _term_box(term, term.wind * displacement, abs(term.weight) / peak / share)
            except UnboundedError as error:
                raise UnboundedError(f"{_label(i, term)} {error}") from None
            if box is not None:
                boxes.append((i, term, box))
    union = np.array([np.min([b[0] for *_, b in boxes], axis=0), np.max([b[1] for *_, b in boxes], axis=0)])
    if not np.all(union[1] > union[0]):
        # every term is narrower than float64 tells apart at its centre (sigma 1e-150 at y = 5): no box to bake
        i, term, box = next(b for b in boxes if not np.all(b[2][1] > b[2][0]))
        raise UnboundedError(f"{_label(i, term)} is too small to hold a grid: its fog lies within "
                             f"{_radius(box):.3g} of {_centre(term, 0.0).tolist()}, less than float64 resolves there")
    return union


def _label(i: int, term) -> str:
    return f"term {i}{f' {term.name!r}' if term.name else ''} ({term.type})"


def _radius(box) -> float:
    """Half the widest side of a (2, 3) box."""
    return float(np.max(box[1] - box[0])) / 2


FLAT_SHARE = 0.25
"""The size a bake box is given along an axis on which the scene is flat (a ground quad) and the design has no
extent of its own (it fills space: a height fog, a haze), as a share of the scene's largest size: upward from
the plane along y, centred on it along x or z. A quarter holds a ground fog or a low cloud layer over the whole
scene (the README's example box is 200 wide and 40 high) without spending the grid's cells on empty sky."""

AXES = "xyz"


def _axis_span(lo: float, design_span, largest: float, axis: int) -> tuple[float, float, str]:
    """(low, high, why) along ``axis`` (0 x, 1 y up, 2 z) of a box whose scene is flat at ``lo`` (scene units):
    the design's own extent there joined with the plane, else :data:`FLAT_SHARE` of ``largest``."""
    if design_span is not None and design_span[1] > design_span[0]:
        return min(lo, design_span[0]), max(lo, design_span[1]), "where the design's fog is denser than 1% of its peak"
    size = FLAT_SHARE * largest
    low = lo if axis == 1 else lo - 0.5 * size
    return low, low + size, (f"{FLAT_SHARE:.0%} of the scene's largest size, {largest:g}, as the design's fog "
                             "has no extent of its own")


def scene_bake_box(design: FogDesign, times, scene) -> tuple[np.ndarray, str]:
    """((2, 3) box, note) a bake over ``scene`` (a :class:`fogcore.scene.Scene`) covers at ``times``, scene units.

    The scene's bounds, except along an axis where they have no size (a flat ground plane): there the box
    holds the design's own fog (:func:`design_extent`) and the plane, or where the design fills space
    :data:`FLAT_SHARE` of the scene's largest size. ``note`` says which axis grew and why, "" when the box
    is the scene's bounds. A scene has a size on one axis at least (:func:`~fogcore.scene.load_scene` refuses
    a mesh whose vertices are all at one point)."""
    box = np.array(scene.bounds, dtype=np.float64)
    size = box[1] - box[0]
    flat = [axis for axis in range(3) if not size[axis] > 0]
    if not flat:
        return box, ""
    try:
        extent = design_extent(design, times)
    except UnboundedError:
        extent = None
    words = []
    for axis in flat:
        span = None if extent is None else (extent[0, axis], extent[1, axis])
        box[0, axis], box[1, axis], why = _axis_span(box[0, axis], span, float(size.max()), axis)
        words.append(f"{AXES[axis]} {box[0, axis]:g} to {box[1, axis]:g} ({why})")
    return box, f"the scene is flat in {', '.join(AXES[a] for a in flat)}, so the box takes {'; '.join(words)}"


def default_box(design: FogDesign, times, scene=None) -> tuple[np.ndarray, str]:
    """((2, 3) box, note) a bake covers when none is given: :func:`scene_bake_box` over ``scene``
    (a :class:`fogcore.scene.Scene`), else the box of the design's fog over ``times``
    (:func:`design_extent`, its UnboundedError when the design fills space; note ""). Both
    ``fogdesign export volume`` and the editor's volume dialog start from it."""
    if scene is not None:
        return scene_bake_box(design, times, scene)
    return design_extent(design, times), ""


def flat_clause(box, note: str) -> str:
    """``; box (..) to (..): NOTE`` for a flat scene's grown ``box`` ((2, 3), scene units; ``note`` from
    :func:`scene_bake_box`), nothing when ``note`` is "": what a summary line and the editor's status bar end with."""
    from .grid import box_text

    return f"; box {box_text(*box)}: {note}" if note else ""


def scene_box_clause(design: FogDesign, times, scene) -> str:
    """:func:`flat_clause` of the box a bake over ``scene`` at ``times`` covers (:func:`scene_bake_box`): what the
    scene exports' summary line and the editor's status bar say of a flat scene, nothing for any other."""
    return flat_clause(*scene_bake_box(design, times, scene))
