"""The regular grid a design is baked on, and the parsing of its command-line values.

A :class:`BakeGrid` is an axis-aligned box ``bounds`` ((2, 3): min, max
corner, scene units) cut into ``resolution`` = (nx, ny, nz) cells; values are
taken at the cell centres ``x_i = x0 + (i + 0.5) * dx`` with
``dx = (x1 - x0) / nx``, and arrays are indexed ``[z, y, x]`` (x fastest in
memory), the layout of Mitsuba's ``.vol`` and of ``density.npy``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import UsageError
from ..format_fields import MAX_TIME

MAX_RESOLUTION = 4096
"""The most cells along one axis (4096^3 float32 would be 256 GiB)."""
FLOAT32_MAX = float(np.finfo(np.float32).max)
"""The largest |corner| of a box: .vol headers and OpenVDB transforms hold the box as float32 / float64."""


class GridError(UsageError):
    """A bad grid, bounds, resolution or time value; the message is one line naming the flag and the fix."""


@dataclass(frozen=True)
class BakeGrid:
    """``bounds`` ((x0, y0, z0), (x1, y1, z1)) in scene units, ``resolution`` (nx, ny, nz) cells."""

    bounds: tuple[tuple[float, float, float], tuple[float, float, float]]
    resolution: tuple[int, int, int]

    def __post_init__(self):
        lo, hi = np.asarray(self.bounds[0], float), np.asarray(self.bounds[1], float)
        if lo.shape != (3,) or hi.shape != (3,) or not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise GridError(f"bounds {self.bounds}: give six finite numbers x0,y0,z0,x1,y1,z1")
        if np.abs(np.concatenate([lo, hi])).max() > FLOAT32_MAX:
            raise GridError(f"bounds {box_text(lo, hi)}: the files store the box as 32-bit floats; give corners "
                            f"within +-{FLOAT32_MAX:.3g}")
        if not np.all(hi > lo):
            raise GridError(f"bounds {self.bounds}: the max corner must exceed the min corner on every axis")
        if len(self.resolution) != 3 or not all(1 <= int(n) <= MAX_RESOLUTION for n in self.resolution):
            raise GridError(f"resolution {self.resolution}: give 1 to {MAX_RESOLUTION} cells per axis")
        object.__setattr__(self, "bounds", (tuple(map(float, lo)), tuple(map(float, hi))))
        object.__setattr__(self, "resolution", tuple(int(n) for n in self.resolution))

    @property
    def lo(self) -> np.ndarray:
        return np.array(self.bounds[0])

    @property
    def hi(self) -> np.ndarray:
        return np.array(self.bounds[1])

    @property
    def cell_size(self) -> np.ndarray:
        """(dx, dy, dz) in scene units."""
        return (self.hi - self.lo) / np.array(self.resolution)

    @property
    def shape(self) -> tuple[int, int, int]:
        """The array shape, (nz, ny, nx)."""
        nx, ny, nz = self.resolution
        return nz, ny, nx

    def centers(self, axis: int) -> np.ndarray:
        """Cell-centre coordinates along ``axis`` (0 = x, 1 = y, 2 = z), float64."""
        n = self.resolution[axis]
        return self.lo[axis] + (np.arange(n) + 0.5) * self.cell_size[axis]

    def slab_points(self, z0: int, z1: int) -> np.ndarray:
        """The cell centres of z layers ``z0 <= k < z1`` as (N, 3) points, in ``[z, y, x]`` order."""
        z, y, x = np.meshgrid(self.centers(2)[z0:z1], self.centers(1), self.centers(0), indexing="ij")
        return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)

    def shifted(self, origin) -> "BakeGrid":
        """The same cells with the world point ``origin`` (3, scene units) subtracted from the bounds, in
        float64: the grid as a file placed in a local frame holds it (:mod:`fogcore.export.local_frame`)."""
        origin = np.asarray(origin, np.float64)
        return BakeGrid((tuple(self.lo - origin), tuple(self.hi - origin)), self.resolution)

    def index_to_world(self) -> np.ndarray:
        """4x4 matrix (column vectors) taking index (i, j, k) = (x, y, z cell) to its centre in world space."""
        m = np.eye(4)
        m[:3, :3] = np.diag(self.cell_size)
        m[:3, 3] = self.lo + 0.5 * self.cell_size
        return m

    def box_to_world(self) -> np.ndarray:
        """4x4 matrix (column vectors) taking the unit cube [0, 1]^3 onto ``bounds``."""
        m = np.eye(4)
        m[:3, :3] = np.diag(self.hi - self.lo)
        m[:3, 3] = self.lo
        return m


def box_text(lo, hi) -> str:
    """``(-50, 0, -50) to (50, 25, 50)``: a box's min and max corners (scene units) as a one-line message says them."""
    return f"({', '.join(f'{v:g}' for v in lo)}) to ({', '.join(f'{v:g}' for v in hi)})"


def parse_numbers(text: str, flag: str, count: int, example: str) -> list[float]:
    """``"1,2,3"`` -> [1.0, 2.0, 3.0], exactly ``count`` finite numbers, else :class:`GridError`."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise GridError(f"{flag} {text!r}: give {count} finite numbers separated by commas, e.g. {example}")
    return values


def parse_bounds(text: str, flag: str = "--bounds") -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``"x0,y0,z0,x1,y1,z1"`` -> ((x0, y0, z0), (x1, y1, z1)), max above min on each axis."""
    v = parse_numbers(text, flag, 6, "-100,0,-100,100,40,100")
    lo, hi = tuple(v[:3]), tuple(v[3:])
    flat = [axis for axis, a, b in zip("xyz", lo, hi) if not b > a]
    if flat:
        raise GridError(f"{flag} {text!r}: each of x1, y1, z1 must exceed x0, y0, z0 ({', '.join(f'{a}1' for a in flat)} "
                        f"{'does' if len(flat) == 1 else 'do'} not): give the box a size on every axis, or leave {flag} out to bake over the scene's "
                        "bounds (a flat scene's box is given the fog's height)")
    return lo, hi


def resolution_along_longest(bounds, longest: int, least: int = 4) -> tuple[int, int, int]:
    """(nx, ny, nz) for a grid of the box ``bounds`` ((2, 3): min, max, scene units) with ``longest`` cells
    along its longest side and the others in proportion, so its cells are about cubic: the editor's grid
    dialogs (a 200 x 29 x 200 valley at 128 gives 128 x 19 x 128, cells of 1.56 x 1.53 x 1.56, where 128^3
    made them 1.56 x 0.23 x 1.57 for 6.7 times the memory). At least ``least`` cells (at most ``longest``)
    on any axis; a box with no size on an axis (not a valid grid) gets ``least`` there."""
    size = np.asarray(bounds[1], np.float64) - np.asarray(bounds[0], np.float64)
    top = float(np.max(size))
    if not (top > 0 and np.isfinite(top)):
        return (int(longest),) * 3
    share = np.where(size > 0, size / top, 0.0)
    return tuple(int(min(max(round(longest * s), least), longest)) for s in share)


def parse_resolution(text: str, flag: str = "--resolution") -> int | tuple[int, int, int]:
    """``"128"`` -> 128: cells along the longest side of the box baked, the others in proportion
    (:func:`grid_resolution`, the editor's grid dialogs' rule); ``"256,64,256"`` -> (256, 64, 256), cells on
    each axis as given."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) not in (1, 3) or not all(p.isdigit() and 1 <= int(p) <= MAX_RESOLUTION for p in parts):
        raise GridError(f"{flag} {text!r}: give N or NX,NY,NZ, whole numbers from 1 to {MAX_RESOLUTION} (N: cells "
                        "along the box's longest side, the others in proportion; NX,NY,NZ: cells on each axis), "
                        "e.g. 128 or 256,64,256")
    n = [int(p) for p in parts]
    return n[0] if len(n) == 1 else (n[0], n[1], n[2])


def grid_resolution(bounds, asked: int | tuple[int, int, int]) -> tuple[int, int, int]:
    """(nx, ny, nz) over the box ``bounds`` ((2, 3): min, max corner, scene units) for what
    :func:`parse_resolution` read: N cells along the box's longest side and the others in proportion
    (:func:`resolution_along_longest`, so the command line's N and the editor's give one grid), or NX,NY,NZ
    as given."""
    if isinstance(asked, int):
        return resolution_along_longest(bounds, asked)
    return tuple(asked)


def cells_text(resolution) -> str:
    """``128 x 19 x 128 cells``: a grid's (nx, ny, nz) as the exports' summary lines and the editor's dialogs say it."""
    return f"{' x '.join(map(str, resolution))} cells"


MAX_TIMES = 10000


def parse_times(text: str, flag: str = "--time") -> list[float]:
    """``"2.5"``, a list ``"0,1,2"`` or a range ``"a:b:step"`` (b included when on the step) -> times in seconds,
    each within the format's times (+-MAX_TIME)."""
    text = str(text).strip()
    fix = GridError(f"{flag} {text!r}: give seconds as T, a list T1,T2,... or a range START:STOP:STEP, e.g. 0:10:0.5")
    ranged = ":" in text
    try:
        values = [float(p) for p in text.split(":" if ranged else ",")]
    except ValueError:
        raise fix from None
    if not all(math.isfinite(v) for v in values) or (ranged and len(values) != 3):
        raise fix
    if not ranged:
        _within_bounds(values, flag, text)
        return values
    a, b, step = values
    if step <= 0 or b < a:
        raise fix
    _within_bounds((a, b), flag, text)
    count = int(math.floor((b - a) / step + 1e-9)) + 1
    if count > MAX_TIMES:
        raise GridError(f"{flag} {text!r}: {count} time steps; give at most {MAX_TIMES}")
    return [a + i * step for i in range(count)]


def _within_bounds(times, flag: str, text: str) -> None:
    if max(abs(t) for t in times) > MAX_TIME:
        raise GridError(f"{flag} {text!r}: give times within -{MAX_TIME:g} and {MAX_TIME:g} seconds")
