"""Warnings about designs that load but probably do not mean what their author wants.

``validate(design)`` returns a list of :class:`Warning`; errors are raised by
the loader instead (:class:`fogcore.DesignError`).
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass

import numpy as np

from .design import FogDesign
from .families.polynomial import Polynomial
from .families.term import Term
from .format_fields import TOP_FIELD_NAMES
from .reader import escape

SEAM_TOLERANCE = 1e-9
"""Relative jump at a periodic polynomial's tile boundary that is reported."""

POLYNOMIAL_COST_WARNING = 2000
"""Control values times Gauss-Legendre nodes per tile piece above which a 2- or 3-axis
polynomial is reported as slow: each piece of a ray costs about that many multiply-adds
per pixel (a 3-axis degree-16 polynomial, 4,913 values x 25 nodes, periodic, takes about 25 s a
frame with a 512x512 fog texture on llvmpipe, 2 cores; a 2-axis degree-4 one, 25 x 5, is interactive;
benchmarks/polynomial_degree.py)."""


def polynomial_cost(term: Polynomial) -> int:
    """Multiply-adds per tile piece of a ray: control values times Gauss-Legendre nodes."""
    shape = term.control_array.shape
    nodes = sum(n - 1 for n in shape) // 2 + 1
    return int(np.prod(shape)) * nodes


@dataclass(frozen=True)
class Warning:  # noqa: A001 - the name reads well as fogcore.validation.Warning
    """A JSON Pointer into the design and what looks wrong there."""

    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.path}: {self.message}"


def term_minimum(term: Term) -> float:
    """A lower bound (maybe -inf) of one term's density over all space, in 1/length (its family's ``minimum``)."""
    return term.family.minimum(term)


def density_lower_bound(design: FogDesign) -> float:
    """Sum of each enabled term's minimum: K(x) >= this everywhere."""
    return float(sum(term_minimum(t) for t in design.terms if t.enabled))


def find_negative_place(design: FogDesign, samples: int = 20000, seed: int = 0):
    """A sampled point where the density is lowest, and that density.

    Samples a box of half size ``max_distance`` around the origin, plus the
    place of every term that has one (its family's ``handle``: the centres of
    the potentials and blobs, where subtracted terms are strongest).
    """
    rng = np.random.default_rng(seed)
    extent = min(design.max_distance, 1e4)
    points = [rng.uniform(-extent, extent, size=(samples, 3))]
    for term in design.terms:
        if term.family.handle is not None:  # the field that places the term: a centre, a line's point
            points.append(np.asarray(getattr(term, term.family.handle))[None, :])
    pts = np.concatenate(points)
    values = design.density(pts)
    i = int(np.argmin(values))
    return pts[i], float(values[i])


def seam_jumps(term: Polynomial) -> list[tuple[int, float]]:
    """(axis, largest jump) for each axis whose periodic tiles do not meet."""
    control = term.control_array
    out = []
    for axis in range(control.ndim):
        first = np.take(control, 0, axis=axis)
        last = np.take(control, -1, axis=axis)
        jump = float(np.max(np.abs(first - last)))
        scale = max(float(np.max(np.abs(control))), 1e-300)
        if jump > SEAM_TOLERANCE * scale:
            out.append((axis, jump))
    return out


def validate(design: FogDesign) -> list[Warning]:
    """Everything about ``design`` that is allowed but suspicious."""
    warnings: list[Warning] = []
    place, lowest = find_negative_place(design)
    if lowest < 0:
        warnings.append(Warning(
            "/terms",
            f"the density is negative at ({place[0]:.4g}, {place[1]:.4g}, {place[2]:.4g}): {lowest:.4g} per unit; "
            "raise the constant or lower the subtracted terms (negative density is clamped to no fog)"))
    else:
        bound = density_lower_bound(design)
        if bound < 0:
            warnings.append(Warning(
                "/terms",
                f"the density may go negative: the terms' minima sum to {bound:.4g} per unit; "
                "a constant of at least that much keeps it >= 0"))
    for i, term in enumerate(design.terms):
        if isinstance(term, Polynomial) and len(term.axes) > 1 and polynomial_cost(term) > POLYNOMIAL_COST_WARNING:
            shape = " x ".join(str(n - 1) for n in term.control_array.shape)
            warnings.append(Warning(
                f"/terms/{i}/control",
                f"degrees {shape} cost about {polynomial_cost(term):,} multiply-adds per tile a ray crosses; "
                "rendering will be slow: lower the degrees (the editor's Degree -) or use fewer axes"))
        if isinstance(term, Polynomial) and term.tiling == "periodic":
            for axis, jump in seam_jumps(term):
                warnings.append(Warning(
                    f"/terms/{i}/control",
                    f"the periodic tiles do not meet along axis {axis} (the ends differ by {jump:.4g}); "
                    "make the first and last control values equal for a seamless fog"))
        known = term.field_names()
        for key, _ in term.extra:
            hint = difflib.get_close_matches(key, known, n=1)
            warnings.append(Warning(
                f"/terms/{i}/{escape(key)}",
                "unknown field, kept as is" + (f" (did you mean {hint[0]!r}?)" if hint else "")))
    for key, _ in design.extra:
        hint = difflib.get_close_matches(key, TOP_FIELD_NAMES, n=1)
        warnings.append(Warning(f"/{escape(key)}", "unknown field, kept as is" + (f" (did you mean {hint[0]!r}?)" if hint else "")))
    return warnings
