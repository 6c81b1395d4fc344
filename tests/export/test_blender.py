"""Blender (Cycles, CPU) renders density.vdb: transmittance against the closed form; the exported .blend renders fog.

Blender runs in a child process (bpy keeps one global state per process)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from volume_samples import SCENES, python
from fogcore.export import volume
from fogcore.export.grid import BakeGrid
from fogcore.scene import load_scene
from transmittance import compare

HERE = Path(__file__).parent
BOUNDS = ((-0.8, -0.6, -0.7), (0.9, 0.7, 0.75))
X0, X1, W, H, SPP, BLOCK, SUB = -1.05, 1.15, 64, 48, 64, 16, 3
Y0, Y1 = 0.05 - (X1 - X0) * H / W / 2, 0.05 + (X1 - X0) * H / W / 2


def test_cycles_transmittance_through_density_vdb(tmp_path, blob):
    grid = BakeGrid(BOUNDS, (32, 32, 32))
    volume.export_volume(blob, tmp_path, grid, formats=("npy", "vdb"))
    python(HERE / "blender_transmittance.py", tmp_path / "density.vdb", f"{X0},{Y0},{X1},{Y1}", 3.0, W, H, SPP,
           tmp_path / "render.npy")
    render = np.load(tmp_path / "render.npy").astype(np.float64)
    # the orthographic camera's rays: straight down -z, SUB x SUB spread over each pixel (a box filter), top row first
    u = (np.arange(SUB) + 0.5) / SUB
    px = X0 + (np.arange(W)[:, None] + u[None, :]).ravel() / W * (X1 - X0)         # (W * SUB,)
    py = Y1 - (np.arange(H)[:, None] + u[None, :]).ravel() / H * (Y1 - Y0)         # (H * SUB,)
    x = px.reshape(W, SUB)[None, :, None, :].repeat(H, 0).repeat(SUB, 2)           # (H, W, SUBy, SUBx)
    y = py.reshape(H, SUB)[:, None, :, None].repeat(W, 1).repeat(SUB, 3)
    origins = np.stack([x, y, np.full_like(x, 3.0)], axis=-1).reshape(H, W, SUB * SUB, 3)
    directions = np.broadcast_to([0.0, 0.0, -1.0], origins.shape)
    npy = np.load(tmp_path / "density.npy")
    total, grid_error, noise, exact = compare(blob, npy, grid.lo, grid.hi, origins, directions, render, BLOCK,
                                              SUB * SUB)
    print(f"\ncycles: max |total| {abs(total).max():.4f}, grid {abs(grid_error).max():.4f}, "
          f"noise {abs(noise).max():.4f}")
    assert exact.min() < 0.6 and exact.max() > 0.99
    assert abs(total).max() < 0.02


RENDER_BLEND = """
import sys, numpy as np, bpy
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
scene = bpy.context.scene
assert scene.render.engine == "CYCLES", scene.render.engine
fog = bpy.data.objects["fog"]
fog.data.grids.load()
assert [g.name for g in fog.data.grids] == ["density"], list(fog.data.grids)
assert "no in-scattering glow" in bpy.data.texts["fogdesign"].as_string()
scene.render.resolution_x, scene.render.resolution_y, scene.cycles.samples = 80, 60, 8
scene.render.image_settings.file_format = "OPEN_EXR"
for name, hidden in (("fog", False), ("clear", True)):     # the same view with the fog hidden
    fog.hide_render = hidden
    scene.render.filepath = f"{sys.argv[2]}/{name}.exr"
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    pixels = np.empty(80 * 60 * 4, np.float32)
    image.pixels.foreach_get(pixels)
    np.save(f"{sys.argv[2]}/{name}.npy", pixels.reshape(60, 80, 4)[::-1, :, :3])
"""


def test_export_blender_prints_its_one_line_and_not_blenders_notices(tmp_path):
    """``export blender`` printed Blender's own ``Unable to initialise audio`` and ``Info: Saved as
    ".bridge.blend.x8k2q.blend"`` (the hidden temporary's name) on stdout before its line; now stdout
    is the line saying what was written."""
    result = python("-m", "fogcore.cli", "export", "blender", SCENES / "fig8-point-potentials.json",
                    "--scene", SCENES / "countryside.json", "--resolution", "4", "--out", tmp_path / "f.blend")
    meshes = len(load_scene(SCENES / "countryside.json").meshes)
    assert result.stdout.splitlines() == [f"{tmp_path / 'f.blend'}: Blender scene with {meshes} meshes and the fog "
                                          "from density.vdb (4 x 4 x 4 cells); render it in Blender (Cycles)"], \
        result.stdout                       # 4 along the countryside's longest side, and at least 4 on each
    design = json.loads((tmp_path / "volume.json").read_text())["design"]
    assert design["file"] == str(SCENES / "fig8-point-potentials.json"), design      # as export volume's names it


def test_exported_blend_opens_and_renders_visible_fog(tmp_path):
    """export blender of fig. 10 over the countryside (24 cells along its longest side: 24 x 4 x 24); the .blend,
    reopened, renders fog: finite, not flat, and unlike the same view with the fog hidden."""
    result = python("-m", "fogcore.cli", "export", "blender", SCENES / "fig10-bridge-wind.json",
                    "--scene", SCENES / "countryside.json", "--resolution", "24", "--out", tmp_path / "bridge.blend")
    assert "bridge.blend" in result.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bridge.blend", "density.vdb", "volume.json"]
    script = tmp_path.parent / "render_blend.py"
    script.write_text(RENDER_BLEND)
    python(script, tmp_path / "bridge.blend", tmp_path)
    fog, clear = np.load(tmp_path / "fog.npy"), np.load(tmp_path / "clear.npy")
    assert np.all(np.isfinite(fog)) and fog.std() > 0.01
    assert np.abs(fog - clear).mean() > 0.05, "the fog changes nothing"


def test_what_the_blender_child_says_went_wrong_is_raised_as_it_was():
    """The parent reads the child's marked stderr lines back into the error it raised: an OSError with its
    errno and words (the editor's one line names the file and the fix from them), one with no words (it was
    "not enough values to unpack"), a cancel, anything else as its last line."""
    import pytest

    from fogcore.export.blender import ERROR_MARK, OS_ERROR, _raise_child_failure
    from fogcore.export.volume import Cancelled

    for line, errno_, words in ((f"{ERROR_MARK} {OS_ERROR} 28 No space left on device", 28,
                                 "No space left on device"),
                                (f"{ERROR_MARK} {OS_ERROR} 30", 30, "no reason given"),
                                (f"{ERROR_MARK} {OS_ERROR}", None, "no reason given")):
        with pytest.raises(OSError) as info:
            _raise_child_failure(["Blender 5.0 ...", line], 1)
        assert (info.value.errno, info.value.strerror) == (errno_, words)
    with pytest.raises(Cancelled):
        _raise_child_failure([f"{ERROR_MARK} cancelled"], 1)
    with pytest.raises(RuntimeError, match="^Blender's export stopped: Segmentation fault$"):
        _raise_child_failure(["Segmentation fault", ""], -11)
