"""The CPU reference of the renderer's fog pass (the paper's section 4.2 loop, vectorised).

:func:`fog_texture_from_depth` does, in float64 numpy with
:meth:`fogcore.FogDesign.transmittance`, what :mod:`fogcore.render` does on the
GPU for one frame: for every texel of the fog texture, recover the depth of the
pixel it stands for, unproject it with the inverse view-projection to the world
point P and compute f from the eye to P. The GPU's f must match it within a
float32 tolerance (``tests/render/test_reference.py`` states it).

Sampling rule (shared with ``fogcore/render/shaders/fog_texture.frag``), in GL
orientation (row 0 at the bottom): texel (i, j) of an (fw, fh) texture over a
(W, H) image stands for the pixel ``((2i + 1) W // (2 fw), (2j + 1) H // (2 fh))``
(the one under the texel's centre), read at that pixel's centre. With ``aa``
(the paper's section 4.3 antialiasing), the depth map is averaged down
instead: the world points of the pixels whose centres fall inside the texel are
averaged, and f is ``c f(average point) + (1 - c) f(sky)`` with ``c`` the
fraction of those pixels that hit geometry.

A pixel whose depth is 1 (the far plane, cleared) hit nothing: it is the sky,
taken to lie ``sky_distance`` along its ray, or fully fogged when
``sky_distance`` is null (then f = 1 - max_opacity).

:func:`adaptive_from_depth` is the same for the renderer's ``adaptive`` method: f exactly on the
lattice, the cells to refine by the rule of :mod:`fogcore.adaptive`, bilinear f elsewhere and the
exact f at every pixel of a refined cell.

Arrays given and returned here have row 0 at the **top** of the image, like
:meth:`fogcore.render.FogRenderer.read_image`.
"""
from __future__ import annotations

import numpy as np

__all__ = ["fog_texture_from_depth", "adaptive_from_depth", "unproject", "texel_pixels", "sky_transmittance"]


def texel_pixels(image_size: int, fog_size: int) -> np.ndarray:
    """For each texel index along one axis (GL orientation), the pixel index it samples."""
    j = np.arange(fog_size, dtype=np.int64)
    return np.minimum(((2 * j + 1) * image_size) // (2 * fog_size), image_size - 1)


def unproject(inv_view_proj, px, py, depth, width: int, height: int) -> np.ndarray:
    """World points (..., 3) of pixel centres ``(px, py)`` (GL orientation) at window ``depth`` in [0, 1]."""
    inv = np.asarray(inv_view_proj, dtype=np.float64)
    px = np.asarray(px, dtype=np.float64)
    py = np.asarray(py, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    ndc = np.stack(np.broadcast_arrays((px + 0.5) / width * 2.0 - 1.0, (py + 0.5) / height * 2.0 - 1.0,
                                       depth * 2.0 - 1.0, np.ones_like(depth)), axis=-1)
    clip = ndc @ inv.T
    return clip[..., :3] / clip[..., 3:4]


def sky_transmittance(design, eye, directions, t: float = 0.0) -> np.ndarray:
    """f (N,) along view rays that hit nothing: the sky at ``sky_distance``, or fully fogged."""
    directions = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    still = design.at(t)  # sky_distance and max_opacity as animated at t, as the GPU sees them
    if still.sky_distance is None:
        return np.full(len(directions), max(0.0, 1.0 - still.max_opacity))
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    eye = np.asarray(eye, dtype=np.float64).reshape(1, 3)
    return design.transmittance(eye, eye + unit * still.sky_distance, t)


def fog_texture_from_depth(design, depth, inv_view_proj, eye, t: float = 0.0, aa: bool = False,
                           fog_size=None, march_steps: int | None = None) -> dict:
    """The fog texture of one frame, computed on the CPU.

    Parameters
    ----------
    design : fogcore.FogDesign
    depth : (H, W) array
        Window depth in [0, 1] as the GPU's depth buffer holds it (1 where
        nothing was drawn), row 0 at the top of the image.
    inv_view_proj : (4, 4) array
        Inverse of ``projection @ view`` (row-major, column vectors).
    eye : (3,) array
        The camera position (scene units).
    t : float
        Time (seconds): animation and wind.
    aa : bool
        Average the depth map down to the fog size first (paper section 4.3).
    fog_size : (fw, fh) or None
        Fog texture size; None or ``"full"`` is the depth map's size.
    march_steps : int or None
        Not used by the reference (the closed form is the truth marching is measured against).

    Returns
    -------
    dict
        ``world`` (fh, fw, 3) float64 world points, NaN where no geometry was
        hit; ``transmittance`` (fh, fw) float64 f in [0, 1]; ``coverage``
        (fh, fw) float64 fraction of geometry hits. Row 0 at the top.
    """
    depth = np.asarray(depth, dtype=np.float64)
    height, width = depth.shape
    fw, fh = (width, height) if fog_size in (None, "full") else (int(fog_size[0]), int(fog_size[1]))
    eye = np.asarray(eye, dtype=np.float64).reshape(3)
    gl_depth = depth[::-1]  # GL orientation: row 0 at the bottom
    cx = texel_pixels(width, fw)
    cy = texel_pixels(height, fh)
    centre_x, centre_y = np.meshgrid(cx, cy)  # (fh, fw)
    far_points = unproject(inv_view_proj, centre_x, centre_y, np.ones_like(centre_x, dtype=np.float64),
                           width, height)
    sky_dirs = (far_points - eye).reshape(-1, 3)
    if not aa:
        d = gl_depth[centre_y, centre_x]
        hit = d < 1.0
        world = unproject(inv_view_proj, centre_x, centre_y, d, width, height)
        coverage = hit.astype(np.float64)
    else:
        world, coverage = _average_world(inv_view_proj, gl_depth, fw, fh)
        hit = coverage > 0
        # texels that cover no pixel centre (texture finer than the image) use the pixel under their centre
        empty = np.isnan(coverage)
        if np.any(empty):
            d = gl_depth[centre_y, centre_x]
            w1 = unproject(inv_view_proj, centre_x, centre_y, d, width, height)
            world = np.where(empty[..., None], w1, world)
            coverage = np.where(empty, (d < 1.0).astype(np.float64), coverage)
            hit = coverage > 0
    f = _blend(design, eye, world, hit, coverage, sky_dirs, t)
    world = np.where(hit[..., None], world, np.nan)
    return {"world": world[::-1].copy(), "transmittance": f[::-1].copy(), "coverage": coverage[::-1].copy()}


def _blend(design, eye, world, hit, coverage, sky_dirs, t):
    """f = c f(eye -> world) + (1 - c) f(sky) per entry (shape of ``hit``)."""
    flat_hit = hit.reshape(-1)
    f_hit = np.zeros(flat_hit.size)
    if np.any(flat_hit):
        f_hit[flat_hit] = design.transmittance(eye[None, :], world.reshape(-1, 3)[flat_hit], t)
    f_sky = sky_transmittance(design, eye, sky_dirs.reshape(-1, 3), t)
    c = np.asarray(coverage, dtype=np.float64).reshape(-1)
    return (c * f_hit + (1.0 - c) * f_sky).reshape(hit.shape)


def _pixel_transmittance(design, gl_depth, inv_view_proj, eye, px, py, t, depth_px=None, depth_py=None):
    """The exact f along the rays of pixel positions (px, py) (GL orientation, same shapes) to the depth
    of pixels (depth_px, depth_py) (default the same), and that inverse view depth g (0 for the sky):
    the pixel method's value where both are the same pixel."""
    height, width = gl_depth.shape
    d = gl_depth[py if depth_py is None else depth_py, px if depth_px is None else depth_px]
    hit = d < 1.0
    world = unproject(inv_view_proj, px, py, d, width, height)
    sky_dirs = unproject(inv_view_proj, px, py, np.ones_like(d), width, height) - eye
    f = _blend(design, eye, world, hit, hit.astype(np.float64), sky_dirs, t)
    # clip w of a perspective projection is the view depth
    clip_w = np.concatenate([world, np.ones(world.shape[:-1] + (1,))], axis=-1) @ np.linalg.inv(inv_view_proj)[3]
    g = np.where(hit, 1.0 / np.where(hit, clip_w, 1.0), 0.0)
    return f, g


def adaptive_from_depth(design, depth, inv_view_proj, eye, t: float = 0.0, step: int = 4,
                        tolerance: float = 1.0 / 1024.0, sun=None) -> dict:
    """The adaptive method's f at every pixel, computed on the CPU (float64, :mod:`fogcore.adaptive`).

    ``depth``, ``inv_view_proj``, ``eye``, ``t`` as for :func:`fog_texture_from_depth`; ``step`` and
    ``tolerance`` as the settings' ``adaptive_step`` and ``adaptive_tolerance``; ``sun`` the direction
    towards the sun, for a design's glow (its C_fog at the nodes takes part in the cell test; None: no
    glow, C_fog the same everywhere). Returns
    ``transmittance`` (H, W) f, ``exact`` (H, W) the pixel method's f, ``keep`` (H, W) True where
    f is the lattice's interpolation, and ``refined`` (cell rows, cell columns) the refined cells; row 0
    at the top.
    """
    from . import adaptive

    depth = np.asarray(depth, dtype=np.float64)
    height, width = depth.shape
    eye = np.asarray(eye, dtype=np.float64).reshape(3)
    gl_depth = depth[::-1]
    px, py = np.meshgrid(np.arange(width), np.arange(height))
    exact, g = _pixel_transmittance(design, gl_depth, inv_view_proj, eye, px, py, t)
    xs, ys = adaptive.lattice_pixels(width, step), adaptive.lattice_pixels(height, step)
    nx, ny = np.meshgrid(step * np.arange(len(xs)), step * np.arange(len(ys)))   # the nodes' positions
    dx, dy = np.meshgrid(xs, ys)
    lattice_f, _ = _pixel_transmittance(design, gl_depth, inv_view_proj, eye, nx, ny, t, dx, dy)
    lattice_g = g[np.ix_(ys, xs)]
    lattice_c = None
    still = design.at(t)
    if sun is not None and still.inscattering is not None:
        rays = unproject(inv_view_proj, nx, ny, np.ones(nx.shape), width, height) - eye
        rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
        lattice_c = still.fog_color_along(rays.reshape(-1, 3), sun).reshape(rays.shape)
    refined = adaptive.refine_cells(lattice_f, lattice_g, g, step, tolerance, lattice_c=lattice_c)
    keep = adaptive.keep_mask(lattice_f, lattice_g, g, step, tolerance, lattice_c=lattice_c)
    f = np.where(keep, adaptive.interpolate(lattice_f, (width, height), step), exact)
    return {"transmittance": f[::-1].copy(), "exact": exact[::-1].copy(), "keep": keep[::-1].copy(),
            "refined": refined[::-1].copy(), "lattice": lattice_f[::-1].copy()}


def _average_world(inv_view_proj, gl_depth, fw: int, fh: int):
    """Mean world point of the hit pixels whose centres fall in each texel, and the hit fraction.

    Pixel x belongs to texel floor((x + 0.5) fw / W), i.e. the texel with
    2 i W <= (2x + 1) fw < 2 (i + 1) W. A texel with no pixel gets coverage NaN.
    """
    height, width = gl_depth.shape
    tx = ((2 * np.arange(width) + 1) * fw) // (2 * width)
    ty = ((2 * np.arange(height) + 1) * fh) // (2 * height)
    px, py = np.meshgrid(np.arange(width), np.arange(height))
    hit = gl_depth < 1.0
    world = unproject(inv_view_proj, px, py, gl_depth, width, height)
    world = np.where(hit[..., None], world, 0.0)
    index = (ty[:, None] * fw + tx[None, :]).reshape(-1)
    count = np.bincount(index, minlength=fw * fh).astype(np.float64)
    hits = np.bincount(index, weights=hit.reshape(-1).astype(np.float64), minlength=fw * fh)
    sums = np.stack([np.bincount(index, weights=world[..., k].reshape(-1), minlength=fw * fh)
                     for k in range(3)], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = sums / hits[:, None]
        coverage = np.where(count > 0, hits / np.where(count > 0, count, 1.0), np.nan)
    return mean.reshape(fh, fw, 3), coverage.reshape(fh, fw)
