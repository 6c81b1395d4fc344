"""What a status bar showed each time it was painted: for tests that a message reached the screen
before slow work began, not only the bar's text."""
from __future__ import annotations

from PySide6.QtCore import QEvent, QObject


class _Paints(QObject):
    def __init__(self, bar, painted: list):
        super().__init__(bar)
        self._bar, self._painted = bar, painted

    def eventFilter(self, obj, event):  # noqa: N802
        if event.type() == QEvent.Paint:
            self._painted.append(self._bar.currentMessage())
        return False


def record_status_paints(bar) -> list[str]:
    """A list that gets ``bar.currentMessage()`` appended at every paint of the status bar ``bar``
    (the filter lives as long as the bar)."""
    painted: list[str] = []
    bar.installEventFilter(_Paints(bar, painted))
    return painted
