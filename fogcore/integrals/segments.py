"""Segments in blocks of coordinate rows, and the small vector helpers every family uses."""
from __future__ import annotations

import numpy as np



#: Segments per block (rows kept in cache while every term is integrated).
BLOCK = 16384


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
    if n <= BLOCK:
        return kernel(_Segments.from_rows(O, P))
    out = np.empty(n)
    for lo in range(0, n, BLOCK):
        hi = min(lo + BLOCK, n)
        out[lo:hi] = kernel(_Segments.from_rows(O[lo:hi], P[lo:hi]))
    return out
