"""``cosine``: layers of mist along a direction, ``rho = w cos(2 pi / lambda (a . x) + phi)``."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..integrals.projections import _density_cosine, _kernel_cosine
from .base import MAX_FACTOR, MAX_LENGTH, UI, Family, Field
from .shader import CodeFamily, FamilyShader, Shift
from .scale import scene_extinction
from .term import Term, Vec3


@dataclass(frozen=True)
class Cosine(Term):
    """``rho = weight * cos(2 pi / wavelength * (direction . x) + phase)``; phase in radians."""

    type: ClassVar[str] = "cosine"
    direction: Vec3 = (1.0, 0.0, 0.0)
    wavelength: float = 1.0
    phase: float = 0.0


def _new(centre, size) -> Cosine:
    return Cosine(weight=round(scene_extinction(size) / 2, 6), direction=(1.0, 0.0, 0.0),
                  wavelength=round(size / 4, 3), phase=0.0)


#: Largest wave number (rad per scene unit) a cosine's rows carry to a shader. Beyond it (a wavelength under
#: 6e-20) float32 positions hold no digit of the phase (a coordinate of 1e-3 has an ulp of 1e-10, 1e10
#: wavelengths) and the layers average to 0 over anything a pixel sees (|tau| <= w wavelength / (pi |u . a|)):
#: the term goes with weight 0 and k 1. Its k a overflowed float32 below 2e-38 (NaN on the GPU everywhere).
SHADER_K_MAX = 1e20


def _rows(term):
    """(k a, phase), (w, 0, 0, 0) with k = 2 pi / wavelength: rho = w cos(dot(k a, x) + phase); weight 0 and
    k = 1 past :data:`SHADER_K_MAX`."""
    k = 2.0 * math.pi / float(term.wavelength)
    w = float(term.weight)
    if not k <= SHADER_K_MAX:                       # (2 pi / 5e-324 is inf)
        k, w = 1.0, 0.0
    return [[*(k * v for v in term.direction), float(term.phase)], [w, 0.0, 0.0, 0.0]]


# phase' = phase - k a . d, reduced modulo 2 pi (float64, so huge coordinates keep a small phase)
_SHIFTS = (Shift(0, "plane", sign=-1.0, period=2.0 * math.pi),)

SHADER = FamilyShader(codes=(CodeFamily("cosine", order=10, rows=2, templates=("cosine",)),),
                      rows=_rows, shifts=_SHIFTS)

FAMILY = Family(
    type="cosine", term=Cosine, formula="rho = w cos(2 pi / wavelength (direction . x) + phase)",
    fields=(
        Field("direction", "direction", "the direction the layers vary along (normalised)",
              fit="wave_direction", ui=UI("Direction", -1.0, 1.0)),
        Field("wavelength", "number", "distance between two crests", "m", low=0.0, low_open=True, high=MAX_LENGTH,
              fit="wavelength", ui=UI("Wavelength", 1e-4, 1e7, 0.5, 5000.0, log=True, suffix=" m")),
        Field("phase", "number", "shift of the crests", "rad", default=0.0, low=-MAX_FACTOR, high=MAX_FACTOR,
              fit="phase", ui=UI("Phase", -360.0, 360.0, -180.0, 180.0, decimals=1, suffix=" deg")),
    ),
    density=_density_cosine, kernel=_kernel_cosine,
    minimum=lambda term: -abs(term.weight), new_term=_new, shader=SHADER,
)
