"""A georeferenced scene (5e6 m east) exported to Mitsuba 3 and Blender renders as the same scene at the origin.

Both renderers compute in float32, where 5e6 steps by 0.5 m: written with world positions, the 1 m ball
came out as blocks, Mitsuba drew the fog's box black and Cycles speckled the ball. The exports write a
local frame (every position minus a rounded world point, named in the files and the command's line).

The tolerance: the far scene's image may differ from the near one's (same seed) by no more, block by
block, than the near scene's own image differs from itself rendered with another seed (Monte Carlo noise),
and the fog changes the near image by several times that, so a fog or a mesh out of place shows.
"""
from __future__ import annotations

import json
import struct

import numpy as np
import pytest
import trimesh

from fogcore.export.local_frame import local_origin, origin_text
from fogcore.export.openvdb_module import openvdb
from volume_samples import python

FAR = (5e6 + 0.3, 300.0, -4e6 - 0.2)
ORIGIN = (5000000.0, 301.0, -4000000.0)
"""The far ball's centre (5000000.3, 301, -4000000.2) rounded to whole units (its box's half-diagonal is 1.7)."""
CLAUSE = ("positions are relative to the world point (5000000, 301, -4000000) (scene units): add it to get world "
          "coordinates")
W, H, SPP, BLOCK = 80, 60, 32, 10


def _export(tmp_path, fmt: str, offset, name: str):
    """A ball of radius 1 centred 1 unit above ``offset`` (by a glTF node's translation, exact in float64)
    with a dark gaussian puff in front of it, exported by the command line (24^3 cells over the ball's box);
    the output path and the line it printed. (No ground plate: the fog's box is the scene's bounds, and a
    plate's sides would lie on its faces, where which of the two a ray meets first is a float32 tie.)"""
    folder = tmp_path / name
    folder.mkdir()
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.icosphere(3, radius=1.0),
                       transform=trimesh.transformations.translation_matrix(np.add(offset, (0.0, 1.0, 0.0))))
    scene.export(folder / "site.glb")
    design = {"format": "fogdesign", "version": 1, "name": "puff", "fog_color": [0.3, 0.3, 0.35],
              "terms": [{"type": "gaussian", "weight": 6.0, "center": list(np.add(offset, (0.6, 1.4, 0.7))),
                         "sigma": 0.3}]}
    (folder / "puff.json").write_text(json.dumps(design))
    out = folder / ("mitsuba" if fmt == "mitsuba" else "site.blend")
    result = python("-m", "fogcore.cli", "export", fmt, folder / "puff.json", "--scene", folder / "site.glb",
                    "--resolution", "24", "--out", out)
    return out, result.stdout.strip()


def _blocks(image) -> np.ndarray:
    """The mean of each BLOCK x BLOCK pixels and channel of an (H, W, 3) image."""
    return image.reshape(H // BLOCK, BLOCK, W // BLOCK, BLOCK, 3).mean(axis=(1, 3))


def _assert_same_render(near, near_reseeded, far, clear, renderer: str) -> None:
    noise = np.abs(_blocks(near) - _blocks(near_reseeded)).max()
    error = np.abs(_blocks(far) - _blocks(near)).max()
    fog = np.abs(_blocks(near) - _blocks(clear)).max()
    print(f"\n{renderer}: far vs near {error:.4f}, near vs another seed {noise:.4f}, the fog {fog:.4f} (largest block)")
    assert np.all(np.isfinite(far))
    assert fog > 5 * noise, "the fog hardly shows: the test could not see it out of place"
    assert error <= noise, f"the far scene renders unlike the near one: {error:.4f} > {noise:.4f}"


def _ply_vertices(path) -> np.ndarray:
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    n = int(next(line.split()[2] for line in data[:end].decode().splitlines() if line.startswith("element vertex")))
    return np.frombuffer(data[end:end + 24 * n], "<f4").reshape(n, 6)[:, :3].astype(np.float64)


def test_a_far_scene_renders_in_mitsuba_as_at_the_origin(tmp_path):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    (near, near_line), (far, far_line) = (_export(tmp_path, "mitsuba", offset, name)
                                          for offset, name in (((0.0, 0.0, 0.0), "near"), (FAR, "far")))
    assert "world point" not in near_line and "world point" not in (near / "scene.xml").read_text()
    assert f"density.vol; {CLAUSE}; render it with: " in far_line
    assert f"; {CLAUSE} -->" in (far / "scene.xml").read_text().splitlines()[1]
    assert json.loads((far / "volume.json").read_text())["origin"] == list(ORIGIN)
    assert "origin" not in json.loads((near / "volume.json").read_text())
    shift = np.subtract(FAR, ORIGIN)                    # (0.3, -1, -0.2): the near scene in the far local frame
    (near_ply,), (far_ply,) = ((folder / "meshes").iterdir() for folder in (near, far))
    np.testing.assert_allclose(_ply_vertices(far_ply), _ply_vertices(near_ply) + shift, atol=1e-6)
    near_box, far_box = (np.array(struct.unpack("<6f", (folder / "density.vol").read_bytes()[24:48]))
                         for folder in (near, far))
    np.testing.assert_allclose(far_box, near_box + np.tile(shift, 2), atol=1e-6)

    def render(folder, seed=0, fog=True):
        scene = mi.load_file(str(folder / "scene.xml"))
        if not fog:
            params = mi.traverse(scene)
            params[next(k for k in params.keys() if k.endswith("scale"))] = 0.0
            params.update()
        sensor = mi.load_dict({"type": "perspective", "fov": 50.0, "fov_axis": "y",
                               "to_world": scene.sensors()[0].world_transform(),
                               "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "box"}}})
        return np.array(mi.render(scene, sensor=sensor, spp=SPP, seed=seed))[..., :3]

    _assert_same_render(render(near), render(near, seed=1), render(far), render(near, fog=False), "mitsuba")


RENDER_BLENDS = f"""
import json, sys, numpy as np, bpy
def render(path, seed=0, fog=True):
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.cycles.samples = {W}, {H}, {SPP}
    scene.cycles.seed = seed
    bpy.data.objects["fog"].hide_render = not fog
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = path + ".exr"
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    pixels = np.empty({W} * {H} * 4, np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape({H}, {W}, 4)[::-1, :, :3]
near, far, out = sys.argv[1:4]
np.savez(out, near=render(near), near_reseeded=render(near, seed=1), clear=render(near, fog=False), far=render(far))
found = {{}}
for name, path in (("near", near), ("far", far)):
    bpy.ops.wm.open_mainfile(filepath=path)
    found[name] = {{"note": bpy.data.texts["fogdesign"].as_string(),
                   "origin": list(bpy.context.scene.get("fogdesign_origin", [])),
                   "camera": list(bpy.data.objects["camera"].location)}}
with open(out + ".json", "w") as f:
    json.dump(found, f)
"""


def test_a_far_scene_renders_in_blender_as_at_the_origin(tmp_path):
    (near, near_line), (far, far_line) = (_export(tmp_path, "blender", offset, name)
                                          for offset, name in (((0.0, 0.0, 0.0), "near"), (FAR, "far")))
    assert "world point" not in near_line
    assert f"density.vdb; {CLAUSE}; render it in Blender (Cycles)" in far_line
    assert json.loads((far.parent / "volume.json").read_text())["origin"] == list(ORIGIN)
    vdb = openvdb()
    (near_grid,), (far_grid,) = (vdb.readAll(str(path.parent / "density.vdb"))[0] for path in (near, far))
    assert far_grid["origin"] == CLAUSE and "origin" not in near_grid
    for corner in ((0, 0, 0), (23, 23, 23)):                # the voxel centres: the near ones in the far frame
        np.testing.assert_allclose(far_grid.transform.indexToWorld(corner),
                                   np.add(near_grid.transform.indexToWorld(corner), np.subtract(FAR, ORIGIN)),
                                   atol=1e-6)
    script = tmp_path / "render_blends.py"
    script.write_text(RENDER_BLENDS)
    python(script, near, far, tmp_path / "renders.npz", timeout=600)
    near_found, found = (json.loads((tmp_path / "renders.npz.json").read_text())[k] for k in ("near", "far"))
    assert CLAUSE in found["note"] and "(5000000, 4000000, 301)" in found["note"]
    assert found["origin"] == [5000000.0, 4000000.0, 301.0]           # Blender's axes: (x, -z, y)
    assert "world point" not in near_found["note"] and near_found["origin"] == []
    x, y, z = np.subtract(FAR, ORIGIN)
    np.testing.assert_allclose(found["camera"], np.add(near_found["camera"], (x, -z, y)), atol=1e-5)
    images = np.load(tmp_path / "renders.npz")
    _assert_same_render(images["near"], images["near_reseeded"], images["far"], images["clear"], "blender")


@pytest.mark.parametrize("bounds, origin, text", [
    (((-2, -0.05, -2), (2, 2, 2)), (0, 0, 0), "(0, 0, 0)"),                      # round the origin: as it is
    (((0, 0, 0), (2, 2, 2)), (0, 0, 0), "(0, 0, 0)"),           # its centre 1.7 away, as far as its corners: as it is
    (((1, 1, 1), (3, 3, 3)), (2, 2, 2), "(2, 2, 2)"),           # its centre 3.5 away: rebased, as the editor draws it
    (((5e6 - 0.7, 299.0, -4e6 - 1.2), (5e6 + 1.3, 301.0, -4e6 + 0.8)), (5e6, 300, -4e6), "(5000000, 300, -4000000)"),
    (((5e6, 250.0, -4e6), (5e6 + 1000, 350.0, -4e6 + 1000)), (5000500, 300, -3999500), "(5000500, 300, -3999500)"),
    (((5e6, 0.0, 0.0), (5e6 + 1e-3, 1e-3, 1e-3)), (5000000.0005, 0.0005, 0.0005), "(5000000.0005, 0.0005, 0.0005)"),
])
def test_the_local_origin_is_the_far_centre_rounded_to_a_power_of_ten(bounds, origin, text):
    """A box whose centre is no farther from the origin than its corners stays as it is; a farther one (the scene
    pass's rule, :func:`fogcore.scene.far_centre`) has its centre rounded to steps of 1 (half-diagonal 1.7),
    100 (707) and 1e-4 (8.7e-4)."""
    found = local_origin(np.array(bounds, float))
    np.testing.assert_allclose(found, origin, rtol=1e-15)
    assert origin_text(found) == text
