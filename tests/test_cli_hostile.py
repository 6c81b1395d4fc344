"""Hostile input on the command line (a pass over every subcommand with files and values made to
break it, ``/tmp/badinput/fuzz.py`` in the badinput branch's report): each case here once ended in a
traceback, an ``internal error`` (exit 3), a message of several lines or one naming neither the file
nor the flag. Run as processes through ``python -m fogcore.cli``, what the ``fogdesign`` entry point
calls, so that whatever a library prints counts.
"""
import resource
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENE = str(ROOT / "scenes" / "countryside.json")
GOOD = str(ROOT / "scenes" / "fig8-point-potentials.json")
MEMORY = 2 << 30
"""The data limit of each run (RLIMIT_DATA): a reader that takes what it is given without end fails
fast with a MemoryError instead of filling the machine."""


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_DATA, (MEMORY, MEMORY))


def fogdesign(*argv, cwd=None):
    """(exit status, stderr) of ``fogdesign ARGV`` as a process."""
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", *map(str, argv)], capture_output=True,
                            text=True, timeout=120, cwd=cwd, preexec_fn=_limit_memory, stdin=subprocess.DEVNULL)
    return result.returncode, result.stderr


def one_line(err: str) -> str:
    assert "Traceback" not in err and "internal error" not in err, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def filled(argv, **names):
    return [a.format(**names) for a in argv]


@pytest.mark.parametrize("argv", [["validate", "{design}"], ["export", "glsl", "{design}", "--out", "{tmp}/f.glsl"]],
                         ids=lambda a: a[0])
def test_a_design_that_never_ends_is_refused_at_the_size_limit(tmp_path, argv):
    """/dev/zero (a device: its size reads 0) was read whole, until memory ran out: exit 3, MemoryError."""
    code, err = fogdesign(*filled(argv, design="/dev/zero", tmp=tmp_path))
    line = one_line(err)
    assert code == 1, err
    assert "/dev/zero" in line and "16777216" in line, line


LONG = "x" * 300        # one name longer than a file system allows (255 bytes): ENAMETOOLONG


@pytest.mark.parametrize("argv", [
    ["new", "--out", "{out}"],
    ["fit", GOOD, "--scene", SCENE, "--out", "{out}"],
], ids=lambda a: a[0])
def test_an_out_name_too_long_for_the_file_system_is_one_line(tmp_path, argv):
    """new and fit asked Path.is_dir() whether --out was a folder, which raises for a name too long
    (only 'not there' is an answer): internal error, exit 3. It is a write that fails: exit 1, the
    system's words."""
    out = tmp_path / f"{LONG}.json"
    code, err = fogdesign(*filled(argv, out=out))
    line = one_line(err)
    assert code == 1, err
    assert str(out) in line and "File name too long" in line, line
    assert list(tmp_path.iterdir()) == []


SURROGATE_DESIGN = ('{"format": "fogdesign", "version": 1, "name": "fog \\ud800", "terms": '
                    '[{"type": "constant", "weight": 0.01}]}')
"""A design whose name is the JSON escape of half a surrogate pair: json.loads keeps it as a str that
no UTF-8 writer takes."""


@pytest.mark.parametrize("argv", [
    ["validate", "{design}"],
    ["export", "mitsuba", "{design}", "--scene", SCENE, "--resolution", "4", "--out", "{tmp}/mi"],
    ["export", "threejs", "{design}", "--scene", SCENE, "--out", "{tmp}/page"],
], ids=lambda a: a[1] if a[0] == "export" else a[0])
def test_a_lone_surrogate_escape_is_refused_at_load_with_its_place(tmp_path, argv):
    """validate called it valid; mitsuba's scene.xml and three.js's page, written as UTF-8, failed on
    it: internal error, UnicodeEncodeError, exit 3."""
    design = tmp_path / "d.json"
    design.write_text(SURROGATE_DESIGN)
    code, err = fogdesign(*filled(argv, design=design, tmp=tmp_path))
    line = one_line(err)
    assert code == 1, err
    assert f"{design}: /name: " in line and "surrogate" in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.json"]


@pytest.mark.parametrize("where, pointer", [("namé", "/namé"), ("\\ud800", "/\\ud800")])
def test_a_lone_surrogate_under_a_non_ascii_or_surrogate_key_is_named_by_its_place(tmp_path, where, pointer):
    """The place was ASCII-decoded after a backslash escape of the surrogate alone: under the key 'namé' that
    decode failed, an internal error (exit 3). A key that is itself half a pair shows its escape."""
    design = tmp_path / "d.json"
    design.write_text('{"format": "fogdesign", "version": 1, "' + where + '": "\\ud800", "terms": []}',
                      encoding="utf-8")
    code, err = fogdesign("validate", design)
    line = one_line(err)
    assert code == 1 and line.startswith(f"{design}: {pointer}: the string holds half of a UTF-16 surrogate"), err


def test_a_surrogate_pair_escape_is_one_character_and_loads(tmp_path):
    design = tmp_path / "d.json"
    design.write_text(SURROGATE_DESIGN.replace("\\ud800", "\\ud83c\\udf2b"))     # U+1F32B FOG
    code, err = fogdesign("validate", design)
    assert code == 0 and err == "", err


KEY = "bad\nkey\x1b[31m"
"""An unknown field's name with a newline and a terminal escape sequence (ESC [ 31 m: red text)."""


@pytest.mark.parametrize("argv, stream", [
    (["validate", "{design}"], "stdout"),
    (["export", "glsl", "{design}", "--out", "{tmp}/f.glsl"], "stderr"),
], ids=["validate", "export"])
@pytest.mark.parametrize("where", ["top", "term"])
def test_an_unknown_fields_odd_name_is_warned_about_in_one_printable_line(tmp_path, argv, stream, where):
    """The warning printed the name as it is: two lines, the second turning the terminal red."""
    import json

    doc = {"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 0.01}]}
    (doc if where == "top" else doc["terms"][0])[KEY] = 1
    design = tmp_path / "d.json"
    design.write_text(json.dumps(doc))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", *filled(argv, design=design, tmp=tmp_path)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    warnings = [line for line in getattr(result, stream).splitlines() if ": warning: " in line]
    pointer = "/bad\\nkey\\x1b[31m" if where == "top" else "/terms/0/bad\\nkey\\x1b[31m"
    assert len(warnings) == 1 and f"warning: {pointer}: unknown field, kept as is" in warnings[0], warnings
    assert "\x1b" not in result.stdout + result.stderr


@pytest.mark.parametrize("fmt", ["glsl", "wgsl"])
def test_an_origin_so_far_that_the_fog_leaves_the_bounds_names_the_design_and_the_flag(tmp_path, fmt):
    """The moved design's problem read '<... fitted to the scene>: ...; fit the design to a scene nearer its
    own size', naming neither the file nor --origin, and telling to fit a scene the command never read."""
    out = tmp_path / f"f.{fmt}"
    code, err = fogdesign("export", fmt, GOOD, "--origin=1e30,0,0", "--out", out)
    line = one_line(err)
    assert code == 1, err
    assert line.startswith(f"fogdesign: {GOOD}: relative to the world point (1"), line
    assert "is out of range" in line and "take a world point nearer the fog as the origin (--origin)" in line, line
    assert "fitted to the scene" not in line and not out.exists()


def test_an_empty_bounds_is_a_bad_flag_not_the_default_box(tmp_path):
    """``--bounds=`` (a variable that expanded to nothing) baked the default box without a word."""
    code, err = fogdesign("export", "volume", GOOD, "--resolution", "4", "--bounds=", "--out", tmp_path / "v")
    line = one_line(err)
    assert code == 2 and line.startswith("fogdesign: --bounds '': give 6 finite numbers"), err
    assert not (tmp_path / "v").exists()


def test_threejs_refuses_an_empty_out_rather_than_take_the_current_folder(tmp_path):
    """``--out ""`` is Path("") (the current folder), which an empty working folder let the page fill."""
    code, err = fogdesign("export", "threejs", GOOD, "--scene", SCENE, "--out", "", cwd=tmp_path)
    line = one_line(err)
    assert code == 2 and line == "fogdesign: --out '': no folder named; give the folder to write the page into", err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("fmt", ["volume", "mitsuba"])
def test_folder_exports_refuse_an_empty_out_rather_than_fill_the_current_folder(tmp_path, fmt):
    """``--out ""`` is Path("") (the current folder): export mitsuba wrote scene.xml, meshes/ and density.vol
    into the folder the command ran in."""
    code, err = fogdesign("export", fmt, GOOD, "--scene", SCENE, "--resolution", "4", "--out", "", cwd=tmp_path)
    line = one_line(err)
    assert code == 2 and line.startswith("fogdesign: --out '': no folder named; give the folder to write into"), err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("prefix", ["gl", "gl_"])
def test_a_prefix_glsl_reserves_is_a_bad_flag(tmp_path, prefix):
    """``--prefix gl_`` named the functions gl_density ..., which GLSL reserves: the file did not compile."""
    out = tmp_path / "f.glsl"
    code, err = fogdesign("export", "glsl", GOOD, "--prefix", prefix, "--out", out)
    line = one_line(err)
    assert code == 2 and "GLSL reserves every name that starts with gl_" in line, err
    assert not out.exists()
