"""A point or sphere whose w / s float32 cannot hold (s = max(c, d): d = 0 and a tiny c, or both tiny): no NaN,
no inf, no cast warning in the generated GLSL, and the numpy reference's transmittance to 1e-5 (the rows carry
w / s clipped at potentials.SHADER_WEIGHT_MAX, which keeps an opaque ray opaque). Still open, so not here: a
c / d below float32's least normal (c / s is 0 in the rows)."""
from __future__ import annotations

import numpy as np
import pytest

from fogcore.design import FogDesign
from fogcore.terms import Point, Sphere

from test_glsl import gpu_eval
from test_tiny_values_glsl import O, P

pytestmark = pytest.mark.filterwarnings("error")


@pytest.mark.parametrize("c, d", [(1e-300, 0.0), (1e-40, 0.0), (1e-30, 0.0), (1e-150, 1e-150),
                                  (1e-30, 1e-30), (1e-30, 1e-20), (1.0, 0.0)])
@pytest.mark.parametrize("kind", ["point", "sphere"])
def test_a_tiny_c_is_finite_on_the_gpu(ctx, kind, c, d):
    term = (Point(weight=0.4, center=(0.0, 0.0, 0.0), c=c, d=d) if kind == "point" else
            Sphere(weight=0.4, center=(0.0, 0.0, 0.0), radius=0.5, c=c, d=d))
    design = FogDesign(terms=(term,))
    got = gpu_eval(ctx, design, O, P)
    assert np.all(np.isfinite(got["tau"])) and np.all(np.isfinite(got["rho"])), (got["tau"], got["rho"])
    want = design.optical_depth(got["o32"], got["p32"])
    np.testing.assert_allclose(np.exp(-got["tau"].astype(np.float64)), np.exp(-want), atol=1e-5)
