"""The default box (1% of the peak, in closed form per term) and the `fogdesign export` command line."""
from __future__ import annotations

import json
import struct
import subprocess
import sys

import numpy as np
import pytest

import fogcore
from volume_samples import SCENES
from fogcore.export.extent import UnboundedError, design_extent
from fogcore.export.grid import BakeGrid, GridError, parse_times
from fogcore.scene import load_scene

FINITE = {"format": "fogdesign", "version": 1, "name": "finite",
          "wind": {"velocity": [2.0, 0.0, 0.0]},
          "terms": [{"type": "point", "weight": 0.3, "center": [0, 1, 0], "c": 1.0, "d": 0.5, "wind": 0.0},
                    {"type": "sphere", "weight": 0.2, "center": [6, 0, 2], "radius": 1.5, "c": 1.0, "d": 2.0,
                     "wind": 0.0},
                    {"type": "gaussian", "weight": 0.4, "center": [-4, 0, -3], "sigma": 1.2},
                    {"type": "line", "weight": 0.1, "point": [0, -3, 0], "direction": [0, 0, 1], "length": 6.0,
                     "c": 1.0, "d": 3.0, "wind": 0.0}]}


def test_box_holds_all_fog_above_one_percent_of_the_peak():
    design = fogcore.from_dict(FINITE)
    box = design_extent(design, [0.0])
    axes = [np.linspace(-40, 40, 81)] * 3
    x, y, z = np.meshgrid(*axes, indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    k = design.density(points)
    dense = points[k > 0.01 * k.max()]
    assert np.all(dense >= box[0]) and np.all(dense <= box[1])
    assert np.all(box[1] - box[0] < 3 * (dense.max(0) - dense.min(0)) + 2)    # and not far too big


def test_box_follows_the_wind_and_spans_the_times():
    gaussian = fogcore.from_dict(dict(FINITE, terms=FINITE["terms"][2:3]))      # the one term with wind
    b0, b5 = design_extent(gaussian, [0.0]), design_extent(gaussian, [5.0])
    np.testing.assert_allclose(b5, b0 + [10.0, 0.0, 0.0])                         # 2 m/s for 5 s along x
    design = fogcore.from_dict(FINITE)
    b0, b5 = design_extent(design, [0.0]), design_extent(design, [5.0])
    both = design_extent(design, [0.0, 5.0])
    np.testing.assert_allclose(both, [np.minimum(b0[0], b5[0]), np.maximum(b0[1], b5[1])])


@pytest.mark.parametrize("term", [
    {"type": "constant", "weight": 0.01},
    {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.1},
    {"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 10.0},
    {"type": "line", "weight": 0.1, "point": [0, 0, 0], "direction": [0, 1, 0], "c": 1.0, "d": 1.0},
    {"type": "polynomial", "weight": 0.1, "axes": [[1, 0, 0]], "half_width": 5.0, "control": [0, 1, 0],
     "tiling": "none"},
])
def test_a_term_that_fills_space_is_named(term):
    design = fogcore.from_dict(dict(FINITE, terms=FINITE["terms"] + [dict(term, name="wide")]))
    with pytest.raises(UnboundedError, match=rf"term 4 'wide' \({term['type']}\)"):
        design_extent(design, [0.0])


def test_time_ranges_and_lists():
    assert parse_times("2.5") == [2.5]
    assert parse_times("0,1.5, 3") == [0.0, 1.5, 3.0]
    assert parse_times("0:2:0.5") == [0.0, 0.5, 1.0, 1.5, 2.0]
    for bad in ("", "a", "0:1", "1:0:0.5", "0:1:0", "nan", "0:1e9:1e-3"):
        with pytest.raises(GridError):
            parse_times(bad)


def fogdesign(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=120)


def test_export_help_lists_the_formats():
    result = fogdesign("export", "--help")
    assert result.returncode == 0
    for name in ("volume", "mitsuba", "blender"):
        assert f"  {name} " in result.stdout


def test_export_volume_on_the_command_line(tmp_path):
    design = tmp_path / "finite.json"
    design.write_text(json.dumps(FINITE))
    result = fogdesign("export", "volume", design, "--out", tmp_path / "out", "--resolution", "8,6,4",
                       "--time", "0:1:1")
    assert result.returncode == 0, result.stderr
    assert "8 x 6 x 4 cells, 2 time steps, 7 files" in result.stdout
    assert np.load(tmp_path / "out" / "density_0001.npy").shape == (4, 6, 8)
    doc = json.loads((tmp_path / "out" / "volume.json").read_text())
    np.testing.assert_allclose(doc["bounds"], design_extent(fogcore.load(design), [0.0, 1.0]))


def test_one_resolution_is_the_cells_along_the_boxs_longest_side(tmp_path):
    """``--resolution N`` baked N^3 cells whatever the box: over a flat 200 x 30 x 200 box, cells 6.7 times taller
    than wide, and not the grid the editor's dialogs give for the same N. Now N is the cells along the box's
    longest side and the others in proportion, as the editor counts them: 128 over 200 x 30 x 200 is
    128 x 19 x 128 (30 / 200 x 128 = 19.2, rounded); the default, 128, is counted so too."""
    design = tmp_path / "finite.json"
    design.write_text(json.dumps(FINITE))
    for flags in (["--resolution", "128"], []):
        out = tmp_path / f"out{len(flags)}"
        result = fogdesign("export", "volume", design, "--out", out, "--bounds", "-100,0,-100,100,30,100",
                           "--format", "npy", *flags)
        assert result.returncode == 0, result.stderr
        assert result.stdout.startswith(f"{out}: 128 x 19 x 128 cells, 1 time step, 2 files"), result.stdout
        assert json.loads((out / "volume.json").read_text())["resolution"] == [128, 19, 128]
        assert np.load(out / "density.npy").shape == (128, 19, 128)                 # [z, y, x]


@pytest.mark.parametrize("fmt", ["mitsuba", "blender"])
@pytest.mark.parametrize("where, longest, expected", [
    # the countryside's bounds, 200 x 29.14 x 201.80: 128 x 200 / 201.80 = 126.9, 128 x 29.14 / 201.80 = 18.5
    ("countryside", 128, (127, 18, 128)),
    # a flat 100 x 100 ground under a haze: the box grown to 25 high, counted after it grew (40 x 25 / 100 = 10)
    ("flat ground", 40, (40, 10, 40)),
])
def test_scene_exports_count_one_resolution_along_the_box_they_bake(tmp_path, flat_ground, fmt, where, longest,
                                                                    expected):
    """``export mitsuba`` and ``export blender`` baked ``--resolution N`` as N^3 over the scene's box; now as N along
    its longest side (the box they bake: a flat scene's once grown), the grid the editor's scene dialogs give for
    N, which their line now says."""
    if fmt == "blender":
        pytest.importorskip("bpy")
    design, scene = ((SCENES / "fig8-point-potentials.json", SCENES / "countryside.json") if where == "countryside"
                     else (flat_ground.haze, flat_ground.scene))
    out = tmp_path / ("m" if fmt == "mitsuba" else "f.blend")
    result = fogdesign("export", fmt, design, "--scene", scene, "--resolution", longest, "--out", out)
    assert result.returncode == 0, result.stderr
    folder = out if fmt == "mitsuba" else tmp_path
    assert json.loads((folder / "volume.json").read_text())["resolution"] == list(expected)
    assert f" ({' x '.join(map(str, expected))} cells)" in result.stdout, result.stdout
    if fmt == "mitsuba":
        assert struct.unpack("<5i", (folder / "density.vol").read_bytes()[4:24])[1:4] == expected


def test_export_volume_writes_the_files_asked(tmp_path):
    """--format vdb: the .vdb (for Blender, Houdini) and volume.json alone, which names it alone; a 384 bake of
    all three wrote 626 MB where a Houdini user wanted one 226 MB file. Again with npy,vol over it: the .vdb,
    the earlier export's, goes (volume.json describes the folder), the two others come."""
    design = tmp_path / "finite.json"
    design.write_text(json.dumps(FINITE))
    out = tmp_path / "out"
    result = fogdesign("export", "volume", design, "--out", out, "--resolution", "6", "--format", "vdb")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["density.vdb", "volume.json"]
    assert json.loads((out / "volume.json").read_text())["files"] == {"vdb": "density.vdb"}
    result = fogdesign("export", "volume", design, "--out", out, "--resolution", "6", "--format", "VOL, npy")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["density.npy", "density.vol", "volume.json"]


@pytest.mark.parametrize("flags, message", [
    (["--resolution", "0"], "--resolution '0': give N or NX,NY,NZ"),
    (["--resolution", "4,4"], "--resolution '4,4'"),
    # N (now counted along the box's longest side) or NX,NY,NZ: one or three whole numbers from 1, as before
    (["--resolution=-3"], "--resolution '-3': give N or NX,NY,NZ, whole numbers from 1 to 4096 (N: cells along "
                          "the box's longest side"),
    (["--resolution", "1.5"], "--resolution '1.5': give N or NX,NY,NZ"),
    (["--resolution", "4,4,4,4"], "--resolution '4,4,4,4': give N or NX,NY,NZ"),
    (["--bounds", "0,0,0,1,1"], "--bounds '0,0,0,1,1': give 6 finite numbers"),
    (["--bounds", "0,0,0,1,-1,1"], "each of x1, y1, z1 must exceed"),
    # a flat box given on purpose: the axis named, and the fix (a size, or the scene's own box)
    (["--bounds", "0,0,0,1,0,1"], "--bounds '0,0,0,1,0,1': each of x1, y1, z1 must exceed x0, y0, z0 (y1 does not): "
                                  "give the box a size on every axis, or leave --bounds out"),
    (["--time", "0:x:1"], "--time '0:x:1'"),
    (["--format", "png"], "--format 'png': give any of npy, vol, vdb joined by commas, e.g. vdb or npy,vol"),
    (["--format", "vdb,"], "--format 'vdb,': give any of npy, vol, vdb"),
    # a box a .vol header cannot hold, cells OpenVDB's transform refuses: both were internal errors
    (["--bounds=-1e300,0,0,1e300,1,1"], "the files store the box as 32-bit floats"),
    (["--bounds", "0,0,0,1e-5,1e-5,1e-5", "--resolution", "4"], "too small for OpenVDB's transform"),
])
def test_bad_flags_exit_2_in_one_line(tmp_path, flags, message):
    result = fogdesign("export", "volume", SCENES / "fig8-point-potentials.json", "--out", tmp_path / "o", *flags)
    assert result.returncode == 2 and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not (tmp_path / "o").exists()


def test_a_design_without_extent_and_no_bounds_is_refused(tmp_path):
    result = fogdesign("export", "volume", SCENES / "fig8-point-potentials.json", "--out", tmp_path / "o")
    assert result.returncode == 1 and not (tmp_path / "o").exists()
    line, = result.stderr.strip().splitlines()
    assert "fig8-point-potentials.json: term 0 'haze' (constant) fills all space" in line
    assert "give --bounds x0,y0,z0,x1,y1,z1 or --scene SCENE" in line


def dense_points(design, lo, hi, n=41):
    """The points of an n^3 lattice over the box ``lo``..``hi`` where the design's K exceeds 1% of its largest
    there: where a bake must reach."""
    x, y, z = np.meshgrid(*(np.linspace(a, b, n) for a, b in zip(lo, hi)), indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    k = design.density(points)
    return points[k > 0.01 * k.max()]


def test_a_flat_ground_bakes_the_fog_above_it(tmp_path, flat_ground):
    """A scene that is one quad at y = 0 (bounds 0 high) was refused ("the max corner must exceed the min corner");
    now its box takes x and z from the scene and y from the fog: the puff's 1% region, or for a height fog that
    fills space, 25% of the scene's 100 up from the ground. The line says the box."""
    for design, y_range in ((flat_ground.haze, (0.0, 25.0)), (flat_ground.puff, None)):
        out = tmp_path / design.stem
        result = fogdesign("export", "volume", design, "--scene", flat_ground.scene, "--out", out,
                           "--resolution", "4,8,4")
        assert result.returncode == 0, result.stderr
        doc = json.loads((out / "volume.json").read_text())
        (x0, y0, z0), (x1, y1, z1) = doc["bounds"]
        assert (x0, z0, x1, z1) == (-50, -50, 50, 50)
        fog = fogcore.load(design)
        if y_range is not None:
            assert (y0, y1) == y_range
        else:                              # every point of the puff above 1% of its peak, the ground included
            dense = dense_points(fog, (-50, -30, -50), (50, 40, 50))
            assert y0 <= min(0.0, dense[:, 1].min()) and y1 >= dense[:, 1].max() and y1 - y0 < 40
        assert f"; box ({x0:g}, {y0:g}, {z0:g}) to ({x1:g}, {y1:g}, {z1:g}): the scene is flat in y" in result.stdout
        grid = BakeGrid(tuple(map(tuple, doc["bounds"])), (4, 8, 4))
        z, y, x = np.meshgrid(grid.centers(2), grid.centers(1), grid.centers(0), indexing="ij")
        np.testing.assert_allclose(np.load(out / "density.npy").ravel(),
                                   fog.density(np.stack([x.ravel(), y.ravel(), z.ravel()], 1)), rtol=1e-5, atol=1e-30)


def test_a_scene_with_height_keeps_its_bounds_and_its_line(tmp_path):
    result = fogdesign("export", "volume", SCENES / "fig10-bridge-wind.json", "--scene", SCENES / "countryside.json",
                       "--out", tmp_path / "o", "--resolution", "4")
    assert result.returncode == 0, result.stderr
    assert "; box" not in result.stdout and result.stdout.rstrip().endswith("volume.json)")
    scene = load_scene(SCENES / "countryside.json")
    assert json.loads((tmp_path / "o" / "volume.json").read_text())["bounds"] == scene.bounds.tolist()


def test_bad_files_exit_1(tmp_path):
    result = fogdesign("export", "volume", tmp_path / "nope.json", "--out", tmp_path / "o", "--bounds", "0,0,0,1,1,1")
    assert result.returncode == 1 and "nope.json" in result.stderr and "Traceback" not in result.stderr
    result = fogdesign("export", "mitsuba", SCENES / "fig8-point-potentials.json", "--scene", tmp_path / "no.json",
                       "--out", tmp_path / "o")
    assert result.returncode == 1 and "no.json: no such file" in result.stderr
    result = fogdesign("export", "blender", SCENES / "fig8-point-potentials.json", "--scene",
                       SCENES / "countryside.json", "--out", tmp_path / "x.txt")
    assert result.returncode == 2 and "ending in .blend" in result.stderr


def test_blender_without_bpy_says_what_to_install(tmp_path):
    code = ("import sys; sys.modules['bpy'] = None; from fogcore.cli import main; "
            f"sys.exit(main(['export', 'blender', {str(SCENES / 'fig8-point-potentials.json')!r}, '--scene', "
            f"{str(SCENES / 'countryside.json')!r}, '--out', {str(tmp_path / 'a.blend')!r}]))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    assert result.stderr.strip() == ("fogdesign: the blender format needs Blender's bpy module: "
                                     "pip install '.[blender]' in the fogdesign checkout (Python 3.11)")
    assert list(tmp_path.iterdir()) == []


def test_negative_values_need_no_equals_sign(tmp_path):
    """The README's ``export volume design.json --out bake/ --bounds -100,0,-100,100,40,100`` failed with
    ``argument --bounds: expected one argument``: argparse takes a value starting with '-' for a flag
    unless it is a plain number. A comma list of numbers (or a number with an exponent) is a value too."""
    from fogcore.cli import main

    design = str(SCENES / "fig10-bridge-wind.json")
    out = tmp_path / "bake"
    assert main(["export", "volume", design, "--out", str(out), "--resolution", "2",
                 "--bounds", "-100,0,-100,100,40,100", "--time", "-1e-1"]) == 0
    written = json.loads((out / "volume.json").read_text())
    assert written["bounds"] == [[-100, 0, -100], [100, 40, 100]] and written["time"] == -0.1


def test_a_terminated_bake_leaves_nothing(tmp_path):
    """``timeout 120 fogdesign export volume ... --resolution 2000`` killed by SIGTERM left its ``.part`` files
    (3.4 GB of them): only Ctrl+C ran the bake's cleanup. Now SIGTERM during a bake is a stop too: exit 143,
    one line, the folder as it was (here: not there). The signal comes from the bake's first progress call."""
    out = tmp_path / "bake"
    code = ("import os, signal, sys\n"
            "import fogcore.export.cli_common as cli\n"
            "def bar(description):\n"
            "    return (lambda done, total: os.kill(os.getpid(), signal.SIGTERM)), (lambda: None)\n"
            "cli.progress_bar = bar\n"
            "from fogcore.cli import main\n"
            f"sys.exit(main(['export', 'volume', {str(SCENES / 'fig10-bridge-wind.json')!r}, '--out', {str(out)!r},"
            " '--resolution', '64', '--bounds', '-1,-1,-1,1,1,1', '--time', '0,1']))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 143, (result.returncode, result.stderr)
    assert result.stderr == "fogdesign: export stopped (terminated); nothing was written\n"
    assert list(tmp_path.iterdir()) == []


def test_the_help_says_what_each_format_takes():
    """``export mitsuba --help`` and ``export blender --help`` offered ``--time`` as "a list T1,T2,... or a
    range", which both refuse (one baked time); ``export --help`` listed every format twice (a table in its
    description and argparse's own list)."""
    help_of = lambda *argv: fogdesign("export", *argv, "--help").stdout   # noqa: E731
    for fmt in ("mitsuba", "blender"):
        text = " ".join(help_of(fmt).split())
        assert "--time T the time to bake, seconds (default 0)" in text and "START:STOP:STEP" not in text, text
    assert "START:STOP:STEP" in " ".join(help_of("volume").split())
    text = help_of()
    for fmt in ("volume", "mitsuba", "blender", "glsl", "hlsl", "wgsl", "godot", "threejs"):
        assert len([line for line in text.splitlines() if line.split()[:1] == [fmt]]) == 1, text


@pytest.mark.parametrize("bounds, longest, expected", [
    (((-100, -1.8, -101.2), (100, 27.3, 100.6)), 128, (127, 18, 128)),   # the countryside: cells 1.57 x 1.62 x 1.58
    (((0, 0, 0), (14, 7, 9)), 10, (10, 5, 6)),
    (((0, 0, 0), (1, 1, 1)), 64, (64, 64, 64)),                          # a cube: as many on each axis
    (((0, 0, 0), (1000, 0.001, 1000)), 256, (256, 4, 256)),               # a sheet: 4 cells at least
    (((0, 0, 0), (1000, 0, 1000)), 8, (8, 4, 8)),                         # no size on an axis: the least too
    (((5e6, 0, 0), (5e6 + 3, 1, 2)), 9, (9, 4, 6)),                       # far out: the box's sizes count
])
def test_cells_along_the_longest_side_keep_the_cells_about_cubic(bounds, longest, expected):
    """The editor's grid dialogs count cells along the box's longest side and give the other sides cells of
    about that size (at 128, a 128^3 countryside grid had cells 0.23 high and 1.57 wide)."""
    from fogcore.export.grid import resolution_along_longest

    assert resolution_along_longest(bounds, longest) == expected
