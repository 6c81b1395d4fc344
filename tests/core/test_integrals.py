"""Closed-form densities / optical depths (fogcore.integrals) and Bernstein helpers (fogcore.bernstein).

The reference for every optical depth is adaptive quadrature (scipy.integrate.quad)
of the density along the same segment, split at every kink or peak of the integrand
(tile boundaries, box faces, sphere crossings, finite-line end projections,
closest approaches). The density itself is checked against independent naive
formulas written here from the format's table.

Error measure: |tau - ref| <= RTOL * max(|ref|, FLOOR * L * max|rho on the segment|).
FLOOR = 1e-12 is the level of quadrature's own absolute accuracy (it works to
epsrel 1e-13 on integrands of size max|rho| over length L), so the floor only
matters where tau itself is cancelled down to round-off (signed weights, cosine
over many periods), never for a genuinely small but well-defined tau (e.g. a
far gaussian tail, which is compared relatively).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import replace
from math import comb

import numpy as np
import pytest
from scipy import integrate

from fogcore import bernstein, integrals
from fogcore.integrals import MAX_TILE_CROSSINGS
from fogcore.terms import Constant, Cosine, Gaussian, Height, Line, Point, Polynomial, Sphere

RTOL = 1e-8
FLOOR = 1e-12
TYPES = ["constant", "cosine", "polynomial", "point", "line", "sphere", "height", "gaussian"]


# --------------------------------------------------------------------------- helpers


def unit(v) -> tuple[float, float, float]:
    v = np.asarray(v, dtype=float)
    return tuple(float(x) for x in v / np.linalg.norm(v))


def tau_of(term, O, P) -> float:
    return float(term.optical_depth(np.asarray(O, float)[None], np.asarray(P, float)[None])[0])


def rho_of(term, x) -> np.ndarray:
    return term.density(np.atleast_2d(np.asarray(x, float)))


def poly_axes(term):
    k = len(term.axes)
    C = np.broadcast_to(np.asarray(term.half_width, float), (k,))
    off = np.broadcast_to(np.asarray(term.offset, float), (k,))
    return np.asarray(term.axes, float), C, off


def kinks(term, O, P) -> list[float]:
    """Arc lengths in (0, L) where the integrand has a kink, a jump or a peak."""
    O, P = np.asarray(O, float), np.asarray(P, float)
    L = np.linalg.norm(P - O)
    u = (P - O) / L
    out: list[float] = []

    def closest(centre):
        return float(np.dot(np.asarray(centre) - O, u))

    if term.type == "polynomial":
        A, C, off = poly_axes(term)
        for a, c_, o in zip(A, C, off):
            q0 = (a @ O - o) / c_
            b = (a @ u) / c_
            if b == 0.0:
                continue
            lo, hi = sorted((q0, q0 + L * b))
            if term.tiling == "periodic":
                ks = np.arange(math.ceil((lo - 1) / 2), math.floor((hi - 1) / 2) + 1)
                edges = 2.0 * ks + 1.0
            else:
                edges = np.array([-1.0, 1.0])
            out += list((edges - q0) / b)
    elif term.type in ("point", "gaussian", "sphere"):
        s0 = closest(term.center)
        out.append(s0)
        if term.type == "sphere":
            h2 = max(np.dot(np.asarray(term.center) - O, np.asarray(term.center) - O) - s0 ** 2, 0.0)
            if h2 < term.radius ** 2:
                xc = math.sqrt(term.radius ** 2 - h2)
                out += [s0 - xc, s0 + xc]
    elif term.type == "line":
        v = np.asarray(term.direction)
        w = O - np.asarray(term.point)
        up = u - (u @ v) * v
        wp = w - (w @ v) * v
        if up @ up > 1e-30:
            out.append(-(wp @ up) / (up @ up))
        if term.length is not None:
            a = u @ v
            if a != 0.0:
                out += [-(w @ v) / a, (term.length - w @ v) / a]
            for end in (np.asarray(term.point), np.asarray(term.point) + term.length * v):
                out.append(closest(end))
    return [s for s in out if 0.0 < s < L]


def reference(term, O, P, pieces: int = 8) -> tuple[float, float]:
    """(quadrature value, error scale) for the optical depth from O to P."""
    O, P = np.asarray(O, float), np.asarray(P, float)
    L = float(np.linalg.norm(P - O))
    u = (P - O) / L

    def f(s):
        return float(rho_of(term, O + s * u)[0])

    ks = kinks(term, O, P)
    # geometric refinement around every kink / peak, so that narrow peaks on long segments are resolved
    near = [k + sgn * 10.0 ** j for k in ks + [0.0, L] for sgn in (-1.0, 1.0) for j in range(-2, 4)]
    breaks = sorted(set([0.0, L] + list(np.linspace(0.0, L, pieces + 1)[1:-1]) + ks
                        + [x for x in near if 0.0 < x < L]))
    total = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        for a, b in zip(breaks[:-1], breaks[1:]):
            if b > a:
                total += integrate.quad(f, a, b, epsabs=0.0, epsrel=1e-13, limit=400)[0]
    s = np.linspace(0.0, L, 2001)
    rho_max = float(np.max(np.abs(rho_of(term, O + s[:, None] * u))))
    return total, max(abs(total), FLOOR * L * rho_max)


def assert_matches_quadrature(term, O, P, rtol=RTOL):
    tau = tau_of(term, O, P)
    ref, scale = reference(term, O, P)
    assert np.isfinite(tau)
    assert abs(tau - ref) <= rtol * scale, (term, O, P, tau, ref, abs(tau - ref) / scale)


# --------------------------------------------------------------------------- random terms


def random_polynomial(rng, k=None, tiling=None, half_width=(0.5, 3.0)):
    k = int(rng.integers(1, 4)) if k is None else k
    degrees = rng.integers(0, 7, size=k) if k < 3 else rng.integers(0, 5, size=k)
    control = rng.uniform(-1.0, 1.0, size=tuple(int(n) + 1 for n in degrees))
    return Polynomial(
        weight=float(rng.uniform(-2, 2)),
        axes=tuple(unit(rng.normal(size=3)) for _ in range(k)),
        half_width=tuple(float(x) for x in rng.uniform(*half_width, size=k)),
        offset=tuple(float(x) for x in rng.uniform(-1, 1, size=k)),
        control=control.tolist() if k == 1 else _nested(control),
        tiling=tiling or str(rng.choice(["periodic", "none"])),
    )


def _nested(a):
    return tuple(_nested(x) for x in a) if isinstance(a, np.ndarray) and a.ndim else float(a)


def random_term(kind: str, rng):
    w = float(rng.uniform(-2, 2))
    centre = tuple(float(x) for x in rng.normal(size=3) * 2)
    c = float(rng.uniform(0.05, 2.0))
    d = float(rng.choice([0.0, rng.uniform(0.05, 3.0), rng.uniform(0.05, 3.0)]))
    if kind == "constant":
        return Constant(weight=w)
    if kind == "cosine":
        return Cosine(weight=w, direction=unit(rng.normal(size=3)), wavelength=float(rng.uniform(0.3, 10)),
                      phase=float(rng.uniform(-np.pi, np.pi)))
    if kind == "polynomial":
        return random_polynomial(rng)
    if kind == "point":
        return Point(weight=w, center=centre, c=c, d=d)
    if kind == "line":
        length = None if rng.random() < 0.4 else float(rng.uniform(0.3, 6.0))
        return Line(weight=w, point=centre, direction=unit(rng.normal(size=3)), length=length, c=c, d=d)
    if kind == "sphere":
        # c from 0.01 (A^2 < 0, the artanh branch, for most rays through the core) to 2
        return Sphere(weight=w, center=centre, radius=float(rng.uniform(0.3, 3.0)),
                      c=float(10 ** rng.uniform(-2, 0.3)), d=float(rng.uniform(0.05, 3.0)))
    if kind == "height":
        return Height(weight=w, base=float(rng.uniform(-2, 2)), falloff=float(rng.choice([0.0, rng.uniform(0, 1.5)])))
    if kind == "gaussian":
        return Gaussian(weight=w, center=centre, sigma=float(rng.uniform(0.2, 3.0)))
    raise KeyError(kind)


def random_segment(rng, scale=4.0, length=(0.05, 10.0)):
    O = rng.normal(size=3) * scale
    return O, O + np.asarray(unit(rng.normal(size=3))) * rng.uniform(*length)


@pytest.mark.parametrize("kind", TYPES)
def test_random_terms_match_quadrature(kind):
    rng = np.random.default_rng(1234 + TYPES.index(kind))
    for _ in range(24 if kind == "polynomial" else 12):
        term = random_term(kind, rng)
        for _ in range(3):
            O, P = random_segment(rng)
            assert_matches_quadrature(term, O, P)


@pytest.mark.parametrize("k", [1, 2, 3], ids=["1axis", "2axes", "3axes"])
@pytest.mark.parametrize("tiling", ["periodic", "none"])
def test_random_polynomials_every_shape(k, tiling):
    rng = np.random.default_rng(77 + 10 * k + (tiling == "none"))
    for _ in range(8):
        term = random_polynomial(rng, k=k, tiling=tiling)
        for _ in range(2):
            O, P = random_segment(rng, scale=2.0)
            assert_matches_quadrature(term, O, P)


@pytest.mark.parametrize("degree", range(7))
def test_polynomial_each_degree(degree):
    rng = np.random.default_rng(500 + degree)
    control = rng.uniform(-1, 1, degree + 1)
    for tiling in ("periodic", "none"):
        term = Polynomial(weight=0.7, axes=(unit((1, 0.3, -0.2)),), half_width=(1.3,), offset=(0.2,),
                          control=tuple(control), tiling=tiling)
        for _ in range(3):
            O, P = random_segment(rng, scale=2.0)
            assert_matches_quadrature(term, O, P)


# --------------------------------------------------------------------------- density vs naive formulas


def naive_bernstein(control, q):
    n = len(control) - 1
    t = (q + 1) / 2
    return sum(c * comb(n, i) * t ** i * (1 - t) ** (n - i) for i, c in enumerate(control))


def naive_density(term, x):
    x = np.asarray(x, float)
    w = term.weight
    if term.type == "constant":
        return w
    if term.type == "cosine":
        return w * math.cos(2 * math.pi / term.wavelength * np.dot(term.direction, x) + term.phase)
    if term.type == "point":
        r = x - term.center
        return w / (term.c + term.d * r @ r)
    if term.type == "line":
        v, p = np.asarray(term.direction), np.asarray(term.point)
        t = (x - p) @ v
        if term.length is not None:
            t = min(max(t, 0.0), term.length)
        r = x - p - t * v
        return w / (term.c + term.d * r @ r)
    if term.type == "sphere":
        r = x - term.center
        return w / (term.c + term.d * max(0.0, r @ r - term.radius ** 2))
    if term.type == "height":
        return w * math.exp(-term.falloff * (x[1] - term.base))
    if term.type == "gaussian":
        r = x - term.center
        return w * math.exp(-(r @ r) / (2 * term.sigma ** 2))
    if term.type == "polynomial":
        A, C, off = poly_axes(term)
        q = (A @ x - off) / C
        if term.tiling == "periodic":
            q = q - 2 * np.floor((q + 1) / 2)
        elif np.any(np.abs(q) > 1):
            return 0.0
        ctrl = np.asarray(term.control, float)
        # contract axis by axis with the explicit binomial formula
        val = ctrl
        for qj in q:
            val = naive_bernstein(list(val), qj)
        return w * float(val)
    raise KeyError(term.type)


@pytest.mark.parametrize("kind", TYPES)
def test_density_matches_naive_formula(kind):
    rng = np.random.default_rng(99 + TYPES.index(kind))
    for _ in range(10):
        term = random_term(kind, rng)
        x = rng.normal(size=(20, 3)) * 4
        got = rho_of(term, x)
        want = np.array([naive_density(term, xi) for xi in x])
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)


def test_polynomial_density_tiling():
    term = Polynomial(weight=2.0, axes=((1.0, 0.0, 0.0),), half_width=(2.0,), offset=(1.0,),
                      control=(0.8, -1, 0, 0, 1), tiling="periodic")
    x = np.array([[1.0 - 2.0, 0, 0], [1.0, 5, 5], [1.0 + 2.0 - 1e-12, 0, 0], [1.0 - 2.0 + 4.0 * 7, 0, 0]])
    np.testing.assert_allclose(rho_of(term, x), 2.0 * np.array([0.8, naive_bernstein((0.8, -1, 0, 0, 1), 0.0), 1.0, 0.8]),
                               rtol=1e-9)
    none = replace(term, tiling="none")
    np.testing.assert_allclose(rho_of(none, [[1 + 2.0 + 1e-9, 0, 0], [1 - 2.0 - 1e-9, 0, 0], [1.0 + 2.0, 0, 0]]),
                               [0.0, 0.0, 2.0])


# --------------------------------------------------------------------------- general properties


@pytest.mark.parametrize("kind", TYPES)
def test_zero_length_is_exactly_zero(kind):
    rng = np.random.default_rng(7)
    term = random_term(kind, rng)
    pts = np.vstack([rng.normal(size=(5, 3)) * 3, np.asarray(getattr(term, "center", (0, 0, 0)))[None], [[1e5, -1e5, 3e4]]])
    tau = term.optical_depth(pts, pts.copy())
    assert tau.shape == (len(pts),)
    assert np.all(tau == 0.0)


@pytest.mark.parametrize("kind", TYPES)
def test_additive_and_symmetric(kind):
    rng = np.random.default_rng(31 + TYPES.index(kind))
    for _ in range(6):
        term = random_term(kind, rng)
        O, P = random_segment(rng)
        M = O + rng.uniform(0.05, 0.95) * (P - O)
        O2, M2, P2 = (np.tile(v, (1, 1)) for v in (O, M, P))
        whole = term.optical_depth(O2, P2)[0]
        parts = term.optical_depth(O2, M2)[0] + term.optical_depth(M2, P2)[0]
        back = term.optical_depth(P2, O2)[0]
        _, scale = reference(term, O, P, pieces=1)
        assert abs(whole - parts) <= 1e-10 * scale
        assert abs(whole - back) <= 1e-10 * scale


@pytest.mark.parametrize("kind", TYPES)
def test_vectorised_equals_one_by_one(kind):
    rng = np.random.default_rng(5 + TYPES.index(kind))
    # small tiles: the polynomial's segments cross 0 to ~70 boundaries (every sorting bucket)
    term = random_term(kind, rng) if kind != "polynomial" else random_polynomial(rng, k=2, tiling="periodic",
                                                                               half_width=(0.2, 0.4))
    O = rng.normal(size=(40, 3)) * 4
    P = O + rng.normal(size=(40, 3)) * rng.uniform(0, 15 if kind == "polynomial" else 6, size=(40, 1))
    P[::7] = O[::7]                                    # some zero-length segments among them
    batch = term.optical_depth(O, P)
    single = np.array([tau_of(term, o, p) for o, p in zip(O, P)])
    np.testing.assert_allclose(batch, single, rtol=1e-13, atol=1e-300)


# --------------------------------------------------------------------------- named edge cases


def test_cosine_perpendicular_ray():
    term = Cosine(weight=0.5, direction=(1.0, 0.0, 0.0), wavelength=2.5, phase=0.3)
    O = np.array([0.7, 1.0, 2.0])
    want = 0.5 * 7.0 * math.cos(2 * math.pi / 2.5 * 0.7 + 0.3)
    assert tau_of(term, O, O + [0.0, 7.0, 0.0]) == pytest.approx(want, rel=1e-14)
    for tilt in (1e-14, 1e-9, 1e-5, 1e-2):            # b -> 0
        P = O + 7.0 * np.array([tilt, math.sqrt(1 - tilt ** 2), 0.0])
        assert_matches_quadrature(term, O, P)


def test_polynomial_perpendicular_ray():
    term = Polynomial(weight=0.5, axes=((1.0, 0.0, 0.0),), half_width=(2.0,), offset=(0.0,),
                      control=(0.8, -1, 0, 0, 1), tiling="periodic")
    O = np.array([0.7, 1.0, 2.0])
    want = 0.5 * 9.0 * naive_bernstein((0.8, -1, 0, 0, 1), 0.35)
    assert tau_of(term, O, O + [0.0, 0.0, 9.0]) == pytest.approx(want, rel=1e-13)
    term2 = Polynomial(weight=0.5, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)), half_width=(2.0, 0.5),
                       control=((0.8, -1, 0), (0, 1, 2)), offset=(0.0, 0.0), tiling="periodic")
    for t in (term, term2, replace(term, tiling="none"), replace(term2, tiling="none")):
        for tilt in (0.0, 1e-13, 1e-7, 1e-3):
            P = O + 9.0 * np.array([tilt, 0.0, math.sqrt(1 - tilt ** 2)])
            assert_matches_quadrature(t, O, P)


@pytest.mark.parametrize("tiling", ["periodic", "none"])
@pytest.mark.parametrize("k", [1, 2, 3])
def test_polynomial_denormal_slope_is_a_flat_ray_without_warnings(k, tiling):
    """A ray whose direction has a denormal component along an axis (5e-309 over 5 units: the tile
    boundaries 1e309 away, past float64's range) is the ray with that component 0, and says nothing:
    the division overflowed to inf, which the clip to [0, L] meant, but numpy warned of it."""
    axes = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 1.0))[:k]
    control = np.full((3,) * k, 0.5)
    control.flat[0] = 1.0
    term = Polynomial(weight=1.0, axes=axes, half_width=(1.0,) * k, offset=(0.1,) * k, tiling=tiling,
                      control=control.tolist())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tau = tau_of(term, [0.0, 0.0, 0.0], [5e-309, 5.0, 5e-309])
    assert tau == pytest.approx(tau_of(term, [0.0, 0.0, 0.0], [0.0, 5.0, 0.0]), rel=1e-14)


@pytest.mark.parametrize("k", [2, 3], ids=["2axes", "3axes"])
def test_polynomial_many_tile_crossings(k):
    rng = np.random.default_rng(900 + k)
    term = random_polynomial(rng, k=k, tiling="periodic", half_width=(0.25, 0.5))
    O, P = random_segment(rng, scale=2.0, length=(15.0, 16.0))
    assert 30 < len(kinks(term, O, P)) <= 200
    assert_matches_quadrature(term, O, P)


def test_polynomial_ray_along_tile_boundary():
    # q = 1 exactly (a tile edge) along the whole ray, and on the face of a 'none' box
    for tiling in ("periodic", "none"):
        term = Polynomial(weight=1.0, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)), half_width=(1.0, 1.0),
                          control=((0.8, -1, 0), (0, 1, 2)), offset=(0.0, 0.0), tiling=tiling)
        assert_matches_quadrature(term, [1.0, -3.0, 0.2], [1.0, 4.0, 0.2])
        assert_matches_quadrature(term, [-3.0, 1.0, 0.0], [5.0, 1.0, 3.0])


def test_line_ray_along_the_line():
    v = unit((0.3, 1.0, -0.2))
    term = Line(weight=1.5, point=(1.0, 2.0, 3.0), direction=v, c=0.4, d=1.7)
    offset = np.cross(v, [1.0, 0.0, 0.0])
    offset = 0.8 * offset / np.linalg.norm(offset)
    O = np.asarray(term.point) + offset + 2.0 * np.asarray(v)
    P = O + 5.0 * np.asarray(v)
    gamma = offset @ offset
    assert tau_of(term, O, P) == pytest.approx(1.5 * 5.0 / (0.4 + 1.7 * gamma), rel=1e-12)
    assert tau_of(term, O, O - 5.0 * np.asarray(v)) == pytest.approx(1.5 * 5.0 / (0.4 + 1.7 * gamma), rel=1e-12)
    other = np.cross(v, offset)
    for tilt in (1e-15, 1e-10, 1e-6, 1e-3):            # alpha -> 0
        u = np.asarray(v) + tilt * other / np.linalg.norm(other)
        assert_matches_quadrature(term, O, O + 5.0 * u / np.linalg.norm(u))
    # finite segment: ray along it, inside, and passing its end
    finite = replace(term, length=4.0)
    assert_matches_quadrature(finite, O - 4.0 * np.asarray(v), O + 6.0 * np.asarray(v))
    assert_matches_quadrature(finite, O - 4.0 * np.asarray(v) + 1e-9 * other, O + 6.0 * np.asarray(v))


def test_finite_line_split_regions():
    term = Line(weight=1.0, point=(0.0, 0.0, 0.0), direction=(0.0, 0.0, 1.0), length=3.0, c=0.2, d=2.0)
    cases = [
        ([1.0, 0.0, -5.0], [1.0, 0.5, 8.0]),     # before, along, after
        ([1.0, 0.0, 8.0], [1.0, 0.5, -5.0]),     # reversed
        ([-4.0, 1.0, 1.5], [4.0, -1.0, 1.5]),    # perpendicular through the middle region
        ([-4.0, 1.0, -1.0], [4.0, -1.0, -1.0]),  # perpendicular below the first end
        ([-4.0, 1.0, 4.0], [4.0, -1.0, 4.0]),    # perpendicular above the far end
        ([-4.0, 0.0, -4.0], [4.0, 0.0, 7.0]),    # oblique through the segment itself
        ([0.0, 0.0, -2.0], [0.0, 0.0, 5.0]),     # along the line axis through both ends
        ([-4.0, 1.0, 0.0], [4.0, -1.0, 0.0]),    # perpendicular exactly in the plane of the first end
        ([-4.0, 1.0, 3.0], [4.0, -1.0, 3.0]),    # ... and of the far end
    ]
    for O, P in cases:
        assert_matches_quadrature(term, O, P)


@pytest.mark.parametrize("kind", ["point", "sphere", "gaussian", "line"])
def test_segment_through_centre(kind):
    centre = np.array([1.0, -2.0, 0.5])
    terms = {
        "point": Point(weight=1.0, center=tuple(centre), c=0.05, d=3.0),
        "sphere": Sphere(weight=1.0, center=tuple(centre), radius=1.2, c=0.05, d=3.0),
        "gaussian": Gaussian(weight=1.0, center=tuple(centre), sigma=0.3),
        "line": Line(weight=1.0, point=tuple(centre), direction=unit((1, 1, 0)), c=0.05, d=3.0),
    }
    term = terms[kind]
    u = np.asarray(unit((0.2, -0.3, 1.0)))
    for a, b in ((-3.0, 4.0), (0.0, 4.0), (-3.0, 0.0), (-1e-9, 1e-9)):
        assert_matches_quadrature(term, centre + a * u, centre + b * u)
    if kind == "point":
        want = 1.0 / (3.0 * math.sqrt(0.05 / 3.0)) * (math.atan(4.0 / math.sqrt(0.05 / 3.0)) + math.atan(3.0 / math.sqrt(0.05 / 3.0)))
        assert tau_of(term, centre - 3.0 * u, centre + 4.0 * u) == pytest.approx(want, rel=1e-13)
    if kind == "gaussian":
        s = 0.3
        want = s * math.sqrt(math.pi / 2) * (math.erf(4.0 / (s * math.sqrt(2))) + math.erf(3.0 / (s * math.sqrt(2))))
        assert tau_of(term, centre - 3.0 * u, centre + 4.0 * u) == pytest.approx(want, rel=1e-13)


@pytest.mark.parametrize("kind", ["point", "line", "sphere"])
def test_potential_with_d_zero(kind):
    term = {"point": Point(weight=2.0, center=(1, 1, 1), c=0.5, d=0.0),
            "line": Line(weight=2.0, point=(1, 1, 1), direction=(0, 1, 0), c=0.5, d=0.0),
            "sphere": Sphere(weight=2.0, center=(1, 1, 1), radius=1.0, c=0.5, d=0.0)}[kind]
    for O, P in (([0, 0, 0], [3, 2, 1]), ([1, 1, 1], [1, 1, 5]), ([-5, 1, 1], [5, 1, 1])):
        L = np.linalg.norm(np.subtract(P, O))
        assert tau_of(term, O, P) == pytest.approx(2.0 * L / 0.5, rel=1e-14)
    if kind == "line":
        assert tau_of(replace(term, length=0.5), [0, 0, 0], [3, 2, 1]) == pytest.approx(2.0 * np.linalg.norm([3, 2, 1]) / 0.5, rel=1e-14)


def test_sphere_branches_and_transition():
    R, d = 2.0, 1.5
    centre = np.array([0.3, -0.2, 1.0])
    u = np.asarray(unit((1.0, 0.4, -0.3)))
    side = np.cross(u, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    h = 0.7
    O = centre + h * side - 6.0 * u
    P = O + 12.0 * u
    # A^2 = c/d + h^2 - R^2: negative (artanh), ~0, positive (atan)
    c_crit = d * (R * R - h * h)
    for c in (1e-6, 1e-3, 0.3, c_crit * (1 - 1e-6), c_crit * (1 - 1e-13), c_crit, c_crit * (1 + 1e-13), c_crit * (1 + 1e-6), 10.0):
        term = Sphere(weight=1.0, center=tuple(centre), radius=R, c=c, d=d)
        assert_matches_quadrature(term, O, P)
        assert_matches_quadrature(term, O + 4.0 * u, P)      # starting inside
    # continuity through A^2 = 0
    vals = [tau_of(Sphere(weight=1.0, center=tuple(centre), radius=R, c=c_crit * (1 + e), d=d), O, P)
            for e in (-1e-12, -1e-15, 0.0, 1e-15, 1e-12)]
    assert np.ptp(vals) <= 1e-10 * abs(vals[2])
    # ray touching the sphere, and segments ending on its surface
    O2 = centre + R * side - 5.0 * u
    term = Sphere(weight=1.0, center=tuple(centre), radius=R, c=0.01, d=d)
    assert_matches_quadrature(term, O2, O2 + 10.0 * u)
    xc = math.sqrt(R * R - h * h)
    assert_matches_quadrature(term, centre + h * side - xc * u, centre + h * side - (xc + 3.0) * u)
    assert_matches_quadrature(term, centre + h * side + xc * u, centre + h * side + (xc + 3.0) * u)


def test_sphere_inside_only():
    term = Sphere(weight=1.3, center=(0.0, 0.0, 0.0), radius=3.0, c=0.25, d=2.0)
    assert tau_of(term, [-1.0, 0.5, 0.0], [1.0, -0.5, 1.0]) == pytest.approx(1.3 * math.sqrt(4 + 1 + 1) / 0.25, rel=1e-14)


def test_gaussian_far_tails():
    term = Gaussian(weight=1.0, center=(0.0, 0.0, 0.0), sigma=0.5)
    cases = [
        ([5.0, -2.0, 0.0], [5.0, 2.0, 0.0]),     # 10 sigma to the side: exp(-50) prefactor
        ([3.5, 0.0, 0.0], [4.5, 0.0, 0.0]),      # along a radius, both erf arguments ~ 5-6 (erfc tails)
        ([-4.5, 0.0, 0.0], [-3.5, 0.0, 0.0]),    # same on the negative side
        ([10.0, 0.0, 0.0], [10.001, 0.0, 0.0]),  # short and far: series branch
        ([12.0, 0.0, 0.0], [17.0, 0.0, 0.0]),    # erfc ~ 1e-250
        ([0.9, 0.0, 0.0], [0.9, 0.0, 1e-4]),     # short near the centre
    ]
    for O, P in cases:
        tau = tau_of(term, O, P)
        assert tau > 0.0
        assert_matches_quadrature(term, O, P)


def test_gaussian_short_segments_tight():
    """Short segments (mid-point series) and just longer ones (erf/erfc forms) to 1e-12."""
    sigma = 0.5
    term = Gaussian(weight=1.0, center=(0.0, 0.0, 0.0), sigma=sigma)
    u = np.asarray(unit((1.0, 0.3, 0.0)))
    side = np.asarray(unit((-0.3, 1.0, 0.5)))
    side -= (side @ u) * u
    side /= np.linalg.norm(side)
    for m in (0.0, 0.4, 2.0, 9.0):                     # mid-point, in units of sigma sqrt(2)
        for eps in (1e-6, 5e-3, 0.99e-2, 1.01e-2, 3e-2, 9e-2):  # delta (1 + |m|), the series switch is at 1e-2
            delta = eps / (1.0 + m) * sigma * math.sqrt(2)
            mid = m * sigma * math.sqrt(2) * u + 0.3 * side
            O, P = mid - 0.5 * delta * u, mid + 0.5 * delta * u
            ref = integrate.quad(lambda s: float(rho_of(term, O + s * u)[0]), 0.0, delta, epsabs=0.0, epsrel=2e-14)[0]
            assert tau_of(term, O, P) == pytest.approx(ref, rel=1e-12)


def test_height_limits():
    term = Height(weight=0.7, base=1.0, falloff=0.4)
    O = np.array([1.0, 3.0, -2.0])
    assert tau_of(term, O, O + [8.0, 0.0, 6.0]) == pytest.approx(0.7 * 10.0 * math.exp(-0.4 * 2.0), rel=1e-14)
    for dy in (1e-14, 1e-8, 1e-3, 1.0, -1e-10, -5.0):
        P = O + [8.0, dy, 6.0]
        L = np.linalg.norm(P - O)
        want = 0.7 * L * (math.exp(-0.4 * (P[1] - 1.0)) - math.exp(-0.4 * 2.0)) / (-0.4 * dy) if abs(dy) > 1e-3 else None
        if want is not None:
            assert tau_of(term, O, P) == pytest.approx(want, rel=1e-12)
        assert_matches_quadrature(term, O, P)
    flat = replace(term, falloff=0.0)
    assert tau_of(flat, O, O + [3.0, 4.0, 0.0]) == pytest.approx(0.7 * 5.0, rel=1e-15)
    steep = replace(term, falloff=50.0)                 # exp(+-) of large arguments stays finite
    assert_matches_quadrature(steep, [0.0, 1.0, 0.0], [0.0, 10.0, 3.0])
    assert np.isfinite(tau_of(steep, [0.0, -10.0, 0.0], [0.0, -9.0, 0.0]))


HUGE = np.array([1.0e5, -2.0e4, 7.5e4])


@pytest.mark.parametrize("kind", TYPES)
def test_huge_coordinates(kind):
    rng = np.random.default_rng(2024 + TYPES.index(kind))
    for i in range(4):
        term = random_term(kind, rng)
        # move the term next to HUGE
        if hasattr(term, "center"):
            term = replace(term, center=tuple(HUGE + term.center))
        if kind == "line":
            term = replace(term, point=tuple(HUGE + term.point))
        if kind == "height":
            term = replace(term, base=float(HUGE[1] + term.base))
        if kind == "polynomial":
            term = random_polynomial(rng, half_width=(5.0, 40.0))
            A, C, off = poly_axes(term)
            term = replace(term, offset=tuple(A @ HUGE + off))
        length = (1.0, 40.0) if kind == "polynomial" else (1.0, 1000.0 if i % 2 else 20.0)
        O, P = random_segment(rng, scale=5.0, length=length)
        assert_matches_quadrature(term, HUGE + O, HUGE + P, rtol=1e-8)
    # a cosine whose phase argument k (a . O) is ~ 2e5 rad
    cos = Cosine(weight=1.0, direction=unit((1, 0.2, 0.1)), wavelength=3.0, phase=0.2)
    assert_matches_quadrature(cos, HUGE, HUGE + [30.0, 5.0, -1.0])
    assert_matches_quadrature(cos, HUGE, HUGE + [-0.1, 500.0, 1.0])


@pytest.mark.parametrize("kind", ["point", "line", "finite_line", "sphere", "gaussian"])
def test_long_segment_ending_at_a_peak(kind):
    """1e5 units long, ending 1e-3 before / after a sharp peak: the end near P must be as exact as P."""
    centre = np.array([1.0, 2.0, 3.0])
    u = np.asarray(unit((1, 2, 2)))
    c, d, sigma = 0.01, 1.0, 0.01
    term = {"point": Point(weight=1.0, center=tuple(centre), c=c, d=d),
            "line": Line(weight=1.0, point=tuple(centre), direction=unit((0, 1, -1)), c=c, d=d),
            "finite_line": Line(weight=1.0, point=tuple(centre), direction=unit((0, 1, -1)), length=1e-9, c=c, d=d),
            "sphere": Sphere(weight=1.0, center=tuple(centre), radius=1e-9, c=c, d=d),
            "gaussian": Gaussian(weight=1.0, center=tuple(centre), sigma=sigma)}[kind]
    for near in (1e-3, -1e-3, 0.6, -0.6):
        for O, P in ((centre - 1e5 * u, centre - near * u), (centre - near * u, centre - 1e5 * u)):
            w = (P - O) / np.linalg.norm(P - O)
            x1, x2 = (O - centre) @ w, (P - centre) @ w
            if kind == "gaussian":
                k = 1 / (sigma * math.sqrt(2))
                want = sigma * math.sqrt(math.pi / 2) * (math.erf(x2 * k) - math.erf(x1 * k))
            else:
                a = math.sqrt(d / c)
                want = (math.atan(x2 * a) - math.atan(x1 * a)) / math.sqrt(c * d)
            assert tau_of(term, O, P) == pytest.approx(want, rel=1e-13)


def test_far_term_from_huge_segment():
    # potentials at the origin seen from 1e5 away: tiny but exact values
    for term in (Point(weight=1.0, center=(0, 0, 0), c=1.0, d=1.0),
                 Line(weight=1.0, point=(0, 0, 0), direction=(0, 0, 1), c=1.0, d=1.0),
                 Line(weight=1.0, point=(0, 0, 0), direction=(0, 0, 1), length=2.0, c=1.0, d=1.0),
                 Sphere(weight=1.0, center=(0, 0, 0), radius=5.0, c=1.0, d=1.0)):
        assert_matches_quadrature(term, HUGE, HUGE + [3.0, 1.0, 2.0])
        assert_matches_quadrature(term, HUGE, HUGE * 0.999)


# --------------------------------------------------------------------------- period counting and the tile bound


def analytic_1d(term, O, P):
    """(C / b) (Gt(q1) - Gt(q0)), Gt(q) = k * I + G(r), q = 2k + r: the antiderivative route."""
    a = np.asarray(term.axes[0])
    C, off = term.half_width[0], term.offset[0]
    L = np.linalg.norm(P - O)
    b = a @ (P - O) / L / C
    q0 = (a @ O - off) / C
    q1 = q0 + L * b
    G = bernstein.antiderivative(term.control)
    I = 2.0 * np.mean(term.control)

    def gt(q):
        k = math.floor((q + 1) / 2)
        return k * I + float(bernstein.evaluate(G, q - 2 * k))

    return term.weight * (gt(q1) - gt(q0)) / b


@pytest.mark.parametrize("length", [10.0, 1e3, 1e6, 1e9], ids=["10", "1e3", "1e6", "1e9"])
def test_polynomial_1d_counts_whole_periods(length):
    rng = np.random.default_rng(int(length) % 997)
    control = tuple(rng.uniform(-0.5, 1.0, 6))
    term = Polynomial(weight=0.8, axes=(unit((1.0, 0.0, 0.0)),), half_width=(1.0,), offset=(0.37,),
                      control=control, tiling="periodic")
    for angle in (0.0, 0.3, 1.2, math.pi - 0.4):
        O = np.array([0.123, 4.0, -1.0])
        P = O + length * np.array([math.cos(angle), math.sin(angle), 0.0])
        tau = tau_of(term, O, P)
        want = analytic_1d(term, O, P)
        assert abs(tau - want) <= 1e-12 * length * max(abs(c) for c in control), (tau, want)
    # many segments of length 1e9 in one call are cheap (periods are counted, not walked)
    O = rng.normal(size=(2000, 3))
    P = O + 1e9 * rng.normal(size=(2000, 3))
    assert np.all(np.isfinite(term.optical_depth(O, P)))


def test_tile_bound_raises():
    term = Polynomial(weight=1.0, name="mist", axes=((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)), half_width=(0.01, 0.01),
                      offset=(0.0, 0.0), control=((1.0, 0.5), (0.2, 1.0)), tiling="periodic")
    O = np.zeros((3, 3))
    P = np.array([[1.0, 0.0, 0.0], [100.0, 0.0, 100.0], [0.0, 3.0, 0.0]])
    with pytest.raises(ValueError, match=r"(?s)'mist'.*MAX_TILE_CROSSINGS.*half_width"):
        term.optical_depth(O, P)
    # the 'none' tiling and the 1-axis form have no bound
    assert np.all(np.isfinite(replace(term, tiling="none").optical_depth(O, P)))
    one = replace(term, axes=((1.0, 0.0, 0.0),), half_width=(0.01,), offset=(0.0,), control=(1.0, 0.5))
    assert np.all(np.isfinite(one.optical_depth(O, P)))


def test_tile_bound_is_exact(monkeypatch):
    term = Polynomial(weight=1.0, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)), half_width=(1.0, 1.0),
                      offset=(0.0, 0.0), control=((1.0, 0.5), (0.2, 1.0)), tiling="periodic")
    monkeypatch.setattr(integrals.polynomial, "MAX_TILE_CROSSINGS", 10)
    O = np.array([[0.1, 0.2, 0.0]])
    # x crosses 1, 3, 5, 7, 9 and y crosses 1, 3, 5, 7, 9: 10 crossings, allowed
    assert_matches_quadrature(term, O[0], [9.5, 9.6, 0.0])
    with pytest.raises(ValueError, match="11 tile"):
        term.optical_depth(O, np.array([[11.5, 9.6, 0.0]]))
    assert MAX_TILE_CROSSINGS >= 1024


# --------------------------------------------------------------------------- bernstein


@pytest.mark.parametrize("n", range(0, 9))
def test_bernstein_evaluation_vs_binomial_formula(n):
    rng = np.random.default_rng(n)
    c = rng.uniform(-1, 1, n + 1)
    q = np.concatenate([rng.uniform(-1, 1, 50), [-1.0, 1.0, 0.0, 1.3, -1.7]])
    want = np.array([naive_bernstein(c, x) for x in q])
    np.testing.assert_allclose(bernstein.evaluate(c, q), want, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(bernstein.de_casteljau(c, q), want, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(bernstein.horner(bernstein.to_power(c), q), want, rtol=1e-11, atol=1e-13)
    assert bernstein.evaluate(c, -1.0) == c[0] and bernstein.evaluate(c, 1.0) == c[-1]
    assert bernstein.evaluate(c, q.reshape(5, 11)).shape == (5, 11)


def test_bernstein_tensor_evaluation():
    rng = np.random.default_rng(3)
    c2 = rng.uniform(-1, 1, (3, 5))
    c3 = rng.uniform(-1, 1, (2, 4, 3))
    q2 = rng.uniform(-1, 1, (7, 2))
    q3 = rng.uniform(-1, 1, (7, 3))
    want2 = [naive_bernstein([naive_bernstein(list(row), y) for row in c2], x) for x, y in q2]
    np.testing.assert_allclose(bernstein.evaluate_tensor(c2, q2), want2, rtol=1e-12)
    want3 = [naive_bernstein([naive_bernstein([naive_bernstein(list(r), z) for r in m], y) for m in c3], x)
             for x, y, z in q3]
    np.testing.assert_allclose(bernstein.evaluate_tensor(c3, q3), want3, rtol=1e-12)
    np.testing.assert_allclose(bernstein.evaluate_tensor(c2[0], q2[:, :1]), bernstein.evaluate(c2[0], q2[:, 0]))
    # tensor power basis
    a = bernstein.to_power(c2)
    np.testing.assert_allclose([sum(a[i, j] * x ** i * y ** j for i in range(3) for j in range(5)) for x, y in q2],
                               want2, rtol=1e-12)


@pytest.mark.parametrize("n", [0, 1, 3, 6])
def test_bernstein_elevation_preserves_values(n):
    rng = np.random.default_rng(40 + n)
    c = rng.uniform(-1, 1, n + 1)
    q = np.linspace(-1, 1, 33)
    for times in (1, 3):
        e = bernstein.elevate(c, times)
        assert e.shape == (n + 1 + times,)
        np.testing.assert_allclose(bernstein.evaluate(e, q), bernstein.evaluate(c, q), rtol=1e-13, atol=1e-15)
        assert e[0] == c[0] and e[-1] == pytest.approx(c[-1], rel=1e-15)
    c2 = rng.uniform(-1, 1, (n + 1, 3))
    e2 = bernstein.elevate(c2, 2, axis=1)
    pts = rng.uniform(-1, 1, (20, 2))
    np.testing.assert_allclose(bernstein.evaluate_tensor(e2, pts), bernstein.evaluate_tensor(c2, pts), rtol=1e-12)


@pytest.mark.parametrize("n", [0, 2, 5, 8])
def test_bernstein_antiderivative(n):
    rng = np.random.default_rng(60 + n)
    c = rng.uniform(-1, 1, n + 1)
    G = bernstein.antiderivative(c)
    assert G.shape == (n + 2,) and G[0] == 0.0
    np.testing.assert_allclose(bernstein.derivative(G), c, rtol=1e-13, atol=1e-15)
    q = np.linspace(-0.9, 0.9, 7)
    h = 1e-5
    num = (bernstein.evaluate(G, q + h) - bernstein.evaluate(G, q - h)) / (2 * h)
    np.testing.assert_allclose(num, bernstein.evaluate(c, q), rtol=1e-7, atol=1e-9)
    for x in (-0.3, 0.5, 1.0):
        want = integrate.quad(lambda t: float(bernstein.evaluate(c, t)), -1.0, x, epsabs=1e-15)[0]
        assert float(bernstein.evaluate(G, x)) == pytest.approx(want, abs=1e-13)
    assert bernstein.integral(c) == pytest.approx(float(G[-1]), rel=1e-13, abs=1e-15)


def test_bernstein_degree_reduction():
    rng = np.random.default_rng(8)
    # exact when the curve has the lower degree
    for n in (1, 2, 4, 7):
        c = rng.uniform(-1, 1, n)
        e = bernstein.elevate(c)
        for keep in (True, False):
            r = bernstein.reduce_degree(e, keep_ends=keep)
            np.testing.assert_allclose(r, c, rtol=1e-10, atol=1e-12)
        assert bernstein.reduction_is_exact(e)
    # otherwise: best L2 fit, ends kept by default
    c = np.array([0.8, -1.0, 0.0, 0.3, 1.0])
    assert not bernstein.reduction_is_exact(c)
    r = bernstein.reduce_degree(c)
    assert r.shape == (4,) and r[0] == c[0] and r[-1] == c[-1]
    free = bernstein.reduce_degree(c, keep_ends=False)
    err = lambda x: integrate.quad(lambda t: float((bernstein.evaluate(x, t) - bernstein.evaluate(c, t)) ** 2), -1, 1)[0]
    assert err(free) <= err(r) + 1e-15
    for _ in range(5):                                  # nothing nearby (ends kept) is better
        trial = r.copy()
        trial[1:-1] += rng.normal(scale=1e-3, size=2)
        assert err(r) <= err(trial)
        trial = free + rng.normal(scale=1e-3, size=4)
        assert err(free) <= err(trial)
    # 2D along one axis; degree 0 cannot be reduced
    c2 = bernstein.elevate(rng.uniform(-1, 1, (3, 2)), axis=0)
    np.testing.assert_allclose(bernstein.elevate(bernstein.reduce_degree(c2, axis=0), axis=0), c2, atol=1e-12)
    with pytest.raises(ValueError):
        bernstein.reduce_degree([1.0])


def test_bernstein_power_matrix_exact():
    for n in range(0, 17):
        M = bernstein.power_matrix(n)
        assert np.all(M * 2 ** n == np.round(M * 2 ** n))
        np.testing.assert_allclose(M @ np.ones(n + 1), np.eye(n + 1)[0], atol=1e-15)   # partition of unity


# --------------------------------------------------------------------------- blocks and the design's shared segments


def _bench_like_segments(rng, n):
    O = rng.uniform([-8, -2, -8], [8, 4, 8], size=(n, 3))
    P = O + rng.normal(size=(n, 3)) * np.array([6.0, 2.0, 6.0])
    P[::13] = O[::13]                                  # zero-length segments among them
    return O, P


@pytest.mark.parametrize("kind", TYPES)
def test_blocked_equals_unblocked_bit_for_bit(kind, monkeypatch):
    """Every row's tau is a function of its own segment: block size changes no bit."""
    rng = np.random.default_rng(4242 + TYPES.index(kind))
    O, P = _bench_like_segments(rng, 3001)
    for _ in range(3):
        term = random_term(kind, rng) if kind != "polynomial" else random_polynomial(
            rng, k=int(rng.integers(1, 4)), half_width=(0.2, 1.5))
        whole = term.optical_depth(O, P)
        for block, rows in ((1, 200), (7, 3001), (256, 3001), (1000, 3001)):
            monkeypatch.setattr(integrals.segments, "BLOCK", block)
            np.testing.assert_array_equal(term.optical_depth(O[:rows], P[:rows]), whole[:rows])
        monkeypatch.undo()


def test_polynomial_walk_classes_and_general_walk_agree(monkeypatch):
    """The dense per-class cuts and the general (flat) walk give the same tau to round-off."""
    rng = np.random.default_rng(31337)
    O, P = _bench_like_segments(rng, 800)
    for k in (2, 3):
        term = random_polynomial(rng, k=k, tiling="periodic", half_width=(0.3, 1.0))
        dense = term.optical_depth(O, P)
        monkeypatch.setattr(integrals.polynomial, "_WALK_CLASSES", ())   # every segment takes the general walk
        flat = term.optical_depth(O, P)
        monkeypatch.undo()
        scale = np.abs(term.weight) * np.linalg.norm(P - O, axis=1) * np.max(np.abs(term.control_array))
        assert np.all(np.abs(dense - flat) <= 1e-13 * np.maximum(scale, 1e-300))


def test_merge_network_sorts():
    rng = np.random.default_rng(5)
    L = np.full(50, 10.0)
    for na, nb in ((1, 1), (1, 3), (3, 2), (4, 4), (5, 7), (8, 1)):
        a = np.sort(rng.uniform(0, 10, (50, na)), axis=1)
        b = np.sort(rng.uniform(0, 10, (50, nb)), axis=1)
        merged = integrals.polynomial._merge_sorted(list(a.T), list(b.T), L, na + nb)
        np.testing.assert_array_equal(np.array(merged).T, np.sort(np.hstack([a, b]), axis=1))


def _design_terms(rng):
    terms = [random_term(kind, rng) for kind in TYPES for _ in range(2)]
    terms.append(random_polynomial(rng, k=2, tiling="periodic", half_width=(0.5, 2.0)))
    return terms


def test_design_shares_segments_exactly_without_wind():
    """FogDesign.optical_depth (L, u, live shared per block) == sum of the per-term optical depths."""
    from fogcore import FogDesign

    rng = np.random.default_rng(77)
    terms = _design_terms(rng)
    design = FogDesign(terms=tuple(terms))
    O, P = _bench_like_segments(rng, 40_000)              # more than one block
    total = np.zeros(len(O))
    for term in terms:
        total += term.optical_depth(O, P)
    np.testing.assert_array_equal(design.optical_depth(O, P), total)
    x = O + 0.3 * (P - O)
    dens = np.zeros(len(x))
    for term in terms:
        dens += term.density(x)
    np.testing.assert_allclose(design.density(x), dens, rtol=1e-15, atol=1e-300)


def test_design_with_wind_matches_shifted_terms():
    """With wind each term sees the segments moved by -shift; L, u from the unshifted ones (round-off only)."""
    from dataclasses import replace as dc_replace

    import fogcore
    from fogcore import FogDesign

    rng = np.random.default_rng(78)
    terms = [dc_replace(t, wind=float(rng.choice([0.0, 0.5, 1.0, 2.0]))) for t in _design_terms(rng)]
    design = FogDesign(terms=tuple(terms), wind=fogcore.Wind(velocity=(1.5, 0.2, -0.7)))
    O, P = _bench_like_segments(rng, 20_000)
    t = 2.5
    D = design.wind_displacement(t)
    total = np.zeros(len(O))
    scale = np.zeros(len(O))
    for term in terms:
        shift = term.wind * D
        tau = term.optical_depth(O - shift, P - shift)
        total += tau
        scale += np.abs(tau)
    got = design.optical_depth(O, P, t)
    assert np.all(np.abs(got - total) <= 1e-12 * scale + 1e-300)
    # transmittance: the same tau through its own blocks
    f = design.transmittance(O, P, t)
    start = np.minimum(design.start_distance, np.linalg.norm(P - O, axis=1))
    assert np.all(start == 0.0)
    want = np.maximum(np.where(np.linalg.norm(P - O, axis=1) > design.max_distance, 0.0,
                               np.exp(-np.maximum(got, 0.0))), 1.0 - design.max_opacity)
    np.testing.assert_array_equal(f, want)
