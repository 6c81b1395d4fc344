"""export volume: the baked grid against the numpy density, and each file read back by its own library."""
from __future__ import annotations

import dataclasses
import json
import re
import struct
import subprocess

import numpy as np
import pytest

from volume_samples import centres_by_formula
from fogcore.export import volume
from fogcore.export.grid import BakeGrid
from fogcore.export.openvdb_module import openvdb

BOUNDS = ((-0.8, -0.6, -0.7), (0.9, 0.7, 0.75))
RES = (23, 17, 19)                                  # odd and unequal: a transposed axis cannot pass


@pytest.fixture
def baked(tmp_path, blob):
    """The blob's polynomial bump alone (exactly 0 outside its box, so the .vdb has inactive cells)."""
    grid = BakeGrid(BOUNDS, RES)
    bump = dataclasses.replace(blob, terms=blob.terms[:1])
    files = volume.export_volume(bump, tmp_path / "out", grid, [0.0], design_file="blob.json")
    return tmp_path / "out", grid, files


def test_npy_is_the_density_at_the_cell_centres(tmp_path, fig10):
    """fig. 10 at t = 7.3 s (tracks and wind moving): the npy equals FogDesign.density to 1e-5."""
    bounds, res = ((-60.0, -2.0, -40.0), (80.0, 30.0, 50.0)), (21, 9, 14)
    volume.export_volume(fig10, tmp_path, BakeGrid(bounds, res), [7.3])
    baked = np.load(tmp_path / "density.npy")
    assert baked.dtype == np.float32 and baked.shape == (14, 9, 21)
    truth = fig10.density(centres_by_formula(bounds, res).reshape(-1, 3), 7.3).reshape(14, 9, 21)
    np.testing.assert_allclose(baked, truth, rtol=1e-5, atol=0)
    assert not np.allclose(baked, fig10.density(centres_by_formula(bounds, res).reshape(-1, 3), 0.0)
                           .reshape(14, 9, 21), rtol=1e-3)          # the time was used


def test_vol_read_by_mitsuba_equals_the_npy(baked):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    out, grid, _ = baked
    npy = np.load(out / "density.npy")
    grid_read = mi.VolumeGrid(str(out / "density.vol"))
    assert list(grid_read.size()) == list(RES) and grid_read.channel_count() == 1
    np.testing.assert_array_equal(np.array(grid_read).reshape(npy.shape), npy)
    assert grid_read.max() == pytest.approx(float(npy.max()))
    header = (out / "density.vol").read_bytes()[:48]
    assert header[:4] == b"VOL\x03" and struct.unpack("<5i", header[4:24]) == (1, *RES, 1)
    np.testing.assert_allclose(struct.unpack("<6f", header[24:48]), [*BOUNDS[0], *BOUNDS[1]], rtol=1e-6)


def test_vdb_read_by_openvdb_equals_the_npy_with_centres_in_place(baked):
    out, grid, _ = baked
    npy = np.load(out / "density.npy")
    vdb = openvdb()
    grids, _ = vdb.readAll(str(out / "density.vdb"))
    assert [g.name for g in grids] == ["density"]
    g = grids[0]
    back = np.zeros(RES, np.float32)                 # (x, y, z)
    g.copyToArray(back, (0, 0, 0))
    np.testing.assert_array_equal(back.transpose(2, 1, 0), npy)
    # sparse: the cells that baked to exactly zero (outside the polynomial box and far from the blob) are off
    assert 0 < g.activeVoxelCount() == np.count_nonzero(npy) < npy.size
    centres = centres_by_formula(BOUNDS, RES)
    for i, j, k in [(0, 0, 0), (22, 16, 18), (5, 11, 3)]:
        np.testing.assert_allclose(g.transform.indexToWorld((i, j, k)), centres[k, j, i], rtol=0, atol=1e-9)
    assert g.gridClass == vdb.GridClass.FOG_VOLUME


def test_vdb_read_by_openvdb_10_vdb_print(baked):
    """Debian's OpenVDB 10 tool reads the file the bpy wheel's OpenVDB 12 wrote: counts, values, transform."""
    out, grid, _ = baked
    npy = np.load(out / "density.npy")
    text = subprocess.run(["vdb_print", "-l", "-m", str(out / "density.vdb")], capture_output=True, text=True,
                          check=True, timeout=60).stdout
    assert "Name: density" in text
    assert int(re.search(r"file_voxel_count: (\d+)", text).group(1)) == np.count_nonzero(npy)
    assert float(re.search(r"Max value: (\S+)", text).group(1)) == pytest.approx(float(npy.max()), rel=1e-5)
    rows = re.findall(r"\[([-\d.e, ]+), 1\]", text)                        # the translation row
    np.testing.assert_allclose([float(v) for v in rows[-1].split(",")], grid.lo + 0.5 * grid.cell_size,
                               rtol=5e-3, atol=5e-3)


def test_volume_json_describes_grid_and_limits(baked):
    out, grid, files = baked
    doc = json.loads((out / "volume.json").read_text())
    assert doc["bounds"] == [list(BOUNDS[0]), list(BOUNDS[1])] and doc["resolution"] == list(RES)
    assert doc["time"] == 0.0 and doc["samples"] == "cell-centers" and "1/scene unit" in doc["units"]
    assert doc["design"] == {"name": "blob", "file": "blob.json"}
    assert doc["files"] == {"npy": "density.npy", "vol": "density.vol", "vdb": "density.vdb"}
    assert any("in-scattering" in line for line in doc["cannot_carry"])
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in files)


def test_a_time_range_writes_one_volume_per_step(tmp_path, fig10):
    grid = BakeGrid(((-50, 0, -50), (50, 10, 50)), (8, 4, 8))
    volume.export_volume(fig10, tmp_path, grid, [0.0, 2.0, 4.0], formats=("npy", "vdb"))
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["density_0000.npy", "density_0000.vdb", "density_0001.npy", "density_0001.vdb",
                     "density_0002.npy", "density_0002.vdb", "volume.json"]
    frames = [np.load(tmp_path / f"density_000{i}.npy") for i in range(3)]
    centres = centres_by_formula(grid.bounds, grid.resolution).reshape(-1, 3)
    for t, frame in zip([0.0, 2.0, 4.0], frames):
        np.testing.assert_allclose(frame.ravel(), fig10.density(centres, t), rtol=1e-5)
    assert json.loads((tmp_path / "volume.json").read_text())["time"] == [0.0, 2.0, 4.0]


def test_cancel_and_failure_leave_nothing(tmp_path, blob, monkeypatch):
    grid = BakeGrid(BOUNDS, (16, 16, 64))
    monkeypatch.setattr(volume, "SLAB_POINTS", 256)      # one z layer a slab: 64 slabs
    (tmp_path / "keep.txt").write_text("old")
    seen = []
    with pytest.raises(volume.Cancelled):
        volume.export_volume(blob, tmp_path, grid, progress=lambda done, total: seen.append((done, total)),
                             cancel=lambda: len(seen) >= 3)
    assert 3 <= len(seen) < 64 and seen[0] == (1, 64)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]

    def broken(self):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(volume.VdbWriter, "close", broken)
    with pytest.raises(OSError):
        volume.export_volume(blob, tmp_path / "new", grid)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]   # the folder it made is gone too


def test_streaming_memory_does_not_grow_with_the_grid(tmp_path, blob, monkeypatch):
    """Baking to .npy and .vol in slabs of one layer: 8 times the layers allocate about the same peak
    (within 2x: how many slabs are in flight at once depends on the threads' timing, at most two per
    worker), far below the grid itself (96 x 96 x 384 float32 = 14 MB)."""
    import tracemalloc

    monkeypatch.setattr(volume, "SLAB_POINTS", 96 * 96)
    blob = dataclasses.replace(blob, terms=blob.terms[1:])        # the gaussian: few temporaries per point
    peaks = []
    for nz in (48, 384):
        tracemalloc.start()
        volume.export_volume(blob, tmp_path / str(nz), BakeGrid(BOUNDS, (96, 96, nz)), formats=("npy", "vol"),
                             workers=2)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    full = 4 * 96 * 96 * 384
    assert peaks[1] < 2 * peaks[0] and peaks[1] < full / 4, f"peaks {peaks} for a {full} byte grid"
    np.testing.assert_array_equal(np.load(tmp_path / "384" / "density.npy")[300],
                                  np.frombuffer((tmp_path / "384" / "density.vol").read_bytes()[48:], "<f4")
                                  .reshape(384, 96, 96)[300])


def test_a_bake_larger_than_the_disk_s_room_is_refused_before_the_first_slab(tmp_path, monkeypatch, capsys):
    """``--resolution 2000`` (89 GiB for the three files) baked for minutes until the disk filled, and a
    killed run left gigabytes of ``.part`` files. Now the room is checked first: one line with the size
    needed and the room there, exit 2, nothing written (the folder not even made)."""
    import shutil

    from fogcore.cli import main
    from volume_samples import SCENES

    grid = BakeGrid(BOUNDS, (64, 64, 64))
    need = volume.bake_bytes(grid, 2)
    assert need == 2 * 3 * (4 * 64 ** 3 + 128)
    usage = shutil.disk_usage(tmp_path)
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage._replace(free=need - 1))
    out = tmp_path / "new" / "bake"
    code = main(["export", "volume", str(SCENES / "fig10-bridge-wind.json"), "--out", str(out),
                 "--resolution", "64", "--bounds", "-1,-1,-1,1,1,1", "--time", "0,1"])
    err = capsys.readouterr().err
    assert code == 2 and err == (
        f"fogdesign: folder {str(out)!r}: 64 x 64 x 64 cells over 2 time steps need about 6.0 MiB in 3 files a step, "
        "and its disk has 6.0 MiB free; give fewer cells or times, or a folder on a disk with room "
        "(nothing was written)\n"), err
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage._replace(free=need))
    assert main(["export", "volume", str(SCENES / "fig10-bridge-wind.json"), "--out", str(out),
                 "--resolution", "64", "--bounds", "-1,-1,-1,1,1,1", "--time", "0,1"]) == 0
    assert sum(f.stat().st_size for f in out.iterdir() if f.suffix != ".json") <= need
