"""What the exports may replace (:mod:`fogcore.overwrite`): a file the user names, or what an earlier export of
the same kind wrote, never another file of the user's that has one of the names an export picks itself.

Each refusal is exit 2, one line naming the folder and the fix, and leaves the folder as it was."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from fogcore.cli import main
from volume_samples import ROOT, SCENES

DESIGN = SCENES / "fig10-bridge-wind.json"
BRIDGE = SCENES / "bridge.json"
COUNTRY = SCENES / "countryside.json"


def snapshot(folder):
    """name -> bytes of every file under ``folder`` (folders as None)."""
    return {str(p.relative_to(folder)): None if p.is_dir() else p.read_bytes() for p in sorted(folder.rglob("*"))}


def refused(capsys, argv, folder, name):
    """``fogdesign argv`` refuses, in one line naming ``folder`` and ``name``, and changes nothing in ``folder``."""
    before = snapshot(folder)
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"folder {str(folder)!r}: its {name} is not from an earlier fogdesign export of this kind" in err, err
    assert "give a new or empty folder" in err and "nothing was written" in err
    assert snapshot(folder) == before


def ok(capsys, argv):
    code = main([str(a) for a in argv])
    assert code == 0, capsys.readouterr().err
    capsys.readouterr()


def volume(out, *flags):
    return ["export", "volume", DESIGN, "--scene", BRIDGE, "--resolution", "4", "--out", out, *flags]


# --- export volume ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["density.npy", "density.vdb", "volume.json"])
def test_volume_refuses_to_replace_the_users_file(tmp_path, capsys, name):
    (tmp_path / name).write_text("the user's own")
    refused(capsys, volume(tmp_path), tmp_path, name)


def test_volume_refuses_a_volume_json_of_another_tool(tmp_path, capsys):
    """A volume.json that lists density.npy but was not written by fogdesign does not make density.npy ours."""
    (tmp_path / "volume.json").write_text(json.dumps({"files": {"npy": "density.npy"}}))
    (tmp_path / "density.npy").write_text("the user's own")
    refused(capsys, volume(tmp_path), tmp_path, "density.npy")


def test_volume_refuses_a_file_its_earlier_export_did_not_write(tmp_path, capsys, blob):
    """An earlier export of the .vol alone does not own a density.npy put there later."""
    from fogcore.export.grid import BakeGrid
    from fogcore.export.volume import export_volume

    export_volume(blob, tmp_path, BakeGrid(((-1, -1, -1), (1, 1, 1)), (4, 4, 4)), formats=("vol",))
    (tmp_path / "density.npy").write_text("the user's own")
    refused(capsys, volume(tmp_path), tmp_path, "density.npy")


def test_volume_refuses_the_volume_of_a_mitsuba_scene(tmp_path, capsys):
    """The scene.xml places its density.vol by the bounds it was baked on: a plain volume export over it (another
    box) broke the scene without a word."""
    ok(capsys, ["export", "mitsuba", DESIGN, "--scene", BRIDGE, "--resolution", "4", "--out", tmp_path])
    served(capsys, volume(tmp_path, "--bounds", "0,0,0,1,1,1"), tmp_path,
           "its density.vol is from fogdesign's export for scene.xml, which reads it, and would be replaced")


def test_a_scene_export_refuses_a_plain_volume_and_says_whose_it_is(tmp_path, capsys):
    """The other way round: a Mitsuba scene over a plain volume export's files would take that bake for its own;
    the line said they were "not from an earlier fogdesign export", untrue: they are fogdesign's."""
    ok(capsys, volume(tmp_path))
    served(capsys, ["export", "mitsuba", DESIGN, "--scene", BRIDGE, "--resolution", "4", "--out", tmp_path],
           tmp_path, "its density.vol is from a plain fogdesign export volume and would be replaced")


def served(capsys, argv, folder, words):
    """``fogdesign argv`` refuses, in one line saying ``words`` of whose the volume is and the fix, and changes
    nothing in ``folder``."""
    before = snapshot(folder)
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert f"folder {str(folder)!r}: {words}; give another folder (one volume serves one file), or delete the " \
           "earlier export's volume.json and the files it lists first (nothing was written)" in err, err
    assert snapshot(folder) == before


def test_volume_writes_beside_other_files_and_over_its_earlier_export(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("keep")
    ok(capsys, volume(tmp_path))
    first = np.load(tmp_path / "density.npy")
    assert json.loads((tmp_path / "volume.json").read_text())["creator"] == "fogdesign"
    ok(capsys, volume(tmp_path, "--time", "3"))
    assert not np.array_equal(np.load(tmp_path / "density.npy"), first)      # replaced: the wind moved the fog
    assert (tmp_path / "notes.txt").read_text() == "keep"


def test_a_shorter_re_export_removes_the_earlier_exports_other_files(tmp_path, capsys):
    """A sequence of 3 steps, then one step: the folder holds the one bake its volume.json describes (a VDB
    sequence loader would read stale frames), and the user's file stays."""
    (tmp_path / "notes.txt").write_text("keep")
    ok(capsys, volume(tmp_path, "--time", "0:2:1"))
    assert (tmp_path / "density_0002.vdb").exists()
    ok(capsys, volume(tmp_path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["density.npy", "density.vdb", "density.vol", "notes.txt",
                                                           "volume.json"]


# --- export mitsuba ----------------------------------------------------------------------------------
def mitsuba(out):
    return ["export", "mitsuba", DESIGN, "--scene", BRIDGE, "--resolution", "4", "--out", out]


@pytest.mark.parametrize("name", ["scene.xml", "meshes", "density.vol"])
def test_mitsuba_refuses_to_replace_the_users_file_or_folder(tmp_path, capsys, name):
    if name == "meshes":
        (tmp_path / "meshes").mkdir()
        (tmp_path / "meshes" / "mine.ply").write_text("the user's own")
    else:
        (tmp_path / name).write_text("the user's own")
    refused(capsys, mitsuba(tmp_path), tmp_path, name)


def test_mitsuba_writes_over_its_earlier_export(tmp_path, capsys):
    ok(capsys, mitsuba(tmp_path))
    (tmp_path / "meshes" / "00_fences.ply").unlink()
    ok(capsys, mitsuba(tmp_path))
    assert (tmp_path / "meshes" / "00_fences.ply").exists()


# --- export threejs -----------------------------------------------------------------------------------
def threejs(out):
    return ["export", "threejs", DESIGN, "--scene", COUNTRY, "--out", out]


def test_threejs_refuses_the_users_own_page(tmp_path, capsys):
    """A three.js project of the user's, with their index.html and the fog.glsl of ``export glsl``: the page
    export replaces a folder whole, so it must not take this one for an earlier page."""
    (tmp_path / "index.html").write_text("<html>the user's own</html>")
    ok(capsys, ["export", "glsl", DESIGN, "--out", tmp_path / "fog.glsl"])
    refused(capsys, threejs(tmp_path), tmp_path, "fog.glsl")


def test_threejs_refuses_an_earlier_page_with_a_file_of_the_users(tmp_path, capsys):
    ok(capsys, threejs(tmp_path / "page"))
    (tmp_path / "page" / "notes.txt").write_text("keep")
    refused(capsys, threejs(tmp_path / "page"), tmp_path / "page", "notes.txt")


def test_threejs_replaces_its_earlier_page(tmp_path, capsys):
    ok(capsys, threejs(tmp_path / "page"))
    (tmp_path / "page" / "main.js").write_text("stale")
    ok(capsys, threejs(tmp_path / "page"))
    assert "stale" not in (tmp_path / "page" / "main.js").read_text()


# --- export godot: the .gdshaderinc beside the named file ---------------------------------------------
def test_godot_refuses_the_users_gdshaderinc_and_replaces_its_own(tmp_path, capsys):
    argv = ["export", "godot", DESIGN, "--out", tmp_path / "fog.gdshader"]
    (tmp_path / "fog.gdshaderinc").write_text("// the user's own\n")
    refused(capsys, argv, tmp_path, "fog.gdshaderinc")
    (tmp_path / "fog.gdshaderinc").unlink()
    ok(capsys, argv)
    (tmp_path / "fog.gdshader").write_text("the user named it: replaced")
    ok(capsys, argv)
    assert (tmp_path / "fog.gdshader").read_text().startswith("shader_type fog;")


# --- render --aux --------------------------------------------------------------------------------------
def test_render_aux_refuses_the_users_file_and_replaces_its_own(tmp_path, capsys):
    aux = tmp_path / "aux"
    aux.mkdir()
    (aux / "eye.npy").write_text("the user's own")
    argv = ["render", DESIGN, "--scene", BRIDGE, "--size", "32x24", "--fog-size", "16x12", "--out",
            tmp_path / "f.png", "--aux", aux]
    refused(capsys, argv, aux, "eye.npy")
    assert not (tmp_path / "f.png").exists()
    (aux / "eye.npy").unlink()
    ok(capsys, argv)
    record = json.loads((aux / "aux.json").read_text())
    assert record["creator"] == "fogdesign" and set(record["files"]) == set(record["arrays"])
    ok(capsys, argv[:-4] + ["--time", "1", *argv[-4:]])
    assert np.load(aux / "eye.npy").shape == (3,)


# --- export blender: density.vdb and volume.json beside the named .blend ------------------------------
def test_blender_refuses_the_users_density_vdb(tmp_path):
    (tmp_path / "density.vdb").write_text("the user's own")
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "blender", str(DESIGN), "--scene",
                             str(BRIDGE), "--resolution", "4", "--out", str(tmp_path / "bridge.blend")],
                            capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert result.returncode == 2, result.stderr
    assert f"folder {str(tmp_path)!r}: its density.vdb is not from an earlier fogdesign export" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["density.vdb"]
    assert (tmp_path / "density.vdb").read_text() == "the user's own"


def test_a_second_blend_in_the_folder_does_not_take_the_firsts_density_vdb(tmp_path):
    """Both read //density.vdb: exporting b.blend beside a.blend replaced a.blend's fog with b's, silently.
    a.blend again replaces its own."""
    def blender(name):
        return subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "blender", str(DESIGN), "--scene",
                               str(BRIDGE), "--resolution", "4", "--out", str(tmp_path / name)],
                              capture_output=True, text=True, timeout=300, cwd=ROOT)

    assert blender("a.blend").returncode == 0
    before = snapshot(tmp_path)
    result = blender("b.blend")
    assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
    assert (f"folder {str(tmp_path)!r}: its density.vdb is from fogdesign's export for a.blend, which reads it, "
            "and would be replaced; give another folder") in result.stderr
    assert snapshot(tmp_path) == before
    assert json.loads((tmp_path / "volume.json").read_text())["for"] == "a.blend"
    assert blender("a.blend").returncode == 0                  # its own again


def test_a_page_and_gdshaderinc_of_the_longest_name_are_known_as_earlier_exports(tmp_path, capsys):
    """The mark comes after the design's name (up to 1,000 characters, each '"' 6 in the escaped title)."""
    from fogcore.format_fields import MAX_NAME

    design = json.loads(DESIGN.read_text())
    design["name"] = '"' * MAX_NAME
    path = tmp_path / "long.json"
    path.write_text(json.dumps(design))
    for _ in range(2):
        ok(capsys, ["export", "threejs", path, "--scene", COUNTRY, "--out", tmp_path / "page"])
        ok(capsys, ["export", "godot", path, "--out", tmp_path / "fog.gdshader"])


@pytest.mark.parametrize("kind", ["volume", "mitsuba"])
def test_a_bake_from_before_the_record_is_refused_with_the_fix_that_works(capsys, tmp_path, kind):
    """A volume.json written before exports recorded ``creator`` (fogdesign's own, but unmarked) was refused as
    "not from an earlier fogdesign export", untrue and with no way to export there again. Now the line says
    why and what to do; doing it (deleting volume.json and the files it lists) lets the export through."""
    out = tmp_path / "bake"
    argv = (["export", "volume", DESIGN, "--out", out, "--resolution", "4", "--bounds", "-1,-1,-1,1,1,1"]
            if kind == "volume" else
            ["export", "mitsuba", DESIGN, "--scene", BRIDGE, "--out", out, "--resolution", "4"])
    ok(capsys, argv)
    record = json.loads((out / "volume.json").read_text())
    del record["creator"]
    record.pop("for", None)
    (out / "volume.json").write_text(json.dumps(record))
    before = snapshot(out)
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert err == (f"fogdesign: folder {str(out)!r}: its volume.json has no \"creator\": \"fogdesign\", so its "
                   "files are not replaced (bakes made before exports recorded what they wrote lack it); if "
                   "fogdesign baked them, delete volume.json and the files it lists and export again, or give a "
                   "new or empty folder (nothing was written)\n")
    assert snapshot(out) == before
    for name in [*record["files"].values(), "volume.json"]:
        (out / name).unlink()
    ok(capsys, argv)
    assert json.loads((out / "volume.json").read_text())["creator"] == "fogdesign"
