"""Property-based GPU checks: the generated GLSL against the numpy closed forms at edge geometry.

hypothesis (derandomized) draws one term of a family and 48 segments at its edges, with the
strategies of tests/core/test_integrals_fuzz.py (rays along the term's direction or an axis,
ends on its centre, line, sphere surface or tile boundary, zero-length and 1e-12 short rays, up
to 1e4 long), and runs them through test_glsl's harness: the library on llvmpipe, float32 points
relative to a frame origin, against FogDesign in float64 at exactly those float32 points. The
``far`` tests put the term and the eye 1e6-1e8 from the world origin and pass the eye as the
frame origin, as the renderer does (the CPU subtracts it in float64 before anything is float32).

Tolerance: test_glsl's (check_against_numpy), per term |tau_gpu - tau| <= TAU_REL[code] |tau| +
TAU_FLOOR, f within 2e-4, the density within 1e-4 relative. Why it holds here as well: float32
rounds each input by 6e-8 relative; the closed forms are the same well-conditioned chains, and
the strategies keep parameters where float32 can represent the problem: c, d within 1e-3..1e3
(the rows hold c / max(c, d) and d / max(c, d), whose float32 rounding moves a peak of width
sqrt(c / d) by that much relative), so the relative error stays some tens of eps as measured
there; the floor absorbs what a 1e-12 ray cannot carry in float32. One addition: a tau that
cancels (a cosine over hundreds of periods, signed control values) is allowed 32 eps32 L max|rho|
more, the float32 rounding of the integrand's own size over the segment (a cosine's sinc(k a.u L / 2)
is off by eps32 for any argument: 1.3e-6 on a 272-unit ray of weight 0.11 whose tau is 4.6e-7).

The height: the GLSL caps its exponent at 80 (float32), numpy at 700, with the same meaning (saturated past the
cap, integrated piecewise across it); the GPU is held to numpy's height term with the cap at the GLSL's
(GLSL_HEIGHT_CAP). Between the two caps tau exceeds 1e34 w L, and exp(-tau) is 0 in float32 for both.

The cosine: its phase is a float32 number of up to k L / 2 radians (thousands here), so its absolute error
grows with it: arg = (k a) . M + phase' carries 3 eps32 (sum |(k a)_i M_i| + pi), and tau = w L cos(arg)
sinc(h) that times |w| L (phase_floors derives it). That is conditioning, not a defect: k a itself is rounded
to float32 (a rotation of the layers by 6e-8 rad), and float32 has nothing finer (the far regression, a ray
across the layers where cos(arg) ~ 0, is 0.3 % off and is the float32 formula to the ulp:
test_cosine_far_gap_is_the_float32_formula). The bound is about 10x what is seen (roundings rarely align).

The sphere: its density on the core's surface is w / (c + d e), e = r^2 - R^2 a difference of two numbers of
size R^2, so float32 (the centre rounded, r^2, R^2) moves it by d 3 eps32 (r^2 + R^2 + 2 r |centre'|) / c
relative: 7e-7 per unit of d R^2 / c (and the centre's part), which the strategies allow up to 1e9
(surface_density_floor).

max|rho| of the cancelled floor is over 65 even samples and the points where a peak projects (peak_fractions):
a line segment 0.07 long (c / d = 0.005) met end-on by a 658-unit ray was 1.2e-4 (6e-5 relative) off, its pieces
cut at float32 distances of 548 along the ray (3e-5 each, at the peak w / c = 6.6): the 32 eps32 L max|rho| of
any float32 position along the ray, once max|rho| is the peak the even samples stepped over.

The polynomial (polynomial_cases: 1, 2 and 3 axes, periodic and boxed, degrees 0-6, half widths 0.03-300, the
core strategy's segments at tile boundaries and box faces plus zero-length ones and long ones, to 2e3 units:
up to 6e4 tiles of one axis; a 2-3 axis periodic term's segments cut back to 56 crossings, below the walk's
bound): its q_k = A_k . x - w_k is a float32 number of size S_k = sum |A_k,i x_i| + |w_k|, off by delta_k = 5 eps32
(S_k + L sum |A_k,i u_i|) anywhere on the segment. That moves tau by |w| (L D_k delta_k + n_k J_k min(delta_k /
|b_k|, L)) at most: D_k bounds dB/dq_k, J_k the jump across a tile boundary (a box face), n_k the boundaries
within delta_k of the segment's q_k, each crossing moved by delta_k / |b_k| along the ray; a 1-axis form, which
integrates from its two ends, 3 |w| max|c| delta / |b| at most; never more than 2 |w| max|c| L
(polynomial_floors). A segment along a tile boundary or a box face (q_k within delta_k of it all along: the
strategies put rays there) is on either side of it in float32, and the GPU is off by the whole jump |w| J_k L
there, which the bound allows (a few per cent of the segments; the others stay within TAU_REL). f is allowed what
the floor's tau error moves exp(-tau) by. It found one defect, now fixed: a tile walk starting half an ulp
below a boundary read its tile one too high (float32 rounds q + 1 up) and walked a piece backwards.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path
from unittest.mock import patch

import numpy as np
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st

import fogcore
from fogcore import bernstein
from fogcore.integrals import projections
from fogcore.shader.glsl import GPU_MAX_TILE_STEPS, FogShader, template
from fogcore.terms import Cosine, Height, Line, Polynomial, Sphere

from test_glsl import check_against_numpy, gpu_eval

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "core"))     # the core tests' strategies
from test_integrals_fuzz import (AXES, UNIT, WEIGHT, _nested, floats, log10_uniform, segments, terms,  # noqa: E402
                                 translated)

# no shrinking: every step would compile and run again; the message names the worst segment anyway
GPU_FUZZ = settings(max_examples=4, deadline=None, derandomize=True, database=None,
                    phases=[Phase.explicit, Phase.generate],
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                           HealthCheck.filter_too_much])
# Every family with a closed form; the polynomial by its own strategy (polynomial_cases, below: its segments stay
# within GPU_MAX_TILE_STEPS, past which the GPU takes the tile mean by design). The constant is summed on the CPU.
NEAR_KINDS = ["point", "sphere", "gaussian", "height", "line", "cosine"]
FAR_KINDS = ["point", "gaussian", "height", "line", "sphere", "cosine"]
SANE = {"c": (1e-3, 1e3), "d": (1e-3, 1e3), "falloff": (0.0, 2.0), "sigma": (0.05, 1e3), "radius": (0.05, 1e3),
        "wavelength": (0.5, 1e3), "half_width": (0.3, 1e3), "length": (0.05, 1e3)}


def representable(term) -> bool:
    """Whether the term's numbers stay where float32 represents its problem (module docstring)."""
    for name, (lo, hi) in SANE.items():
        value = getattr(term, name, None)
        values = value if isinstance(value, tuple) else (value,)
        if any(v is not None and not (lo <= v <= hi) for v in values) and not (name == "d" and value == 0.0):
            return False
    return True


@st.composite
def gpu_cases(draw, kind, far=False):
    term = draw(terms(kind, axis_aligned=far).filter(representable))
    pairs = [draw(segments(term)) for _ in range(48)]
    O = np.array([o for o, _ in pairs])
    P = np.array([p for _, p in pairs])
    return _case(draw, term, O, P, far)


def _case(draw, term, O, P, far):
    """(design, O, P, eye) for ``term``'s segments: those under 2e3 long (below max_distance, away from
    f's jump there), and with ``far`` the term and the eye moved 1e6 to 1e8 from the origin."""
    keep = np.linalg.norm(P - O, axis=1) < 2e3
    O, P = O[keep], P[keep]
    eye = np.zeros(3)
    if far:
        T = np.asarray(draw(st.sampled_from([(1.0, 0.0, 0.0), (0.0, 0.6, 0.8), (-0.48, 0.6, 0.64)]))) \
            * draw(log10_uniform(6, 8))
        term, eye = translated(term, T), T
    return fogcore.FogDesign(terms=(term,), max_distance=1e4), O, P, eye


#: Most tile crossings (all axes) a drawn segment of a 2-3 axis periodic polynomial keeps: below the GPU's
#: walk bound, with room for the crossings float32 may add at a boundary, so the walk is exact on both sides.
WALK_CROSSINGS = GPU_MAX_TILE_STEPS - 8


@st.composite
def polynomial_terms(draw, k, tiling, axis_aligned=False):
    """A polynomial of k axes: degrees 0-6 (0-3 for 3 axes), control values in [-1, 1], half widths 0.03-300."""
    degrees = draw(st.lists(st.integers(0, 6 if k < 3 else 3), min_size=k, max_size=k))
    shape = tuple(d + 1 for d in degrees)
    control = np.array(draw(st.lists(floats(-1.0, 1.0), min_size=int(np.prod(shape)), max_size=int(np.prod(shape)))))
    half = tuple(draw(log10_uniform(-1.5, 2.5)) for _ in range(k))
    return Polynomial(weight=draw(WEIGHT), axes=tuple(draw(st.sampled_from(AXES) if axis_aligned else UNIT)
                                                      for _ in range(k)),
                      half_width=half, offset=tuple(draw(floats(-3.0, 3.0)) * c for c in half),
                      control=_nested(control.reshape(shape)), tiling=tiling)


def tile_crossings(term, O, P):
    """Tile boundaries (all axes) crossed from O to P, in float64."""
    axes, half = np.atleast_2d(term.axes), np.asarray(term.half_width)
    tile = [np.floor(0.5 * ((X @ axes.T - np.asarray(term.offset)) / half + 1.0)) for X in (O, P)]
    return np.abs(tile[1] - tile[0]).sum(axis=1)


@st.composite
def polynomial_segments(draw, term):
    """test_integrals_fuzz's segments at the term's edges (tile boundaries or box faces, along and across
    its axes, any axis), some made zero-length and some long (to 2e3: across thousands of tiles of one axis)."""
    O, P = draw(segments(term))
    how = draw(st.sampled_from(["as drawn", "as drawn", "zero", "long"]))
    if how == "zero":
        P = O.copy()
    elif how == "long" and np.any(P != O):
        P = O + (P - O) / np.linalg.norm(P - O) * draw(log10_uniform(1.5, 3.3))
    return O, P


@st.composite
def polynomial_cases(draw, k, tiling, far=False):
    """(design, O, P, eye) as gpu_cases, for one polynomial of k axes; a 2-3 axis periodic one's segments are
    cut back (from O) to WALK_CROSSINGS crossings."""
    term = draw(polynomial_terms(k, tiling, axis_aligned=far))
    pairs = [draw(polynomial_segments(term)) for _ in range(48)]
    O = np.array([o for o, _ in pairs])
    P = np.array([p for _, p in pairs])
    if k > 1 and tiling == "periodic":
        for _ in range(60):
            over = tile_crossings(term, O, P) > WALK_CROSSINGS
            if not over.any():
                break
            P[over] = O[over] + 0.5 * (P[over] - O[over])
    return _case(draw, term, O, P, far)


EPS32 = float(np.finfo(np.float32).eps)

#: The GLSL's height exponent cap (height.glsl: 80, where float32 has room for w L; numpy's is 700). The GPU
#: is held to numpy's height term with this cap: the same piecewise meaning, saturated past the cap.
GLSL_HEIGHT_CAP = float(re.search(r"const float FOG_MAX_EXPONENT = ([0-9.]+);", template("height.glsl")).group(1))

#: Cases that failed before their fix ((kind, far) -> [(term, O, P, eye)], O and P relative to the eye); each
#: runs as an @example.
REGRESSIONS = {
    # a height segment crossing the cap was integrated as exp(80) E(x) over all of it: from 1000 below the base
    # up to it, 920 units are saturated (tau = w e^80 (920 + 1 - e^-80)) and it came out 920x short; below: crossing
    # the cap 3e-4 from one end, slanted, wholly past it, zero length there
    ("height", False): [
        (Height(weight=1.0, base=0.0, falloff=1.0), [[0.0, -1000.0, 0.0]], [[0.0, 0.0, 0.0]], None),
        (Height(weight=0.5, base=2.0, falloff=2.0), [[0.0, -38.0, 0.0], [1.0, -60.0, 2.0], [3.0, -45.0, 0.0]],
         [[0.5, -37.9997, 0.25], [0.0, -70.0, 0.0], [3.0, -45.0, 0.0]], None)],
    # the point form's atan (llvmpipe's, 2.1e-5 relative off at small arguments) at z ~ 0.03: 2.0e-5 off
    ("line", False): [
        (Line(weight=-1.0, point=(-0.49972295151100443, -2.9289846950999094, -0.01511452338112207),
              direction=(0.9977121154347467, 0.0, -0.06760572989564342), length=1.0, c=1.7281166770935277,
              d=0.0017789800455571749),
         [[1.7520615548544989, -3.019486007304407, -0.3361586752417687]],
         [[2.802061554854499, -3.019486007304407, -0.3361586752417687]], None),
        # a segment 0.07 long (peak width 0.07) met end-on by a 658-unit ray: 1.2e-4 off a tau of 1.99 (quadrature
        # agrees with numpy to 1e-8), within 32 eps32 L max|rho| of its peak w / c, which the 65 even samples missed
        (Line(weight=-1.135010815672315, point=(0.89563367465216, 0.6866862320892784, -2.9435423643509058),
              direction=(0.48827733484235725, 0.3615955187871918, 0.794250543010369), length=0.06917120323819169,
              c=0.17075170623172048, d=31.793630840800862),
         [[-266.6661376953125, -197.4571533203125, -438.16973876953125]],
         [[54.74618911743164, 40.5659065246582, 84.65182495117188]], None)],
    # the first, 1e7 out (drawn only in a full run of tests/render: hypothesis mixes the literals of the loaded
    # modules into its draws, so derandomized examples depend on what was imported before)
    ("line", True): [
        (Line(weight=-0.0995942225501652, point=(9999995.040867513, -0.939761312239872, -1.0542129983945916),
              direction=(0.13285041525387323, 0.0, 0.9911360992148724), c=1.0000014110861022, d=0.003672462746493111),
         [[-4.95913249, -0.939761312, -4.46147931]], [[-4.95913249, -0.939761312, 0.270835013]], (1e7, 0.0, 0.0))],
    # the same atan in the sphere's exterior pieces, 2.6e6 out: 2.0e-5 off
    ("sphere", True): [
        (Sphere(weight=2.106282976654226, center=(2628294.2703791023, 3.986373154023097, 1.5781013374489525),
                radius=0.7154230907710794, c=1.000000137244776, d=0.009451680591019638),
         [[-6.103515625e-05, 3.2709500632520174, 1.8573878802561032]],
         [[-6.103515625e-05, 3.2709500632520174, 1.52405454692277]], (2628294.2704401375, 0.0, 0.0))],
    # a density on the core's surface with d / c = 608: the float32 centre (3.0747561, rounded by 1.2e-7) moves
    # e = r^2 - R^2 by 2.4e-7 there, 1.5e-4 of the density (1.1e-4 seen, against K_REL = 1e-4)
    ("sphere", False): [
        (Sphere(weight=1.0, center=(2.157092332779275, 3.0747560546264, -5.960464477539063e-08), radius=1.0, c=1.0,
                d=608.1263409084776),
         [[2.15709233, 4.07475605, -5.96046448e-08]], [[2.15709233, 4.07475605, 4.69891181e-06]], None)],
    # a ray across the layers (a . u = 0) where cos(arg) ~ -0.008: the float32 phase (k a rounded, the dot of
    # components of 328 rad cancelling) is 2.3e-5 rad off, 0.3 % of this tau; phase_floors allows 2.3e-4
    ("cosine", True): [
        (Cosine(weight=-0.0020928830526796127, direction=(-0.37554827072767566, 0.9268028357495743, 0.0),
                wavelength=1.5565322178970264, phase=-13.237819465401072),
         [[0.0, 0.0, 0.0]], [[-432.7795420447615, -175.36589482894257, 0.0]], (0.0, 6e7, 8e7))],
    # a 2-axis tile walk starting 6e-8 below a q_y boundary (q0.y = 0.99999994, q0.y + 1 rounds up to 2.0 in
    # float32, so the tile index is one too high) at slope -3.7e-9: the first crossing came out at s = -16, and the
    # walk integrated a piece from 0 back to -16: -5.96 for -0.433 (numpy; quadrature agrees to 4e-9)
    ("polynomial 2 periodic", False): [
        (Polynomial(weight=-1.0, axes=((-0.7936623326604365, 0.3994589643926479, 0.4588383565945067),
                                       (0.02517180318752618, -0.9996831399620024, 1.0398862706960537e-69)),
                    half_width=(1.0, 0.5707479355362334), offset=(-1.9950556809164954, -8.691537790508917e-221),
                    control=((0.8899485595913617,), (0.0001,), (-0.45588414202303296,), (9.464958330076461e-54,))),
         [[1.114018201828003, -0.5428780913352966, 0.0]], [[0.014366754330694675, -0.5705670714378357, 0.0]], None)],
    # the density at a phase of 1198 rad, 3.6e-5 off (float32 spacing there: 1.2e-4 rad)
    ("cosine", False): [
        (Cosine(weight=1.0, direction=(0.0, -1.0, 0.0), wavelength=1.0, phase=9.0),
         [[0.0, 0.0, 0.0]], [[0.0, 191.16497803, 0.0]], None)],
}


def peak_fractions(term, o, p):
    """Fractions along each segment (N, m) where a point, sphere or gaussian's centre or a line's nearest point and
    ends project: where the density peaks, which 65 even samples miss when it is narrow."""
    d = p - o
    L2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)

    def onto(x):
        return np.clip(np.einsum("ij,ij->i", x - o, d) / L2, 0.0, 1.0)
    if hasattr(term, "center"):
        return onto(np.broadcast_to(term.center, o.shape))[:, None]
    if term.type != "line":
        return np.zeros((len(o), 0))
    v, point = np.asarray(term.direction, dtype=np.float64), np.asarray(term.point, dtype=np.float64)
    ends = [point] + ([point + term.length * v] if term.length is not None else [])
    w = o - point
    a = d @ v                                             # nearest point of the infinite line, per unit of d
    den = L2 - a * a
    safe = np.where(den > 1e-12 * L2, den, 1.0)
    nearest = np.where(den > 1e-12 * L2, (a * (w @ v) - np.einsum("ij,ij->i", w, d)) / safe, 0.0)
    return np.stack([onto(np.broadcast_to(e, o.shape)) for e in ends] + [np.clip(nearest, 0.0, 1.0)], axis=1)


def cancelled_floor(design):
    """32 eps32 L max|rho| per segment (module docstring): what float32 can carry in a cancelled tau; max|rho| over
    65 even samples and the peaks (peak_fractions)."""
    term = design.terms[0]

    def floor(o, p):
        s = np.concatenate([np.broadcast_to(np.linspace(0.0, 1.0, 65), (len(o), 65)), peak_fractions(term, o, p)],
                           axis=1)
        x = o[:, None, :] + s[:, :, None] * (p - o)[:, None, :]
        rho = np.abs(term.density(x.reshape(-1, 3))).reshape(len(o), -1).max(axis=1)
        return 32.0 * EPS32 * np.linalg.norm(p - o, axis=1) * rho
    return floor


EPS64 = float(np.finfo(np.float64).eps)


def phase_floors(term, eye):
    """(floor(o, p), density_floor(p)) of a cosine (module docstring, "The cosine"), from world points.

    The GLSL forms arg = (k a) . M + phase' and h = (k a) . (P - O) / 2 in float32 from the eye-relative M, P - O:
    rounding k a, M, the products and the sums moves them by at most 3 eps32 S (S = sum |(k a)_i M_i| + pi for
    arg, sum |(k a)_i (P - O)_i| / 2 for h; cos and sin add eps32). tau = w L cos(arg) sinc(h) moves by
    |w| L ((|sinc(h)| + d_sinc) d_arg + d_sinc + 4 eps32), d_sinc = (|sinc'(h)| + d_h / 6) d_h, the density
    w cos(arg_x) by |w| (3 eps32 (S_x + pi) + eps32). numpy's own world phase carries k eps64 |eye| (4x, as
    test_integrals_fuzz allows it).
    """
    A = (2.0 * np.pi / term.wavelength) * np.asarray(term.direction, dtype=np.float64)
    w = abs(term.weight)
    world = 4.0 * w * float(np.abs(A).sum()) * EPS64 * float(np.abs(eye).max())

    def floor(o, p):
        o, p = o - eye, p - eye
        L = np.linalg.norm(p - o, axis=1)
        d_arg = 3.0 * EPS32 * (np.abs(0.5 * (o + p) * A).sum(axis=1) + np.pi)
        d_h = 3.0 * EPS32 * np.abs(0.5 * (p - o) * A).sum(axis=1)
        h = 0.5 * (p - o) @ A
        safe = np.where(h == 0.0, 1.0, h)
        sinc = np.where(h == 0.0, 1.0, np.sin(safe) / safe)
        slope = np.where(h == 0.0, 0.0, (np.cos(h) - sinc) / safe)                       # sinc'(h)
        d_sinc = (np.abs(slope) + d_h / 6.0) * d_h
        return w * L * ((np.abs(sinc) + d_sinc) * d_arg + d_sinc + 4.0 * EPS32) + world * L

    def density_floor(p):
        return w * (3.0 * EPS32 * (np.abs((p - eye) * A).sum(axis=1) + np.pi) + EPS32) + world
    return floor, density_floor


def surface_density_floor(term, eye):
    """density_floor(p) of a sphere (module docstring, "The sphere"), from world points.

    e = |x - centre|^2 - R^2 from float32 x - centre' (centre' the eye-relative centre, rounded) and R^2 moves by
    at most 3 eps32 (r^2 + R^2 + 2 r |centre'|), and rho = w / (c + d max(e, 0)) by |w| d de / (c + d max(e, 0))^2.
    """
    centre = np.asarray(term.center, dtype=np.float64)
    local = float(np.linalg.norm(centre - eye))
    radius2 = term.radius ** 2

    def density_floor(p):
        r2 = np.einsum("ij,ij->i", p - centre, p - centre)
        de = 3.0 * EPS32 * (r2 + radius2 + 2.0 * np.sqrt(r2) * local)
        return abs(term.weight) * term.d * de / (term.c + term.d * np.maximum(r2 - radius2, 0.0)) ** 2
    return density_floor


def polynomial_floors(design, eye):
    """(floor(o, p), density_floor(p)) of a polynomial (module docstring, "The polynomial"), from world points.

    The GLSL forms q_k = A_k . x - w_k from the float32 rows (A_k = a_k / C_k, w_k = offset'_k / C_k reduced mod 2
    when tiled) and the eye-relative x, then q_k(s) = q0_k + s b_k along the segment: each moves by at most
    delta_k = 5 eps32 (S_k(o) + L sum |A_k,i u_i|), S_k(x) = sum |A_k,i x_i| + |w_k| (the dot's products and sums,
    the row's own rounding, b_k's times s), plus numpy's world points (4 eps64 |eye| sum |A_k|). A q off by
    delta moves tau by at most |w| (L D_k delta + n_k J_k min(delta / |b_k|, L)): D_k = n / 2 max |diff c| bounds
    dB/dq_k, J_k the jump at a tile boundary (max |c_first - c_last| of the faces; a box face: max |c| there),
    n_k the boundaries within delta of the q_k the segment covers (a crossing moves by delta / |b_k|). One axis,
    whose form integrates from its two ends: also at most 3 |w| max|c| delta / |b|. Never more than 2 |w| max|c| L.
    Horner in the power basis: 4 (degree + 2) eps32 sum |a| per unit length (bernstein's docstring). The
    density: |w| (D_k delta_k(p) + J_k where q_k(p) is within delta_k(p) of a boundary) + the same Horner term.
    """
    term = design.terms[0]
    c = term.control_array
    k = c.ndim
    periodic = term.tiling == "periodic"
    rows = FogShader.from_design(design).uniforms(design, 0.0, None, eye)["fog_poly"][:k].astype(np.float64)
    A, offset = rows[:, :3], rows[:, 3]
    w = abs(term.weight)
    cmax = float(np.abs(c).max())
    D = np.array([0.5 * (n - 1) * np.abs(np.diff(c, axis=j)).max() if n > 1 else 0.0 for j, n in enumerate(c.shape)])
    faces = [(np.take(c, 0, axis=j), np.take(c, -1, axis=j)) for j in range(k)]
    J = np.array([np.abs(lo - hi).max() if periodic else max(np.abs(lo).max(), np.abs(hi).max()) for lo, hi in faces])
    horner = 4.0 * (sum(c.shape) - k + 2) * EPS32 * float(np.abs(bernstein.to_power(c)).sum())
    world = 4.0 * EPS64 * float(np.abs(eye).max()) * np.abs(A).sum(axis=1)

    def q(x):
        return x @ A.T - offset

    def size(x):
        return np.abs(x) @ np.abs(A).T + np.abs(offset)

    def boundaries(lo, hi):
        """Tile boundaries (odd q) or box faces (q = +-1) in [lo, hi]."""
        if periodic:
            return np.maximum(np.floor((hi - 1.0) / 2.0) - np.ceil((lo - 1.0) / 2.0) + 1.0, 0.0)
        return ((lo <= -1.0) & (-1.0 <= hi)).astype(float) + ((lo <= 1.0) & (1.0 <= hi)).astype(float)

    def floor(o, p):
        o, p = o - eye, p - eye
        L = np.linalg.norm(p - o, axis=1)
        u = (p - o) / np.where(L > 0.0, L, 1.0)[:, None]
        b = np.abs(u @ A.T)
        delta = 5.0 * EPS32 * (size(o) + L[:, None] * (np.abs(u) @ np.abs(A).T)) + world
        q0, q1 = q(o), q(p)
        n = boundaries(np.minimum(q0, q1) - delta, np.maximum(q0, q1) + delta)
        grazing = delta >= b * L[:, None]                      # delta / b >= L (b = 0 included)
        per_b = delta / np.where(grazing, 1.0, b)
        shift = L[:, None] * D * delta + n * J * np.where(grazing, L[:, None], per_b)
        if k == 1:
            shift = np.minimum(shift, np.where(grazing, np.inf, 3.0 * cmax * per_b))
        shift = np.minimum(shift, 2.0 * cmax * L[:, None])
        return w * (shift.sum(axis=1) + horner * L)

    def density_floor(p):
        p = p - eye
        delta = 5.0 * EPS32 * size(p) + world
        x = q(p)
        edge = np.abs(x - (2.0 * np.round((x - 1.0) / 2.0) + 1.0)) if periodic else np.abs(np.abs(x) - 1.0)
        return w * ((D * delta + J * (edge <= delta)).sum(axis=1) + horner)
    return floor, density_floor


def floors(design, eye):
    """check_against_numpy's floor and density_floor for the design's one term, from world points."""
    cancelled = cancelled_floor(design)
    term = design.terms[0]
    if term.type == "sphere":
        return cancelled, surface_density_floor(term, eye)
    if term.type == "polynomial":
        tiles, density = polynomial_floors(design, eye)
        return (lambda o, p: cancelled(o, p) + tiles(o, p)), density
    if term.type != "cosine":
        return cancelled, None
    phase, density = phase_floors(term, eye)
    return (lambda o, p: cancelled(o, p) + phase(o, p)), density


def _gpu_test(kind, far=False, cases=None):
    @GPU_FUZZ
    @given(case=cases if cases is not None else gpu_cases(kind, far=far))
    def test(ctx, case):
        design, O, P, eye = case
        floor, density_floor = floors(design, eye)
        with patch.object(projections, "HEIGHT_EXPONENT_CAP", GLSL_HEIGHT_CAP):
            check_against_numpy(ctx, design, O, P, origin=eye if far else None, floor=floor,
                                density_floor=density_floor)
    for term, O, P, eye in REGRESSIONS.get((kind, far), []):
        design = fogcore.FogDesign(terms=(term,), max_distance=1e4)
        test = example(case=(design, np.array(O), np.array(P), np.array(eye if far else (0.0, 0.0, 0.0))))(test)
    return test


for _kind in NEAR_KINDS:
    globals()[f"test_gpu_{_kind}_matches_numpy_at_edges"] = _gpu_test(_kind)
for _kind in FAR_KINDS:
    globals()[f"test_gpu_{_kind}_far_eye_relative"] = _gpu_test(_kind, far=True)
for _axes in (1, 2, 3):
    for _tiling in ("periodic", "none"):
        for _far in (False, True):
            _where = "far_eye_relative" if _far else "matches_numpy_at_edges"
            globals()[f"test_gpu_polynomial_{_axes}_axis_{_tiling}_{_where}"] = \
                _gpu_test(f"polynomial {_axes} {_tiling}", _far, polynomial_cases(_axes, _tiling, far=_far))


def test_cosine_far_gap_is_the_float32_formula(ctx):
    """The 0.3 % of the far cosine regression is float32 rounding, not a defect: the mid-point form of cosine.glsl
    evaluated in numpy float32 (each operation rounded, the uniforms as the GPU got them) gives llvmpipe's tau to the
    ulp, and the gap to float64 is 100x that. (Its phase: k a, rounded, moves each of two cancelling 328 rad
    products by 1e-5 rad: 1.7e-5 of the 2.3e-5 rad; the dot's own roundings the rest.)"""
    term, O, P, eye = REGRESSIONS[("cosine", True)][0]
    design = fogcore.FogDesign(terms=(term,), max_distance=1e4)
    got = gpu_eval(ctx, design, O, P, origin=eye)
    rows = FogShader.from_design(design).uniforms(design, 0.0, None, eye)["fog_cosine"]
    A, w = rows[0], rows[1][0]
    o, p = np.float32(got["o32"][0]), np.float32(got["p32"][0])
    f32 = np.float32

    def dot(v):
        return (A[0] * v[0] + A[1] * v[1]) + A[2] * v[2]
    arg = dot(f32(0.5) * (o + p)) + A[3]
    h = f32(0.5) * dot(p - o)
    sinc = f32(1.0) - h * h * f32(1.0 / 6.0) * (f32(1.0) - h * h * f32(0.05)) if abs(h) < 1e-2 else np.sin(h) / h
    tau32 = w * f32(np.linalg.norm(p - o)) * f32(np.cos(arg)) * sinc
    tau64 = design.optical_depth(eye + got["o32"], eye + got["p32"])[0]
    ulp = float(np.spacing(tau32))
    assert abs(got["tau"][0] - tau32) <= 4 * ulp
    assert abs(got["tau"][0] - tau64) > 100 * 4 * ulp
