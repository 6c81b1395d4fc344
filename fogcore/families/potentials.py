"""The equipotentials ``rho = w / (c + d r^2)``: around a ``point``, a ``line`` (or segment), a ``sphere``.

r is the distance to the centre, to the line, or beyond the sphere's flat core
(``r^2 = max(0, |x - center|^2 - radius^2)``). The three share ``c`` and ``d``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..integrals.potentials import (_density_line, _density_point, _density_sphere, _kernel_line, _kernel_point,
                                    _kernel_sphere)
from .base import MAX_FACTOR, MAX_LENGTH, MAX_PER_AREA, UI, Family, Field
from .shader import CodeFamily, FamilyShader, Shift
from .scale import scene_extinction
from .term import Term, Vec3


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

_C = Field("c", "number", "the constant of the denominator: the peak is w / c", "", low=0.0, low_open=True,
           high=MAX_FACTOR, ui=UI("c", 1e-9, 1e9, 1e-3, 1e3, log=True, decimals=6))
_D = Field("d", "number", "how fast the density falls with distance (half density at r = sqrt(c / d))", "1/m^2",
           low=0.0, high=MAX_PER_AREA, fit="per_area", ui=UI("d", 0.0, 1e9, decimals=8, slider=False))


def _minimum(term) -> float:
    return min(term.weight / term.c, 0.0)


def _half_radius(term) -> float | None:
    """Distance from the centre (line: from the line) where the density is half the peak."""
    if term.d <= 0:
        return None
    core = term.radius if isinstance(term, Sphere) else 0.0
    return math.hypot(math.sqrt(term.c) / math.sqrt(term.d), core)   # c / d overflowed for d = 5e-324


def _shape(centre, size):
    """(weight, centre tuple, d) of a new potential: half density at a twentieth of the scene."""
    r = size / 20
    return round(4 * scene_extinction(size), 6), tuple(float(v) for v in centre), round(1.0 / r ** 2, 8), r


def _new_point(centre, size) -> Point:
    w, c, d, _ = _shape(centre, size)
    return Point(weight=w, center=c, c=1.0, d=d)


def _new_line(centre, size) -> Line:
    w, c, d, _ = _shape(centre, size)
    return Line(weight=w, point=c, direction=(1.0, 0.0, 0.0), c=1.0, d=d)


def _new_sphere(centre, size) -> Sphere:
    w, c, d, r = _shape(centre, size)
    return Sphere(weight=w, center=c, radius=round(r, 3), c=1.0, d=d)


# --- shaders: row 0 is (centre or line point, w / s), moved by the wind; the rest (c / s, d / s, ...).
# The rows hold w / (c + d e) as (w / s) / (c / s + (d / s) e) with s = max(c, d): the same density,
# with both factors of the denominator in [0, 1]. The closed forms square d (r^2 = d (c + d e_min)),
# which in float32 overflowed (NaN) for d above about 1e9 and a far centre (fields at their bounds);
# scaled, r^2 <= 1 + e_min.
_MOVES = (Shift(0, "point"),)


#: Largest |w / s| the rows carry (per scene unit). Beyond it (c and d both below |w| / 1e28: a point with
#: d = 0 and a tiny c, say) w / s overflowed float32 (inf on the GPU) and is sent as +-1e28 instead: tau
#: is then scaled down by 1e28 / |w / s| but stays opaque. Proof, for a ray of length L whose points lie
#: within r of the centre: c / s, d / s <= 1, so the form integral is at least L / (1 + r^2) and |tau| at
#: least 1e28 L / (1 + r^2); for r up to 3.5e9 (coordinates and lengths within 1e9 and max_distance) that
#: is over 8e8 L, above 104 (where exp(-tau) is exactly 0 in float32: exp(-104) < 2^-149 / 2) for any
#: L over 1.3e-7, and the true tau is larger still. Finite where s = c (d = 0 among them): the form
#: integral is at most L / (c / s) = L, so |tau| <= 1e28 x 3.5e9 < 3.4e38. Not where s = d and c / d is
#: small: there the form reaches pi / sqrt(c / d) through the centre, and a clipped tau overflows for
#: c / d below about 1e-19 (and c / s is 0 in float32 below 1.2e-38, clipped or not): still open.
SHADER_WEIGHT_MAX = 1e28


def _scaled(term) -> tuple[float, float, float]:
    """(w / s, c / s, d / s), s = max(c, d) (c > 0, so s > 0); w / s clipped to +-:data:`SHADER_WEIGHT_MAX`."""
    s = max(float(term.c), float(term.d))
    w = float(term.weight) / s if abs(float(term.weight)) <= SHADER_WEIGHT_MAX * s else math.copysign(
        SHADER_WEIGHT_MAX, float(term.weight))
    return w, float(term.c) / s, float(term.d) / s


def _head(position, w: float) -> list[float]:
    return [*(float(v) for v in position), w]


def _point_rows(term):
    """(centre, w / s), (c / s, d / s, 0, 0)."""
    w, c, d = _scaled(term)
    return [_head(term.center, w), [c, d, 0.0, 0.0]]


def _line_rows(term):
    """(point, w / s), (unit direction, c / s), (d / s, length or 0, 0, 0)."""
    w, c, d = _scaled(term)
    length = float(term.length) if term.length is not None else 0.0
    return [_head(term.point, w), [*(float(v) for v in term.direction), c], [d, length, 0.0, 0.0]]


def _sphere_rows(term):
    """(centre, w / s), (c / s, d / s, R^2, s / c)."""
    w, c, d = _scaled(term)
    return [_head(term.center, w), [c, d, float(term.radius) ** 2, 1.0 / c]]


_LINE_CODE = CodeFamily("line", order=50, rows=3, templates=("line",))
_SEGMENT_CODE = CodeFamily("segment", order=60, rows=3, templates=("segment",))

POINT_SHADER = FamilyShader(codes=(CodeFamily("point", order=40, rows=2, templates=("point",)),),
                            rows=_point_rows, shifts=_MOVES)
LINE_SHADER = FamilyShader(codes=(_LINE_CODE, _SEGMENT_CODE), rows=_line_rows, shifts=_MOVES,
                           choose=lambda term: _LINE_CODE if term.length is None else _SEGMENT_CODE)
SPHERE_SHADER = FamilyShader(
    codes=(CodeFamily("sphere", order=70, rows=2, templates=("sphere",)),),
    rows=_sphere_rows,
    shifts=_MOVES)

POINT = Family(
    type="point", term=Point, formula="rho = w / (c + d |x - center|^2)",
    fields=(Field("center", "vec3", "the point the fog gathers around", "m", low=-MAX_LENGTH, high=MAX_LENGTH,
                  fit="position", ui=UI("Centre")), _C, _D),
    density=_density_point, kernel=_kernel_point, minimum=_minimum, new_term=_new_point,
    handle="center", half_radius=_half_radius, shader=POINT_SHADER,
)

LINE = Family(
    type="line", term=Line, formula="rho = w / (c + d dist(x, line)^2)",
    fields=(
        Field("point", "vec3", "a point of the line (a segment's start)", "m", low=-MAX_LENGTH, high=MAX_LENGTH,
              fit="position", ui=UI("Point")),
        Field("direction", "direction", "the line's direction (normalised)", fit="line_direction",
              ui=UI("Direction", -1.0, 1.0)),
        Field("length", "number", "a segment's length from point along direction; null: an infinite line", "m",
              default=None, low=0.0, low_open=True, high=MAX_LENGTH, nullable=True, omit_default=True,
              fit="line_length",
              ui=UI("Length", 1e-4, 1e7, 0.1, 1e4, log=True, suffix=" m")),
        _C, _D,
    ),
    density=_density_line, kernel=_kernel_line, minimum=_minimum, new_term=_new_line,
    handle="point", half_radius=_half_radius, shader=LINE_SHADER,
)

SPHERE = Family(
    type="sphere", term=Sphere, formula="rho = w / (c + d max(0, |x - center|^2 - radius^2))",
    fields=(
        Field("center", "vec3", "the sphere's centre", "m", low=-MAX_LENGTH, high=MAX_LENGTH, fit="position",
              ui=UI("Centre")),
        Field("radius", "number", "the radius of the flat core of density w / c", "m", low=0.0, low_open=True,
              high=MAX_LENGTH, fit="length",
              ui=UI("Core radius", 1e-4, 1e7, 0.1, 1000.0, log=True, suffix=" m")),
        _C, _D,
    ),
    density=_density_sphere, kernel=_kernel_sphere, minimum=_minimum, new_term=_new_sphere,
    handle="center", half_radius=_half_radius, shader=SPHERE_SHADER,
)
