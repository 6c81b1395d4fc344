"""A polynomial's half_width down to 5e-324 in the generated GLSL (float32): no NaN, no inf, no cast warning
(warnings are errors), and the numpy reference's optical depth (tests/core/test_tiny_polynomial.py holds the
float64 side): tiles finer than float32 shows go as their mean, a box that thin with weight 0."""
from __future__ import annotations

import numpy as np
import pytest

from fogcore.design import FogDesign
from fogcore.terms import Polynomial

from test_glsl import gpu_eval
from test_tiny_values_glsl import O, P

pytestmark = pytest.mark.filterwarnings("error")

CONTROL = (1.0, 0.2, 0.0, 0.2, 1.0)                       # mean 0.48, largest 1


@pytest.mark.parametrize("half_width", [5e-324, 1e-300, 1e-150, 1e-38, 1e-30, 1e-21])
@pytest.mark.parametrize("tiling", ["periodic", "none"])
def test_a_polynomial_of_any_half_width_is_finite_on_the_gpu(ctx, half_width, tiling):
    """Within 1e-5 L w max|control| + 2e-4 |tau| of numpy, plus what the shown term may drop: a box's
    largest tau across it (2 half_width w / |u . a|), a periodic one's partial tiles (as much)."""
    design = FogDesign(terms=(Polynomial(weight=0.4, axes=((0.6, 0.0, 0.8),), half_width=(half_width,),
                                         offset=(0.0,), control=CONTROL, tiling=tiling),))
    got = gpu_eval(ctx, design, O, P)
    assert np.all(np.isfinite(got["tau"])) and np.all(np.isfinite(got["rho"])), (got["tau"], got["rho"])
    want = design.optical_depth(got["o32"], got["p32"])
    d = (got["p32"] - got["o32"]).astype(np.float64)
    L = np.linalg.norm(d, axis=1)
    b = np.abs(d @ np.array([0.6, 0.0, 0.8])) / np.maximum(L, 1e-300)
    live = b > 1e-3
    allowed = 1e-5 * L * 0.4 + 2e-4 * np.abs(want) + 2 * 2 * half_width * 0.4 / np.maximum(b, 1e-3)
    assert np.all((np.abs(got["tau"] - want) <= allowed)[live]), np.max((np.abs(got["tau"] - want) - allowed)[live])


def test_a_thin_axis_of_two_goes_as_its_mean_on_the_gpu(ctx):
    """Axis 0 below float32's reach, axis 1 resolved: the GPU draws the polynomial averaged along axis 0."""
    control = ((1.0, 0.0, 2.0), (0.0, 3.0, 1.0))
    design = FogDesign(terms=(Polynomial(weight=0.4, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
                                         half_width=(1e-30, 7.0), offset=(0.0, 1.0), control=control),))
    averaged = FogDesign(terms=(Polynomial(weight=0.4, axes=((0.0, 1.0, 0.0),), half_width=(7.0,), offset=(1.0,),
                                           control=tuple(np.mean(control, axis=0))),))
    got = gpu_eval(ctx, design, O, P)
    want = averaged.optical_depth(got["o32"], got["p32"])
    L = np.linalg.norm(got["p32"] - got["o32"], axis=1)
    assert np.all(np.abs(got["tau"] - want) <= 1e-5 * L * 0.4 * 3 + 2e-4 * np.abs(want))
