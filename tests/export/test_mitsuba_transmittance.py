"""Mitsuba 3 renders density.vol as an absorbing medium: its transmittance matches exp(-tau) of the closed form."""
from __future__ import annotations

import numpy as np

from fogcore.export import volume
from fogcore.export.grid import BakeGrid
from transmittance import compare

BOUNDS = ((-0.8, -0.6, -0.7), (0.9, 0.7, 0.75))
W, H, SPP, BLOCK, SUB = 64, 48, 64, 16, 3


def test_mitsuba_transmittance_through_density_vol(tmp_path, blob):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    grid = BakeGrid(BOUNDS, (32, 32, 32))
    volume.export_volume(blob, tmp_path, grid, formats=("npy", "vol"))
    lo, hi = grid.lo, grid.hi
    box = mi.ScalarTransform4f(grid.box_to_world().tolist())
    cube = mi.ScalarTransform4f.translate(((lo + hi) / 2).tolist()) @ mi.ScalarTransform4f.scale(((hi - lo) / 2).tolist())
    scene = mi.load_dict({
        "type": "scene",
        "integrator": {"type": "volpath", "max_depth": 64},
        "sensor": {"type": "orthographic",
                   # looking down -z at the box; the film spans 2.2 x 1.65 scene units (x by y)
                   "to_world": mi.ScalarTransform4f.look_at(origin=[0.05, 0.05, 3.0], target=[0.05, 0.05, 0.0],
                                                            up=[0, 1, 0]) @ mi.ScalarTransform4f.scale([1.1, 1.1, 1]),
                   "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "box"},
                            "pixel_format": "luminance"},
                   "sampler": {"type": "independent", "sample_count": SPP, "seed": 7}},
        "white": {"type": "constant", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}},
        "fog_box": {"type": "cube", "to_world": cube, "bsdf": {"type": "null"},
                    "interior": {"type": "heterogeneous",
                                 "sigma_t": {"type": "gridvolume", "filename": str(tmp_path / "density.vol"),
                                             "to_world": box},
                                 "albedo": 0.0, "scale": 1.0}},
    })
    render = np.array(mi.render(scene, spp=SPP), dtype=np.float64).reshape(H, W)

    # the same rays, from Mitsuba's own sensor: SUB x SUB per pixel over its box filter
    sensor = scene.sensors()[0]
    u = (np.arange(SUB) + 0.5) / SUB
    origins = np.empty((H, W, SUB * SUB, 3))
    directions = np.empty_like(origins)
    for j in range(H):
        for i in range(W):
            for s, (du, dv) in enumerate((a, b) for a in u for b in u):
                ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f((i + du) / W, (j + dv) / H), mi.Point2f(0.5, 0.5))
                origins[j, i, s], directions[j, i, s] = ray.o, ray.d
    npy = np.load(tmp_path / "density.npy")
    total, grid_error, noise, exact = compare(blob, npy, lo, hi, origins, directions, render, BLOCK, SUB * SUB)
    sigma = np.sqrt(exact * (1 - exact) / (SPP * BLOCK * BLOCK))   # each sample is 0 or 1 (absorbed or through)
    print(f"\nmitsuba: max |total| {abs(total).max():.4f}, grid {abs(grid_error).max():.4f}, "
          f"noise {abs(noise).max():.4f} (sigma per block <= {sigma.max():.4f})")
    assert exact.min() < 0.6 and exact.max() > 0.99            # dense fog and clear sky both in the picture
    assert abs(total).max() < 0.02
    assert abs(noise).max() < 5 * sigma.max() + 1e-3            # the rest is Monte Carlo noise, not bias
