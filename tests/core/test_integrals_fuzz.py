"""Property-based tests of the closed forms (fogcore.integrals) at the edges of their geometry.

hypothesis draws one term of a family and one segment built from that family's edges: rays along
an axis, along the cosine's direction, a line or a polynomial axis (or perpendicular to it),
zero-length and very short rays (down to 1e-12), long ones (to 1e4), ends exactly on a potential's
centre, on the line or a finite line's end, on a sphere's surface, on a tile boundary, tiny c and
d, and the whole problem moved 1e6 to 1e8 from the origin.

Truth: ``test_integrals.reference`` (scipy quad to epsrel 1e-13, split at every kink and peak,
refined geometrically around them), on the same problem. Far from the origin the truth is the
problem *relative* to the translation T: every coordinate is given in the world as fl(x + T), and
fl(x + T) - T is exact (Sterbenz), so the relative problem is exactly the world one. Families whose
kernel forms differences of world coordinates (O - centre, y - base, x - offset for an axis-aligned
polynomial) are then held to the same tolerance as near the origin; the cosine, whose phase
k (a . M) needs the world mid-point M itself (rounded by eps |T|), gets the absolute error that
rounding allows, |w| L k eps |T| (times 4).

Error measure: |tau - ref| <= RTOL |ref| + FLOOR L max|rho| + 4 N (RTOL = 1e-8, FLOOR = 1e-12 as
in test_integrals): relative, plus an absolute floor at the level of float64 round-off of the
integrand over the segment, which is all a tau cancelled to nothing (a cosine over whole periods,
signed control values) can be held to, plus the density's noise N: the integral of how much the
density changes when its point moves by 4 ulps, and rho at each end times that end's ulp (an end on
a tile boundary is only known to its ulp). No one can integrate a density given at rounded
points better than that (a sphere's surface with c = 1e-4: rho changes by eps R^2 d / c relative
there; a cosine of wavelength 0.01 a thousand units out), so the closed form is held to exactly
what a perturbation of its input by a few ulps would change.

Also asserted: tau is finite, >= 0 for a non-negative density, additive (tau(a, c) = tau(a, b) +
tau(b, c) for b on the segment), symmetric under reversal, and a design's wind-shifted term equals
the unshifted term on shifted points. Every test is derandomized (CI sees the same examples).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import fogcore
from fogcore.terms import Constant, Cosine, Gaussian, Height, Line, Point, Polynomial, Sphere

from test_integrals import FLOOR, RTOL, kinks, tau_of

EPS = np.finfo(np.float64).eps
FUZZ = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


# --------------------------------------------------------------------------- truth


_XI, _WI = np.polynomial.legendre.leggauss(20)


def _gauss(term, O, u, a, b):
    """20-node Gauss-Legendre on each piece [a, b] (arrays) of the density and of its noise.

    The noise at a node is how much the density changes when the point moves by 4 ulps
    (x (1 + 4 eps)): what the density's own evaluation at a rounded point may be off by.
    """
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    s = mid[:, None] + half[:, None] * _XI
    x = O + s.reshape(-1, 1) * u
    rho = term.density(x)
    noise = np.abs(term.density(x * (1.0 + 4.0 * EPS)) - rho)
    return half * (rho.reshape(s.shape) @ _WI), half * (noise.reshape(s.shape) @ _WI)


def reference(term, O, P):
    """(quadrature of the density from O to P, error allowed), the error as the module docstring says.

    Adaptive Gauss-Legendre, vectorised: the segment is first cut at every kink and peak
    (test_integrals.kinks) and geometrically around them (1e-9 .. 1e3 away), then every piece is
    halved until its 20-node rule and the sum of its halves agree to the piece's share of the
    floor plus its noise (the halves' own error is far below that difference).
    """
    O, P = np.asarray(O, float), np.asarray(P, float)
    L = float(np.linalg.norm(P - O))
    u = (P - O) / L
    ks = kinks(term, O, P)
    near = [k + sgn * 10.0 ** j for k in ks + [0.0, L] for sgn in (-1.0, 1.0) for j in range(-9, 4)]
    breaks = np.array(sorted(set([0.0, L] + list(np.linspace(0.0, L, 9)[1:-1]) + ks
                                 + [x for x in near if 0.0 < x < L])))
    s = np.linspace(0.0, L, 2001)
    rho_max = float(np.max(np.abs(term.density(O + np.union1d(s, breaks)[:, None] * u))))
    floor = FLOOR * L * rho_max
    a, b = breaks[:-1], breaks[1:]
    total = noise = 0.0
    for _ in range(60):
        whole, _ = _gauss(term, O, u, a, b)
        m = 0.5 * (a + b)
        (left, nl), (right, nr) = _gauss(term, O, u, a, m), _gauss(term, O, u, m, b)
        halves, fuzz = left + right, nl + nr
        done = np.abs(whole - halves) <= floor * (b - a) / L + 2.0 * fuzz
        total += float(halves[done].sum())
        noise += float(fuzz[done].sum())
        if done.all():
            break
        if a.size > 20000:
            raise AssertionError(f"quadrature did not converge for {term} from {O} to {P}")
        a, m, b = a[~done], m[~done], b[~done]
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
    else:
        raise AssertionError(f"quadrature did not converge for {term} from {O} to {P}")
    ends = np.abs(term.density(np.array([O, P]))) @ np.array([np.abs(O).max(), np.abs(P).max()])
    return total, RTOL * abs(total) + floor + 4.0 * (noise + EPS * ends)


# --------------------------------------------------------------------------- strategies


def floats(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def log10_uniform(lo, hi):
    """10**x for x uniform in [lo, hi]."""
    return floats(lo, hi).map(lambda x: 10.0 ** x)


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return tuple(float(x) for x in v / np.linalg.norm(v))


AXES = [tuple(float(s) * e for e in row) for row in np.eye(3) for s in (1.0, -1.0)]
UNIT = st.one_of(
    st.sampled_from(AXES),
    st.tuples(floats(-1, 1), floats(-1, 1), floats(-1, 1)).filter(lambda v: math.hypot(*v) > 0.05).map(_unit),
)
POINT3 = st.tuples(floats(-5, 5), floats(-5, 5), floats(-5, 5))
WEIGHT = st.one_of(log10_uniform(-3, 0.5), log10_uniform(-3, 0.5).map(lambda w: -w))
SMALL_C = log10_uniform(-8, 2)
D = st.one_of(st.just(0.0), log10_uniform(-8, 4))


@st.composite
def polynomials(draw, axis_aligned=False):
    k = draw(st.integers(1, 3))
    degrees = draw(st.lists(st.integers(0, 6 if k < 3 else 3), min_size=k, max_size=k))
    control = np.array(draw(st.lists(floats(-1.0, 1.0), min_size=int(np.prod(np.add(degrees, 1))),
                                     max_size=int(np.prod(np.add(degrees, 1)))))).reshape(np.add(degrees, 1))
    axes = tuple(draw(st.sampled_from(AXES) if axis_aligned else UNIT) for _ in range(k))
    return Polynomial(weight=draw(WEIGHT), axes=axes,
                      half_width=tuple(draw(log10_uniform(-1, 0.5)) for _ in range(k)),
                      offset=tuple(draw(floats(-2, 2)) for _ in range(k)),
                      control=_nested(control), tiling=draw(st.sampled_from(["periodic", "none"])))


def _nested(a):
    return tuple(_nested(x) for x in a) if isinstance(a, np.ndarray) and a.ndim else float(a)


def terms(kind, axis_aligned=False):
    if kind == "constant":
        return st.builds(Constant, weight=WEIGHT)
    if kind == "cosine":
        return st.builds(Cosine, weight=WEIGHT, direction=UNIT, wavelength=log10_uniform(-2, 2), phase=floats(-10, 10))
    if kind == "polynomial":
        return polynomials(axis_aligned)
    if kind == "point":
        return st.builds(Point, weight=WEIGHT, center=POINT3, c=SMALL_C, d=D)
    if kind == "line":
        return st.builds(Line, weight=WEIGHT, point=POINT3, direction=UNIT,
                         length=st.one_of(st.none(), log10_uniform(-4, 1.5)), c=SMALL_C, d=D)
    if kind == "sphere":
        return st.builds(Sphere, weight=WEIGHT, center=POINT3, radius=log10_uniform(-3, 1.5), c=SMALL_C, d=D)
    if kind == "height":
        return st.builds(Height, weight=WEIGHT, base=floats(-5, 5),
                         falloff=st.one_of(st.just(0.0), log10_uniform(-3, 1)))
    if kind == "gaussian":
        return st.builds(Gaussian, weight=WEIGHT, center=POINT3, sigma=log10_uniform(-3, 1.5))
    raise KeyError(kind)


def features(term, draw):
    """Points where the term's density has a peak, a kink or a jump (its geometry's edges)."""
    out = [np.zeros(3)]
    if hasattr(term, "center"):
        c = np.asarray(term.center)
        out.append(c)
        if term.type == "sphere":
            out.append(c + term.radius * np.asarray(draw(UNIT)))
    if term.type == "line":
        p, v = np.asarray(term.point), np.asarray(term.direction)
        out += [p, p + draw(floats(-3, 3)) * v]
        if term.length is not None:
            out.append(p + term.length * v)
    if term.type == "height":
        out.append(np.array([0.0, term.base, 0.0]))
    if term.type == "polynomial":
        j = draw(st.integers(0, len(term.axes) - 1))
        a = np.asarray(term.axes[j])
        m = draw(st.integers(-2, 2))
        q = 2 * m + 1 if term.tiling == "periodic" else draw(st.sampled_from([-1.0, 1.0]))
        out.append((term.offset[j] + term.half_width[j] * q) * a)       # on a tile boundary / box face
    if term.type == "cosine":
        out.append(np.asarray(term.direction) * (term.wavelength * draw(st.integers(-3, 3))))
    return out


def directions(term):
    """The ray directions at the family's edges (and any direction)."""
    special = []
    for name in ("direction",):
        if hasattr(term, name):
            special.append(tuple(getattr(term, name)))
    if term.type == "polynomial":
        special += [tuple(a) for a in term.axes]
    return special


@st.composite
def cases(draw, kind, far=False):
    """(term, O, P, T): a term and a segment at one of its edges; far: both moved by T, 1e6-1e8 from 0
    (T None: not moved)."""
    term = draw(terms(kind, axis_aligned=far))
    O, P = draw(segments(term))
    if far:
        T = np.asarray(draw(UNIT)) * draw(log10_uniform(6, 8))
        return translated(term, T), O + T, P + T, T
    return term, O, P, None


@st.composite
def segments(draw, term):
    """(O, P): a segment at one of the term's edges (its features, its directions, short and long)."""
    anchor = draw(st.sampled_from(features(term, draw)))
    special = directions(term)
    how = draw(st.sampled_from(["any", "axis", "along", "across"] if special else ["any", "axis"]))
    if how == "any":
        u = np.asarray(draw(UNIT))
    elif how == "axis":
        u = np.asarray(draw(st.sampled_from(AXES)))
    else:
        v = np.asarray(draw(st.sampled_from(special)))
        if how == "along":
            u = v
        else:
            w = np.cross(v, np.asarray(draw(UNIT)))
            u = w / np.linalg.norm(w) if np.linalg.norm(w) > 1e-3 else np.asarray(AXES[0])
    length = draw(st.one_of(floats(0.05, 20.0), log10_uniform(-12, -3), log10_uniform(2, 4)))
    if term.type == "cosine":                      # at most 300 periods / tiles (the quadrature's cost)
        length = min(length, 300.0 * term.wavelength)
    if term.type == "polynomial":
        length = min(length, 300.0 * min(term.half_width))
    where = draw(st.sampled_from(["starts", "ends", "through", "near"]))
    if where == "near":
        anchor = anchor + np.asarray(draw(POINT3)) * 0.1
    s0 = {"starts": 0.0, "ends": -length, "through": -draw(floats(0.0, 1.0)) * length, "near": 0.0}[where]
    O = anchor + s0 * u
    P = O + length * u
    if draw(st.booleans()):
        O, P = P, O
    return O, P


def translated(term, T):
    """``term`` moved by T (float64 world coordinates)."""
    if hasattr(term, "center"):
        return replace(term, center=tuple(np.asarray(term.center) + T))
    if term.type == "line":
        return replace(term, point=tuple(np.asarray(term.point) + T))
    if term.type == "height":
        return replace(term, base=float(term.base + T[1]))
    if term.type == "polynomial":
        return replace(term, offset=tuple(float(o + np.dot(a, T)) for a, o in zip(term.axes, term.offset)))
    if term.type == "cosine":
        k = 2 * math.pi / term.wavelength
        return replace(term, phase=float(term.phase - k * math.fmod(float(np.dot(term.direction, T)), term.wavelength)))
    return term


def relative(term, O, P, T):
    """The world problem seen from T, exactly (every world coordinate is within a factor 2 of T)."""
    back = -T
    if term.type == "polynomial":     # axis-aligned: offset_w - a . T is exact as well
        term = replace(term, offset=tuple(float(o - np.dot(a, T)) for a, o in zip(term.axes, term.offset)))
    elif term.type == "cosine":
        k = 2 * math.pi / term.wavelength
        term = replace(term, phase=float(term.phase + k * math.fmod(float(np.dot(term.direction, T)), term.wavelength)))
    else:
        term = translated(term, back)
    return term, O - T, P - T


def nonnegative(term) -> bool:
    if term.type == "cosine":
        return False
    if term.type == "polynomial":
        return term.weight >= 0 and term.control_array.min() >= 0
    return term.weight >= 0


# --------------------------------------------------------------------------- properties


KINDS = ["constant", "cosine", "polynomial", "point", "line", "sphere", "height", "gaussian"]


def check_quadrature(term, O, P, T=None):
    tau = tau_of(term, O, P)
    assert np.isfinite(tau), (term, O, P, tau)
    if np.all(O == P):
        assert tau == 0.0
        return
    extra = 0.0
    if T is not None:
        if term.type == "cosine":
            L = float(np.linalg.norm(P - O))
            extra = 4.0 * abs(term.weight) * L * (2 * math.pi / term.wavelength) * EPS * float(np.abs(T).max())
        term, O, P = relative(term, O, P, T)
    ref, allowed = reference(term, O, P)
    assert abs(tau - ref) <= allowed + extra, (term, O.tolist(), P.tolist(), tau, ref, abs(tau - ref) / max(allowed, 1e-300))
    if nonnegative(term):
        assert tau >= 0.0, (term, O, P, tau)


#: Inputs that failed before their fix (kind -> [(term, O, P, T)]): each runs as an @example.
REGRESSIONS = {
    # a gaussian segment 1e-9 long one sigma from the centre: the short-segment series took its length
    # as (g1 - g0) / (sigma sqrt 2), the difference of two rounded distances along the ray, 1e-7 off
    "gaussian": [(Gaussian(weight=1.0, center=(1.0, 0.0, 0.0), sigma=1.0), np.zeros(3), np.array([1e-9, 0.0, 0.0]),
                  None),
                 (Gaussian(weight=1.0, center=(0.0, 0.0, 1.0), sigma=1.0), np.array([0.0, 0.0, -1e-8]), np.zeros(3),
                  None)],
    # the same for the sphere's pieces (interior and exterior lengths as differences of g): d = 0 is
    # the constant w / c, and its tau came out 3e-8 short
    "sphere": [(Sphere(weight=1.0, center=(1.0, 0.0, 0.0), radius=1.0, c=1.0, d=0.0), np.zeros(3),
                np.array([1e-9, 0.0, 0.0]), None),
               (Sphere(weight=1.0, center=(0.0, 0.0, 0.5), radius=1.0, c=0.3, d=2.0), np.zeros(3),
                np.array([0.0, 0.0, 1e-9]), None)],
    # height fog saturates at exponent HEIGHT_EXPONENT_CAP, but the closed form integrated the
    # saturated density as if it were exp(cap) E(x) all along: 300 units at the cap came out 300x short
    "height": [(Height(weight=1.0, base=0.0, falloff=1.0), np.array([0.0, -1000.0, 0.0]), np.zeros(3), None),
               (Height(weight=1e-300, base=0.0, falloff=1.0), np.array([3.0, -750.0, 0.0]),
                np.array([0.0, -650.0, 1.0]), None),
               (Height(weight=1e-300, base=0.0, falloff=2.0), np.array([3.0, -750.0, 0.0]),
                np.array([0.0, -751.0, 1.0]), None)],
}


def _quadrature_test(kind, far=False):
    def test(case):
        check_quadrature(*case)
    test = given(cases(kind, far=far))(test)
    for case in REGRESSIONS.get(kind, []) if not far else []:
        test = example(case)(test)
    return FUZZ(test)


for _kind in KINDS:
    globals()[f"test_{_kind}_matches_quadrature_at_edges"] = _quadrature_test(_kind)
    if _kind != "constant":
        globals()[f"test_{_kind}_far_from_the_origin"] = _quadrature_test(_kind, far=True)


@FUZZ
@given(st.sampled_from(KINDS).flatmap(lambda k: cases(k)), floats(0.0, 1.0))
def test_additive_and_reversible(case, split):
    term, O, P, _ = case
    M = O + split * (P - O)
    whole = tau_of(term, O, P)
    parts = tau_of(term, O, M) + tau_of(term, M, P)
    back = tau_of(term, P, O)
    if np.all(O == P):
        assert whole == back == 0.0
        return
    _, allowed = reference(term, O, P)
    # M is rounded off the segment by eps |M|: the parts see a segment moved by that much
    assert abs(whole - parts) <= allowed, (term, O, P, whole, parts)
    assert abs(whole - back) <= allowed, (term, O, P, whole, back)


@FUZZ
@given(st.sampled_from(KINDS).flatmap(lambda k: cases(k)), st.tuples(floats(-50, 50), floats(-5, 5), floats(-50, 50)),
       floats(0.0, 3.0), floats(-10.0, 10.0))
def test_wind_shifted_term_is_the_term_on_shifted_points(case, velocity, factor, t):
    term, O, P, _ = case
    term = replace(term, wind=factor)
    design = fogcore.FogDesign(terms=(term,), wind=fogcore.Wind(velocity=velocity))
    shift = factor * design.wind_displacement(t)
    got = design.optical_depth(O[None], P[None], t)[0]
    want = tau_of(term, O - shift, P - shift)
    assert np.isfinite(got)
    if np.all(O == P):
        assert got == want == 0.0
        return
    # the shifted points are rounded (eps |shift|), and the design keeps L, u of the unshifted segment
    _, allowed = reference(term, O - shift, P - shift)
    s = np.linspace(0.0, 1.0, 201)[:, None]
    allowed += 4.0 * EPS * float(np.abs(shift).max()) * float(np.abs(term.density(O + s * (P - O) - shift)).max())
    assert abs(got - want) <= allowed, (term, O, P, shift, got, want)
