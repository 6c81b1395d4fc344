"""The timeline dock: play, pause, stop, scrub, and the design's keys on a strip.

Time lives in the view state (:attr:`ViewState.t`, seconds, not saved); what is
saved, the animation's ``duration`` and ``loop`` and every key, changes only
through the document's undo stack.

* :class:`Player`: plays at wall-clock speed times ``speed`` (0.25x to 4x).
  Each tick sets the time the clock says, so a slow frame is dropped, not
  slowed; the ticks count as interactive input for the viewport, which draws
  previews at the scale that keeps up (app/preview.py). Pausing asks for the
  full-quality frame. With the animation's ``loop`` on, the time runs on past
  the duration (the wind keeps blowing, as the format says, and as a recording
  shows it) while the tracks read it modulo the duration; otherwise playing
  stops at the duration. A time set while playing (the ruler, the time box) is
  played on from.
* :class:`KeyStrip`: a ruler (click or drag: scrub, onto a key's time within its diamond), one row for the wind's
  keys and one per track (many scroll, under the ruler, which stays put; a row added is scrolled to:
  :meth:`TimelinePanel.show_row`), keys drawn as diamonds. Click a key to select it (beside the keys:
  none selected, and scrub),
  drag it in time (one undo step; by the drag from where it is, once the press moves the platform's drag
  distance; Esc puts it back; it lands on whole frames at :attr:`KeyStrip.fps`, with Shift anywhere), Delete
  removes it, the right button sets
  its track's interpolation (linear, step, smooth). The wheel zooms the time
  about the cursor (zoomed out it spans every key); zoomed in, Shift+wheel, a horizontal wheel or the middle
  button's drag pans it (the curve view's with it), the time and the keys left as they are. Its top left
  corner says the frame of the time at :attr:`KeyStrip.fps` (:func:`frame_text`). The playhead stands where
  each row reads its keys: over the ruler and the tracks at the time the
  tracks read (in a loop t modulo the duration), on the wind's row at t. Ctrl+C copies the selected
  key's value, Ctrl+V pastes it at the current time into the track it came from (one undo step).
* :meth:`TimelinePanel.jump_to_key`: the previous or next key (its buttons, Alt+Left and Alt+Right);
  :meth:`TimelinePanel.step_frame`: the previous or next frame (Ctrl+Left, Ctrl+Right).
* :class:`CurveView`: the selected key's track over the strip's span (each component), each time at the
  x the strip puts it at (:meth:`CurveView.x_of`), so a key's point stands under its diamond with the
  rows' scroll bar shown too (the strip is narrower by it).
"""
from __future__ import annotations

import dataclasses

import numpy as np
from PySide6.QtCore import QElapsedTimer, QEvent, QObject, QPointF, QRectF, Qt, QTimer, Signal
from PySide6.QtGui import QColor, QKeySequence, QPainter, QPainterPath, QPen, QPolygonF, QStatusTipEvent
from PySide6.QtWidgets import (QApplication, QCheckBox, QComboBox, QFrame, QHBoxLayout, QLabel, QMenu, QScrollArea,
                               QSizePolicy, QStyle, QToolButton, QToolTip, QVBoxLayout, QWidget)

from fogcore.animation import INTERPOLATIONS, Animation
from fogcore.format_fields import MAX_TIME
from fogcore.keyframes import (DEFAULT_DURATION, KeyRef, adjacent_key_time, all_keys, delete_key, find_key, key_at,
                               key_identity, key_time, move_key, set_interpolation, set_key, set_wind_key, track_index,
                               track_key_time, wind_key_at)

from .document import track_label
from .fields import NumberBox, set_spin

DEFAULT_FPS = 24
"""Frames per second until Make loop or Record is given one: the rate their dialogs start at and the strip's
dragged keys snap to."""
SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0)
TICK_MS = 10
"""The player's clock tick; frames are made at whatever rate the viewport manages."""
ROW = 16
RULER = 18
RULER_GAP = 12
"""Pixels at least between two of the ruler's labels."""
ZOOM_STEP = 0.8
"""The strip's span is this times as long after one wheel notch in (1 / it out)."""
PAN_STEP = 0.1
"""The part of the strip's span one notch of Shift+wheel (or a horizontal wheel) pans it by."""
MIN_SPAN = 0.01
"""The shortest span (s) the strip zooms to."""
MIN_DURATION = 0.01
"""The shortest animation (s) the duration boxes take (the format's is any above 0)."""
SCROLL_ROWS = 3
"""Rows of keys the timeline shows at least (the wind and two tracks); more scroll."""
MARGIN = 8
LABEL_WIDTH = 120
PICK = 7.0
"""How near (px, across) a click must be to a key's diamond to pick it, or to scrub onto its time."""
SHOWN = frozenset({"wind", "animation", "terms"})
"""The design fields the strip and the curve show (keys, tracks, the terms' labels): they redraw for these only."""


def duration_of(design) -> float:
    return design.animation.duration if design.animation is not None else DEFAULT_DURATION


def play_end(design) -> float:
    """Where playing stops (s): the duration, or in a loop the format's last time (the time runs on,
    the tracks read it modulo the duration, the wind keeps blowing)."""
    return MAX_TIME if design.animation is not None and design.animation.loop else duration_of(design)


def shown_span(design) -> tuple[float, float]:
    """The times (s) the strip and the curve view show: 0 to the duration, widened to every key
    (a key after a shortened duration still drives the fog, so it stays where it can be picked)."""
    times = [t for _ref, t in all_keys(design)]
    return min([0.0] + times), max([duration_of(design)] + times)


def with_animation(design, **fields):
    """``design`` with animation fields changed (an animation made if there is none)."""
    animation = design.animation or Animation(duration=DEFAULT_DURATION)
    return dataclasses.replace(design, animation=dataclasses.replace(animation, **fields))


class Player(QObject):
    """Plays the view state's time. ``playing_changed(bool)``."""

    playing_changed = Signal(bool)

    def __init__(self, document, view, viewport=None, parent=None):
        super().__init__(parent)
        self.document, self.view, self.viewport = document, view, viewport
        self.speed = 1.0
        self._origin = 0.0
        self._clock = QElapsedTimer()
        self._timer = QTimer(self)
        self._timer.setInterval(TICK_MS)
        self._timer.timeout.connect(self._tick)
        self._ticked = None        # the time the last tick set: any other is a scrub, played on from
        view.time_changed.connect(self._on_time)

    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    def play(self) -> None:
        if self.playing:
            return
        if self.view.t >= play_end(self.document.design):
            self.view.set_time(0.0)
        self._restart()
        self._timer.start()
        self.playing_changed.emit(True)

    def pause(self) -> None:
        if not self.playing:
            return
        self._timer.stop()
        self.playing_changed.emit(False)
        if self.viewport is not None:
            self.viewport.end_input()      # the full-quality frame of where it stopped

    def toggle(self) -> None:
        self.pause() if self.playing else self.play()

    def stop(self) -> None:
        self.pause()
        self.view.set_time(0.0)

    def go_to_end(self) -> None:
        self.pause()
        self.view.set_time(duration_of(self.document.design))

    def set_speed(self, speed: float) -> None:
        self._restart()
        self.speed = float(speed)

    def _restart(self) -> None:
        self._origin = self.view.t
        self._clock.start()

    def _tick(self) -> None:
        end = play_end(self.document.design)
        t = self._origin + self.speed * self._clock.elapsed() / 1000.0
        if t >= end:
            self.view.set_time(end)
            self.pause()
            return
        if self.viewport is not None:
            self.viewport.note_input()     # previews while playing
        self._ticked = t
        self.view.set_time(t)

    def _on_time(self, t: float) -> None:
        """A time set while playing by anything but the clock (the ruler, the time box): play on from it."""
        if self.playing and t != self._ticked:
            self._restart()


@dataclasses.dataclass
class KeyDrag:
    """A key pressed on the strip: the design at the press, the key, the press's x (px) and the key's
    time then (s). It moves once the press has moved the platform's drag distance
    (``QApplication.startDragDistance``), by the drag, from that time: pressed beside its diamond's
    centre or off the frames, it jumped to the frame under the cursor on the first pixel. ``left``: the
    design its last move left (``start`` until it moves); the document showing another is an undo or
    redo meanwhile."""

    start: object
    ref: KeyRef
    x: float
    t: float
    left: object
    moving: bool = False


class KeyStrip(QWidget):
    """Ruler and key rows. ``key_selected(object)``: a KeyRef, or None. The selection stays on its key
    through edits and undo (its indices may shift: a track or a key before it gone), or goes with it."""

    key_selected = Signal(object)
    span_changed = Signal()
    """The x a time is at changed: the span (zoomed, panned) or the strip's width (the rows' scroll bar
    shown or hidden, the window resized)."""
    row_added = Signal(int)
    """The index of the first row a design change added (a field keyed for the first time, a morph's tracks)."""

    def __init__(self, document, view, parent=None):
        super().__init__(parent)
        self.document, self.view = document, view
        self.selected: KeyRef | None = None
        self._selected_key = None  # the KeyIdentity of the selected key, followed through edits
        self._deleted = None       # (the design before, the KeyIdentity) of the selected key Delete last removed
        self._drag: KeyDrag | None = None
        self._scrubbing = False
        self._panning = None       # (x, span) at a middle-button press: the drag pans the time
        self._shown = None         # (rows, keys, duration) last drawn
        self._targets = None       # the tracks' targets last shown: a new one is a row added
        self._zoom = None          # (start, end) s the wheel zoomed to, or None: the whole shown_span
        self.copied = None         # (target, value) of the key Ctrl+C copied ("wind": a velocity, m/s)
        self.fps = DEFAULT_FPS
        self.setFocusPolicy(Qt.ClickFocus)
        self.setMinimumHeight(RULER + 2 * ROW + 4)
        self.setMouseTracking(False)
        document.fields_changed.connect(lambda names: names & SHOWN and self._on_design_change(document.design))
        view.time_changed.connect(lambda _t: self.update())
        self._on_design_change(document.design)

    # --- geometry --------------------------------------------------------------

    def rows(self) -> list[str]:
        """The row labels: the wind, then each track as its term's label and field."""
        design = self.document.design
        tracks = design.animation.tracks if design.animation is not None else ()
        return ["wind"] + [track_label(design, track.target) for track in tracks]

    @property
    def fps(self) -> float:
        """Frames per second a dragged key lands on whole frames of: the rate last given to Make loop or
        Record (not saved), as After Effects and Blender snap keys to their frames."""
        return self._fps

    @fps.setter
    def fps(self, fps: float) -> None:
        self._fps = fps
        self.update()           # the frame readout
        self.setStatusTip(f"Click or drag the ruler to scrub; drag a key to move it, onto whole frames at {fps:g} "
                          "fps (Make loop's and Record's rate), with Shift held anywhere; Esc puts it back, "
                          "Delete removes it, the right button sets its interpolation; the wheel zooms, "
                          "Shift+wheel or a middle drag pans")

    def row_of(self, ref: KeyRef) -> int:
        return 0 if ref.kind == "wind" else ref.track + 1

    @property
    def span(self) -> tuple[float, float]:
        """The times (s) across the strip: the wheel's zoom, else every key and the animation."""
        return self._zoom or self._full

    def x_of(self, t: float) -> float:
        """The x (px, in the strip) of time ``t`` (s): :attr:`span` across the strip's width right of the
        row labels (LABEL_WIDTH), MARGIN px in from each side."""
        start, end = self.span
        return LABEL_WIDTH + MARGIN + (t - start) / self._seconds_per_px()

    def t_of(self, x: float) -> float:
        return self._in_span(self.span[0] + (x - LABEL_WIDTH - MARGIN) * self._seconds_per_px())

    def _seconds_per_px(self) -> float:
        start, end = self.span
        return (end - start) / max(self.width() - LABEL_WIDTH - 2 * MARGIN, 1)

    def _in_span(self, t: float) -> float:
        start, end = self.span
        return float(min(max(t, start), end))

    def ruler_top(self) -> float:
        """The y (px) of the ruler's top in the strip: the top of what the scroll area shows of it (0 not
        scrolled), so the ruler stands still over the rows as they scroll under it, as a pro timeline's header."""
        return 0.0 if self.isWindow() else float(max(-self.y(), 0))

    def on_ruler(self, y: float) -> bool:
        """Whether ``y`` (px) is on the ruler (or above it), not on the rows scrolled under it."""
        return y < self.ruler_top() + RULER

    def resizeEvent(self, event):  # noqa: N802
        """A new width: each time at a new x, the curve view's with it."""
        self.span_changed.emit()
        super().resizeEvent(event)

    def moveEvent(self, event):  # noqa: N802
        """Scrolled: drawn again whole (Qt moves what was drawn, the ruler with it, and draws only what it uncovers)."""
        self.update()
        super().moveEvent(event)

    def key_at(self, x: float, y: float) -> KeyRef | None:
        """The key whose diamond is within PICK (px) of ``x`` in the row at ``y`` (px); None on the ruler,
        over the rows scrolled under it too."""
        if self.on_ruler(y):
            return None
        row = int((y - RULER) // ROW)
        best, best_d = None, PICK
        start, end = self.span
        for ref, t in all_keys(self.document.design):
            if self.row_of(ref) == row and start <= t <= end and abs(self.x_of(t) - x) < best_d:
                best, best_d = ref, abs(self.x_of(t) - x)
        return best

    def scrub_time(self, x: float) -> float:
        """The time (s) a click or drag on the strip at ``x`` goes to: the time of the nearest key whose
        diamond is within PICK of it (in any row), else :meth:`t_of`. Clicked over a key, the time was
        a pixel's time beside it (9.989 s for 10 s): its key buttons said no key here, and an edit
        added one on top of it instead of changing it."""
        start, end = self.span
        near = [(abs(self.x_of(t) - x), t) for _ref, t in all_keys(self.document.design)
                if start <= t <= end and abs(self.x_of(t) - x) < PICK]
        return min(near)[1] if near else self.t_of(x)

    def key_position(self, ref: KeyRef) -> QPointF:
        """The centre of ``ref``'s diamond (for tests and tooltips)."""
        t = dict(all_keys(self.document.design))[ref]
        return QPointF(self.x_of(t), RULER + self.row_of(ref) * ROW + ROW / 2)

    def _on_design_change(self, design) -> None:
        keys = all_keys(design)
        if self.selected is not None:      # the same key, wherever its indices went (or none)
            self._show_selected(find_key(design, self._selected_key))
        elif self._deleted is not None and design is self._deleted[0]:    # its Delete undone: selected again
            self._show_selected(find_key(design, self._deleted[1]))
        self._full = shown_span(design)   # kept: x_of runs for every key of every frame drawn
        if self._zoom is not None:
            self._zoom = self._within_full(*self._zoom)
        shown = (tuple(self.rows()), tuple(keys), duration_of(design))
        if shown != self._shown:       # a weight slider changes the terms but nothing drawn here
            self._shown = shown
            self.setMinimumHeight(RULER + len(self.rows()) * ROW + 4)
            self.update()
        targets = [track.target for track in design.animation.tracks] if design.animation is not None else []
        added = [i for i, target in enumerate(targets) if self._targets is not None and target not in self._targets]
        self._targets = targets
        if added:
            self.row_added.emit(added[0] + 1)

    def zoom_at(self, x: float, notches: float) -> None:
        """Zoom the time about the time under ``x`` by ``notches`` wheel notches (> 0: in)."""
        start, end = self.span
        at = self.t_of(x)
        factor = ZOOM_STEP ** notches
        width = max((end - start) * factor, MIN_SPAN)
        low = at - (at - start) * width / (end - start)
        self._zoom = self._within_full(low, low + width)
        self.span_changed.emit()
        self.update()

    def pan_by(self, seconds: float, span=None) -> None:
        """Move the zoomed span (``span``, else the current one) ``seconds`` later (< 0: earlier), as far as
        every key and the animation reach; zoomed out, nothing. The time and the keys stay as they are."""
        if self._zoom is None:
            return
        start, end = span or self.span
        self._zoom = self._within_full(start + seconds, end + seconds)
        self.span_changed.emit()
        self.update()

    def _within_full(self, start: float, end: float):
        """(start, end) moved inside the whole span, or None when it covers it."""
        first, last = self._full
        width = end - start
        if width >= last - first:
            return None
        start = min(max(start, first), last - width)
        return start, start + width

    def wheelEvent(self, event):  # noqa: N802
        """The wheel (Ctrl+wheel too) zooms; Shift+wheel, a horizontal wheel or a touchpad's sideways
        swipe pans, as Blender's and After Effects' timelines do (a notch up or left: earlier)."""
        angle, pixels = event.angleDelta(), event.pixelDelta()
        if event.modifiers() & Qt.ShiftModifier or angle.x() and not angle.y():
            if pixels.x() and not event.modifiers() & Qt.ShiftModifier:      # a touchpad: the time follows it
                self.pan_by(-pixels.x() * self._seconds_per_px())
            else:
                start, end = self.span
                self.pan_by(-(angle.y() or angle.x()) / 120.0 * PAN_STEP * (end - start))
        elif angle.y():
            self.zoom_at(event.position().x(), angle.y() / 120.0)

    def select(self, ref) -> None:
        """Select ``ref`` (None: none) as the user does (a click, a key jumped to, a paste): a Delete undone
        after it no longer selects its key again."""
        self._deleted = None
        self._show_selected(ref)

    def _show_selected(self, ref) -> None:
        self._selected_key = None if ref is None else key_identity(self.document.design, ref)
        if ref != self.selected:
            self.selected = ref
            self.key_selected.emit(ref)
            self.update()

    # --- drawing ---------------------------------------------------------------

    def ruler_labels(self) -> list[tuple[float, QRectF, str]]:
        """(tick x, label rect, text) of the ruler's seconds: each label right of its tick, the
        last one left of it where it would run past the right edge (the duration's was cut off). The
        step (1, 2 or 5 times a power of ten) leaves room for the widest label, about every 70 px, more
        where the labels are long, but keeps two ticks in the span; a label that would still come within
        :data:`RULER_GAP` / 2 of the one before it loses its text (its tick stays), the one before the
        last where the last is turned left ("45000" was drawn over "50000" on a narrow strip)."""
        start, end = self.span
        metrics = self.fontMetrics()

        def ticks(step):
            """(times, texts, the widest text's width in px) of the ticks ``step`` seconds apart."""
            times = np.arange(np.ceil(start / step - 1e-9) * step, end + 1e-9, step)
            texts = [f"{t + 0.0:g}" for t in times]          # + 0.0: never "-0"
            return times, texts, max((metrics.horizontalAdvance(text) for text in texts), default=0)

        step = _nice_step((end - start) / max(self.width() / 70.0, 1.0))
        times, texts, widest = ticks(step)
        while self.x_of(start + step) - self.x_of(start) < widest + RULER_GAP:
            wider = _nice_step(step * 1.001)                 # the next of 1, 2, 5 x 10^k
            if 2 * wider > end - start:
                break
            step = wider
            times, texts, widest = ticks(step)
        out, shown = [], None                                # shown: the index in out of the last label with text
        for t, text in zip(times, texts):
            x = self.x_of(t)
            width = metrics.horizontalAdvance(text) + 2
            left = x + 2 if x + 2 + width <= self.width() else x - 2 - width
            if shown is not None and out[shown][1].right() + RULER_GAP / 2 > left:
                if t != times[-1]:
                    out.append((x, QRectF(), ""))
                    continue
                out[shown] = (out[shown][0], QRectF(), "")
            shown = len(out)
            out.append((x, QRectF(left, 0.0, width, RULER - 5), text))
        return out

    def paintEvent(self, event):  # noqa: N802
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), self.palette().base())
        duration = duration_of(self.document.design)
        start, end = self.span
        outside = QColor(self.palette().text().color())
        outside.setAlphaF(0.08)
        shaded = [(self.x_of(t0), self.x_of(t1) - self.x_of(t0))
                  for t0, t1 in ((start, 0.0), (duration, end)) if t1 > t0]    # before 0 and after the end
        for x, width in shaded:
            p.fillRect(QRectF(x, 0.0, width, self.height()), outside)
        p.setPen(self.palette().text().color())
        for row, label in enumerate(self.rows()):
            y = RULER + row * ROW
            if row % 2:
                p.fillRect(0, y, self.width(), ROW, self.palette().alternateBase())
            p.drawText(QPointF(4, y + ROW - 4), p.fontMetrics().elidedText(label, Qt.ElideLeft, LABEL_WIDTH - 8))
        for ref, t in all_keys(self.document.design):
            if not start <= t <= end:
                continue
            centre = QPointF(self.x_of(t), RULER + self.row_of(ref) * ROW + ROW / 2)
            r = 5.0
            diamond = QPolygonF([centre + QPointF(0, -r), centre + QPointF(r, 0), centre + QPointF(0, r),
                                 centre + QPointF(-r, 0)])
            p.setBrush(QColor("#ff9900") if ref == self.selected else QColor("#3b7dd8"))
            p.setPen(QPen(QColor("#202020"), 1))
            p.drawPolygon(diamond)
        heads = self.playhead()
        for x, top, bottom, within in heads:
            p.setPen(playhead_pen(within))
            p.drawLine(QPointF(x, top), QPointF(x, bottom))
        p.translate(0.0, self.ruler_top())     # the ruler over the rows scrolled under it
        p.fillRect(QRectF(0.0, 0.0, self.width(), RULER), self.palette().base())
        for x, width in shaded:
            p.fillRect(QRectF(x, 0.0, width, RULER), outside)
        p.setPen(self.palette().text().color())
        p.drawText(QPointF(4, RULER - 6), self.frame_readout())    # over the row labels, under the time box
        for x, rect, text in self.ruler_labels():
            p.drawLine(QPointF(x, RULER - 5), QPointF(x, RULER))
            p.drawText(QPointF(rect.left(), RULER - 6), text)
        x, _top, _bottom, within = heads[0]    # the ruler's: at the time the tracks read
        p.setPen(playhead_pen(within))
        p.drawLine(QPointF(x, 0.0), QPointF(x, RULER))
        p.end()

    def frame_readout(self) -> str:
        """The frame of the current time at :attr:`fps` (:func:`frame_text`), in the strip's top left corner
        as After Effects shows it over its layer names: the bar beside the time box had no room left at a
        1280 x 720 window (the 'tracks at' note was cut there, and the right column narrowed)."""
        return frame_text(self.view.t, self.fps)

    def playhead(self) -> list[tuple[float, float, float, bool]]:
        """(x, top, bottom, within) of the playhead's lines: the wind's row at the time itself, the ruler
        and the tracks at the time the tracks read (:func:`~fogcore.keyframes.track_key_time`; one line
        when they are the same). A time outside the span (zoomed in; the wind's past a loop's end)
        stands at the edge it is beyond, ``within`` False (drawn dashed). The first line is the ruler's (the
        ruler drawn at :meth:`ruler_top` over the rows scrolled under it)."""
        start, end = self.span
        (wind_x, wind_in), (track_x, track_in) = (
            (self.x_of(min(max(t, start), end)), start <= t <= end)
            for t in (self.view.t, track_key_time(self.document.design, self.view.t)))
        if wind_x == track_x:
            return [(wind_x, 0.0, float(self.height()), wind_in or track_in)]
        wind_row = float(RULER)          # the first row, under the ruler
        return [(track_x, 0.0, wind_row, track_in), (wind_x, wind_row, wind_row + ROW, wind_in),
                (track_x, wind_row + ROW, float(self.height()), track_in)]

    # --- input -----------------------------------------------------------------

    def mousePressEvent(self, event):  # noqa: N802
        pos = event.position()
        ref = self.key_at(pos.x(), pos.y())
        if event.button() == Qt.RightButton:
            if ref is not None:
                self.select(ref)
                self._key_menu(ref, event.globalPosition().toPoint())
            return
        if event.button() == Qt.MiddleButton:
            self._panning = (pos.x(), self.span)
            return
        if event.button() != Qt.LeftButton:
            return
        if ref is not None:
            self.select(ref)
            design = self.document.design
            self._drag = KeyDrag(design, ref, pos.x(), key_time(design, ref), left=design)
        else:
            if not self.on_ruler(pos.y()):    # beside the keys (not the ruler): none selected, as in After Effects and
                self.select(None)      # Blender (Previous / Next Key of every track again)
            self._scrubbing = True
            self.view.set_time(self.scrub_time(pos.x()))

    def mouseMoveEvent(self, event):  # noqa: N802
        x = event.position().x()
        drag = self._drag
        if self._panning is not None:        # the time under the press stays under the cursor
            at, span = self._panning
            self.pan_by((at - x) * self._seconds_per_px(), span)
        elif drag is not None:
            if not self._drag_intact():
                return
            if not drag.moving and abs(x - drag.x) < QApplication.startDragDistance():
                return         # a click's jitter: the key stays where it is (an off-frame one too)
            drag.moving = True
            free = bool(event.modifiers() & Qt.ShiftModifier)
            at = self._in_span(drag.t + (x - drag.x) * self._seconds_per_px())     # moved by the drag
            ref = drag.ref
            self.document.apply(move_key(drag.start, ref, at, None if free else self.fps), "Move key",
                                merge="timeline-key")
            drag.left = self.document.design
            t = key_time(self.document.design, ref)
            where = "Shift: anywhere" if free else f"frame {t * self.fps:.10g} at {self.fps:g} fps; Shift: anywhere"
            self._say(f"{self.rows()[self.row_of(ref)]}: key at {t:.6g} s ({where})")
        elif self._scrubbing:
            self.view.set_time(self.scrub_time(x))

    def _say(self, text: str) -> None:
        """``text`` in the status line, as a hover's status tip goes there (a floating dock's too)."""
        QApplication.sendEvent(self, QStatusTipEvent(text))

    def _drag_intact(self) -> bool:
        """Whether the design is as the key drag left it. An undo or redo meanwhile (Ctrl+Z with the
        button held) ends the drag, as it ends a gizmo's: its next moves moved the key again as a new step
        (the redo lost), and Esc would have undone the undo."""
        if self.document.design == self._drag.left:
            return True
        self._drag = None
        self.document.end_merge()
        self._say("Drag ended: an undo or redo changed the keys")
        return False

    def mouseReleaseEvent(self, event):  # noqa: N802
        if event.button() == Qt.MiddleButton:
            self._panning = None
            return
        if self._drag is not None and self._drag_intact():
            self._drag = None
            self.document.end_merge()
        self._scrubbing = False

    def _takes(self, event) -> bool:
        """Ctrl+C with a key selected, Ctrl+V with one copied: the strip's (not Edit's Copy / Paste Term)."""
        return (event.matches(QKeySequence.Copy) and self.selected is not None
                or event.matches(QKeySequence.Paste) and self.copied is not None)

    def event(self, event):
        if event.type() == QEvent.ShortcutOverride and self._takes(event):
            event.accept()       # the key goes to keyPressEvent, not to the window's shortcut
            return True
        if event.type() == QEvent.ToolTip:
            text = self.tip_at(event.pos().x(), event.pos().y())
            QToolTip.showText(event.globalPos(), text, self) if text else QToolTip.hideText()
            return True
        return super().event(event)

    def tip_at(self, x: float, y: float) -> str:
        """The tooltip at (x, y): a row's whole label (elided at LABEL_WIDTH, "...s along x control" was
        either polynomial's), with its key's time over a key ('river mist weight: key at 11.9608 s', a
        time a drag left that the ruler does not show); '' elsewhere."""
        row = int((y - RULER) // ROW)
        rows = self.rows()
        if self.on_ruler(y) and x < LABEL_WIDTH:
            return (f"{self.frame_readout()}: the frame the time is in at {self.fps:g} fps (Make loop's and "
                    "Record's rate, the one dragged keys snap to and Ctrl+Left / Ctrl+Right step at); between "
                    "frames with its tenths")
        if self.on_ruler(y) or row >= len(rows):
            return ""
        ref = self.key_at(x, y)
        if ref is not None:
            return f"{rows[row]}: key at {key_time(self.document.design, ref):.6g} s"
        return rows[row] if x < LABEL_WIDTH else ""

    def keyPressEvent(self, event):  # noqa: N802
        if event.key() == Qt.Key_Escape and self._drag is not None:
            if self._drag_intact():
                self.cancel_drag()
        elif event.key() in (Qt.Key_Delete, Qt.Key_Backspace) and self.selected is not None:
            self.delete_selected()
        elif self._takes(event):
            self.copy_selected() if event.matches(QKeySequence.Copy) else self.paste_key()
        else:
            super().keyPressEvent(event)

    def copy_selected(self) -> None:
        """Keep the selected key's track and value for :meth:`paste_key`."""
        design, ref = self.document.design, self.selected
        if ref.kind == "wind":
            self.copied = ("wind", design.wind.keys[ref.key].velocity)
        else:
            track = design.animation.tracks[ref.track]
            self.copied = (track.target, track.keys[ref.key].value)

    def paste_key(self) -> None:
        """The copied value keyed at the current time in its track (where the tracks read the time, as
        the key buttons key it; the wind at the time itself), one undo step, and that key selected.
        Nothing when the track is gone (its term removed)."""
        target, value = self.copied
        design, t = self.document.design, self.view.t
        if target == "wind":
            self.document.apply(set_wind_key(design, t, value), f"Paste wind key at {t:g} s")
            self.select(wind_key_at(self.document.design, t))
        elif track_index(design, target) >= 0:
            at = track_key_time(design, t)
            self.document.apply(set_key(design, target, at, value), f"Paste key of {track_label(design, target)} "
                                                                     f"at {at:g} s")
            self.select(key_at(self.document.design, target, at))

    def cancel_drag(self) -> None:
        """Esc while a key is dragged: the key back where it was, no undo step left; the rest of the
        drag moves nothing."""
        start, ref = self._drag.start, self._drag.ref
        self._drag = None
        self.document.cancel_edit(start, "Move key", "timeline-key")
        # the drag's line ("key at 12.75 s") said where it no longer is
        self._say(f"{self.rows()[self.row_of(ref)]}: key back at {key_time(start, ref):.6g} s")

    def delete_selected(self) -> None:
        """Remove the selected key (one undo step); undoing it brings the very design back, and the key
        is selected again, as a selected key stays selected through other undos."""
        design, ref, self.selected = self.document.design, self.selected, None
        self._deleted = (design, self._selected_key)
        self.document.apply(delete_key(design, ref), "Delete key")
        self.key_selected.emit(None)

    def set_interpolation(self, ref: KeyRef, interpolation: str) -> None:
        self.document.apply(set_interpolation(self.document.design, ref.track, interpolation),
                            f"Interpolate {self.rows()[ref.track + 1]} {interpolation}")

    def _key_menu(self, ref: KeyRef, where) -> None:
        # the window's (the main window, or the timeline floated): the strip's dock is made native beside the
        # viewport's native windows, and a menu of a widget in it warned "must be a top level window" on stderr
        menu = QMenu(self.window())
        if ref.kind == "track":
            current = self.document.design.animation.tracks[ref.track].interpolation
            for name in INTERPOLATIONS:
                action = menu.addAction(name)
                action.setCheckable(True)
                action.setChecked(name == current)
                action.triggered.connect(lambda _=False, n=name: self.set_interpolation(ref, n))
            menu.addSeparator()
        # the strip's keys for them in the shortcut column, as a menu shows an action's (Ctrl+C, Ctrl+V, Delete:
        # said nowhere else)
        for text, key, slot, enabled in (
                ("Copy value", QKeySequence.Copy, self.copy_selected, True),
                ("Paste at the current time", QKeySequence.Paste, self.paste_key, self.copied is not None),
                ("Delete key", Qt.Key_Delete, self.delete_selected, True)):
            menu.addAction(f"{text}\t{QKeySequence(key).toString(QKeySequence.NativeText)}", slot).setEnabled(enabled)
        menu.exec(where)
        menu.deleteLater()         # (a child of the window: one left behind at each right click)


class CurveView(QWidget):
    """One track's value over the animation (each component a line), keys marked, the time drawn: over the
    key strip ``strip``'s span, each time at the x (in window coordinates) the strip puts it at."""

    COLORS = ("#d04040", "#40a040", "#4060d0", "#a040a0")

    def __init__(self, document, view, strip: KeyStrip, parent=None):
        super().__init__(parent)
        self.document, self.view, self.strip = document, view, strip
        self.ref: KeyRef | None = None
        self.setMinimumHeight(70)
        document.fields_changed.connect(lambda names: names & SHOWN and self.ref is not None and self.update())
        view.time_changed.connect(lambda _t: self.update())

    def show_key(self, ref) -> None:
        self.ref = ref
        self.update()

    def span(self) -> tuple[float, float]:
        """The times (s) across the view: the strip's."""
        return self.strip.span

    def x_of(self, t: float) -> float:
        """The x (px, in this view) of time ``t`` (s): where the strip draws it (:meth:`KeyStrip.x_of`), in
        window coordinates. The view is as wide as the strip's scroll area, which, once the rows' scroll bar
        shows, is wider than the strip by it: mapped over its own width a key's point stood that many px
        right of its diamond at the span's end."""
        return self.mapFromGlobal(self.strip.mapToGlobal(QPointF(self.strip.x_of(t), 0.0))).x()

    def samples(self):
        """(times (n,), values (n, components), key times) of the shown track, or None."""
        design, ref = self.document.design, self.ref
        if ref is None:
            return None
        span = self.span()
        if ref.kind == "wind":
            keys = [k.t for k in design.wind.keys]
            ts = sample_times(span, keys)
            return ts, np.array([design.wind.velocity_at(t) for t in ts]), keys
        animation = design.animation
        track = animation.tracks[ref.track]      # read as the fog reads it (a loop repeats)
        keys = [k.t for k in track.keys]
        repeats = range(int(np.floor(span[0] / animation.duration)) - 1,
                        int(np.ceil(span[1] / animation.duration)) + 1) if animation.loop else (0,)
        ts = sample_times(span, [t + n * animation.duration for t in keys for n in repeats])
        values = np.array([np.ravel(track.value_at(animation.track_time(t))) for t in ts])
        return ts, values, keys

    def paintEvent(self, event):  # noqa: N802
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), self.palette().base())
        found = self.samples()
        if found is None:
            p.drawText(self.rect(), Qt.AlignCenter, "select a key to see its curve")
            p.end()
            return
        ts, values, keys = found
        span = self.span()
        low, high = float(values.min()), float(values.max())
        if high - low < 1e-12:
            low, high = low - 1.0, high + 1.0
        h = self.height() - 2 * MARGIN
        point = lambda t, v: QPointF(self.x_of(t), MARGIN + h * (1 - (v - low) / (high - low)))
        for c in range(min(values.shape[1], 12)):
            path = QPainterPath(point(ts[0], values[0, c]))
            for t, v in zip(ts[1:], values[1:, c]):
                path.lineTo(point(t, v))
            p.setPen(QPen(QColor(self.COLORS[c % len(self.COLORS)]), 1.5))
            p.drawPath(path)
        p.setPen(QPen(QColor("#808080"), 1, Qt.DashLine))
        for t in keys:
            p.drawLine(point(t, low), point(t, high))
        now = self.view.t if self.ref.kind == "wind" else track_key_time(self.document.design, self.view.t)
        p.setPen(playhead_pen(span[0] <= now <= span[1]))
        now = min(max(now, span[0]), span[1])
        p.drawLine(point(now, low), point(now, high))
        p.setPen(self.palette().text().color())
        p.drawText(QPointF(4, 12), f"{high:.4g}")
        p.drawText(QPointF(4, self.height() - 4), f"{low:.4g}")
        p.drawText(QPointF(4, self.height() / 2 + 4), self.label)
        p.end()

    @property
    def label(self) -> str:
        if self.ref is None:
            return ""
        if self.ref.kind == "wind":
            return "wind x y z"
        return track_label(self.document.design, self.document.design.animation.tracks[self.ref.track].target)


class TimelinePanel(QWidget):
    """Transport, time, loop, duration, speed, auto-key; the key strip and the curve view."""

    def __init__(self, document, view, viewport=None, parent=None):
        super().__init__(parent)
        self.document, self.view = document, view
        self.player = Player(document, view, viewport, self)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        bar = QHBoxLayout()
        self.play_button = self._button(QStyle.SP_MediaPlay, "Play / pause (Space)", self.player.toggle)
        self.stop_button = self._button(QStyle.SP_MediaStop, "Stop: back to 0 s (Home)", self.player.stop)
        self.previous_key_button = self._button(QStyle.SP_MediaSkipBackward, "Previous key (Alt+Left): of the "
                                                "selected key's track, or of every track", lambda: self.jump_to_key(-1))
        self.next_key_button = self._button(QStyle.SP_MediaSkipForward, "Next key (Alt+Right): of the selected "
                                            "key's track, or of every track", lambda: self.jump_to_key(1))
        for button in (self.play_button, self.stop_button, self.previous_key_button, self.next_key_button):
            bar.addWidget(button)
        self.time = _seconds_spin(-MAX_TIME, 3, view.set_time)
        _tip(self.time, "The time the viewport shows the fog at (seconds; Home and End jump to the ends with the "
                        "focus outside a box: in this one they move the text cursor)")
        bar.addWidget(QLabel("time"))
        bar.addWidget(self.time)
        # the bar's spare width, between the transport and the animation's settings: the note coming and
        # going moves nothing, and keeps no more room from the window than "tracks at…" (143 px were kept)
        self.track_time = NoteLabel("Past a loop's end the time runs on (the wind keeps blowing): the tracks "
                                    "read it modulo the duration, where the playhead stands over them",
                                    least="tracks at…")
        bar.addWidget(self.track_time, 1)
        self.loop = QCheckBox("loop")
        _tip(self.loop, "The animation's loop (saved): the tracks wrap at the duration, the wind keeps blowing "
                        "(playing runs on)")
        self.loop.toggled.connect(self._on_loop)
        bar.addWidget(self.loop)
        self.duration = _seconds_spin(MIN_DURATION, 2, self._on_duration)
        _tip(self.duration, "The animation's duration (seconds, saved): where the tracks loop or playing stops")
        bar.addWidget(QLabel("duration"))
        bar.addWidget(self.duration)
        self.speed = QComboBox()
        for s in SPEEDS:
            self.speed.addItem(f"{s:g}x", s)
        self.speed.setCurrentIndex(SPEEDS.index(1.0))
        _tip(self.speed, "Playback speed: seconds of animation per second of wall clock (not saved)")
        self.speed.currentIndexChanged.connect(lambda _i: self.player.set_speed(self.speed.currentData()))
        bar.addWidget(QLabel("speed"))
        bar.addWidget(self.speed)
        self.auto_key = QCheckBox("auto-key")
        _tip(self.auto_key, "Editing a keyed value at a time without a key adds one (off: asks)")
        self.auto_key.setChecked(True)
        bar.addWidget(self.auto_key)
        layout.addLayout(bar)
        self.strip = KeyStrip(document, view)
        self.curve = CurveView(document, view, self.strip)
        self.strip.key_selected.connect(self.curve.show_key)
        self.strip.span_changed.connect(self.curve.update)
        self.strip_area = QScrollArea()        # many tracks scroll: the strip's rows no longer grow the
        self.strip_area.setWidget(self.strip)  # window past the screen (17 tracks: 850 px high at 768)
        self.strip_area.setWidgetResizable(True)
        self.strip_area.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.strip_area.setFrameShape(QFrame.NoFrame)
        self.strip_area.setFocusPolicy(Qt.NoFocus)   # no tab stop that shows nothing (the strip: a click)
        self.strip_area.setMinimumHeight(RULER + SCROLL_ROWS * ROW + 4)
        layout.addWidget(self.strip_area, 1)
        layout.addWidget(self.curve)
        self._new_row = None      # a row just added, scrolled to once the strip is laid out down to it
        self.strip.row_added.connect(self.show_row)
        self.strip_area.verticalScrollBar().rangeChanged.connect(lambda _low, _high: self.show_row(self._new_row))
        self.player.playing_changed.connect(self._on_playing)
        view.time_changed.connect(self._on_time)
        document.fields_changed.connect(lambda names: "animation" in names and self._on_design_change(document.design))
        self._on_design_change(document.design)

    def show_row(self, row) -> None:
        """Scroll the strip's rows the least that shows row ``row`` (0: the wind's) whole under the ruler
        (its top where the rows are fewer than a row high); None: nothing. A row the strip is not yet laid
        out down to (a field keyed for the first time: the layout comes later) is scrolled to when it is."""
        self._new_row = row
        top = RULER + (row or 0) * ROW                   # the row's top in the strip (px)
        if row is None or self.strip.height() < top + ROW:
            return
        self._new_row = None
        bar = self.strip_area.verticalScrollBar()        # its value: the strip's y at the viewport's top
        bar.setValue(min(max(bar.value(), top + ROW - self.strip_area.viewport().height()), top - RULER))

    def _button(self, icon, tip, slot) -> QToolButton:
        button = QToolButton()
        button.setIcon(self.style().standardIcon(icon))
        _tip(button, tip)
        button.setFocusPolicy(Qt.NoFocus)
        button.clicked.connect(slot)
        return button

    def jump_to_key(self, step: int) -> bool:
        """Go to the key before (``step`` -1) or after (+1) the current time
        (:func:`~fogcore.keyframes.adjacent_key_time`): of the selected key's track, the selection
        moving onto the key gone to, or of every track and the wind when no key is selected. False
        (the time left alone) when there is no key that way."""
        design, selected = self.document.design, self.strip.selected
        target = None if selected is None else key_identity(design, selected).target
        t = adjacent_key_time(design, self.view.t, step, target)
        if t is None:
            return False
        self.view.set_time(t)
        if target == "wind":
            self.strip.select(wind_key_at(design, t))
        elif target is not None:        # the key at t itself (a loop's end), else where the tracks read t
            self.strip.select(key_at(design, target, t) or key_at(design, target, track_key_time(design, t)))
        return True

    def step_frame(self, step: int) -> None:
        """Go ``step`` whole frames on (-1: back) at the key strip's rate (:attr:`KeyStrip.fps`, the one
        Make loop or Record was last given), as After Effects' Ctrl+Left / Ctrl+Right and Blender's arrows
        do; played on from while playing, as any time set then."""
        self.view.set_time(frame_step(self.view.t, self.strip.fps, step))

    def _on_playing(self, playing: bool) -> None:
        self.play_button.setIcon(self.style().standardIcon(QStyle.SP_MediaPause if playing else QStyle.SP_MediaPlay))

    def _on_time(self, t: float) -> None:
        set_spin(self.time, t)       # (not while a time is typed in it: Enter plays on from that)
        tracks_at = track_key_time(self.document.design, t)
        self.track_time.show_note("" if tracks_at == t else _tracks_at(tracks_at))

    def _on_design_change(self, design) -> None:
        self._on_time(self.view.t)            # a loop turned on or off, a new duration: the tracks' time
        for widget, value in ((self.loop, design.animation is not None and design.animation.loop),
                              (self.duration, duration_of(design))):
            widget.blockSignals(True)
            widget.setChecked(value) if widget is self.loop else widget.setValue(value)
            widget.blockSignals(False)

    def _on_loop(self, on: bool) -> None:
        self.document.apply(with_animation(self.document.design, loop=bool(on)), f"Loop {'on' if on else 'off'}")

    def _on_duration(self, seconds: float) -> None:
        if seconds != duration_of(self.document.design):
            self.document.apply(with_animation(self.document.design, duration=float(seconds)),
                                f"Duration {seconds:g} s")


class NoteLabel(QLabel):
    """A one-line note that asks its layout for no more than the width of ``least`` and takes what it is
    given (its text coming and going moves nothing beside it); a note wider than that is drawn cut at its
    end ("tracks at 4999…"), whole in its tooltip, above what the note means (``about``). Never narrower
    than ``least``: at the narrowest the note says there is one, rather than vanishing."""

    def __init__(self, about: str, least: str):
        super().__init__()
        self.about = about
        self.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Preferred)
        self.setMinimumWidth(self.fontMetrics().horizontalAdvance(least) + 2)
        self.setStatusTip(about)
        self.show_note("")

    def show_note(self, text: str) -> None:
        self.setText(text)
        self.setToolTip(f"{text}\n\n{self.about}" if text else self.about)

    def shown_text(self) -> str:
        """The note as drawn: whole, or cut at its end to the label's width."""
        return self.fontMetrics().elidedText(self.text(), Qt.ElideRight, self.contentsRect().width())

    def paintEvent(self, event):  # noqa: N802
        p = QPainter(self)
        p.setPen(self.palette().windowText().color())
        p.drawText(self.contentsRect(), Qt.AlignLeft | Qt.AlignVCenter, self.shown_text())
        p.end()


def _tip(widget: QWidget, text: str) -> None:
    """``text`` as ``widget``'s tooltip and its status tip: the status line says it on hover, the
    tooltip after a pause."""
    widget.setToolTip(text)
    widget.setStatusTip(text)


def _tracks_at(t: float) -> str:
    """The note beside the time box past a loop's end: where the tracks read the time (s)."""
    return f"tracks at {t:.3f} s"


def _seconds_spin(low: float, decimals: int, slot) -> NumberBox:
    """A box of seconds from ``low`` up to the format's bound on times (a key or duration beyond it
    would make a design the loader refuses, and the save fail)."""
    spin = NumberBox()
    spin.setRange(low, MAX_TIME)
    spin.setDecimals(decimals)
    spin.setSuffix(" s")
    spin.setKeyboardTracking(False)
    spin.valueChanged.connect(slot)
    return spin


ON_FRAME = 1e-6
"""How near (in frames) a time must be to a whole frame to be on it (for stepping and the readout)."""
WIDEST_FRAME = "frame 999999.9"
"""The frame readout's widest text: it fits the strip's corner (LABEL_WIDTH) at any rate and time."""


def _frame_at(t: float, fps: float) -> tuple[float, int | None]:
    """``(t * fps, the whole frame t is on within ON_FRAME, or None between frames)``; ``t`` in s."""
    frame = t * fps
    near = round(frame)
    return frame, (near if abs(frame - near) <= ON_FRAME else None)


def frame_text(t: float, fps: float) -> str:
    """The strip's frame readout: ``frame 287`` on a whole frame at ``fps`` (within :data:`ON_FRAME`),
    else the frame the time ``t`` (s) is in with its tenths, floored (``frame 286.9`` at 286.96): never
    the frame it has not reached (rounded, 286.96 read "287.0" while Ctrl+Left went to 286): the whole part
    is where Ctrl+Left goes, the next frame where Ctrl+Right goes, and ``frame 286.0`` (just past it) is
    told from ``frame 286`` (on it). Never wider than :data:`WIDEST_FRAME`: a frame of a million or more
    (11.5 hours at 24 fps, 69 minutes at 240), or before -99999.9, in two digits (``frame 2.4e+06``)."""
    frame, whole = _frame_at(t, fps)
    text = f"frame {whole}" if whole is not None else f"frame {np.floor(frame * 10) / 10:.1f}"
    return text if -99999.9 <= frame < 1e6 else f"frame {frame:.2g}"


def frame_step(t: float, fps: float, step: int) -> float:
    """The time (s) ``step`` frames at ``fps`` from ``t``: from a whole frame to the frame ``step`` on, from
    between frames (a time scrubbed or typed) to the whole frame on that side first, so frames counted
    from 0 s are what a recording at ``fps`` shows. Never below 0 s (unless ``t`` is), nor past the
    format's times."""
    frame, near = _frame_at(t, fps)
    if near is None:                      # between frames: the whole one that way is the first step
        near = np.floor(frame) if step > 0 else np.ceil(frame)
    low = 0.0 if t >= 0.0 else -MAX_TIME
    return float(min(max((near + step) / fps, low), MAX_TIME))


def playhead_pen(within: bool) -> QPen:
    """The playhead's pen: solid red at its time; dashed at the strip's edge when the time is beyond it
    (solid there, zoomed in to 7 to 12 s, it read as 7 s while the time was -3 s)."""
    return QPen(QColor("#e03030"), 2, Qt.SolidLine if within else Qt.DashLine)


def sample_times(span: tuple[float, float], key_times) -> np.ndarray:
    """The times (s) the curve view reads a track at: 161 across ``span``, and each key time in it
    with one a millionth of the span before: a step track jumps there and a linear one turns (the
    161 alone drew a step as a slope and cut a turn's corner)."""
    start, end = span
    at = np.array([t for t in key_times if start < t <= end], dtype=float)
    return np.unique(np.concatenate([np.linspace(start, end, 161), at, at - (end - start) * 1e-6]))


def _nice_step(span: float) -> float:
    """1, 2 or 5 times a power of ten, at least ``span``."""
    power = 10.0 ** np.floor(np.log10(max(span, 1e-9)))
    return float(next(m * power for m in (1, 2, 5, 10) if m * power >= span))
