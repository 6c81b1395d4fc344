"""When the viewport draws previews and when the full-quality frame (QtCore timers only).

While input is live (a camera move, a continuous edit: a slider or gizmo drag) frames are
previews (:mod:`app.preview`); :data:`~app.preview.IDLE_MS` after the last input or the end of
the last preview, whichever is later, or at once when a drag is released
(:meth:`PreviewScheduler.end_input`), ``idle`` is emitted and the viewport draws one full-quality
frame. The preview's scale adapts to how long previews take
(:class:`~app.preview.PreviewScale`). A full frame blocks the event loop while it renders (about
1 s for 10 terms at 1920 x 1080 on llvmpipe): when the last one took over :data:`SLOW_FULL_MS`,
:meth:`PreviewScheduler.full_is_slow` says the next full frame will too (a refinement, a typed value,
a time jumped to), and the viewport says so on the status bar before it starts.
"""
from __future__ import annotations

from PySide6.QtCore import QObject, QTimer, Signal

from .preview import IDLE_MS, PreviewScale

SLOW_FULL_MS = 300.0
"""A full frame slower than this (ms) is a freeze the user notices: the next one is announced."""


class PreviewScheduler(QObject):
    """``idle()``: input stopped; the frame on screen should be refined if it is a preview."""

    idle = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.live = False          # interactive input within the last IDLE_MS: previews
        self.scale = PreviewScale()
        self.last_quality = ""     # "preview" or "full": the last frame painted
        self.full_ms = 0.0         # how long the last full-quality frame took (ms)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(IDLE_MS)
        self._timer.timeout.connect(self._on_idle)

    def next_quality(self, can_preview: bool, editing: bool) -> str:
        """What the next frame is: a preview while input is live or a continuous edit changed the
        design (``editing``), if previews are possible and wanted (``can_preview``); else full."""
        if not can_preview:
            return "full"
        return "preview" if self.live or editing else "full"

    @property
    def refined(self) -> bool:
        """The frame on screen is the full-quality one and no input is live (nothing more will come)."""
        return self.last_quality == "full" and not self.live

    def full_is_slow(self) -> bool:
        """A full frame asked for now (one to replace the preview on screen, or after a typed value or
        a time jumped to) is expected to freeze the editor: no input is live (that frame is one, not
        one of a stream, as playing with previews off makes) and the last full frame took over
        :data:`SLOW_FULL_MS` (the same design and size, most often)."""
        return not self.live and self.full_ms > SLOW_FULL_MS

    def note_input(self) -> None:
        """Interactive input: previews until IDLE_MS without input."""
        self.live = True
        self._timer.start()

    def end_input(self) -> None:
        """The drag or edit ended: idle now."""
        self._timer.stop()
        self._on_idle()

    def frame_done(self, quality: str, ms: float) -> None:
        """Record the frame just painted (a preview's time adapts the next preview's scale)."""
        self.last_quality = quality
        if quality == "full":
            self.full_ms = ms
        if quality == "preview":
            self.scale.update(ms)
            if self.live:
                # Count the idle time from the end of this frame: a preview slower than IDLE_MS
                # would otherwise find the timer run out behind it and refine in mid-drag.
                self._timer.start()

    def _on_idle(self) -> None:
        self.live = False
        self.idle.emit()
