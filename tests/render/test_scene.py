"""fogcore.scene: bundled scenes, odd mesh files, errors and camera matrices (no GL)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from fogcore.scene import Camera, Scene, SceneError, load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


def ndc(cam: Camera, points, aspect=4 / 3):
    p = np.c_[np.asarray(points, float), np.ones(len(points))]
    clip = p @ cam.view_projection(aspect).T
    return clip[:, :3] / clip[:, 3:], clip[:, 3]


# --------------------------------------------------------------------------
# bundled scenes
# --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def bridge() -> Scene:
    return load_scene(SCENES / "bridge.json")


@pytest.mark.parametrize("name,lo,hi", [("countryside", 18_000, 23_000), ("bridge", 230_000, 270_000)])
def test_bundled_scene_loads(name, lo, hi, request):
    scene = request.getfixturevalue(name)
    assert lo <= scene.triangle_count <= hi
    assert {"default", "house", "bridge"} <= set(scene.cameras)
    assert scene.default_camera == "default"
    assert scene.camera() is scene.cameras["default"]
    assert np.isclose(np.linalg.norm(scene.sun.direction), 1.0)
    assert scene.sun.direction[1] > 0  # daylight
    assert 0 < scene.ambient < 1
    for m in scene.meshes:
        n = len(m.positions)
        assert m.positions.dtype == np.float64 and m.positions.shape == (n, 3)
        assert m.normals.dtype == np.float32 and m.normals.shape == (n, 3)
        assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-4)
        assert m.indices.dtype == np.uint32 and m.indices.shape[1] == 3
        assert m.indices.max() < n
        assert m.colors.dtype == np.float32 and m.colors.shape == (n, 4)
        assert np.all((m.colors >= 0) & (m.colors <= 1))
    # not one grey: the glTF colours (materials and COLOR_0) came through
    names = {m.name for m in scene.meshes}
    assert {"terrain", "water", "house_walls", "house_roof", "tree_canopies", "bridge_stone"} <= names
    by = {m.name: m.colors.mean(axis=0) for m in scene.meshes}
    assert by["terrain"][1] > by["terrain"][0] and by["terrain"][1] > by["terrain"][2]  # green grass
    assert by["water"][2] > by["water"][0]  # blue water
    assert by["house_roof"][0] > by["house_roof"][2]  # red roof


@pytest.mark.parametrize("name", ["countryside", "bridge"])
def test_landmarks_inside_bounds(name, request):
    scene = request.getfixturevalue(name)
    lo, hi = scene.bounds
    assert np.all((hi - lo)[[0, 2]] > 150)  # a countryside, metres across
    lm = scene.landmarks
    assert lm["trees"].ndim == 2 and len(lm["trees"]) >= 6
    for key in ("trees", "tree_canopies", "house", "bridge", "stream"):
        pts = np.atleast_2d(lm[key])
        assert np.all(pts >= lo - 1e-3) and np.all(pts <= hi + 1e-3), key


def test_house_node_transform_applied(countryside):
    """The house hangs under a parent node with a translation and a rotation."""
    walls = next(m for m in countryside.meshes if m.name == "house_walls")
    centre = walls.bounds.mean(axis=0)
    house = countryside.landmarks["house"]
    assert np.hypot(*(centre - house)[[0, 2]]) < 1.0


@pytest.mark.parametrize("name", ["countryside", "bridge"])
def test_bundled_cameras_see_their_landmark(name, request):
    scene = request.getfixturevalue(name)
    for cam_name, key in (("house", "house"), ("bridge", "bridge")):
        p, w = ndc(scene.cameras[cam_name], [scene.landmarks[key]])
        assert w[0] > 0 and np.all(np.abs(p[0, :2]) < 1), (cam_name, p)


def test_bare_mesh_file_gets_a_framing_camera():
    scene = load_scene(SCENES / "countryside.glb")
    assert list(scene.cameras) == ["default"]
    cam = scene.camera()
    corners = _corners(scene.bounds)
    p, w = ndc(cam, corners, aspect=1.0)
    assert np.all(w > 0) and np.all(np.abs(p) <= 1)
    assert scene.landmarks == {}


# --------------------------------------------------------------------------
# odd mesh files
# --------------------------------------------------------------------------
def _corners(b):
    b = np.asarray(b)
    return np.array([[b[i, 0], b[j, 1], b[k, 2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])


@pytest.mark.parametrize("ext", ["stl", "ply", "off"])
def test_mesh_without_normals_gets_them(tmp_path, ext):
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=2.0)
    path = tmp_path / f"ball.{ext}"
    sphere.export(path)
    scene = load_scene(path)
    (m,) = scene.meshes
    assert m.triangle_count == len(sphere.faces)
    n = np.linalg.norm(m.normals, axis=1)
    assert np.allclose(n, 1.0, atol=1e-5)
    # outward: normals agree with the direction from the centre
    radial = m.positions / np.linalg.norm(m.positions, axis=1)[:, None]
    assert np.all(np.sum(radial * m.normals, axis=1) > 0.8)
    assert np.allclose(m.colors, m.colors[0])  # default grey or the format's default colour
    assert m.uv is None and m.texture is None


def test_no_colour_gives_default_grey(tmp_path):
    path = tmp_path / "plain.stl"
    trimesh.creation.box().export(path)
    (m,) = load_scene(path).meshes
    assert np.allclose(m.colors, [0.5, 0.5, 0.5, 1.0])


def test_nested_node_transforms_in_gltf(tmp_path):
    box = trimesh.creation.box(extents=[1, 2, 3])
    scene = trimesh.Scene()
    A = trimesh.transformations.rotation_matrix(0.7, [0, 1, 0])
    A[:3, 3] = [10, 0, -5]
    B = trimesh.transformations.rotation_matrix(-0.4, [1, 0, 0])
    B[:3, 3] = [0, 3, 1]
    S = np.diag([2.0, 2.0, 2.0, 1.0])
    scene.graph.update(frame_from=scene.graph.base_frame, frame_to="parent", matrix=A)
    scene.graph.update(frame_from="parent", frame_to="child", matrix=B)
    scene.add_geometry(box, geom_name="box", node_name="leaf", parent_node_name="child", transform=S)
    path = tmp_path / "nested.glb"
    scene.export(path)

    (m,) = load_scene(path).meshes
    world = A @ B @ S
    expect = trimesh.transform_points(box.vertices, world)
    # compare as sets (vertex order is the file's)
    got = m.positions.astype(float)
    d = np.linalg.norm(got[:, None, :] - expect[None, :, :], axis=2)
    assert np.all(d.min(axis=1) < 1e-4) and np.all(d.min(axis=0) < 1e-4)
    # normals rotate with the transform and stay unit, pointing outwards
    c = expect.mean(axis=0)
    assert np.all(np.sum((got - c) * m.normals, axis=1) > 0)


def test_mirrored_transform_keeps_outward_winding(tmp_path):
    box = trimesh.creation.box()
    scene = trimesh.Scene()
    scene.add_geometry(box, geom_name="box", node_name="m", transform=np.diag([-1.0, 1.0, 1.0, 1.0]))
    path = tmp_path / "mirror.glb"
    scene.export(path)
    (m,) = load_scene(path).meshes
    P = m.positions.astype(float)
    F = m.indices.astype(np.int64)
    fn = np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]])
    centres = P[F].mean(axis=1)
    assert np.all(np.sum(fn * centres, axis=1) > 0)


def test_vertex_colours_glb_are_linear_as_stored(tmp_path):
    mesh = trimesh.creation.box()
    cols = np.tile([200, 40, 10, 255], (len(mesh.vertices), 1)).astype(np.uint8)
    cols[0] = [0, 0, 255, 255]
    mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=cols)
    path = tmp_path / "colours.glb"
    mesh.export(path)
    (m,) = load_scene(path).meshes
    assert np.allclose(m.colors.max(axis=0), [200 / 255, 40 / 255, 1.0, 1.0], atol=1 / 255)
    assert any(np.allclose(c, [0, 0, 1, 1], atol=1e-3) for c in m.colors)


def test_vertex_colours_ply_are_decoded_from_srgb(tmp_path):
    mesh = trimesh.creation.icosphere(subdivisions=1)
    mesh.visual = trimesh.visual.ColorVisuals(
        mesh, vertex_colors=np.tile([188, 188, 188, 255], (len(mesh.vertices), 1)).astype(np.uint8))
    path = tmp_path / "colours.ply"
    mesh.export(path)
    (m,) = load_scene(path).meshes
    # sRGB 188/255 = 0.737 decodes to about 0.5 linear
    assert np.allclose(m.colors[:, :3], 0.5, atol=0.01)
    assert np.allclose(m.colors[:, 3], 1.0)


def test_face_colours_stay_per_face(tmp_path):
    mesh = trimesh.creation.box()
    fc = np.zeros((len(mesh.faces), 4), np.uint8)
    fc[:, 3] = 255
    fc[::2, 0] = 255
    fc[1::2, 2] = 255
    mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=fc)
    path = tmp_path / "faces.ply"
    mesh.export(path)
    (m,) = load_scene(path).meshes
    tri_col = m.colors[m.indices]  # (M, 3, 4)
    assert np.allclose(tri_col[:, 0], tri_col[:, 1]) and np.allclose(tri_col[:, 0], tri_col[:, 2])
    assert {tuple(np.round(c[:3])) for c in tri_col[:, 0]} == {(1.0, 0.0, 0.0), (0.0, 0.0, 1.0)}


def _textured_quad():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    F = np.array([[0, 1, 2], [0, 2, 3]])
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    img = np.zeros((4, 8, 3), np.uint8)
    img[:2] = [255, 0, 0]  # top half of the picture red
    img[2:] = [0, 0, 255]  # bottom half blue
    return V, F, uv, Image.fromarray(img)


@pytest.mark.parametrize("ext", ["obj", "glb"])
def test_textured_mesh_keeps_uv_and_image(tmp_path, ext):
    V, F, uv, img = _textured_quad()
    mesh = trimesh.Trimesh(V, F, process=False)
    mesh.visual = trimesh.visual.TextureVisuals(uv=uv, image=img)
    path = tmp_path / f"quad.{ext}"
    mesh.export(path)
    (m,) = load_scene(path).meshes
    assert m.uv is not None and m.uv.shape == (len(m.positions), 2)
    assert m.texture is not None and m.texture.dtype == np.uint8 and m.texture.shape == (4, 8, 4)
    # uv origin lower-left, texture stored bottom row first: the vertex at v = 1 is at the
    # top of the picture (red), the one at v = 0 at the bottom (blue)
    H, W = m.texture.shape[:2]
    for p, t in zip(m.positions, m.uv):
        row = min(int(t[1] * H), H - 1)
        texel = m.texture[row, min(int(t[0] * W), W - 1)]
        if np.isclose(p[1], 1.0):
            assert texel[0] == 255 and texel[2] == 0
        else:
            assert texel[2] == 255 and texel[0] == 0
    # the other factor of the albedo: glTF multiplies the texture by its baseColorFactor (trimesh
    # writes its default diffuse, 0.4); an OBJ's map_Kd replaces Kd, so white
    factor = 0.4 if ext == "glb" else 1.0
    assert np.allclose(m.colors[:, :3], factor, atol=1 / 255)


def test_huge_coordinates(tmp_path):
    offset = np.array([1.0e5, 250.0, -1.0e5])
    terrain = trimesh.creation.box(extents=[200.0, 4.0, 200.0])
    terrain.apply_translation(offset)
    terrain.unmerge_vertices()  # flat faces: the normals the loader computes are axis-aligned
    house = trimesh.creation.box(extents=[10.0, 6.0, 8.0])
    house.unmerge_vertices()
    house.apply_translation(offset + [20.0, 5.0, -10.0])
    scene = trimesh.Scene([terrain, house])
    path = tmp_path / "far.glb"
    scene.export(path)
    s = load_scene(path)
    assert np.allclose(s.bounds[0], offset + [-100, -2, -100], atol=0.02)
    assert np.allclose(s.bounds[1], offset + [100, 8, 100], atol=0.02)
    for m in s.meshes:
        assert np.all(np.isfinite(m.normals))
        assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-4)
        # box faces are axis-aligned, so normals are too
        assert np.allclose(np.abs(m.normals).max(axis=1), 1.0, atol=1e-3)
    cam = s.camera()
    assert 0 < cam.near < cam.far
    assert cam.far < 2000  # derived from the bounds, not a fixed constant
    dist = np.linalg.norm(cam.eye - s.center)
    assert cam.far >= dist + s.radius
    assert cam.near < dist - s.radius
    p, w = ndc(cam, _corners(s.bounds), aspect=16 / 9)
    assert np.all(w > 0) and np.all(np.abs(p) <= 1)
    assert np.allclose(ndc(cam, [cam.target])[0][0, :2], 0.0, atol=1e-6)


def test_scene_json_with_relative_mesh_and_defaults(tmp_path):
    trimesh.creation.box(extents=[4, 4, 4]).export(tmp_path / "box.glb")
    (tmp_path / "s.json").write_text(json.dumps({"mesh": "box.glb", "landmarks": {"p": [1, 2, 3], "q": []}}))
    s = load_scene(tmp_path / "s.json")
    assert s.source == tmp_path / "s.json" and s.mesh_source == tmp_path / "box.glb"
    assert list(s.cameras) == ["default"] and s.default_camera == "default"
    assert np.allclose(s.landmarks["p"], [1, 2, 3]) and s.landmarks["q"].shape == (0, 3)


# --------------------------------------------------------------------------
# errors
# --------------------------------------------------------------------------
def test_missing_file(tmp_path):
    path = tmp_path / "nowhere.glb"
    with pytest.raises(SceneError) as e:
        load_scene(path)
    msg = str(e.value)
    assert "nowhere.glb" in msg and "\n" not in msg


@pytest.mark.parametrize("name,content", [
    ("garbage.glb", b"this is not a glTF file at all"),
    ("garbage.obj", b"\x00\xff\x00 nothing"),
    ("garbage.stl", b"solid x\nfacet normal broken\n"),
    ("garbage.xyzzy", b"?"),
])
def test_unreadable_file(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(SceneError) as e:
        load_scene(path)
    msg = str(e.value)
    assert name in msg and "\n" not in msg


def test_scene_error_is_a_value_error():
    assert issubclass(SceneError, ValueError)


@pytest.mark.parametrize("doc,where", [
    ({"cameras": {}}, "/mesh"),
    ({"mesh": "box.glb", "cameras": {"a": {"eye": [0, 1], "target": [0, 0, 0]}}}, "/cameras/a/eye"),
    ({"mesh": "box.glb", "cameras": {"a": {"eye": [0, 1, 5], "target": [0, 0, 0], "fov_y": 190}}},
     "/cameras/a/fov_y"),
    ({"mesh": "box.glb", "cameras": {"a": {"eye": [0, 1, 5], "target": [0, 0, 0], "near": 5, "far": 1}}},
     "/cameras/a/far"),
    ({"mesh": "box.glb", "cameras": {"a": {"eye": [0, 1, 5], "target": [0, 0, 0]}}, "default_camera": "b"},
     "/default_camera"),
    ({"mesh": "box.glb", "sun": {"direction": [0, 0, 0]}}, "/sun/direction"),
    ({"mesh": "box.glb", "ambient": "high"}, "/ambient"),
    ({"mesh": "box.glb", "landmarks": {"trees": [[1, 2, 3], [4, 5]]}}, "/landmarks/trees/1"),
    ({"mesh": "box.glb", "colour": 1}, "/colour"),
    ({"mesh": "missing.glb"}, "/mesh"),
])
def test_scene_json_errors_name_file_and_path(tmp_path, doc, where):
    trimesh.creation.box().export(tmp_path / "box.glb")
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(SceneError) as e:
        load_scene(path)
    msg = str(e.value)
    assert "bad.json" in msg and where in msg and "\n" not in msg


def test_scene_json_syntax_error(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"mesh": "a.glb",')
    with pytest.raises(SceneError, match="broken.json"):
        load_scene(path)


def test_scene_json_key_given_twice(tmp_path):
    path = tmp_path / "twice.json"
    path.write_text('{"mesh": "countryside.glb", "sun": {"direction": [0, 1, 0], "direction": [1, 1, 0]}}')
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value).startswith(f"{path}: /sun: the key \"direction\" is given twice in one object; keep one")


def test_mesh_without_triangles(tmp_path):
    path = tmp_path / "points.ply"
    trimesh.PointCloud(np.random.default_rng(0).normal(size=(20, 3))).export(path)
    with pytest.raises(SceneError, match="points.ply"):
        load_scene(path)


# --------------------------------------------------------------------------
# camera matrices
# --------------------------------------------------------------------------
CAMS = [
    Camera(eye=[10.0, 5.0, 30.0], target=[0.0, 1.0, 0.0]),
    Camera(eye=[-3.0, 40.0, 2.0], target=[1.0, 0.0, -4.0], fov_y=30.0, near=0.1, far=500.0),
    Camera(eye=[1e5, 30.0, -1e5], target=[1e5 + 50.0, 0.0, -1e5 - 20.0], fov_y=70.0),
    Camera(eye=[0.0, 50.0, 0.0], target=[0.0, 0.0, 0.0]),  # straight down: up is parallel
]


@pytest.mark.parametrize("cam", CAMS)
def test_view_matrix_takes_eye_to_origin(cam):
    V = cam.view_matrix()
    assert V.shape == (4, 4) and V.dtype == np.float64
    e = V @ np.r_[cam.eye, 1.0]
    assert np.allclose(e[:3], 0.0, atol=1e-6 * max(1.0, np.abs(cam.eye).max()))
    # rigid: rotation part orthonormal with determinant +1 (right-handed)
    R = V[:3, :3]
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(R), 1.0)
    # the target lies down -z
    t = V @ np.r_[cam.target, 1.0]
    assert t[2] < 0 and np.allclose(t[:2], 0.0, atol=1e-6)


@pytest.mark.parametrize("cam", CAMS)
@pytest.mark.parametrize("aspect", [1.0, 4 / 3, 16 / 9, 0.5])
def test_projection_of_target_is_ndc_centre(cam, aspect):
    P = cam.projection_matrix(aspect)
    assert P.shape == (4, 4) and P.dtype == np.float64
    p, w = ndc(cam, [cam.target], aspect)
    assert w[0] > 0
    assert np.allclose(p[0, :2], 0.0, atol=1e-9)
    assert -1 < p[0, 2] < 1


def test_projection_depth_range():
    cam = Camera(eye=[0, 0, 0], target=[0, 0, -1], near=0.5, far=100.0)
    p, _ = ndc(cam, [[0, 0, -0.5], [0, 0, -100.0]])
    assert np.allclose(p[:, 2], [-1.0, 1.0])
    # the edge of the vertical field of view maps to y = 1
    half = np.radians(cam.fov_y) / 2
    p, _ = ndc(cam, [[0, np.tan(half) * 10, -10.0]])
    assert np.isclose(p[0, 1], 1.0)


@pytest.mark.parametrize("bounds", [
    [[-100, -2, -100], [100, 30, 100]],
    [[0, 0, 0], [1, 1, 1]],
    [[1e5 - 5, 0, -1e5 - 300], [1e5 + 5, 2, -1e5 + 300]],
    [[-1, -50, -1], [1, 50, 1]],
])
@pytest.mark.parametrize("aspect", [1.0, 16 / 9])
def test_frame_bounds_sees_every_corner(bounds, aspect):
    cam = Camera.frame_bounds(bounds)
    p, w = ndc(cam, _corners(bounds), aspect)
    assert np.all(w > 0)
    assert np.all(np.abs(p) <= 1.0)
    # elevated 3/4 view
    d = cam.eye - cam.target
    assert d[1] > 0 and abs(d[0]) > 0 and abs(d[2]) > 0
    assert np.allclose(cam.target, np.mean(bounds, axis=0))


def test_frame_bounds_for_portrait_aspect():
    b = [[-10, 0, -10], [10, 5, 10]]
    cam = Camera.frame_bounds(b, aspect=0.5)
    p, w = ndc(cam, _corners(b), 0.5)
    assert np.all(w > 0) and np.all(np.abs(p) <= 1.0)


def test_a_design_given_as_the_scene_says_so(tmp_path):
    path = tmp_path / "mist.json"
    path.write_text('{"format": "fogdesign", "version": 1, "terms": []}')
    with pytest.raises(SceneError, match="mist.json: is a fog design, not a scene"):
        load_scene(path)
