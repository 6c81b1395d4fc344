"""Point, line and sphere potentials, ``w / (c + d e(x))``: the shared atan / artanh form."""
from __future__ import annotations

import numpy as np

from .segments import _cdot, _cross_const, _dot, _g_at, _perp, _rdot, _reject, _unit_axis, _vec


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



#: Largest |density| a potential takes (1/length), as the height fog saturates at exp(700): its peak
#: w / c exceeds float64 for c < |w| / 1.8e308 (c = 5e-324 gave inf and an overflow warning). Any
#: segment longer than 1e-280 through such a peak is opaque (tau 1e10), and the cap times the longest
#: segment within the bounds (4e9) stays finite. A sphere's core, of density w / c, is capped in its
#: optical depth too; the atan forms need no cap (pi w / sqrt(c d) through a point, finite for c > 0).
DENSITY_CAP = 1e290


def _potential(term, e):
    """``w / (c + d e)`` for the excess ``e`` >= 0 (squared distance), |value| at most :data:`DENSITY_CAP`."""
    w = float(term.weight)
    return w / np.maximum(float(term.c) + float(term.d) * e, _floor(w))


def _floor(w: float) -> float:
    """The least denominator of a potential of weight ``w``: ``|w| / DENSITY_CAP``."""
    return abs(w) / DENSITY_CAP


def _density_point(term, x):
    r = _vec(x) - _vec(term.center)
    return _potential(term, _dot(r, r))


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
    return _potential(term, _line_dist2(term, x))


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
    return _potential(term, np.maximum(_dot(r, r) - float(term.radius) ** 2, 0.0))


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
        # A piece's length is gb - ga (g1 from P keeps a piece ending at P exact on a long
        # segment), except for a piece that is the whole segment: its length is L. g0 and g1
        # are distances from the centre, and a short segment far from it lost its length in
        # g1 - g0 (3e-8 relative for 1e-9 at distance 1).
        L = seg.L
        inside = crosses & (g0 >= neg_xc) & (g1 <= xc)
        core = max(c, _floor(w))                      # the core's density w / c, capped (_potential)
        tau = np.where(inside, L, np.maximum(np.minimum(g1, xc) - np.maximum(g0, neg_xc), 0.0)) / core   # interior
        before = np.maximum(np.minimum(g1, neg_xc), g0)                              # side before the core
        after = np.minimum(np.maximum(g0, xc), g1)                                   # side after it
        for dl, ga, gb in ((np.where(g1 <= neg_xc, L, before - g0), g0, before),
                           (np.where(g0 >= xc, L, g1 - after), after, g1)):
            tau += _inverse_quadratic(dl, excess(ga), excess(gb), ga, gb, c, d, r2)
        return seg.finish(w, tau)
    return kernel
