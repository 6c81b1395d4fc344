"""The Mitsuba 3 and Blender exports shade a mesh by the normals the editor shades it by (``SceneMesh.normals``).

Before, the PLY files had no normals, so Mitsuba made its own (smooth across every shared vertex), and the .blend's
meshes had none, so Blender made its own (smooth, angle-weighted): a file's own normals were lost in both, and
both renderers' smooth normals were not the editor's (*smooth by angle*, area-weighted). The truth here is
independent of the exports: a sphere whose file gives normals by a formula, ``(x, y / 2, z)`` made unit (bent
towards the equator), read back from the PLY, from Mitsuba's loaded mesh and from Blender's evaluated mesh, also
5e6 units east (a local frame, where the normals must not move) and turned to Blender's z up with the positions;
and renders of a smooth sphere and of the bent one in Mitsuba and Cycles against ``fogdesign render none``, which
a flat-shaded sphere (the same triangles, unshared) and the unbent sphere do not match.

The scene has no ambient (the sky is black, ``ambient`` 0): a uniform sky lights a convex sphere the same whatever
its normals, in the editor and in a path tracer, and in Mitsuba it is noise (it takes half of the light samples; the
test drops its emitter, black, from the XML). So the sun alone, ``albedo * sun * max(0, n . sun)``.

TOLERANCE (linear, the mean over the sphere's inside of |render - editor|, 64x48 pixels, 16 spp): the editor's
8-bit sRGB rounds by up to 0.002 there; a path tracer's pixel is the mean over its area where the editor samples
its centre; Mitsuba's noise (pixel jitter) averages 0.0015 between two seeds, and its shadow rays leave the facets,
not the smooth surface, so its terminator is a little jagged (the "shadow terminator" of smooth normals on coarse
triangles: the editor casts no shadows; Cycles offsets its shadow rays off such facets). Measured: Mitsuba 0.0016
(round) and 0.0035 (bent), Cycles 0.0008 and 0.0008; a flat-shaded sphere is 0.018 from the round one and the
unbent sphere 0.025 from the bent one, in the editor (at least twice TOLERANCE, or the test could not tell).
Before (no normals in the files): the bent sphere 0.0255 off in Mitsuba and 0.0252 in Cycles, both drawing it
unbent; the round one 0.0021 and 0.0015 (their own smooth normals are close to the editor's on a sphere: the
read-back tests tell). Mitsuba with ``face_normals`` on draws the round sphere flat, 0.0158 off.
"""
from __future__ import annotations

import json

import numpy as np
import trimesh
from PIL import Image

import fogcore
from fogcore.export.blender import Y_UP_TO_Z_UP
from fogcore.export.mitsuba import write_mitsuba
from fogcore.scene import load_scene
from volume_samples import CYCLES_RENDER, mitsuba_render, python, read_ply

W, H, SPP, FOV = 64, 48, 16, 36.0
EYE = np.array([0.0, 0.0, 4.0])
TOLERANCE = 0.006
EAST = np.array([5e6, 0.0, 0.0])
BEND = np.array([1.0, 0.5, 1.0])
DESIGN = {"format": "fogdesign", "version": 1, "name": "puff", "fog_color": [0.8, 0.8, 0.8],
          "terms": [{"type": "gaussian", "weight": 1.0, "center": [0, 0.5, 0], "sigma": 0.3}]}


def bent(points, centre=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The normals the bent sphere's files give at ``points`` (N, 3) about ``centre``: ``(x, y / 2, z)``, unit."""
    n = (np.asarray(points, float) - centre) * BEND
    return n / np.linalg.norm(n, axis=1)[:, None]


def _site(tmp_path):
    """A folder of one sphere of radius 1 (an icosphere, 2 subdivisions: 320 faces) in five files, each with its
    scene JSON (camera 4 units away on +z, the sun up and to the right, a grey background, no ambient): ``round.obj`` without ``vn``
    (fogcore makes smooth normals), ``facets.obj`` (its triangles unshared: flat), ``bent.glb`` (normals by
    :func:`bent`), ``far.obj`` (the bent sphere 5e6 units east, positions in text, ``vn``)."""
    folder = tmp_path / "site"
    folder.mkdir()
    sphere = trimesh.creation.icosphere(subdivisions=2)
    (folder / "round.obj").write_text(trimesh.exchange.obj.export_obj(sphere, include_normals=False))
    facets = trimesh.Trimesh(sphere.vertices[sphere.faces].reshape(-1, 3),
                             np.arange(sphere.faces.size).reshape(-1, 3), process=False)
    (folder / "facets.obj").write_text(trimesh.exchange.obj.export_obj(facets, include_normals=False))
    trimesh.Trimesh(sphere.vertices, sphere.faces, vertex_normals=bent(sphere.vertices),
                    process=False).export(folder / "bent.glb", include_normals=True)
    far = trimesh.Trimesh(sphere.vertices + EAST, sphere.faces, vertex_normals=bent(sphere.vertices), process=False)
    (folder / "far.obj").write_text(trimesh.exchange.obj.export_obj(far, include_normals=True, digits=12))
    for name, mesh in (("round", "round.obj"), ("facets", "facets.obj"), ("bent", "bent.glb"), ("far", "far.obj")):
        eye = EYE + (EAST if name == "far" else 0)
        (folder / f"{name}.json").write_text(json.dumps({
            "mesh": mesh, "sky_color": [0.5, 0.5, 0.5], "ambient": 0.0,
            "cameras": {"c": {"eye": eye.tolist(), "target": (eye - EYE).tolist(), "fov_y": FOV, "near": 0.1,
                              "far": 100}},
            "sun": {"direction": [1, 0.6, 0.5], "color": [1, 1, 1], "intensity": 1.0}}))
    (folder / "puff.json").write_text(json.dumps(DESIGN))
    return folder


def _inside() -> np.ndarray:
    """(H, W) bool: the pixels whose centre's ray passes within 0.8 of the sphere's centre (its facets' planes
    are 0.95 or more from it): the sphere's inside, away from its silhouette."""
    tan = np.tan(np.radians(FOV / 2))
    x = ((np.arange(W) + 0.5) / W * 2 - 1) * tan * W / H
    y = (1 - (np.arange(H) + 0.5) / H * 2) * tan
    d = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -1.0), axis=-1)
    d /= np.linalg.norm(d, axis=-1)[..., None]
    along = d @ -EYE
    return np.linalg.norm(EYE + along[..., None] * d, axis=-1) < 0.8


def _editor(folder, name: str) -> np.ndarray:
    """``fogdesign render none`` of the scene ``name``, linear RGB (H, W, 3) (its sRGB PNG decoded)."""
    python("-m", "fogcore.cli", "render", "none", "--scene", folder / f"{name}.json", "--size", f"{W}x{H}",
           "--out", folder / f"{name}-editor.png")
    c = np.asarray(Image.open(folder / f"{name}-editor.png").convert("RGB"), float) / 255
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _off(image, editor) -> float:
    """The mean over :func:`_inside` of |image - editor|, linear, all three channels."""
    return float(np.abs(np.asarray(image) - editor)[_inside()].mean())


def _save(image, path) -> None:
    """A linear image as an sRGB PNG, for a person to look at."""
    c = np.clip(image, 0, 1)
    c = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    Image.fromarray(np.round(c * 255).astype(np.uint8)).save(path)


def _export(folder, name: str, fmt: str):
    out = folder / f"{name}-{fmt}"                    # one volume serves one file: a folder each
    if fmt == "blender":
        out.mkdir()
        out = out / f"{name}.blend"
    python("-m", "fogcore.cli", "export", fmt, folder / "puff.json", "--scene", folder / f"{name}.json",
           "--resolution", "4", "--out", out)
    return out


def _editor_truth(folder) -> dict:
    """The editor's renders of the round and the bent sphere, after checking that each is far (more than 2
    TOLERANCE) from what a renderer shading by other normals would draw: the round sphere flat-shaded, the bent
    sphere unbent (so that a test against them can tell)."""
    editor = {name: _editor(folder, name) for name in ("round", "facets", "bent")}
    flat, unbent = _off(editor["facets"], editor["round"]), _off(editor["round"], editor["bent"])
    print(f"\neditor: flat-shaded against smooth {flat:.4f}, unbent against bent {unbent:.4f}")
    assert flat > 2 * TOLERANCE and unbent > 2 * TOLERANCE, (flat, unbent)
    return editor


def _near(image, editor, what: str) -> None:
    off = _off(image, editor)
    print(f"{what}: off the editor's by {off:.4f} on average over the sphere")
    assert off <= TOLERANCE, f"{what} is shaded unlike the editor's: {off:.4f} > {TOLERANCE}"


def test_the_ply_files_and_mitsuba_hold_the_scene_normals(tmp_path):
    """The PLY's normals are the SceneMesh's, bit for bit, and the file's formula's (float32); Mitsuba loads them
    as they are; 5e6 units east the positions are relative to the local origin and the normals the same."""
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    folder = _site(tmp_path)
    design = fogcore.load(folder / "puff.json")
    for name, centre in (("bent", np.zeros(3)), ("far", EAST)):
        scene = load_scene(folder / f"{name}.json")
        write_mitsuba(design, scene, folder / name, resolution=(4, 4, 4), size=(W, H), spp=SPP)
        (mesh,), (ply_file,) = scene.meshes, (folder / name / "meshes").iterdir()
        ply = read_ply(ply_file)
        normals = np.c_[ply["nx"], ply["ny"], ply["nz"]]
        assert np.array_equal(normals, mesh.normals), name
        np.testing.assert_allclose(normals, bent(mesh.positions, centre), atol=2e-7, err_msg=name)
        np.testing.assert_allclose(np.c_[ply["x"], ply["y"], ply["z"]], mesh.positions - centre, atol=1e-6)
        assert "face_normals" not in (folder / name / "scene.xml").read_text()
        params = mi.traverse(mi.load_file(str(folder / name / "scene.xml")))
        key = next(k for k in params.keys() if k.endswith("vertex_normals"))
        np.testing.assert_allclose(np.array(params[key]).reshape(-1, 3), normals, atol=1e-7, err_msg=name)


def test_mitsuba_shades_a_sphere_as_the_editor(tmp_path):
    folder = _site(tmp_path)
    editor = _editor_truth(folder)
    for name in ("round", "bent"):
        xml = _export(folder, name, "mitsuba") / "scene.xml"
        sky = '    <emitter type="constant"><rgb name="radiance" value="0, 0, 0"/></emitter>\n'
        assert sky in xml.read_text()
        xml.write_text(xml.read_text().replace(sky, ""))      # black, but it takes half of Mitsuba's light samples
        image = mitsuba_render(xml, FOV, (W, H), SPP, fog=False)
        _save(image, folder / f"{name}-mitsuba.png")
        _near(image, editor[name], f"mitsuba, the {name} sphere")


READ_BLENDS = CYCLES_RENDER + """
from mathutils import Matrix
found = {}
for path in sys.argv[2:]:
    if sys.argv[1] == "render":
        found[path] = cycles_render(path, %d, %d, %d, fog=False).tolist()
        continue
    bpy.ops.wm.open_mainfile(filepath=path)
    obj = next(o for o in bpy.data.objects if o.type == "MESH")
    mesh = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    corners = np.empty(3 * len(mesh.loops), np.float32)
    mesh.corner_normals.foreach_get("vector", corners)
    vertices = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", vertices)
    points = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", points)
    found[path] = {"matrix": [list(row) for row in obj.matrix_world], "corners": corners.tolist(),
                   "corner_vertices": vertices.tolist(), "points": points.tolist(),
                   "origin": list(bpy.context.scene.get("fogdesign_origin", [0, 0, 0]))}
print("fogdesign-found", json.dumps(found))
""" % (W, H, SPP)


def _blender(folder, what: str, blends) -> list:
    script = folder / "read_blends.py"
    script.write_text(READ_BLENDS)
    line = next(line for line in python(script, what, *blends, timeout=600).stdout.splitlines()
                if line.startswith("fogdesign-found "))
    found = json.loads(line.split(" ", 1)[1])
    return [found[str(blend)] for blend in blends]


def test_the_blend_holds_the_scene_normals_turned_to_z_up(tmp_path):
    """Every face corner's normal as Blender evaluates it (what Cycles shades by), turned by the object's matrix,
    is the SceneMesh's normal of its vertex turned by Y_UP_TO_Z_UP, and the file's formula's; 5e6 units east too,
    the positions there relative to the local origin."""
    folder = _site(tmp_path)
    blends = [_export(folder, name, "blender") for name in ("bent", "far")]
    for (name, centre), found in zip((("bent", np.zeros(3)), ("far", EAST)), _blender(folder, "read", blends)):
        (mesh,) = load_scene(folder / f"{name}.json").meshes
        turn = np.array(found["matrix"])[:3, :3]          # Blender recomposes it: cos 90 degrees in float32
        np.testing.assert_allclose(turn, Y_UP_TO_Z_UP[:3, :3], atol=1e-7)
        at = np.array(found["corner_vertices"])
        corners = np.array(found["corners"]).reshape(-1, 3)
        np.testing.assert_array_equal(corners, mesh.normals[at], err_msg=name)
        np.testing.assert_allclose(corners @ turn.T, bent(mesh.positions[at], centre) @ Y_UP_TO_Z_UP[:3, :3].T,
                                   atol=3e-7, err_msg=name)
        points = np.array(found["points"]).reshape(-1, 3)
        np.testing.assert_allclose(points @ turn.T + found["origin"], mesh.positions @ Y_UP_TO_Z_UP[:3, :3].T,
                                   atol=1e-6, err_msg=name)


def test_cycles_shades_a_sphere_as_the_editor(tmp_path):
    folder = _site(tmp_path)
    editor = _editor_truth(folder)
    names = ("round", "bent")
    for name, image in zip(names, _blender(folder, "render", [_export(folder, name, "blender") for name in names])):
        image = np.array(image)
        _save(image, folder / f"{name}-cycles.png")
        _near(image, editor[name], f"cycles, the {name} sphere")
