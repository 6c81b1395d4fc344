"""The key strip's ruler as a fixed header, from an animator's QA pass: at a 1280 x 720 window the strip
shows the ruler and three rows, and scrolling down to a fourth row scrolled the ruler (its ticks, the
playhead's head, the frame readout) away with the rows, so it could neither be clicked to scrub nor read.
It stays above the rows as they scroll under it, and a new row is scrolled into view."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QGuiApplication

from fogcore.keyframes import KeyRef, set_key
from app.timeline import ROW, RULER

FIG10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"
MORE = ("/terms/0/weight", "/terms/1/weight", "/terms/2/weight", "/terms/3/weight")
"""Fields fig10 does not animate: keyed, its two tracks become six, seven rows with the wind's."""


@pytest.fixture
def six_tracks(qtbot, window, show_active):
    """fig10 at the first-run 1280 x 720 with six tracks, laid out: the rows scroll."""
    window.open_design(FIG10)
    show_active(window, (1280, 720))
    design = window.document.design
    for target in MORE:
        design = set_key(design, target, 5.0, 0.01)
    window.document.apply(design, "four more tracks")
    strip, bar = window.timeline.strip, window.timeline.strip_area.verticalScrollBar()
    qtbot.waitUntil(lambda: len(strip.rows()) == 7 and strip.height() >= strip.minimumHeight() and bar.maximum() > 0)
    return window


def _screen(window):
    """What the screen shows of the strip's scroll area (its viewport): not the strip drawn again (a grab),
    but what scrolling left there (Qt moves the pixels drawn before, and draws only what they uncover)."""
    viewport = window.timeline.strip_area.viewport()
    corner = viewport.mapToGlobal(QPoint(0, 0))
    return QGuiApplication.primaryScreen().grabWindow(0, corner.x(), corner.y(), viewport.width(),
                                                      viewport.height()).toImage()


def _red_columns(image, top: int, bottom: int) -> set[int]:
    """The x (device px) of the columns that are the playhead's red somewhere from ``top`` to ``bottom`` (px)."""
    dpr = image.devicePixelRatio()
    return {x for x in range(image.width()) for y in range(round(top * dpr), round(bottom * dpr))
            if (c := image.pixelColor(x, y)).red() > 180 and c.green() < 110 and c.blue() < 110}


def test_the_ruler_stays_above_the_scrolled_rows_and_a_click_on_it_scrubs(qtbot, six_tracks):
    """Scrolled to the last row, the ruler is where it was on screen, drawn the same, and a click on it goes
    to the time under the cursor, the selected key kept (a click on the rows would have deselected it)."""
    window, view = six_tracks, six_tracks.view
    strip, area = window.timeline.strip, window.timeline.strip_area
    viewport, bar = area.viewport(), area.verticalScrollBar()
    view.set_time(2.0)
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())   # 10 s
    assert strip.selected == KeyRef("track", 1, 1) and view.t == 2.0
    ruler = lambda: _screen(window).copy(0, 0, viewport.width(), RULER)
    qtbot.wait(100)                                                  # (drawn)
    shown, rows = ruler(), _screen(window).copy(0, RULER, viewport.width(), viewport.height() - RULER)
    bar.setValue(bar.maximum())
    qtbot.waitUntil(lambda: strip.y() == -bar.maximum())
    qtbot.wait(100)                                                  # (drawn)
    assert bar.maximum() >= ROW                                     # (a row's worth scrolled at least)
    assert _screen(window).copy(0, RULER, viewport.width(), viewport.height() - RULER) != rows   # the rows moved
    assert ruler() == shown                                          # the ruler did not
    last = strip.key_position(KeyRef("track", 5, 0))                 # the last row: shown whole, under the ruler
    assert RULER + ROW / 2 <= strip.mapTo(viewport, last.toPoint()).y() <= viewport.height() - ROW / 2
    at = strip.mapFrom(viewport, QPoint(round(strip.x_of(4.0)), RULER // 2))     # on screen: the ruler
    qtbot.mouseClick(strip, Qt.LeftButton, pos=at)
    pixel = strip.t_of(strip.x_of(4.0) + 1) - 4.0                    # a pixel's time (s)
    assert view.t == pytest.approx(4.0, abs=pixel)
    assert strip.selected == KeyRef("track", 1, 1)                   # a ruler click keeps the selection
    assert strip.tip_at(at.x(), at.y()) == ""                       # the ruler's, not a row's under it
    assert strip.tip_at(4, at.y()).startswith(strip.frame_readout())  # its corner: the frame readout's


def test_the_playhead_in_the_ruler_and_in_the_rows_stands_at_one_x_scrolled(qtbot, six_tracks):
    """Scrolled anywhere, the playhead's head in the ruler and its line down the rows are the same pixels
    across, at the time's x."""
    window, view = six_tracks, six_tracks.view
    strip, area = window.timeline.strip, window.timeline.strip_area
    viewport, bar = area.viewport(), area.verticalScrollBar()
    view.set_time(3.3)
    for value in (0, ROW // 2 + 1, bar.maximum()):
        bar.setValue(value)
        qtbot.waitUntil(lambda: strip.y() == -value)
        qtbot.wait(100)
        image = _screen(window)
        head, line = _red_columns(image, 1, RULER - 1), _red_columns(image, RULER + 1, viewport.height() - 1)
        assert head and head == line, (value, head, line)
        dpr = image.devicePixelRatio()
        assert min(head) <= strip.x_of(3.3) * dpr <= max(head) + 1, value


def test_keying_a_new_field_scrolls_its_row_into_view(qtbot, six_tracks):
    """The seventh track's row is added below what the strip shows: the rows scroll to it (whole, under the
    ruler); keying a field already animated scrolls nothing."""
    window = six_tracks
    strip, area = window.timeline.strip, window.timeline.strip_area
    viewport, bar = area.viewport(), area.verticalScrollBar()
    bar.setValue(0)
    window.document.apply(set_key(window.document.design, "/terms/0/weight", 7.0, 0.02), "a key more")
    qtbot.wait(50)
    assert bar.value() == 0                                          # no new row: left where it is
    window.document.apply(set_key(window.document.design, "/terms/1/wind", 5.0, 0.5), "a new track")
    new = strip.key_position(KeyRef("track", 6, 0))
    shown = lambda: RULER <= strip.mapTo(viewport, new.toPoint()).y() - ROW // 2 and \
        strip.mapTo(viewport, new.toPoint()).y() + ROW // 2 <= viewport.height()
    qtbot.waitUntil(shown)
    assert strip.rows()[7].endswith("wind") and bar.value() > 0
