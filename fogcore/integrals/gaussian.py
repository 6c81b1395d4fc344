"""The gaussian blob: erf / erfc forms, and a series for short segments."""
from __future__ import annotations

import numpy as np
from scipy import special

from .segments import _dot, _perp, _rdot, _vec


def _density_gaussian(term, x):
    r = _vec(x) - _vec(term.center)
    return float(term.weight) * np.exp(-_dot(r, r) / (2.0 * float(term.sigma) ** 2))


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
    sigma = float(term.sigma)
    scale = 1.0 / (sigma * np.sqrt(2.0))
    centre = _vec(term.center)

    def kernel(seg):
        n, u = seg.n, seg.u
        q, qe = seg.relative(centre)
        g0, g1 = _rdot(q, u, n), _rdot(qe, u, n)      # g1 from P: exact near P on long segments
        perp = _perp(q, g0, u)
        hp = _rdot(perp, perp, n) * scale * scale
        tau = _gauss_integral(g0 * scale, np.maximum(g1, g0) * scale, seg.L * scale, hp)
        tau *= sigma * np.sqrt(2.0)
        return seg.finish(w, tau)
    return kernel
