"""``polynomial``: a tensor-product Bernstein polynomial of 1 to 3 projections, tiled or boxed.

``q_k = (axes[k] . x - offset[k]) / half_width[k]``; the control values define it on
``[-1, 1]^k``; ``periodic`` tiling repeats it with period 2 in every q_k, ``none``
makes it zero outside the box.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numpy as np

from .. import bernstein
from ..integrals.polynomial import _density_polynomial, _kernel_polynomial, resolved
from .base import MAX_FACTOR, MAX_LENGTH, UI, Family, Field
from .shader import CodeFamily, FamilyShader, Shift
from .cosine import SHADER_K_MAX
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


# --- shaders: one code block per term, by its signature (control shape, tiling). Rows:
#   axes k = 0 .. K-1: (a_k / C_k, offset_k / C_k), so q_k = dot(xyz, x) - w;
#   K: (w * mean of the control values, 0, 0, 0): w times the mean over a tile;
#   K + 1 ...: w * the power coefficients of B(q) on [-1, 1] (bernstein.to_power, tensor order,
#   four per row), for one axis followed by those of its antiderivative, a_j / (j + 1); for a 2- or
#   3-axis one of more than SCALED_BERNSTEIN_ABOVE values (bernstein_rows) w * the scaled Bernstein
#   values c_ij.. C(n_0, i) C(n_1, j) .. instead, each slice of the first axis from a new row (slice_rows).

#: Least half_width a polynomial's rows carry to a shader (scene units): a period 2 half_width under the
#: shortest wavelength a cosine's rows carry (2 pi / cosine.SHADER_K_MAX, 6e-20), where float32 positions
#: hold no digit of the tile. A periodic axis that fine goes as its mean along it, a box (tiling none) that
#: thin with weight 0 (integrals.polynomial.resolved): its axis / half_width overflowed float32 below 3e-39
#: (a cast warning, inf in the rows). The code's signature is the shown term's (its control shape).
SHADER_HALF_WIDTH_MIN = math.pi / SHADER_K_MAX


def shown(term):
    """The term the shader draws: :func:`fogcore.integrals.polynomial.resolved` at :data:`SHADER_HALF_WIDTH_MIN`."""
    return resolved(term, SHADER_HALF_WIDTH_MIN)


SCALED_BERNSTEIN_ABOVE = 64
"""Control values of a 2- or 3-axis polynomial above which its rows hold scaled Bernstein values, not
power coefficients. float32 Horner in the power basis is off by about eps32 S_n per axis multiplied
(bernstein's docstring: S_16 = 450, so 450^3 eps32 ~ 5 for 3 axes of degree 16: a quarter of tau
was wrong); the Bernstein form's error is eps32 times the control values' size. The shader loops
over these values instead of unrolling them (fogcore.shader.glsl)."""


def bernstein_rows(shape) -> bool:
    """Whether a polynomial of control ``shape`` keeps scaled Bernstein values in its rows."""
    return len(shape) > 1 and int(np.prod(shape)) > SCALED_BERNSTEIN_ABOVE


def signature(term) -> tuple:
    """(control shape, tiling) of the :func:`shown` term: everything about a polynomial that changes its
    shader code."""
    term = shown(term)
    shape = tuple(int(n) for n in np.shape(term.control))
    k = len(np.atleast_2d(np.asarray(term.axes, dtype=np.float64)))
    if len(shape) != k or not 1 <= k <= 3:
        raise ValueError(f"polynomial term {term.name or '(unnamed)'}: control has {len(shape)} axes, "
                         f"axes has {k} (1 to 3 supported)")
    if term.tiling not in TILINGS:
        raise ValueError(f"polynomial term {term.name or '(unnamed)'}: unknown tiling {term.tiling!r}")
    return shape, term.tiling


def slice_rows(shape) -> int:
    """vec4 rows of one slice of the first axis in a scaled-Bernstein block (:func:`bernstein_rows`):
    each slice starts a row, so the shader reads every value at a constant component."""
    return (int(np.prod(shape[1:])) + 3) // 4


def coefficient_count(shape) -> int:
    """Floats of the coefficient block: the power coefficients (and, for one axis, the antiderivative's),
    or the scaled Bernstein values, each slice of the first axis padded to whole rows."""
    n = int(np.prod(shape))
    if bernstein_rows(shape):
        return 4 * shape[0] * slice_rows(shape)
    return 2 * n if len(shape) == 1 else n


def row_count(sig) -> int:
    shape = sig[0]
    return len(shape) + 1 + (coefficient_count(shape) + 3) // 4


def quadrature_nodes(shape) -> int:
    """Gauss-Legendre nodes that integrate B along a line exactly (as integrals.polynomial._integrate_pieces)."""
    return (sum(shape) - len(shape)) // 2 + 1


def walks(sig) -> bool:
    """Whether the code walks tile crossings in a loop (2-3 axes, periodic)."""
    return len(sig[0]) > 1 and sig[1] == "periodic"


@lru_cache(maxsize=256)
def _coefficients(shape: tuple, control: bytes) -> np.ndarray:
    """The row coefficients of a control array (given as shape + float64 bytes): bernstein.to_power,
    or where :func:`bernstein_rows` the values times their binomials. Cached: the rows are rebuilt
    every frame and the control values rarely change between frames."""
    values = np.frombuffer(control, dtype=np.float64).reshape(shape)
    if bernstein_rows(shape):
        scaled = values.copy()
        for axis, n in enumerate(shape):
            binomial = np.array([math.comb(n - 1, i) for i in range(n)], dtype=np.float64)
            scaled *= binomial.reshape((-1,) + (1,) * (len(shape) - 1 - axis))
        out = np.zeros((shape[0], 4 * slice_rows(shape)))
        out[:, :scaled[0].size] = scaled.reshape(shape[0], -1)
    else:
        out = bernstein.to_power(values)
    out.setflags(write=False)
    return out


def _rows(term) -> np.ndarray:
    term = shown(term)
    axes = np.atleast_2d(np.asarray(term.axes, dtype=np.float64))
    k = axes.shape[0]
    half = np.broadcast_to(np.asarray(term.half_width, dtype=np.float64), (k,))
    offset = np.asarray(term.offset, dtype=np.float64)
    offset = np.broadcast_to(offset if offset.size else 0.0, (k,))
    control = term.control_array
    rows = np.zeros((row_count((control.shape, term.tiling)), 4))
    rows[:k, :3] = axes / half[:, None]
    rows[:k, 3] = offset / half
    w = float(term.weight)
    rows[k, 0] = w * float(control.mean())
    floats = w * _coefficients(control.shape, np.ascontiguousarray(control, dtype=np.float64).tobytes()).ravel()
    if k == 1:
        floats = np.concatenate([floats, floats / np.arange(1, floats.size + 1)])
    rows[k + 1:].reshape(-1)[:floats.size] = floats
    return rows


def _shifts(term) -> tuple:
    """q_k's offset follows d: w_k += (a_k / C_k) . d; a tiled one modulo its period 2 (in q)."""
    term = shown(term)
    period = 2.0 if term.tiling == "periodic" else None
    return tuple(Shift(j, "plane", sign=1.0, period=period) for j in range(len(term.control_array.shape)))


def _templates(sig) -> tuple[str, str]:
    stem = "poly1" if len(sig[0]) == 1 else "polyn"
    return f"{stem}_common", f"{stem}_{sig[1]}"


SHADER = FamilyShader(
    codes=(CodeFamily("polynomial", order=80, rows=row_count, templates=_templates, signature=signature,
                      array="poly"),),
    rows=_rows, shifts=_shifts)

FAMILY = Family(
    type="polynomial", term=Polynomial, formula="rho = w B(q_1, .., q_k), q_j = (axes_j . x - offset_j) / half_width_j",
    fields=(
        Field("axes", "axes", "1 to 3 directions the polynomial varies along (normalised)",
              fit="wave_direction"),
        Field("half_width", "per_axis", "half the width of one tile along each axis", "m", low=0.0, low_open=True,
              high=MAX_LENGTH, fit="half_width", ui=UI("Half width C", 1e-4, 1e7, 0.1, 2000.0, log=True, suffix=" m")),
        Field("offset", "per_axis", "where each axis's tile is centred, along the axis", "m", default=0.0,
              low=-MAX_LENGTH, high=MAX_LENGTH, fit="offset", ui=UI("Offset", -1e7, 1e7, -500.0, 500.0, suffix=" m")),
        Field("control", "control", f"Bernstein control values, one nesting level per axis, at most "
                                    f"{MAX_DEGREE + 1} per axis (degree {MAX_DEGREE})",
              low=-MAX_FACTOR, high=MAX_FACTOR),
        Field("tiling", "string", "periodic: tiles repeat; none: zero outside the box", default="periodic",
              choices=TILINGS),
    ),
    density=_density_polynomial, kernel=_kernel_polynomial, minimum=_minimum, new_term=_new,
    shader=SHADER,
)

