"""Recording from the editor in a worker thread, so the window stays responsive.

The job draws with its own standalone EGL context (not the viewport's: Qt's context
belongs to the GUI thread) through :func:`fogcore.render.recording.record`, the loop
``fogdesign animate`` uses, so frame k is the CLI's frame k for the same design,
scene, camera, size and settings. ``progress(done, total)`` after each frame;
``done(ok, message)`` at the end (ok False: failed or cancelled with no frame).
:meth:`RecordingJob.cancel` stops it after the current frame, keeping the frames so far.
:class:`TimeLeft` estimates the time left from the frames done.
"""
from __future__ import annotations

import time

from PySide6.QtCore import QThread, Signal


class TimeLeft:
    """The time left of a recording of ``total`` frames, at the rate of the frames after the first: the
    first includes the renderer's setup (1.6 s against 0.8 s a frame after it on llvmpipe), and counted
    in, frame 1 said "4 min 26 s left", twice the time. ``clock()``: seconds, any origin."""

    def __init__(self, total: int, clock=time.monotonic):
        self.total, self.clock = total, clock
        self._first = None         # (frames done, clock) when the first frame was done

    def after(self, done: int) -> float | None:
        """Seconds left once ``done`` frames are done (call at each); None until two are (no rate yet)."""
        now = self.clock()
        if self._first is None or done <= self._first[0]:
            self._first = (done, now)
        if done >= self.total:
            return 0.0
        frames, then = self._first
        return None if done == frames else (now - then) / (done - frames) * (self.total - done)


class RecordingJob(QThread):
    progress = Signal(int, int)
    done = Signal(bool, str)

    def __init__(self, design, scene, camera, size, settings, times, out, fps, parent=None):
        super().__init__(parent)
        self.design, self.scene, self.camera = design, scene, camera
        self.size, self.settings, self.times = tuple(size), settings, list(times)
        self.out, self.fps = out, fps
        self._cancelled = False
        self.stats = None

    def cancel(self) -> None:
        self._cancelled = True

    def run(self) -> None:  # in the worker thread
        from fogcore.render import FogRenderer, create_context, open_writer, record, release_context

        try:
            ctx = create_context()
        except Exception as error:  # RenderError: no EGL
            self.done.emit(False, str(error))
            return
        renderer = FogRenderer(ctx)
        total = len(self.times)
        try:
            renderer.set_scene(self.scene)
            renderer.set_design(self.design)
            writer = open_writer(self.out, self.size, self.fps)
            self.stats = record(renderer, self.camera, self.size, self.settings, self.times, writer,
                                progress=lambda n: self.progress.emit(n, total), should_stop=lambda: self._cancelled)
        except Exception as error:  # a write or render failure: the writer left nothing partial
            self.done.emit(False, f"{self.out}: {' '.join(str(error).split())}")
            return
        finally:
            renderer.release()
            release_context(ctx)
        n = self.stats.frames
        if self.stats.stopped:
            self.done.emit(n > 0, f"Recording cancelled: {self.out} holds the first {n} of {total} frames" if n
                           else "Recording cancelled before the first frame; nothing was written")
        else:
            self.done.emit(True, f"{self.out}: {n} frames, {self.stats.fps:.1f} frames/s")
