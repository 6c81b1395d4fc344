"""A polynomial's half_width down to the smallest positive float (5e-324): the numpy model stays finite, warns
of nothing (warnings are errors in this module) and holds the format's limit; above the resolved floor it
still matches quadrature (tests/core/test_tiny_values.py holds the other families).

Truth: a periodic polynomial whose period is far below float64's resolution of x averages to its tile mean
along any ray crossing its tiles (the mean of a Bernstein polynomial is the mean of its control values), so
tau = L w mean; a box (tiling none) that thin is 0 almost everywhere."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fogcore.terms import Polynomial

from test_tiny_values import fogdesign, simpson, tau, EDGE_TERMS, SCENE

pytestmark = pytest.mark.filterwarnings("error")

TINY = (5e-324, 1e-300, 1e-290)
CONTROL = (1.0, 0.2, 0.0, 0.2, 1.0)                       # mean 0.48
POINTS = np.array([[0.0, 0.0, 0.0], [0.3, -2.0, 1.0], [1e9, 1e9, -1e9], [-7.1e-3, 0.0, 0.0]])


def line(half_width, tiling="periodic", offset=0.1):
    return Polynomial(weight=0.4, axes=((0.6, 0.8, 0.0),), half_width=(half_width,), offset=(offset,),
                      control=CONTROL, tiling=tiling)


@pytest.mark.parametrize("half_width", TINY)
def test_tiles_finer_than_float64_are_their_mean(half_width):
    term = line(half_width)
    np.testing.assert_allclose(term.density(POINTS), 0.4 * 0.48, rtol=1e-15)
    for O, P in (((0.0, 0.0, 0.0), (3.0, 1.0, 0.0)), ((-1e9, 2.0, 5.0), (1e9, -3.0, 0.0)), ((1.0, 2.0, 3.0), (1.0, 2.0, 3.5))):
        L = math.dist(O, P)
        assert tau(term, O, P) == pytest.approx(L * 0.4 * 0.48, rel=1e-12)
    assert tau(term, (1.0, 1.0, 1.0), (1.0, 1.0, 1.0)) == 0.0


@pytest.mark.parametrize("half_width", TINY)
def test_a_box_thinner_than_float64_is_empty(half_width):
    term = line(half_width, "none")
    assert np.all(term.density(POINTS) == 0.0)
    assert tau(term, (-1.0, 0.0, 0.0), (3.0, 1.0, 0.0)) == 0.0


@pytest.mark.parametrize("half_width", [1e-150, 1e-30, 1e-9])
def test_a_thin_box_holds_its_closed_form(half_width):
    """Across a box float64 resolves: w (2 half_width / |u . a|) mean; beside it, far or near: 0 (a segment
    1e9 away made q ** 16 overflow: NaN)."""
    term = Polynomial(weight=0.4, axes=((0.6, 0.8, 0.0),), half_width=(half_width,), offset=(0.0,),
                      control=tuple(float(i % 3) for i in range(17)), tiling="none")
    mean = np.mean([i % 3 for i in range(17)])
    assert tau(term, (-1.0, 0.0, 0.0), (2.0, 0.0, 1.0)) == pytest.approx(
        0.4 * 2 * half_width * mean / (0.6 * 3.0 / np.sqrt(10.0)), rel=1e-9)
    for O, P in (((1e9, 0.0, 0.0), (1e9, 5.0, 3.0)), ((1.0, 1.0, 0.0), (2.0, 1.0, 0.0)), ((-3.0, 0.0, 0.0), (-1.0, 0.0, 0.0))):
        assert tau(term, O, P) == 0.0


@pytest.mark.parametrize("half_width", TINY)
def test_a_thin_axis_of_three_averages_out_alone(half_width):
    """Axis 0 is that fine, axes 1 and 2 are not: tau is Simpson of the polynomial averaged along axis 0."""
    control = np.arange(2 * 3 * 2, dtype=float).reshape(2, 3, 2) / 7.0
    term = Polynomial(weight=0.4, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
                      half_width=(half_width, 0.7, 1.3), offset=(0.0, 0.2, -0.1),
                      control=tuple(tuple(tuple(c) for c in s) for s in control))
    averaged = Polynomial(weight=0.4, axes=((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), half_width=(0.7, 1.3),
                          offset=(0.2, -0.1), control=tuple(tuple(c) for c in control.mean(axis=0)))
    np.testing.assert_allclose(term.density(POINTS), averaged.density(POINTS), rtol=1e-15)
    O, P = (0.1, -0.4, 0.3), (2.0, 0.8, -1.2)          # in one tile of axes 1 and 2: a smooth integrand
    assert tau(term, O, P) == pytest.approx(simpson(averaged, O, P), rel=1e-9)


@pytest.mark.parametrize("half_width", [1e-150, 1e-3, 1.0])
def test_a_resolved_half_width_is_untouched(half_width):
    """Above the floor the tiles are walked: tau matches Simpson over a few tiles, and the whole-period count
    over very many (the partial tiles add at most 2 half_width w max|control| / |u . a| to L w mean)."""
    term = line(half_width, offset=0.1 * half_width)            # a point and an offset float64 resolves
    O = np.array([0.05 * half_width, 0.0, 0.0])
    P = O + 5.3 * half_width * np.array([1.0, 0.5, 0.0])
    assert tau(term, O, P) == pytest.approx(simpson(term, O, P), rel=1e-9)
    far = tau(term, (0.0, 0.0, 0.0), (3.0, 1.0, 0.0))
    assert abs(far - math.sqrt(10.0) * 0.4 * 0.48) <= 0.4 * 2 * half_width / (2.6 / math.sqrt(10.0)) + 1e-15


@pytest.mark.parametrize("tiling", ["periodic", "none"])
@pytest.mark.parametrize("half_width", [5e-324, 1e-300])
def test_render_of_a_tiny_polynomial_says_nothing(tmp_path, tiling, half_width):
    """``fogdesign validate`` and ``render`` exit 0 and say nothing (render exited 3: a math domain error)."""
    name = f"polynomial-{tiling}-{half_width}"
    EDGE_TERMS[name] = {"type": "polynomial", "weight": 0.4, "axes": [[1, 0, 0]], "half_width": [half_width],
                        "offset": [0], "control": list(CONTROL), "tiling": tiling}
    try:
        assert fogdesign(tmp_path, name, "validate", "DESIGN") == (0, [])
        assert fogdesign(tmp_path, name, "render", "DESIGN", "--scene", SCENE, "--size", "64x48",
                         "--fog-size", "32x32", "--out", tmp_path / "out.png") == (0, [])
    finally:
        del EDGE_TERMS[name]
