"""The wind drawn over the viewport: an arrow in a corner pointing where the mist goes on screen.

A child widget of the viewport with a native window of its own, stacked over the viewport's
GL window (it lets every mouse event through). The arrow is the
wind velocity at the view state's time turned into the camera's frame: its screen
direction is that of the velocity's (x, y) in camera space, its length grows with the
speed across the screen, and a dot alone means the wind blows straight at or away
from the camera. The label gives the speed in m/s. Nothing is drawn in a calm.
An opaque square of its own (see :class:`WindOverlay`), redrawn only when the arrow changes, widened
when the label is longer than the square (a tabletop's "wind 0.0125 m/s" was cut at both sides).
"""
from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt, QTimer
from PySide6.QtGui import QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QWidget

SIDE = 92
"""The square's side (pixels); the label goes under it, LABEL_HEIGHT high, LABEL_MARGIN pixels clear each side."""
LABEL_HEIGHT = 16
LABEL_MARGIN = 4


def screen_arrow(view_matrix, velocity) -> tuple[float, float, float]:
    """(dx, dy, speed): the unit screen direction (x right, y down) of ``velocity`` seen through
    ``view_matrix`` (4x4 world -> camera), scaled by the fraction of the speed across the view
    (0 when it blows along the line of sight), and the speed (m/s)."""
    v = np.asarray(velocity, dtype=np.float64)
    speed = float(np.linalg.norm(v))
    if speed == 0.0:
        return 0.0, 0.0, 0.0
    camera = np.asarray(view_matrix, dtype=np.float64)[:3, :3] @ v
    return float(camera[0] / speed), float(-camera[1] / speed), speed


class WindOverlay(QWidget):
    def __init__(self, viewport, document, view):
        super().__init__(viewport)
        self.document, self.view, self.viewport = document, view, viewport
        self.setAttribute(Qt.WA_TransparentForMouseEvents)
        # Opaque: a see-through child would make Qt repaint the GL viewport under it (a whole frame)
        # each time the arrow is redrawn.
        self.setAttribute(Qt.WA_OpaquePaintEvent)
        self.setAttribute(Qt.WA_NativeWindow)   # stacked over the viewport's native GL window
        self.resize(SIDE, SIDE + LABEL_HEIGHT)
        document.fields_changed.connect(lambda names: "wind" in names and self._follow_camera())
        view.time_changed.connect(lambda _t: self._follow_camera())
        self._shown = None
        self._watch = QTimer(self)          # the camera moves without a signal: look 10 times a second
        self._watch.setInterval(100)
        self._watch.timeout.connect(self._follow_camera)
        self._watch.start()
        viewport.installEventFilter(self)
        self._fit_label()
        self.place()
        self.raise_()

    def eventFilter(self, watched, event):  # noqa: N802
        if watched is self.viewport and event.type() == QEvent.Resize:
            self.place()
        return False

    def _follow_camera(self) -> None:
        arrow = self.arrow()
        if arrow != self._shown:
            self._shown = arrow
            self.setVisible(arrow[2] > 0.0)       # nothing in a calm
            self._fit_label()
            self.update()

    def _fit_label(self) -> None:
        """As wide as the square or the label and its margins, whichever is wider (pixels), in the corner."""
        width = max(SIDE, self.fontMetrics().horizontalAdvance(self.label_text()) + 2 * LABEL_MARGIN)
        if width != self.width():
            self.resize(width, SIDE + LABEL_HEIGHT)
            self.place()

    def place(self) -> None:
        """In the viewport's bottom-right corner."""
        parent = self.parentWidget()
        self.move(parent.width() - self.width() - 8, parent.height() - self.height() - 8)

    def arrow(self):
        velocity = self.document.design.wind.velocity_at(self.view.t)
        return screen_arrow(self.view.camera.view_matrix(), velocity)

    def paintEvent(self, event):  # noqa: N802
        dx, dy, speed = self._shown = self.arrow()
        self.setVisible(speed > 0.0)
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), QColor(48, 52, 58))
        centre = QPointF(self.width() / 2, SIDE / 2)
        p.setPen(QPen(QColor(110, 116, 124), 1))
        p.drawEllipse(centre, SIDE / 2 - 4, SIDE / 2 - 4)
        reach = SIDE / 2 - 10
        tip = centre + QPointF(dx * reach, dy * reach)
        p.setPen(QPen(QColor("#ffffff"), 3))
        p.drawLine(centre, tip)
        length = math.hypot(dx, dy)
        if length > 0.05:
            ux, uy = dx / length, dy / length
            head = QPolygonF([tip + QPointF(ux * 4, uy * 4), tip + QPointF(-ux * 8 - uy * 6, -uy * 8 + ux * 6),
                              tip + QPointF(-ux * 8 + uy * 6, -uy * 8 - ux * 6)])
            p.setBrush(QColor("#ffffff"))
            p.drawPolygon(head)
        else:
            p.setBrush(QColor("#ffffff"))
            p.drawEllipse(centre, 4, 4)
        p.setPen(QColor("#ffffff"))
        p.drawText(0, SIDE, self.width(), LABEL_HEIGHT, Qt.AlignCenter, self.label_text())
        p.end()

    def label_text(self) -> str:
        """The speed under the arrow, in three figures (a tabletop scene's wind is mm/s)."""
        return f"wind {self.arrow()[2]:.3g} m/s"
