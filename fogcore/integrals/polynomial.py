"""Tiled Bernstein polynomials of 1 to 3 projections: whole periods counted (1 axis), tile walks (2-3)."""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import numpy as np

from .. import bernstein
from .segments import _cdot, _vec


#: Most tile boundaries one segment may cross for one 2- or 3-axis periodic
#: polynomial term (all axes together). More raises ValueError.
MAX_TILE_CROSSINGS = 4096

# Gauss-Legendre evaluations per batch in the polynomial's general tile walk (memory bound).
_POLY_BATCH_POINTS = 1 << 16


#: Least half_width (scene units) the numpy model resolves. A narrower axis has a period 2 half_width
#: below the float64 ulp of every coordinate above 1e-264, so float64 holds no digit of the tile a point
#: lies in; it also keeps q = x / half_width and q0 + L dq/ds under 1e300 for coordinates and lengths
#: up to 1e12 (q overflowed float64 below 1e-300: RuntimeWarnings, and a render exited 3).
RESOLVED_HALF_WIDTH = 1e-280


def _nested(values):
    return tuple(_nested(v) for v in values) if isinstance(values, list) else values


def resolved(term, least: float):
    """The term as seen where no half_width under ``least`` (scene units) can be resolved.

    A periodic axis that fine averages out along any ray that crosses its tiles: it is dropped and the
    control values are averaged along it (the mean of a Bernstein polynomial over [-1, 1] in one
    variable is the mean of its control values along that axis), so a term with every axis that fine
    is its tile mean (one axis, degree 0, half_width 1). A box that thin (tiling ``none``) is 0 almost
    everywhere: weight 0, its thin half_widths 1. Other terms (and malformed ones, which
    :class:`_PolyGeometry` reports) are returned as they are.
    """
    axes = np.atleast_2d(_vec(term.axes))
    k = axes.shape[0]
    half = _vec(term.half_width)
    control = term.control_array
    if control.ndim != k or half.size not in (1, k):
        return term
    half = np.broadcast_to(half, (k,))
    thin = half < least
    if not thin.any():
        return term
    if term.tiling != "periodic":
        return replace(term, weight=0.0, half_width=tuple(float(c) for c in np.where(thin, 1.0, half)))
    offset = _vec(term.offset)
    offset = np.broadcast_to(offset if offset.size else 0.0, (k,))
    mean = control.mean(axis=tuple(np.flatnonzero(thin)))
    keep = np.flatnonzero(~thin)
    if not keep.size:
        return replace(term, axes=(tuple(float(v) for v in axes[0]),), half_width=(1.0,), offset=(0.0,),
                       control=(float(mean),))
    return replace(term, axes=tuple(tuple(float(v) for v in axes[j]) for j in keep),
                   half_width=tuple(float(half[j]) for j in keep), offset=tuple(float(offset[j]) for j in keep),
                   control=_nested(mean.tolist()))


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
    term = resolved(term, RESOLVED_HALF_WIDTH)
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
    term = resolved(term, RESOLVED_HALF_WIDTH)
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
        # from where the segment enters the box, clipped into it: a segment that misses a thin box far
        # away (q0 ~ 1e151 for half_width 1e-150) put q0 ** degree past float64 (inf times delta 0: NaN)
        enter = [np.clip(q + lo * m, -1.0, 1.0) for q, m in zip(q0, slope)]
        tau = _gl_sum(coeffs, wts, enter, slope, [delta * x for x in xi])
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
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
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
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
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
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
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
