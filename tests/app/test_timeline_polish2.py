"""The timeline after a second animator's QA pass: panning the zoomed key strip (the middle drag,
Shift+wheel, a horizontal wheel), the frame readout, Record's first estimate of the time left, the cancel
line, and a deleted key selected again when its Delete is undone."""
from __future__ import annotations


import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent, QWheelEvent
from PySide6.QtWidgets import QApplication

from fogcore.keyframes import KeyRef, all_keys
from test_time_editor import _Clock, fig10_window  # noqa: F401 (the player's clock; fig10 over the bridge, drawn)
from test_timeline_qa2 import FIG10, fig10  # noqa: F401 (fig10 over the countryside, its strip 900 px wide)

RIVER_MIST = KeyRef("track", 1, 1)
"""fig10's river mist weight, its key at 10 s."""


def _wheel(strip, x, angle, pixels=QPoint(0, 0), modifiers=Qt.NoModifier):
    at = QPointF(x, 30)
    QApplication.sendEvent(strip, QWheelEvent(at, QPointF(strip.mapToGlobal(at)), pixels, angle, Qt.NoButton,
                                              modifiers, Qt.NoScrollPhase, False))


def _middle(strip, kind, x, buttons):
    at = QPointF(x, 30)
    button = Qt.NoButton if kind == QEvent.MouseMove else Qt.MiddleButton
    QApplication.sendEvent(strip, QMouseEvent(kind, at, strip.mapToGlobal(at), button, buttons, Qt.NoModifier))


def test_the_zoomed_strip_pans_with_the_middle_drag_shift_wheel_and_a_sideways_wheel(fig10):
    """Zoomed in, the strip could not be panned: only zoomed out and in again at the cursor. The middle
    drag pans it (the time under the press stays under the cursor), Shift+wheel and a horizontal wheel a
    tenth of the span a notch (up or left: earlier), a touchpad's sideways swipe by its pixels, the curve
    view with it; the plain wheel and Ctrl+wheel zoom as before. The time, the keys and the undo stack
    are left alone."""
    strip, curve, view, document = fig10.timeline.strip, fig10.timeline.curve, fig10.view, fig10.document
    view.set_time(7.0)
    keys = all_keys(document.design)
    full = strip.span
    assert full == (0.0, 20.0)
    _wheel(strip, strip.x_of(5.0), QPoint(0, 120 * 5))              # zoom in about 5 s: 0.8^5 = 0.328 of it
    start, end = strip.span
    width = end - start
    assert width == pytest.approx(20 * 0.8 ** 5) and start > 0.0
    _wheel(strip, 300, QPoint(0, -120), modifiers=Qt.ShiftModifier)           # a notch down: later
    assert strip.span == pytest.approx((start + 0.1 * width, end + 0.1 * width))
    assert curve.span() == strip.span                                          # the curve view with it
    _wheel(strip, 300, QPoint(240, 0))                                         # two notches left: earlier
    assert strip.span == pytest.approx((start - 0.1 * width, end - 0.1 * width))
    _wheel(strip, 300, QPoint(-30, 0), pixels=QPoint(-45, 0))                 # a swipe: 45 px later
    seconds_per_px = width / (strip.width() - 120 - 16)
    assert strip.span[0] == pytest.approx(start - 0.1 * width + 45 * seconds_per_px)

    before = strip.span
    under = strip.t_of(500)
    _middle(strip, QEvent.MouseButtonPress, 500, Qt.MiddleButton)
    for x in (480, 450, 400):
        _middle(strip, QEvent.MouseMove, x, Qt.MiddleButton)
    _middle(strip, QEvent.MouseButtonRelease, 400, Qt.NoButton)
    assert strip.span[1] - strip.span[0] == pytest.approx(width)
    assert strip.t_of(400) == pytest.approx(under) and strip.span[0] > before[0]
    _middle(strip, QEvent.MouseMove, 300, Qt.NoButton)                        # released: no more panning
    assert strip.t_of(400) == pytest.approx(under)

    for _ in range(40):                                                        # as far as the animation goes
        _wheel(strip, 300, QPoint(0, -120), modifiers=Qt.ShiftModifier)
    assert strip.span == pytest.approx((20.0 - width, 20.0))
    _wheel(strip, 300, QPoint(0, -120), modifiers=Qt.ControlModifier)         # Ctrl+wheel zooms out
    assert strip.span[1] - strip.span[0] == pytest.approx(width / 0.8)
    assert view.t == 7.0 and all_keys(document.design) == keys and document.undo_stack.count() == 0
    assert "Shift+wheel or a middle drag pans" in strip.statusTip()

    for _ in range(10):
        _wheel(strip, 300, QPoint(0, -120))                                    # zoomed out: nothing to pan
    _wheel(strip, 300, QPoint(0, 120), modifiers=Qt.ShiftModifier)
    assert strip.span == full


def test_the_strip_shows_the_frame_of_the_time_at_the_key_rate(qtbot, fig10):
    """The time box showed seconds only, where an animator counts frames (287 / 24 = 11.9583 s read
    "11.958 s"). The strip's corner over the row labels says the frame at the rate keys snap to and
    Ctrl+Left / Ctrl+Right step at (24 fps until Make loop or Record gives one), between frames with its
    tenths floored (the frame it is in: Ctrl+Left goes to its whole part), and follows the time while
    playing."""
    from app.timeline import LABEL_WIDTH, WIDEST_FRAME, frame_text
    from fogcore.format_fields import MAX_TIME

    strip, view, panel = fig10.timeline.strip, fig10.view, fig10.timeline
    assert strip.frame_readout() == "frame 0"
    view.set_time(287 / 24)
    assert strip.frame_readout() == "frame 287"
    view.set_time(286.96 / 24)
    assert strip.frame_readout() == "frame 286.9"                    # not 287.0: frame 287 is not reached
    panel.step_frame(-1)                                             # Ctrl+Left
    assert strip.frame_readout() == "frame 286"
    fig10.animation.fps = 10                                         # as Record leaves it
    assert strip.frame_readout() == "frame 119.1"                    # 286 / 24 s = 11.9167 s
    view.set_time(-0.25)
    assert strip.frame_readout() == "frame -2.5"

    corner = lambda: strip.grab().toImage().copy(0, 0, LABEL_WIDTH, 18)
    view.set_time(0.0)
    player = panel.player
    player._clock = clock = _Clock()
    player.play()
    clock.ms = 1234
    player._tick()
    player.pause()
    assert view.t == pytest.approx(1.234) and strip.frame_readout() == "frame 12.3"
    shown = corner()
    view.set_time(0.0)
    assert corner() != shown                                         # drawn again as the time goes

    metrics = strip.fontMetrics()
    assert metrics.horizontalAdvance(WIDEST_FRAME) <= LABEL_WIDTH - 8
    for t in (MAX_TIME, -MAX_TIME, 41666.66, -4166.66, 0.5):
        for fps in (0.001, 24, 240):
            assert metrics.horizontalAdvance(frame_text(t, fps)) <= metrics.horizontalAdvance(WIDEST_FRAME), (t, fps)


def test_records_first_estimate_leaves_out_the_first_frames_setup():
    """Frame 1 took 1.6 s on llvmpipe (the renderer's setup with it), each later one 0.8 s: counting it in,
    frame 1 of 167 said '4 min 26 s left', twice the 2 min 12 s it took. Until two frames are done the
    dialog says 'estimating…'; then the time left is at the rate of the frames after the first."""
    from app.animation_menu import progress_text
    from app.recording_job import TimeLeft

    now = [0.0]
    left = TimeLeft(167, clock=lambda: now[0])
    seen = []
    for frame in range(1, 168):
        now[0] = 1.6 + 0.8 * (frame - 1)
        seen.append(left.after(frame))
    assert seen[0] is None
    assert seen[1] == pytest.approx(0.8 * 165) and seen[99] == pytest.approx(0.8 * 67) and seen[-1] == 0.0
    assert progress_text("bridge.mp4", 1, 167, seen[0]) == "Recording bridge.mp4: frame 1 of 167, estimating…"
    assert progress_text("bridge.mp4", 2, 167, seen[1]) == "Recording bridge.mp4: frame 2 of 167, 2 min 12 s left"
    assert TimeLeft(1, clock=lambda: 5.0).after(1) == 0.0           # one frame: done, nothing to estimate


@pytest.mark.needs_renderer
def test_a_cancelled_recording_says_so_in_a_sentence(qtbot, fig10_window, tmp_path):
    """The line read 'cancelled: ... holds the first 2 of 100 frames', where the editor's other lines
    start with a capital ('Placing cancelled', 'Export cancelled; nothing was written')."""
    fig10 = fig10_window
    job = fig10.animation.record(tmp_path / "long.mp4", 0.0, 100.0, 10, size=(64, 48))
    with qtbot.waitSignal(job.progress, timeout=60000):
        pass
    with qtbot.waitSignal(job.done, timeout=60000) as done:
        job.cancel()
    ok, message = done.args
    frames = int(message.split("holds the first ")[1].split()[0])
    assert ok and message == f"Recording cancelled: {tmp_path / 'long.mp4'} holds the first {frames} of 1000 frames"
    qtbot.waitUntil(lambda: fig10.statusBar().currentMessage() == message)


def test_undoing_a_delete_selects_the_key_again(qtbot, fig10):
    """Undo of a Delete brought the key back unselected, where a selected key stays selected through
    other undos; redo deletes it again (none selected), and undo selects it again."""
    strip, document = fig10.timeline.strip, fig10.document
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(RIVER_MIST).toPoint())
    assert strip.selected == RIVER_MIST
    seen = []
    strip.key_selected.connect(seen.append)
    qtbot.keyClick(strip, Qt.Key_Delete)
    assert strip.selected is None and [k.t for k in document.design.animation.tracks[1].keys] == [0.0, 20.0]
    document.undo_stack.undo()
    assert strip.selected == RIVER_MIST and fig10.timeline.curve.ref == RIVER_MIST
    document.undo_stack.redo()
    assert strip.selected is None
    document.undo_stack.undo()
    assert strip.selected == RIVER_MIST and seen == [None, RIVER_MIST, None, RIVER_MIST]
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(strip.width() - 20, strip.key_position(RIVER_MIST).toPoint().y() - 16))
    assert strip.selected is None                                    # deselected by a click: an undo of
    fig10.view.set_time(3.0)                                         # something else leaves it so
    fig10.timeline.loop.setChecked(False)
    document.undo_stack.undo()
    assert strip.selected is None
