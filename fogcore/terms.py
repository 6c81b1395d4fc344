"""The basis functions a fog design sums: one immutable dataclass per term type.

Conventions (see ``docs/format.md``):

* world coordinates, y up, lengths in scene units ("metres");
* a term's ``weight`` scales its density; extinction is optical depth per unit
  length, so a constant of weight ``k`` gives ``tau = k * L`` over length ``L``;
* vectors are tuples of three floats, directions are unit length (the loader
  normalises them);
* ``wind`` is the factor by which the design's wind displacement moves the term.

Terms are frozen: an edit makes a new term with :func:`dataclasses.replace`,
which is what lets the editor's undo stack keep old and new values cheaply.
The maths of each family lives in :mod:`fogcore.integrals`; the methods here
only dispatch to it.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Term:
    """Fields every term has.

    ``extra`` holds fields of the file this version does not know, so that a
    newer editor's additions survive a load/save round trip.
    """

    type: ClassVar[str] = ""
    weight: float = 0.0
    enabled: bool = True
    wind: float = 1.0
    name: str | None = None
    extra: tuple[tuple[str, object], ...] = field(default=(), compare=True, repr=False)

    def density(self, points: np.ndarray) -> np.ndarray:
        """Extinction (1/length) of this term at ``points`` (N, 3), wind not applied."""
        from . import integrals

        return integrals.DENSITY[self.type](self, np.asarray(points, dtype=np.float64))

    def optical_depth(self, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Exact line integral of :meth:`density` from each origin to each end (N,)."""
        from . import integrals

        return integrals.OPTICAL_DEPTH[self.type](
            self, np.asarray(origins, dtype=np.float64), np.asarray(ends, dtype=np.float64)
        )

    @classmethod
    def field_names(cls) -> list[str]:
        """The file's field names for this type, in the order they are written."""
        return [f.name for f in fields(cls) if f.name != "extra"]


@dataclass(frozen=True)
class Constant(Term):
    """``rho = weight`` everywhere."""

    type: ClassVar[str] = "constant"


@dataclass(frozen=True)
class Cosine(Term):
    """``rho = weight * cos(2 pi / wavelength * (direction . x) + phase)``; phase in radians."""

    type: ClassVar[str] = "cosine"
    direction: Vec3 = (1.0, 0.0, 0.0)
    wavelength: float = 1.0
    phase: float = 0.0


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


@dataclass(frozen=True)
class Point(Term):
    """``rho = weight / (c + d |x - center|^2)``: an equipotential around a point."""

    type: ClassVar[str] = "point"
    center: Vec3 = (0.0, 0.0, 0.0)
    c: float = 1.0
    d: float = 1.0


@dataclass(frozen=True)
class Line(Term):
    """``rho = weight / (c + d dist(x, line)^2)``.

    Infinite through ``point`` along ``direction``, or with ``length`` the segment
    from ``point`` to ``point + length * direction``.
    """

    type: ClassVar[str] = "line"
    point: Vec3 = (0.0, 0.0, 0.0)
    direction: Vec3 = (0.0, 1.0, 0.0)
    length: float | None = None
    c: float = 1.0
    d: float = 1.0


@dataclass(frozen=True)
class Sphere(Term):
    """``rho = weight / (c + d max(0, |x - center|^2 - radius^2))``: a flat core of radius ``radius``."""

    type: ClassVar[str] = "sphere"
    center: Vec3 = (0.0, 0.0, 0.0)
    radius: float = 1.0
    c: float = 1.0
    d: float = 1.0


@dataclass(frozen=True)
class Height(Term):
    """``rho = weight * exp(-falloff * (y - base))``: exponential height fog (1/falloff in metres)."""

    type: ClassVar[str] = "height"
    base: float = 0.0
    falloff: float = 0.1


@dataclass(frozen=True)
class Gaussian(Term):
    """``rho = weight * exp(-|x - center|^2 / (2 sigma^2))``: a radial blob."""

    type: ClassVar[str] = "gaussian"
    center: Vec3 = (0.0, 0.0, 0.0)
    sigma: float = 1.0


TERM_TYPES: dict[str, type[Term]] = {
    cls.type: cls for cls in (Constant, Cosine, Polynomial, Point, Line, Sphere, Height, Gaussian)
}
