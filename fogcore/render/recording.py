"""Recording an animation: frame times, frame writers and the render-readback-encode loop.

Frame k of a recording that starts at ``start`` seconds at ``fps`` frames per
second shows time ``start + k / fps`` (:func:`frame_time`), the same time
``fogdesign render --time`` is given, so frame k is that render's image.
A recording of ``duration`` seconds has ``round(duration * fps)`` frames;
a piece ``A:B`` of it holds frames A to B-1, and pieces concatenate into the
whole.

Three writers, picked by :func:`open_writer` from the output's name:

* a folder: ``frame_00000.png`` ... numbered by the frame's index in the whole
  recording (so pieces written into one folder make the whole), each PNG
  written to a temporary name and renamed, so every file there is complete;
* ``.gif``: Pillow's GIF encoder, frame by frame (frame durations are whole hundredths of a
  second in GIF: at 24 fps they are 4, 4, 5, 4, 4, 4 ... hundredths, so that it
  plays at 24 on average, :func:`gif_delay`);
* ``.mp4``: H.264 in yuv420p (plays in browsers) through imageio-ffmpeg's
  ffmpeg; width and height must be even.

GIF and MP4 are written to a temporary file beside the output and renamed
when closed: a recording that fails leaves nothing, one that is stopped
(:class:`Stopped`, or Ctrl+C) is closed with the frames it has, a shorter but
complete file. Nothing here imports Qt.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..atomic import temporary_beside, usual_mode, write_whole
from ..format_fields import MAX_TIME

FRAME_NAME = "frame_{:05d}.png"
MAX_FPS = 240.0
"""The highest frame rate a recording takes (``fogdesign animate --fps``, the editor's Record)."""
KINDS = ("folder", "gif", "mp4")


def frame_time(start: float, fps: float, k: int) -> float:
    """The time (seconds) that frame ``k`` shows."""
    return float(start) + k / float(fps)


def frame_count(duration: float, fps: float) -> int:
    """Frames in a recording of ``duration`` seconds at ``fps``."""
    return int(round(float(duration) * float(fps)))


def check_span(start: float, duration: float, fps: float) -> int:
    """The number of frames of a recording of ``duration`` seconds from ``start`` at ``fps``, once it
    is sure there is one and its last frame is within the format's times (+-MAX_TIME: frame k is
    ``render --time``'s image, which takes those): ValueError with the reason and the fix otherwise."""
    total = frame_count(duration, fps)
    if total < 1:
        raise ValueError(f"{duration:g} s at {fps:g} frames per second makes no frame; give a longer duration")
    last = frame_time(start, fps, total - 1)
    if abs(last) > MAX_TIME:
        raise ValueError(f"the last frame is at {last:.10g} s, past the format's times (-{MAX_TIME:g} to "
                         f"{MAX_TIME:g} s); give an earlier start or a shorter duration")
    return total


def output_kind(out) -> str:
    """``"gif"``, ``"mp4"`` or ``"folder"`` (anything else) from the output's name."""
    suffix = Path(out).suffix.lower()
    return {".gif": "gif", ".mp4": "mp4"}.get(suffix, "folder")


def check_output(out) -> str:
    """The kind of output ``out`` names (:func:`output_kind`), once it is sure a recording can go
    there, checked before the first frame is drawn (a name taken by a folder failed only at the
    final rename, after every frame): ValueError with the reason and the fix, without the path.
    An empty name is refused (``Path("")`` is the current folder, which got the frames)."""
    if not str(out).strip():
        raise ValueError("no file or folder named; give a folder for PNG frames, or a .gif or .mp4")
    out = Path(out)
    kind = output_kind(out)
    if not out.parent.exists():
        raise ValueError(f"folder {str(out.parent)!r} does not exist; create it first")
    if kind == "folder" and out.exists() and not out.is_dir():
        raise ValueError("is a file; give a folder for PNG frames, or a .gif or .mp4")
    if kind == "folder" and out.suffix and not out.is_dir():    # clip.avi meant a file, not a folder of PNGs
        raise ValueError(f"a recording is a folder of PNG frames, a .gif or an .mp4, not {out.suffix}; "
                         "give a folder name without a suffix, or end it in .gif or .mp4")
    if kind != "folder" and out.is_dir():
        raise ValueError(f"is a folder; give the name of the {kind} file to write")
    return kind


class Stopped(Exception):
    """Raised by a ``should_stop`` callback's owner to end a recording early (the frames so far are kept)."""


class FolderWriter:
    """PNG files ``frame_NNNNN.png`` in a folder (made if missing), each complete or absent."""

    def __init__(self, folder, size, fps):
        self.path = Path(folder)
        self.path.mkdir(exist_ok=True)

    def write(self, k: int, image: np.ndarray) -> None:
        write_png(self.path / FRAME_NAME.format(k), image)

    def close(self, complete: bool = True) -> None:
        """Nothing to finish: every frame is already in place."""

    def discard(self) -> None:
        """Frames already written stay: each is a complete file of the sequence."""


class _FileWriter:
    """A file written under a temporary name beside ``out`` and renamed by :meth:`close`."""

    def __init__(self, out, size, fps):
        self.path = Path(out)
        self.size = tuple(size)
        self.fps = float(fps)
        self.temp = temporary_beside(self.path.parent, f".{self.path.stem}-", self.path.suffix)
        self.frames = 0

    def close(self, complete: bool = True) -> None:
        """Finish the file and put it in place (with the frames so far when not ``complete``)."""
        if self.frames == 0:
            self.discard()
            return
        self._finish()
        usual_mode(self.temp)                  # (the writer may have made the file anew)
        os.replace(self.temp, self.path)

    def discard(self) -> None:
        """Leave nothing: the recording failed."""
        try:
            self._abandon()
        finally:
            self.temp.unlink(missing_ok=True)

    def _finish(self) -> None:
        raise NotImplementedError

    def _abandon(self) -> None:
        """Stop without finishing (a failed recording)."""


GIF_MIN_DELAY = 2
"""The shortest frame a GIF is given (hundredths of a second): browsers show a frame of 0 or 1
hundredth for 10 hundredths, so a GIF of 1-hundredth frames played ten times too slow."""


GIF_MAX_DELAY = 655350
"""The longest frame a GIF can hold (ms: 65535 hundredths, a 16-bit field); a longer still stretch is
written as several frames."""


def gif_delay(k: int, fps: float) -> int:
    """How long frame ``k`` of a recording at ``fps`` lasts in a GIF (ms, whole hundredths of a second,
    GIF's unit): from its time to the next frame's, each rounded to the hundredth, so the frames
    keep to their times and the GIF plays at ``fps`` on average (24 fps: 40, 40, 50, 40, 40, 40 ms
    ...; a fixed 40 ms played it at 25), at most 50 fps (:data:`GIF_MIN_DELAY`). ``k`` is the
    frame's index in the whole recording, so the delays of pieces A:B add up to the whole's."""
    start, end = (math.floor(100.0 * j / float(fps) + 0.5) for j in (k, k + 1))
    return 10 * max(GIF_MIN_DELAY, end - start)


class GifWriter(_FileWriter):
    """An animated GIF written frame by frame, each frame quantized to its own 256 colours (a local
    colour table) by Pillow's GIF encoder (``GifImagePlugin.getheader`` / ``getdata``). It holds one
    frame, not the recording: Pillow's ``save_all`` keeps every frame until the end (1920x1080 at
    2 MB a frame: about 1 GB for 20 s at 24 fps). Identical consecutive frames become one longer
    frame, as Pillow's writer makes them: the last frame waits until the next one differs."""

    def __init__(self, out, size, fps):
        super().__init__(out, size, fps)
        self._file = open(self.temp, "wb")
        self._pending = None              # [rgb (h, w, 3) uint8, delay ms]: written once the next frame differs

    def write(self, k: int, image: np.ndarray) -> None:
        delay = gif_delay(k, self.fps)
        if (self._pending is not None and self._pending[1] + delay <= GIF_MAX_DELAY
                and np.array_equal(self._pending[0], image)):
            self._pending[1] += delay
        else:
            self._write_pending()
            self._pending = [np.array(image, dtype=np.uint8, copy=True), delay]
        self.frames += 1

    def _write_pending(self) -> None:
        from PIL import GifImagePlugin, Image

        if self._pending is None:
            return
        rgb, delay = self._pending
        frame = Image.fromarray(rgb).quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        if self._file.tell() == 0:        # the screen, the first frame's colours as the global table, loop forever
            header, _ = GifImagePlugin.getheader(frame, info={"loop": 0, "duration": delay})
            self._file.write(b"".join(header))
        self._file.write(b"".join(GifImagePlugin.getdata(frame, duration=delay, disposal=1,
                                                         include_color_table=True)))
        self._file.flush()                # on disk, not in a buffer: the memory is one frame's
        self._pending = None

    def _finish(self) -> None:
        self._write_pending()
        self._file.write(b";")            # the GIF trailer
        self._file.close()

    def _abandon(self) -> None:
        self._file.close()


class Mp4Writer(_FileWriter):
    """H.264, yuv420p, through imageio-ffmpeg's ffmpeg (its own process; Ctrl+C does not reach it)."""

    def __init__(self, out, size, fps, quality: float = 8.0):
        import imageio_ffmpeg

        super().__init__(out, size, fps)
        self._encoder = imageio_ffmpeg.write_frames(
            str(self.temp), self.size, fps=self.fps, codec="libx264", pix_fmt_in="rgb24", pix_fmt_out="yuv420p",
            quality=quality, macro_block_size=2, output_params=["-movflags", "+faststart"],
            ffmpeg_log_level="error")
        self._encoder.send(None)

    def write(self, k: int, image: np.ndarray) -> None:
        self._encoder.send(np.ascontiguousarray(image))
        self.frames += 1

    def _finish(self) -> None:
        self._encoder.close()

    def _abandon(self) -> None:
        self._encoder.close()


WRITERS = {"folder": FolderWriter, "gif": GifWriter, "mp4": Mp4Writer}


def open_writer(out, size, fps):
    """The writer for ``out`` (a folder, ``.gif`` or ``.mp4``) of ``size`` (w, h) frames at ``fps``."""
    return WRITERS[output_kind(out)](out, size, fps)


@dataclass
class RecordStats:
    """Seconds spent, summed over the frames written: drawing (GPU work included), reading the
    image back, and encoding/writing it."""

    frames: int = 0
    render_s: float = 0.0
    readback_s: float = 0.0
    encode_s: float = 0.0
    stopped: bool = False
    wall_s: float = field(default=0.0)

    @property
    def fps(self) -> float:
        return self.frames / self.wall_s if self.wall_s > 0 else 0.0

    def split_text(self) -> str:
        """``render 61 ms, readback 4 ms, encode 20 ms per frame``."""
        n = max(self.frames, 1)
        return ", ".join(f"{name} {1000 * seconds / n:.1f} ms" for name, seconds in
                         (("render", self.render_s), ("readback", self.readback_s), ("encode", self.encode_s))) \
            + " per frame"


def record(renderer, camera, size, settings, times, writer, progress=None, should_stop=None) -> RecordStats:
    """Render each ``(k, t)`` of ``times`` with ``renderer`` (scene and design set) and write it.

    ``progress(done)`` is called after each frame; ``should_stop()`` is asked before each and
    ends the recording, as KeyboardInterrupt does, with the frames written so far kept
    (``stats.stopped``). Any other error discards the output. The writer is closed either way.
    """
    stats = RecordStats()
    begin = time.perf_counter()
    try:
        for k, t in times:
            if should_stop is not None and should_stop():
                raise Stopped
            a = time.perf_counter()
            renderer.render(camera, size, settings, t=t)
            b = time.perf_counter()
            image = renderer.read_image()
            c = time.perf_counter()
            writer.write(k, image)
            d = time.perf_counter()
            stats.render_s += b - a
            stats.readback_s += c - b
            stats.encode_s += d - c
            stats.frames += 1
            if progress is not None:
                progress(stats.frames)
    except (Stopped, KeyboardInterrupt):
        stats.stopped = True
    except BaseException:
        writer.discard()
        raise
    a = time.perf_counter()
    writer.close(complete=not stats.stopped)
    stats.encode_s += time.perf_counter() - a
    stats.wall_s = time.perf_counter() - begin
    return stats


def write_png(target, image: np.ndarray) -> None:
    """``image`` (uint8, HxWx3) as the PNG ``target``, complete or not at all (:func:`write_whole`)."""
    from PIL import Image

    write_whole(target, lambda stream: Image.fromarray(image).save(stream, format="PNG"))
