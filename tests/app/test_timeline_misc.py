"""Two small timeline defects. The curve view under the key strip maps time to x as the strip does: with many
tracks the rows' vertical scroll bar shows, the strip is narrower by it, and the curve view, as wide as the
strip's scroll area, put a key's point that many px right of its diamond at the span's end (each mapped time
over its own width). Record Animation... has a shortcut, and File > Export lists it beside the other exports."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QGuiApplication, QKeySequence, QShortcut
from PySide6.QtWidgets import QDialog

from fogcore.keyframes import KeyRef, set_key
from app.animation_menu import RECORD_KEY
from test_export_shader_dialog import export_menu
from test_timeline_ruler import FIG10, MORE, six_tracks  # noqa: F401 (fig10 at 1280 x 720, six tracks: the rows scroll)

LAST_KEY = KeyRef("track", 1, 2)
"""fig10's river mist weight, its key at 20 s: the span's end, where the two widths differ the most."""


@pytest.fixture
def two_tracks(qtbot, window, show_active):
    """fig10 at 1280 x 720 as it is, two tracks: the rows fit, no scroll bar."""
    window.open_design(FIG10)
    show_active(window, (1280, 720))
    return window


def _grab(widget):
    """What the screen shows of ``widget`` (its global top left, the image)."""
    corner = widget.mapToGlobal(QPoint(0, 0))
    return corner, QGuiApplication.primaryScreen().grabWindow(0, corner.x(), corner.y(), widget.width(),
                                                              widget.height()).toImage()


def _columns(image, is_colour, top: int, bottom: int) -> list[int]:
    """The x (px) of the columns with a pixel ``is_colour`` from ``top`` to ``bottom`` (px)."""
    dpr = image.devicePixelRatio()
    return sorted({round(x / dpr) for x in range(image.width()) for y in range(round(top * dpr), round(bottom * dpr))
                   if is_colour(image.pixelColor(x, y))})


def _runs(columns: list[int]) -> list[list[int]]:
    """``columns`` (sorted px) cut into runs of neighbours: one line drawn each (two columns antialiased)."""
    runs = []
    for x in columns:
        if runs and x - runs[-1][-1] <= 1:
            runs[-1].append(x)
        else:
            runs.append([x])
    return runs


def _orange(c) -> bool:
    """The selected key's diamond (#ff9900)."""
    return c.red() > 220 and 120 < c.green() < 180 and c.blue() < 70


def _grey(c) -> bool:
    """The curve view's key lines (#808080, dashed), not its white base."""
    return max(c.red(), c.green(), c.blue()) - min(c.red(), c.green(), c.blue()) < 10 and 90 < c.red() < 200


def _check_the_key_and_its_point_align(qtbot, window, click=True):
    """Selected (a click on it unless ``click`` is False), the river mist's key at 20 s: its diamond's centre
    in the strip, its point in the curve view (:meth:`CurveView.x_of`) and the curve view's key line drawn
    there are at one x on screen, within 1 px."""
    strip, curve = window.timeline.strip, window.timeline.curve
    if click:
        qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(LAST_KEY).toPoint())
    assert strip.selected == LAST_KEY and curve.ref == LAST_KEY
    at = strip.key_position(LAST_KEY)
    diamond = strip.mapToGlobal(at).x()
    point = curve.mapToGlobal(QPointF(curve.x_of(20.0), curve.height() / 2)).x()
    assert point == pytest.approx(diamond, abs=1.0)
    qtbot.wait(100)                                                   # (drawn)
    corner, image = _grab(strip)
    orange = _columns(image, _orange, round(at.y()) - 4, round(at.y()) + 4)
    assert orange and corner.x() + (orange[0] + orange[-1]) / 2 == pytest.approx(diamond, abs=1.0)
    corner, image = _grab(curve)
    lines = _runs(_columns(image, _grey, 12, curve.height() - 12))
    assert lines                                                      # the key lines, at 0, 10 and 20 s
    last = lines[-1]                                                  # the rightmost: at 20 s
    assert corner.x() + (last[0] + last[-1]) / 2 == pytest.approx(diamond, abs=1.0)


def test_a_key_and_its_point_on_the_curve_stand_at_one_x_with_the_scroll_bar(qtbot, six_tracks):
    """Six tracks: the rows' scroll bar shows, the strip narrower than the curve view by it; the selected key's
    diamond and its key line in the curve view are at the same x on screen."""
    area = six_tracks.timeline.strip_area
    assert area.verticalScrollBar().isVisible()
    assert six_tracks.timeline.curve.width() > six_tracks.timeline.strip.width()
    _check_the_key_and_its_point_align(qtbot, six_tracks)


def test_a_key_and_its_point_on_the_curve_stand_at_one_x_without_it(qtbot, two_tracks):
    """Two tracks: no scroll bar; the same."""
    assert not two_tracks.timeline.strip_area.verticalScrollBar().isVisible()
    _check_the_key_and_its_point_align(qtbot, two_tracks)


def test_the_scroll_bar_coming_redraws_the_curve_at_the_strips_new_width(qtbot, two_tracks):
    """A key selected, then tracks added: the scroll bar comes and narrows only the strip, and the curve view
    is drawn with the strip's new mapping; so it is when the scroll bar comes without a design change (the
    timeline made shorter: here the bar turned on), the curve view neither resized nor edited."""
    strip, area = two_tracks.timeline.strip, two_tracks.timeline.strip_area
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(LAST_KEY).toPoint())
    assert not area.verticalScrollBar().isVisible()
    qtbot.wait(100)
    area.setVerticalScrollBarPolicy(Qt.ScrollBarAlwaysOn)
    qtbot.waitUntil(area.verticalScrollBar().isVisible)
    _check_the_key_and_its_point_align(qtbot, two_tracks, click=False)
    area.setVerticalScrollBarPolicy(Qt.ScrollBarAsNeeded)
    design = two_tracks.document.design
    for target in MORE:
        design = set_key(design, target, 5.0, 0.01)
    two_tracks.document.apply(design, "four more tracks")
    qtbot.waitUntil(area.verticalScrollBar().isVisible)
    _check_the_key_and_its_point_align(qtbot, two_tracks, click=False)


def _menu(window, title):
    return next(a.menu() for a in window.menuBar().actions() if a.text().replace("&", "") == title)


def test_record_animation_has_a_shortcut_of_its_own_in_both_menus(qtbot, two_tracks, monkeypatch):
    """Record... was only in the Animation menu, without a key. Ctrl+Shift+R is its shortcut, no other action's
    or shortcut's of the window; the Animation menu and File > Export list the one action (its key shown beside
    it in both), and the key, with the focus in the viewport or the key strip, opens the Record dialog."""
    window = two_tracks
    record = window.animation.record_action
    assert record.shortcut() == QKeySequence("Ctrl+Shift+R") == QKeySequence(RECORD_KEY)
    keys = [(key, action) for action in window.findChildren(QAction) for key in action.shortcuts()]
    keys += [(shortcut.key(), shortcut) for shortcut in window.findChildren(QShortcut)]
    assert len(keys) > 20                                             # (the window's, every menu's)
    assert [owner for key, owner in keys if key == record.shortcut()] == [record]
    assert record in _menu(window, "Animation").actions() and record in export_menu(window).actions()
    assert record.text().replace("&", "") == "Record Animation..."
    assert "`Ctrl+Shift+R`" in (Path(__file__).resolve().parents[2] / "app" / "CONTROLS.md").read_text()
    shown = []
    monkeypatch.setattr(QDialog, "exec", lambda dialog: shown.append(dialog.windowTitle()) or QDialog.Rejected)
    for focus in (window.viewport, window.timeline.strip):
        focus.setFocus()
        qtbot.waitUntil(focus.hasFocus)
        qtbot.keyClick(focus, Qt.Key_R, Qt.ControlModifier | Qt.ShiftModifier)
    export_menu(window).actions()[-1].trigger()                       # File > Export's last item: the same
    assert shown == ["Record"] * 3
