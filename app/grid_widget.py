"""Two-axis polynomials: the density as a heat map, the control grid over it.

Left-drag paints control values (towards the brush value), a click selects a
control value for direct editing (the editor shows it in a number field)."""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QImage, QPainter, QPen
from PySide6.QtWidgets import QSizePolicy, QWidget

from fogcore import bernstein

from .curve_widget import PLOT_HEIGHT


def heat(values: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """RGBA8 (..., 4) of a dark blue -> cyan -> yellow -> white ramp."""
    t = np.clip((values - lo) / (hi - lo if hi > lo else 1.0), 0, 1)
    stops = np.array([[10, 20, 60], [30, 110, 200], [90, 210, 210], [250, 230, 90], [255, 255, 255]], float)
    x = t * (len(stops) - 1)
    i = np.minimum(x.astype(int), len(stops) - 2)
    f = (x - i)[..., None]
    rgb = stops[i] * (1 - f) + stops[i + 1] * f
    out = np.empty(values.shape + (4,), np.uint8)
    out[..., :3] = rgb
    out[..., 3] = 255
    return out


LABEL_BAND = 16
"""Pixels left and below the map for the axis labels."""
HANDLE_ROOM = 10
"""Pixels around the map for the handles (radius 7) that sit on its edges."""


class GridWidget(QWidget):
    """Emits ``control_edited(array, final)`` and ``cell_selected(i, j)``."""

    control_edited = Signal(object, bool)
    cell_selected = Signal(int, int)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setMinimumSize(260, 180)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.control = np.ones((2, 2))
        self.selected = (0, 0)
        self.brush = 1.0
        self.paint_mode = True
        self._painting = False
        self._moved = False

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt's name
        return QSize(self.minimumWidth(), PLOT_HEIGHT)

    def set_grid(self, control) -> None:
        self.control = np.array(control, dtype=np.float64)
        i, j = self.selected
        self.selected = (min(i, self.control.shape[0] - 1), min(j, self.control.shape[1] - 1))
        self.update()

    def _rect(self) -> QRectF:
        """The square of the map: room around it for the handles and, left and below, the axis labels."""
        band = LABEL_BAND + HANDLE_ROOM
        side = max(min(self.width() - band - HANDLE_ROOM, self.height() - band - HANDLE_ROOM), 10)
        left = band + (self.width() - band - HANDLE_ROOM - side) / 2
        top = HANDLE_ROOM + (self.height() - band - HANDLE_ROOM - side) / 2
        return QRectF(left, top, side, side)

    def cell_pos(self, i, j) -> QPointF:
        r = self._rect()
        n0, n1 = self.control.shape[0] - 1, self.control.shape[1] - 1
        x = r.left() + (i / n0 if n0 else 0.5) * r.width()
        y = r.bottom() - (j / n1 if n1 else 0.5) * r.height()
        return QPointF(x, y)

    def cell_at(self, pos):
        best, best_d = None, 1e18
        for i in range(self.control.shape[0]):
            for j in range(self.control.shape[1]):
                c = self.cell_pos(i, j)
                d = (c.x() - pos.x()) ** 2 + (c.y() - pos.y()) ** 2
                if d < best_d:
                    best, best_d = (i, j), d
        return best

    def paintEvent(self, _event):  # noqa: N802
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), QColor("#fbfbfb"))
        r = self._rect()
        res = 96
        q = np.linspace(-1, 1, res)
        values = bernstein.evaluate_tensor(self.control, np.stack(np.meshgrid(q, q, indexing="ij"), -1))  # [i along axis 0 (x), j along axis 1 (y)]
        lo = min(0.0, float(self.control.min()))
        hi = max(float(self.control.max()), lo + 1e-9)
        rgba = np.ascontiguousarray(heat(values.T[::-1], lo, hi))  # rows from top = axis 1 descending
        image = QImage(rgba.data, res, res, 4 * res, QImage.Format_RGBA8888)
        p.drawImage(r, image)
        p.setPen(QPen(QColor(255, 255, 255, 90), 1))
        for i in range(self.control.shape[0]):
            p.drawLine(self.cell_pos(i, 0), self.cell_pos(i, self.control.shape[1] - 1))
        for j in range(self.control.shape[1]):
            p.drawLine(self.cell_pos(0, j), self.cell_pos(self.control.shape[0] - 1, j))
        for i in range(self.control.shape[0]):
            for j in range(self.control.shape[1]):
                c = self.cell_pos(i, j)
                selected = (i, j) == self.selected
                p.setPen(QPen(QColor("#f0a020") if selected else QColor("#222"), 2.5 if selected else 1))
                color = heat(np.array([self.control[i, j]]), lo, hi)[0]
                p.setBrush(QColor(int(color[0]), int(color[1]), int(color[2])))
                p.drawEllipse(c, 7, 7)
        p.setPen(QColor("#444"))  # the labels beside the map, clear of the handles
        p.drawText(QRectF(r.left(), r.bottom() + HANDLE_ROOM, r.width(), LABEL_BAND),
                   Qt.AlignHCenter | Qt.AlignVCenter, "axis 1 \u2192")
        p.save()
        p.translate(r.left() - HANDLE_ROOM, r.center().y())
        p.rotate(-90)
        p.drawText(QRectF(-r.height() / 2, -LABEL_BAND, r.height(), LABEL_BAND),
                   Qt.AlignHCenter | Qt.AlignVCenter, "axis 2 \u2192")
        p.restore()
        p.end()

    def mousePressEvent(self, event):  # noqa: N802
        if event.button() != Qt.LeftButton:
            return
        cell = self.cell_at(event.position())
        self.selected = cell
        self.cell_selected.emit(*cell)
        self._painting, self._moved = True, False
        self.update()

    def mouseMoveEvent(self, event):  # noqa: N802
        if self._painting and self.paint_mode:
            if not self._moved:
                self._moved = True
                self._paint(self.cell_pos(*self.selected), False)
            self._paint(event.position(), False)

    def mouseReleaseEvent(self, event):  # noqa: N802
        if self._painting and self._moved and self.paint_mode:
            self._paint(event.position(), True)
        self._painting = False

    def _paint(self, pos, final):
        i, j = self.cell_at(pos)
        control = self.control.copy()
        control[i, j] = self.brush
        if final or self.control[i, j] != self.brush:
            self.control = control
            self.selected = (i, j)
            self.update()
            self.control_edited.emit(control, final)
