"""Time in the editor, from a fresh-eyes QA pass: a keyed field turned off, the Make loop and Record
dialogs' word-wrapped lines."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt

import fogcore
from fogcore.keyframes import track_index

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"
LINE = {"type": "line", "weight": 0.02, "point": [0, 1, 0], "direction": [1, 0, 0], "c": 1.0, "d": 0.05,
        "length": 30.0}


def _turn_on_and_key(window, case) -> str:
    """Turn the field on (or add the term that has it), key it at 0 s with its key button; its pointer."""
    panel, document = window.global_panel, window.document
    if case == "sky":
        panel.has_sky.setChecked(True)
        target = "/sky_distance"
    elif case == "in-scattering":
        panel.ins_group.setChecked(True)
        target = "/inscattering/strength"
    else:
        document.add_term(fogcore.from_dict({**json.loads(fogcore.dumps(document.design)), "terms": [LINE]}).terms[0])
        target = f"/terms/{document.selected}/length"
    window.key_buttons.toggle(target)
    assert track_index(document.design, target) >= 0
    return target


def _turn_off(window, case) -> None:
    if case == "sky":
        window.global_panel.has_sky.setChecked(False)
    elif case == "in-scattering":
        window.global_panel.ins_group.setChecked(False)
    else:
        window.inspector.current_editor().toggles["length"].setChecked(False)


@pytest.mark.parametrize("case", ["sky", "in-scattering", "segment"])
def test_turning_a_keyed_field_off_drops_its_track_and_the_design_saves(window, tmp_path, case):
    """Keyed, then turned off: the sky's key became NaN (the sky stayed on, the save raised), and
    in-scattering's track named nothing (the viewport's paint raised KeyError, the save refused)."""
    document = window.document
    target = _turn_on_and_key(window, case)
    keyed = fogcore.dumps(document.design)
    _turn_off(window, case)
    assert track_index(document.design, target) < 0
    design = document.design
    field = {"sky": lambda: design.sky_distance, "in-scattering": lambda: design.inscattering,
             "segment": lambda: design.terms[document.selected].length}[case]()
    assert field is None                                     # off, as the box says
    document.design.at(1.0)                                  # what the viewport draws from
    path = tmp_path / "off.json"
    assert window._save_to(str(path))
    assert fogcore.dumps(fogcore.load(path)) == fogcore.dumps(document.design)
    document.undo_stack.undo()                               # one step: the field and its keys back
    assert fogcore.dumps(document.design) == keyed


def _cut_lines(dialog) -> list[str]:
    """The word-wrapped labels of a shown dialog given less height than their text takes."""
    from PySide6.QtWidgets import QLabel

    return [label.text() for label in dialog.findChildren(QLabel) if label.wordWrap() and label.isVisible()
            and label.height() < label.heightForWidth(label.width())]


def _shown_and_changed(qtbot, monkeypatch, change, cut):
    """Run the next dialog shown, ``change(dialog)`` made, and keep what :func:`_cut_lines` finds."""
    from PySide6.QtWidgets import QDialog

    def run(dialog):
        with qtbot.waitExposed(dialog):
            dialog.show()
        change(dialog)
        qtbot.wait(50)
        cut.append(_cut_lines(dialog))
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", run)


def test_the_make_loop_verdict_is_shown_whole_when_it_grows(qtbot, window, monkeypatch):
    """Figure 10 by speed is two lines; by duration six (two tracks that jump): the dialog kept the
    height of two, and cut the six off at the top and bottom."""
    from PySide6.QtWidgets import QComboBox

    window.open_design(FIG10)
    cut = []
    _shown_and_changed(qtbot, monkeypatch, lambda d: d.findChild(QComboBox).setCurrentText("duration"), cut)
    window.animation.loop_dialog()
    assert cut == [[]]


def test_the_record_dialog_shows_its_seam_warning_whole_when_it_appears(qtbot, window, monkeypatch):
    from PySide6.QtWidgets import QDoubleSpinBox

    from app.timeline import with_animation

    window.open_scene(SCENES / "countryside.json")
    window.open_design(FIG10)
    window.document.apply(with_animation(window.document.design, loop=True, duration=7.3), "loop 7.3 s")
    window.animation.fps = 10                                         # 73 frames: no warning at first
    cut = []
    _shown_and_changed(qtbot, monkeypatch, lambda d: d.findChild(QDoubleSpinBox, "fps").setValue(24), cut)
    window.animation.record_dialog()
    assert cut == [[]]


def test_morph_from_past_a_loop_starts_where_the_tracks_read_the_time_and_keeps_the_loop(window, tmp_path,
                                                                                       monkeypatch):
    """At 25 s of figure 10's 20 s loop the dialog offered a morph from 25 s to 30 s, which made the
    loop 30 s long (its keys at 0, 10 and 20 s then held still from 20 to 25 s). It starts where a
    key made now goes, 5 s, to the loop's end."""
    from PySide6.QtWidgets import QDialog, QFileDialog

    window.open_design(FIG10)
    raw = json.loads(FIG10.read_text(encoding="utf-8"))
    raw["terms"][0]["weight"] = 0.01
    other = tmp_path / "thicker.json"
    other.write_text(json.dumps(raw), encoding="utf-8")
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *a, **k: (str(other), ""))
    monkeypatch.setattr(QDialog, "exec", lambda self: QDialog.Accepted)
    window.view.set_time(25.0)
    window.animation.morph_dialog()
    animation = window.document.design.animation
    assert (animation.duration, animation.loop) == (20.0, True)
    track = animation.tracks[track_index(window.document.design, "/terms/0/weight")]
    assert [k.t for k in track.keys] == [5.0, 20.0] and track.keys[-1].value == 0.01


def test_the_wind_key_button_is_marked_as_the_fields_key_buttons(window):
    """Checked or not, the wind panel's Key button looked the same (a shade of grey): it says, as the
    fields' buttons do, a key here, keys elsewhere, or none."""
    panel, view = window.wind_panel, window.view
    button = panel.key_button
    assert (button.text(), button.isChecked()) == ("+ Key", False)
    button.click()                                            # a wind key at 0 s
    assert (button.text(), button.isChecked()) == ("◆ Key", True) and len(window.document.design.wind.keys) == 1
    assert button.toolTip() == "Remove the wind key at the current time"
    view.set_time(3.0)
    assert (button.text(), button.isChecked()) == ("◇ Key", False)
    assert button.toolTip() == "Add a wind key at the current time"
    window.document.undo_stack.undo()
    assert (button.text(), button.isChecked()) == ("+ Key", False)


@pytest.mark.parametrize("loop", [False, True])
def test_the_curve_view_draws_a_step_track_as_steps(window, loop):
    """Figure 10's river mist weight set to step: its curve rose on a slope over the sample before each
    key (0.125 s of the 20 s shown), where the fog jumps. Looping, the key at 10 s repeats at 30 s."""
    from fogcore.keyframes import KeyRef, set_interpolation

    from app.timeline import with_animation

    window.open_design(FIG10)
    document, timeline = window.document, window.timeline
    design = with_animation(set_interpolation(document.design, 1, "step"), loop=loop)
    design = fogcore.from_dict({**fogcore.to_dict(design), "wind": {"velocity": [1, 0, 0],
                                                                    "keys": [{"t": 40, "velocity": [1, 0, 0]}]}})
    document.apply(design, "step, the strip to 40 s")       # (a wind key at 40 s: the strip shows 0 to 40 s)
    timeline.strip.select(KeyRef("track", 1, 1))
    ts, values, _keys = timeline.curve.samples()
    low, high = 0.02, 0.035                                  # the keys at 0 and 20 s, at 10 s
    assert set(values[:, 0]) == {low, high}
    jumps = [10.0, 20.0] + ([30.0, 40.0] if loop else [])
    for jump in jumps:                                       # the last sample before the jump is at it
        before = ts[ts < jump - 1e-9]
        assert jump - before[-1] < 1e-3, (jump, before[-1])


def test_a_click_on_the_ruler_over_a_key_goes_to_the_keys_time(qtbot, window, show_active):
    """At 1517 px figure 10's key at 10 s stands at x = 596.5: a click over it went to 9.989 s, the
    weight's key button said no key here, and an edit added a key at 9.989 s on top of the one at
    10 s. Within a diamond's pick distance the click goes to the key's time; elsewhere where it is."""
    from app.timeline import PICK

    window.open_design(FIG10)
    show_active(window, (1517, 950))
    strip, view, document = window.timeline.strip, window.view, window.document
    document.select(5)                                         # river mist: its weight keyed at 0, 10, 20 s
    for key_t, off in ((10.0, 0.4), (10.0, -PICK + 1), (8.0, 2.6), (16.0, -3.4)):       # (8, 16: the wind's)
        qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(round(strip.x_of(key_t) + off), 5))
        assert view.t == key_t
    weight = window.inspector.common.weight
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(round(strip.x_of(10.0)), 5))
    assert [b for f, _t, b, _w in window.key_buttons.entries if f is weight][0].text() == "◆"
    weight.spin.setValue(0.05)
    track = document.design.animation.tracks[track_index(document.design, "/terms/5/weight")]
    assert [(k.t, k.value) for k in track.keys] == [(0.0, 0.02), (10.0, 0.05), (20.0, 0.02)]
    x = round(strip.x_of(10.0) + 3 * PICK)                     # away from every key: the time there
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(x, 5))
    assert view.t == pytest.approx(strip.t_of(x)) and view.t != 10.0


def _red_share(strip, x: float, top: float, bottom: float) -> float:
    """The share of the strip's pixels in column ``x`` from ``top`` to ``bottom`` that are the playhead's red."""
    image = strip.grab().toImage()
    dpr = image.devicePixelRatio()
    column = [image.pixelColor(round(x * dpr), round(y * dpr)) for y in range(int(top) + 2, int(bottom) - 2)]
    return sum(c.red() > 180 and c.green() < 110 and c.blue() < 110 for c in column) / len(column)


def test_a_playhead_beyond_the_span_is_drawn_dashed_at_its_edge(qtbot, window, show_active):
    """Zoomed in on 6.6 to 12.6 s with the time at -3 s, the playhead stood solid at the left edge, where
    it read as 6.6 s. It still stands at the edge it is beyond, dashed; solid at a time in the span."""
    window.open_design(FIG10)
    show_active(window, (1500, 950))
    strip, view = window.timeline.strip, window.view
    window.timeline.loop.setChecked(False)                   # (one line: the tracks read the time itself)
    view.set_time(-3.0)
    strip.zoom_at(strip.x_of(10.0), 6)
    start, end = strip.span
    assert start > 0.0
    [(x, top, bottom, within)] = strip.playhead()
    assert x == strip.x_of(start) and not within
    assert 0.3 < _red_share(strip, x, top, bottom) < 0.9           # dashes
    view.set_time(10.0)
    [(x, top, bottom, within)] = strip.playhead()
    assert within and _red_share(strip, x, top, bottom) > 0.95      # solid


def test_the_strip_says_a_rows_whole_label_and_a_keys_time_in_a_tooltip(qtbot, window, show_active):
    """Figure 7's rows read '...s along x control' (the label cut at 120 px, from the left): which
    polynomial's was not to be told. The tooltip says the whole label, and over a key its time (a
    dragged key's 11.9608 s, which neither the ruler nor the time box shows)."""
    from PySide6.QtCore import QEvent
    from PySide6.QtGui import QHelpEvent
    from PySide6.QtWidgets import QApplication, QToolTip

    from fogcore.keyframes import KeyRef, move_key

    window.open_design(SCENES / "fig7-polynomials.json")
    show_active(window, (1500, 950))
    document, strip = window.document, window.timeline.strip
    document.select(0)
    window.key_buttons.toggle("/terms/0/control")
    document.apply(move_key(document.design, KeyRef("track", 0, 0), 11.96078431), "Move key")
    label = "waves along x control"
    assert strip.rows()[1] == label
    assert strip.fontMetrics().horizontalAdvance(label) > 120 - 8          # cut in the strip

    def tip(point):
        QApplication.sendEvent(strip, QHelpEvent(QEvent.ToolTip, point.toPoint(), strip.mapToGlobal(point.toPoint())))
        return QToolTip.text() if QToolTip.isVisible() else ""

    y = strip.key_position(KeyRef("track", 0, 0)).y()
    assert tip(QPointF(20, y)) == label
    assert tip(strip.key_position(KeyRef("track", 0, 0))) == "waves along x control: key at 11.9608 s"
    assert strip.tip_at(strip.x_of(3.0), y) == ""                          # no key there


def test_the_colours_have_key_buttons_and_show_their_animated_value(window):
    """A morph animates the fog colour and the glow's (figure 10 into a warmer one): the Fog settings'
    swatches showed the colours at rest at every time, with no mark that they moved, while the
    viewport drew the morph. They show the colour at the current time, beside a key button."""
    from fogcore.keyframes import key_at, set_key

    panel, document, view = window.global_panel, window.document, window.view
    panel.ins_group.setChecked(True)
    buttons = {f: b for f, _t, b, _w in window.key_buttons.entries}
    fog, glow = buttons[panel.fog_color_row], buttons[panel.ins_color_row]
    assert (fog.text(), glow.text()) == ("+", "+")
    rest = document.design.fog_color
    design = set_key(set_key(document.design, "/fog_color", 0.0, rest), "/fog_color", 8.0, (0.9, 0.5, 0.3))
    document.apply(design, "a warmer fog by 8 s")
    view.set_time(4.0)
    assert panel.fog_color.value() == pytest.approx(document.design.at(4.0).fog_color) != rest
    assert fog.text() == "◇"
    view.set_time(8.0)
    assert panel.fog_color.value() == (0.9, 0.5, 0.3) and fog.text() == "◆"
    glow.click()                                             # the glow's colour keyed at 8 s
    assert key_at(document.design, "/inscattering/color", 8.0) is not None and glow.text() == "◆"
    panel.fog_color.edited.emit((0.1, 0.2, 0.3), True)       # the picker at 8 s: that key changed
    assert key_at(document.design, "/fog_color", 8.0) is not None
    assert document.design.at(8.0).fog_color == (0.1, 0.2, 0.3) and document.design.fog_color == rest


def test_a_key_opposite_to_its_neighbour_is_refused_with_a_line_not_a_traceback(qtbot, window):
    """The cosine's direction keyed (1, 0, 0) at 0 s, then turned round to (-1, 0, 0) at 10 s: at 5 s
    it is no direction; the key buttons' refresh raised DesignError into the excepthook and the
    viewport's every paint raised. The edit is refused, the status line says why; as a step track
    (it jumps) the key is taken, and turning that track linear again is refused."""
    from fogcore.keyframes import KeyRef

    document, view, strip = window.document, window.view, window.timeline.strip
    document.select(2)
    field = window.inspector.current_editor().fields["direction"]
    field.spins[2].setValue(0.0)                                # (1, 0, 0)
    window.key_buttons.toggle("/terms/2/direction")
    keyed = fogcore.dumps(document.design)
    view.set_time(10.0)
    field.spins[0].setValue(-1.0)
    assert fogcore.dumps(document.design) == keyed
    message = window.statusBar().currentMessage()
    assert message.startswith("Refused: cosine") and "keys at 0 s and 10 s would point opposite ways" in message
    assert [s.value() for s in field.spins] == [1.0, 0.0, 0.0]   # the field shows the direction it keeps
    view.set_time(5.0)
    document.design.at(5.0)
    strip.set_interpolation(KeyRef("track", 0, 0), "step")
    view.set_time(10.0)
    field.spins[0].setValue(-1.0)                               # a step jumps at 10 s: taken
    assert [k.value for k in document.design.animation.tracks[0].keys] == [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)]
    stepped = fogcore.dumps(document.design)
    strip.set_interpolation(KeyRef("track", 0, 0), "linear")
    assert fogcore.dumps(document.design) == stepped and window.statusBar().currentMessage().startswith("Refused")
