"""An artist's own mesh on the command line. Z-up files (CAD tools, most STL and PLY exporters: the
ground is the xy plane): the scene's ``"up": "z"`` and the ``--up z`` flag turn them to the y-up world
the fog lives in; NaN vertices and a mesh given where the design goes get messages that say what to do.

The truth each test compares with is the same model written y up: the z-up files here are made from
it by trimesh's own rotation of +90 degrees about x ((x, y, z) -> (x, -z, y), the height into z), so a
loader that turned the wrong way, or not at all, or that mirrored the model, gives other positions,
normals, bounds, cameras or pixels.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from fogcore.cli import main
from fogcore.scene import SceneError, load_scene

TO_Z_UP = trimesh.transformations.rotation_matrix(np.pi / 2, (1, 0, 0))  # y up -> z up, as CAD writes it


def y_up_model() -> trimesh.Trimesh:
    """A lopsided little site, y up: a 20 x 12 m ground sloping up to +x, a block off centre and a
    mast at -x, -z (no symmetry a wrong turn or a mirror could hide behind)."""
    ground = trimesh.creation.box(extents=(20.0, 0.5, 12.0))
    ground.apply_transform(trimesh.transformations.rotation_matrix(0.1, (0, 0, 1)))
    block = trimesh.creation.box(extents=(3.0, 4.0, 2.0))
    block.apply_translation((4.0, 2.5, 3.0))
    mast = trimesh.creation.cylinder(radius=0.3, height=8.0, sections=12)
    mast.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, (1, 0, 0)))
    mast.apply_translation((-6.0, 4.0, -3.0))
    model = trimesh.util.concatenate([ground, block, mast])
    model.visual.vertex_colors = np.tile([120, 170, 90, 255], (len(model.vertices), 1)).astype(np.uint8)
    return model


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("up")
    model = y_up_model()
    z_model = model.copy()
    z_model.apply_transform(TO_Z_UP)
    out = {}
    for name, mesh, ext in (("y", model, "ply"), ("z", z_model, "ply"), ("y", model, "stl"), ("z", z_model, "stl")):
        out[f"{name}.{ext}"] = folder / f"{name}.{ext}"
        mesh.export(out[f"{name}.{ext}"])
    return out


def _same_mesh(a, b):
    (ma,), (mb,) = a.meshes, b.meshes
    np.testing.assert_allclose(ma.positions, mb.positions, atol=1e-5)
    np.testing.assert_allclose(ma.normals, mb.normals, atol=1e-5)
    np.testing.assert_array_equal(ma.indices, mb.indices)
    np.testing.assert_allclose(a.bounds, b.bounds, atol=1e-5)


@pytest.mark.parametrize("ext", ["ply", "stl"])
def test_z_up_file_loads_as_its_y_up_original(files, ext):
    original = load_scene(files[f"y.{ext}"])
    turned = load_scene(files[f"z.{ext}"], up="z")
    _same_mesh(turned, original)
    np.testing.assert_allclose(turned.camera().eye, original.camera().eye, atol=1e-6)
    assert turned.up == "z" and original.up == "y"
    # as the file says, without up: the model's 9.25 m of height lie along z, its 12 m depth along y
    raw = load_scene(files[f"z.{ext}"])
    assert raw.bounds[1, 1] - raw.bounds[0, 1] > 11.9 and original.bounds[1, 1] - original.bounds[0, 1] < 9.5


def test_scene_json_up_field_and_the_argument_overriding_it(files, tmp_path):
    scene_json = tmp_path / "site.json"
    scene_json.write_text(json.dumps({"mesh": str(files["z.ply"]), "up": "z",
                                      "cameras": {"low": {"eye": [0, 2, 30], "target": [0, 1, 0]}}}))
    original = load_scene(files["y.ply"])
    scene = load_scene(scene_json)
    _same_mesh(scene, original)
    # the scene JSON's cameras are in the turned (y-up) world, as designs are: kept as written
    np.testing.assert_array_equal(scene.camera("low").eye, [0, 2, 30])
    _same_mesh(load_scene(scene_json, up="y"), load_scene(files["z.ply"]))


@pytest.mark.parametrize("value", ["Z", "x", "-z", 1, None, [0, 0, 1]])
def test_scene_json_bad_up_is_one_line_naming_file_field_and_fix(files, tmp_path, value):
    scene_json = tmp_path / "bad.json"
    scene_json.write_text(json.dumps({"mesh": str(files["z.ply"]), "up": value}))
    with pytest.raises(SceneError) as info:
        load_scene(scene_json)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{scene_json}: /up: expected \"y\" or \"z\"")
    assert 'write "z" for a mesh whose ground is its xy plane' in message


def test_gltf_cameras_turn_with_a_z_up_file(tmp_path):
    """A glTF written z up (against its spec, as some CAD exporters do): its camera turns with the mesh."""
    scene = trimesh.Scene()
    scene.add_geometry(y_up_model().apply_transform(TO_Z_UP), geom_name="site")
    scene.camera = trimesh.scene.Camera(name="shot", fov=(60.0, 45.0))
    eye = np.array([3.0, -25.0, 6.0])                  # z up: 25 m back along -y, 6 m up
    pose = trimesh.transformations.rotation_matrix(np.pi / 2 - 0.2, (1, 0, 0))  # looks along +y, a little down
    pose[:3, 3] = eye
    scene.camera_transform = pose
    path = tmp_path / "zup.glb"
    scene.export(path)
    raw = load_scene(path).camera()
    turned = load_scene(path, up="z").camera()
    np.testing.assert_allclose(raw.eye, eye, atol=1e-5)
    np.testing.assert_allclose(turned.eye, [3.0, 6.0, 25.0], atol=1e-5)           # (x, z, -y)
    np.testing.assert_allclose(turned.up, [0.0, np.cos(0.2), -np.sin(0.2)], atol=1e-5)  # tipped forward with it
    forward = turned.forward
    np.testing.assert_allclose(forward, [0.0, -np.sin(0.2), -np.cos(0.2)], atol=1e-5)  # towards the site


def _pixels(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)


def test_render_and_new_with_up_z_match_the_y_up_original(files, tmp_path):
    made = {}
    for name, extra in (("y", []), ("z", ["--up", "z"]), ("raw", [])):
        mesh = str(files["y.ply" if name == "y" else "z.ply"])
        design = tmp_path / f"{name}.json"
        assert main(["new", "--preset", "ground-fog", "--scene", mesh, *extra, "--out", str(design)]) == 0
        image = tmp_path / f"{name}.png"
        assert main(["render", str(design), "--scene", mesh, *extra, "--size", "96x72", "--fog-size", "48x36",
                     "--out", str(image)]) == 0
        made[name] = (design.read_text(), _pixels(image))
    assert made["z"][0] == made["y"][0]
    assert np.abs(made["z"][1] - made["y"][1]).max() <= 1
    assert np.abs(made["raw"][1] - made["y"][1]).max() > 40     # on its side, the fog across it


def test_bad_up_flag_exits_2(files, tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["render", "none", "--scene", str(files["z.ply"]), "--up", "x", "--out", str(tmp_path / "x.png")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--up" in err and "'y', 'z'" in err


def test_threejs_export_writes_the_turned_mesh(files, tmp_path):
    design = tmp_path / "d.json"
    assert main(["new", "--preset", "ground-fog", "--scene", str(files["z.ply"]), "--up", "z",
                 "--out", str(design)]) == 0
    out = tmp_path / "page"
    assert main(["export", "threejs", str(design), "--scene", str(files["z.ply"]), "--up", "z",
                 "--out", str(out)]) == 0
    written = trimesh.load(out / "scene.glb")
    np.testing.assert_allclose(written.bounds, load_scene(files["y.ply"]).bounds, atol=1e-4)


def test_nan_vertices_are_named_as_such(tmp_path):
    path = tmp_path / "nan.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 0 1\nv nan 0 0\nv 1 1 1\nf 1 2 3\nf 2 4 5\n")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(f"{path}: mesh ") and "\n" not in message
    assert "1 of its 5 vertices are not numbers (NaN or infinity)" in message
    assert "scale the mesh down" not in message


@pytest.mark.parametrize("name", ["y.ply", "y.stl"])
def test_a_mesh_given_as_the_design_is_sent_to_scene(files, capsys, name):
    """``fogdesign render model.stl --scene model.stl`` said "not a fog design: binary data" or
    "line 1 column 1: not JSON": true, but not what to do."""
    mesh = str(files[name])
    assert main(["render", mesh, "--scene", mesh, "--out", "never.png"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"{mesh}: is a mesh (.{name[-3:]}), not a fog design; give meshes as --scene" in err
    assert f"fogdesign new --preset ground-fog --scene {mesh} --out fog.json" in err


@pytest.mark.parametrize("argv", [["new", "--preset", "ground-fog", "--up", "z", "--out", "{tmp}/d.json"],
                                  ["edit", "--up", "z"], ["bench", "--quick", "--up", "z"],
                                  ["bench-editor", "--up", "z"],
                                  ["export", "volume", "{design}", "--up", "z", "--out", "{tmp}/vol"]])
def test_up_without_a_scene_is_a_bad_flag(tmp_path, capsys, monkeypatch, argv):
    """Dropped silently before (new, export volume), or turned the bundled countryside on its side (edit)."""
    from app import cli as editor_cli

    monkeypatch.setattr(editor_cli, "run_editor", lambda *a, **k: 0)   # never a window, even when broken
    design = tmp_path / "fog.json"
    assert main(["new", "--preset", "ground-fog", "--out", str(design)]) == 0
    capsys.readouterr()
    assert main([a.format(tmp=tmp_path, design=design) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--up z: says which axis of the --scene mesh is up; give --scene MESH" in err
    assert not (tmp_path / "d.json").exists() and not (tmp_path / "vol").exists()


def test_bench_measures_the_z_up_mesh_turned(files, capsys, monkeypatch):
    """``fogdesign bench --scene part.stl`` had no --up: the bench drew a CAD part on its side."""
    import fogcore.scene

    loaded = []

    def load(path, up=None):            # the real load, then stop: the frames are not what is tested
        loaded.append(real(path, up=up))
        raise SceneError(f"{path}: loaded")

    real = fogcore.scene.load_scene
    monkeypatch.setattr(fogcore.scene, "load_scene", load)
    assert main(["bench", "--quick", "--scene", str(files["z.stl"]), "--up", "z"]) == 1
    assert capsys.readouterr().err.strip() == f"fogdesign: {files['z.stl']}: loaded"
    _same_mesh(loaded[0], real(files["y.stl"]))

