"""glTF cameras and lights: files written by Blender's own glTF exporter (bpy) become the scene's
cameras and sun; the scene JSON can still override them.

Expected poses worked out by hand from tests/render/blender_cube_scene.py (Blender z up -> glTF y up:
(x, y, z) -> (x, z, -y)):
* "Front" at Blender (0, -10, 2), rotated 90 degrees about x: looks along Blender +y.
  glTF: eye (0, 2, 10), forward (0, 0, -1), up (0, 1, 0); yfov 40 degrees (vertical sensor fit);
  clip 0.1 to 100.
* "Side" at (10, 0, 1) rotated (90, 0, 90) degrees under "Rig" at (2, 3, 0) rotated 90 about z:
  world position Rz90 (10, 0, 1) + (2, 3, 0) = (2, 13, 1), looking along Blender -y.
  glTF: eye (2, 1, -13), forward (0, 0, 1); a 50 mm lens on a 36 mm sensor fitted horizontally at
  16:9: yfov = 2 atan(tan(atan(18 / 50)) / (16 / 9)) = 22.895 degrees.
* The sun rotated (45, 0, 30) degrees shines along Rz30 Rx45 (0, 0, -1) = (-0.3536, 0.6124, -0.7071);
  towards it, in glTF: (0.3536, 0.7071, 0.6124).
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from fogcore.render import RenderSettings
from fogcore.scene import SceneError, load_scene

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def blender_glb(tmp_path_factory) -> Path:
    """The cube scene exported by Blender's glTF exporter (bpy must be installed: `make test` does)."""
    out = tmp_path_factory.mktemp("blender") / "cube.glb"
    result = subprocess.run([sys.executable, str(HERE / "blender_cube_scene.py"), str(out)],
                            capture_output=True, text=True, timeout=300)
    if result.returncode != 0 or not out.exists():
        pytest.fail(f"Blender's glTF export failed (is bpy installed? `make test` installs it):\n"
                    f"{result.stderr[-2000:]}", pytrace=False)
    return out


def test_blender_cameras_become_the_scene_cameras(blender_glb):
    scene = load_scene(blender_glb)
    assert list(scene.cameras) == ["Front", "Side"] and scene.default_camera == "Front"
    front, side = scene.cameras["Front"], scene.cameras["Side"]
    right, up, forward = front.basis()
    assert np.allclose(front.eye, (0, 2, 10), atol=1e-5) and np.allclose(forward, (0, 0, -1), atol=1e-6)
    assert np.allclose(up, (0, 1, 0), atol=1e-6)
    assert front.fov_y == pytest.approx(40.0, abs=1e-4)
    assert (front.near, front.far) == pytest.approx((0.1, 100.0))
    assert np.allclose(side.eye, (2, 1, -13), atol=1e-5) and np.allclose(side.forward, (0, 0, 1), atol=1e-6)
    assert side.fov_y == pytest.approx(math.degrees(2 * math.atan(18 / 50 / (16 / 9))), abs=1e-3)


def test_blender_sun_becomes_the_scene_sun(blender_glb):
    sun = load_scene(blender_glb).sun
    assert np.allclose(sun.direction, (0.35355, 0.70711, 0.61237), atol=1e-4)
    assert np.allclose(sun.color, (1.0, 0.9, 0.8), atol=1e-6)


def test_the_camera_sees_what_blender_framed(blender_glb, renderer):
    """Rendered from "Front", the pixel in the middle is on the cube's front face (z = 1), at the height
    of the camera (y = 2, the top edge): the camera's pose and the meshes are in one world."""
    scene = load_scene(blender_glb)
    renderer.set_scene(scene)
    renderer.render(scene.camera("Front"), (64, 48), RenderSettings(view="scene"))
    hit = renderer.pick(32, 30)  # a little below the middle: on the face, below its top edge at y = 2
    assert hit is not None and hit[2] == pytest.approx(1.0, abs=1e-3) and 1.0 < hit[1] < 2.0
    assert abs(hit[0]) < 0.2


def test_scene_json_overrides_the_file_cameras_and_sun(blender_glb, tmp_path):
    plain = tmp_path / "plain.json"
    plain.write_text(json.dumps({"mesh": str(blender_glb)}))
    assert list(load_scene(plain).cameras) == ["Front", "Side"]
    assert np.allclose(load_scene(plain).sun.direction, (0.35355, 0.70711, 0.61237), atol=1e-4)
    own = tmp_path / "own.json"
    own.write_text(json.dumps({"mesh": str(blender_glb), "sun": {"direction": [0, 1, 0]},
                               "cameras": {"mine": {"eye": [5, 5, 5], "target": [0, 1, 0]}}}))
    scene = load_scene(own)
    assert list(scene.cameras) == ["mine"] and np.allclose(scene.sun.direction, (0, 1, 0))
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"mesh": str(blender_glb), "default_camera": "Back"}))
    with pytest.raises(SceneError, match="no camera 'Back' in the mesh file; choose one of Front, Side"):
        load_scene(bad)


def hand_made_gltf(tmp_path, cameras, nodes, name="hand.gltf"):
    """A .gltf with one triangle (node 0) and the given cameras and camera nodes."""
    glb = tmp_path / "triangle.glb"
    trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]).export(glb)
    doc = json.loads(trimesh.load(glb, force="scene").export(file_type="gltf")["model.gltf"])
    doc["cameras"] = cameras
    doc["nodes"] += nodes
    doc["scenes"][0]["nodes"] += list(range(len(doc["nodes"]) - len(nodes), len(doc["nodes"])))
    for buffer in doc["buffers"]:  # inline the triangle's buffer
        data = trimesh.load(glb, force="scene").export(file_type="gltf")[buffer["uri"]]
        import base64

        buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def test_matrix_nodes_infinite_far_orthographic_and_duplicate_names(tmp_path):
    turn = [0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, 3, 4, 5, 1]  # column-major: local -z -> world +x, at (3, 4, 5)
    path = hand_made_gltf(tmp_path, [
        {"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.01}},
        {"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}},
    ], [{"camera": 0, "name": "cam", "matrix": turn}, {"camera": 1, "name": "ortho"},
        {"camera": 0, "name": "cam", "translation": [0, 0, 9]}])
    scene = load_scene(path)
    assert list(scene.cameras) == ["cam", "cam 2"]  # the orthographic camera is skipped
    cam = scene.cameras["cam"]
    assert np.allclose(cam.eye, (3, 4, 5)) and np.allclose(cam.forward, (1, 0, 0))
    assert cam.fov_y == pytest.approx(math.degrees(1.0))
    assert math.isfinite(cam.far) and cam.far / cam.near <= 1e6 and cam.far > 5  # zfar absent: past the scene


def test_a_bad_camera_is_one_line_naming_the_file_and_place(tmp_path):
    path = hand_made_gltf(tmp_path, [{"type": "perspective", "perspective": {"yfov": -1, "znear": 0.1}}],
                          [{"camera": 0}])
    with pytest.raises(SceneError) as error:
        load_scene(path)
    assert str(error.value) == (f"{path}: /cameras/0/perspective/yfov: -1 is not a field of view in (0, pi) "
                                "radians; export the camera again")
