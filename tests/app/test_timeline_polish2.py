"""The timeline after a second animator's QA pass: panning the zoomed key strip (the middle drag,
Shift+wheel, a horizontal wheel), the frame readout, Record's first estimate of the time left, the cancel
line, and a deleted key selected again when its Delete is undone."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent, QWheelEvent
from PySide6.QtWidgets import QApplication

from fogcore.keyframes import KeyRef, all_keys
from test_time_editor import _Clock, fig10_window  # noqa: F401 (the player's clock; fig10 over the bridge, drawn)

FIG10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"
RIVER_MIST = KeyRef("track", 1, 1)
"""fig10's river mist weight, its key at 10 s."""


@pytest.fixture
def fig10(window):
    window.open_design(FIG10)
    window.show()
    window.timeline.strip.resize(900, window.timeline.strip.minimumHeight())
    return window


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
