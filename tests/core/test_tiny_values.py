"""Values the format allows at their edges (the smallest positive float, 1e-300, 1e-150, the upper bounds):
the model stays finite and accurate and no RuntimeWarning escapes (warnings are errors in this module).

Truth is independent of the closed forms: composite Simpson quadrature of the term's density along the
segment where float64 can resolve the term, else the limit the format's closed form states (a gaussian
much narrower than the segment holds w sigma sqrt(2 pi) exp(-h^2 / (2 sigma^2)))."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from fogcore.terms import Cosine, Gaussian

pytestmark = pytest.mark.filterwarnings("error")

TINY = (5e-324, 1e-300, 1e-150)


def simpson(term, O, P, n=200_001):
    """Composite Simpson of ``term.density`` along O -> P (n odd nodes), by arc length."""
    O, P = np.asarray(O, float), np.asarray(P, float)
    s = np.linspace(0.0, 1.0, n)
    rho = term.density(O + s[:, None] * (P - O))
    weights = np.ones(n)
    weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
    return float(np.linalg.norm(P - O) * (weights @ rho) / (3.0 * (n - 1)))


def tau(term, O, P):
    return float(term.optical_depth(np.array([O], float), np.array([P], float))[0])


@pytest.mark.parametrize("sigma", TINY)
def test_a_narrow_gaussian_holds_its_limit(sigma):
    """Through (or h sigmas beside) a blob far narrower than the segment: w sigma sqrt(2 pi) exp(-h^2/2)."""
    term = Gaussian(weight=0.4, center=(0.0, 0.0, 0.0), sigma=sigma)
    for h in (0.0, 1.5):
        y = h * sigma
        got = tau(term, (-1.0, y, 0.0), (2.0, y, 0.0))
        want = 0.4 * sigma * math.sqrt(2.0 * math.pi) * math.exp(-h * h / 2.0)
        assert math.isfinite(got) and abs(got - want) <= 1e-12 * want + 1e-322
    # a segment that misses it by a metre, one that stops short of it, one that lies in it
    assert tau(term, (-1.0, 1.0, 0.0), (1.0, 1.0, 0.0)) == 0.0
    assert tau(term, (-3.0, 0.0, 0.0), (-1.0, 0.0, 0.0)) == 0.0
    assert tau(term, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)) == 0.0
    rho = term.density(np.array([[0.0, 0.0, 0.0], [sigma, 0.0, 0.0], [1.0, 0.0, 0.0], [1e9, 1e9, 1e9]]))
    assert rho[0] == 0.4 and rho[2] == 0.0 and rho[3] == 0.0
    if sigma >= 1e-300:                                    # sigma itself is a normal float
        assert rho[1] == pytest.approx(0.4 * math.exp(-0.5), rel=1e-14)


@pytest.mark.parametrize("sigma", [1e-3, 1.0, 1e9])
def test_a_gaussian_matches_quadrature(sigma):
    term = Gaussian(weight=1e9, center=(0.1, 0.2, -0.3), sigma=sigma)
    for O, P in (((-5 * sigma, 0.3 * sigma, 0.0), (4 * sigma, -0.2 * sigma, 0.1 * sigma)),
                 ((0.0, 0.0, 0.0), (0.5 * sigma, 0.5 * sigma, 0.0))):
        want = simpson(term, O, P)
        assert tau(term, O, P) == pytest.approx(want, rel=1e-10)
