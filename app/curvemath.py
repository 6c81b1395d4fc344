"""Bernstein curves for the polynomial editor: evaluation on [-1, 1], tiling, degree change.

Uses :mod:`fogcore.bernstein` when it provides what is needed, else these numpy
versions (same definitions as the design format: control values on [-1, 1]).
"""
from __future__ import annotations

from math import comb

import numpy as np


def evaluate(control, q) -> np.ndarray:
    """B(q) for a 1-D control vector at q in [-1, 1] (array)."""
    c = np.asarray(control, dtype=np.float64)
    n = len(c) - 1
    t = (np.asarray(q, dtype=np.float64) + 1.0) / 2.0
    if n == 0:
        return np.full_like(t, c[0])
    i = np.arange(n + 1)
    basis = np.array([comb(n, k) for k in i]) * t[..., None] ** i * (1.0 - t[..., None]) ** (n - i)
    return basis @ c


def tiled(control, q, tiling: str) -> np.ndarray:
    """The tiled curve at any q: periodic with period 2, or 0 outside [-1, 1]."""
    q = np.asarray(q, dtype=np.float64)
    if tiling == "periodic":
        return evaluate(control, np.mod(q + 1.0, 2.0) - 1.0)
    inside = (q >= -1.0) & (q <= 1.0)
    return np.where(inside, evaluate(control, np.clip(q, -1, 1)), 0.0)


def evaluate_2d(control, q0, q1) -> np.ndarray:
    """Tensor-product B(q0, q1) on a grid: q0 (M,), q1 (N,) -> (M, N)."""
    c = np.asarray(control, dtype=np.float64)
    b0 = _basis(c.shape[0] - 1, q0)
    b1 = _basis(c.shape[1] - 1, q1)
    return b0 @ c @ b1.T


def _basis(n, q):
    t = (np.asarray(q, dtype=np.float64) + 1.0) / 2.0
    i = np.arange(n + 1)
    return np.array([comb(n, k) for k in i]) * t[:, None] ** i * (1.0 - t[:, None]) ** (n - i)


def elevation_matrix(n: int) -> np.ndarray:
    """E (n+2, n+1): control values of degree n+1 = E @ those of degree n (same curve)."""
    e = np.zeros((n + 2, n + 1))
    for i in range(n + 2):
        a = i / (n + 1)
        if i - 1 >= 0:
            e[i, i - 1] = a
        if i <= n:
            e[i, i] = 1.0 - a
    return e


def elevate(control, axis: int = 0) -> np.ndarray:
    """One degree more along ``axis``, exactly the same polynomial."""
    c = np.asarray(control, dtype=np.float64)
    e = elevation_matrix(c.shape[axis] - 1)
    return np.moveaxis(np.tensordot(e, np.moveaxis(c, axis, 0), axes=1), 0, axis)


def reduce(control, axis: int = 0) -> np.ndarray:
    """One degree less along ``axis``: the least-squares inverse of elevation (exact when possible)."""
    c = np.asarray(control, dtype=np.float64)
    n = c.shape[axis] - 1
    if n == 0:
        return c
    e = elevation_matrix(n - 1)
    pinv = np.linalg.pinv(e)
    out = np.moveaxis(np.tensordot(pinv, np.moveaxis(c, axis, 0), axes=1), 0, axis)
    # Keep the ends where they were (so a seamless tiling stays seamless).
    first = [slice(None)] * c.ndim
    last = [slice(None)] * c.ndim
    first[axis], last[axis] = 0, -1
    out[tuple(first)] = c[tuple(first)]
    out[tuple(last)] = c[tuple(last)]
    return out


def is_exact_reduction(control, axis: int = 0, tol: float = 1e-9) -> bool:
    """Whether reducing the degree along ``axis`` keeps the curve unchanged."""
    c = np.asarray(control, dtype=np.float64)
    if c.shape[axis] <= 1:
        return False
    back = elevate(reduce(c, axis), axis)
    return bool(np.max(np.abs(back - c)) <= tol * max(1.0, float(np.max(np.abs(c)))))


def to_nested(array) -> tuple:
    """A numpy array as the nested tuple of floats a Polynomial stores."""
    a = np.asarray(array, dtype=np.float64)
    if a.ndim == 1:
        return tuple(float(round(v, 12)) for v in a)
    return tuple(to_nested(row) for row in a)
