"""A mesh of one's own that does not load: one line naming the file, what is wrong with it and the
fix (fogcore.scene.load_scene), for files that cannot be read, are cut short, misnamed, miss a file
they refer to, or have no size. The meshes are made here with trimesh."""
from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from fogcore.scene import SceneError, load_scene, mesh_files


def _box_glb(path: pathlib.Path) -> bytes:
    """A 2 x 1 x 3 box written as a GLB at ``path``; its bytes."""
    trimesh.creation.box(extents=(2.0, 1.0, 3.0)).export(path)
    return path.read_bytes()


def _error(path, **kwargs) -> str:
    with pytest.raises(SceneError) as info:
        load_scene(path, **kwargs)
    message = str(info.value)
    assert "\n" not in message and "Traceback" not in message
    return message


@pytest.fixture
def unreadable(monkeypatch):
    """Makes a file unreadable (mode 000); where the tests run as root, who reads it all the same,
    opening it raises the PermissionError the system gives anyone else."""
    def make(path: pathlib.Path) -> pathlib.Path:
        path.chmod(0)
        if os.access(path, os.R_OK):
            real_open = pathlib.Path.open

            def refuse(self, *args, **kwargs):
                if self == path:
                    raise PermissionError(13, "Permission denied", str(path))
                return real_open(self, *args, **kwargs)
            monkeypatch.setattr(pathlib.Path, "open", refuse)
        return path
    yield make


@pytest.mark.parametrize("given", ["mesh", "scene JSON", "mesh of a scene JSON"])
def test_an_unreadable_file_says_so_and_how_to_fix_it(tmp_path, unreadable, given):
    mesh = tmp_path / "model.glb"
    _box_glb(mesh)
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"mesh": "model.glb"}))
    locked = unreadable(scene if given == "scene JSON" else mesh)
    message = _error(mesh if given == "mesh" else scene)
    assert message == f"{locked}: cannot be read (Permission denied); check the path and permissions"


@pytest.mark.parametrize("keep", [20, 0.5])
def test_a_glb_cut_short_gives_both_lengths(tmp_path, keep):
    whole = _box_glb(tmp_path / "whole.glb")
    cut = tmp_path / "cut.glb"
    size = keep if isinstance(keep, int) else int(len(whole) * keep)
    cut.write_bytes(whole[:size])
    assert _error(cut) == (f"{cut}: is cut short: its header gives {len(whole)} bytes, the file has {size}; "
                           "copy or download it again whole, or export it again")


@pytest.mark.parametrize("name,fix", [
    ("model.gltf", "is a binary glTF, not JSON text; rename it to model.glb"),
    ("model", "is a binary glTF with no extension; rename it to model.glb"),
    ("model.dat", "is a binary glTF with the extension '.dat'; rename it to model.glb"),
])
def test_a_misnamed_glb_is_told_its_name(tmp_path, name, fix):
    path = tmp_path / name
    path.write_bytes(_box_glb(tmp_path / "box.glb"))
    assert _error(path) == f"{path}: {fix}"


def test_a_gltf_text_named_glb_is_told_to_be_gltf(tmp_path):
    source = tmp_path / "source"
    source.mkdir()
    trimesh.creation.box().export(source / "box.gltf")
    path = tmp_path / "box.glb"
    path.write_bytes((source / "box.gltf").read_bytes())
    assert _error(path) == f"{path}: is a glTF in JSON text, not binary; rename it to box.gltf"


def test_random_bytes_named_glb(tmp_path):
    path = tmp_path / "noise.glb"
    path.write_bytes(b"\x88\xa1\xd4\x91" + bytes(range(256)) * 4)
    assert _error(path) == (f"{path}: not a binary glTF: a .glb begins with 'glTF', this one with "
                            "b'\\x88\\xa1\\xd4\\x91'; export it again as glTF Binary (.glb)")


def test_a_format_trimesh_does_not_read_or_no_extension(tmp_path):
    fbx, bare = tmp_path / "part.fbx", tmp_path / "part"
    fbx.write_bytes(b"Kaydara FBX Binary  \x00" + bytes(64))
    bare.write_text("v 0 0 0\n")
    assert _error(fbx) == (f"{fbx}: is a '.fbx' file, a format trimesh does not read; export it as glTF Binary "
                           "(.glb) from the tool that made it (Blender: File > Export > glTF 2.0), or give a "
                           ".glb, .gltf, .obj, .ply, .stl or .off file")
    assert _error(bare) == (f"{bare}: has no extension, so its format is unknown; name it for its format "
                            "(.glb, .gltf, .obj, .ply, .stl or .off)")


def test_a_gltf_missing_its_buffer_names_it(tmp_path):
    trimesh.creation.box().export(tmp_path / "box.gltf")
    buffer = json.loads((tmp_path / "box.gltf").read_text())["buffers"][-1]["uri"]
    (tmp_path / buffer).unlink()
    path = tmp_path / "box.gltf"
    assert _error(path) == (f"{path}: the file {buffer!r} it refers to is missing (looked for "
                            f"{tmp_path / buffer}); put it beside box.gltf, or export the scene as one "
                            ".glb (glTF Binary), which holds its data")


def test_a_mesh_all_at_one_point_has_no_size(tmp_path):
    path = tmp_path / "point.obj"
    path.write_text("v 1 2 -3\nv 1 2 -3\nv 1 2 -3\nf 1 2 3\n")
    assert _error(path) == (f"{path}: all its vertices are at one point (1, 2, -3), so it has no size to "
                            "frame or fit fog to; export the mesh again with its geometry (check the "
                            "export's scale)")


def test_a_line_and_a_single_triangle_still_load(tmp_path):
    """A mesh flat in two axes (zero-area, along x) or in one (a triangle on the ground) has a size."""
    line, triangle = tmp_path / "line.obj", tmp_path / "triangle.obj"
    line.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    triangle.write_text("v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n")
    np.testing.assert_array_equal(load_scene(line).bounds, [[0, 0, 0], [2, 0, 0]])
    np.testing.assert_array_equal(load_scene(triangle).bounds, [[0, 0, 0], [1, 0, 1]])


@pytest.mark.parametrize("command", [["new", "--preset", "ground-fog", "--out", "fog.json"],
                                     ["render", "none", "--out", "fog.png"]])
def test_the_command_line_gives_the_one_line_and_exit_1(tmp_path, command):
    whole = _box_glb(tmp_path / "whole.glb")
    (tmp_path / "cut.glb").write_bytes(whole[:100])
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", *command, "--scene", "cut.glb"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert result.returncode == 1
    assert result.stderr == (f"fogdesign: cut.glb: is cut short: its header gives {len(whole)} bytes, the file "
                             "has 100; copy or download it again whole, or export it again\n")
    assert not (tmp_path / command[-1]).exists()


def _attributes(path) -> set[str]:
    from fogcore.gltf_views import read_document

    return {name for mesh in read_document(path)["meshes"] for p in mesh["primitives"] for name in p["attributes"]}


def test_a_gltf_without_normals_is_shaded_flat(tmp_path):
    """glTF 2.0, 3.7.2.1: without NORMAL the client computes flat normals (three.js and Blender do); a box
    with its eight corners shared got normals averaged over three faces and looked rounded. Each
    vertex's colour stays its own corner's."""
    box = trimesh.creation.box(extents=(2.0, 1.0, 3.0))
    box.visual.vertex_colors = np.c_[(box.vertices > 0) * 255, np.full(len(box.vertices), 255)].astype(np.uint8)
    path = tmp_path / "box.glb"
    box.export(path)
    assert "NORMAL" not in _attributes(path)
    (mesh,) = load_scene(path).meshes
    p = mesh.positions[mesh.indices].astype(np.float64)                   # (faces, 3 corners, xyz)
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    face /= np.linalg.norm(face, axis=1)[:, None]
    np.testing.assert_allclose(mesh.normals[mesh.indices], np.repeat(face[:, None], 3, axis=1), atol=1e-6)
    assert np.all(np.sum(face * p.mean(axis=1), axis=1) > 0)              # outward from the box's centre
    np.testing.assert_array_equal(mesh.colors[:, :3] > 0.5, mesh.positions > 0)


def test_a_gltf_with_normals_keeps_them(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=2, radius=2.0)
    ball.vertex_normals = ball.vertices / 2.0     # exactly radial: not what the loader would compute
    path = tmp_path / "ball.glb"
    ball.export(path, include_normals=True)
    assert "NORMAL" in _attributes(path)
    (mesh,) = load_scene(path).meshes
    assert mesh.vertex_count == len(ball.vertices)
    np.testing.assert_allclose(mesh.normals, ball.vertices / 2.0, atol=1e-6)


def _glb_with_views(tmp_path, name, edit=None) -> pathlib.Path:
    """A box GLB with a camera node (1, at (0, 1, 8)) and a directional light node (2), its JSON chunk
    changed by ``edit(doc)``."""
    whole = _box_glb(tmp_path / "plain.glb")
    length = int.from_bytes(whole[12:16], "little")
    doc, binary = json.loads(whole[20:20 + length]), whole[20 + length:]
    doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]
    doc["extensionsUsed"] = ["KHR_lights_punctual"]
    doc["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "color": [1, 0.5, 0.2]}]}}
    doc["nodes"] += [{"name": "Cam", "camera": 0, "translation": [0, 1, 8]},
                     {"name": "Sun", "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    doc["scenes"][0]["nodes"] += [1, 2]
    if edit:
        edit(doc)
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = len(text).to_bytes(4, "little") + b"JSON" + text + binary
    path = tmp_path / name
    path.write_bytes(b"glTF" + (2).to_bytes(4, "little") + (12 + len(body)).to_bytes(4, "little") + body)
    return path


def test_a_glb_with_its_camera_and_sun(tmp_path):
    scene = load_scene(_glb_with_views(tmp_path, "views.glb"))
    assert list(scene.cameras) == ["Cam"]
    np.testing.assert_allclose(scene.camera().eye, [0, 1, 8])
    np.testing.assert_allclose(scene.camera().forward, [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(scene.sun.direction, [0, 0, 1])       # a light shines down its local -z
    np.testing.assert_allclose(scene.sun.color, [1, 0.5, 0.2])


@pytest.mark.parametrize("edit,line", [
    (lambda d: d.pop("cameras"), "/nodes/1/camera: 0 is not one of the file's 0 cameras; export the camera again"),
    (lambda d: d["nodes"][1].update(scale=[0, 0, 0]), "/nodes/1: the camera's node (or a parent) scales it to "
                                                      "nothing; give its nodes a non-zero scale"),
    (lambda d: d["nodes"][2].update(scale=[1, 1, 0]), "/nodes/2: the light's node (or a parent) scales it to "
                                                      "nothing; give its nodes a non-zero scale"),
    (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][0].update(color="red"),
     "/extensions/KHR_lights_punctual/lights/0/color: 'red' is not a linear RGB colour (3 numbers >= 0); "
     "export the light again"),
])
def test_a_broken_camera_or_light_is_one_line(tmp_path, edit, line):
    path = _glb_with_views(tmp_path, "views.glb", edit)
    assert _error(path) == f"{path}: {line}"


def _face_normals(mesh) -> np.ndarray:
    """The unit normal of each triangle of ``mesh`` (a SceneMesh) from its positions, (M, 3)."""
    p = mesh.positions[mesh.indices].astype(np.float64)
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return face / np.linalg.norm(face, axis=1)[:, None]


def test_a_box_without_normals_keeps_its_edges_and_colours(tmp_path):
    """An OBJ without ``vn`` and a PLY without normals, corners shared by three faces at 90 degrees:
    each face is shaded flat (the area-weighted average over the corner made a box look rounded)."""
    box = trimesh.creation.box(extents=(2.0, 1.0, 3.0))
    box.visual.vertex_colors = np.c_[(box.vertices > 0) * 255, np.full(len(box.vertices), 255)].astype(np.uint8)
    for name in ("box.obj", "box.ply"):
        path = tmp_path / name
        box.export(path, **({"include_normals": False} if name.endswith(".obj") else {"vertex_normal": False}))
        assert b"vn " not in path.read_bytes() and b"property float nx" not in path.read_bytes()
        (mesh,) = load_scene(path).meshes
        face = _face_normals(mesh)
        np.testing.assert_allclose(mesh.normals[mesh.indices], np.repeat(face[:, None], 3, axis=1), atol=1e-6)
        assert np.all(np.sum(face * mesh.positions[mesh.indices].mean(axis=1), axis=1) > 0)   # outward
        np.testing.assert_array_equal(mesh.colors[:, :3] > 0.5, mesh.positions > 0)


def test_a_cylinder_is_smooth_round_and_hard_at_its_rims(tmp_path):
    """32 sides (11.25 degrees apart, under the 30 degree crease): the side's normals are radial; the
    caps (90 degrees from the side) are flat."""
    path = tmp_path / "can.ply"
    trimesh.creation.cylinder(radius=1.0, height=2.0, sections=32).export(path)
    (mesh,) = load_scene(path).meshes
    cap = np.abs(_face_normals(mesh)[:, 2]) > 0.99
    corners = mesh.indices[~cap].reshape(-1)
    radial = mesh.positions[corners].astype(np.float64) * [1, 1, 0]
    radial /= np.linalg.norm(radial, axis=1)[:, None]
    assert np.all(np.sum(mesh.normals[corners] * radial, axis=1) > 0.999)   # within 2.6 degrees (the
    np.testing.assert_allclose(mesh.normals[corners][:, 2], 0.0, atol=1e-6)  # sides' area weights)
    cap_normals = mesh.normals[mesh.indices[cap].reshape(-1)]
    np.testing.assert_allclose(np.abs(cap_normals), np.tile([0, 0, 1], (len(cap_normals), 1)), atol=1e-6)


def test_a_ball_without_normals_stays_one_smooth_surface(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=2, radius=2.0)
    path = tmp_path / "ball.off"
    ball.export(path)
    (mesh,) = load_scene(path).meshes
    assert mesh.vertex_count == len(ball.vertices)                 # no vertex split: nothing is a crease
    radial = mesh.positions / np.linalg.norm(mesh.positions, axis=1)[:, None]
    assert np.all(np.sum(radial * mesh.normals, axis=1) > 0.999)   # a face's own normal is 8 degrees off


def test_a_double_sided_sheet_gets_both_sides_normals(tmp_path):
    """The same triangle twice, wound both ways (a double-sided sheet): each side its own normal; the
    average of the two was zero, and the loader gave up to (0, 1, 0)."""
    path = tmp_path / "sheet.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n")
    (mesh,) = load_scene(path).meshes
    np.testing.assert_allclose(mesh.normals[mesh.indices[0]], np.tile([0, 0, 1], (3, 1)), atol=1e-7)
    np.testing.assert_allclose(mesh.normals[mesh.indices[1]], np.tile([0, 0, -1], (3, 1)), atol=1e-7)


def test_a_cone_tip_is_one_smooth_vertex(tmp_path):
    """The faces round a cone's tip join edge by edge (5.6 degrees apart), though opposite ones are far
    over the crease angle: one tip vertex, its normal the axis; each rim vertex one for the side, one
    for the base."""
    path = tmp_path / "cone.ply"
    trimesh.creation.cone(radius=1.0, height=2.0, sections=64).export(path)
    (mesh,) = load_scene(path).meshes
    assert mesh.vertex_count == 2 * 64 + 2
    (tip,) = np.flatnonzero(mesh.positions[:, 2] == 2.0)
    np.testing.assert_allclose(mesh.normals[tip], [0, 0, 1], atol=1e-6)


@pytest.mark.parametrize("kind", ["binary", "ascii"])
def test_an_stl_cut_short_says_so(tmp_path, kind):
    """trimesh finds no triangles in an STL cut in half (of either kind) and said "holds no triangles"."""
    ball = trimesh.creation.icosphere(subdivisions=1)
    whole = tmp_path / "whole.stl"
    ball.export(whole, file_type="stl" if kind == "binary" else "stl_ascii")
    data = whole.read_bytes()
    cut = tmp_path / "cut.stl"
    cut.write_bytes(data[:len(data) // 2])
    if kind == "binary":
        assert len(data) == 84 + 50 * len(ball.faces)
        assert _error(cut) == (f"{cut}: is not a whole binary STL: its header gives {len(ball.faces)} triangles "
                               f"({len(data)} bytes), the file has {len(data) // 2}; copy it again whole or "
                               "export it again")
    else:
        assert _error(cut) == (f"{cut}: is cut short: an ASCII STL ends with 'endsolid', this one does not; "
                               "copy it again whole or export it again")
    assert load_scene(whole).triangle_count == len(ball.faces)


def test_a_ply_trimesh_refuses_names_the_format(tmp_path):
    path = tmp_path / "noise.ply"
    path.write_bytes(b"\x01\x02" * 100)
    message = _error(path)
    assert message.startswith(f"{path}: trimesh cannot read it as PLY (")
    assert message.endswith("); export it again from the modelling tool, or give a .glb, .gltf, .obj, .ply, "
                            ".stl or .off file")


def _ball_on_a_plate(offset, path, node: bool) -> np.ndarray:
    """A 1 m ball on a 4 m plate placed at ``offset``, by a glTF node's translation (``node``) or in
    the vertices of a text OBJ; the local vertices (float64)."""
    mesh = trimesh.util.concatenate([trimesh.creation.box((4.0, 0.1, 4.0)),
                                     trimesh.creation.icosphere(3, radius=1.0).apply_translation((0, 1, 0))])
    local = np.asarray(mesh.vertices, np.float32).astype(np.float64)    # what a GLB holds
    if node:
        scene = trimesh.Scene()
        scene.add_geometry(mesh, transform=trimesh.transformations.translation_matrix(offset))
        scene.export(path)
    else:
        mesh.apply_translation(offset)
        mesh.export(path)
    return local


@pytest.mark.parametrize("name", ["far.glb", "far.obj"])
def test_a_georeferenced_model_keeps_its_shape(tmp_path, name):
    """5e6 m east (UTM): float32 steps by 0.5 m there, and the loader rounded the world positions to it
    though the file held them exactly (a glTF node's translation is JSON, an OBJ's vertices text)."""
    offset = np.array([5e6, 300.0, -4e6])
    local = _ball_on_a_plate(offset, tmp_path / name, node=name.endswith(".glb"))
    (mesh,) = load_scene(tmp_path / name).meshes
    corners = np.unique(mesh.positions - offset, axis=0)
    np.testing.assert_allclose(corners, np.unique(local, axis=0), atol=1e-8)


def test_a_georeferenced_model_renders_as_at_the_origin(tmp_path):
    for name, offset in (("here.glb", (0.0, 0.0, 0.0)), ("far.glb", (5e6, 300.0, -4e6))):
        _ball_on_a_plate(offset, tmp_path / name, node=True)
        result = subprocess.run([sys.executable, "-m", "fogcore.cli", "render", "none", "--scene", name, "--size",
                                 "160x120", "--out", f"{name}.png"], cwd=tmp_path, capture_output=True, text=True,
                                timeout=300)
        assert result.returncode == 0, result.stderr
    from PIL import Image

    here, far = (np.asarray(Image.open(tmp_path / f"{n}.png").convert("RGB"), np.int16)
                 for n in ("here.glb", "far.glb"))
    assert np.abs(here - far).max() <= 1


def test_a_gltf_saved_as_json_loads(tmp_path):
    """The loader takes a .json with ``asset`` as a glTF (given alone or as a scene's mesh), but trimesh
    was asked to read it by its extension and refused ("file_type 'json' not supported")."""
    trimesh.creation.box(extents=(2.0, 1.0, 3.0)).export(tmp_path / "box.gltf")
    (tmp_path / "box.gltf").rename(tmp_path / "box.json")
    (tmp_path / "scene.json").write_text(json.dumps({"mesh": "box.json"}))
    for path in (tmp_path / "box.json", tmp_path / "scene.json"):
        scene = load_scene(path)
        assert scene.triangle_count == 12
        np.testing.assert_allclose(scene.bounds, [[-1, -0.5, -1.5], [1, 0.5, 1.5]])


@pytest.mark.parametrize("mesh,line", [
    ("models", "/mesh: 'models' is a folder ({folder}); name a mesh file in it"),
    ("other.json", "/mesh: 'other.json' is JSON but not a glTF (it has no \"asset\"); name the mesh file "
                   "itself (.glb, .gltf, .obj, .ply, .stl or .off)"),
])
def test_a_scene_whose_mesh_is_not_a_mesh_file(tmp_path, mesh, line):
    (tmp_path / "models").mkdir()
    (tmp_path / "other.json").write_text(json.dumps({"mesh": "models/box.glb"}))
    path = tmp_path / "scene.json"
    path.write_text(json.dumps({"mesh": mesh}))
    assert _error(path) == f"{path}: " + line.format(folder=tmp_path / "models")


def test_a_three_js_page_over_a_gltf_saved_as_json(tmp_path):
    """The page's scene.glb is converted by trimesh from a mesh that is not a .glb: told that a .json is a
    glTF, as the loader is (it was an internal error once the scene loaded)."""
    trimesh.creation.box(extents=(2.0, 1.0, 3.0)).export(tmp_path / "box.gltf")
    (tmp_path / "box.gltf").rename(tmp_path / "box.json")
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "new", "--preset", "ground-fog", "--scene",
                             "box.json", "--out", "fog.json"], cwd=tmp_path, capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "threejs", "fog.json", "--scene",
                             "box.json", "--out", "page"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    np.testing.assert_allclose(load_scene(tmp_path / "page" / "scene.glb").bounds, [[-1, -0.5, -1.5], [1, 0.5, 1.5]])


def _textured_box():
    from PIL import Image

    box = trimesh.creation.box()
    image = Image.fromarray(np.full((4, 4, 3), 200, np.uint8))
    box.visual = trimesh.visual.TextureVisuals(uv=np.zeros((len(box.vertices), 2)), image=image)
    return box


def test_a_missing_texture_or_material_file_is_a_note(tmp_path):
    """trimesh loads a mesh without a texture or material file it names that is not there, grey or in
    its material colour, without a word; the scene says which file and where it was looked for."""
    gltf = tmp_path / "gltf" / "box.gltf"
    gltf.parent.mkdir()
    doc = json.loads(_textured_box().export(file_type="gltf")["model.gltf"])
    doc["images"] = [{"uri": "my%20texture.png"}]
    for i, buffer in enumerate(doc["buffers"]):
        (gltf.parent / f"b{i}.bin").write_bytes(_textured_box().export(file_type="gltf")[buffer["uri"]])
        buffer["uri"] = f"b{i}.bin"
    gltf.write_text(json.dumps(doc))
    obj = tmp_path / "obj" / "box.obj"
    obj.parent.mkdir()
    _textured_box().export(obj)
    (texture,) = [p for p in obj.parent.iterdir() if p.suffix == ".png"]
    texture.unlink()
    bare = tmp_path / "bare.obj"
    bare.write_text("mtllib gone.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n")
    whole = tmp_path / "whole" / "box.obj"
    whole.parent.mkdir()
    _textured_box().export(whole)
    assert load_scene(gltf).notes == (
        f"{gltf}: its texture 'my%20texture.png' is missing (looked for {gltf.parent / 'my texture.png'}); the mesh "
        "is drawn without it: put it there, or export the scene as one .glb (glTF Binary), which holds its images",)
    assert load_scene(obj).notes == (
        f"{obj}: its texture {texture.name!r} is missing (looked for {texture}); the mesh is drawn in its material "
        "colour: put it there, or export the model again with its materials",)
    assert load_scene(bare).notes == (
        f"{bare}: its material file 'gone.mtl' is missing (looked for {tmp_path / 'gone.mtl'}); the mesh is drawn "
        "grey: put it there, or export the model again with its materials",)
    assert load_scene(whole).notes == ()
    (tmp_path / "scene.json").write_text(json.dumps({"mesh": "bare.obj"}))
    assert load_scene(tmp_path / "scene.json").notes == load_scene(bare).notes
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "new", "--preset", "ground-fog", "--scene",
                             "bare.obj", "--out", "fog.json"], cwd=tmp_path, capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0 and (tmp_path / "fog.json").exists()
    assert result.stderr == ("fogdesign: note: bare.obj: its material file 'gone.mtl' is missing (looked for "
                             "gone.mtl); the mesh is drawn grey: put it there, or export the model again with "
                             "its materials\n")


def test_a_material_file_name_with_spaces_is_one_name(tmp_path):
    """trimesh reads the rest of the ``mtllib`` and ``map_Kd`` lines as one file name; so do the notes."""
    (tmp_path / "my materials.mtl").write_text("newmtl a\nKd 1 0 0\nmap_Kd my texture.png\n")
    path = tmp_path / "box.obj"
    path.write_text("mtllib my materials.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                    "f 1/1 2/2 3/3\n")
    assert load_scene(path).notes == (
        f"{path}: its texture 'my texture.png' is missing (looked for {tmp_path / 'my texture.png'}); the mesh is "
        "drawn in its material colour: put it there, or export the model again with its materials",)


@pytest.mark.parametrize("beside", ["the OBJ", "the .mtl"])
def test_a_material_file_in_a_subfolder_names_its_textures_from_the_objs_folder(tmp_path, beside):
    """trimesh reads an .mtl's ``map_Kd`` through the OBJ's resolver, from the OBJ's folder, not the .mtl's
    (``mtllib materials/box.mtl``, ``map_Kd rock.png``): the notes and :func:`mesh_files` looked beside the .mtl,
    so a texture beside the OBJ, loaded, was noted missing with the fix "put it there" (in materials/, where
    trimesh does not look), and one beside the .mtl, dropped, had no note."""
    from PIL import Image

    (tmp_path / "materials").mkdir()
    (tmp_path / "materials" / "box.mtl").write_text("newmtl a\nKd 1 1 1\nmap_Kd rock.png\n")
    path = tmp_path / "box.obj"
    path.write_text("mtllib materials/box.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                    "f 1/1 2/2 3/3\n")
    image = tmp_path / ("rock.png" if beside == "the OBJ" else "materials/rock.png")
    Image.fromarray(np.full((4, 4, 3), (200, 20, 20), np.uint8)).save(image)
    reads = _Reads(path)
    trimesh.load(str(path), resolver=reads, force="scene", process=False)
    assert sorted(mesh_files(path)[1:]) == sorted([tmp_path / "materials" / "box.mtl", tmp_path / "rock.png"])
    (mesh,) = load_scene(path).meshes
    if beside == "the OBJ":
        assert reads.read == [tmp_path / "materials" / "box.mtl", tmp_path / "rock.png"]
        assert mesh.texture is not None and load_scene(path).notes == ()
    else:
        assert reads.read == [tmp_path / "materials" / "box.mtl"] and mesh.texture is None
        assert load_scene(path).notes == (
            f"{path}: its texture 'rock.png' is missing (looked for {tmp_path / 'rock.png'}); the mesh is drawn in its "
            "material colour: put it there, or export the model again with its materials",)


def test_files_a_mesh_names_outside_its_folder_are_read(tmp_path):
    """A game project's layout: model/part.obj, its .mtl beside it naming ``../textures/rock.png``, and a .gltf
    whose buffer is ``../buffers/part.bin``. trimesh 5 keeps to the mesh's folder: the texture was dropped
    without a note, and the glTF failed with "pass FilePathResolver(path, allow_anywhere=True)". Both load
    now, as Blender and the engines read them, and :func:`mesh_files` names the files read."""
    from PIL import Image

    for folder in ("model", "textures", "buffers"):
        (tmp_path / folder).mkdir()
    Image.fromarray(np.full((4, 4, 3), (30, 160, 60), np.uint8)).save(tmp_path / "textures" / "rock.png")
    (tmp_path / "model" / "part.mtl").write_text("newmtl a\nKd 1 1 1\nmap_Kd ../textures/rock.png\n")
    obj = tmp_path / "model" / "part.obj"
    obj.write_text("mtllib part.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    scene = load_scene(obj)
    assert scene.notes == () and tuple(scene.meshes[0].texture[0, 0, :3]) == (30, 160, 60)
    assert [f.resolve() for f in mesh_files(obj)[1:]] == [tmp_path / "model" / "part.mtl",
                                                           tmp_path / "textures" / "rock.png"]
    files = trimesh.creation.box(extents=(2.0, 1.0, 3.0)).export(file_type="gltf")
    doc = json.loads(files.pop("model.gltf"))
    for i, buffer in enumerate(doc["buffers"]):
        (tmp_path / "buffers" / f"part{i}.bin").write_bytes(files[buffer["uri"]])
        buffer["uri"] = f"../buffers/part{i}.bin"
    gltf = tmp_path / "model" / "part.gltf"
    gltf.write_text(json.dumps(doc))
    np.testing.assert_allclose(load_scene(gltf).bounds, [[-1, -0.5, -1.5], [1, 0.5, 1.5]])


def test_a_file_named_in_a_folder_but_beside_the_mesh_is_found_as_trimesh_finds_it(tmp_path):
    """trimesh also tries a name's last part in the mesh's folder: a glTF image ``textures/a.png`` (or an OBJ's
    ``map_Kd tex/rock.png``) that sits beside the mesh loads, and the note called it missing; the notes and
    :func:`mesh_files` find it there too (the scene's identity then watches the file read)."""
    from PIL import Image

    Image.fromarray(np.full((4, 4, 3), (90, 30, 200), np.uint8)).save(tmp_path / "a.png")
    files = _textured_box().export(file_type="gltf")
    doc = json.loads(files.pop("model.gltf"))
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    doc["images"] = [{"uri": "textures/a.png"}]
    gltf = tmp_path / "box.gltf"
    gltf.write_text(json.dumps(doc))
    (tmp_path / "m.mtl").write_text("newmtl a\nKd 1 1 1\nmap_Kd tex/a.png\n")
    obj = tmp_path / "box.obj"
    obj.write_text("mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    for path in (gltf, obj):
        assert tmp_path / "a.png" in mesh_files(path), path
        scene = load_scene(path)
        assert scene.notes == () and tuple(scene.meshes[0].texture[0, 0, :3]) == (90, 30, 200), path


def test_a_gltf_names_its_files_as_uris_with_spaces_escaped(tmp_path):
    """A .gltf whose .bin and texture have spaces in their names, written as URIs (``my%20scene.bin``, as
    Blender's glTF Separate export writes them): it loads with its texture (trimesh alone read the name as
    written: "'my%20scene.bin' is missing"); a file named with a literal ``%`` still loads as written; a
    missing one is named where it was looked for, decoded."""
    from PIL import Image

    files = _textured_box().export(file_type="gltf")
    doc = json.loads(files.pop("model.gltf"))
    for i, buffer in enumerate(doc["buffers"]):
        (tmp_path / f"my scene {i}.bin").write_bytes(files[buffer["uri"]])
        buffer["uri"] = f"my%20scene%20{i}.bin"
    doc["images"] = [{"uri": "my%20texture.png"}]
    Image.fromarray(np.full((4, 4, 3), (10, 200, 90), np.uint8)).save(tmp_path / "my texture.png")
    path = tmp_path / "my scene.gltf"
    path.write_text(json.dumps(doc))
    (mesh,) = load_scene(path).meshes
    assert load_scene(path).notes == ()
    assert mesh.texture is not None and tuple(mesh.texture[0, 0, :3]) == (10, 200, 90)
    literal = tmp_path / "literal.gltf"                     # a name with a % in it, written as is
    (tmp_path / "100%20.png").write_bytes((tmp_path / "my texture.png").read_bytes())
    literal.write_text(json.dumps({**doc, "images": [{"uri": "100%20.png"}]}))
    assert load_scene(literal).meshes[0].texture is not None and load_scene(literal).notes == ()
    (tmp_path / "my scene 0.bin").unlink()
    assert _error(path) == (f"{path}: the file 'my scene 0.bin' it refers to is missing (looked for "
                            f"{tmp_path / 'my scene 0.bin'}); put it beside my scene.gltf, or export the scene as "
                            "one .glb (glTF Binary), which holds its data")


class _Reads(trimesh.resolvers.FilePathResolver):
    """The resolver trimesh loads a mesh file through, noting every other file it reads (absolute)."""

    def __init__(self, path):
        super().__init__(path)
        self.read = []

    def get(self, name):
        data = super().get(name)
        self.read.append(self.absolute(name))
        return data


def _gltf_with_image_file(path: pathlib.Path) -> None:
    """A textured box as a .gltf with .bin buffers whose texture is an image file of its own, ``tex.png``."""
    from PIL import Image

    files = _textured_box().export(file_type="gltf")
    doc = json.loads(files.pop("model.gltf"))
    doc["images"] = [{"uri": "tex.png"}]
    for name, data in files.items():
        (path.parent / name).write_bytes(data)
    Image.fromarray(np.full((4, 4, 3), 90, np.uint8)).save(path.parent / "tex.png")
    path.write_text(json.dumps(doc))


MESHES_WITH_FILES = {   # name -> (mesh file name, writer)
    "a .gltf and its .bin buffers": ("box.gltf", lambda path: _textured_box().export(path)),
    "a .gltf, its buffers and an image file": ("box.gltf", _gltf_with_image_file),
    "a .gltf with its buffers inside (data: URIs)": (
        "box.gltf", lambda path: path.write_bytes(trimesh.exchange.gltf.export_gltf(
            trimesh.Scene(_textured_box()), embed_buffers=True)["model.gltf"])),
    "an OBJ, its .mtl and its texture": ("box.obj", lambda path: _textured_box().export(path)),
    "a .glb": ("box.glb", lambda path: _textured_box().export(path)),
    "a bare OBJ": ("box.obj", lambda path: trimesh.creation.box().export(path)),
}


@pytest.mark.parametrize("case", MESHES_WITH_FILES)
def test_mesh_files_are_the_files_trimesh_reads(tmp_path, case):
    """:func:`mesh_files` (the editor's scene identity covers them) names, without loading the mesh, the
    very files trimesh reads to load it, as its resolver sees them."""
    name, write = MESHES_WITH_FILES[case]
    path = tmp_path / name
    write(path)
    reads = _Reads(path)
    trimesh.load(str(path), resolver=reads, force="scene", process=False)
    assert mesh_files(path)[0] == path
    assert sorted(mesh_files(path)[1:]) == sorted(reads.read)
    assert len(reads.read) == {"a .gltf and its .bin buffers": 4, "a .gltf, its buffers and an image file": 5,
                               "an OBJ, its .mtl and its texture": 2}.get(case, 0)


@pytest.mark.parametrize("case", ["the buffer gone", "no such file", "not JSON", "buffers not a list",
                                  "a buffer not an object", "a uri not text", "the material file unreadable"])
def test_mesh_files_of_a_bad_file_never_raise(tmp_path, monkeypatch, case):
    """A file it names missing is still named (where trimesh looks); a mesh file it cannot read or make
    sense of names nothing more; nothing raises."""
    path = tmp_path / "box.gltf"
    trimesh.creation.box().export(path)
    doc = json.loads(path.read_text())
    buffers = [tmp_path / b["uri"] for b in doc["buffers"]]
    expected = [path, *buffers]
    if case == "the buffer gone":
        buffers[0].unlink()
    elif case == "no such file":
        path, expected = tmp_path / "gone.gltf", [tmp_path / "gone.gltf"]
    elif case == "the material file unreadable":
        path = tmp_path / "box.obj"
        path.write_text("mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n")
        (tmp_path / "box.mtl").write_text("newmtl a\nmap_Kd box.png\n")
        real_read = pathlib.Path.read_text

        def refuse(self, *args, **kwargs):
            if self.name == "box.mtl":
                raise PermissionError(13, "Permission denied", str(self))
            return real_read(self, *args, **kwargs)
        monkeypatch.setattr(pathlib.Path, "read_text", refuse)
        expected = [path, tmp_path / "box.mtl"]
    else:
        path.write_text({"not JSON": "{\"buffers\": [", "buffers not a list": '{"buffers": "b.bin"}',
                         "a buffer not an object": '{"buffers": ["b.bin"]}',
                         "a uri not text": '{"buffers": [{"uri": 7}]}'}[case])
        expected = [path]
    assert mesh_files(path) == expected


@pytest.mark.parametrize("extension,line", [
    ("KHR_draco_mesh_compression", "its meshes are Draco-compressed (KHR_draco_mesh_compression), which trimesh "
     "decodes with DracoPy, not installed; pip install DracoPy, or export it again without compression (Blender: "
     "File > Export > glTF 2.0, Data > Compression off)"),
    ("EXT_meshopt_compression", "its meshes are compressed (EXT_meshopt_compression), which trimesh cannot "
     "decode; export it again without it (gltfpack: without -c or -cc)"),
])
def test_a_compressed_gltf_says_how_to_read_it(tmp_path, monkeypatch, extension, line):
    """Blender's glTF export with Compression on writes Draco: without DracoPy trimesh warned and gave
    every vertex as (0, 0, 0), which read as a mesh with no size."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "DracoPy" else real(name, *a))

    def compress(doc):
        doc["extensionsUsed"] = doc["extensionsRequired"] = [extension]
        for accessor in doc["accessors"]:          # as Draco's: the data is in the extension's buffer view
            accessor.pop("bufferView")
        doc["meshes"][0]["primitives"][0]["extensions"] = {extension: {"bufferView": 0, "attributes": {"POSITION": 0}}}
    path = _glb_with_views(tmp_path, "packed.glb", compress)
    assert _error(path) == f"{path}: {line}"
