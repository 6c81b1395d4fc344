"""Time in the editor, polished after a QA pass of the timeline: dragged keys on whole frames, the wind
dial's axes, the loop note's room, the strip's and Make loop's names for tracks, Morph saying what it
replaced."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt

from fogcore.keyframes import KeyRef, all_keys

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"


def _drag_key(qtbot, strip, ref, dx, modifier=Qt.NoModifier) -> float:
    """Drag ``ref``'s diamond ``dx`` px along the strip (``modifier`` held); the strip's time under the
    release point (s). The moves are sent as the window system sends them, with the keys held (QTest's
    carry none)."""
    from PySide6.QtCore import QEvent, QPointF
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    a = strip.key_position(ref).toPoint()
    qtbot.mousePress(strip, Qt.LeftButton, modifier, pos=a)
    for step in (dx // 2, dx):
        at = QPointF(a + QPoint(step, 0))
        QApplication.sendEvent(strip, QMouseEvent(QEvent.MouseMove, at, strip.mapToGlobal(at), Qt.NoButton,
                                                  Qt.LeftButton, modifier))
    qtbot.mouseRelease(strip, Qt.LeftButton, modifier, pos=a + QPoint(dx, 0))
    return strip.t_of(a.x() + dx)


@pytest.mark.parametrize("fps", [24, 29.97])
def test_a_key_dragged_on_the_strip_lands_on_a_whole_frame_of_the_last_recording_rate(qtbot, window, fps):
    """A dragged key landed at any time (11.9608 s), between the frames a recording shows. It lands on
    the nearest whole frame at the rate Make loop or Record was last given (24 fps until then), as
    After Effects and Blender snap keys to frames; Shift drags it anywhere; the status line says so."""
    window.open_design(FIG10)
    window.show()
    strip, document = window.timeline.strip, window.document
    strip.resize(900, strip.minimumHeight())
    if fps != 24:
        window.animation.fps = fps                              # as the Record dialog leaves it
    ref = KeyRef("track", 1, 1)                                 # the river mist's weight, its key at 10 s
    there = _drag_key(qtbot, strip, ref, 37)
    moved = dict(all_keys(document.design))[ref]
    assert moved * fps == pytest.approx(round(there * fps), abs=1e-9) and abs(moved - there) <= 0.5 / fps
    assert moved != pytest.approx(there, abs=1e-6)              # (37 px is no whole frame)
    assert f"at {fps:g} fps" in window.statusBar().currentMessage()
    assert f"{fps:g} fps" in strip.statusTip() and "Shift" in strip.statusTip()
    document.undo_stack.undo()
    there = _drag_key(qtbot, strip, ref, 37, Qt.ShiftModifier)
    assert dict(all_keys(document.design))[ref] == pytest.approx(there)         # Shift: where it is dropped
    assert "Shift: anywhere" in window.statusBar().currentMessage()


def _handle_direction(dial, value: float) -> float:
    """The screen angle (degrees, atan2 of down and right from the dial's centre) of the dial's handle at
    ``value``, found in what Qt's style draws: the pixels that differ from the dial at each of the
    three other quarter turns are its handle's."""
    import numpy as np

    def image(v):
        dial.setValue(int(v) % 360)
        grabbed = dial.grab().toImage()
        return np.array([[grabbed.pixel(x, y) for x in range(grabbed.width())] for y in range(grabbed.height())])

    here = image(value)
    others = [image(value + turn) for turn in (90, 180, 270)]
    ys, xs = np.nonzero(np.logical_and.reduce([here != other for other in others]))
    dpr = dial.grab().devicePixelRatio()
    centre = dial.width() / 2 * dpr, dial.height() / 2 * dpr
    return float(np.degrees(np.arctan2(ys.mean() - centre[1], xs.mean() - centre[0])))


def test_the_wind_dial_labels_its_axes_where_it_points_at_their_headings(qtbot, window):
    """The dial drew 0 degrees at its bottom and said nowhere (but its tooltip) that 0 is +x and 90 is +z:
    a heading did not read from it. '+x' and '+z' stand outside its face, each where its handle points
    at that heading (found in what the style draws), inside the widget."""
    import math

    from app.wind_panel import AXES

    dial = window.wind_panel.dial
    window.show()
    labels = dict(dial.axis_labels())
    assert set(labels) == {"+x", "+z"}
    for text, heading in AXES:
        rect = labels[text]
        assert dial.rect().contains(rect.toAlignedRect())
        centre = rect.center()
        label_angle = math.degrees(math.atan2(centre.y() - dial.height() / 2, centre.x() - dial.width() / 2))
        assert abs((label_angle - _handle_direction(dial, heading) + 180) % 360 - 180) < 10, text
        assert math.hypot(centre.x() - dial.width() / 2, centre.y() - dial.height() / 2) > 48   # off the face


def test_the_tracks_at_note_beside_the_time_box_moves_nothing_when_it_appears(qtbot, window):
    """Past a loop's end the note 'tracks at 5.000 s' appeared beside the time box and pushed the loop
    box, the duration and the speed sideways (under the mouse). Its room is kept: they stay where they
    are, and the note is shown whole, its longest (a 5e4 s loop at 1e5 s) too."""
    from app.timeline import with_animation

    window.open_design(FIG10)                                   # a 20 s loop
    window.show()
    qtbot.waitExposed(window)
    panel, view, document = window.timeline, window.view, window.document
    bar = (panel.loop, panel.duration, panel.speed, panel.auto_key)

    def places():
        return [w.mapTo(panel, w.rect().topLeft()).x() for w in bar]

    view.set_time(5.0)
    assert panel.track_time.text() == ""
    before = places()
    for duration, t, note in ((20.0, 25.0, "tracks at 5.000 s"), (5e4, 99999.999, "tracks at 49999.999 s")):
        document.apply(with_animation(document.design, duration=duration), "duration")
        view.set_time(t)
        qtbot.wait(10)
        label = panel.track_time
        assert label.text() == note and label.isVisible()
        assert label.fontMetrics().horizontalAdvance(note) <= label.contentsRect().width()    # whole
        assert places() == before


def test_the_strip_names_fog_settings_tracks_as_their_panel_does_and_make_loop_as_the_strip(
        qtbot, window, monkeypatch):
    """The Fog settings' rows in the strip read 'fog_color', 'sky_distance' (the file's names), and
    Make loop's lines 'track /terms/4/control: ...'. The strip says the panel's words ('sky distance',
    the row's label; 'fog colour', its group's and the row's), and Make loop the strip's row labels."""
    from PySide6.QtWidgets import QComboBox, QDialog, QGroupBox, QLabel

    panel, strip = window.global_panel, window.timeline.strip
    panel.has_sky.setChecked(True)
    panel.ins_group.setChecked(True)
    fields = {"/fog_color": panel.fog_color_row, "/sky_distance": panel.sky_distance,
              "/max_opacity": panel.max_opacity, "/inscattering/strength": panel.ins_strength}
    for target in fields:
        window.key_buttons.toggle(target)
    rows = strip.rows()[1:]
    assert rows == ["fog colour", "sky distance", "max opacity", "in-scattering strength"]
    for (target, widget), row in zip(fields.items(), rows):
        group = widget.parentWidget()
        while not isinstance(group, QGroupBox):
            group = group.parentWidget()
        said = group.layout().labelForField(widget).text().lower()            # the panel's row: 'Sky distance'
        assert row in (said, f"{group.title().split()[0].lower()} {said}"), target   # or 'Fog' 'Colour'
    panel.sky_distance.spin.setValue(333.0)
    assert window.document.undo_stack.undoText() == "Change sky distance"

    window.open_design(FIG10)                                    # by duration two tracks jump
    shown = []

    def run(dialog):
        dialog.findChild(QComboBox).setCurrentText("duration")
        shown.extend(label.text() for label in dialog.findChildren(QLabel) if label.wordWrap())
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.loop_dialog()
    text = "\n".join(shown)
    assert "/terms/" not in text
    for row in window.timeline.strip.rows()[1:]:                 # rolling wall control, river mist weight
        assert f"\n{row}: its value at " in text


def test_morph_says_which_tracks_it_replaced(window, tmp_path):
    """Morph to... replaced a track already on a field it animates (figure 10's river mist weight, its
    keys at 0, 10 and 20 s) without a word. The status line names each replaced track as the strip
    does; tracks it leaves alone (the rolling wall control) it does not name."""
    import json

    import fogcore

    window.open_design(FIG10)
    raw = json.loads(FIG10.read_text(encoding="utf-8"))
    raw["terms"][5]["weight"] = 0.05                          # the river mist: keyed in figure 10
    raw["fog_color"] = [0.9, 0.8, 0.7]                        # not keyed
    other = tmp_path / "warmer.json"
    other.write_text(json.dumps(raw), encoding="utf-8")
    before = window.document.design
    window.animation.morph_to(other, 2.0, 12.0)
    tracks = {track.target: track for track in window.document.design.animation.tracks}
    assert [k.t for k in tracks["/terms/5/weight"].keys] == [2.0, 12.0]          # the old keys went
    assert tracks["/terms/4/control"] == before.animation.tracks[0]             # kept
    assert window.statusBar().currentMessage() == (
        "Morph to warmer.json from 2 s to 12 s: 2 tracks; replaced 1 track: river mist weight "
        "(Undo brings it back)")
    window.document.undo_stack.undo()
    assert fogcore.dumps(window.document.design) == fogcore.dumps(before)
    raw["terms"][5]["weight"] = before.terms[5].weight                          # nothing keyed changes
    other.write_text(json.dumps(raw), encoding="utf-8")
    window.animation.morph_to(other, 2.0, 12.0)
    assert window.statusBar().currentMessage() == "Morph to warmer.json from 2 s to 12 s: 1 track"
