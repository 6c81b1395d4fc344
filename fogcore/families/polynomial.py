"""``polynomial``: a tensor-product Bernstein polynomial of 1 to 3 projections, tiled or boxed.

``q_k = (axes[k] . x - offset[k]) / half_width[k]``; the control values define it on
``[-1, 1]^k``; ``periodic`` tiling repeats it with period 2 in every q_k, ``none``
makes it zero outside the box.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..integrals.polynomial import _density_polynomial, _kernel_polynomial
from .base import UI, Family, Field
from .scale import scene_extinction
from .term import Term, Vec3

MAX_DEGREE = 16
"""Highest degree per axis (17 control values)."""

TILINGS = ("periodic", "none")


@dataclass(frozen=True)
class Polynomial(Term):
    """A tensor-product Bernstein polynomial over 1 to 3 projections.

    ``q_k = (axes[k] . x - offset[k]) / half_width[k]``; the polynomial is defined
    on ``[-1, 1]^k`` by its Bernstein control values ``control`` (a nested tuple,
    one level per axis, degree = number of values - 1 on that axis).
    ``tiling`` is ``"periodic"`` (period 2 in every q_k) or ``"none"`` (zero
    outside the box).
    """

    type: ClassVar[str] = "polynomial"
    axes: tuple[Vec3, ...] = ((1.0, 0.0, 0.0),)
    half_width: tuple[float, ...] = (1.0,)
    offset: tuple[float, ...] = (0.0,)
    control: tuple = (1.0,)
    tiling: str = "periodic"

    @property
    def control_array(self) -> np.ndarray:
        """``control`` as a float64 array of shape (n_0 + 1, ..., n_{k-1} + 1)."""
        return np.asarray(self.control, dtype=np.float64)


def _new(centre, size) -> Polynomial:
    return Polynomial(weight=round(scene_extinction(size), 6), axes=((0.0, 1.0, 0.0),),
                      half_width=(round(size / 10, 3),), offset=(0.0,), control=(1.0, 0.2, 0.0, 0.2, 1.0),
                      tiling="periodic")


def _minimum(term) -> float:
    """Bernstein control values bound the polynomial (convex hull); a box is 0 outside."""
    control = term.control_array
    w = term.weight
    low = w * (control.min() if w >= 0 else control.max())
    return min(low, 0.0) if term.tiling == "none" else low


FAMILY = Family(
    type="polynomial", term=Polynomial, formula="rho = w B(q_1, .., q_k), q_j = (axes_j . x - offset_j) / half_width_j",
    fields=(
        Field("axes", "axes", "1 to 3 directions the polynomial varies along (normalised)"),
        Field("half_width", "per_axis", "half the width of one tile along each axis", "m", low=0.0, low_open=True,
              ui=UI("Half width C", 1e-4, 1e7, 0.1, 2000.0, log=True, suffix=" m")),
        Field("offset", "per_axis", "where each axis's tile is centred, along the axis", "m", default=0.0,
              ui=UI("Offset", -1e7, 1e7, -500.0, 500.0, suffix=" m")),
        Field("control", "control", f"Bernstein control values, one nesting level per axis, at most "
                                    f"{MAX_DEGREE + 1} per axis (degree {MAX_DEGREE})"),
        Field("tiling", "string", "periodic: tiles repeat; none: zero outside the box", default="periodic",
              choices=TILINGS),
    ),
    density=_density_polynomial, kernel=_kernel_polynomial, minimum=_minimum, new_term=_new,
)

