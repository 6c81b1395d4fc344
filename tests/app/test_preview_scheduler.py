"""The preview scheduler's idle rule: IDLE_MS after the last input or the last preview's end."""
import time

from app.preview import IDLE_MS
from app.preview_scheduler import PreviewScheduler


def test_a_preview_slower_than_the_idle_time_does_not_refine_mid_drag(qtbot):
    scheduler = PreviewScheduler()
    idles = []
    scheduler.idle.connect(lambda: idles.append(time.monotonic()))
    scheduler.note_input()
    time.sleep(1.5 * IDLE_MS / 1000)           # a slow preview frame: no events run meanwhile
    scheduler.frame_done("preview", 1.5 * IDLE_MS)
    qtbot.wait(IDLE_MS // 3)                    # the drag's next input would come now
    assert idles == [] and scheduler.live
    qtbot.waitUntil(lambda: bool(idles), timeout=10 * IDLE_MS)
    assert not scheduler.live


def test_release_refines_at_once(qtbot):
    scheduler = PreviewScheduler()
    idles = []
    scheduler.idle.connect(lambda: idles.append(1))
    scheduler.note_input()
    scheduler.end_input()
    assert idles == [1] and not scheduler.live
