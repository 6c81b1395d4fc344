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

Requires scipy (``scipy.special.erf/erfc/erfcx``, gaussian term only).
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from scipy import special

from . import bernstein

__all__ = ["DENSITY", "OPTICAL_DEPTH", "MAX_TILE_CROSSINGS"]

#: Most tile boundaries one segment may cross for one 2- or 3-axis periodic
#: polynomial term (all axes together). More raises ValueError.
MAX_TILE_CROSSINGS = 4096

# Gauss-Legendre evaluations per batch in the polynomial routine (memory bound).
_POLY_BATCH_POINTS = 1 << 16


# --------------------------------------------------------------------------- helpers


def _vec(v) -> np.ndarray:
    return np.asarray(v, dtype=np.float64)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (N, 3) arrays (either may be a single (3,) vector)."""
    return np.einsum("...i,...i->...", a, b)


class _Segments:
    """Origins, ends, lengths and unit directions of N segments.

    Zero-length segments get the direction (1, 0, 0) so that every formula
    stays finite; their results are forced to exactly 0 by :meth:`finish`.
    """

    def __init__(self, origins: np.ndarray, ends: np.ndarray):
        self.O = np.atleast_2d(_vec(origins))
        self.P = np.atleast_2d(_vec(ends))
        if self.O.shape != self.P.shape or self.O.shape[-1] != 3:
            raise ValueError(f"origins {self.O.shape} and ends {self.P.shape} must both be (N, 3)")
        delta = self.P - self.O
        self.L = np.sqrt(_dot(delta, delta))
        live = self.L > 0
        self.u = np.where(live[:, None], delta / np.where(live, self.L, 1.0)[:, None], [1.0, 0.0, 0.0])
        self.live = live

    def __len__(self) -> int:
        return self.L.shape[0]

    def relative(self, centre) -> tuple[np.ndarray, np.ndarray]:
        """``(O - centre, P - centre)``."""
        centre = _vec(centre)
        return self.O - centre, self.P - centre

    def at(self, rel: tuple[np.ndarray, np.ndarray], s: np.ndarray) -> np.ndarray:
        """The point at arc length ``s`` relative to a centre, from ``rel = relative(centre)``.

        Stepped from the nearer end of the segment, so that a point near P is
        as accurate as P itself on a long segment (no ``O + L u`` round-off).
        """
        start, end = rel
        from_start = (s <= 0.5 * self.L)[:, None]
        return np.where(from_start, start + s[:, None] * self.u, end - (self.L - s)[:, None] * self.u)

    def finish(self, weight: float, tau: np.ndarray) -> np.ndarray:
        return np.where(self.live, float(weight) * tau, 0.0)


# --------------------------------------------------------------------------- 1 / (c + d e(s))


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
    """
    delta, ea, eb, ga, gb, r2 = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (delta, ea, eb, ga, gb, r2)))
    den = np.where(gb <= 0.0, c + d * (eb - gb * delta), c + d * (ea + ga * delta))
    out = delta / den                                  # r2 == 0, and the limit of both others
    pos = r2 > 0.0
    if pos.any():
        r = np.sqrt(r2[pos])
        dl = delta[pos]
        with np.errstate(invalid="ignore"):            # r = inf (|x| ~ 1e154) on an empty piece
            out[pos] = np.where(dl > 0.0, np.arctan2(r * dl, den[pos]) / r, 0.0)
    neg = r2 < 0.0
    if neg.any():
        r = np.sqrt(-r2[neg])
        dl, dn = delta[neg], den[neg]
        w = r * dl / dn
        # 1 - w without cancellation: den - r delta = (c + d e_near)(|g_far| + r/d)/(|g_near| + r/d)
        right = gb[neg] > 0.0                          # the piece lies on the side s > s*
        e_near = np.where(right, ea[neg], eb[neg])
        g_near = np.where(right, ga[neg], -gb[neg])
        g_far = np.where(right, gb[neg], -ga[neg])
        k = r / d
        with np.errstate(divide="ignore", invalid="ignore"):       # only empty pieces hit these
            one_minus_w = (c + d * e_near) * (g_far + k) / ((g_near + k) * dn)
            art = np.where(w < 0.5, np.arctanh(np.minimum(w, 0.5)), 0.5 * (np.log1p(w) - np.log(one_minus_w)))
        out[neg] = art / r
    return out


def _point_form(seg, rel, sa, sb, c, d):
    """``integral over [sa, sb] of ds / (c + d |x(s) - centre|^2)``, ``rel = seg.relative(centre)``."""
    u = seg.u
    xa, xb = seg.at(rel, sa), seg.at(rel, sb)
    ga, gb = _dot(xa, u), _dot(xb, u)
    perp = xa - ga[:, None] * u
    h2 = _dot(perp, perp)
    return _inverse_quadratic(sb - sa, h2 + ga * ga, h2 + gb * gb, ga, gb, c, d, d * (c + d * h2))


def _line_form(seg, rel, v, sa, sb, c, d):
    """``integral over [sa, sb] of ds / (c + d dist^2(x(s), infinite line))``.

    ``rel = seg.relative(line point)``, ``v`` the unit line direction. With
    ``u_perp = u - (u.v) v``, ``alpha = |u_perp|^2`` -> 0 for a ray along the
    line; nothing here divides by it.
    """
    u = seg.u
    up = u - _dot(u, v)[:, None] * v
    alpha = _dot(up, up)
    wa, wb = seg.at(rel, sa), seg.at(rel, sb)
    pa = wa - _dot(wa, v)[:, None] * v
    pb = wb - _dot(wb, v)[:, None] * v
    triple = _dot(wa, np.cross(u, v))                # = sqrt(alpha) * closest distance of the lines
    return _inverse_quadratic(sb - sa, _dot(pa, pa), _dot(pb, pb), _dot(up, pa), _dot(up, pb),
                              c, d, d * (alpha * c + d * triple * triple))


# --------------------------------------------------------------------------- constant, cosine, height


def _density_constant(term, x):
    return np.full(np.shape(x)[0], float(term.weight))


def _tau_constant(term, origins, ends):
    seg = _Segments(origins, ends)
    return seg.finish(term.weight, seg.L)


def _cosine_phase(term, x):
    """``k (a . x) + phase`` with ``a . x`` reduced modulo the wavelength first (exact fmod)."""
    lam = float(term.wavelength)
    return (2.0 * np.pi / lam) * np.fmod(_dot(x, _vec(term.direction)), lam) + float(term.phase)


def _density_cosine(term, x):
    return float(term.weight) * np.cos(_cosine_phase(term, _vec(x)))


def _sinc(x):
    """sin(x) / x, 1 at 0."""
    x = np.asarray(x, dtype=np.float64)
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 1.0, np.sin(safe) / safe)


def _tau_cosine(term, origins, ends):
    """Mid-point form ``L cos(k (a . M) + phase) sinc(k (a . u) L / 2)``, M = (O + P) / 2."""
    seg = _Segments(origins, ends)
    k = 2.0 * np.pi / float(term.wavelength)
    b = _dot(seg.u, _vec(term.direction))
    mid = 0.5 * (seg.O + seg.P)
    tau = seg.L * np.cos(_cosine_phase(term, mid)) * _sinc(0.5 * k * b * seg.L)
    return seg.finish(term.weight, tau)


def _density_height(term, x):
    return float(term.weight) * np.exp(-float(term.falloff) * (_vec(x)[:, 1] - float(term.base)))


def _tau_height(term, origins, ends):
    """``L exp(max(a0, a1)) E(-|a1 - a0|)``, a = -falloff (y - base), E(x) = expm1(x) / x.

    Factoring out the larger end exponent keeps every intermediate finite
    (E(-|x|) is in (0, 1]); ``u_y -> 0`` and ``falloff = 0`` give E -> 1.
    """
    seg = _Segments(origins, ends)
    f, y0 = float(term.falloff), float(term.base)
    a0 = -f * (seg.O[:, 1] - y0)
    a1 = -f * (seg.P[:, 1] - y0)
    x = np.abs(f * (seg.P[:, 1] - seg.O[:, 1]))
    e = np.where(x == 0.0, 1.0, -np.expm1(-x) / np.where(x == 0.0, 1.0, x))
    top = np.where(seg.live, np.maximum(a0, a1), 0.0)   # no overflow warning for L = 0
    return seg.finish(term.weight, seg.L * np.exp(top) * e)


# --------------------------------------------------------------------------- gaussian


def _density_gaussian(term, x):
    r = _vec(x) - _vec(term.center)
    return float(term.weight) * np.exp(-_dot(r, r) / (2.0 * float(term.sigma) ** 2))


def _gauss_integral(ta, tb, hp):
    """``exp(-hp) * integral from ta to tb of exp(-t^2) dt`` for ta <= tb, stably.

    Short intervals use the mid-point Taylor series (to delta^5); intervals on
    one side of 0 use erfcx tails folded with the exponent (no erf
    cancellation far from the centre); straddling ones use erf(tb) - erf(ta).
    """
    delta = tb - ta
    m = 0.5 * (ta + tb)
    out = np.empty_like(delta)
    short = delta * (1.0 + np.abs(m)) < 1e-2
    right = ~short & (ta >= 0.0)
    left = ~short & (tb <= 0.0)
    mid = ~(short | right | left)
    if short.any():
        dl, mm = delta[short], m[short]
        # In products (delta m)^2 < 1e-4 and delta^2 < 1e-4, so nothing overflows
        # even where m itself is huge (the exponential is then 0, not inf * 0).
        d2, dm2 = dl * dl, (dl * mm) ** 2
        series = 1.0 + (4.0 * dm2 - 2.0 * d2) / 24.0 + (16.0 * dm2 * dm2 - 48.0 * dm2 * d2 + 12.0 * d2 * d2) / 1920.0
        out[short] = dl * np.exp(-(hp[short] + mm * mm)) * series
    half_sqrt_pi = 0.5 * np.sqrt(np.pi)
    for sel, lo, hi in ((right, ta, tb), (left, -tb, -ta)):
        if sel.any():
            a, b, h = lo[sel], hi[sel], hp[sel]
            out[sel] = half_sqrt_pi * (np.exp(-(h + a * a)) * special.erfcx(a) - np.exp(-(h + b * b)) * special.erfcx(b))
    if mid.any():
        out[mid] = half_sqrt_pi * np.exp(-hp[mid]) * (special.erf(tb[mid]) - special.erf(ta[mid]))
    return out


def _tau_gaussian(term, origins, ends):
    seg = _Segments(origins, ends)
    sigma = float(term.sigma)
    scale = 1.0 / (sigma * np.sqrt(2.0))
    q, qe = seg.relative(term.center)
    g0, g1 = _dot(q, seg.u), _dot(qe, seg.u)          # g1 from P: exact near P on long segments
    perp = q - g0[:, None] * seg.u
    hp = _dot(perp, perp) * scale * scale
    tau = (sigma * np.sqrt(2.0)) * _gauss_integral(g0 * scale, np.maximum(g1, g0) * scale, hp)
    return seg.finish(term.weight, tau)


# --------------------------------------------------------------------------- potentials


def _density_point(term, x):
    r = _vec(x) - _vec(term.center)
    return float(term.weight) / (float(term.c) + float(term.d) * _dot(r, r))


def _tau_point(term, origins, ends):
    seg = _Segments(origins, ends)
    tau = _point_form(seg, seg.relative(term.center), np.zeros(len(seg)), seg.L, float(term.c), float(term.d))
    return seg.finish(term.weight, tau)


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


def _tau_line(term, origins, ends):
    """Infinite line: one line form. Finite line: split where t = (x - point) . v hits 0 and length.

    Along the ray t(s) = t0 + (u . v) s is monotone: the piece where t is out
    of [0, length] on the side first met uses that end's point form, then the
    line form, then the other end's point form (any piece may be empty).
    """
    seg = _Segments(origins, ends)
    c, d = float(term.c), float(term.d)
    v = _vec(term.direction)
    rel = seg.relative(term.point)
    w = rel[0]
    zero = np.zeros(len(seg))
    if term.length is None:
        return seg.finish(term.weight, _line_form(seg, rel, v, zero, seg.L, c, d))
    length = float(term.length)
    a = _dot(seg.u, v)
    t0 = _dot(w, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_start = np.clip(-t0 / a, 0.0, seg.L)            # where t = 0
        s_end = np.clip((length - t0) / a, 0.0, seg.L)     # where t = length
    forward = a >= 0.0
    lo = np.where(forward, s_start, s_end)
    hi = np.where(forward, s_end, s_start)
    flat = a == 0.0                                        # t = t0 along the whole segment
    lo = np.where(flat, np.where(t0 < 0.0, seg.L, 0.0), lo)
    hi = np.where(flat, np.where(t0 > length, 0.0, seg.L), hi)
    first_end = np.where(forward[:, None], 0.0, length * v)   # the end met on [0, lo]
    last_end = np.where(forward[:, None], length * v, 0.0)    # the end met on [hi, L]
    tau = (_point_form(seg, (rel[0] - first_end, rel[1] - first_end), zero, lo, c, d)
           + _line_form(seg, rel, v, lo, hi, c, d)
           + _point_form(seg, (rel[0] - last_end, rel[1] - last_end), hi, seg.L, c, d))
    return seg.finish(term.weight, tau)


def _density_sphere(term, x):
    r = _vec(x) - _vec(term.center)
    excess = np.maximum(_dot(r, r) - float(term.radius) ** 2, 0.0)
    return float(term.weight) / (float(term.c) + float(term.d) * excess)


def _tau_sphere(term, origins, ends):
    """Inside the sphere ``l_in / c``; the two exterior pieces by :func:`_inverse_quadratic`.

    With g = s - s0 the exterior excess is e(g) = g^2 - (R^2 - h^2), written as
    (g - xc)(g + xc) when the ray crosses the sphere (xc = sqrt(R^2 - h^2),
    exact 0 at the crossings), else (h^2 - R^2) + g^2 (split at the closest
    approach, no interior).
    """
    seg = _Segments(origins, ends)
    c, d, rad2 = float(term.c), float(term.d), float(term.radius) ** 2
    q, qe = seg.relative(term.center)
    g0, g1 = _dot(q, seg.u), _dot(qe, seg.u)          # g1 from P: exact near P on long segments
    g1 = np.maximum(g1, g0)
    perp = q - g0[:, None] * seg.u
    h2 = _dot(perp, perp)
    crosses = h2 < rad2
    xc = np.sqrt(np.where(crosses, rad2 - h2, 0.0))

    def excess(g):
        return np.maximum(np.where(crosses, (g - xc) * (g + xc), (h2 - rad2) + g * g), 0.0)

    r2 = d * (c + d * (h2 - rad2))
    tau = np.maximum(np.minimum(g1, xc) - np.maximum(g0, -xc), 0.0) / c    # interior
    for ga, gb in ((g0, np.maximum(np.minimum(g1, -xc), g0)),                # side before the core
                   (np.minimum(np.maximum(g0, xc), g1), g1)):                # side after it
        tau = tau + _inverse_quadratic(gb - ga, excess(ga), excess(gb), ga, gb, c, d, r2)
    return seg.finish(term.weight, tau)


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


def _integrate_pieces(control, slope, seg_id, sa, sb, anchor_s, anchor_r, n_segments):
    """Sum over pieces of ``integral over [sa, sb] of B(anchor_r + (s - anchor_s) slope) ds``.

    Each piece lies inside one tile, with local coordinates r (k,) at arc
    length ``anchor_s``; ``slope`` is dr/ds (per segment, (N, k)). Gauss-Legendre
    with ``sum(degrees) // 2 + 1`` nodes is exact for the polynomial integrand.
    Returns the per-segment sums (n_segments,).
    """
    n_nodes = (sum(control.shape) - control.ndim) // 2 + 1
    xi, wts = np.polynomial.legendre.leggauss(n_nodes)
    xi, wts = 0.5 * (xi + 1.0), 0.5 * wts
    out = np.zeros(n_segments)
    batch = max(1, _POLY_BATCH_POINTS // n_nodes)
    for start in range(0, seg_id.size, batch):
        sl = slice(start, start + batch)
        i, a, b = seg_id[sl], sa[sl], sb[sl]
        s = a[:, None] + (b - a)[:, None] * xi                                  # (P, G)
        r = anchor_r[sl][:, None, :] + (s - anchor_s[sl][:, None])[:, :, None] * slope[i][:, None, :]
        vals = bernstein.evaluate_tensor(control, r)                            # (P, G)
        out += np.bincount(i, weights=(b - a) * (vals @ wts), minlength=n_segments)
    return out


def _box_interval(q0, slope, length):
    """Arc-length interval [lo, hi] (clipped to [0, L]) where every |q_j(s)| <= 1; hi >= lo."""
    with np.errstate(divide="ignore", invalid="ignore"):
        e1 = (-1.0 - q0) / slope
        e2 = (1.0 - q0) / slope
    flat = slope == 0.0
    inside = np.abs(q0) <= 1.0
    enter = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(e1, e2))
    leave = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(e1, e2))
    lo = np.maximum(enter.max(axis=1), 0.0)
    hi = np.minimum(leave.min(axis=1), length)
    lo = np.minimum(lo, length)
    return lo, np.maximum(hi, lo)


def _tau_polynomial(term, origins, ends):
    seg = _Segments(origins, ends)
    geo = _PolyGeometry(term)
    n = len(seg)
    q0 = geo.q(seg.O)                         # (N, k)
    slope = (seg.u @ geo.axes.T) / geo.C      # dq/ds
    q1 = q0 + seg.L[:, None] * slope          # consistent with slope (slope 0 -> same tile)
    ids = np.arange(n)
    if not geo.periodic:
        lo, hi = _box_interval(q0, slope, seg.L)
        tau = _integrate_pieces(geo.control, slope, ids, lo, hi, np.zeros(n), q0, n)
    elif geo.k == 1:
        tau = _tau_polynomial_1d_periodic(geo, slope, q0, q1, seg.L)
    else:
        tau = _tau_polynomial_nd_periodic(term, geo, slope, q0, q1, seg.L)
    return seg.finish(term.weight, tau)


def _tau_polynomial_1d_periodic(geo, slope, q0, q1, length):
    """Whole periods counted: first partial tile + (whole tiles) * mean + last partial tile.

    The partial tiles are integrated exactly (Gauss-Legendre) from their own
    end of the segment, the whole tiles contribute their arc length times the
    mean of the curve over a period (= mean of the control values).
    """
    n = length.size
    ids = np.arange(n)
    b = slope[:, 0]
    k0, r0 = _wrap(q0[:, 0])
    k1, r1 = _wrap(q1[:, 0])
    crossed = k1 != k0
    step = np.sign(b)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_first = np.where(crossed, (step - r0) / b, length)           # leaves tile k0
        s_last = np.where(crossed, length - (r1 + step) / b, length)   # enters tile k1
    s_first = np.clip(s_first, 0.0, length)
    s_last = np.clip(s_last, s_first, length)
    zero = np.zeros(n)
    pieces = (np.concatenate([ids, ids]),
              np.concatenate([zero, s_last]), np.concatenate([s_first, length]),
              np.concatenate([zero, length]), np.concatenate([r0, r1])[:, None])
    sid, sa, sb, anchor_s, anchor_r = pieces
    tau = _integrate_pieces(geo.control, slope, sid, sa, sb, anchor_s, anchor_r, n)
    return tau + (s_last - s_first) * float(geo.control.mean())


def _tau_polynomial_nd_periodic(term, geo, slope, q0, q1, length):
    """Split each segment at every tile boundary of every axis; integrate each piece exactly.

    The crossings of all segments are gathered in one flat array (one block per
    segment), segments are grouped by their number of crossings M and each
    group is sorted row-wise as an (n, M) array (widths above 16 are padded to
    a power of two with copies of L, which give empty pieces). The tile of a
    piece is read at its mid-point. Cost is O(total crossings).
    """
    n, k = q0.shape
    k0 = np.floor(0.5 * (q0 + 1.0))
    k1 = np.floor(0.5 * (q1 + 1.0))
    counts = np.abs(k1 - k0).astype(np.int64)                 # (N, k)
    per_segment = counts.sum(axis=1)
    worst = int(per_segment.max(initial=0))
    if worst > MAX_TILE_CROSSINGS:
        i = int(per_segment.argmax())
        raise ValueError(
            f"polynomial term {_label(term)}: a segment of length {length[i]:.6g} crosses {worst} tile "
            f"boundaries (half_width {tuple(float(c) for c in geo.C)}), more than MAX_TILE_CROSSINGS = "
            f"{MAX_TILE_CROSSINGS}; use a larger half_width, a shorter max_distance, or tiling 'none'")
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
    return _integrate_pieces(geo.control, slope, sid, sa, sb, np.zeros(sid.size), anchor_r, n)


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

OPTICAL_DEPTH: dict[str, Callable[..., np.ndarray]] = {
    "constant": _tau_constant,
    "cosine": _tau_cosine,
    "polynomial": _tau_polynomial,
    "point": _tau_point,
    "line": _tau_line,
    "sphere": _tau_sphere,
    "height": _tau_height,
    "gaussian": _tau_gaussian,
}
