"""``height``: exponential height fog, ``rho = w exp(-falloff (y - base))``."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..integrals.projections import _density_height, _kernel_height
from .base import MAX_LENGTH, MAX_PER_LENGTH, UI, Family, Field
from .shader import CodeFamily, FamilyShader, Shift
from .scale import scene_extinction
from .term import Term


@dataclass(frozen=True)
class Height(Term):
    """``rho = weight * exp(-falloff * (y - base))``: exponential height fog (1/falloff in metres)."""

    type: ClassVar[str] = "height"
    base: float = 0.0
    falloff: float = 0.1


def _new(centre, size) -> Height:
    return Height(weight=round(4 * scene_extinction(size), 6), base=round(float(centre[1]) - size / 10, 3),
                  falloff=round(20 / size, 5))


def _minimum(term) -> float:
    if term.weight >= 0:
        return 0.0
    return term.weight if term.falloff == 0 else -math.inf


_SHIFTS = (Shift(0, "y"),)

SHADER = FamilyShader(codes=(CodeFamily("height", order=20, rows=1, templates=("height",)),),
                      rows=lambda term: [[float(term.falloff), float(term.base), float(term.weight), 0.0]],
                      shifts=_SHIFTS)

FAMILY = Family(
    type="height", term=Height, formula="rho = w exp(-falloff (y - base))",
    fields=(
        Field("base", "number", "the height where the density is w", "m", low=-MAX_LENGTH, high=MAX_LENGTH,
              fit="height",
              ui=UI("Base height (y0)", -1e6, 1e6, -100.0, 100.0, decimals=2, suffix=" m")),
        Field("falloff", "number", "how fast the density falls with height (1/falloff: the scale height)", "1/m",
              low=0.0, high=MAX_PER_LENGTH, fit="per_height",
              ui=UI("Falloff", 0.0, 1e4, None, 1.0, decimals=5, suffix=" /m")),
    ),
    density=_density_height, kernel=_kernel_height, minimum=_minimum, new_term=_new, shader=SHADER,
)
