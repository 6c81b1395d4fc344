"""The polynomial profile: density over [-C, C] along the term's axis, its Bernstein
control points draggable, the neighbour tiles drawn faintly (the paper's figure 2)."""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QFont, QFontMetrics, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QSizePolicy, QWidget

from fogcore import Polynomial, bernstein
from fogcore.families import family

HANDLE = 6.0


def tiled(control, q, tiling: str) -> np.ndarray:
    """The 1-axis polynomial ``control`` at any q, tiled as the model tiles it (its own density)."""
    term = Polynomial(weight=1.0, axes=((1.0, 0.0, 0.0),), half_width=(1.0,), offset=(0.0,),
                      control=tuple(float(v) for v in np.ravel(control)), tiling=tiling)
    q = np.asarray(q, dtype=np.float64)
    points = np.zeros((q.size, 3))
    points[:, 0] = q.ravel()
    return family("polynomial").density(term, points).reshape(q.shape)


PLOT_HEIGHT = 240
"""The curve's (and the grid's) height where the inspector has room (px); on a 1280 x 720 screen
they shrink to their minimum (180) before the inspector needs a scroll bar."""


class CurveWidget(QWidget):
    """Emits ``control_edited(tuple, final)`` while a control point is dragged (final on release)."""

    control_edited = Signal(tuple, bool)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setMinimumSize(280, 180)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Preferred)
        self.setMouseTracking(True)
        self.control = np.array([1.0])
        self.half_width = 1.0
        self.offset = 0.0
        self.tiling = "periodic"
        self.allow_negative = False
        self.tiles = 1  # neighbours shown on each side
        self._drag = None
        self._hover = None
        self._yrange = None

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt's name
        return QSize(self.minimumWidth(), PLOT_HEIGHT)

    def set_curve(self, control, half_width, offset, tiling, allow_negative) -> None:
        self.control = np.asarray(control, dtype=np.float64).copy()
        self.half_width, self.offset, self.tiling = float(half_width), float(offset), tiling
        self.allow_negative = allow_negative
        if self._drag is None:
            self._yrange = None
        self.update()

    # --- geometry ------------------------------------------------------------

    def _plot_rect(self) -> QRectF:
        return QRectF(44, 10, max(self.width() - 54, 10), max(self.height() - 34, 10))

    def _y_range(self):
        if self._yrange is None:
            q = np.linspace(-1, 1, 200)
            values = np.concatenate([self.control, bernstein.evaluate(self.control, q), [0.0]])
            lo, hi = float(values.min()), float(values.max())
            if hi - lo < 1e-9:
                hi = lo + 1.0
            pad = 0.15 * (hi - lo)
            self._yrange = (min(lo - pad * (lo < 0), 0.0 if lo >= 0 else lo - pad), hi + pad)
        return self._yrange

    def _q_range(self):
        return -1.0 - 2 * self.tiles, 1.0 + 2 * self.tiles

    def to_screen(self, q, v) -> QPointF:
        r = self._plot_rect()
        q0, q1 = self._q_range()
        y0, y1 = self._y_range()
        return QPointF(r.left() + (q - q0) / (q1 - q0) * r.width(), r.bottom() - (v - y0) / (y1 - y0) * r.height())

    def from_screen(self, p: QPointF):
        r = self._plot_rect()
        q0, q1 = self._q_range()
        y0, y1 = self._y_range()
        return (q0 + (p.x() - r.left()) / r.width() * (q1 - q0), y0 + (r.bottom() - p.y()) / r.height() * (y1 - y0))

    def handle_positions(self):
        n = len(self.control) - 1
        qs = np.linspace(-1, 1, n + 1) if n > 0 else np.array([0.0])
        return [self.to_screen(q, v) for q, v in zip(qs, self.control)]

    # --- painting ------------------------------------------------------------

    def paintEvent(self, _event):  # noqa: N802
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), QColor("#fbfbfb"))
        r = self._plot_rect()
        p.setPen(QPen(QColor("#ccc"), 1))
        p.drawRect(r)
        y0, y1 = self._y_range()
        # the central tile
        left, right = self.to_screen(-1, 0).x(), self.to_screen(1, 0).x()
        p.fillRect(QRectF(left, r.top(), right - left, r.height()), QColor(120, 160, 220, 30))
        zero = self.to_screen(0, 0).y()
        p.setPen(QPen(QColor("#999"), 1, Qt.DashLine))
        p.drawLine(QPointF(r.left(), zero), QPointF(r.right(), zero))
        # curve: faint neighbours, strong centre
        q0, q1 = self._q_range()
        for lo, hi, central in self._segments(q0, q1):
            q = np.linspace(lo, hi, 160)
            v = tiled(self.control, q, self.tiling)
            path = QPainterPath(self.to_screen(q[0], v[0]))
            for qq, vv in zip(q[1:], v[1:]):
                path.lineTo(self.to_screen(qq, vv))
            color = QColor("#1f5fbf") if central else QColor(31, 95, 191, 70)
            p.setPen(QPen(color, 2.5 if central else 1.5))
            p.drawPath(path)
        # seams
        if self.tiling == "periodic" and abs(self.control[0] - self.control[-1]) > 1e-9 * max(
                1.0, float(np.abs(self.control).max())):
            p.setPen(QPen(QColor("#d22"), 2))
            for q in (-1.0, 1.0):
                a, b = self.to_screen(q, self.control[0]), self.to_screen(q, self.control[-1])
                p.drawLine(a, b)
        # control polygon and handles
        handles = self.handle_positions()
        p.setPen(QPen(QColor("#888"), 1, Qt.DotLine))
        for a, b in zip(handles, handles[1:]):
            p.drawLine(a, b)
        for i, h in enumerate(handles):
            active = i == self._drag or i == self._hover
            p.setPen(QPen(QColor("#333"), 1.5))
            p.setBrush(QColor("#f0a020") if active else QColor("#fff"))
            p.drawEllipse(h, HANDLE, HANDLE)
        # axes labels: world position along the axis, density
        p.setPen(QColor("#555"))
        p.setFont(self._label_font())
        for rect, text in self.x_labels():
            p.drawText(rect, Qt.AlignCenter, text)
        for v in (y0, 0.0, y1):
            y = self.to_screen(0, v).y()
            p.drawText(QRectF(0, y - 8, 40, 16), Qt.AlignRight | Qt.AlignVCenter, f"{v:.3g}")
        p.end()

    def _label_font(self) -> QFont:
        font = QFont(self.font())
        font.setPointSizeF(max(font.pointSizeF() - 1, 6))
        return font

    def x_labels(self):
        """(rect, text) of the world positions under the tile boundaries, left to right, each rect kept
        inside the widget (the outermost labels were centred on the plot's edges and cut off). A label
        that would touch one nearer the centre is left out: the central tile's come first, and at
        1280 x 720 "95.188" and "125.188", both pushed inside the right edge, were drawn over each other."""
        r = self._plot_rect()
        q0, q1 = self._q_range()
        metrics = QFontMetrics(self._label_font())
        shown = []
        for q in sorted(range(int(q0), int(q1) + 1), key=abs):
            text = f"{self.offset + q * self.half_width:g}"
            width = metrics.horizontalAdvance(text) + 4
            x = min(max(self.to_screen(q, 0).x() - width / 2, 0.0), self.width() - width)
            rect = QRectF(x, r.bottom() + 2, width, 16)
            if not any(rect.adjusted(-2, 0, 2, 0).intersects(other) for other, _text in shown):
                shown.append((rect, text))
        return sorted(shown, key=lambda label: label[0].left())

    def _segments(self, q0, q1):
        """(lo, hi, central) of each tile from q0 to q1 (q units, a tile 2 wide; q0 a tile's edge)."""
        start = q0
        out = []
        while start < q1:
            out.append((start, start + 2.0, abs(start + 1.0) < 1e-9))
            start += 2.0
        return out

    # --- dragging ------------------------------------------------------------

    def _handle_at(self, pos) -> int | None:
        best, best_d = None, (HANDLE + 4) ** 2
        for i, h in enumerate(self.handle_positions()):
            d = (h.x() - pos.x()) ** 2 + (h.y() - pos.y()) ** 2
            if d <= best_d:
                best, best_d = i, d
        return best

    def mousePressEvent(self, event):  # noqa: N802
        if event.button() == Qt.LeftButton:
            self._drag = self._handle_at(event.position())
            if self._drag is not None:
                self._y_range()  # freeze the scale while dragging

    def mouseMoveEvent(self, event):  # noqa: N802
        if self._drag is None:
            hover = self._handle_at(event.position())
            if hover != self._hover:
                self._hover = hover
                self.update()
            return
        self._move_handle(event.position(), False)

    def mouseReleaseEvent(self, event):  # noqa: N802
        if self._drag is not None:
            self._move_handle(event.position(), True)
            self._drag = None
            self._yrange = None
            self.update()

    def _move_handle(self, pos, final):
        _q, v = self.from_screen(pos)
        if not self.allow_negative:
            v = max(v, 0.0)
        control = self.control.copy()
        control[self._drag] = round(float(v), 6)
        self.control = control
        self.update()
        self.control_edited.emit(tuple(float(c) for c in control), final)
