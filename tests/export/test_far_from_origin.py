"""A georeferenced scene (5e6 m east) exported to Mitsuba 3, Blender and three.js renders as the scene at the origin.

Both renderers compute in float32, where 5e6 steps by 0.5 m: written with world positions, the 1 m ball
came out as blocks, Mitsuba drew the fog's box black and Cycles speckled the ball. The exports write a
local frame (every position minus a rounded world point, named in the files and the command's line).
three.js uploads vertices and the fog's eye in float32 too: its page had the ball's fog in facets (a world eye and
world design constants), and blocks for a ball converted from an OBJ (world vertices).

The tolerance: the far scene's image may differ from the near one's (same seed) by no more, block by
block, than the near scene's own image differs from itself rendered with another seed (Monte Carlo noise),
and the fog changes the near image by several times that, so a fog or a mesh out of place shows.
"""
from __future__ import annotations

import dataclasses
import json
import struct

import numpy as np
import pytest
import trimesh

from fogcore.export.local_frame import input_words, local_design, local_origin, origin_text, unmovable_tracks
from fogcore.export.openvdb_module import openvdb
import browser
from designs import DESIGNS, segments
from volume_samples import CYCLES_RENDER, mitsuba_render, python, read_ply

FAR = (5e6 + 0.3, 300.0, -4e6 - 0.2)
ORIGIN = (5000000.0, 301.0, -4000000.0)
"""The far ball's centre (5000000.3, 301, -4000000.2) rounded to whole units (its box's half-diagonal is 1.7)."""
CLAUSE = ("positions are relative to the world point (5000000, 301, -4000000) (scene units): add it to get world "
          "coordinates")
W, H, SPP, BLOCK = 80, 60, 32, 10


def _site(tmp_path, offset, name: str, mesh: str = "glb"):
    """A folder ``name`` with a ball of radius 1 centred 1 unit above ``offset`` and a dark gaussian puff in
    front of it (``puff.json``): the ball as ``site.glb`` placed by a glTF node's translation (exact in
    float64), or as ``site.obj`` with world vertices in text (10 digits). The folder and the scene's path."""
    folder = tmp_path / name
    folder.mkdir()
    ball = trimesh.creation.icosphere(3, radius=1.0)
    place = trimesh.transformations.translation_matrix(np.add(offset, (0.0, 1.0, 0.0)))
    if mesh == "glb":
        scene = trimesh.Scene()
        scene.add_geometry(ball, transform=place)
        scene.export(folder / "site.glb")
    else:
        ball.apply_transform(place)
        (folder / "site.obj").write_text(trimesh.exchange.obj.export_obj(ball, digits=10))
    design = {"format": "fogdesign", "version": 1, "name": "puff", "fog_color": [0.3, 0.3, 0.35],
              "terms": [{"type": "gaussian", "weight": 6.0, "center": list(np.add(offset, (0.6, 1.4, 0.7))),
                         "sigma": 0.3}]}
    (folder / "puff.json").write_text(json.dumps(design))
    return folder, folder / f"site.{mesh}"


def _export(tmp_path, fmt: str, offset, name: str):
    """:func:`_site` exported by the command line (24 cells along the ball's box, a cube: 24^3); the output path
    and the line it printed. (No ground plate: the fog's box is the scene's bounds, and a plate's sides would lie
    on its faces, where which of the two a ray meets first is a float32 tie.)"""
    folder, site = _site(tmp_path, offset, name)
    out = folder / ("mitsuba" if fmt == "mitsuba" else "site.blend")
    result = python("-m", "fogcore.cli", "export", fmt, folder / "puff.json", "--scene", site,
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
    ply = read_ply(path)
    return np.c_[ply["x"], ply["y"], ply["z"]]


def test_a_far_scene_renders_in_mitsuba_as_at_the_origin(tmp_path):
    (near, near_line), (far, far_line) = (_export(tmp_path, "mitsuba", offset, name)
                                          for offset, name in (((0.0, 0.0, 0.0), "near"), (FAR, "far")))
    assert "world point" not in near_line and "world point" not in (near / "scene.xml").read_text()
    assert f"density.vol (24 x 24 x 24 cells); {CLAUSE}; render it with: " in far_line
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
        return mitsuba_render(folder / "scene.xml", 50.0, (W, H), SPP, seed=seed, fog=fog)

    _assert_same_render(render(near), render(near, seed=1), render(far), render(near, fog=False), "mitsuba")


RENDER_BLENDS = CYCLES_RENDER + f"""
def render(path, seed=0, fog=True):
    return cycles_render(path, {W}, {H}, {SPP}, seed=seed, fog=fog)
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
    assert f"density.vdb (24 x 24 x 24 cells); {CLAUSE}; render it in Blender (Cycles)" in far_line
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


THREEJS_SIZE = (160, 120)
THREEJS_TOLERANCE = 1.0
"""8-bit levels: the largest difference, any pixel and channel, between the far page's final colour (read back
before its 8-bit rounding) and the near page's. Measured 0 (the glTF) and 0.07 (the OBJ); in world
coordinates (before the local frame) it was 65 levels (the glTF: the puff in facets) and 106 (the OBJ: the
ball in blocks too)."""


def _threejs_page(tmp_path, offset, name: str, mesh: str = "glb"):
    """:func:`_site` exported as a three.js page (three from .cache/npm): the page folder and the line printed."""
    folder, site = _site(tmp_path, offset, name, mesh)
    result = python("-m", "fogcore.cli", "export", "threejs", folder / "puff.json", "--scene", site,
                    "--out", folder / "page", "--size", "x".join(map(str, THREEJS_SIZE)), "--three", browser.THREE)
    return folder / "page", result.stdout.strip()


def test_a_far_scene_renders_in_the_threejs_page_as_at_the_origin(tmp_path):
    """In headless Chromium (WebGL 2 on SwiftShader): the far page's image is the near one's, whether the far
    ball comes as a glTF node's translation (copied before: the mesh was right, the fog was not) or as an OBJ's
    world vertices (converted to float32 glTF before: the ball was blocks)."""
    near, near_line = _threejs_page(tmp_path, (0.0, 0.0, 0.0), "near")
    assert (near / "scene.glb").read_bytes() == (near.parent / "site.glb").read_bytes()      # copied, as before
    assert "world point (" not in near_line + (near / "index.html").read_text() + (near / "fog.glsl").read_text()
    assert _page_config(near)["origin"] == _page_config(near)["fog_origin"] == [0.0, 0.0, 0.0]
    f = browser.probe_f(near, 0.0)
    assert f.min() < 0.5 < f.max(), "the puff hardly shows: the test could not see it out of place"
    image = browser.probe(near, 0.0, "color") * 255.0
    near_vertices = trimesh.load(near / "scene.glb").bounds
    for mesh in ("glb", "obj"):
        far, far_line = _threejs_page(tmp_path, FAR, f"far-{mesh}", mesh)
        assert f"; {CLAUSE}; serve it with: " in far_line
        assert f"scene.glb's {CLAUSE}; fog.glsl's too." in (far / "index.html").read_text()
        assert f"Local frame: {input_words(ORIGIN)}." in comment_text(far / "fog.glsl")
        assert _page_config(far)["origin"] == _page_config(far)["fog_origin"] == list(ORIGIN)
        np.testing.assert_allclose(trimesh.load(far / "scene.glb").bounds, near_vertices + np.subtract(FAR, ORIGIN),
                                   atol=1e-6)
        error = np.abs(browser.probe(far, 0.0, "color") * 255.0 - image)
        print(f"\nthree.js, {mesh}: far vs near {error.max():.3f} levels (largest)")
        assert error.max() <= THREEJS_TOLERANCE, f"{mesh}: the far page draws unlike the near one: {error.max():.1f}"


def _page_config(page) -> dict:
    """The CONFIG object the page's main.js starts from."""
    text = (page / "main.js").read_text()
    return json.JSONDecoder().raw_decode(text[text.index("const CONFIG = ") + len("const CONFIG = "):])[0]


def test_a_design_moved_into_a_local_frame_is_the_same_fog():
    """The page's fog.glsl is the design moved by -origin (float64): its f along x - origin is the design's along
    x at every time, tracks and wind included, by the numpy model; except for a track on a cosine's wavelength
    (or direction, or a polynomial's axes), whose layers' phase at the local origin changes with it: f off by 0.14
    with every_family's, which the page then keeps in world coordinates."""
    assert unmovable_tracks(DESIGNS["every_family"]) == ["/terms/1/wavelength"]
    every = DESIGNS["every_family"]
    kept = dataclasses.replace(every, animation=dataclasses.replace(
        every.animation, tracks=tuple(t for t in every.animation.tracks if t.target != "/terms/1/wavelength")))
    eyes, ends, times = segments(256, 3)
    origin = np.array(ORIGIN)
    for name, design in [*((n, d) for n, d in DESIGNS.items() if n != "every_family"), ("every_family", kept)]:
        assert unmovable_tracks(design) == []
        moved = local_design(design, origin)
        for t in np.unique(times):
            at = times == t
            np.testing.assert_allclose(moved.transmittance(eyes[at] - origin, ends[at] - origin, t),
                                       design.transmittance(eyes[at], ends[at], t), rtol=0, atol=1e-9, err_msg=name)
    assert local_design(every, np.zeros(3)) is every


def test_a_far_page_keeps_the_fog_of_a_design_with_an_unmovable_track_in_world_coordinates(tmp_path):
    """A cosine whose wavelength is animated: its layers turn about the world origin, which the local frame cannot
    follow, so fog.glsl stays the plain GLSL export, main.js passes the world eye, and the line says why."""
    folder, site = _site(tmp_path, FAR, "far")
    design = {"format": "fogdesign", "version": 1, "name": "layers", "animation": {"duration": 4.0, "tracks": [
        {"target": "/terms/0/wavelength", "keys": [{"t": 0, "value": 2.0}, {"t": 4, "value": 3.0}]}]},
        "terms": [{"type": "cosine", "weight": 0.5, "direction": [0, 1, 0], "wavelength": 2.0}]}
    (folder / "layers.json").write_text(json.dumps(design))
    page = folder / "page"
    line = python("-m", "fogcore.cli", "export", "threejs", folder / "layers.json", "--scene", site, "--out", page,
                  "--size", "64x48").stdout.strip()
    assert (f"; {CLAUSE}; the fog stays in world coordinates, as coarse as float32 is there: its track "
            "/terms/0/wavelength turns layers anchored at the world origin, which a local frame cannot carry; "
            "serve it with: ") in line
    assert _page_config(page)["origin"] == list(ORIGIN) and _page_config(page)["fog_origin"] == [0.0, 0.0, 0.0]
    glsl = python("-m", "fogcore.cli", "export", "glsl", folder / "layers.json", "--out", folder / "plain.glsl")
    assert glsl.returncode == 0 and (page / "fog.glsl").read_text() == (folder / "plain.glsl").read_text()
    assert "fog.glsl's are world positions" in (page / "index.html").read_text()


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


def test_a_z_up_files_point_is_named_in_its_own_axes_too(tmp_path, capsys):
    """A georeferenced model is z up (east, north, height). Its point is in fogdesign's y-up axes, where north
    becomes -z: the lines say so, and name the point as the file's east, north and height, the numbers written."""
    from fogcore import cli

    east, north, height = 500000.0, 5400000.0, 300.0
    site = trimesh.creation.box(extents=(40.0, 30.0, 10.0))
    site.apply_translation((east, north, height))
    site.export(tmp_path / "site.obj")                      # OBJ text: the 5e6 coordinates exact
    design = tmp_path / "fog.json"
    scene = ["--scene", str(tmp_path / "site.obj"), "--up", "z"]
    assert cli.main(["new", "--preset", "ground-fog", *scene, "--out", str(design)]) == 0
    assert cli.main(["export", "mitsuba", str(design), *scene, "--out", str(tmp_path / "mitsuba")]) == 0
    assert cli.main(["export", "glsl", str(design), "--origin", "auto", *scene, "--out", str(tmp_path / "f.glsl")]) == 0
    words = "(scene units, fogdesign's y-up axes; (500000, 5400000, 300) in the z-up file's own)"
    lines = capsys.readouterr().out.splitlines()
    said = [line for line in lines if "relative to the world point (500000, 300, -5400000) " + words in line]
    assert len(said) == 2, lines
    assert "(500000, 300, -5400000) " + words in (tmp_path / "mitsuba" / "scene.xml").read_text()
    assert "(500000, 300, -5400000) " + words in comment_text(tmp_path / "f.glsl")           # its header
    assert cli.main(["export", "threejs", str(design), *scene, "--out", str(tmp_path / "page")]) == 0
    assert (tmp_path / "page" / "fog.glsl").read_text() == (tmp_path / "f.glsl").read_text()   # the --origin export
    assert "scene.glb's positions are relative to the world point (500000, 300, -5400000) " + words in \
        (tmp_path / "page" / "index.html").read_text()
    doc = json.loads((tmp_path / "mitsuba" / "volume.json").read_text())
    assert doc["origin"] == [500000.0, 300.0, -5400000.0]                          # still fogdesign's axes
    assert doc["origin_source_axes"] == {"up": "z", "origin": [east, north, height]}


def comment_text(path) -> str:
    """The words of the ``//`` comment lines that open the file at ``path``, joined as one line (unwrapped)."""
    lines = path.read_text().splitlines()
    end = next(i for i, line in enumerate(lines) if not line.startswith("//"))
    return " ".join(" ".join(line.lstrip("/ ") for line in lines[:end]).split())


def test_the_vdb_of_a_z_up_scene_names_its_point_in_the_files_axes_beside_fogdesigns(tmp_path):
    """export blender's density.vdb: its ``origin`` keeps fogdesign's y-up words; ``origin_source_axes`` gives the
    z-up mesh file's own point (the numbers the file was written at), and a y-up scene's has none."""
    from fogcore.export import volume
    from fogcore.export.grid import BakeGrid

    import fogcore
    from volume_samples import SCENES

    design = fogcore.load(SCENES / "fig8-point-potentials.json")          # what it bakes does not matter here
    grid = BakeGrid(((499980.0, 295.0, -5400015.0), (500020.0, 305.0, -5399985.0)), (2, 2, 2))
    origin = local_origin(np.array(grid.bounds))
    metadata = {}
    for up in ("z", "y"):
        volume.export_volume(design, tmp_path / up, grid, formats=("vdb",), origin=origin, up=up)
        metadata[up] = openvdb().readAllGridMetadata(str(tmp_path / up / "density.vdb"))[0]
    assert metadata["z"]["origin_source_axes"] == "(500000, 5400000, 300) in the z-up mesh file's own axes"
    assert metadata["z"]["origin"] == metadata["y"]["origin"] and "(500000, 300, -5400000) (scene units)" in \
        metadata["y"]["origin"]
    assert "origin_source_axes" not in metadata["y"]
