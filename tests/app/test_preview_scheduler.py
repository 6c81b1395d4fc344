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


def test_a_full_frame_is_slow_after_a_slow_full_frame_only(qtbot):
    """A full frame over SLOW_FULL_MS froze the editor without a word: the next full frame asked for
    is announced (a preview's refinement, a typed value, a time jumped to), but not one of the stream
    live input makes (playing with previews off). Previews leave the full frame's time alone; a fast
    full frame ends it."""
    from app.preview_scheduler import SLOW_FULL_MS

    scheduler = PreviewScheduler()
    scheduler.frame_done("full", SLOW_FULL_MS + 50)
    assert scheduler.full_is_slow()                # a typed value: another full frame, as slow
    scheduler.frame_done("preview", 8.0)
    assert scheduler.full_is_slow()
    scheduler.note_input()
    assert not scheduler.full_is_slow()            # live input: frames of a stream, not announced
    scheduler.end_input()
    scheduler.frame_done("full", SLOW_FULL_MS - 50)
    scheduler.frame_done("preview", 8.0)
    assert not scheduler.full_is_slow()
