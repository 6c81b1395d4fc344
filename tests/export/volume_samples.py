"""Designs and helpers shared by the export tests (volumes, Mitsuba, Blender)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"

# A finite fog, smooth enough for a 32^3 grid: a 3-axis polynomial bump (Bernstein controls 0 on the faces
# of its box, so it is continuous there and exactly 0 outside) and a gaussian (0 in float32 beyond ~1.3).
_BUMP = [[[0.0] * 3 for _ in range(3)] for _ in range(4)]
_BUMP[1][1][1], _BUMP[2][1][1], _BUMP[2][1][2] = 3.0, 1.0, 2.0
BLOB = {
    "format": "fogdesign", "version": 1, "name": "blob",
    "terms": [
        {"type": "polynomial", "weight": 2.5, "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
         "half_width": [0.5, 0.4, 0.45], "offset": [0.1, 0.0, -0.1], "control": _BUMP, "tiling": "none"},
        {"type": "gaussian", "weight": 4.0, "center": [-0.3, 0.2, 0.25], "sigma": 0.14},
    ],
}


def centres_by_formula(bounds, resolution):
    """Cell centres (nz, ny, nx, 3), written out from the definition x_i = x0 + (i + 1/2) (x1 - x0) / nx."""
    (x0, y0, z0), (x1, y1, z1) = bounds
    nx, ny, nz = resolution
    out = np.empty((nz, ny, nx, 3))
    for k in range(nz):
        for j in range(ny):
            out[k, j, :, 0] = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
            out[k, j, :, 1] = y0 + (j + 0.5) * (y1 - y0) / ny
            out[k, j, :, 2] = z0 + (k + 0.5) * (z1 - z0) / nz
    return out


def python(*args, timeout=300):
    """Run this Python with ``args`` (the checkout first on its path); assert it exits 0; the finished process."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    result = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                            env=env)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    return result


def read_ply(path) -> dict[str, np.ndarray]:
    """A binary little-endian PLY as the exports write it, read from its header: each vertex property by name
    (float64 columns) and ``"faces"`` (M, 3), triangles."""
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    lines = data[:end].decode("ascii").splitlines()
    assert lines[1] == "format binary_little_endian 1.0", lines[1]
    count = {line.split()[1]: int(line.split()[2]) for line in lines if line.startswith("element ")}
    names = [line.split()[2] for line in lines if line.startswith("property float ")]
    vertices = np.frombuffer(data, "<f4", count["vertex"] * len(names), end).reshape(-1, len(names))
    faces = np.frombuffer(data, [("n", "u1"), ("v", "<i4", 3)], count["face"], end + vertices.nbytes)
    assert np.all(faces["n"] == 3)
    return {**{name: vertices[:, i].astype(np.float64) for i, name in enumerate(names)}, "faces": faces["v"]}


def mitsuba_render(scene_xml, fov_y: float, size: tuple[int, int], spp: int, seed: int = 0,
                   fog: bool = True) -> np.ndarray:
    """An exported Mitsuba scene rendered from its own sensor's place (``fov_y`` degrees, ``size`` =
    (width, height) pixels, a box filter), linear RGB (height, width, 3); ``fog=False`` sets the
    medium's scale to 0 (the scene as lit, without its fog)."""
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    scene = mi.load_file(str(scene_xml))
    if not fog:
        params = mi.traverse(scene)
        params[next(k for k in params.keys() if k.endswith("scale"))] = 0.0
        params.update()
    width, height = size
    sensor = mi.load_dict({"type": "perspective", "fov": fov_y, "fov_axis": "y",
                           "to_world": scene.sensors()[0].world_transform(),
                           "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}}})
    return np.array(mi.render(scene, sensor=sensor, spp=spp, seed=seed))[..., :3]


#: Python for Blender's own interpreter (a script run with ``python``): ``cycles_render(path, width,
#: height, spp, seed=0, fog=True)`` opens an exported .blend and renders it in Cycles, linear RGB
#: (height, width, 3), top row first; ``fog=False`` hides the fog object. A script starts with it.
CYCLES_RENDER = """
import json, sys, numpy as np, bpy
def cycles_render(path, width, height, spp, seed=0, fog=True):
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.cycles.samples = width, height, spp
    scene.cycles.seed = seed
    bpy.data.objects["fog"].hide_render = not fog
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = path + ".exr"
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(height, width, 4)[::-1, :, :3]
"""
