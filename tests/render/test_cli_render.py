"""``fogdesign render`` and ``fogdesign bench`` end to end."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fogcore.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
SCENE = str(SCENES / "countryside.json")
FIG6 = str(SCENES / "fig6-cosine-layers.json")


def test_render_writes_png_and_aux(tmp_path, capsys):
    out = tmp_path / "fig6.png"
    aux = tmp_path / "aux"
    code = main(["render", FIG6, "--scene", SCENE, "--size", "120x90", "--fog-size", "64x32", "--aa",
                 "--time", "1.5", "--out", str(out), "--aux", str(aux)])
    assert code == 0, capsys.readouterr().err
    img = np.asarray(Image.open(out))
    assert img.shape == (90, 120, 3) and img.std() > 3
    world = np.load(aux / "fog_world.npy")
    f = np.load(aux / "fog_transmittance.npy")
    eye = np.load(aux / "eye.npy")
    assert world.shape == (32, 64, 3) and f.shape == (32, 64) and eye.shape == (3,)
    assert world.dtype == f.dtype == eye.dtype == np.float32
    assert np.isfinite(f).all() and np.isnan(world[0, 0]).all() and np.isfinite(world[-1]).all()


@pytest.mark.parametrize("method,fog,expect", [("pixel", "32x32", (90, 120)), ("vertex", "full", (90, 120)),
                                               ("march-8", "40x30", (30, 40))])
def test_render_methods_and_aux_size(tmp_path, capsys, method, fog, expect):
    out = tmp_path / "x.png"
    code = main(["render", FIG6, "--scene", SCENE, "--camera", "house", "--size", "120x90", "--method", method,
                 "--fog-size", fog, "--out", str(out), "--aux", str(tmp_path)])
    assert code == 0, capsys.readouterr().err
    assert np.load(tmp_path / "fog_transmittance.npy").shape == expect


def _one_line_failure(capsys, argv, *needles, status=1):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == status
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def test_bad_inputs_are_one_line_exit_1_bad_flags_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "fogdesign", "version": 1, "terms": [{"type": "cosine", "weight": 1}]}')
    out = str(tmp_path / "o.png")
    _one_line_failure(capsys, ["render", str(bad), "--scene", SCENE, "--out", out], "bad.json")
    _one_line_failure(capsys, ["render", str(tmp_path / "missing.json"), "--scene", SCENE, "--out", out], "missing.json")
    _one_line_failure(capsys, ["render", FIG6, "--scene", str(tmp_path / "nope.json"), "--out", out], "nope.json")
    # bad flags exit 2
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--camera", "moon", "--out", out], "--camera",
                      "moon", "house", status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--size", "80x", "--out", out], "--size", status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--fog-size", "0x4", "--out", out], "--fog-size",
                      status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--method", "splat", "--out", out], "--method",
                      status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--time", "soon", "--out", out], "--time", status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--out", str(tmp_path / "o.jpg")], "--out", status=2)
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--out", str(tmp_path / "no" / "o.png")], "--out",
                      status=2)


def test_entry_point_bad_design_subprocess(tmp_path):
    """The real command line: a broken design file is one line on stderr and exit 1."""
    bad = tmp_path / "broken.json"
    bad.write_text("{ not json")
    proc = subprocess.run([sys.executable, "-m", "fogcore.cli", "render", str(bad), "--scene", SCENE,
                           "--out", str(tmp_path / "o.png")], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "broken.json" in lines[0] and "Traceback" not in proc.stderr


def test_bench_quick_json(tmp_path, capsys):
    target = tmp_path / "bench.json"
    assert main(["bench", "--quick", "--json", str(target)]) == 0
    printed = capsys.readouterr().out
    assert "GL renderer" in printed and "goals:" in printed
    result = json.loads(target.read_text())
    assert result["renderer"]
    records = result["records"]
    keys = {"scene", "size", "design", "method", "fog_size", "aa", "fps", "ms"}
    assert records and all(keys <= set(r) for r in records)
    assert {r["design"] for r in records} >= {"none", "constant", "fig7"}
    assert any("max_err" in r for r in records)
    assert all(r["ms"] > 0 and r["fps"] > 0 for r in records)
    # where the closed form's time goes, per family: fig 7 is two 1-axis periodic polynomials
    families = result["goals"]["families"]["fig7"]
    assert {k: v["terms"] for k, v in families["families"].items()} == {"polynomial 4/periodic": 2}
    assert families["all"]["fog_ms"] > 0 and "where fig7's closed form goes" in printed


def test_bench_json_that_cannot_be_written_is_refused_before_the_bench_runs(tmp_path, capsys):
    """``bench --json FOLDER`` ran the whole bench (minutes without --quick) and then said
    ``[Errno 21] Is a directory``, exit 1. A folder is a bad flag: exit 2 at once, one line, no table."""
    line = _one_line_failure(capsys, ["bench", "--json", str(tmp_path)], "--json", "is a folder", status=2)
    assert line.endswith("give the name of the JSON file to write"), line
    assert capsys.readouterr().out == ""


def test_bench_json_write_that_fails_names_the_flag(capsys):
    """A --json the bench cannot write at the end (here under /proc, which takes no new file even for
    root) is one line naming the flag and the fix, exit 1, not Python's errno text."""
    target = "/proc/fogdesign-test-bench.json"
    code = main(["bench", "--quick", "--json", target])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1
    assert err[-1] == f"fogdesign: --json {target!r}: cannot write it (No such file or directory); " \
                      "give a path in a folder you can write to", err[-1]


def test_a_render_whose_png_write_fails_keeps_the_old_image(tmp_path, capsys, monkeypatch):
    """``render --out`` wrote the PNG in place: a write that failed half way (a full disk) truncated the
    image that was there. Now it is written under a temporary name and renamed: the old file stays byte
    for byte, nothing else is left, one line names --out."""
    from PIL import PngImagePlugin

    out = tmp_path / "shot.png"
    assert main(["render", FIG6, "--scene", SCENE, "--size", "40x30", "--out", str(out)]) == 0
    before = out.read_bytes()

    def disk_full(im, fp, filename, *args, **kwargs):
        fp.write(b"\x89PNG\r\n\x1a\n half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(PngImagePlugin, "_save", disk_full)
    monkeypatch.setitem(PngImagePlugin.Image.SAVE, "PNG", disk_full)
    capsys.readouterr()
    line = _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, "--size", "40x30", "--time", "2",
                                      "--out", str(out)], "--out", "No space left on device")
    assert line.endswith("give a path in a folder you can write to"), line
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shot.png"]


@pytest.mark.parametrize("method,averages", [("pixel", False), ("vertex", False), ("adaptive", False),
                                             ("texture", True), ("march-8", True)])
def test_the_summary_says_aa_only_where_the_depth_is_averaged(tmp_path, capsys, method, averages):
    """``render --method pixel --aa`` printed ``pixel aa`` while the image was the one without --aa: only
    the texture and march methods average the depth map down to a fog texture. The line now says aa
    where the image shows it (checked against the same render without --aa)."""
    argv = ["render", FIG6, "--scene", SCENE, "--size", "80x60", "--fog-size", "20x15", "--method", method]
    assert main(argv + ["--out", str(tmp_path / "plain.png")]) == 0
    assert main(argv + ["--aa", "--out", str(tmp_path / "aa.png")]) == 0
    summary = capsys.readouterr().out.splitlines()[-1]
    changed = (tmp_path / "plain.png").read_bytes() != (tmp_path / "aa.png").read_bytes()
    assert changed == averages
    assert (" aa, " in summary) == averages, summary


def test_aux_files_are_complete_or_left_as_they_were(tmp_path, capsys, monkeypatch):
    """``--aux`` saved each array in place: a write that failed half way left a truncated .npy where the
    previous render's was. Each is now written under a temporary name and renamed."""
    from contextlib import nullcontext

    aux = tmp_path / "aux"
    argv = ["render", FIG6, "--scene", SCENE, "--size", "40x30", "--fog-size", "20x15",
            "--out", str(tmp_path / "a.png"), "--aux", str(aux)]
    assert main(argv) == 0
    before = {p.name: p.read_bytes() for p in aux.iterdir()}
    save = np.save

    def full_disk_on_the_transmittance(file, array, *args, **kwargs):
        if array.ndim == 2:
            with open(file, "wb") if isinstance(file, (str, Path)) else nullcontext(file) as handle:
                handle.write(b"\x93NUMPY half")
            raise OSError(28, "No space left on device")
        save(file, array, *args, **kwargs)

    monkeypatch.setattr(np, "save", full_disk_on_the_transmittance)
    capsys.readouterr()
    _one_line_failure(capsys, argv + ["--time", "2"], "--aux", "No space left on device")
    assert {p.name: p.read_bytes() for p in aux.iterdir()}.keys() == before.keys()
    assert (aux / "fog_transmittance.npy").read_bytes() == before["fog_transmittance.npy"]
    np.load(aux / "fog_world.npy")


def test_slice_places_the_density_slice_as_the_renderer_does(tmp_path, capsys, renderer, countryside):
    """``--slice x=-5`` draws the frame a FogRenderer draws with slice_axis x, slice_value -5; without
    the flag the plane is y = 0."""
    import fogcore
    from fogcore.render import RenderSettings

    cases = {"x": (["--slice", "x=-5"], "x", -5.0), "default": ([], "y", 0.0)}
    images = {}
    for label, (flag, _, _) in cases.items():
        out = tmp_path / f"{label}.png"
        code = main(["render", str(SCENES / "default.json"), "--scene", SCENE, "--size", "160x120",
                     "--view", "density_slice", *flag, "--out", str(out)])
        assert code == 0, capsys.readouterr().err
        images[label] = np.asarray(Image.open(out))
    with renderer.ctx:   # (the command's own context was current, then released)
        renderer.set_scene(countryside)
        renderer.set_design(fogcore.load(SCENES / "default.json"))
        for label, (_, axis, value) in cases.items():
            renderer.render(countryside.camera(), (160, 120),
                            RenderSettings(view="density_slice", slice_axis=axis, slice_value=value))
            np.testing.assert_array_equal(images[label], renderer.read_image()[..., :3])
    assert np.abs(images["x"].astype(int) - images["default"]).mean() > 5     # another plane


@pytest.mark.parametrize("argv,needle", [
    (["--view", "density_slice", "--slice", "w=1"], "give AXIS=VALUE"),
    (["--view", "density_slice", "--slice", "y=high"], "give AXIS=VALUE"),
    (["--view", "density_slice", "--slice", "y=inf"], "give AXIS=VALUE"),
    (["--view", "density_slice", "--slice", "z=2e9"], "within -1e+09 and 1e+09"),
    (["--slice", "y=2"], "add --view density_slice"),
])
def test_bad_slices_are_one_line_exit_2(tmp_path, capsys, argv, needle):
    _one_line_failure(capsys, ["render", FIG6, "--scene", SCENE, *argv, "--out", str(tmp_path / "o.png")],
                      "--slice", needle, status=2)
