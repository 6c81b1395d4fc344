"""``gaussian``: a radial blob, ``rho = w exp(-|x - center|^2 / (2 sigma^2))``."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..integrals.gaussian import _density_gaussian, _kernel_gaussian
from .base import MAX_LENGTH, UI, Family, Field
from .shader import CodeFamily, FamilyShader, Shift
from .scale import scene_extinction
from .term import Term, Vec3


@dataclass(frozen=True)
class Gaussian(Term):
    """``rho = weight * exp(-|x - center|^2 / (2 sigma^2))``: a radial blob."""

    type: ClassVar[str] = "gaussian"
    center: Vec3 = (0.0, 0.0, 0.0)
    sigma: float = 1.0


def _new(centre, size) -> Gaussian:
    return Gaussian(weight=round(4 * scene_extinction(size), 6), center=tuple(float(v) for v in centre),
                    sigma=round(size / 20, 3))


#: The least optical depth a gaussian's rows carry to a shader: a term whose largest tau, w sigma sqrt(2 pi)
#: (through its centre), is below it changes no float32 transmittance (exp(-1e-18) is 1) and is sent with
#: weight 0. It also keeps 1 / (sigma sqrt 2) under 2e27 for every weight within the bounds, so the float32
#: products of the shader stay finite: 1 / sigma overflowed float32 below 2.4e-39 (NaN on the GPU).
SHADER_TAU_FLOOR = 1e-18


def _rows(term):
    """(centre, w), (1 / (sigma sqrt 2), sigma sqrt 2, 0, 0); w = 0 and sigma 1 below :data:`SHADER_TAU_FLOOR`."""
    s = float(term.sigma) * math.sqrt(2.0)
    w = float(term.weight)
    if abs(w) * s * math.sqrt(math.pi) < SHADER_TAU_FLOOR:
        w, s = 0.0, 1.0
    return [[*(float(v) for v in term.center), w], [1.0 / s, s, 0.0, 0.0]]


_SHIFTS = (Shift(0, "point"),)

SHADER = FamilyShader(codes=(CodeFamily("gaussian", order=30, rows=2, templates=("gaussian",)),),
                      rows=_rows, shifts=_SHIFTS)

FAMILY = Family(
    type="gaussian", term=Gaussian, formula="rho = w exp(-|x - center|^2 / (2 sigma^2))",
    fields=(
        Field("center", "vec3", "the blob's centre", "m", low=-MAX_LENGTH, high=MAX_LENGTH, fit="position",
              ui=UI("Centre")),
        Field("sigma", "number", "the blob's standard deviation (half density at 1.177 sigma)", "m",
              low=0.0, low_open=True, high=MAX_LENGTH, fit="length",
              ui=UI("Sigma", 1e-4, 1e6, 0.1, 1000.0, log=True, suffix=" m")),
    ),
    density=_density_gaussian, kernel=_kernel_gaussian,
    minimum=lambda term: min(term.weight, 0.0), new_term=_new,
    handle="center", half_radius=lambda term: term.sigma * math.sqrt(2.0 * math.log(2.0)), shader=SHADER,
)
