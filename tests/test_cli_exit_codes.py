"""Every ``fogdesign`` subcommand: a bad flag exits 2, a bad file exits 1, each with one line on stderr.

``render`` used to exit 1 for a bad ``--size`` / ``--method`` / ``--fog-size`` while ``animate`` and
``export`` exited 2; the shader exports exited 1 for an ``--out`` that is a folder; argparse's own
errors printed the usage too. The rule is :class:`fogcore.errors.UsageError`'s. Run through the
real entry point (``fogcore.cli.main``, output captured at the file descriptors, so that anything
a library prints itself counts), and once as a process.
"""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from fogcore.cli import main
from fogcore.presets import PRESETS

ROOT = Path(__file__).resolve().parents[1]
SCENE = str(ROOT / "scenes" / "countryside.json")
GOOD = str(ROOT / "scenes" / "fig8-point-potentials.json")
PRESET = next(iter(PRESETS))


@pytest.fixture
def files(tmp_path):
    """(a design the loader refuses, a scene that is not JSON, a folder to write into)."""
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "fogdesign", "version": 1, "terms": [
        {"type": "sphere", "weight": 1.0, "center": [0, 0, 0], "radius": -1.0, "c": 1.0, "d": 1.0}]}))
    scene = tmp_path / "broken-scene.json"
    scene.write_text('{"nope')
    out = tmp_path / "out"
    out.mkdir()
    return str(bad), str(scene), out


#: subcommand -> (argv with a bad flag, argv with a bad file); {bad} {scene} {out} are filled in.
CASES = {
    "validate": (["validate", "--nope", GOOD], ["validate", "{bad}"]),
    "schema": (["schema", "--nope"], None),
    "new": (["new", "--preset", "nope", "--out", "{out}/n.json"],
            ["new", "--preset", PRESET, "--scene", "{scene}", "--out", "{out}/n.json"]),
    "new --out": (["new", "--preset", PRESET, "--out", "{out}/missing/n.json"], None),
    "fit": (["fit", GOOD, "--scene", SCENE, "--out", "{out}/missing/f.json"],
            ["fit", "{bad}", "--scene", SCENE, "--out", "{out}/f.json"]),
    "fit --scene": (["fit", GOOD, "--out", "{out}/f.json"], ["fit", GOOD, "--scene", "{scene}", "--out", "{out}/f.json"]),
    "export volume": (["export", "volume", GOOD, "--out", "{out}/v", "--resolution", "0"],
                      ["export", "volume", "{bad}", "--out", "{out}/v", "--bounds", "0,0,0,1,1,1"]),
    "export mitsuba": (["export", "mitsuba", GOOD, "--scene", SCENE, "--out", "{out}/m", "--resolution", "abc"],
                       ["export", "mitsuba", "{bad}", "--scene", SCENE, "--out", "{out}/m"]),
    "export blender": (["export", "blender", GOOD, "--scene", SCENE, "--out", "{out}/b.blend", "--time", "x"],
                       ["export", "blender", "{bad}", "--scene", SCENE, "--out", "{out}/b.blend"]),
    "export glsl": (["export", "glsl", GOOD, "--out", "{out}"],
                    ["export", "glsl", "{bad}", "--out", "{out}/f.glsl"]),
    "export hlsl": (["export", "hlsl", GOOD, "--out", "{out}/f.hlsl", "--prefix", "9x"],
                    ["export", "hlsl", "{bad}", "--out", "{out}/f.hlsl"]),
    "export wgsl": (["export", "wgsl", GOOD, "--out", "{out}/missing/f.wgsl"],
                    ["export", "wgsl", "{bad}", "--out", "{out}/f.wgsl"]),
    "export godot": (["export", "godot", GOOD, "--nope"], ["export", "godot", "{bad}", "--out", "{out}/f.gdshader"]),
    "export threejs": (["export", "threejs", GOOD, "--scene", SCENE, "--out", "{out}/p", "--size", "0x5"],
                       ["export", "threejs", GOOD, "--scene", "{scene}", "--out", "{out}/p"]),
    "render --size": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--size", "0x5"],
                      ["render", "{bad}", "--scene", SCENE, "--out", "{out}/r.png"]),
    "render --method": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--method", "nope"],
                        ["render", GOOD, "--scene", "{scene}", "--out", "{out}/r.png"]),
    "render --fog-size": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--fog-size", "abc"], None),
    "animate": (["animate", GOOD, "--scene", SCENE, "--out", "{out}/a.gif", "--fps", "0"],
                ["animate", "{bad}", "--scene", SCENE, "--out", "{out}/a.gif", "--fps", "5", "--duration", "1"]),
    "bench": (["bench", "--json", "{out}/missing/b.json"], ["bench", "--quick", "--scene", "{scene}"]),
    "bench-editor": (["bench-editor", "--size", "abc"], None),
    "bench-editor --design": (["bench-editor", "--steps", "0"], ["bench-editor", "--design", "{bad}"]),
    "bench-editor --scene": (None, ["bench-editor", "--scene", "{scene}"]),
    "edit": (["edit", "--nope"], None),
}


def _run(capfd, argv, files):
    bad, scene, out = files
    argv = [a.format(bad=bad, scene=scene, out=out) for a in argv]
    try:
        code = main(argv)
    except SystemExit as stop:      # argparse's own errors
        code = stop.code
    return code, capfd.readouterr().err


def _one_line(err: str) -> str:
    assert "Traceback" not in err and "internal error" not in err, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize("name", [n for n, (flag, _) in CASES.items() if flag])
def test_a_bad_flag_exits_2_in_one_line(capfd, files, name):
    code, err = _run(capfd, CASES[name][0], files)
    line = _one_line(err)
    assert code == 2, line
    assert list(files[2].iterdir()) == []       # nothing written


@pytest.mark.parametrize("name", [n for n, (_, bad) in CASES.items() if bad])
def test_a_bad_file_exits_1_in_one_line(capfd, files, name):
    code, err = _run(capfd, CASES[name][1], files)
    line = _one_line(err)
    assert code == 1, line
    assert "bad.json" in line or "broken-scene.json" in line, line
    assert list(files[2].iterdir()) == []


@pytest.mark.parametrize("name", [n for n, (_, bad) in CASES.items() if bad and "{bad}" in bad and n != "validate"])
def test_a_design_with_several_problems_is_one_line_too(capfd, files, name):
    """``validate`` lists every problem; the others say the first and how many more (the shader exports printed
    each problem on a line of its own, without the ``fogdesign:`` that starts every other message)."""
    Path(files[0]).write_text(json.dumps({"format": "fogdesign", "version": 1, "terms": [
        {"type": "sphere", "weight": 1.0, "center": [0, 0, 0], "radius": -1.0, "c": 1.0, "d": 1.0},
        {"type": "gaussian", "weight": 1.0, "center": [0, 0], "sigma": 1.0}]}))
    code, err = _run(capfd, CASES[name][1], files)
    line = _one_line(err)
    assert code == 1 and line.startswith("fogdesign: ") and line.endswith("(and 1 more problem)"), line


def test_the_entry_point_process_says_the_same(files):
    """The installed command's process: render's bad --method exits 2 in one line, its bad design 1."""
    bad, _, out = files
    for argv, status in (([GOOD, "--method", "nope"], 2), ([bad], 1)):
        result = subprocess.run([sys.executable, "-m", "fogcore.cli", "render", *argv, "--scene", SCENE,
                                 "--out", str(out / "r.png")], capture_output=True, text=True, timeout=120)
        assert result.returncode == status and len(result.stderr.splitlines()) == 1, result.stderr


#: Every subcommand with --camera, given a camera the scene does not have.
CAMERA_CASES = {
    "render": ["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png"],
    "animate": ["animate", GOOD, "--scene", SCENE, "--out", "{out}/a.gif", "--fps", "5", "--duration", "1"],
    "export mitsuba": ["export", "mitsuba", GOOD, "--scene", SCENE, "--out", "{out}/m"],
    "export blender": ["export", "blender", GOOD, "--scene", SCENE, "--out", "{out}/b.blend"],
    "export threejs": ["export", "threejs", GOOD, "--scene", SCENE, "--out", "{out}/p"],
}


@pytest.mark.parametrize("name", CAMERA_CASES)
def test_a_camera_the_scene_lacks_is_a_bad_flag(capfd, files, name):
    """``--camera moon`` names no camera of the scene: a bad flag value (exit 2), one line naming the flag,
    the scene and every camera it has; nothing written. It used to exit 1, as for a broken scene."""
    from fogcore.scene import load_scene

    code, err = _run(capfd, CAMERA_CASES[name] + ["--camera", "moon"], files)
    line = _one_line(err)
    assert code == 2, line
    cameras = sorted(load_scene(SCENE).cameras)
    assert len(cameras) > 1
    assert line == f"fogdesign: --camera 'moon': the scene {SCENE} has no such camera; choose one of " \
                   f"{', '.join(cameras)}", line
    assert list(files[2].iterdir()) == []


WIND = str(ROOT / "scenes" / "fig10-bridge-wind.json")
"""A design with a wind, so that a time moves its terms."""

#: Every time flag, given a time beyond the format's (fogcore.format_fields.MAX_TIME); {t} is filled in.
TIME_CASES = {
    "render --time": ["render", WIND, "--scene", SCENE, "--out", "{out}/r.png", "--size", "32x24", "--time={t}"],
    "animate --start": ["animate", WIND, "--scene", SCENE, "--out", "{out}/a.gif", "--fps", "1", "--duration", "1",
                        "--size", "32x24", "--start={t}"],
    "export volume --time": ["export", "volume", WIND, "--out", "{out}/v", "--resolution", "4",
                             "--bounds=-1,-1,-1,1,1,1", "--time=0,{t}"],
    "export volume --time range": ["export", "volume", WIND, "--out", "{out}/v", "--resolution", "4",
                                   "--bounds=-1,-1,-1,1,1,1", "--time={t}:{t}:1"],
    "export mitsuba --time": ["export", "mitsuba", WIND, "--scene", SCENE, "--out", "{out}/m", "--resolution", "4",
                              "--time={t}"],
}


@pytest.mark.parametrize("t", ["1e308", "-1e308", "100001"])
@pytest.mark.parametrize("name", TIME_CASES)
def test_a_time_beyond_the_formats_times_is_a_bad_flag(capfd, files, name, t):
    """``render --time 1e308`` was an internal error (the wind's displacement overflowed, then a math
    domain error) and the volume bake wrote a file from overflowing numbers; now every time flag takes
    seconds within the bound a design's own times have: exit 2, one line naming the flag and the range."""
    from fogcore.format_fields import MAX_TIME

    argv = [a.replace("{t}", t) for a in TIME_CASES[name]]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 2, line
    flag = next(a for a in argv if a.startswith("--") and t in a).split("=")[0]
    assert line.startswith(f"fogdesign: {flag} "), line
    assert line.endswith(f"within -{MAX_TIME:g} and {MAX_TIME:g} seconds"), line
    assert list(files[2].iterdir()) == []



#: An unknown flag after each (nested) subcommand -> (argv, the leftovers argparse reports).
UNKNOWN_FLAG_CASES = {
    "render": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--spp", "4"], "--spp 4"),
    "export mitsuba": (["export", "mitsuba", GOOD, "--scene", SCENE, "--out", "{out}/m", "--spp", "4"], "--spp 4"),
    "export glsl": (["export", "glsl", GOOD, "--out", "{out}/f.glsl", "--precision"], "--precision"),
    "new": (["new", "--preset", PRESET, "--out", "{out}/n.json", "extra.json"], "extra.json"),
    "fit": (["fit", GOOD, "--scene", SCENE, "--out", "{out}/f.json", "--up-axis", "z"], "--up-axis z"),
    "validate": (["validate", GOOD, "--strict"], "--strict"),
}


@pytest.mark.parametrize("name", UNKNOWN_FLAG_CASES)
def test_an_unknown_flag_names_the_subcommand_whose_help_lists_the_flags(capfd, files, name):
    """``fogdesign export mitsuba ... --spp 4`` said ``fogdesign: error: unrecognized arguments: --spp 4
    (see fogdesign --help)``: argparse leaves a subcommand's leftovers to the top parser, whose help
    lists no flag of any format. Now the subcommand that got them says so, exit 2, nothing written."""
    argv, leftovers = UNKNOWN_FLAG_CASES[name]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 2, line
    assert line == f"fogdesign {name}: error: unrecognized arguments: {leftovers} (see fogdesign {name} --help)"
    assert list(files[2].iterdir()) == []


#: A bake whose --out cannot be written: /proc takes no new files, even for root (CI runs as root).
UNWRITABLE_CASES = {
    "export volume": ["export", "volume", GOOD, "--out", "/proc/fogdesign-test/v", "--resolution", "4",
                      "--bounds", "0,0,0,1,1,1"],
    "export mitsuba": ["export", "mitsuba", GOOD, "--scene", SCENE, "--out", "/proc/fogdesign-test/m",
                       "--resolution", "4"],
}


@pytest.mark.parametrize("name", UNWRITABLE_CASES)
def test_a_bake_that_cannot_write_its_out_names_the_flag(capfd, files, name):
    """``export volume --out /proc/v`` said ``fogdesign: [Errno 2] No such file or directory: '/proc/v'``
    (and ``export blender`` named its hidden temporary file): no flag, no fix. A failed write exits 1
    with the line render and animate give: the flag, the path, the reason, what to do."""
    argv = UNWRITABLE_CASES[name]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 1, line
    out = argv[argv.index("--out") + 1]
    assert line == f"fogdesign: --out {out!r}: cannot write there (No such file or directory); " \
                   "give a path in a folder you can write to", line
    assert not Path(out).exists()


@pytest.mark.parametrize("name", ["clip.avi", "clip.webm", "clip.png", "clip.MOV"])
def test_animate_refuses_an_out_whose_suffix_it_does_not_write(capfd, files, name):
    """``animate --out clip.avi`` recorded a folder named ``clip.avi`` full of PNGs (anything but .gif
    and .mp4 was taken for a folder). A suffix animate does not write is a bad flag: exit 2, one line
    saying what it writes; an existing folder keeps working whatever its name."""
    argv = ["animate", GOOD, "--scene", SCENE, "--out", f"{{out}}/{name}", "--fps", "1", "--duration", "1",
            "--size", "32x24"]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 2, line
    suffix = name[name.index("."):]
    assert line == f"fogdesign: --out '{files[2] / name}': a recording is a folder of PNG frames, a .gif or " \
                   f"an .mp4, not {suffix}; give a folder name without a suffix, or end it in .gif or .mp4", line
    assert list(files[2].iterdir()) == []
    (files[2] / name).mkdir()
    code, err = _run(capfd, argv, files)
    assert code == 0, err
    assert [p.name for p in (files[2] / name).iterdir()] == ["frame_00000.png"]


@pytest.mark.parametrize("out", ["", "  "])
def test_animate_refuses_an_empty_out(capfd, files, monkeypatch, out):
    """``--out ''`` (an empty variable in a script) is ``Path('')``, the current folder: animate wrote
    its frames among whatever files were there. It is a bad flag: exit 2, one line, nothing written."""
    monkeypatch.chdir(files[2])
    argv = ["animate", GOOD, "--scene", SCENE, "--out", out, "--fps", "1", "--duration", "1", "--size", "32x24"]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 2, line
    assert line == f"fogdesign: --out {out!r}: no file or folder named; give a folder for PNG frames, " \
                   "or a .gif or .mp4", line
    assert list(files[2].iterdir()) == []


#: JSON that Python's reader refuses with something else than a JSONDecodeError.
CHOKING_JSON = {
    "a 5000-digit number": ("9" * 5000, "has more than 4300 digits"),
    "arrays nested 100000 deep": ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
}


@pytest.mark.parametrize("what", CHOKING_JSON)
@pytest.mark.parametrize("role", ["design", "scene"])
def test_json_the_reader_chokes_on_is_a_bad_file(capfd, files, tmp_path, role, what):
    """A 5000-digit number was an internal error (exit 3: Python's int-string limit raises a plain
    ValueError), and so was a deeply nested scene (RecursionError; the design loader caught that one).
    Both are a bad file: exit 1, one line naming it and the fix, nothing written."""
    value, words = CHOKING_JSON[what]
    path = tmp_path / f"choking-{role}.json"
    if role == "design":
        path.write_text('{"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": '
                        f'{value}}}]}}')
        argv = ["render", str(path), "--scene", SCENE, "--out", "{out}/r.png"]
    else:
        path.write_text(f'{{"mesh": "countryside.glb", "ambient": {value}}}')
        argv = ["render", GOOD, "--scene", str(path), "--out", "{out}/r.png"]
    code, err = _run(capfd, argv, files)
    line = _one_line(err)
    assert code == 1, line
    assert str(path) in line and words in line, line
    assert list(files[2].iterdir()) == []


#: A value that starts with a minus and is no number: argparse took each for an unknown flag and said
#: ``argument --time: expected one argument``, which names neither the value nor the fix.
NEGATIVE_TEXT_CASES = {
    "export volume --time range": (["export", "volume", WIND, "--out", "{out}/v", "--resolution", "2",
                                    "--bounds", "-1,-1,-1,1,1,1", "--time", "-2:2:1"], 0, None),
    "animate --frames": (["animate", GOOD, "--scene", SCENE, "--out", "{out}/a", "--fps", "1",
                          "--duration", "2", "--frames", "-1:2"], 2, "fogdesign: --frames '-1:2': "),
    "render --size": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--size", "-800x600"], 2,
                      "fogdesign: --size '-800x600': "),
    "render --fog-size": (["render", GOOD, "--scene", SCENE, "--out", "{out}/r.png", "--fog-size", "-5x5"], 2,
                          "fogdesign: --fog-size '-5x5': "),
}


@pytest.mark.parametrize("name", NEGATIVE_TEXT_CASES)
def test_a_value_starting_with_a_minus_reaches_its_flag(capfd, files, name):
    """``--time -2:2:1`` is a range of times (it bakes 5 volumes); ``--frames -1:2`` and ``--size -800x600``
    are refused by their own flag's parser, in its words, not by argparse as a missing value."""
    argv, status, start = NEGATIVE_TEXT_CASES[name]
    code, err = _run(capfd, argv, files)
    if status == 0:
        assert code == 0, err
        assert len(json.loads((files[2] / "v" / "volume.json").read_text())["time"]) == 5
        return
    line = _one_line(err)
    assert code == 2 and line.startswith(start), line
    assert list(files[2].iterdir()) == []


#: Commands that take a design, run on one with a misspelt field; {design} {out} are filled in.
TYPO_CASES = {
    "export glsl": ["export", "glsl", "{design}", "--out", "{out}/f.glsl"],
    "export volume": ["export", "volume", "{design}", "--out", "{out}/v", "--resolution", "2",
                      "--bounds", "-1,-1,-1,1,1,1"],
    "render": ["render", "{design}", "--scene", SCENE, "--size", "32x24", "--out", "{out}/r.png"],
    "animate": ["animate", "{design}", "--scene", SCENE, "--size", "32x24", "--fps", "1", "--duration", "1",
                "--out", "{out}/a.gif"],
}


@pytest.mark.parametrize("name", TYPO_CASES)
def test_a_misspelt_field_is_said_not_dropped_in_silence(capfd, tmp_path, name):
    """``"fog_colour"`` is no field of the format: the design loads (unknown fields are kept), ``validate``
    warns, but render, animate and the exports used the default colour without a word. Now each says it on
    stderr, one line naming the file, the field and the likely fix, and does its work (exit 0)."""
    doc = json.loads(Path(GOOD).read_text())
    doc["fog_colour"] = [1.0, 0.0, 0.0]
    design = tmp_path / "typo.json"
    design.write_text(json.dumps(doc))
    out = tmp_path / "out"
    out.mkdir()
    code = main([a.format(design=design, out=out) for a in TYPO_CASES[name]])
    err = capfd.readouterr().err
    assert code == 0, err
    assert err == f"fogdesign: {design}: warning: /fog_colour: unknown field, kept as is (did you mean " \
                  "'fog_color'?)\n", err
