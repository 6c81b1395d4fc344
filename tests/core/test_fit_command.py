"""``fogdesign fit DESIGN --scene SCENE --out FITTED.json``: Design > Fit to Scene on the command line.

A new user with their own scene and a bundled design (figure 8's point potentials, placed over the
200 m valley) had no command to fit it: ``new`` makes presets only, and ``render`` drew the valley's
fog over a 4 m room. The fit is :func:`fogcore.fit.fit_design`'s; these tests check where the fog
lands, not how the fit computes it."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

import fogcore
from fogcore.cli import main
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
FIG8 = ROOT / "scenes" / "fig8-point-potentials.json"


@pytest.fixture
def room(tmp_path):
    """A room 4 m by 3 m, 2.6 m high: a floor and a back wall, as an OBJ (y up, metres)."""
    floor = trimesh.creation.box(extents=(4.0, 0.05, 3.0))
    floor.apply_translation((10.0, -0.025, 20.0))
    wall = trimesh.creation.box(extents=(4.0, 2.6, 0.1))
    wall.apply_translation((10.0, 1.3, 18.55))
    path = tmp_path / "room.obj"
    trimesh.util.concatenate([floor, wall]).export(path)
    return path


def test_fit_puts_the_designs_fog_in_the_scene_and_says_so(room, tmp_path, capsys):
    out = tmp_path / "fig8-room.json"
    assert main(["fit", str(FIG8), "--scene", str(room), "--out", str(out)]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith(f"{out}: {FIG8} fitted to {room}, 4 wide (lengths x")
    fitted, authored = fogcore.load(out), fogcore.load(FIG8)
    (_, y0, _), (_, y1, _) = load_scene(room).bounds
    points = [t for t in fitted.terms if t.type == "point"]
    assert len(points) == 4
    for p in points:        # the four trees' blobs stand over the room now: its 4 m square about (10, 20), its height
        assert abs(p.center[0] - 10.0) <= 2.0 and abs(p.center[2] - 20.0) <= 2.0 and y0 <= p.center[1] <= y1
    spread = np.ptp([p.center for p in points], axis=0)
    authored_spread = np.ptp([t.center for t in authored.terms if t.type == "point"], axis=0)
    assert max(spread[0], spread[2]) > 2.0              # spread over the room, not a dot in it
    ratio = spread[0] / authored_spread[0]
    assert fitted.max_distance == pytest.approx(authored.max_distance * ratio)        # distances scale alike
    assert fitted.terms[0].weight == pytest.approx(authored.terms[0].weight / ratio)  # the haze's visibility too


def test_fitting_a_fitted_design_writes_it_as_it_is(room, tmp_path, capsys):
    once, twice = tmp_path / "once.json", tmp_path / "twice.json"
    assert main(["fit", str(FIG8), "--scene", str(room), "--out", str(once)]) == 0
    capsys.readouterr()
    assert main(["fit", str(once), "--scene", str(room), "--out", str(twice)]) == 0
    assert capsys.readouterr().out.strip() == f"{twice}: {once} already fits {room}, written as it is"
    assert twice.read_bytes() == once.read_bytes()


def test_a_z_up_mesh_is_turned_before_the_fit(tmp_path, capsys):
    """``--up z`` as ``new`` and ``render`` take it: a 40 m site written z up, 2 m high once turned."""
    site = trimesh.creation.box(extents=(40.0, 30.0, 2.0))      # z up: 2 m high, 30 m deep
    path = tmp_path / "site.stl"
    site.export(path)
    out = tmp_path / "fit.json"
    assert main(["fit", str(FIG8), "--scene", str(path), "--up", "z", "--out", str(out)]) == 0
    heights = [t.center[1] for t in fogcore.load(out).terms if t.type == "point"]
    assert -1.0 - 1e-9 <= min(heights) and max(heights) <= 1.0 + 1e-9   # y is the turned z: -1 .. 1 m, not -15 .. 15


def test_a_short_view_is_noted_in_the_command_lines_words(room, tmp_path, capsys):
    """A design of a pattern alone fits any scene as it is; its max distance under the scene's width gets
    the editor's note, with the fix in the file's words (the editor's says "raise Max distance in the Fog
    settings", which a command line user has not got)."""
    design = tmp_path / "layers.json"
    design.write_text('{"format": "fogdesign", "version": 1, "max_distance": 2.5, "terms": [{"type": "cosine", '
                      '"weight": 0.2, "direction": [0, 1, 0], "wavelength": 1.0}]}')
    out = tmp_path / "fitted.json"
    assert main(["fit", str(design), "--scene", str(room), "--out", str(out)]) == 0
    assert capsys.readouterr().out.strip() == (
        f"{out}: {design} already fits {room}, written as it is; its max distance (2.5) is under the scene's width "
        "(4), so everything farther is fully fogged: raise the design's max_distance if that is not meant")
