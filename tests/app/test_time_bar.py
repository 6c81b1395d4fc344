"""The timeline's bar and key drags after a QA pass: the 'tracks at' note takes no room of its own, the
timeline's status tips reach the status bar when it floats, and an off-frame key stays put until it is
dragged (then snaps as any key does)."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QEnterEvent, QMouseEvent
from PySide6.QtWidgets import QApplication, QDockWidget

import fogcore
from fogcore.keyframes import KeyRef, all_keys, move_key

FIG10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"
RIVER_MIST = KeyRef("track", 1, 1)
"""fig10's river mist weight, its key at 10 s."""


def _drag(qtbot, strip, ref, offset, moves, modifier=Qt.NoModifier) -> QPoint:
    """Press ``offset`` px right of ``ref``'s diamond, move by each of ``moves`` px from there (the keys
    held, as the window system sends them: QTest's moves carry none), release at the last; the press."""
    a = strip.key_position(ref).toPoint() + QPoint(offset, 0)
    qtbot.mousePress(strip, Qt.LeftButton, modifier, pos=a)
    for dx in moves:
        at = QPointF(a + QPoint(dx, 0))
        QApplication.sendEvent(strip, QMouseEvent(QEvent.MouseMove, at, strip.mapToGlobal(at), Qt.NoButton,
                                                  Qt.LeftButton, modifier))
    qtbot.mouseRelease(strip, Qt.LeftButton, modifier, pos=a + QPoint(moves[-1] if moves else 0, 0))
    return a


def test_an_off_frame_key_stays_put_until_dragged_then_moves_by_the_drag(qtbot, window):
    """A key off the frames (10.013 s, from an older editor or a file) jumped to the frame nearest the
    time under the cursor on the first pixel of a press: a click's jitter moved it and left an undo
    step, and a press beside its centre moved it by that much. It stays where it is until the press has
    moved the platform's drag distance; then it moves by the drag, snapped as any key (Shift: free),
    one undo step a drag."""
    design = fogcore.load(FIG10)
    off = 10.013
    window.document.apply(move_key(design, RIVER_MIST, off), "an older editor's key")
    window.document.undo_stack.clear()
    window.show()
    document, strip, stack = window.document, window.timeline.strip, window.document.undo_stack
    strip.resize(900, strip.minimumHeight())
    as_made = document.design
    threshold = QApplication.startDragDistance()
    for offset, moves in ((0, []), (0, [1]), (-4, [threshold - 1, -(threshold - 1), 2])):
        _drag(qtbot, strip, RIVER_MIST, offset, moves)               # a click, jitter: nothing changes
        assert strip.selected == RIVER_MIST
        assert document.design == as_made and stack.count() == 0

    per_px = 1.0 / (strip.x_of(1.0) - strip.x_of(0.0))               # the strip's seconds a pixel, as drawn
    fps = strip.fps
    for drags, (offset, moves, modifier) in enumerate(((-5, [threshold, 20, 37], Qt.NoModifier),
                                                       (4, [-threshold, -30], Qt.ShiftModifier)), start=1):
        t0 = dict(all_keys(document.design))[RIVER_MIST]
        _drag(qtbot, strip, RIVER_MIST, offset, moves, modifier)
        moved, by = dict(all_keys(document.design))[RIVER_MIST], moves[-1] * per_px
        if modifier == Qt.ShiftModifier:
            assert moved == pytest.approx(t0 + by, abs=1e-9)         # free: by the drag exactly
        else:
            assert moved == round((t0 + by) * fps) / fps             # the frame nearest where the drag put it
        assert stack.count() == drags                                # one undo step a drag
    stack.undo()
    stack.undo()
    assert document.design == as_made


def _hover(widget) -> None:
    """The mouse entering ``widget``, as the window system reports it (Qt then sends its status tip)."""
    centre = QPointF(widget.rect().center())
    QApplication.sendEvent(widget, QEnterEvent(centre, centre, QPointF(widget.mapToGlobal(centre))))


@pytest.mark.parametrize("floating", [False, True])
def test_the_timelines_status_tips_reach_the_status_bar_docked_or_floating(qtbot, window, floating):
    """Floated, the timeline is a window of its own, and Qt stops a status tip at the first window up
    its parents: hovering the key strip, or dragging a key (its time and frame), said nothing in the
    main window's status line. Its buttons and boxes said nothing docked too (they had tooltips only)."""
    window.open_design(FIG10)
    window.show()
    dock = window.findChild(QDockWidget, "Timeline")
    dock.setFloating(floating)
    qtbot.waitUntil(lambda: dock.isWindow() == floating)
    panel, bar = window.timeline, window.statusBar()
    for widget in (panel.play_button, panel.stop_button, panel.previous_key_button, panel.next_key_button,
                   panel.time, panel.loop, panel.duration, panel.speed, panel.auto_key, panel.strip):
        bar.clearMessage()
        _hover(widget)
        assert widget.statusTip() and bar.currentMessage() == widget.statusTip(), widget
    strip = panel.strip
    strip.resize(900, strip.minimumHeight())
    _drag(qtbot, strip, RIVER_MIST, 0, [40])
    assert bar.currentMessage().startswith("river mist weight: key at ")


def test_the_tracks_at_note_leaves_its_width_to_the_window_when_there_is_none(qtbot, window, show_active):
    """The note's room (143 px) was kept empty beside the time box for a note shown only past a loop's
    end: at 1280 x 720 the timeline could grow no narrower than it was, so the right column could not be
    widened (the window's minimum width was 1244 px). Now the column takes most of what the note held
    (all but 'tracks at…'), the note still appears whole at the first-run layout without moving anything,
    and where the bar is too narrow for it, it is cut at its end and whole in its tooltip."""
    from app.mainwindow import COLUMN_WIDTH
    from app.timeline import with_animation

    window.open_design(FIG10)                                   # a 20 s loop
    show_active(window, (1280, 720))
    panel, document, view = window.timeline, window.document, window.view
    bar = (panel.loop, panel.duration, panel.speed, panel.auto_key)

    def places():
        return [w.mapTo(panel, w.rect().topLeft()).x() for w in bar]

    before = places()
    longest = "tracks at 49999.999 s"
    document.apply(with_animation(document.design, duration=5e4), "duration")
    view.set_time(99999.999)
    qtbot.wait(10)
    note = panel.track_time
    assert note.text() == longest                                         # whole at the first-run layout
    assert note.fontMetrics().horizontalAdvance(longest) <= note.contentsRect().width()
    assert places() == before                                             # nothing moved

    terms = window.findChild(QDockWidget, "Terms")
    window.resizeDocks([terms], [COLUMN_WIDTH + 300], Qt.Horizontal)      # as wide as the window lets it
    qtbot.waitUntil(lambda: terms.width() >= COLUMN_WIDTH + 75)           # most of the note's room
    shown = note.shown_text()                                             # cut at its end, never gone
    assert shown.endswith("…") and shown.startswith("tracks at") and len(shown) < len(longest)
    assert note.fontMetrics().horizontalAdvance(shown) <= note.contentsRect().width()
    assert longest in note.toolTip()
