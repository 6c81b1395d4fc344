"""``constant``: the same extinction everywhere."""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..integrals.projections import _density_constant, _kernel_constant
from .base import Family
from .shader import SUMMED
from .scale import scene_extinction
from .term import Term


@dataclass(frozen=True)
class Constant(Term):
    """``rho = weight`` everywhere."""

    type: ClassVar[str] = "constant"


def _new(centre, size) -> Constant:
    return Constant(weight=round(scene_extinction(size), 6))


FAMILY = Family(
    type="constant", term=Constant, formula="rho = w", fields=(),
    density=_density_constant, kernel=_kernel_constant,
    minimum=lambda term: term.weight, new_term=_new, shader=SUMMED,
)
