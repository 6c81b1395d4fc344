"""Presets and ``fogdesign new`` / ``fogdesign --version``: what the user runs first."""
import subprocess
from dataclasses import replace
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import trimesh

import fogcore
from fogcore.fit import fit_to_scene
from fogcore.presets import PRESETS, REFERENCE_BOUNDS, REFERENCE_EYE, instantiate, preset, starter

ROOT = Path(__file__).resolve().parents[2]
REQUIRED = {"valley-morning-mist", "ground-fog", "sea-fog-bank", "city-haze", "fog-in-hollows", "drifting-wisps"}


def run(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", *args], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)


def test_the_presets_the_issue_asks_for_exist_and_use_term_families_only():
    assert REQUIRED <= set(PRESETS)
    for name in PRESETS:
        design = preset(name).design()
        assert design.terms and all(type(t) in fogcore.TERM_TYPES.values() for t in design.terms)
        assert fogcore.validate(design) == []
        assert fogcore.loads(fogcore.dumps(design)) == design  # a file the loader takes back as it is


def test_the_reference_bounds_are_the_bundled_countryside():
    from fogcore.scene import load_scene

    countryside = load_scene(ROOT / "scenes" / "countryside.json")
    assert np.allclose(countryside.bounds, REFERENCE_BOUNDS, atol=1e-3)
    assert np.array_equal(countryside.camera().eye, REFERENCE_EYE)      # the view the presets are drawn for


@pytest.mark.parametrize("bounds", [[[-0.1, 0.0, -0.1], [0.1, 0.2, 0.1]], [[0.0, 20.0, 0.0], [5000.0, 400.0, 5000.0]]])
def test_instantiate_fits_the_preset_to_the_scene(bounds):
    for name in PRESETS:
        assert instantiate(name, bounds) == fit_to_scene(preset(name).design(), REFERENCE_BOUNDS, bounds)
    layer = next(t for t in instantiate("ground-fog", bounds).terms if t.type == "polynomial")
    v = (bounds[1][1] - bounds[0][1]) / (REFERENCE_BOUNDS[1][1] - REFERENCE_BOUNDS[0][1])
    bottom = layer.offset[0] - layer.half_width[0]
    assert bottom == pytest.approx(bounds[0][1])  # the slab lies on the floor of the new scene
    assert layer.half_width[0] == pytest.approx(3.0 * v)  # 6 m of the valley's 29 m height, scaled


def test_unknown_preset_names_the_choices():
    with pytest.raises(ValueError, match="ground-fog"):
        preset("fog-of-war")


def test_new_list_prints_one_preset_a_line_name_first():
    result = run("new", "--list")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert [line.split()[0] for line in lines] == list(PRESETS)
    assert all(PRESETS[line.split()[0]].title in line for line in lines)


def test_new_writes_the_preset_fitted_to_a_20_cm_mesh(tmp_path):
    mesh = tmp_path / "product.stl"
    trimesh.creation.box(extents=(0.2, 0.2, 0.2)).export(mesh)
    out = tmp_path / "fog.json"
    result = run("new", "--preset", "sea-fog-bank", "--scene", str(mesh), "--out", str(out))
    assert result.returncode == 0, result.stderr
    from fogcore.scene import load_scene

    bounds = load_scene(mesh).bounds
    assert np.allclose(bounds, [[-0.1, -0.1, -0.1], [0.1, 0.1, 0.1]])
    expected = instantiate("sea-fog-bank", bounds, load_scene(mesh).camera().eye)
    assert fogcore.dumps(fogcore.load(out)) == fogcore.dumps(expected)
    bank = next(t for t in expected.terms if t.type == "polynomial")
    assert max(bank.half_width) < 0.2  # a bank over the object, not over a 200 m valley


def _site(folder: Path) -> Path:
    """A 50 m square of ground with a 12 m tower (a glb in ``folder``), framed from outside by its camera."""
    mesh = folder / "site.glb"
    trimesh.util.concatenate([trimesh.creation.box(extents=(50, 0.2, 50)),
                              trimesh.creation.box(extents=(4, 12, 4))]).export(mesh)
    return mesh


def test_seen_from_outside_the_scene_the_sky_distance_reaches_past_it(tmp_path):
    """A 50 m model framed from 83 m away got valley-morning-mist's sky distance scaled to 64 m: the
    sky pixels saw no fog in front of the model, which stood in a clear blue sky. From an eye outside
    the bounds the sky distance reaches the bounds' farthest corner (within the max distance); from
    an eye inside them (the bundled scenes' cameras) the preset is as authored. (From outside, weights
    may also fall: tests/core/test_starting_fog.py.)"""
    from fogcore.scene import load_scene

    scene = load_scene(_site(tmp_path))
    eye, (low, high) = scene.camera().eye, scene.bounds
    assert not np.all((low <= eye) & (eye <= high))                  # a framing camera, outside
    corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])
    far = np.linalg.norm(corners - eye, axis=1).max()
    for name in PRESETS:
        fitted, seen = instantiate(name, scene.bounds), instantiate(name, scene.bounds, eye)
        assert seen.sky_distance == pytest.approx(min(max(fitted.sky_distance, far), fitted.max_distance))
        assert all(0 < abs(a.weight) <= abs(b.weight) for a, b in zip(seen.terms, fitted.terms))  # test_starting_fog
        same = replace(seen, sky_distance=fitted.sky_distance,
                       terms=tuple(replace(a, weight=b.weight) for a, b in zip(seen.terms, fitted.terms)))
        assert fogcore.dumps(same) == fogcore.dumps(fitted)
    assert instantiate("valley-morning-mist", scene.bounds).sky_distance < far      # the case it mends
    countryside = load_scene(ROOT / "scenes" / "countryside.json")
    for name in PRESETS:
        assert fogcore.dumps(instantiate(name, countryside.bounds, countryside.camera().eye)) == \
            fogcore.dumps(instantiate(name, countryside.bounds))


@pytest.mark.parametrize("args, status, message", [
    (["new", "--preset", "fog-of-war", "--out", "x.json"], 2, "choose one of valley-morning-mist"),
    (["new", "--preset", "ground-fog"], 2, "give --out DESIGN.json (and --preset NAME, or none for the starter"),
    (["new", "--preset", "ground-fog", "--scene", "no-such-scene.glb", "--out", "x.json"], 1, "no such file"),
    (["new", "--preset", "ground-fog", "--out", "no/such/folder/x.json"], 2, "does not exist; create it first"),
])
def test_new_refuses_bad_input_in_one_line(args, status, message):
    result = run(*args)
    assert result.returncode == status
    assert message in result.stderr and "Traceback" not in result.stderr
    assert not (ROOT / "x.json").exists()


@pytest.mark.parametrize("size, words", [
    (1e12, "is out of range; it must be <= 1e+09 (the fit scales lengths by"),   # the fog would leave the bounds
    (1e300, "vertex coordinates beyond a float32's range"),                       # the mesh itself overflows
])
def test_new_refuses_a_scene_too_large_in_one_line(tmp_path, size, words):
    """``fogdesign new --scene`` on a huge mesh: one line naming the scene, exit 1 (it was an internal error
    for 1e300, and the fitted fog would break the format's bounds for 1e12)."""
    mesh = tmp_path / "huge.obj"
    mesh.write_text(f"v {-size} 0 {-size}\nv {size} 0 {-size}\nv 0 {size} {size}\nf 1 2 3\n")
    out = tmp_path / "fog.json"
    result = run("new", "--preset", "ground-fog", "--scene", str(mesh), "--out", str(out))
    assert result.returncode == 1 and not out.exists()
    line, = result.stderr.splitlines()
    assert line.startswith(f"fogdesign: {mesh}: ") and words in line, line


def test_version_prints_the_package_version():
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    result = run("--version")
    assert result.returncode == 0 and result.stdout.strip() == f"fogdesign {version}"


def test_the_starter_is_fitted_to_the_scene_and_as_authored_over_the_countryside(tmp_path):
    """File > New over a 50 m model kept the valley's 1000 m max distance and its 200 m haze: the
    starter is authored over the countryside and fitted as the presets are."""
    from fogcore.scene import load_scene

    countryside = load_scene(ROOT / "scenes" / "countryside.json")
    authored = starter()
    assert starter(countryside.bounds, countryside.camera().eye) == authored
    assert (authored.max_distance, [t.weight for t in authored.terms]) == (1000.0, [0.002, 0.02])
    site = _site(tmp_path)
    scene = load_scene(site)
    fitted = starter(scene.bounds, scene.camera().eye)
    scale = 50 / (REFERENCE_BOUNDS[1][2] - REFERENCE_BOUNDS[0][2])
    assert fitted.max_distance == pytest.approx(1000 * scale)
    # the haze as fitted is 0.002 / scale; seen from the framing camera, 2.8 times farther for the scene's
    # width than the valley's, it is lighter (how much: tests/core/test_starting_fog.py)
    assert 0.002 / scale / 4 < fitted.terms[0].weight < 0.002 / scale / 2
    assert fogcore.fit_design(fitted, scene.bounds) is fitted
    result = run("new", "--scene", str(site), "--out", str(tmp_path / "new.json"))   # no --preset: File > New's
    assert result.returncode == 0, result.stderr
    assert fogcore.load(tmp_path / "new.json") == fitted
    assert result.stdout == f"{tmp_path / 'new.json'}: 'new fog' fitted to {site}\n"
