"""When the viewport draws previews and when the full-quality frame (QtCore timers only).

While input is live (a camera move, a continuous edit: a slider or gizmo drag) frames are
previews (:mod:`app.preview`); :data:`~app.preview.IDLE_MS` after the last input, or at once
when a drag is released (:meth:`PreviewScheduler.end_input`), ``idle`` is emitted and the
viewport draws one full-quality frame. The preview's scale adapts to how long previews take
(:class:`~app.preview.PreviewScale`).
"""
from __future__ import annotations

from PySide6.QtCore import QObject, QTimer, Signal

from .preview import IDLE_MS, PreviewScale


class PreviewScheduler(QObject):
    """``idle()``: input stopped; the frame on screen should be refined if it is a preview."""

    idle = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.live = False          # interactive input within the last IDLE_MS: previews
        self.scale = PreviewScale()
        self.last_quality = ""     # "preview" or "full": the last frame painted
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
        if quality == "preview":
            self.scale.update(ms)

    def _on_idle(self) -> None:
        self.live = False
        self.idle.emit()
