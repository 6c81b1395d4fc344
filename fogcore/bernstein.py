"""Bernstein polynomials on [-1, 1]: evaluation, antiderivative, degree change, power basis.

Conventions (shared by the CPU reference, the editor and the GLSL generator):

* A polynomial of degree ``n`` on one axis is given by its ``n + 1`` Bernstein
  control values ``c_0 .. c_n`` on the interval ``q in [-1, 1]``::

      B(q) = sum_i c_i * binom(n, i) * t^i * (1 - t)^(n - i),   t = (q + 1) / 2.

  ``B(-1) = c_0``, ``B(1) = c_n``; ``min(c) <= B <= max(c)`` on [-1, 1].
* Outside [-1, 1] the same formula is used (polynomial extrapolation); tiling is
  the caller's business (:mod:`fogcore.integrals`).
* Tensor products over ``k`` axes take a ``k``-dimensional control array
  ``c[i_0, ..., i_{k-1}]`` and points of shape ``(..., k)``.
* Every function accepts anything :func:`numpy.asarray` turns into float64 and
  returns float64 arrays; nothing is modified in place.

Numerics (measured for degrees 2..16, random control values in [-1, 1],
error relative to ``max|c|`` against an exact rational evaluation):

* :func:`evaluate` (basis products) and :func:`de_casteljau` are both
  backward stable: error <= ~5e-16 in float64 and <= ~8e-7 in float32 at every
  degree up to 16. De Casteljau uses only convex combinations (GLSL ``mix``,
  n(n+1)/2 of them); it is the better choice for a float32 shader.
* The power basis in ``q`` (:func:`to_power` + :func:`horner`) converts exactly
  in float64 (the entries of :func:`power_matrix` are integers / 2^n), but the
  monomial coefficients can be larger than the control values: ``sum |a_j| <=
  S_n max|c|`` with S_n = 6.5, 13.9, 28.3, 112, 450 for n = 4, 6, 8, 12, 16, and
  Horner's error is ~ eps * S_n. Measured on random curves: float64 <= 1e-14;
  float32 ~2e-7 at n <= 6, ~3e-6 at n = 16 (worst case ~ 3e-5 at n = 16). So
  Horner in q on [-1, 1] is acceptable in GLSL for degree <= 16 (n fma per axis,
  cheapest), de Casteljau is the more accurate one for high degrees.

"""
from __future__ import annotations

from math import comb

import numpy as np

__all__ = [
    "degree", "basis", "evaluate", "de_casteljau", "evaluate_tensor",
    "antiderivative", "derivative", "integral",
    "elevation_matrix", "elevate", "reduction_matrix", "reduce_degree", "reduction_is_exact",
    "power_matrix", "to_power", "horner",
]


def degree(control, axis: int = 0) -> int:
    """Degree of ``control`` along ``axis`` (number of control values minus one)."""
    return np.shape(control)[axis] - 1


# --------------------------------------------------------------------------- evaluation


def _basis_rows(n: int, q: np.ndarray) -> np.ndarray:
    """Basis values of degree n at flat points q (M,), laid out (n + 1, M) for speed."""
    t = 0.5 * (1.0 + q)
    s = 0.5 * (1.0 - q)
    tp = np.empty((n + 1, q.size))
    sp = np.empty((n + 1, q.size))
    tp[0] = 1.0
    sp[0] = 1.0
    for i in range(1, n + 1):
        np.multiply(tp[i - 1], t, out=tp[i])
        np.multiply(sp[i - 1], s, out=sp[i])
    for i in range(n + 1):
        tp[i] *= sp[n - i] * comb(n, i)
    return tp


def basis(n: int, q) -> np.ndarray:
    """The ``n + 1`` Bernstein basis polynomials of degree ``n`` at ``q``.

    Returns shape ``q.shape + (n + 1,)``. Computed as products of powers of
    ``t = (1 + q)/2`` and ``1 - t = (1 - q)/2`` (both formed directly from q, so
    the end values are exact) times the binomial coefficients.
    """
    if n < 0:
        raise ValueError("a Bernstein polynomial needs at least one control value")
    q = np.asarray(q, dtype=np.float64)
    return _basis_rows(n, q.ravel()).T.reshape(q.shape + (n + 1,))


def evaluate(control, q) -> np.ndarray:
    """Value of the 1D Bernstein polynomial ``control`` at ``q`` (any shape)."""
    c = np.asarray(control, dtype=np.float64)
    if c.ndim != 1:
        raise ValueError("evaluate() takes 1D control values; use evaluate_tensor()")
    q = np.asarray(q, dtype=np.float64)
    return (c @ _basis_rows(c.size - 1, q.ravel())).reshape(q.shape)


def de_casteljau(control, q) -> np.ndarray:
    """Value of the 1D Bernstein polynomial at ``q`` by de Casteljau's algorithm.

    Same result as :func:`evaluate`; it is the reference for the shader code:
    ``n`` rounds of ``b_i <- (1 - t) b_i + t b_{i+1}`` (GLSL ``mix``).
    """
    c = np.asarray(control, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    t = (0.5 * (1.0 + q))[..., None]
    b = np.broadcast_to(c, q.shape + c.shape).copy()
    for k in range(c.size - 1, 0, -1):
        b = b[..., :k] + t * (b[..., 1:k + 1] - b[..., :k])
    return b[..., 0]


def evaluate_tensor(control, q) -> np.ndarray:
    """Tensor-product Bernstein polynomial at points ``q`` of shape ``(..., k)``.

    ``control`` has ``k`` dimensions (k = 1, 2 or 3 in practice, any k works);
    returns shape ``q.shape[:-1]``.
    """
    c = np.asarray(control, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    k = c.ndim
    if q.shape[-1] != k:
        raise ValueError(f"points have {q.shape[-1]} coordinates, control has {k} axes")
    lead = q.shape[:-1]
    qf = q.reshape(-1, k)
    # contract the last axis first, then fold the others in: acc has shape c.shape[:j] + (M,)
    acc = c.reshape(-1, c.shape[-1]) @ _basis_rows(c.shape[-1] - 1, qf[:, -1])
    acc = acc.reshape(c.shape[:-1] + (qf.shape[0],))
    for j in range(k - 2, -1, -1):
        bj = _basis_rows(c.shape[j] - 1, qf[:, j])
        folded = acc[..., 0, :] * bj[0]
        for i in range(1, bj.shape[0]):
            folded += acc[..., i, :] * bj[i]
        acc = folded
    return acc.reshape(lead)


# --------------------------------------------------------------------------- calculus


def _along(matrix: np.ndarray, control, axis: int) -> np.ndarray:
    """Apply ``matrix`` (m, n+1) to the control values along ``axis``."""
    c = np.asarray(control, dtype=np.float64)
    out = np.tensordot(matrix, np.moveaxis(c, axis, 0), axes=(1, 0))
    return np.moveaxis(out, 0, axis)


def antiderivative(control, axis: int = 0) -> np.ndarray:
    """Control values (degree n + 1) of ``G(q) = integral from -1 to q of B``, in ``q``.

    ``G(-1) = 0`` and ``G(1) = integral(control)``. With ``t = (q+1)/2``,
    ``dq = 2 dt``, so ``g_j = (2 / (n + 1)) * sum_{i<j} c_i``.
    """
    c = np.moveaxis(np.asarray(control, dtype=np.float64), axis, 0)
    n = c.shape[0] - 1
    g = np.zeros((n + 2,) + c.shape[1:])
    g[1:] = np.cumsum(c, axis=0) * (2.0 / (n + 1))
    return np.moveaxis(g, 0, axis)


def derivative(control, axis: int = 0) -> np.ndarray:
    """Control values (degree n - 1) of ``dB/dq``: ``(n / 2) * (c_{i+1} - c_i)``.

    A degree-0 polynomial has derivative ``[0.0]``.
    """
    c = np.moveaxis(np.asarray(control, dtype=np.float64), axis, 0)
    n = c.shape[0] - 1
    if n == 0:
        return np.moveaxis(np.zeros_like(c), 0, axis)
    return np.moveaxis(0.5 * n * np.diff(c, axis=0), 0, axis)


def integral(control) -> float:
    """``integral over [-1, 1]^k of B dq`` = ``2^k * mean(control)``."""
    c = np.asarray(control, dtype=np.float64)
    return float(2.0 ** c.ndim * c.mean())


# --------------------------------------------------------------------------- degree change


def elevation_matrix(n: int) -> np.ndarray:
    """Matrix E (n+2, n+1): control values of degree n+1 describing the same curve.

    ``e_i = (i / (n+1)) c_{i-1} + (1 - i / (n+1)) c_i``.
    """
    e = np.zeros((n + 2, n + 1))
    for i in range(n + 2):
        a = i / (n + 1)
        if i >= 1:
            e[i, i - 1] = a
        if i <= n:
            e[i, i] = 1.0 - a
    return e


def elevate(control, times: int = 1, axis: int = 0) -> np.ndarray:
    """Raise the degree along ``axis`` by ``times`` without changing the polynomial (exact)."""
    c = np.asarray(control, dtype=np.float64)
    for _ in range(times):
        c = _along(elevation_matrix(c.shape[axis] - 1), c, axis)
    return c


def _gram(n: int) -> np.ndarray:
    """Exact Gram matrix int_0^1 b_i^n b_j^n dt of the degree-n Bernstein basis."""
    g = np.empty((n + 1, n + 1))
    for i in range(n + 1):
        for j in range(n + 1):
            g[i, j] = comb(n, i) * comb(n, j) / ((2 * n + 1) * comb(2 * n, i + j))
    return g


def reduction_matrix(n: int, keep_ends: bool = True) -> np.ndarray:
    """Matrix R (n, n+1): degree n -> n-1, best in L2 over [-1, 1].

    With ``keep_ends`` (and n >= 2) the end values ``c_0`` and ``c_n`` are kept,
    so a periodic tiling stays continuous; the interior values minimise the L2
    error. If the curve is already of degree n-1 the result is exact (it is the
    left inverse of :func:`elevation_matrix` on its range).
    """
    if n < 1:
        raise ValueError("a degree-0 polynomial cannot be reduced")
    e = elevation_matrix(n - 1)           # (n+1, n)
    g = _gram(n)
    if not keep_ends or n < 2:
        return np.linalg.solve(e.T @ g @ e, e.T @ g)
    inner = e[:, 1:-1]                    # interior unknowns
    fixed = np.zeros((n + 1, n + 1))      # c -> part of E c' fixed by the ends
    fixed[:, 0] = e[:, 0]
    fixed[:, n] = e[:, -1]
    rhs = inner.T @ g @ (np.eye(n + 1) - fixed)
    x = np.linalg.solve(inner.T @ g @ inner, rhs)
    r = np.zeros((n, n + 1))
    r[0, 0] = 1.0
    r[-1, n] = 1.0
    r[1:-1] = x
    return r


def reduce_degree(control, axis: int = 0, keep_ends: bool = True) -> np.ndarray:
    """Lower the degree along ``axis`` by one (exact when possible, else L2 best fit).

    See :func:`reduction_matrix`; :func:`reduction_is_exact` tells whether the
    curve is unchanged.
    """
    c = np.asarray(control, dtype=np.float64)
    return _along(reduction_matrix(c.shape[axis] - 1, keep_ends), c, axis)


def reduction_is_exact(control, axis: int = 0, rtol: float = 1e-12) -> bool:
    """True if reducing the degree along ``axis`` does not change the polynomial."""
    c = np.asarray(control, dtype=np.float64)
    if c.shape[axis] < 2:
        return False
    back = elevate(reduce_degree(c, axis), 1, axis)
    scale = max(float(np.max(np.abs(c))), 1e-300)
    return bool(np.max(np.abs(back - c)) <= rtol * scale)


# --------------------------------------------------------------------------- power basis


def power_matrix(n: int) -> np.ndarray:
    """Matrix M (n+1, n+1) with ``a = M @ c``: ``B(q) = sum_j a_j q^j`` (monomials in q).

    Entries are integers / 2^n, exact in float64 for n <= 50.
    """
    p = np.polynomial.polynomial
    m = np.zeros((n + 1, n + 1))
    for i in range(n + 1):
        poly = p.polymul(p.polypow([1.0, 1.0], i), p.polypow([1.0, -1.0], n - i))
        m[: poly.size, i] = comb(n, i) * poly / 2.0 ** n
    return m


def to_power(control) -> np.ndarray:
    """Monomial coefficients in q along every axis: ``a[j0, j1, ..]`` of ``q0^j0 q1^j1 ..``."""
    a = np.asarray(control, dtype=np.float64)
    for ax in range(a.ndim):
        a = _along(power_matrix(a.shape[ax] - 1), a, ax)
    return a


def horner(coeffs, q) -> np.ndarray:
    """``sum_j coeffs[j] q^j`` by Horner's rule (1D coefficients from :func:`to_power`)."""
    a = np.asarray(coeffs, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    out = np.full(q.shape, a[-1])
    for aj in a[-2::-1]:
        out = out * q + aj
    return out
