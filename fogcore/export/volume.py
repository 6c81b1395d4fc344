"""Bake a design's extinction K on a grid and write it as .npy, Mitsuba .vol and OpenVDB .vdb.

Units and layout: K in 1/scene unit at the cell centres of a
:class:`~fogcore.export.grid.BakeGrid`; arrays ``[z, y, x]`` float32.

* ``density.npy``: numpy's format, shape (nz, ny, nx), C order.
* ``density.vol``: Mitsuba 3's grid volume (``VOL``, version 3, float32,
  one channel, the bounds as its bounding box), values x fastest.
* ``density.vdb``: an OpenVDB FloatGrid named ``density`` whose transform
  puts voxel (i, j, k) at the centre of cell (x i, y j, z k); cells that bake
  to exactly 0 stay inactive (background 0), and constant leaves are pruned
  into tiles.
* ``volume.json``: the grid, the time(s), the files, and what they cannot carry; with
  ``"creator": "fogdesign"`` it is also the record of what the export wrote (:mod:`fogcore.overwrite`).

Streaming: layers of z are baked a slab at a time by a pool of threads (numpy
releases the GIL in its loops, so threads use every core) and handed to each
writer in order; at most ``2 * workers`` slabs are in flight. The .npy and
.vol writers append each slab to their file and keep nothing; OpenVDB writes a
whole tree at once, so the .vdb writer holds the sparse tree of the active
cells (4 bytes a cell plus the tree's overhead) until the end.

Atomic: every file is written under a temporary name in the output folder and
renamed only once all of them are complete; a failure or a cancel removes the
temporary files and leaves the folder as it was.

Replacing: a file of the same name already in the folder is replaced only when the
``volume.json`` of an earlier export of the same kind lists it (its ``for``: the same
.blend or Mitsuba scene reads it, or none for a volume alone; else
:class:`~fogcore.errors.UsageError` before anything is written), and the earlier
export's files that this one does not write (a longer time sequence) are removed, so
that the folder holds one bake and its ``volume.json`` describes all of it.
"""
from __future__ import annotations

import json
import os
import struct
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ..atomic import temporary_beside
from ..design import FogDesign
from ..errors import UsageError
from ..overwrite import CREATOR, check_not_serving_another, check_replaceable, record_files
from .grid import BakeGrid, GridError, cells_text
from .local_frame import file_point, is_world, origin_text, origin_words, source_axes

FORMATS = ("npy", "vol", "vdb")
SLAB_POINTS = 1 << 18
"""About how many cells one slab holds (whole z layers, at least one)."""
LIMITS = ("one time step per file (a --time list or range writes one file per step)",
          "the grid's resolution: detail finer than a cell is averaged away by the renderer's interpolation",
          "extinction only: no fog colour, no in-scattering glow, no start/max distance or max opacity")


_FLOAT32_MAX = float(np.finfo(np.float32).max)


class Cancelled(Exception):
    """The bake was cancelled through its ``cancel`` callback; nothing was written."""


def bake_slabs(design: FogDesign, grid: BakeGrid, t: float = 0.0, *, workers: int | None = None,
               cancel: Callable[[], bool] | None = None) -> Iterator[tuple[int, np.ndarray]]:
    """Yield ``(z0, slab)`` in order: ``slab`` float32 (nz_slab, ny, nx) = K at the centres of layers z0...

    ``workers`` threads (default: every core) bake ahead of the consumer;
    ``cancel()`` is polled before each slab and raises :class:`Cancelled` when true.
    """
    still = design.at(t)
    nz, ny, nx = grid.shape
    step = max(1, SLAB_POINTS // (nx * ny))
    starts = list(range(0, nz, step))
    workers = workers or os.cpu_count() or 1

    def bake(z0: int) -> np.ndarray:
        z1 = min(z0 + step, nz)
        k = still.density(grid.slab_points(z0, z1), t)
        # a density past float32 (a potential's peak w / c for c = 1e-300) is stored as the largest float32,
        # opaque over any cell, not as inf (a cast-overflow warning, and inf * 0 in a renderer's empty space)
        np.clip(k, -_FLOAT32_MAX, _FLOAT32_MAX, out=k)
        return k.astype(np.float32).reshape(z1 - z0, ny, nx)

    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="bake") as pool:
        pending: deque = deque()
        try:
            for z0 in starts:
                if cancel is not None and cancel():
                    raise Cancelled()
                pending.append((z0, pool.submit(bake, z0)))
                if len(pending) >= 2 * workers:
                    z, future = pending.popleft()
                    yield z, future.result()
            while pending:
                if cancel is not None and cancel():
                    raise Cancelled()
                z, future = pending.popleft()
                yield z, future.result()
        finally:
            for _, future in pending:
                future.cancel()


# ---------------------------------------------------------------------------
# writers: open(path, grid) -> write(z0, slab) in order -> close()
# ---------------------------------------------------------------------------
class _AppendWriter:
    """A header, then each slab's float32 bytes appended in order (nothing kept in memory)."""

    def __init__(self, path: Path, grid: BakeGrid, meta: dict):
        self.file = open(path, "wb")
        self.write_header(grid)

    def write_header(self, grid: BakeGrid) -> None:
        raise NotImplementedError

    def write(self, z0: int, slab: np.ndarray) -> None:
        self.file.write(np.ascontiguousarray(slab, dtype="<f4").tobytes())

    def close(self) -> None:
        self.file.close()


class NpyWriter(_AppendWriter):
    """``.npy`` (nz, ny, nx) float32, C order (written by appending, not through a memory map,
    whose written pages would stay resident until the end)."""

    def write_header(self, grid: BakeGrid) -> None:
        np.lib.format.write_array_header_1_0(self.file, {"descr": "<f4", "fortran_order": False,
                                                          "shape": grid.shape})


class VolWriter(_AppendWriter):
    """Mitsuba 3's ``.vol``: 'VOL', version 3, float32 encoding (1), xres, yres, zres, 1 channel,
    the bounding box (6 float32), then the values with x fastest, then y, then z."""

    def write_header(self, grid: BakeGrid) -> None:
        nx, ny, nz = grid.resolution
        self.file.write(b"VOL" + bytes([3]) + struct.pack("<5i", 1, nx, ny, nz, 1)
                        + struct.pack("<6f", *grid.bounds[0], *grid.bounds[1]))


class VdbWriter:
    """OpenVDB FloatGrid ``density``: slabs copied in as they come (zeros inactive), pruned and written at the end."""

    def __init__(self, path: Path, grid: BakeGrid, meta: dict):
        from .openvdb_module import openvdb

        self.vdb = openvdb()
        self.path = path
        self.grid = self.vdb.FloatGrid(0.0)
        self.grid.name = "density"
        self.grid.gridClass = self.vdb.GridClass.FOG_VOLUME
        # OpenVDB multiplies row vectors: the translation is the last row
        try:
            self.grid.transform = self.vdb.createLinearTransform(grid.index_to_world().T.tolist())
        except ArithmeticError:    # "nearly singular": OpenVDB refuses cells of a volume below about 1e-15
            size = " x ".join(f"{v:.3g}" for v in grid.cell_size)
            raise GridError(f"cells of {size} (box over resolution) are too small for OpenVDB's transform; "
                            "give a larger box or fewer cells") from None
        for key, value in meta.items():
            self.grid[key] = value

    def write(self, z0: int, slab: np.ndarray) -> None:
        # the grid is indexed (i, j, k) = (x, y, z): hand it the slab as [x, y, z], C-contiguous
        # (the binding reads the buffer as C order and ignores a view's strides)
        self.grid.copyFromArray(np.ascontiguousarray(slab.transpose(2, 1, 0)), (0, 0, z0), 0.0)

    def close(self) -> None:
        self.grid.prune(0.0)
        self.vdb.write(str(self.path), [self.grid])
        del self.grid


WRITERS = {"npy": NpyWriter, "vol": VolWriter, "vdb": VdbWriter}


# ---------------------------------------------------------------------------
# the whole export
# ---------------------------------------------------------------------------
def file_names(times, formats=FORMATS) -> list[dict[str, str]]:
    """Per time step, format -> file name: ``density.EXT`` for one time, ``density_0000.EXT``... for several."""
    stems = ["density"] if len(times) == 1 else [f"density_{i:04d}" for i in range(len(times))]
    return [{fmt: f"{stem}.{fmt}" for fmt in formats} for stem in stems]


def volume_description(design: FogDesign, grid: BakeGrid, times, formats, design_file=None,
                       serves=None, origin=None, up: str = "y") -> dict:
    """The content of ``volume.json`` (``serves``, ``origin`` and ``up`` as :func:`export_volume` takes them;
    ``bounds`` are the world's, and an ``origin`` other than the world's is recorded beside them, for a z-up mesh
    file in its own axes too: :func:`~fogcore.export.local_frame.source_axes`)."""
    names = file_names(times, formats)
    return {
        "creator": CREATOR,
        **({} if serves is None else {"for": serves}),
        "bounds": [list(grid.bounds[0]), list(grid.bounds[1])],
        **({} if origin is None or is_world(origin) else
           {"origin": [float(v) for v in origin],
            "origin_note": "the files place the grid at bounds - origin (a local frame: float32 renderers "
                           "lose precision far from the world origin); add origin for world coordinates",
            **source_axes(origin, up)}),
        "resolution": list(grid.resolution),
        "cell_size": grid.cell_size.tolist(),
        "time": times[0] if len(times) == 1 else list(times),
        "samples": "cell-centers",
        "units": "extinction K in 1/scene unit (optical depth per scene unit), at the cell centres",
        "layout": "npy: float32 [z, y, x]; vol: Mitsuba 3 grid, x fastest; vdb: FloatGrid 'density', "
                  "index (i, j, k) = (x, y, z), transform to the cell centres, zero cells inactive",
        "design": {"name": design.name, "file": None if design_file is None else str(design_file)},
        "files": names[0] if len(times) == 1 else names,
        "cannot_carry": list(LIMITS),
    }


def bake_bytes(grid: BakeGrid, steps: int, formats=FORMATS) -> int:
    """About how many bytes ``steps`` time steps of ``grid`` take in ``formats``: 4 a cell in each file (the
    .npy and .vol exactly, plus their headers; the .vdb at most about as much, less where it prunes)."""
    return steps * len(formats) * (4 * int(np.prod(grid.shape)) + 128)


def check_room(out_dir: Path, grid: BakeGrid, steps: int, formats=FORMATS) -> None:
    """:class:`~fogcore.errors.UsageError` before the first slab when the disk under ``out_dir`` (or its
    nearest existing parent) has less room than :func:`bake_bytes`: a 2000^3 bake ran for minutes and filled
    the disk (96 GB) before it failed, its partial files left behind if it was killed."""
    import shutil

    folder = out_dir
    while not folder.exists() and folder.parent != folder:
        folder = folder.parent
    try:
        usage = shutil.disk_usage(folder)
    except OSError:
        return                                  # the write itself will say what is wrong with the folder
    need, free = bake_bytes(grid, steps, formats), usage.free
    if need > free and usage.total > 0:         # (a total of 0: no disk, /proc: the write will say why)
        raise UsageError(f"folder {str(out_dir)!r}: {cells_text(grid.resolution)} over {steps} time step"
                         f"{'s' if steps != 1 else ''} need about {size_text(need)} in {len(formats)} files a step, "
                         f"and its disk has {size_text(free)} free; give fewer cells or times, or a folder on a disk "
                         "with room (nothing was written)")


def size_text(n: float, spec: str = ".1f") -> str:
    """``n`` bytes in the largest of GiB, MiB and KiB it reaches (KiB below), the number written with the
    format ``spec``: ``89.4 GiB``, ``6.0 MiB``, ``12.5 KiB``."""
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20)):
        if n >= scale:
            return f"{n / scale:{spec}} {unit}"
    return f"{n / 2**10:{spec}} KiB"


def check_not_an_unmarked_bake(out_dir: Path, names) -> None:
    """:class:`~fogcore.errors.UsageError` naming the fix when ``out_dir`` holds a bake whose ``volume.json``
    has no ``creator`` (a bake from before exports recorded what they wrote) and the new bake would
    replace one of ``names``: the general refusal said its files were "not from an earlier fogdesign export",
    which is untrue of those and did not say how to export there again."""
    try:
        doc = json.loads((out_dir / "volume.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return
    if not isinstance(doc, dict) or "creator" in doc or doc.get("samples") != "cell-centers" or "files" not in doc:
        return
    if any(os.path.lexists(out_dir / name) for name in names):
        raise UsageError(f"folder {str(out_dir)!r}: its volume.json has no \"creator\": \"fogdesign\", so its files "
                         "are not replaced (bakes made before exports recorded what they wrote lack it); if fogdesign "
                         "baked them, delete volume.json and the files it lists and export again, or give a new or "
                         "empty folder (nothing was written)")


def export_volume(design: FogDesign, out_dir, grid: BakeGrid, times=(0.0,), *, formats=FORMATS,
                  design_file=None, progress: Callable[[int, int], None] | None = None,
                  cancel: Callable[[], bool] | None = None, workers: int | None = None,
                  serves: str | None = None, origin=None, up: str = "y") -> list[Path]:
    """Bake ``design`` on ``grid`` at each of ``times`` into ``out_dir``; return the files written.

    ``progress(done, total)`` is called after each slab (total = slabs of all
    times). All files appear together at the end, or none (on an error or
    :class:`Cancelled`). The folder is created if missing (and removed again if
    the export fails and it is left empty). A file of the user's under one of
    the names is :class:`~fogcore.errors.UsageError`, nothing written (see the module's notes).
    ``serves``: the name of the file in ``out_dir`` that reads the volume (``bridge.blend``,
    ``scene.xml``), recorded as ``volume.json``'s ``for``; an export replaces only the files of an
    earlier one that served the same (None: a volume on its own).
    ``origin``: a world point (3, scene units) that the files place the grid relative to (the .vol header's
    box, the .vdb's transform: ``grid.shifted(origin)``), the local frame of a scene exported for a float32
    renderer (:mod:`fogcore.export.local_frame`); the bake itself samples the world's cell centres. None: the
    world origin. ``up``: the up axis of the scene's mesh file; for ``"z"`` the ``volume.json`` and the .vdb's
    metadata add ``origin_source_axes``, the point in that file's own axes (``origin`` itself stays y up).
    """
    times = [float(t) for t in times]
    formats = tuple(formats)
    unknown = set(formats) - set(WRITERS)
    if unknown:
        raise ValueError(f"unknown volume formats {sorted(unknown)}; choose from {', '.join(FORMATS)}")
    out_dir = Path(out_dir)
    earlier = record_files(out_dir, "volume.json", serves)
    new_names = [name for names in file_names(times, formats) for name in names.values()] + ["volume.json"]
    if not earlier:
        check_not_an_unmarked_bake(out_dir, new_names)
        check_not_serving_another(out_dir, "volume.json", serves, new_names)
    check_replaceable(out_dir, new_names, earlier)
    check_room(out_dir, grid, len(times), formats)
    created = not out_dir.exists()
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = {"units": "1/scene unit", "samples": "cell-centers", "creator": CREATOR,
            "limits": "; ".join(LIMITS),
            **({} if origin is None or is_world(origin) else {"origin": origin_words(origin)}),
            **({} if origin is None or is_world(origin) or up != "z" else
               {"origin_source_axes": f"{origin_text(file_point(origin, up))} in the z-up mesh file's own axes"})}
    placed = grid if origin is None else grid.shifted(origin)
    nz = grid.shape[0]
    step = max(1, SLAB_POINTS // (grid.shape[1] * grid.shape[2]))
    total = len(times) * -(-nz // step)
    done = 0
    staged: list[tuple[Path, Path]] = []              # (temporary, final)
    writers: list = []
    try:
        for t, names in zip(times, file_names(times, formats)):
            writers = []
            for fmt in formats:
                tmp = temporary_beside(out_dir, f".{names[fmt]}.", ".part")
                staged.append((tmp, out_dir / names[fmt]))
                writers.append(WRITERS[fmt](tmp, placed, {**meta, "time": t}))
            for z0, slab in bake_slabs(design, grid, t, workers=workers, cancel=cancel):
                for writer in writers:
                    writer.write(z0, slab)
                done += 1
                if progress is not None:
                    progress(done, total)
            for writer in writers:
                writer.close()
        description = volume_description(design, grid, times, formats, design_file, serves, origin, up)
        tmp = temporary_beside(out_dir, ".volume.json.", ".part")
        staged.append((tmp, out_dir / "volume.json"))
        tmp.write_text(json.dumps(description, indent=2) + "\n", encoding="utf-8")
        for tmp, final in staged:
            os.replace(tmp, final)
        for stale in set(earlier) - set(new_names):
            if (out_dir / stale).is_file():
                (out_dir / stale).unlink()
    except BaseException:
        for writer in writers:
            if getattr(writer, "file", None) is not None:
                writer.file.close()
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
        if created and not any(out_dir.iterdir()):
            out_dir.rmdir()
        raise
    return [final for _, final in staged]
