"""Acting on a modal dialog or a popup menu that a call about to be made will open and wait in."""
from __future__ import annotations

from PySide6.QtCore import QTimer


def when_shown(find, act) -> None:
    """Once ``find()`` (``QApplication.activeModalWidget``, ``activePopupWidget``) returns a widget, call
    ``act`` with it, looking again every 50 ms from the event loop: call this, then the code that opens
    the widget and runs its event loop."""
    def poll():
        widget = find()
        if widget is None:
            QTimer.singleShot(50, poll)
            return
        act(widget)
    QTimer.singleShot(0, poll)
