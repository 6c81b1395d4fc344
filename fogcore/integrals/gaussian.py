"""The gaussian blob: erf / erfc forms, and a series for short segments."""
from __future__ import annotations

import numpy as np
from scipy import special

from .segments import _perp, _rdot, _vec


#: |t| beyond which exp(-t^2) is exactly 0 in float64 (exp(-745.2) is the smallest subnormal): distances
#: are clipped to ``_T_ZERO`` sigma sqrt 2 before they are divided by it, which changes no result and keeps
#: every quotient finite for any sigma > 0 (sigma = 5e-324 divided 1.0 to inf; sigma^2 underflowed to 0
#: below 1e-162, and r^2 / 0 gave inf, 0 / 0 NaN at the centre).
_T_ZERO = 40.0


def _scaled(distance, s):
    """``distance / s`` (s = sigma sqrt 2 > 0) with ``|distance|`` clipped to ``_T_ZERO s`` first."""
    lim = _T_ZERO * s
    return np.clip(distance, -lim, lim) / s


def _length(x, y, z):
    """|(x, y, z)| by hypot: no square underflows (a distance of 1e-300 stays 1e-300, as r . r gave 0)."""
    return np.hypot(np.hypot(x, y), z)


def _density_gaussian(term, x):
    r = _vec(x) - _vec(term.center)
    t = _scaled(_length(r[:, 0], r[:, 1], r[:, 2]), float(term.sigma) * np.sqrt(2.0))
    return float(term.weight) * np.exp(-(t * t))


#: Beyond this |t| erfc underflows towards subnormals; one-sided pieces there use erfcx.
_ERFC_SAFE = 25.0


def _gauss_integral(ta, tb, delta, hp):
    """``exp(-hp) * integral from ta to tb of exp(-t^2) dt`` for ta <= tb, stably.

    ``delta`` is ``tb - ta`` as the caller knows it exactly (the segment's length, scaled): not
    the difference of the two rounded ends, which for a short interval far from 0 has lost its
    digits (1e-7 relative for a segment 1e-9 long one sigma out).
    Short intervals use the mid-point Taylor series (to delta^5). Otherwise,
    with E(t) = erfc(|t|) (no cancellation in either tail): intervals on one
    side of 0 take ``erfc(a) - erfc(b)`` (a < b their distances from 0),
    straddling ones ``(2 - erfc(|ta|)) - erfc(tb)`` (= erf(tb) - erf(ta)).
    Far out on one side (a > 25, where erfc(a) < 1e-270) the exponent is
    folded in through erfcx instead, so nothing underflows before it must.
    """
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
    s = float(term.sigma) * np.sqrt(2.0)             # > 0 (a subnormal sigma too); nothing divides 1 by it
    centre = _vec(term.center)

    def kernel(seg):
        n, u = seg.n, seg.u
        q, qe = seg.relative(centre)
        g0, g1 = _rdot(q, u, n), _rdot(qe, u, n)      # g1 from P: exact near P on long segments
        perp = _perp(q, g0, u)
        h = _scaled(_length(*perp), s)
        # Clipping at _T_ZERO changes nothing: ends beyond it add erfc(40) = 0, a closest approach beyond
        # it has exp(-hp) = 0; a segment longer than 2 _T_ZERO s is never "short" either way.
        tau = _gauss_integral(_scaled(g0, s), _scaled(np.maximum(g1, g0), s),
                              np.minimum(seg.L, 2.0 * _T_ZERO * s) / s, h * h)
        tau *= s
        return seg.finish(w, tau)
    return kernel
