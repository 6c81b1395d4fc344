"""The adaptive method's rule: where f can be interpolated from a lattice and where it must be computed.

The renderer's ``adaptive`` method (``fogcore/render/shaders/composite.frag``, ``FOG_ADAPTIVE``)
and the CPU reference (:func:`fogcore.reference.adaptive_from_depth`) both follow this module;
the numpy functions here *are* the rule, the GLSL is its float32 transcription.

**Lattice.** With a step s (2, 4 or 8 pixels), lattice node i in [0, n) sits at pixel column
``s i``, ``n = (W - 1) // s + 2`` (:func:`lattice_size`), the same for rows: the nodes span the image,
the last one beyond the last pixel. A node holds the exact closed form along its own ray, to the depth
of pixel ``min(s i, W - 1)`` (:func:`lattice_pixels`), and C_fog along that ray: the pixel method's f
at every node inside the image. Pixel x lies in cell ``i = x // s``, between nodes i and i + 1, at
``t = (x - s i) / s`` (:func:`cells`); every cell is the s x s pixels [s i, s i + s) (cut by the
image's edge), so the composite interpolates f and C_fog(u) from four fetches and the cell pass reads
each pixel once.

**Test** (:func:`cell_test`, :func:`refine_cells`). A *cell* is refined, all its pixels computed
exactly by the closed form (the pixel method's), unless it passes two tests; every pixel of a cell
that passes takes the bilinear interpolation f_lin = sum_k w_k f_k of the cell's four corners.

1. *Smooth fog* (from the lattice alone): its four corners all hit geometry or all see the sky, and
   the curvature estimate ``E = max over the corners of (|d2x f| + |d2y f|) / 8 <= tolerance``, where
   d2x f is the lattice's second difference f_{i-1} - 2 f_i + f_{i+1} along x at the corner (its
   neighbour repeated at the lattice's edge), d2y the same along y. (A test on the corners' spread
   alone, max f_k - min f_k, is not enough: a ridge of fog between two lattice rows leaves the four
   corners equal; the second differences of the neighbouring samples see it.) The same estimate of
   each channel of C_fog, which the composite interpolates from the lattice too, must be within the
   tolerance: a sharp glow towards the sun (exponent 3000, a sun disc some twenty pixels wide) was
   otherwise interpolated across its peak, 2 to 7 levels of 255 off the pixel method, with f smooth.
2. *One surface* (from every pixel's depth): each pixel of the cell hits geometry exactly when the
   corners do, and its inverse view depth g = 1 / z agrees with the corners' bilinear
   g_lin = sum_k w_k g_k within ``DEPTH_TOLERANCE`` relative (``|g - g_lin| <= eps g``). On a plane,
   1 / z is affine in window coordinates, so its bilinear interpolation is exact and the test
   passes; a depth discontinuity inside the cell (a silhouette, a thin pole the corners miss) fails it.
   (The GPU reads g from the scene pass's colour alpha, a half float: 5e-4 relative, well inside
   the tolerance; the CPU reference computes it in float64.)

Whole cells are refined (not single pixels) so that the refinement pass draws only their quads:
llvmpipe shades every 4 x 4 block a triangle covers, masked or not (a depth or stencil test that
fails everywhere still costs the whole shader), so per-pixel masks save nothing there.

**Bound.** A refined pixel is exact (up to float32, as the pixel method). A kept pixel lies on the
corners' surface (test 2), where f is a smooth function of the window position (and C_fog, a function
of the direction alone, is smooth everywhere: what follows holds for each of its channels, whose error
enters the final colour times 1 - f <= 1). Bilinear
interpolation on a cell of width h errs by at most ``h^2 / 8 (max |f_xx| + max |f_yy|)`` over the cell
(the classical bound; the bilinear form reproduces f_xy exactly), and each second difference is
h^2 f'' at some point of its 2h span (mean value theorem), so::

    |f - f_lin| <= E + h^2 / 8 (variation of f_xx and f_yy over the 3 x 3 cells around it)
               <= tolerance + (that variation)

So a kept pixel is within ``tolerance`` of the pixel method up to how much f's second derivatives
change within a few cells. What the lattice cannot see is a feature it aliases: one narrower than
about two cells (a point potential a few pixels wide, a cosine whose wavelength projects to fewer than
2 s pixels) that every sample misses, or whose samples happen to fall on a straight line. Measured
(``tests/render/test_adaptive.py``: |f - f_pixel| over every pixel, float64, for every family and the
figure designs, on the default camera and a random one, at 320x240 and 301x229 with step 4, and steps
2 and 8): at most 0.90/255 with the default tolerance 1/1024 (1/512 reaches 1.9/255). At 96x72
the default design's sky shows the limit: a cosine bank of 4-5 pixels per period, 3.2/255.

The cost: the lattice is 1 / s^2 of the pixels' closed forms; the refined cells (silhouettes and steep
fog, 7-9 % of them in the benchmark's frames) pay the closed form at each of their pixels.

**When the lattice pays** (:func:`lattice_pays`). Its passes cost about two full-screen passes of their
own (the cell test reads every pixel's depth; the interpolation replaces the final pass and fetches
the lattice), whatever the design. A closed form cheaper than that (a polynomial or two, a constant)
costs less evaluated at every pixel, so the adaptive method does that instead: the pixel method's
frame exactly, every pixel refined. The choice is by the design's closed form per texel as the
generated GLSL counts it (:mod:`fogcore.shader.glsl_cost`), weighted by what llvmpipe pays per
operation (:func:`texel_cost`), against :data:`LATTICE_MIN_COST`; it depends on the design's
structure only, so it does not flicker as values change. Measured on llvmpipe (one interleaved
run, ``fogdesign bench``'s scene at 800x600): figure 7 (cost 178) is faster per pixel, figure 6
(304), figure 8 (384) and mix16 (1904) with the lattice. ``RenderSettings.adaptive_lattice =
"always"`` takes the lattice whatever the cost (the tests of the rule above).
"""
from __future__ import annotations

import numpy as np

__all__ = ["lattice_size", "lattice_pixels", "cells", "cell_test", "refine_cells", "keep_mask", "interpolate",
           "texel_cost", "lattice_pays", "DEPTH_TOLERANCE", "LATTICE_MIN_COST"]

#: Largest relative difference |g - g_lin| / g between a pixel's inverse view depth and the bilinear
#: one of its cell's corners for the pixel to count as on the corners' surface.
DEPTH_TOLERANCE = 1.0 / 256.0


#: The closed form's weighted operation count per texel (:func:`texel_cost`) from which the lattice
#: costs less than evaluating every pixel (between figure 7's 178 and figure 6's 304, module docstring).
LATTICE_MIN_COST = 250.0

#: What one operation of each kind costs on llvmpipe, in additions: a transcendental call (exp, log,
#: atan: a polynomial of some twenty operations) and a division (a reciprocal and a refinement).
_WEIGHTS = {"transcendental": 20.0, "divisions": 8.0, "multiplies": 1.0, "additions": 1.0, "selects": 1.0}


def texel_cost(counts: dict) -> float:
    """The weighted operation count of one texel's closed form (``counts``: a
    :func:`fogcore.shader.glsl_cost.family_counts` entry's ``per_term``)."""
    return float(sum(weight * counts.get(kind, 0) for kind, weight in _WEIGHTS.items()))


def lattice_pays(structure_key) -> bool:
    """Whether the adaptive method's lattice costs less than the closed form at every pixel, for the
    design structure ``structure_key`` (a FogShader's ``description.key``; module docstring)."""
    from .shader.glsl_cost import texel_counts

    return texel_cost(texel_counts(structure_key)) >= LATTICE_MIN_COST


def _lattice_count(n_pixels: int, step: int) -> int:
    return (n_pixels - 1) // step + 2


def lattice_size(image_size, step: int) -> tuple[int, int]:
    """(columns, rows) of the lattice of an image of ``image_size`` (w, h) with ``step``."""
    return _lattice_count(int(image_size[0]), step), _lattice_count(int(image_size[1]), step)


def lattice_pixels(n_pixels: int, step: int) -> np.ndarray:
    """The pixel whose depth each lattice node along one axis takes: ``min(step i, n_pixels - 1)``."""
    return np.minimum(step * np.arange(_lattice_count(n_pixels, step)), n_pixels - 1)


def cells(n_pixels: int, step: int):
    """Per pixel along one axis: (the cell's first node i0, its second i1, the weight t of i1)."""
    x = np.arange(n_pixels)
    i0 = x // step
    return i0, i0 + 1, (x - step * i0) / step


def _corners(values: np.ndarray, width: int, height: int, step: int):
    """The four corner values (00, 10, 01, 11: x then y) per pixel of a (rows, columns) lattice
    array, and the bilinear weights, each (height, width)."""
    i0, i1, tx = cells(width, step)
    j0, j1, ty = cells(height, step)
    corners = [values[np.ix_(j, i)] for j, i in ((j0, i0), (j0, i1), (j1, i0), (j1, i1))]
    tx, ty = tx[None, :], ty[:, None]
    weights = [(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty]
    exact = (tx == 0) & (ty == 0)
    return corners, weights, exact


def interpolate(lattice_values: np.ndarray, image_size, step: int) -> np.ndarray:
    """The bilinear interpolation (h, w) of a (rows, columns) lattice array over the image."""
    corners, weights, _ = _corners(np.asarray(lattice_values, dtype=np.float64), int(image_size[0]),
                                   int(image_size[1]), step)
    return sum(w * c for w, c in zip(weights, corners))


def _second_differences(values: np.ndarray) -> np.ndarray:
    """(|d2x| + |d2y|) / 8 of a (rows, columns) lattice array, edges repeated."""
    p = np.pad(values, 1, mode="edge")
    d2x = np.abs(p[1:-1, :-2] - 2.0 * values + p[1:-1, 2:])
    d2y = np.abs(p[:-2, 1:-1] - 2.0 * values + p[2:, 1:-1])
    return (d2x + d2y) / 8.0


def _curvature(lattice_f, lattice_c=None) -> np.ndarray:
    """The curvature estimate per node (rows, columns): of f, and where ``lattice_c`` (rows, columns,
    channels) is given the largest of it and of each C_fog channel's."""
    e = _second_differences(np.asarray(lattice_f, dtype=np.float64))
    if lattice_c is not None:
        c = np.asarray(lattice_c, dtype=np.float64)
        for k in range(c.shape[-1]):
            e = np.maximum(e, _second_differences(c[..., k]))
    return e


def cell_test(lattice_f, lattice_g, tolerance: float, lattice_c=None) -> np.ndarray:
    """True per cell (rows - 1, columns - 1) where the cell is *smooth* (module
    docstring): its corners agree on sky or geometry, and the curvature estimate of f (and of each
    channel of C_fog, ``lattice_c`` (rows, columns, 3), where given) is at most ``tolerance``. Cell
    (j, i) has the corners (j, i), (j, i + 1), (j + 1, i), (j + 1, i + 1)."""
    f = np.asarray(lattice_f, dtype=np.float64)
    g = np.asarray(lattice_g, dtype=np.float64)
    rows, cols = f.shape
    j, i = np.arange(rows - 1), np.arange(cols - 1)
    j1, i1 = j + 1, i + 1
    pick = lambda a: [a[np.ix_(jj, ii)] for jj, ii in ((j, i), (j, i1), (j1, i), (j1, i1))]
    gc, ec = pick(g > 0), pick(_curvature(f, lattice_c))
    same_class = np.logical_and.reduce(gc) | ~np.logical_or.reduce(gc)
    return same_class & (np.maximum.reduce(ec) <= tolerance)


def refine_cells(lattice_f, lattice_g, pixel_g, step: int, tolerance: float,
                 depth_tolerance: float = DEPTH_TOLERANCE, lattice_c=None) -> np.ndarray:
    """True per cell (rows - 1, columns - 1) that is refined (module docstring, the test).

    ``lattice_f``, ``lattice_g``: (rows, columns) f and inverse view depth (0: sky) at the lattice
    nodes (g: that of the node's depth pixel, :func:`lattice_pixels`); ``pixel_g`` (h, w) every pixel's
    inverse view depth (0: sky); ``lattice_c`` (rows, columns, 3) C_fog at the nodes, or None for a fog
    colour that is the same everywhere. Arrays in one orientation (row 0 at the bottom or top, the same
    for all).
    """
    pixel_g = np.asarray(pixel_g, dtype=np.float64)
    height, width = pixel_g.shape
    smooth = cell_test(lattice_f, lattice_g, tolerance, lattice_c)
    gc, weights, _ = _corners(np.asarray(lattice_g, dtype=np.float64), width, height, step)
    g_lin = sum(w * g for w, g in zip(weights, gc))
    fails = ((gc[0] > 0) != (pixel_g > 0)) | (np.abs(pixel_g - g_lin) > depth_tolerance * pixel_g)
    i0, _, _ = cells(width, step)
    j0, _, _ = cells(height, step)
    index = (j0[:, None] * smooth.shape[1] + i0[None, :]).reshape(-1)
    failed = np.bincount(index, weights=fails.reshape(-1), minlength=smooth.size).reshape(smooth.shape) > 0
    return ~smooth | failed


def keep_mask(lattice_f, lattice_g, pixel_g, step: int, tolerance: float,
              depth_tolerance: float = DEPTH_TOLERANCE, lattice_c=None) -> np.ndarray:
    """True where a pixel takes the lattice's bilinear f (its cell is not refined), (h, w)."""
    pixel_g = np.asarray(pixel_g)
    height, width = pixel_g.shape
    refined = refine_cells(lattice_f, lattice_g, pixel_g, step, tolerance, depth_tolerance, lattice_c)
    i0, _, _ = cells(width, step)
    j0, _, _ = cells(height, step)
    return ~refined[np.ix_(j0, i0)]
