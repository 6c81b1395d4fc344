"""Terms that depend on one projection of x: constant, cosine and height."""
from __future__ import annotations

import numpy as np

from .segments import _cdot, _dot, _vec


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
    return _turns(np.fmod(_dot(x, _vec(term.direction)), lam), lam) + float(term.phase)


def _turns(z, lam: float):
    """``2 pi z / lam`` as ``2 pi (z / lam)``: 2 pi / lam overflowed for lam = 5e-324 (inf times fmod's 0, NaN)."""
    return (2.0 * np.pi) * (z / lam)


#: Largest |k b L / 2| :func:`_kernel_cosine` forms (radians). Past it |sinc| is below 1e-290, so a segment
#: crossing more than 1e289 layers (a wavelength of 1e-300) holds at most 1e-290 of w L: the clip keeps
#: (b L) / wavelength from overflowing and changes tau by less than that.
_SINC_ARG_CAP = 1e290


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
    lim = _SINC_ARG_CAP / np.pi * lam                   # |b L| beyond which the sinc argument is capped
    a = _vec(term.direction)
    phase = float(term.phase)

    def kernel(seg):
        n = seg.n
        b = _cdot(seg.u, a, n)
        mid = [0.5 * (o + p) if a[j] != 0.0 else None for j, (o, p) in enumerate(zip(seg.O, seg.P))]
        arg = _turns(np.fmod(_cdot(mid, a, n), lam), lam)
        arg += phase
        tau = np.cos(arg)
        tau *= seg.L
        tau *= _sinc(0.5 * _turns(np.clip(b * seg.L, -lim, lim), lam))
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

    Where the larger exponent passes :data:`HEIGHT_EXPONENT_CAP` the density is saturated
    (w exp(cap)) on the part of the segment beyond the cap: with hi, lo the end exponents and
    x = hi - lo, that part is (hi - max(lo, cap)) / x of L, the rest the exponential up to the cap:
    ``L exp(cap) (-expm1(-max(cap - lo, 0)) + hi - max(lo, cap)) / x`` in all (L exp(cap) when lo >= cap).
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
        hi = np.maximum(a0, a1)
        top = np.minimum(hi, HEIGHT_EXPONENT_CAP)
        if not seg.all_live:
            top = np.where(seg.live, top, 0.0)          # no overflow warning for L = 0
        capped = hi > HEIGHT_EXPONENT_CAP
        if capped.any():                                # saturated beyond the cap (docstring)
            h, lo = hi[capped], np.minimum(a0, a1)[capped]
            span = h - lo
            below = np.maximum(HEIGHT_EXPONENT_CAP - lo, 0.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                e[capped] = np.where(span > 0.0, (-np.expm1(-below) + (h - np.maximum(lo, HEIGHT_EXPONENT_CAP))) / span,
                                     1.0)
        tau = np.exp(top)
        tau *= seg.L
        tau *= e
        return seg.finish(w, tau)
    return kernel
