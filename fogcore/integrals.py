"""Density and exact optical depth of every term type, vectorised over points / segments.

Two tables keyed by the term's ``type`` string:

* ``DENSITY[type](term, points)``: ``points`` (N, 3) float64 -> (N,) extinction
  (optical depth per unit length), weight included;
* ``OPTICAL_DEPTH[type](term, origins, ends)``: (N, 3), (N, 3) -> (N,) the line
  integral of the density along each straight segment, by arc length, weight
  included; a zero-length segment gives exactly 0.

Neither applies the term's wind nor looks at ``enabled``: the caller shifts
the points by ``-term.wind * D(t)`` and sums only enabled terms.

Every family is integrated in closed form (see the format's "Closed forms"
section). The one exception is the 2- and 3-axis polynomial: its segment is cut
where it crosses a tile boundary of any axis and each piece, on which the
density is a polynomial in arc length, is integrated by Gauss-Legendre with
enough nodes to be exact. The number of crossings per segment is bounded by
:data:`MAX_TILE_CROSSINGS`; beyond it a :class:`ValueError` is raised (never a
silent truncation). The 1-axis polynomial counts whole periods instead and has
no bound.

Notation used below: a segment is ``O + s u``, ``s in [0, L]``, ``u`` unit.
For a centre ``m``, ``q = O - m``, ``g(s) = q.u + s`` is the signed distance
along the ray from the closest approach and ``h2 = |q - (q.u) u|^2`` the squared
distance of the closest approach. Everything is computed relative to the
term's own centre / origin, which keeps coordinates of 1e5 accurate.

Evaluation layout (speed only; every result is a row-wise function of its own
segment, so it does not depend on how rows are grouped): segments are handled
in blocks of :data:`_BLOCK` rows that stay in the CPU cache, as coordinate
rows (``O[0]`` is the x of every origin, contiguous). A term's optical depth
is a *kernel* ``kernel(seg) -> tau`` made once per term (constants prepared)
and applied to one block ``seg`` (:class:`_Segments`); a design builds L, u
and ``live`` once per block and shares them between its terms
(:func:`design_optical_depth`, :func:`block_optical_depth`); a wind shift
only moves O and P (:meth:`_Segments.shifted`). Rows that are exactly zero
(an axis-aligned direction, a centre coordinate 0) are skipped, not computed.

Requires scipy (``scipy.special.erfc/erfcx``, gaussian term only).
"""
from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np
from scipy import special

from . import bernstein

__all__ = ["DENSITY", "OPTICAL_DEPTH", "MAX_TILE_CROSSINGS"]

#: Most tile boundaries one segment may cross for one 2- or 3-axis periodic
#: polynomial term (all axes together). More raises ValueError.
MAX_TILE_CROSSINGS = 4096

# Gauss-Legendre evaluations per batch in the polynomial's general tile walk (memory bound).
_POLY_BATCH_POINTS = 1 << 16

#: Segments per block (rows kept in cache while every term is integrated).
_BLOCK = 16384


# --------------------------------------------------------------------------- helpers


def _vec(v) -> np.ndarray:
    return np.asarray(v, dtype=np.float64)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (N, 3) arrays (either may be a single (3,) vector)."""
    return np.einsum("...i,...i->...", a, b)


# Coordinate rows: a list of 3 arrays (N,), or None for a row known to be exactly 0.
# Rows may be views of a block's arrays: never modified in place.

def _rdot(a, b, n: int) -> np.ndarray:
    """``sum_j a[j] * b[j]`` over rows (None rows are zeros)."""
    out = None
    for x, y in zip(a, b):
        if x is None or y is None:
            continue
        if out is None:
            out = x * y
        else:
            out += x * y
    return np.zeros(n) if out is None else out


def _cdot(a, v, n: int) -> np.ndarray:
    """``sum_j a[j] * v[j]`` with a constant vector v (zero components skipped, exactly)."""
    out = None
    for x, vj in zip(a, v):
        if x is None or vj == 0.0:
            continue
        if out is None:
            out = x * vj
        elif vj == 1.0:
            out += x
        else:
            out += x * vj
    return np.zeros(n) if out is None else out


def _minus(a, c):
    """Rows ``a - c`` for a constant vector c (a zero component keeps the row itself)."""
    return [x if cj == 0.0 else x - cj for x, cj in zip(a, c)]


def _unit_axis(v) -> int:
    """j if v is +-e_j (then ``x - (x.v) v`` has row j exactly 0, see :func:`_reject`), else -1."""
    nz = np.flatnonzero(v)
    return int(nz[0]) if nz.size == 1 and abs(v[nz[0]]) == 1.0 else -1


def _reject(a, t, v, axis: int):
    """Rows ``a - t v`` (t = a . v from :func:`_cdot`); row ``axis`` of a unit-axis v is exactly 0."""
    return [None if j == axis else (x if v[j] == 0.0 else x - t * v[j]) for j, x in enumerate(a)]


def _perp(a, g, u):
    """Rows ``a - g u`` (u rows all present)."""
    return [x - g * uj if x is not None else -(g * uj) for x, uj in zip(a, u)]


def _cross_const(a, v):
    """Rows of ``a x v`` for a constant vector v (a zero row where both products vanish)."""
    out = []
    for i, j in ((1, 2), (2, 0), (0, 1)):
        # component = a_i v_j - a_j v_i
        parts = [(v[j], a[i]), (-v[i], a[j])]
        row = None
        for coef, x in parts:
            if coef == 0.0 or x is None:
                continue
            if row is None:
                row = x * coef
            else:
                row += x * coef
        out.append(row)
    return out


class _Segments:
    """A block of N segments as coordinate rows.

    ``O``, ``P``, ``u``: (3, N) origins, ends and unit directions (``O[0]`` the
    x row); ``L`` (N,) lengths; ``live`` (N,) L > 0. Zero-length segments get
    the direction (1, 0, 0) so that every formula stays finite; their results
    are forced to exactly 0 by :meth:`finish`.
    """

    __slots__ = ("O", "P", "u", "L", "live", "all_live", "n")

    def __init__(self, O, P, u, L, live, all_live):
        self.O, self.P, self.u, self.L, self.live, self.all_live = O, P, u, L, live, all_live
        self.n = L.shape[0]

    @classmethod
    def from_rows(cls, origins: np.ndarray, ends: np.ndarray) -> "_Segments":
        """From (N, 3) float64 origins and ends (already checked)."""
        O = np.ascontiguousarray(origins.T)
        P = np.ascontiguousarray(ends.T)
        delta = P - O
        L = np.sqrt(delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2])
        live = L > 0
        all_live = bool(live.all())
        if all_live:
            u = delta / L
        else:
            u = delta / np.where(live, L, 1.0)
            u[:, ~live] = np.array([[1.0], [0.0], [0.0]])
        return cls(O, P, u, L, live, all_live)

    def shifted(self, shift: np.ndarray) -> "_Segments":
        """The same segments moved by ``-shift`` (L, u and live shared)."""
        s = shift[:, None]
        return _Segments(self.O - s, self.P - s, self.u, self.L, self.live, self.all_live)

    def __len__(self) -> int:
        return self.n

    def relative(self, centre):
        """Rows of ``(O - centre, P - centre)``."""
        centre = _vec(centre)
        return _minus(self.O, centre), _minus(self.P, centre)

    def finish(self, weight: float, tau: np.ndarray) -> np.ndarray:
        if self.all_live:
            return float(weight) * tau
        return np.where(self.live, float(weight) * tau, 0.0)


def _g_at(g0, g1, length, s):
    """``g(s)`` from the nearer end of the segment: ``g0 + s`` or ``g1 - (L - s)``.

    Stepping from the nearer end keeps a point near P as accurate as P itself
    on a long segment (no ``O + L u`` round-off).
    """
    return np.where(s <= 0.5 * length, g0 + s, g1 - (length - s))


def _check_segments(origins, ends):
    O = np.atleast_2d(_vec(origins))
    P = np.atleast_2d(_vec(ends))
    if O.shape != P.shape or O.shape[-1] != 3 or O.ndim != 2:
        raise ValueError(f"origins {O.shape} and ends {P.shape} must both be (N, 3)")
    return O, P


def _run_blocks(kernel, O: np.ndarray, P: np.ndarray) -> np.ndarray:
    n = O.shape[0]
    if n <= _BLOCK:
        return kernel(_Segments.from_rows(O, P))
    out = np.empty(n)
    for lo in range(0, n, _BLOCK):
        hi = min(lo + _BLOCK, n)
        out[lo:hi] = kernel(_Segments.from_rows(O[lo:hi], P[lo:hi]))
    return out


# --------------------------------------------------------------------------- design-level evaluation


def kernels(pairs):
    """``[(kernel, shift or None)]`` of ``(term, shift)`` pairs: the per-block work of a design.

    A zero shift becomes None (the block's own segments are used, unshifted).
    """
    out = []
    for term, shift in pairs:
        shift = _vec(shift).reshape(3)
        out.append((_KERNELS[term.type](term), shift if np.any(shift) else None))
    return out


def block_optical_depth(prepared, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Sum of the prepared terms' optical depths over one block of (n, 3) segments.

    L, u and live are computed once and shared by every term; a term with a
    shift sees the segments moved by ``-shift``.
    """
    seg = _Segments.from_rows(origins, ends)
    total = np.zeros(seg.n)
    for kernel, shift in prepared:
        total += kernel(seg if shift is None else seg.shifted(shift))
    return total


def design_optical_depth(pairs, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """``sum over (term, shift) of term.optical_depth(origins - shift, ends - shift)``, by blocks."""
    prepared = kernels(pairs)
    n = origins.shape[0]
    out = np.empty(n)
    for lo in range(0, n, _BLOCK):
        hi = min(lo + _BLOCK, n)
        out[lo:hi] = block_optical_depth(prepared, origins[lo:hi], ends[lo:hi])
    return out


def design_density(pairs, points: np.ndarray) -> np.ndarray:
    """``sum over (term, shift) of term.density(points - shift)``, by blocks of :data:`_BLOCK` points."""
    pairs = [(term, None if not np.any(shift) else _vec(shift)) for term, shift in pairs]
    n = points.shape[0]
    out = np.empty(n)
    for lo in range(0, n, _BLOCK):
        x = points[lo:lo + _BLOCK]
        total = np.zeros(x.shape[0])
        for term, shift in pairs:
            total += term.density(x if shift is None else x - shift)
        out[lo:lo + _BLOCK] = total
    return out


# --------------------------------------------------------------------------- 1 / (c + d e(s))


def _artanh_branch(dl, dn, ea, eb, ga, gb, c, d, r2):
    r = np.sqrt(-r2)
    w = r * dl / dn
    # 1 - w without cancellation: den - r delta = (c + d e_near)(|g_far| + r/d)/(|g_near| + r/d)
    right = gb > 0.0                               # the piece lies on the side s > s*
    e_near = np.where(right, ea, eb)
    g_near = np.where(right, ga, -gb)
    g_far = np.where(right, gb, -ga)
    k = r / d
    one_minus_w = (c + d * e_near) * (g_far + k) / ((g_near + k) * dn)
    art = np.where(w < 0.5, np.arctanh(np.minimum(w, 0.5)), 0.5 * (np.log1p(w) - np.log(one_minus_w)))
    return art / r


def _inverse_quadratic(delta, ea, eb, ga, gb, c, d, r2):
    """``integral over a piece [sa, sb] of ds / (c + d e(s))``, e a convex quadratic in s.

    The shared "atan point form" of point, line, finite line ends and the
    sphere's exterior. Write ``e(s) = e_min + alpha (s - s*)^2``; the caller
    passes for each piece its length ``delta = sb - sa`` (>= 0), ``ea = e(sa)``,
    ``eb = e(sb)`` (>= 0), ``ga = e'(sa) / 2``, ``gb = e'(sb) / 2`` and
    ``r2 = d alpha (c + d e_min)``, whose sign selects the branch:

    * ``r2 > 0``: ``atan2(r delta, den) / r``, r = sqrt(r2);
    * ``r2 < 0`` (sphere, A^2 < 0; the piece then lies on one side of s*):
      ``artanh(r delta / den) / r`` (log form near 1);
    * ``r2 = 0`` (d = 0, or a ray along a line): ``delta / den``.

    ``den = c + d (e_min + alpha (sa - s*)(sb - s*))`` is formed from the end on
    the far side of s* (``c + d (ea + ga delta)`` or ``c + d (eb - gb delta)``),
    a sum of non-negative terms unless the piece straddles s*, where the
    atan2 form is well conditioned anyway. All branches tend to ``delta / den``
    as r2 -> 0, so the transition is smooth, and a zero-length piece gives 0.

    All arguments are (N,) arrays. A branch taken by every row (or most) is
    computed on whole arrays, a rare one on its rows only.
    """
    den = np.where(gb <= 0.0, c + d * (eb - gb * delta), c + d * (ea + ga * delta))
    out = delta / den                                  # r2 == 0, and the limit of both others
    n = out.shape[0]
    pos = r2 > 0.0
    npos = np.count_nonzero(pos)
    if 4 * npos >= n:                                  # most rows: whole arrays
        with np.errstate(invalid="ignore"):            # r = inf (|x| ~ 1e154) on an empty piece; r2 < 0 rows
            r = np.sqrt(r2)
            at = np.arctan2(r * delta, den)
            at /= r
        at = np.where(delta > 0.0, at, 0.0)
        if npos == n:
            return at
        out = np.where(pos, at, out)
    elif npos:
        r = np.sqrt(r2[pos])
        dl = delta[pos]
        with np.errstate(invalid="ignore"):
            out[pos] = np.where(dl > 0.0, np.arctan2(r * dl, den[pos]) / r, 0.0)
    neg = r2 < 0.0
    nneg = np.count_nonzero(neg)
    if nneg:
        with np.errstate(divide="ignore", invalid="ignore"):       # only empty pieces (or other rows) hit these
            if 4 * nneg >= n:
                out = np.where(neg, _artanh_branch(delta, den, ea, eb, ga, gb, c, d, r2), out)
            else:
                out[neg] = _artanh_branch(delta[neg], den[neg], ea[neg], eb[neg], ga[neg], gb[neg], c, d, r2[neg])
    return out


def _point_piece(delta, ga, gb, h2, c, d):
    """``integral over a piece of ds / (c + d |x(s) - centre|^2)``: g at its ends, h2 of the ray.

    Here e(s) = h2 + g^2, so for c > 0, d > 0 (every loaded term) r2 =
    d (c + d h2) > 0 and ``den = c + d (h2 + ga gb)``, the same quantity as in
    :func:`_inverse_quadratic` (a sum of non-negative terms unless the piece
    straddles the closest approach); otherwise that general form is used.
    """
    if not (c > 0.0 and d > 0.0):
        return _inverse_quadratic(delta, h2 + ga * ga, h2 + gb * gb, ga, gb, c, d, d * (c + d * h2))
    r2 = d * h2
    r2 += c
    r2 *= d
    den = ga * gb
    den += h2
    den *= d
    den += c
    r = np.sqrt(r2)
    with np.errstate(invalid="ignore"):                # r = inf (|x| ~ 1e154) on an empty piece
        at = np.arctan2(r * delta, den)
    at /= r
    return np.where(delta > 0.0, at, 0.0)


# --------------------------------------------------------------------------- constant, cosine, height


def _density_constant(term, x):
    return np.full(np.shape(x)[0], float(term.weight))


def _kernel_constant(term):
    w = float(term.weight)

    def kernel(seg):
        return seg.finish(w, seg.L)
    return kernel


def _cosine_phase(term, x):
    """``k (a . x) + phase`` with ``a . x`` reduced modulo the wavelength first (exact fmod)."""
    lam = float(term.wavelength)
    return (2.0 * np.pi / lam) * np.fmod(_dot(x, _vec(term.direction)), lam) + float(term.phase)


def _density_cosine(term, x):
    return float(term.weight) * np.cos(_cosine_phase(term, _vec(x)))


def _sinc(x):
    """sin(x) / x, 1 at 0."""
    x = np.asarray(x, dtype=np.float64)
    zero = x == 0.0
    if not zero.any():
        out = np.sin(x)
        out /= x
        return out
    safe = np.where(zero, 1.0, x)
    return np.where(zero, 1.0, np.sin(safe) / safe)


def _kernel_cosine(term):
    """Mid-point form ``L cos(k (a . M) + phase) sinc(k (a . u) L / 2)``, M = (O + P) / 2."""
    w = float(term.weight)
    lam = float(term.wavelength)
    k = 2.0 * np.pi / lam
    a = _vec(term.direction)
    phase = float(term.phase)

    def kernel(seg):
        n = seg.n
        b = _cdot(seg.u, a, n)
        mid = [0.5 * (o + p) if a[j] != 0.0 else None for j, (o, p) in enumerate(zip(seg.O, seg.P))]
        arg = k * np.fmod(_cdot(mid, a, n), lam)
        arg += phase
        tau = np.cos(arg)
        tau *= seg.L
        tau *= _sinc(0.5 * k * b * seg.L)
        return seg.finish(w, tau)
    return kernel


#: Largest exponent the height term takes (exp(700) ~ 1e304): far below its base the
#: fog saturates there instead of overflowing to inf (and to NaN with a zero weight).
HEIGHT_EXPONENT_CAP = 700.0


def _density_height(term, x):
    exponent = np.minimum(-float(term.falloff) * (_vec(x)[:, 1] - float(term.base)), HEIGHT_EXPONENT_CAP)
    return float(term.weight) * np.exp(exponent)


def _kernel_height(term):
    """``L exp(max(a0, a1)) E(-|a1 - a0|)``, a = -falloff (y - base), E(x) = expm1(x) / x.

    Factoring out the larger end exponent keeps every intermediate finite
    (E(-|x|) is in (0, 1]); ``u_y -> 0`` and ``falloff = 0`` give E -> 1.
    """
    w, f, y0 = float(term.weight), float(term.falloff), float(term.base)

    def kernel(seg):
        oy, py = seg.O[1], seg.P[1]
        a0 = -f * (oy - y0)
        a1 = -f * (py - y0)
        x = np.abs(f * (py - oy))
        zero = x == 0.0
        if zero.any():
            e = np.where(zero, 1.0, -np.expm1(-x) / np.where(zero, 1.0, x))
        else:
            e = -np.expm1(-x)
            e /= x
        top = np.minimum(np.maximum(a0, a1), HEIGHT_EXPONENT_CAP)
        if not seg.all_live:
            top = np.where(seg.live, top, 0.0)          # no overflow warning for L = 0
        tau = np.exp(top)
        tau *= seg.L
        tau *= e
        return seg.finish(w, tau)
    return kernel


# --------------------------------------------------------------------------- gaussian


def _density_gaussian(term, x):
    r = _vec(x) - _vec(term.center)
    return float(term.weight) * np.exp(-_dot(r, r) / (2.0 * float(term.sigma) ** 2))


#: Beyond this |t| erfc underflows towards subnormals; one-sided pieces there use erfcx.
_ERFC_SAFE = 25.0


def _gauss_integral(ta, tb, hp):
    """``exp(-hp) * integral from ta to tb of exp(-t^2) dt`` for ta <= tb, stably.

    Short intervals use the mid-point Taylor series (to delta^5). Otherwise,
    with E(t) = erfc(|t|) (no cancellation in either tail): intervals on one
    side of 0 take ``erfc(a) - erfc(b)`` (a < b their distances from 0),
    straddling ones ``(2 - erfc(|ta|)) - erfc(tb)`` (= erf(tb) - erf(ta)).
    Far out on one side (a > 25, where erfc(a) < 1e-270) the exponent is
    folded in through erfcx instead, so nothing underflows before it must.
    """
    delta = tb - ta
    m = 0.5 * (ta + tb)
    short = delta * (1.0 + np.abs(m)) < 1e-2
    right = ta >= 0.0
    left = tb <= 0.0
    abs_a = np.abs(ta)
    abs_b = np.abs(tb)
    ea = special.erfc(abs_a)
    eb = special.erfc(abs_b)
    diff = np.where(right, ea - eb, np.where(left, eb - ea, (2.0 - ea) - eb))
    out = np.exp(-hp)
    out *= diff
    out *= 0.5 * np.sqrt(np.pi)
    far = ~short & (np.minimum(abs_a, abs_b) > _ERFC_SAFE) & (right | left)
    if far.any():
        half_sqrt_pi = 0.5 * np.sqrt(np.pi)
        lo = np.where(right, abs_a, abs_b)[far]
        hi = np.where(right, abs_b, abs_a)[far]
        h = hp[far]
        out[far] = half_sqrt_pi * (np.exp(-(h + lo * lo)) * special.erfcx(lo) - np.exp(-(h + hi * hi)) * special.erfcx(hi))
    if short.any():
        dl, mm = delta[short], m[short]
        # In products (delta m)^2 < 1e-4 and delta^2 < 1e-4, so nothing overflows
        # even where m itself is huge (the exponential is then 0, not inf * 0).
        d2, dm2 = dl * dl, (dl * mm) ** 2
        series = 1.0 + (4.0 * dm2 - 2.0 * d2) / 24.0 + (16.0 * dm2 * dm2 - 48.0 * dm2 * d2 + 12.0 * d2 * d2) / 1920.0
        out[short] = dl * np.exp(-(hp[short] + mm * mm)) * series
    return out


def _kernel_gaussian(term):
    w = float(term.weight)
    sigma = float(term.sigma)
    scale = 1.0 / (sigma * np.sqrt(2.0))
    centre = _vec(term.center)

    def kernel(seg):
        n, u = seg.n, seg.u
        q, qe = seg.relative(centre)
        g0, g1 = _rdot(q, u, n), _rdot(qe, u, n)      # g1 from P: exact near P on long segments
        perp = _perp(q, g0, u)
        hp = _rdot(perp, perp, n) * scale * scale
        tau = _gauss_integral(g0 * scale, np.maximum(g1, g0) * scale, hp)
        tau *= sigma * np.sqrt(2.0)
        return seg.finish(w, tau)
    return kernel


# --------------------------------------------------------------------------- potentials


def _density_point(term, x):
    r = _vec(x) - _vec(term.center)
    return float(term.weight) / (float(term.c) + float(term.d) * _dot(r, r))


def _kernel_point(term):
    w, c, d = float(term.weight), float(term.c), float(term.d)
    centre = _vec(term.center)

    def kernel(seg):
        n, u = seg.n, seg.u
        q, qe = seg.relative(centre)
        g0, g1 = _rdot(q, u, n), _rdot(qe, u, n)
        perp = _perp(q, g0, u)
        tau = _point_piece(seg.L, g0, g1, _rdot(perp, perp, n), c, d)
        return seg.finish(w, tau)
    return kernel


def _line_dist2(term, x):
    v = _vec(term.direction)
    w = _vec(x) - _vec(term.point)
    t = _dot(w, v)
    if term.length is not None:
        t = np.clip(t, 0.0, float(term.length))
    r = w - t[:, None] * v
    return _dot(r, r)


def _density_line(term, x):
    return float(term.weight) / (float(term.c) + float(term.d) * _line_dist2(term, x))


def _kernel_line(term):
    """Infinite line: one line form. Finite line: split where t = (x - point) . v hits 0 and length.

    Along the ray t(s) = t0 + (u . v) s is monotone: the piece where t is out
    of [0, length] on the side first met uses that end's point form, then the
    line form, then the other end's point form (any piece may be empty).

    Line form over ``[sa, sb]``: with ``p(s) = w(s) - (w(s) . v) v`` the offset
    from the line, ``u_perp = u - (u.v) v`` (its rate, ``alpha = |u_perp|^2`` -> 0
    for a ray along the line; nothing divides by it), ``e = |p|^2``,
    ``e'/2 = u_perp . p``, and ``r2 = d (alpha c + d triple^2)`` with
    ``triple = w . (u x v) = sqrt(alpha)`` times the distance of the lines.
    ``p(s)`` is stepped from the nearer end of the segment.
    """
    w_, c, d = float(term.weight), float(term.c), float(term.d)
    v = _vec(term.direction)
    axis = _unit_axis(v)
    point = _vec(term.point)
    length = None if term.length is None else float(term.length)
    far_end = None if length is None else length * v

    def kernel(seg):
        n, u, L = seg.n, seg.u, seg.L
        w0, w1 = seg.relative(point)
        a = _cdot(u, v, n)                              # u . v
        up = _reject(u, a, v, axis)
        alpha = _rdot(up, up, n)
        t0 = _cdot(w0, v, n)
        p0 = _reject(w0, t0, v, axis)
        triple = _rdot(w0, _cross_const(u, v), n)
        r2 = d * (alpha * c + d * triple * triple)
        p1 = _reject(w1, _cdot(w1, v, n), v, axis)
        if length is None:
            tau = _inverse_quadratic(L, _rdot(p0, p0, n), _rdot(p1, p1, n), _rdot(up, p0, n), _rdot(up, p1, n),
                                     c, d, r2)
            return seg.finish(w_, tau)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_start = -t0 / a                              # where t = 0
            s_end = length - t0
            s_end /= a                                     # where t = length
        for x in (s_start, s_end):                         # clip to [0, L] (NaN kept, as np.clip)
            np.maximum(x, 0.0, out=x)
            np.minimum(x, L, out=x)
        forward = a >= 0.0
        lo = np.where(forward, s_start, s_end)
        hi = np.where(forward, s_end, s_start)
        del s_start, s_end
        flat = a == 0.0                                    # t = t0 along the whole segment
        if flat.any():
            lo = np.where(flat, np.where(t0 < 0.0, L, 0.0), lo)
            hi = np.where(flat, np.where(t0 > length, 0.0, L), hi)

        # the line form on [lo, hi], the offset from the line stepped from the nearer end
        half = 0.5 * L

        def offset_at(s):
            near = s <= half
            back = L - s
            return [None if x0 is None else np.where(near, x0 + s * m, x1 - back * m)
                    for x0, x1, m in zip(p0, p1, up)]
        pa = offset_at(lo)
        ea, ga = _rdot(pa, pa, n), _rdot(up, pa, n)
        del pa
        pb = offset_at(hi)
        eb, gb = _rdot(pb, pb, n), _rdot(up, pb, n)
        del pb
        tau = _inverse_quadratic(hi - lo, ea, eb, ga, gb, c, d, r2)
        del ea, eb, ga, gb

        # the ends: F met first ([0, lo]), E last ([hi, L]); F = point when forward, else point + length v
        first = [None if vj == 0.0 else np.where(forward, 0.0, length * vj) for vj in v]
        last = [None if f is None else (length * vj) - f for f, vj in zip(first, v)]

        def moved(x, e):
            return [xj if ej is None else xj - ej for xj, ej in zip(x, e)]
        f0, f1 = moved(w0, first), moved(w1, first)
        gf0, gf1 = _rdot(f0, u, n), _rdot(f1, u, n)
        perp = _perp(f0, gf0, u)                                    # from O, the end of this piece
        tau += _point_piece(lo, gf0, _g_at(gf0, gf1, L, lo), _rdot(perp, perp, n), c, d)
        del f0, f1, gf0, gf1, perp
        e0, e1 = moved(w0, last), moved(w1, last)
        ge0, ge1 = _rdot(e0, u, n), _rdot(e1, u, n)
        perp = _perp(e1, ge1, u)                                    # from P, the end of this piece
        tau += _point_piece(L - hi, _g_at(ge0, ge1, L, hi), ge1, _rdot(perp, perp, n), c, d)
        return seg.finish(w_, tau)
    return kernel


def _density_sphere(term, x):
    r = _vec(x) - _vec(term.center)
    excess = np.maximum(_dot(r, r) - float(term.radius) ** 2, 0.0)
    return float(term.weight) / (float(term.c) + float(term.d) * excess)


def _kernel_sphere(term):
    """Inside the sphere ``l_in / c``; the two exterior pieces by :func:`_inverse_quadratic`.

    With g = s - s0 the exterior excess is e(g) = g^2 - (R^2 - h^2), written as
    (g - xc)(g + xc) when the ray crosses the sphere (xc = sqrt(R^2 - h^2),
    exact 0 at the crossings), else (h^2 - R^2) + g^2 (split at the closest
    approach, no interior).
    """
    w = float(term.weight)
    c, d, rad2 = float(term.c), float(term.d), float(term.radius) ** 2
    centre = _vec(term.center)

    def kernel(seg):
        n, u = seg.n, seg.u
        q, qe = seg.relative(centre)
        g0, g1 = _rdot(q, u, n), _rdot(qe, u, n)      # g1 from P: exact near P on long segments
        g1 = np.maximum(g1, g0)
        perp = _perp(q, g0, u)
        h2 = _rdot(perp, perp, n)
        crosses = h2 < rad2
        gap = h2 - rad2
        xc = np.sqrt(np.where(crosses, -gap, 0.0))
        rest = np.where(crosses, 0.0, gap)             # excess = (g - xc)(g + xc) + rest

        def excess(g):
            e = (g - xc) * (g + xc)
            e += rest
            return np.maximum(e, 0.0)

        r2 = d * (c + d * gap)
        neg_xc = -xc
        tau = np.maximum(np.minimum(g1, xc) - np.maximum(g0, neg_xc), 0.0) / c    # interior
        for ga, gb in ((g0, np.maximum(np.minimum(g1, neg_xc), g0)),              # side before the core
                       (np.minimum(np.maximum(g0, xc), g1), g1)):                 # side after it
            tau += _inverse_quadratic(gb - ga, excess(ga), excess(gb), ga, gb, c, d, r2)
        return seg.finish(w, tau)
    return kernel


# --------------------------------------------------------------------------- polynomial


class _PolyGeometry:
    """Per-axis quantities of a polynomial term: directions (k, 3), C (k,), offsets (k,)."""

    def __init__(self, term):
        self.axes = np.atleast_2d(_vec(term.axes))
        k = self.axes.shape[0]
        self.k = k
        self.C = np.broadcast_to(_vec(term.half_width), (k,)).astype(np.float64)
        offset = _vec(term.offset)
        self.offset = np.broadcast_to(offset if offset.size else 0.0, (k,)).astype(np.float64)
        self.control = term.control_array
        if self.control.ndim != k:
            raise ValueError(f"polynomial term {_label(term)}: control has {self.control.ndim} axes, axes has {k}")
        self.periodic = term.tiling == "periodic"
        if term.tiling not in ("periodic", "none"):
            raise ValueError(f"polynomial term {_label(term)}: unknown tiling {term.tiling!r}")

    def q(self, x):
        """(N, k) q coordinates of points (N, 3)."""
        return (x @ self.axes.T - self.offset) / self.C


def _label(term) -> str:
    return repr(term.name) if term.name else "(unnamed)"


def _wrap(q):
    """Tile index and local coordinate: q = 2 k + r, r in [-1, 1)."""
    k = np.floor(0.5 * (q + 1.0))
    return k, q - 2.0 * k


def _density_polynomial(term, x):
    geo = _PolyGeometry(term)
    q = geo.q(_vec(x))
    if geo.periodic:
        q = _wrap(q)[1]
        return float(term.weight) * bernstein.evaluate_tensor(geo.control, q)
    inside = np.all(np.abs(q) <= 1.0, axis=1)
    vals = bernstein.evaluate_tensor(geo.control, np.clip(q, -1.0, 1.0))
    return float(term.weight) * np.where(inside, vals, 0.0)


def _horner(a: np.ndarray, r):
    """Tensor polynomial ``sum a[j0, j1, ..] r[0]^j0 r[1]^j1 ..`` (power basis) at rows r.

    Horner's rule axis by axis, the last axis innermost; exact zero
    coefficients (and all-zero sub-polynomials) are skipped, not added.
    Returns a new array.
    """
    x = r[0]
    if a.ndim == 1:
        if a.size == 1:
            return np.full(x.shape, a[0])
        out = a[-1] * x
        for coef in a[-2:0:-1]:
            if coef != 0.0:
                out += coef
            out *= x
        if a[0] != 0.0:
            out += a[0]
        return out
    out = _horner(a[-1], r[1:])
    for i in range(a.shape[0] - 2, -1, -1):
        out *= x
        if a[i].any():
            out += _horner(a[i], r[1:])
    return out


def _gl_sum(coeffs, wts, base, slope, arcs):
    """``sum_g wts[g] B(base + arcs[g] slope)`` (rows base, slope; arcs[g] the node's arc length)."""
    acc = None
    for wg, s in zip(wts, arcs):
        val = _horner(coeffs, [b + s * m for b, m in zip(base, slope)])
        val *= wg
        if acc is None:
            acc = val
        else:
            acc += val
    return acc


@lru_cache(maxsize=None)
def _merge_network(half: int) -> tuple[tuple[int, int], ...]:
    """Batcher's odd-even merge: comparators sorting 2 * half values whose halves are sorted."""
    def merge(lo, hi, r):
        step = 2 * r
        if step < hi - lo:
            yield from merge(lo, hi, step)
            yield from merge(lo + r, hi, step)
            yield from ((i, i + r) for i in range(lo + r, hi - r, step))
        else:
            yield (lo, lo + r)
    return tuple(merge(0, 2 * half - 1, 1))


def _merge_sorted(a: list, b: list, pad, keep: int) -> list:
    """First ``keep`` of the sorted union of two sorted lists of rows (padded with ``pad`` = L).

    Every value is <= pad, so a comparator with ``pad`` on its high side is a
    no-op and one with ``pad`` on its low side a swap: only real pairs are
    compared (np.minimum / np.maximum, exact).
    """
    half = 1
    while half < max(len(a), len(b)):
        half *= 2
    seq = list(a) + [pad] * (half - len(a)) + list(b) + [pad] * (half - len(b))
    for i, j in _merge_network(half):
        x, y = seq[i], seq[j]
        if y is pad:
            continue
        if x is pad:
            seq[i], seq[j] = y, pad
            continue
        seq[i], seq[j] = np.minimum(x, y), np.maximum(x, y)
    return seq[:keep]


#: Classes of the 2- and 3-axis tile walk: segments with at most this many
#: crossings in all (and more than the previous bound) are cut densely with
#: that many cuts; beyond the last, the general (flat) walk.
_WALK_CLASSES = (0, 1, 2, 3, 5, 7, 15)


def _kernel_polynomial(term):
    geo = _PolyGeometry(term)
    w = float(term.weight)
    k = geo.k
    axes = geo.axes
    C, offset = geo.C, geo.offset
    control = geo.control
    coeffs = bernstein.to_power(control)
    n_nodes = (sum(control.shape) - control.ndim) // 2 + 1
    xi, wts = np.polynomial.legendre.leggauss(n_nodes)
    xi, wts = 0.5 * (xi + 1.0), 0.5 * wts
    centred = xi - 0.5
    mean = float(control.mean())

    def coordinates(seg):
        n = seg.n
        q0 = [(_cdot(seg.O, axes[j], n) - offset[j]) / C[j] for j in range(k)]
        slope = [_cdot(seg.u, axes[j], n) / C[j] for j in range(k)]    # dq/ds
        q1 = [q + seg.L * m for q, m in zip(q0, slope)]                  # consistent with slope
        return q0, slope, q1

    def box(seg):
        L = seg.L
        q0, slope, _ = coordinates(seg)
        lo, hi = _box_interval(q0, slope, L)
        delta = hi - lo
        tau = _gl_sum(coeffs, wts, q0, slope, [lo + delta * x for x in xi])
        tau *= delta
        return seg.finish(w, tau)

    def periodic_1d(seg):
        """Whole periods counted: first partial tile + (whole tiles) * mean + last partial tile.

        The partial tiles are integrated exactly (Gauss-Legendre) from their own
        end of the segment, the whole tiles contribute their arc length times the
        mean of the curve over a period (= mean of the control values).
        """
        L = seg.L
        q0, slope, q1 = coordinates(seg)
        b = slope[0]
        k0, r0 = _wrap(q0[0])
        k1, r1 = _wrap(q1[0])
        crossed = k1 != k0
        step = np.sign(b)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_first = np.where(crossed, (step - r0) / b, L)           # leaves tile k0
            s_last = np.where(crossed, L - (r1 + step) / b, L)        # enters tile k1
        s_first = np.clip(s_first, 0.0, L)
        s_last = np.clip(s_last, s_first, L)
        first = _gl_sum(coeffs, wts, [r0], [b], [s_first * x for x in xi])
        first *= s_first
        last_len = L - s_last
        last = _gl_sum(coeffs, wts, [r1], [b], [(s_last + last_len * x) - L for x in xi])
        last *= last_len
        first += last
        first += (s_last - s_first) * mean
        return seg.finish(w, first)

    def periodic_nd(seg):
        """Split each segment at every tile boundary of every axis; integrate each piece exactly.

        A segment's crossings of axis j, in travel order, lie at the
        boundaries ``q = 2 (k0 + m step) + step``; the sorted lists of all axes
        are merged (a merging network on rows) into its cuts. Segments are
        grouped by their number of crossings (:data:`_WALK_CLASSES`), each class
        cut densely (missing cuts are L: empty pieces); more crossings than
        the last class take the general walk. The tile of a piece is read at
        its mid-point, and its Gauss-Legendre nodes are placed from there.
        """
        n, L = seg.n, seg.L
        q0, slope, q1 = coordinates(seg)
        k0 = [np.floor(0.5 * (q + 1.0)) for q in q0]
        k1 = [np.floor(0.5 * (q + 1.0)) for q in q1]
        counts = [np.abs(b - a) for a, b in zip(k0, k1)]
        total = counts[0].copy()
        for cnt in counts[1:]:
            total += cnt
        worst = int(total.max(initial=0))
        if worst > MAX_TILE_CROSSINGS:
            i = int(total.argmax())
            raise ValueError(
                f"polynomial term {_label(term)}: a segment of length {L[i]:.6g} crosses {worst} tile "
                f"boundaries (half_width {tuple(float(c) for c in C)}), more than MAX_TILE_CROSSINGS = "
                f"{MAX_TILE_CROSSINGS}; use a larger half_width, a shorter max_distance, or tiling 'none'")
        tau = np.empty(n)
        cls = np.searchsorted(np.asarray(_WALK_CLASSES, dtype=np.float64), total)   # first bound >= total
        present = np.bincount(cls, minlength=len(_WALK_CLASSES) + 1)
        rows_all = np.arange(n)
        for ci, width in enumerate(_WALK_CLASSES + (None,)):
            if not present[ci]:
                continue
            rows = rows_all if present[ci] == n else np.flatnonzero(cls == ci)
            pick = (lambda x: x) if present[ci] == n else (lambda x: x[rows])
            args = ([pick(x) for x in q0], [pick(x) for x in slope], [pick(x) for x in k0],
                    [pick(x) for x in counts], pick(L))
            if width is None:
                tau[rows] = _walk_flat(coeffs, xi, wts, *args, pick(total))
            else:
                tau[rows] = dense(width, *args)
        return seg.finish(w, tau)

    def dense(width, q0, slope, k0, counts, L):
        m = L.shape[0]
        lists = []
        for j in range(k):
            cap = min(width, int(counts[j].max(initial=0)))
            if not cap:
                continue
            step = np.sign(slope[j])
            base = 2.0 * k0[j] + step
            col = []
            with np.errstate(divide="ignore", invalid="ignore"):
                for i in range(cap):
                    s = np.clip((base + (2.0 * i) * step - q0[j]) / slope[j], 0.0, L)
                    col.append(np.where(counts[j] > i, s, L))
            lists.append(col)
        cuts = lists[0] if lists else []
        for other in lists[1:]:
            cuts = _merge_sorted(cuts, other, L, width)
        cuts = cuts[:width] + [L] * (width - len(cuts))
        points = np.empty((width + 2, m))
        points[0] = 0.0
        for i, cut in enumerate(cuts):
            points[i + 1] = cut
        points[-1] = L
        sa, sb = points[:-1], points[1:]
        delta = sb - sa
        mid = 0.5 * (sa + sb)
        base = []
        for j in range(k):
            qm = q0[j] + mid * slope[j]
            base.append(qm - 2.0 * np.floor(0.5 * (qm + 1.0)))
        piece = _gl_sum(coeffs, wts, base, slope, [delta * x for x in centred])
        piece *= delta
        tau = piece[0]
        for row in piece[1:]:                 # in piece order (a sum over axis 0 of a single row pairs them)
            tau += row
        return tau

    if not geo.periodic:
        return box
    if k == 1:
        return periodic_1d
    return periodic_nd


def _box_interval(q0, slope, length):
    """Arc-length interval [lo, hi] (clipped to [0, L]) where every |q_j(s)| <= 1; hi >= lo."""
    enter = leave = None
    for q, m in zip(q0, slope):
        with np.errstate(divide="ignore", invalid="ignore"):
            e1 = (-1.0 - q) / m
            e2 = (1.0 - q) / m
        flat = m == 0.0
        inside = np.abs(q) <= 1.0
        a = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(e1, e2))
        b = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(e1, e2))
        enter = a if enter is None else np.maximum(enter, a)
        leave = b if leave is None else np.minimum(leave, b)
    lo = np.maximum(enter, 0.0)
    hi = np.minimum(leave, length)
    lo = np.minimum(lo, length)
    return lo, np.maximum(hi, lo)


def _integrate_pieces(coeffs, xi, wts, slope, seg_id, sa, sb, anchor_r, n_segments):
    """Sum over pieces of ``integral over [sa, sb] of B(anchor_r + s slope) ds``.

    Each piece lies inside one tile, with local coordinates ``anchor_r`` (P, k)
    at arc length 0; ``slope`` is dr/ds (per segment, (N, k)). Gauss-Legendre
    (nodes ``xi``, weights ``wts`` on [0, 1], ``sum(degrees) // 2 + 1`` of them)
    is exact for the polynomial integrand, B in the power basis ``coeffs``.
    Returns the per-segment sums (n_segments,), each summed in piece order.
    """
    delta = sb - sa
    k = anchor_r.shape[1]
    acc = _gl_sum(coeffs, wts, [anchor_r[:, j] for j in range(k)], [slope[seg_id, j] for j in range(k)],
                  [sa + delta * x for x in xi])
    acc *= delta
    return np.bincount(seg_id, weights=acc, minlength=n_segments)


def _walk_flat(coeffs, xi, wts, q0, slope, k0, counts, length, per_segment):
    """The general tile walk for segments with many crossings (rows of q0, slope, k0, counts).

    The crossings of all segments are gathered in one flat array (one block per
    segment), segments are grouped by their number of crossings M and each
    group is sorted row-wise as an (n, M) array (widths above 16 are padded to
    a power of two with copies of L, which give empty pieces). The tile of a
    piece is read at its mid-point. Segments are taken in batches of whole
    segments (memory bound), so a segment's sum never depends on the others.
    """
    q0 = np.stack(q0, axis=1)
    slope = np.stack(slope, axis=1)
    counts = np.stack(counts, axis=1).astype(np.int64)
    k1 = np.stack(k0, axis=1) + np.sign(slope) * counts
    k0 = np.stack(k0, axis=1)
    per_segment = per_segment.astype(np.int64)
    n = q0.shape[0]
    out = np.empty(n)
    budget = max(1, _POLY_BATCH_POINTS // len(xi))
    ends = np.cumsum(per_segment + 1)
    start = 0
    while start < n:
        stop = max(start + 1, int(np.searchsorted(ends, ends[start] - per_segment[start] - 1 + budget, side="right")))
        sl = slice(start, min(stop, n))
        out[sl] = _walk_flat_batch(coeffs, xi, wts, q0[sl], slope[sl], k0[sl], k1[sl], counts[sl], length[sl],
                                   per_segment[sl])
        start = sl.stop
    return out


def _walk_flat_batch(coeffs, xi, wts, q0, slope, k0, k1, counts, length, per_segment):
    n, k = q0.shape
    flat = counts.ravel()
    total = int(flat.sum())
    owner = np.repeat(np.arange(n * k), flat)                  # (segment, axis) of each crossing
    index = np.arange(total) - np.repeat(np.cumsum(flat) - flat, flat)
    seg_c, ax_c = owner // k, owner % k
    boundary = 2.0 * (np.minimum(k0, k1).ravel()[owner] + index) + 1.0   # q of the crossed edge
    s_cross = np.clip((boundary - q0[seg_c, ax_c]) / slope[seg_c, ax_c], 0.0, length[seg_c])
    block = np.cumsum(per_segment) - per_segment                # start of each segment's crossings
    width = np.where(per_segment <= 16, per_segment,
                     2 ** np.ceil(np.log2(np.maximum(per_segment, 1))).astype(np.int64))
    sid, sa, sb = [], [], []
    for w in np.unique(width):
        rows = np.flatnonzero(width == w)
        ends = length[rows][:, None]
        if w:
            j = np.arange(w)
            idx = np.minimum(block[rows][:, None] + j, total - 1)
            cuts = np.where(j < per_segment[rows][:, None], s_cross[idx], ends)
            cuts.sort(axis=1)
            points = np.hstack([np.zeros((rows.size, 1)), cuts, ends])
        else:
            points = np.hstack([np.zeros((rows.size, 1)), ends])
        sid.append(np.repeat(rows, w + 1))
        sa.append(points[:, :-1].ravel())
        sb.append(points[:, 1:].ravel())
    sid, sa, sb = np.concatenate(sid), np.concatenate(sa), np.concatenate(sb)
    keep = sb > sa                                             # empty pieces contribute exactly 0
    sid, sa, sb = sid[keep], sa[keep], sb[keep]
    tile = np.floor(0.5 * (q0[sid] + (0.5 * (sa + sb))[:, None] * slope[sid] + 1.0))
    anchor_r = q0[sid] - 2.0 * tile
    return _integrate_pieces(coeffs, xi, wts, slope, sid, sa, sb, anchor_r, n)


# --------------------------------------------------------------------------- tables

DENSITY: dict[str, Callable[..., np.ndarray]] = {
    "constant": _density_constant,
    "cosine": _density_cosine,
    "polynomial": _density_polynomial,
    "point": _density_point,
    "line": _density_line,
    "sphere": _density_sphere,
    "height": _density_height,
    "gaussian": _density_gaussian,
}

#: Per-term kernel makers: ``_KERNELS[type](term)`` -> ``kernel(seg: _Segments) -> tau (n,)``,
#: weight included, exactly 0 on zero-length segments.
_KERNELS: dict[str, Callable] = {
    "constant": _kernel_constant,
    "cosine": _kernel_cosine,
    "polynomial": _kernel_polynomial,
    "point": _kernel_point,
    "line": _kernel_line,
    "sphere": _kernel_sphere,
    "height": _kernel_height,
    "gaussian": _kernel_gaussian,
}


def _optical_depth_function(kind: str):
    make = _KERNELS[kind]

    def optical_depth(term, origins, ends):
        O, P = _check_segments(origins, ends)
        return _run_blocks(make(term), O, P)
    optical_depth.__name__ = f"_tau_{kind}"
    optical_depth.__doc__ = make.__doc__
    return optical_depth


OPTICAL_DEPTH: dict[str, Callable[..., np.ndarray]] = {kind: _optical_depth_function(kind) for kind in _KERNELS}
