"""The truth both path-tracer tests compare with: exp(-tau) along a camera's rays, split in its two errors.

``exact``: the closed-form optical depth of the design (``FogDesign.optical_depth``)
along the part of each ray inside the baked box; ``gridded``: the integral
of the baked grid as a renderer sees it (trilinear between cell centres,
clamped at the faces), by dense quadrature. ``exp(-exact) - exp(-gridded)``
is the grid's resolution error, ``render - exp(-gridded)`` the renderer's
Monte Carlo noise (and any bias).
"""
from __future__ import annotations

import numpy as np
from scipy.ndimage import map_coordinates


def clip_to_box(origins, directions, lo, hi):
    """Entry and exit points of rays (N, 3) through the box [lo, hi]; rays that miss get a zero segment."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (lo - origins) / directions
        t1 = (hi - origins) / directions
    near = np.nanmax(np.where(np.isfinite(t0), np.minimum(t0, t1), -np.inf), axis=1)
    far = np.nanmin(np.where(np.isfinite(t0), np.maximum(t0, t1), np.inf), axis=1)
    near = np.maximum(near, 0.0)
    far = np.maximum(far, near)
    return origins + near[:, None] * directions, origins + far[:, None] * directions


def gridded_optical_depth(density_zyx, lo, hi, starts, ends, steps=256):
    """Midpoint-rule integral of the trilinear grid (values at cell centres, clamped) along each segment."""
    nz, ny, nx = density_zyx.shape
    cell = (np.asarray(hi) - np.asarray(lo)) / np.array([nx, ny, nz])
    s = (np.arange(steps) + 0.5) / steps
    points = starts[:, None, :] + s[None, :, None] * (ends - starts)[:, None, :]       # (N, steps, 3)
    index = (points - lo) / cell - 0.5                                                  # x, y, z in cells
    values = map_coordinates(density_zyx.astype(np.float64),
                             [index[..., 2].ravel(), index[..., 1].ravel(), index[..., 0].ravel()],
                             order=1, mode="nearest").reshape(points.shape[:2])
    return values.mean(axis=1) * np.linalg.norm(ends - starts, axis=1)


def block_means(image, block):
    """(H, W) -> (H / block, W / block) averages."""
    h, w = image.shape
    return image.reshape(h // block, block, w // block, block).mean(axis=(1, 3))


def compare(design, density_zyx, lo, hi, origins, directions, render, block, sub):
    """Errors per block of pixels: (total, grid, noise) arrays, each ``render``-shaped / block.

    ``origins``/``directions`` (H, W, sub, 3): ``sub`` rays spread over each pixel (its box filter).
    """
    h, w = render.shape
    o, d = origins.reshape(-1, 3), directions.reshape(-1, 3)
    a, b = clip_to_box(o, d, np.asarray(lo, float), np.asarray(hi, float))
    exact = np.exp(-design.optical_depth(a, b)).reshape(h, w, sub).mean(axis=2)
    gridded = np.exp(-gridded_optical_depth(density_zyx, lo, hi, a, b)).reshape(h, w, sub).mean(axis=2)
    return (block_means(render - exact, block), block_means(gridded - exact, block),
            block_means(render - gridded, block), block_means(exact, block))
