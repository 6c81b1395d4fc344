"""``fogdesign animate``: record a design's animation (tracks and wind) as PNGs, a GIF or an MP4.

Registered by :func:`fogcore.render.cli.register`. Frame k shows time
``start + k / fps`` and is the image ``fogdesign render --time`` gives for that
time (same flags); ``--frames A:B`` records frames A to B-1 of the same
sequence, so pieces recorded apart concatenate into the whole. A progress bar
(tqdm) with the time left goes to stderr; Ctrl+C stops and keeps the frames
written so far (exit 130). Bad flags exit 2, files that do not load exit 1,
each with one line.
"""
from __future__ import annotations

import contextlib
import math
import re
import signal
import sys
import threading
from pathlib import Path

from ..errors import UsageError
from ..format_fields import MAX_TIME
from .cli import add_view_arguments, guarded, load_inputs, parse_time, view_settings, what_text
from .recording import MAX_FPS, check_output, check_span, frame_time, open_writer, record

_RANGE = re.compile(r"^\s*(\d*)\s*:\s*(\d*)\s*$")


def register(subparsers) -> None:
    """Add ``animate`` to ``fogdesign``'s parser."""
    p = subparsers.add_parser(
        "animate", help="record the animation over a time range (PNG folder, .gif or .mp4)",
        description="Render DESIGN over SCENE at start + k / fps for each frame k and write the frames: "
                    "a folder of frame_00000.png ..., a .gif, or an .mp4 (H.264, yuv420p).")
    add_view_arguments(p)
    p.add_argument("--start", default="0", metavar="S", help="time of frame 0 in seconds (default 0)")
    p.add_argument("--duration", metavar="S",
                   help="seconds to record (default: the design's animation duration)")
    p.add_argument("--fps", required=True, metavar="N", help="frames per second")
    p.add_argument("--frames", metavar="A:B", help="record only frames A to B-1 of the sequence (default all)")
    p.add_argument("--out", required=True, metavar="OUT", help="a folder, a .gif or an .mp4")
    p.set_defaults(run=lambda args: guarded(_animate, args))


def _positive(text: str, flag: str, limit: float) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 0 < value <= limit):
        raise UsageError(f"{flag} {text!r}: give a number above 0 and at most {limit:g}")
    return value


def frame_range(text: str | None, total: int) -> range:
    """The frames ``A:B`` names (A or B may be left out) of a sequence of ``total``; UsageError if bad."""
    if text is None:
        return range(total)
    match = _RANGE.match(text)
    if not match:
        raise UsageError(f"--frames {text!r}: give A:B, the first frame and one past the last, e.g. 0:48")
    first = int(match.group(1)) if match.group(1) else 0
    end = int(match.group(2)) if match.group(2) else total
    if not first < end <= total:
        raise UsageError(f"--frames {text!r}: the recording has frames 0 to {total - 1}; "
                         f"give A < B <= {total}")
    return range(first, end)


def _check_out(out: str, size) -> str:
    try:
        kind = check_output(out)
    except ValueError as error:
        raise UsageError(f"--out {str(out)!r}: {error}") from None
    if kind == "mp4" and (size[0] % 2 or size[1] % 2):
        raise UsageError(f"--size {size[0]}x{size[1]}: H.264 in yuv420p needs an even width and height; "
                         f"give e.g. {size[0] + size[0] % 2}x{size[1] + size[1] % 2}")
    return kind


@contextlib.contextmanager
def stop_on_sigterm():
    """A :class:`threading.Event` that SIGTERM (``timeout``, ``kill``) sets while the block runs, so that the
    recording stops after the frame in hand as Ctrl+C stops it (what was recorded kept, the GIF or MP4 closed):
    a terminated recording left its hidden temporary file. Only in the main thread and over the default
    handler, which is put back after."""
    terminated = threading.Event()
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield terminated
        return
    signal.signal(signal.SIGTERM, lambda signum, frame: terminated.set())
    try:
        yield terminated
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _animate(args) -> int:
    size, settings = view_settings(args)
    start = parse_time(args.start, "--start")
    fps = _positive(args.fps, "--fps", MAX_FPS)
    kind = _check_out(args.out, size)
    out = Path(args.out)
    duration = _positive(args.duration, "--duration", MAX_TIME) if args.duration is not None else None

    design, scene, camera = load_inputs(args)
    if duration is None:
        if design is None or design.animation is None:
            raise UsageError(f"--duration: {args.design!r} has no animation to take it from; give --duration S")
        duration = design.animation.duration
    try:
        total = check_span(start, duration, fps)
    except ValueError as error:
        given = (f"{args.design}: its animation's duration" if args.duration is None else "--duration") + \
            ("" if start == 0 else f" from --start {start:g}")
        raise UsageError(f"{given} at --fps {fps:g}: {error}") from None
    frames = frame_range(args.frames, total)

    from tqdm import tqdm

    from .context import create_context, release_context
    from .renderer import FogRenderer

    ctx = create_context()
    renderer = FogRenderer(ctx)
    try:
        renderer.set_scene(scene)
        renderer.set_design(design)
        try:    # opening, or a frame's write (a PNG folder is first written to with frame 0, a full disk later)
            writer = open_writer(out, size, fps)
            with tqdm(total=len(frames), unit="frame", desc=out.name, file=sys.stderr, dynamic_ncols=True,
                      disable=None) as bar, stop_on_sigterm() as terminated:
                stats = record(renderer, camera, size, settings, ((k, frame_time(start, fps, k)) for k in frames),
                               writer, progress=lambda done: bar.update(1), should_stop=terminated.is_set)
        except OSError as error:
            raise OSError(f"--out {str(out)!r}: cannot write there ({error.strerror or error}); "
                          "give a path in a folder you can write to") from None
    finally:
        renderer.release()
        release_context(ctx)
    first, last = frames[0], frames[0] + stats.frames - 1
    what = what_text(design, settings, size)
    if stats.stopped:
        held = f"frames {first} to {last}" if stats.frames else "no frame"
        print(f"fogdesign: stopped after {stats.frames} of {len(frames)} frames; {out} holds {held}"
              f"{'' if kind == 'folder' or stats.frames else ' (nothing was written)'}", file=sys.stderr)
        return 143 if terminated.is_set() else 130
    print(f"{out}: {stats.frames} frames {size[0]}x{size[1]} ({what}), frames {first} to {last} "
          f"(t {frame_time(start, fps, first):g} to {frame_time(start, fps, last):g} s) at {fps:g} fps; "
          f"{stats.fps:.1f} frames/s: {stats.split_text()}")
    return 0
