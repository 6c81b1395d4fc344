"""``constant``: the same extinction everywhere."""
from __future__ import annotations

from ..integrals.projections import _density_constant, _kernel_constant
from ..terms import Constant
from .base import Family
from .shader import SUMMED
from .scale import scene_extinction


def _new(centre, size) -> Constant:
    return Constant(weight=round(scene_extinction(size), 6))


FAMILY = Family(
    type="constant", term=Constant, formula="rho = w", fields=(),
    density=_density_constant, kernel=_kernel_constant,
    minimum=lambda term: term.weight, new_term=_new, shader=SUMMED,
)
