"""Flags and error handling shared by the ``fogdesign export`` formats that bake a volume."""
from __future__ import annotations

import contextlib
import signal
import sys
import threading
from pathlib import Path

from ..scene_flags import add_scene_flags
from .grid import GridError, grid_resolution, parse_resolution, parse_times


def add_design_arguments(p, *, scene_required: bool, default_resolution: str = "128",
                         single_time: bool = False) -> None:
    """DESIGN, --scene, --up, --resolution, --time: the flags every volume-based format takes (``single_time``:
    the format bakes one time, see :func:`read_times_and_resolution`)."""
    p.add_argument("design", metavar="DESIGN", help="fog design file (.json)")
    add_scene_flags(p, required=scene_required)
    p.add_argument("--resolution", default=default_resolution, metavar="N|NX,NY,NZ",
                   help=f"the grid: N cells along the longest side of the box baked, the other sides in proportion "
                        f"(cells about cubic, as the editor's export dialogs count them) but at least 4, or N if N "
                        f"is under 4; or NX,NY,NZ cells on each axis (default {default_resolution} along the "
                        f"longest side)")
    p.add_argument("--time", default="0", metavar="T",
                   help="the time to bake, seconds (default 0)" if single_time else
                        "seconds: T, a list T1,T2,... or a range START:STOP:STEP (default 0)")


UNKNOWN_FIELD = "unknown field"
"""How :func:`fogcore.validation.validate` starts the warning for a field the format does not define."""


def load_design(path):
    """The design at ``path`` (:class:`~fogcore.errors.DesignError` when it does not load), each field it has
    that the format does not define said on stderr, one line each: ``validate`` warns of them, but render,
    animate and the exports kept them silently, so a typo (``fog_colour``) exported the default colour
    without a word."""
    from .. import io, validation

    design = io.load(path)
    for warning in validation.validate(design):
        if warning.message.startswith(UNKNOWN_FIELD):
            print(f"fogdesign: {path}: warning: {warning}", file=sys.stderr)
    return design


def fail(message: str, status: int = 1) -> int:
    print(f"fogdesign: {' '.join(str(message).split())}", file=sys.stderr)
    return status


class Terminated(Exception):
    """SIGTERM arrived (``timeout``, ``kill``) during a bake, raised in the main thread so that the bake's own
    cleanup runs: a terminated bake left its ``.part`` files, gigabytes for a large grid."""


@contextlib.contextmanager
def terminate_as_exception():
    """While the block runs, SIGTERM raises :class:`Terminated` (when its handler is the default, in the main
    thread); the handler is put back after."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield
        return

    def terminated(signum, frame):
        raise Terminated()

    signal.signal(signal.SIGTERM, terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def guarded(body, args) -> int:
    """Run ``body(args)``; bad flags exit 2, bad files and failed writes 1 (naming ``--out``), each as one line."""
    from ..errors import DesignError, UsageError
    from ..scene import SceneError
    from .extent import UnboundedError
    from .openvdb_module import MissingOpenVDB
    from .volume import Cancelled

    try:
        with terminate_as_exception():
            return body(args)
    except Terminated:
        return fail("export stopped (terminated); nothing was written", 143)
    except UsageError as error:  # GridError among them
        return fail(error, 2)
    except DesignError as error:
        return fail(error)
    except (SceneError, UnboundedError, MissingOpenVDB) as error:
        return fail(error)
    except OSError as error:        # the inputs' own read errors are DesignError / SceneError: this is --out
        return fail(f"--out {args.out!r}: cannot write there ({error.strerror or error}); "
                    "give a path in a folder you can write to")
    except (Cancelled, KeyboardInterrupt):
        return fail("export cancelled; nothing was written", 130)


def read_times_and_resolution(args, single_time: bool = False):
    """(times, resolution) from --time and --resolution (GridError, exit 2, when malformed); the resolution as
    :func:`~fogcore.export.grid.parse_resolution` reads it, N or (nx, ny, nz), for
    :func:`~fogcore.export.grid.grid_resolution` to count over the box baked."""
    times = parse_times(args.time)
    if single_time and len(times) != 1:
        raise GridError(f"--time {args.time!r}: this format takes one time; give one number of seconds")
    return times, parse_resolution(args.resolution)


def check_out_folder(text: str, flag: str = "--out") -> Path:
    """The output folder (created later if missing); a file there, or no name at all (``Path("")`` is the
    current folder, which the export would fill), is a bad flag."""
    if not text.strip():
        raise GridError(f"{flag} {text!r}: no folder named; give the folder to write into (it is created if missing)")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise GridError(f"{flag} {text!r}: is a file; give a folder (it is created if missing)")
    return out


def add_scene_bake_arguments(p, out_metavar: str, out_help: str) -> None:
    """The flags of a format that bakes one time of the fog into a scene for another renderer (``mitsuba``,
    ``blender``): the design's, ``--out`` as ``out_metavar``/``out_help`` say, and ``--camera``."""
    add_design_arguments(p, scene_required=True, single_time=True)
    p.add_argument("--out", required=True, metavar=out_metavar, help=out_help)
    p.add_argument("--camera", metavar="NAME", help="a camera of the scene (default: the scene's default)")


def scene_bake_inputs(args, check_out):
    """``(out, t, resolution, design, scene)`` for :func:`add_scene_bake_arguments`' flags, bad flags first
    (``--time``, ``--resolution``, then ``check_out(args.out)``), then bad files (the design, the scene),
    then a camera the scene lacks: each fails before the bake starts. ``resolution`` is (nx, ny, nz) over the
    box the scene exports bake (:func:`~fogcore.export.extent.scene_bake_box`, the one the editor's scene
    dialogs count their cells on): ``--resolution N`` is N cells along its longest side."""
    from ..scene_flags import scene_of
    from .extent import scene_bake_box

    times, asked = read_times_and_resolution(args, single_time=True)
    out = check_out(args.out)
    design = load_design(args.design)
    scene = scene_of(args)
    scene.camera_flag(args.camera)
    return out, times[0], grid_resolution(scene_bake_box(design, times, scene)[0], asked), design, scene


def bake_with_progress(design_path, bake):
    """``bake(progress)`` under a tqdm bar named for the design file (see :func:`progress_bar`), closed
    however the bake ends; its result."""
    progress, close = progress_bar(f"baking {Path(design_path).name}")
    try:
        return bake(progress)
    finally:
        close()


def progress_bar(description: str):
    """A ``progress(done, total)`` callback drawing a tqdm bar on stderr (none when stderr is not a terminal),
    and a ``close()``."""
    from tqdm import tqdm

    bar = tqdm(desc=description, unit="slab", disable=None, file=sys.stderr, leave=False)

    def progress(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)

    return progress, bar.close
