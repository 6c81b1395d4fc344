"""Polynomials at the format's limit (degree 16 on each of 3 axes, 4,913 control values) on the GL.

Above ``SCALED_BERNSTEIN_ABOVE`` control values a 2- or 3-axis polynomial's shader loops over scaled
Bernstein values (fogcore.shader.glsl._bernstein_loops); the unrolled power-basis Horner it replaces
took llvmpipe minutes to compile at this size and lost a quarter of tau in float32.
"""
import numpy as np
import pytest

from fogcore.families.polynomial import SCALED_BERNSTEIN_ABOVE, bernstein_rows
from fogcore.shader.glsl import FogShader
from test_glsl import WIND, check_against_numpy, design_of, poly_case, segments


@pytest.mark.parametrize("tiling", ["periodic", "none"])
@pytest.mark.parametrize("axes", [2, 3])
def test_degree_16_matches_numpy(ctx, axes, tiling):
    """tau, f and K against float64 numpy within the render tests' tolerance (check_against_numpy)."""
    rng = np.random.default_rng(16 * axes + (tiling == "none"))
    term = poly_case(axes, (16,) * axes, tiling, rng)
    term["wind"] = 0.5
    design = design_of([term], wind=WIND, max_distance=2000.0)
    origins, ends = segments(rng, 512, reach=250.0)
    check_against_numpy(ctx, design, origins, ends, t=1.7)


def source_of(axes, degree, tiling="periodic"):
    rng = np.random.default_rng(0)
    return FogShader.from_design(design_of([poly_case(axes, (degree,) * axes, tiling, rng)])).source


@pytest.mark.parametrize("axes", [2, 3])
def test_source_does_not_grow_with_the_control_values(axes):
    """Past the unrolled sizes, the code reads the values in a loop over the first axis: from degree 8
    to 16 (3 axes: 729 to 4,913 values) the source grows with the values of one slice of that axis (one
    statement each) and the degree (the Gauss-Legendre constants), not with all the values (the unrolled
    form grew by about 26 characters per value)."""
    assert bernstein_rows((9,) * axes) and not bernstein_rows((2,) * axes)
    assert 9 ** axes > SCALED_BERNSTEIN_ABOVE
    small, big = source_of(axes, 8), source_of(axes, 16)
    assert len(big) - len(small) <= 400 * (16 - 8) + 60 * (17 ** (axes - 1) - 9 ** (axes - 1))
