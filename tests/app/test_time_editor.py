"""Time in the editor: playing, the timeline's keys, the wind panel, tracks following their terms,
morph, loop and record from the Animation menu (pytest-qt under Xvfb)."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

import fogcore
from fogcore.keyframes import KeyRef, all_keys

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"


def _image(viewport) -> np.ndarray:
    frame = viewport.read_frame()
    return frame[..., :3].astype(int)


@pytest.fixture
def fig10_window(qtbot, window, show_active):
    window.open_design(FIG10)
    window.open_scene(SCENES / "bridge.json")
    window.viewport.go_to_camera(window.view.scene.camera("wind"))
    vp = show_active(window, (1100, 800))
    qtbot.waitUntil(lambda: vp.renderer is not None and not vp.renderer_error and vp.frames > 0, timeout=20000)
    window.animation.open_result = False
    return window


def canonical(path) -> str:
    return fogcore.dumps(fogcore.load(path))


@pytest.mark.needs_renderer
def test_play_advances_time_and_the_frames_change_with_the_wind(qtbot, fig10_window):
    w, vp = fig10_window, fig10_window.viewport
    qtbot.wait(300)
    before, frames = _image(vp), vp.frames
    w.timeline.speed.setCurrentIndex(4)                       # 4x
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_Space)                          # Space plays
    assert w.timeline.player.playing
    qtbot.waitUntil(lambda: w.view.t > 1.0 and vp.frames > frames + 2, timeout=20000)
    assert vp.last_quality == "preview"                       # playing draws previews that keep up
    qtbot.keyClick(vp, Qt.Key_Space)                          # and pauses
    assert not w.timeline.player.playing
    paused_at = w.view.t
    qtbot.waitUntil(lambda: vp.last_quality == "full", timeout=20000)    # pausing draws the full frame
    assert w.view.t == paused_at
    after = _image(vp)
    assert np.abs(after - before).mean() > 0.3                # the fog moved
    qtbot.keyClick(vp, Qt.Key_Home)
    assert w.view.t == 0.0
    qtbot.keyClick(vp, Qt.Key_End)
    assert w.view.t == w.document.design.animation.duration


def test_play_stops_at_the_end_without_loop(qtbot, window):
    player = window.timeline.player
    window.document.apply(fogcore.from_dict({**fogcore.to_dict(window.document.design),
                                             "animation": {"duration": 0.3, "loop": False, "tracks": []}}), "short")
    player.play()
    qtbot.waitUntil(lambda: not player.playing, timeout=5000)
    assert window.view.t == 0.3
    window.timeline.loop.setChecked(True)                     # the animation's loop, an undo step
    assert window.document.design.animation.loop and window.document.undo_stack.undoText() == "Loop on"


class _Clock:
    """The player's QElapsedTimer, told by the test how many milliseconds have passed."""

    def __init__(self):
        self.ms = 0

    def start(self):
        self.ms = 0

    def elapsed(self):
        return self.ms


def test_a_looping_animation_plays_on_with_the_wind_while_its_tracks_wrap(window):
    """With loop on, playing set the time to t modulo the duration: at every wrap the wind's
    displacement went back to 0 and the fog jumped back, while the format (and a recording, frame k
    at k / fps) has only the tracks wrap and the wind blow on. The time runs on now; the tracks read
    it modulo the duration, and the strip's playhead stands there over them (the wind's row at t)."""
    from app.terminfo import shown_design

    raw = fogcore.to_dict(window.document.design)             # the sample: wind (1.5, 0, 0.3)
    raw["terms"][4]["wind"] = 1.0                             # the point is carried by the wind
    raw["animation"] = {"duration": 2.0, "loop": True, "tracks": [
        {"target": "/terms/2/weight", "keys": [{"t": 0.0, "value": 0.003}, {"t": 2.0, "value": 0.009}]}]}
    doc, view, panel = window.document, window.view, window.timeline
    doc.reset(fogcore.from_dict(raw), "")
    player, strip = panel.player, panel.strip
    strip.resize(900, strip.minimumHeight())
    player._clock = clock = _Clock()
    player.play()
    times, centres, weights, heads = [], [], [], []
    for ms in range(0, 5001, 250):                            # two and a half loops, tick by tick
        clock.ms = ms
        player._tick()
        shown = shown_design(doc.design, view.t)
        times.append(view.t)
        centres.append(shown.terms[4].center)
        weights.append(shown.terms[2].weight)
        heads.append(strip.playhead())
    player.pause()
    assert times == pytest.approx([ms / 1000 for ms in range(0, 5001, 250)])    # the time ran on
    steps = np.diff(np.array(centres), axis=0)               # the fog moved with the wind, no jump back
    assert steps == pytest.approx(np.tile([1.5 * 0.25, 0.0, 0.3 * 0.25], (len(steps), 1)))
    assert weights[8] == pytest.approx(0.003) and weights[9] == pytest.approx(weights[1])   # 2 s is 0 s again
    assert weights[10:18] == pytest.approx(weights[2:10]) and max(weights) < 0.009
    assert len(heads[4]) == 1 and heads[4][0][0] == pytest.approx(strip.x_of(1.0))     # 1 s: one line
    track_x, wind_x = heads[10][0][0], heads[10][1][0]        # 2.5 s: the tracks at 0.5 s, the wind at 2.5 s
    assert track_x == pytest.approx(strip.x_of(0.5)) and wind_x == pytest.approx(strip.x_of(2.0))  # (the span's end)
    assert panel.time.value() == 5.0 and panel.track_time.text() == "tracks at 1.000 s"


def test_key_from_the_wind_field_dragged_on_the_timeline_and_undone_restores_the_file(qtbot, window, tmp_path):
    window.open_design(FIG10)
    window.show()
    doc, strip = window.document, window.timeline.strip
    strip.resize(900, strip.minimumHeight())
    window.view.set_time(4.0)
    window.wind_panel.key_button.click()                      # a key button beside the wind's fields
    assert [k.t for k in doc.design.wind.keys] == [0.0, 4.0, 8.0, 16.0]
    ref = KeyRef("wind", -1, 1)
    start = strip.key_position(ref).toPoint()
    qtbot.mousePress(strip, Qt.LeftButton, pos=start)
    assert strip.selected == ref
    for dx in range(10, 81, 10):
        qtbot.mouseMove(strip, pos=start + QPoint(dx, 0))
    qtbot.mouseRelease(strip, Qt.LeftButton, pos=start + QPoint(80, 0))
    moved = doc.design.wind.keys[1].t
    by = strip.t_of(start.x() + 80) - strip.t_of(start.x())                  # moved by the drag, onto a whole frame
    assert moved == pytest.approx(round((4.0 + by) * 24) / 24) and moved > 4.5
    assert doc.undo_stack.count() == 2                        # the key, then one drag
    out = tmp_path / "keyed.json"
    assert window._save_to(str(out))
    assert json.loads(out.read_text())["wind"]["keys"][1]["t"] == moved     # saved as wind.keys
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def test_keys_are_deleted_and_given_an_interpolation_undoably(qtbot, window):
    window.open_design(FIG10)
    window.show()
    doc, strip = window.document, window.timeline.strip
    strip.resize(900, strip.minimumHeight())
    strip.select(KeyRef("track", 1, 1))                       # river mist weight at 10 s
    strip.set_interpolation(strip.selected, "step")
    assert doc.design.animation.tracks[1].interpolation == "step"
    assert doc.design.at(9.9).terms[5].weight == 0.02
    strip.setFocus()
    qtbot.keyClick(strip, Qt.Key_Delete)
    assert [k.t for k in doc.design.animation.tracks[1].keys] == [0.0, 20.0]
    curve = window.timeline.curve
    curve.show_key(KeyRef("track", 0, 0))
    ts, values, keys = curve.samples()
    assert values.shape == (len(ts), 5) and keys == [0.0, 10.0, 20.0]     # (161 and the key times)
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def test_wind_panel_edits_the_key_at_the_current_time_or_asks(qtbot, window):
    window.open_design(FIG10)
    panel, doc = window.wind_panel, window.document
    window.view.set_time(8.0)                                 # on a key: that key changes
    panel.speed.setValue(2.0)
    assert len(doc.design.wind.keys) == 3
    assert np.hypot(*np.array(doc.design.wind.keys[1].velocity)[[0, 2]]) == pytest.approx(2.0)
    window.view.set_time(5.0)                                 # between keys, auto-key on: a key is added
    panel.up.setValue(0.5)
    assert [k.t for k in doc.design.wind.keys] == [0.0, 5.0, 8.0, 16.0] and doc.design.wind.keys[1].velocity[1] == 0.5
    window.timeline.auto_key.setChecked(False)                # off: it asks (the tests' dialogs say no)
    window.view.set_time(6.0)
    panel.up.setValue(1.0)
    assert [k.t for k in doc.design.wind.keys] == [0.0, 5.0, 8.0, 16.0]


def test_the_wind_dial_at_speed_zero_keeps_its_heading_for_the_speed_given_next(qtbot, window):
    """With no horizontal wind the velocity holds no heading: turning the dial changed nothing, and
    the dial jumped back to 0 deg. The panel keeps the heading turned to, and a speed then blows that way."""
    import dataclasses

    doc, panel = window.document, window.wind_panel
    doc.apply(dataclasses.replace(doc.design, wind=fogcore.Wind(velocity=(0.0, 0.0, 0.0))), "still air")
    steps = doc.undo_stack.count()
    panel.dial.setValue(90)
    assert panel.dial.value() == 90 and panel.heading.text().startswith("90 deg")
    assert doc.undo_stack.count() == steps                 # no velocity changed, no undo step
    panel.speed.setValue(2.0)
    assert np.allclose(doc.design.wind.velocity, (0.0, 0.0, 2.0), atol=1e-12)   # 90 deg = +z


def test_moving_and_removing_a_keyed_term_keeps_its_tracks(qtbot, window):
    window.open_design(FIG10)
    doc = window.document
    control_at_7 = doc.design.at(7.0).terms[4].control
    doc.move_term(4, 0)
    assert doc.design.animation.tracks[0].target == "/terms/0/control"
    assert doc.design.at(7.0).terms[0].control == control_at_7
    doc.duplicate_term(0)
    assert [t.target for t in doc.design.animation.tracks] == ["/terms/0/control", "/terms/1/control",
                                                               "/terms/6/weight"]
    doc.remove_term(0)
    doc.remove_term(0)
    assert [t.target for t in doc.design.animation.tracks] == ["/terms/4/weight"]
    assert fogcore.loads(fogcore.dumps(doc.design)) == doc.design
    for _ in range(4):
        doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def test_morph_and_make_loop_from_the_animation_menu(qtbot, window, tmp_path):
    window.open_design(FIG10)
    doc = window.document
    other = fogcore.to_dict(doc.design)
    other["terms"][1]["wavelength"] = 80.0
    target = tmp_path / "other.json"
    target.write_text(json.dumps(other))
    window.animation.morph_to(target, 2.0, 12.0)
    assert doc.design.at(12.0).terms[1].wavelength == 80.0 and doc.design.at(2.0).terms[1].wavelength == 60.0
    other["terms"].pop()
    other.pop("animation")
    target.write_text(json.dumps(other))
    with pytest.raises(fogcore.DesignError, match="other.json: /terms: 6 terms in a, 5 in b"):
        window.animation.morph_to(target, 2.0, 12.0)
    plan = window.animation.plan_loop(20.0, "speed")
    window.animation.apply_loop(plan)
    assert doc.design.wind == plan.wind and doc.design.animation.loop
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def _probe_frames(path) -> int:
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries", "stream=nb_read_frames",
                          "-of", "json", str(path)], capture_output=True, text=True, check=True).stdout
    return int(json.loads(out)["streams"][0]["nb_read_frames"])


@pytest.mark.needs_renderer
def test_record_from_the_editor_writes_the_frames_asked_and_stays_responsive(qtbot, fig10_window, tmp_path):
    from PySide6.QtCore import QTimer

    actions = fig10_window.animation
    job = actions.record(tmp_path / "frames", 1.0, 5.0, 6, size=(64, 48))
    ticks = []
    timer = QTimer()                                          # the GUI thread's event loop meanwhile
    timer.timeout.connect(lambda: ticks.append(job.isRunning()))
    timer.start(5)
    with qtbot.waitSignal(job.done, timeout=60000):
        pass
    timer.stop()
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == [f"frame_{k:05d}.png" for k in range(30)]
    assert sum(ticks) >= 5                                    # the window kept turning while it recorded
    job = actions.record(tmp_path / "clip.mp4", 0.0, 2.0, 5, size=(64, 48))
    with qtbot.waitSignal(job.done, timeout=60000) as done:
        pass
    assert done.args[0] is True and _probe_frames(tmp_path / "clip.mp4") == 10


@pytest.mark.needs_renderer
def test_a_cancelled_recording_keeps_the_frames_so_far(qtbot, fig10_window, tmp_path):
    actions = fig10_window.animation
    job = actions.record(tmp_path / "long.mp4", 0.0, 100.0, 10, size=(64, 48))
    qtbot.waitUntil(lambda: job.stats is not None or (tmp_path / "long.mp4").exists() or _started(tmp_path),
                    timeout=20000)
    with qtbot.waitSignal(job.done, timeout=60000) as done:
        job.cancel()
    assert done.args[0] is True and "cancelled" in done.args[1]
    assert 1 <= _probe_frames(tmp_path / "long.mp4") < 1000


def _started(folder) -> bool:
    return any(p.name.startswith(".long-") and p.stat().st_size > 0 for p in folder.iterdir())


def test_keyed_field_shows_its_animated_value_and_edits_become_keys(qtbot, window):
    window.open_design(FIG10)
    doc, view = window.document, window.view
    doc.select(5)                                             # river mist: its weight has a track
    weight = window.inspector.common.weight
    button = weight.layout().itemAt(weight.layout().count() - 1).widget()
    view.set_time(5.0)
    assert weight.value() == pytest.approx(0.0275) and button.text() == "◇"      # animated, no key here
    weight.edited.emit(0.05, True)                            # an edit at a time without a key adds one
    track = doc.design.animation.tracks[1]
    assert [(k.t, k.value) for k in track.keys] == [(0.0, 0.02), (5.0, 0.05), (10.0, 0.035), (20.0, 0.02)]
    assert doc.design.terms[5].weight == 0.02                 # the plain value stays as the file has it
    assert button.text() == "◆" and button.isChecked()
    view.set_time(10.0)
    weight.edited.emit(0.04, True)                            # at a key: that key changes
    assert [k.value for k in doc.design.animation.tracks[1].keys] == [0.02, 0.05, 0.04, 0.02]
    view.set_time(3.0)
    window.timeline.auto_key.setChecked(False)                # off: it asks (the tests' dialogs say no)
    weight.edited.emit(0.09, True)
    assert len(doc.design.animation.tracks[1].keys) == 4
    doc.select(1)                                             # a term without tracks: a plain edit
    common_button = weight.layout().itemAt(weight.layout().count() - 1).widget()
    assert common_button.text() == "+"
    common_button.click()                                     # the key button: a key with the value shown
    assert doc.design.animation.tracks[-1].target == "/terms/1/weight"
    assert doc.design.animation.tracks[-1].keys[0].t == 3.0
    common_button.click()                                     # and off again
    assert all(t.target != "/terms/1/weight" for t in doc.design.animation.tracks)
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def test_the_inspector_shows_an_animated_term_at_the_current_time(qtbot, window):
    window.open_design(FIG10)
    doc, view = window.document, window.view
    doc.select(4)                                             # rolling wall: its control values have a track
    editor = window.inspector.current_editor()
    view.set_time(10.0)
    assert editor.term.control == (0.0, 1.0, 0.1, 0.8, 0.0)
    view.set_time(0.0)
    assert editor.term.control == (0.0, 0.2, 1.0, 0.2, 0.0)
    view.set_time(10.0)
    editor.curve.control_edited.emit((0.0, 0.5, 0.5, 0.5, 0.0), True)     # drawn on the curve: the key at 10 s
    assert doc.design.animation.tracks[0].keys[1].value == (0.0, 0.5, 0.5, 0.5, 0.0)
    assert doc.design.terms[4].control == (0.0, 0.2, 1.0, 0.2, 0.0)
    editor.curve.control_edited.emit((0.0, 0.5, 0.5, 0.0), True)          # a new degree: the track goes
    assert [t.target for t in doc.design.animation.tracks] == ["/terms/5/weight"]
    assert fogcore.loads(fogcore.dumps(doc.design)) == doc.design


def _key_button(row):
    return row.layout().itemAt(row.layout().count() - 1).widget()


def test_key_button_of_the_polynomial_control_values_keys_the_whole_array_undoably(qtbot, window, tmp_path):
    window.open_design(FIG10)
    doc, view = window.document, window.view
    doc.select(4)                                             # rolling wall: its control values keyed at 0, 10, 20 s
    before = tmp_path / "before.json"
    assert window._save_to(str(before))
    editor = window.inspector.current_editor()
    button = _key_button(editor.fields["control"])            # one button for the whole curve
    view.set_time(10.0)
    assert button.text() == "◆" and button.isChecked()        # a key here
    shown = {}
    for t in (5.0, 15.0):
        view.set_time(t)
        assert button.text() == "◇" and not button.isChecked()    # animated, no key at this time
        shown[t] = [float(v) for v in editor.curve.control]       # the curve as it is at t
        assert shown[t] == pytest.approx(list(doc.design.at(t).terms[4].control))
        button.click()                                        # a key with the values the curve shows
        assert button.text() == "◆" and button.isChecked()
    assert doc.undo_stack.count() == 2 and doc.undo_stack.undoText() == "Key rolling wall control at 15 s"
    out = tmp_path / "keyed.json"
    assert window._save_to(str(out))
    track = json.loads(out.read_text())["animation"]["tracks"][0]
    assert track["target"] == "/terms/4/control" and track["interpolation"] == "smooth"
    assert [k["t"] for k in track["keys"]] == [0.0, 5.0, 10.0, 15.0, 20.0]
    assert track["keys"][1]["value"] == pytest.approx(shown[5.0])
    assert track["keys"][3]["value"] == pytest.approx(shown[15.0])
    assert track["keys"][2]["value"] == [0.0, 1.0, 0.1, 0.8, 0.0]     # the file's keys kept
    button.click()                                            # at a key: the button removes it
    assert [k.t for k in doc.design.animation.tracks[0].keys] == [0.0, 5.0, 10.0, 20.0] and button.text() == "◇"
    editor.dims.setCurrentIndex(1)                            # a grid: its keys no longer fit, the track goes
    assert button.text() == "+"
    view.set_time(2.0)
    button.click()                                            # the grid's key button starts a track
    track = doc.design.animation.tracks[-1]
    assert track.target == "/terms/4/control" and [k.t for k in track.keys] == [2.0]
    assert np.array_equal(np.asarray(track.keys[0].value), editor.grid.control)
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert window._save_to(str(out))
    assert out.read_bytes() == before.read_bytes() and canonical(out) == canonical(FIG10)    # restored exactly


def test_while_playing_the_inspector_follows_and_shows_the_exact_time_on_pause(qtbot, window):
    window.open_design(FIG10)
    doc, view, player = window.document, window.view, window.timeline.player
    doc.select(4)                                             # rolling wall: its control values have a track
    editor = window.inspector.current_editor()
    view.set_time(1.0)
    player.play()
    qtbot.waitUntil(lambda: view.t > 2.0 and editor.term.control != doc.design.at(1.0).terms[4].control,
                    timeout=10000)                            # it follows while playing
    view.set_time(7.3)                                        # scrubbed while playing, then paused at once
    player.pause()
    assert view.t == 7.3 and editor.term.control == doc.design.at(7.3).terms[4].control    # exactly then
    assert editor.term.control != doc.design.at(1.0).terms[4].control
    assert _key_button(editor.fields["control"]).text() == "◇"


def test_times_typed_beyond_the_formats_bound_stop_at_it_and_the_design_saves(window, tmp_path):
    """The timeline's time and duration boxes went to 1e6 s, past the format's times (MAX_TIME): a wind
    key or a duration set there made a design the loader refuses, so it could not be saved. The boxes
    (and the volume export's and the recording's) now stop at the bound, and what is keyed there saves."""
    from fogcore.format_fields import MAX_TIME

    window.timeline.duration.setValue(1e6)
    window.timeline.time.setValue(1e6)
    assert window.document.design.animation.duration == MAX_TIME and window.view.t == MAX_TIME
    window.wind_panel.key_button.click()
    assert window.document.design.wind.keys[-1].t == MAX_TIME
    window.timeline.time.setValue(-1e6)
    window.wind_panel.key_button.click()
    assert window.document.design.wind.keys[0].t == -MAX_TIME
    window.document.save(tmp_path / "far.json")
    saved = fogcore.load(tmp_path / "far.json")
    assert saved.animation.duration == MAX_TIME and [k.t for k in saved.wind.keys][::len(saved.wind.keys) - 1] == \
        [-MAX_TIME, MAX_TIME]


@pytest.mark.needs_renderer
def test_closing_the_window_while_recording_asks_then_stops_it_and_keeps_the_frames(qtbot, fig10_window, tmp_path,
                                                                                    monkeypatch):
    """Closing with a recording running aborted the process (QThread destroyed while running) and
    left the half-written temporary file: now it asks, and stopping closes a playable file."""
    from PySide6.QtWidgets import QMessageBox

    folder = tmp_path / "recording"
    folder.mkdir()
    job = fig10_window.animation.record(folder / "long.mp4", 0.0, 100.0, 10, size=(64, 48))
    qtbot.waitUntil(lambda: _started(folder), timeout=20000)
    asked = []
    monkeypatch.setattr(QMessageBox, "question",
                        staticmethod(lambda *a, **k: asked.append(a[2]) or QMessageBox.Cancel))
    assert not fig10_window.close()                           # Cancel: the window and the recording go on
    assert job.isRunning() and "recording" in asked[0]
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: QMessageBox.Yes))
    assert fig10_window.close()
    assert job.isFinished()
    assert [p.name for p in folder.iterdir()] == ["long.mp4"]        # no temporary file left
    assert 1 <= _probe_frames(folder / "long.mp4") < 1000


def test_fog_settings_wind_shows_the_keyed_wind_at_the_current_time(window):
    """With wind keys the fog settings' wind box showed the file's unkeyed velocity (figure 10:
    3, 0, 0.6 at every time, while the wind blows 5, 0, 1.2 at 8 s) and told to edit the keys
    in the file; it shows the wind now, as the wind panel and the arrow do, and says where to edit."""
    window.open_design(FIG10)
    shown = window.global_panel.wind
    for t in (0.0, 8.0, 12.0):
        window.view.set_time(t)
        expected = window.document.design.wind.velocity_at(t)
        assert shown.value() == pytest.approx(tuple(expected), abs=0.005)
    assert not shown.isEnabled() and "Wind panel" in shown.toolTip()


@pytest.mark.parametrize("width", [700, 1280, 1900])
def test_the_ruler_shows_the_duration_inside_the_strip(window, width):
    """The last second's label was drawn right of its tick at the strip's right edge: '10' read '1'."""
    strip = window.timeline.strip
    strip.resize(width, strip.height())
    labels = strip.ruler_labels()
    assert labels[0][2] == "0" and labels[-1][2] == "10"      # the sample's duration, 10 s
    metrics = strip.fontMetrics()
    for _x, rect, text in labels:
        assert rect.left() >= 0 and rect.right() <= strip.width(), (text, rect)
        assert rect.width() >= metrics.horizontalAdvance(text) and rect.height() >= metrics.ascent()


@pytest.mark.parametrize("zoomed", [False, True])
@pytest.mark.parametrize("duration", [10.0, 3.7, 987.0, 50000.0, 99999.99])
@pytest.mark.parametrize("width", [300, 700, 1280])
def test_the_rulers_labels_never_run_into_each_other(window, width, duration, zoomed):
    """A long animation on a narrow strip: "45000" was drawn over "50000" (a step of about 70 px whatever
    the labels' width). Every label shown keeps a gap to the next and stays inside the strip; with room, a
    tick's label is left out only where the last one, turned left of its tick, would cover it."""
    from app.timeline import RULER_GAP

    strip = window.timeline.strip
    window.timeline.duration.setValue(duration)
    strip.resize(width, strip.height())
    if zoomed:                          # to the shortest span at the end: "99999.991" is wide
        strip.zoom_at(strip.width() - 10, 60)
    labels = strip.ruler_labels()
    shown = [(rect, text) for _x, rect, text in labels if text]
    assert labels[-1][2] and len(shown) >= (2 if width >= 700 else 1), labels
    assert all(0 <= rect.left() and rect.right() <= strip.width() for rect, _text in shown), labels
    for (a, text_a), (b, text_b) in zip(shown, shown[1:]):
        assert a.right() + RULER_GAP / 2 <= b.left(), (text_a, a, text_b, b)
    if width >= 700:                    # room: a step that fits them, only a label the last covers left out
        assert all(text for _x, _rect, text in labels[:-2]), labels


@pytest.mark.parametrize("name, reason", [("missing/clip.mp4", "does not exist; create it first"),
                                          ("taken.mp4", "is a folder; give the name of the mp4 file"),
                                          ("notes.txt", "is a file; give a folder for PNG frames")])
def test_recording_where_it_cannot_be_written_says_why_before_starting(window, tmp_path, name, reason):
    """The editor started these recordings: a missing folder failed with the temporary file's
    errno ('.clip-x8f2.mp4: No such file'), and an .mp4 name taken by a folder recorded every
    frame, then failed at the rename and left the temporary file. Now: one line, nothing started."""
    window.open_scene(SCENES / "countryside.json")
    (tmp_path / "taken.mp4").mkdir()
    (tmp_path / "notes.txt").write_text("keep me")
    before = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(ValueError, match=reason) as raised:
        window.animation.record(tmp_path / name, 0.0, 1.0, 4, size=(64, 48))
    message = str(raised.value)
    assert message.startswith(str(tmp_path / name)) and "\n" not in message
    assert window.animation.job is None and sorted(p.name for p in tmp_path.iterdir()) == before


def test_a_recording_with_the_file_box_emptied_is_refused(window, tmp_path, monkeypatch):
    """An emptied 'File or folder' box recorded PNG frames into the editor's working folder (an empty
    path is the current folder), and the status line read 'cancelled:  holds the first 12 frames'."""
    window.open_scene(SCENES / "countryside.json")
    (tmp_path / "work").mkdir()
    monkeypatch.chdir(tmp_path / "work")
    with pytest.raises(ValueError) as raised:
        window.animation.record("", 0.0, 1.0, 4, size=(64, 48))
    assert str(raised.value) == "no file or folder named; give a folder for PNG frames, or a .gif or .mp4"
    assert window.animation.job is None and list((tmp_path / "work").iterdir()) == []


@pytest.mark.needs_renderer
def test_a_recording_that_fails_says_so_in_a_dialog(qtbot, fig10_window, tmp_path, monkeypatch):
    """A failed recording was only a status-bar line for 8 s; the minutes it took deserve a dialog."""
    import fogcore.render
    from PySide6.QtWidgets import QMessageBox

    def no_room(out, size, fps):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fogcore.render, "open_writer", no_room)
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda *a, **k: shown.append(a[1:3])))
    job = fig10_window.animation.record(tmp_path / "clip.mp4", 0.0, 1.0, 4, size=(64, 48))
    with qtbot.waitSignal(job.done, timeout=60000):
        pass
    qtbot.waitUntil(lambda: bool(shown), timeout=5000)
    title, text = shown[0]
    assert "No space left on device" in text and str(tmp_path / "clip.mp4") in text and "\n" not in text


def test_keys_after_the_duration_stay_in_the_strip(qtbot, window, show_active):
    """Shortening figure 10's duration from 20 s to 6 s pushed its keys at 10 s and 20 s off the
    strip's right edge (x = 2496 in a 1912 px strip): they still drove the fog, but could not be
    seen, selected, moved or deleted. The strip spans the keys too, the time after the end shaded."""
    window.open_design(FIG10)
    show_active(window, (1600, 900))
    timeline, strip = window.timeline, window.timeline.strip
    timeline.duration.setValue(6.0)
    assert window.document.design.animation.duration == 6.0
    refs = [ref for ref, t in all_keys(window.document.design) if t > 6.0]
    assert len(refs) == 6
    for ref in refs:
        at = strip.key_position(ref)
        assert 0 <= at.x() <= strip.width(), (ref, at.x())
        assert strip.key_at(at.x(), at.y()) == ref
    assert strip.ruler_labels()[-1][2] == "20"
    assert strip.x_of(6.0) < strip.x_of(20.0) <= strip.width()
    late = refs[-1]                                           # and it can be deleted from there
    at = strip.key_position(late)
    qtbot.mouseClick(strip, Qt.LeftButton, pos=at.toPoint())
    assert strip.selected == late
    qtbot.keyClick(strip, Qt.Key_Delete)
    assert len([t for _r, t in all_keys(window.document.design) if t > 6.0]) == 5


def test_a_declined_key_puts_the_field_back_to_the_value_it_has(qtbot, window, monkeypatch):
    """Auto-key off, a keyed weight typed at a time without a key, 'Add a key?' answered no: the
    design kept its value but the box (and its slider) went on showing the refused one; a curve
    handle dragged on a keyed polynomial stayed where it was dropped. They show the design again."""
    from PySide6.QtCore import QPointF
    from PySide6.QtWidgets import QMessageBox

    window.open_design(FIG10)
    doc, view = window.document, window.view
    window.timeline.auto_key.setChecked(False)                # the tests' dialogs say no
    view.set_time(5.0)
    before = fogcore.dumps(doc.design)
    doc.select(5)                                             # river mist: its weight has a track
    weight = window.inspector.common.weight
    shown = weight.value()
    asked = []
    monkeypatch.setattr(QMessageBox, "question", lambda *args: asked.append(args[2]) or QMessageBox.No)
    weight.spin.setValue(0.5)
    assert asked == ["river mist weight has no key at 5 s. Add one?"]    # the timeline's row, not /terms/5/weight
    assert fogcore.dumps(doc.design) == before
    assert weight.value() == shown and weight.slider.value() == weight._to_slider(shown)
    doc.select(4)                                             # rolling wall: its control values have a track
    curve = window.inspector.current_editor().curve
    handles = [(h.x(), h.y()) for h in curve.handle_positions()]
    start = curve.handle_positions()[1]
    qtbot.mousePress(curve, Qt.LeftButton, pos=start.toPoint())
    qtbot.mouseMove(curve, pos=(start + QPointF(0, -30)).toPoint())
    qtbot.mouseRelease(curve, Qt.LeftButton, pos=(start + QPointF(0, -30)).toPoint())
    assert fogcore.dumps(doc.design) == before
    assert [(h.x(), h.y()) for h in curve.handle_positions()] == handles
    assert doc.undo_stack.count() == 0


def test_the_record_dialog_shows_the_size_it_records(window, tmp_path, monkeypatch):
    """The dialog said '461x479, the viewport's camera...' and recorded 460x478 (an MP4 needs an
    even width and height): it says the size it records."""
    from PySide6.QtWidgets import QDialog, QLabel, QLineEdit

    window.open_scene(SCENES / "countryside.json")
    monkeypatch.setattr(window.viewport, "frame_size", lambda: (461, 479))
    seen, recorded = [], []

    def run(dialog):
        seen.extend(label.text() for label in dialog.findChildren(QLabel))
        dialog.findChildren(QLineEdit)[0].setText(str(tmp_path / "clip.mp4"))
        return QDialog.Accepted

    def record(out, start, duration, fps, size):
        recorded.append(size)
        raise ValueError("recorded nothing: the test stops here")    # the dialog shows it, patched

    monkeypatch.setattr(QDialog, "exec", run)
    monkeypatch.setattr(window.animation, "record", record)
    window.animation.record_dialog()
    assert recorded == [(460, 478)]
    assert any(text.startswith("460x478,") for text in seen), seen


@pytest.mark.parametrize("heading, velocity", [(90, (0.0, 0.0, 3.0)), (180, (-3.0, 0.0, 0.0)),
                                               (270, (0.0, 0.0, -3.0)), (45, (2.12132034, 0.0, 2.12132034))])
def test_the_wind_dial_writes_clean_velocities(window, tmp_path, heading, velocity):
    """Turning the dial to 90 degrees wrote 'velocity': [1.8369701987210297e-16, 0.0, 3.0] into
    the file: cos(90 deg) in floating point. The panel's velocities are rounded to a nanometre
    per second, which no one sees and every file reads cleanly."""
    panel = window.wind_panel
    panel.speed.setValue(3.0)
    panel.dial.setValue(heading)
    assert window.document.design.wind.velocity == pytest.approx(velocity, abs=1e-8)
    path = tmp_path / "wind.json"
    window.document.save(path)
    saved = json.loads(path.read_text())["wind"]["velocity"]
    assert all(v == 0.0 or abs(v) > 1e-6 for v in saved) and "e-" not in path.read_text()
    assert "-0.0" not in json.dumps(saved)


def test_wind_panel_edits_change_only_the_part_edited_at_a_tabletop_scale(window):
    """The sea-fog-bank preset fitted to a 20 cm scene blows at 2.3 mm/s: the panel showed
    '0.00 m/s' (two decimals), and changing the vertical speed rebuilt the velocity from the boxes
    as shown, so the horizontal wind became 0. An edit now changes only the part edited (the
    heading, the ground speed, or the vertical speed), from the design's exact velocity, and the
    boxes and the arrow read millimetres per second."""
    from fogcore.presets import REFERENCE_BOUNDS, instantiate

    low, high = (np.array(corner) / 1000.0 for corner in REFERENCE_BOUNDS)
    window.document.reset(instantiate("sea-fog-bank", (tuple(low), tuple(high))), "")
    panel, doc = window.wind_panel, window.document
    vx, _vy, vz = doc.design.wind.velocity
    assert panel.speed.value() == pytest.approx(np.hypot(vx, vz), abs=5e-4) and panel.speed.value() > 0
    panel.up.setValue(0.001)
    assert doc.design.wind.velocity == pytest.approx((vx, 0.001, vz), rel=1e-9, abs=1e-15)
    panel.speed.setValue(0.004)                               # the heading stays the design's (135 deg)
    x, y, z = doc.design.wind.velocity
    assert np.hypot(x, z) == pytest.approx(0.004) and np.arctan2(z, x) == pytest.approx(np.arctan2(vz, vx))
    assert y == 0.001
    panel.dial.setValue(90)                                   # and turning keeps the ground speed
    assert doc.design.wind.velocity == pytest.approx((0.0, 0.001, 0.004), abs=1e-9)
    assert window.wind_overlay.label_text() == "wind 0.00412 m/s"         # |(0, 0.001, 0.004)|
    box = window.global_panel.wind                            # the fog settings' box: x alone changes
    box.spins[0].setValue(0.5)
    assert doc.design.wind.velocity == pytest.approx((0.5, 0.001, 0.004), abs=1e-12)


@pytest.mark.parametrize("t, key_time", [(20.0, 0.0), (25.0, 5.0), (-15.0, 5.0)])
def test_a_key_made_outside_a_looping_duration_goes_where_the_tracks_read_it(window, t, key_time):
    """Figure 10 loops over 20 s, so at its end (End, t = 20 s) the tracks read their keys at 0 s. Typing
    the river mist's weight there changed the key at 20 s: the box and the fog went on showing the
    value at 0 s. At 25 s the key button keyed 25 s and stretched the loop to 25 s, so the value shown
    changed on the click. Keys now go to the time the tracks read, t modulo the duration."""
    window.open_design(FIG10)
    doc, view = window.document, window.view
    doc.select(5)                                             # river mist: its weight has a track
    weight = window.inspector.common.weight
    button = _key_button(weight)
    view.set_time(t)
    shown = doc.design.at(t).terms[5].weight
    assert weight.value() == pytest.approx(shown)
    assert button.text() == ("◆" if key_time == 0.0 else "◇")        # 20 s is the key at 0 s
    weight.edited.emit(0.08, True)
    assert doc.design.at(t).terms[5].weight == 0.08 and weight.value() == 0.08    # the edit shows
    assert [k.t for k in doc.design.animation.tracks[1].keys] == sorted({0.0, key_time, 10.0, 20.0})
    if key_time == 0.0:                                       # the loop's two ends are one moment
        assert doc.design.animation.tracks[1].keys[-1].value == 0.08
    assert doc.design.animation.duration == 20.0 and button.text() == "◆"
    button.click()                                            # the button removes that key again (at 0 s: the
    gone = {key_time, 20.0} if key_time == 0.0 else {key_time}    # loop's end with it, one moment)
    assert [k.t for k in doc.design.animation.tracks[1].keys] == [x for x in (0.0, 10.0, 20.0) if x not in gone]
    assert doc.undo_stack.undoText().endswith(f"at {key_time:g} s")


@pytest.mark.parametrize("start, duration, reason", [(0.0, 0.0, "makes no frame"), (0.0, 0.01, "makes no frame"),
                                                     (99999.0, 5.0, "past the format's times")])
def test_a_recording_of_no_frame_or_past_the_formats_times_is_refused_before_starting(window, tmp_path, start,
                                                                                      duration, reason):
    """The Record dialog takes a duration of 0 s: the job 'recorded' 0 frames, said '...: 0 frames' as
    a success and opened a file that was never written. Now it says why, starting nothing, as
    ``fogdesign animate`` does (and for a last frame past 1e5 s, a time no render takes)."""
    window.open_scene(SCENES / "countryside.json")
    with pytest.raises(ValueError, match=reason) as raised:
        window.animation.record(tmp_path / "clip.mp4", start, duration, 24, size=(64, 48))
    assert "\n" not in str(raised.value)
    assert window.animation.job is None and not (tmp_path / "clip.mp4").exists()


def test_a_wind_as_fast_as_the_format_allows_is_shown_and_edited_as_it_is(window):
    """The format takes wind components up to 1e4 m/s (MAX_SPEED), the panels' boxes stopped at 1000:
    a 1e4 m/s wind showed as 1000 m/s, and editing its y in the fog settings' box wrote x = 1000 (the
    box kept the value clamped to its range), a tenth of the wind, without a word."""
    from fogcore.format_fields import MAX_SPEED

    doc = window.document
    doc.apply(fogcore.from_dict({**fogcore.to_dict(doc.design), "wind": {"velocity": [MAX_SPEED, 0.0, -2.0]}}),
              "gale")
    panel, box = window.wind_panel, window.global_panel.wind
    assert panel.speed.value() == pytest.approx(np.hypot(MAX_SPEED, 2.0))
    assert box.value() == (MAX_SPEED, 0.0, -2.0) and box.spins[0].value() == MAX_SPEED
    box.spins[1].setValue(1.0)                                # y alone changes
    assert doc.design.wind.velocity == (MAX_SPEED, 1.0, -2.0)
    panel.up.setValue(-MAX_SPEED)                             # the vertical part reaches the bound too
    assert doc.design.wind.velocity == (MAX_SPEED, -MAX_SPEED, -2.0)
    panel.dial.setValue(90)                                   # turned: 1e4 m/s along +z
    assert doc.design.wind.velocity == (0.0, -MAX_SPEED, MAX_SPEED)
    panel.dial.setValue(0)
    panel.speed.setValue(panel.speed.maximum())               # 1.41e4 m/s along +x: x stops at the bound
    assert doc.design.wind.velocity == (MAX_SPEED, -MAX_SPEED, 0.0)
    assert fogcore.loads(fogcore.dumps(doc.design)) == doc.design       # and it saves


def test_gizmos_stand_where_the_fog_is_at_the_current_time_and_a_drag_keys_what_it_shows(qtbot, window):
    """The gizmos were drawn, picked and dragged at the file's plain values: a point whose centre is
    keyed (or that the wind carries) kept its handle where the fog was not, at every time, and
    dragging that handle keyed the centre at a place offset from where it was dropped. They stand
    where the term is at the current time now (tracks, then the wind's shift), and a drag keys the
    value that puts the fog under the cursor."""
    from app.terminfo import shown_design

    vp, _ = _keyed_point(qtbot, window, wind_factor=1.0)      # the point: carried by the wind (1.5, 0, 0.3)
    doc = window.document
    shown = np.array([20.0, 2.0, -5.0]) + doc.design.wind_displacement(2.0)     # (23, 2, -4.4)
    assert shown_design(doc.design, 2.0).terms[4].center == pytest.approx(tuple(shown))
    drawn = []
    draw = vp.overlays.draw
    vp.overlays.draw = lambda fbo, mvp, design, *a, **k: drawn.append(design) or draw(fbo, mvp, design, *a, **k)
    vp.update()
    qtbot.waitUntil(lambda: bool(drawn), timeout=10000)
    assert drawn[-1].terms[4].center == pytest.approx(tuple(shown))        # the frame's gizmo
    w, h = vp.width(), vp.height()
    at = vp.camera.project(shown, w, h)
    plain = vp.camera.project(np.array(doc.design.terms[4].center), w, h)
    assert np.hypot(*(np.array(at) - plain)) > 40                # far apart on the screen
    assert vp.handle_at(*plain) < 0 and vp.handle_at(*at) == 4   # picked where it is drawn
    a = QPoint(int(round(at[0])), int(round(at[1])))
    b = a + QPoint(0, 40)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    for step in range(1, 5):
        qtbot.mouseMove(vp, pos=a + QPoint(0, 10 * step))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=b)
    track = doc.design.animation.tracks[0]
    assert [k.t for k in track.keys] == [0.0, 2.0, 4.0] and doc.undo_stack.count() == 1     # one drag: a key
    dropped = shown_design(doc.design, 2.0).terms[4].center
    assert np.hypot(*(np.array(vp.camera.project(np.array(dropped), w, h)) - (b.x(), b.y()))) < 2.0
    assert np.array(track.keys[1].value) == pytest.approx(np.array(dropped) - doc.design.wind_displacement(2.0),
                                                          abs=1e-3)
    window.inspector.editors["point"].place.click()           # Place: the click's point is where the fog goes
    click = QPoint(w // 3, int(h * 0.8))
    qtbot.mouseClick(vp, Qt.LeftButton, pos=click)
    placed = shown_design(doc.design, 2.0).terms[4].center
    assert np.array(placed) == pytest.approx(vp.pick(click.x(), click.y()), abs=1e-3)


def test_scrubbing_while_playing_plays_on_from_the_time_scrubbed_to(qtbot, window):
    """The player counted from where it started: a click on the ruler (or a time typed) while playing
    was overwritten by the next tick (10 ms), so the playhead snapped back. It plays on from there."""
    window.open_design(FIG10)
    view, player, strip = window.view, window.timeline.player, window.timeline.strip
    window.show()
    strip.resize(900, strip.minimumHeight())
    player.play()
    qtbot.waitUntil(lambda: view.t > 0.1, timeout=5000)
    x = strip.x_of(12.0)
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(int(round(x)), 5))   # the ruler, while playing
    scrubbed = strip.t_of(round(x))
    qtbot.wait(300)
    assert player.playing and scrubbed < view.t < scrubbed + 3.0
    window.timeline.time.setValue(3.0)                         # typed
    qtbot.wait(300)
    assert player.playing and 3.0 < view.t < 6.0
    player.pause()


def test_the_wheel_zooms_the_strip_so_keys_next_to_a_far_one_can_be_picked(qtbot, window, show_active):
    """A key at 1e5 s (the format's last time) made the strip span 0 to 1e5 s: figure 10's keys at
    0 s to 20 s all fell within a pixel of each other and could not be told apart, picked or dragged.
    The wheel zooms the strip (and the curve view under it) about the cursor; zoomed out, it spans
    every key again."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    from fogcore.keyframes import set_wind_key

    window.open_design(FIG10)
    doc = window.document
    doc.apply(set_wind_key(doc.design, 1e5, (1.0, 0.0, 0.0)), "a far key")
    show_active(window, (1600, 900))
    strip, curve = window.timeline.strip, window.timeline.curve
    near = [ref for ref, t in all_keys(doc.design) if t <= 20.0]
    assert max(strip.key_position(r).x() for r in near) - min(strip.key_position(r).x() for r in near) < 1.0
    at = QPoint(int(strip.x_of(0.0)), 5)                     # (x_of(0) is a whole pixel: the label column)

    def wheel(notches):
        event = QWheelEvent(QPointF(at), QPointF(strip.mapToGlobal(at)), QPoint(0, 0), QPoint(0, 120 * notches),
                            Qt.NoButton, Qt.NoModifier, Qt.NoScrollPhase, False)
        QApplication.sendEvent(strip, event)

    for _ in range(34):                                       # zoom in about 0 s: 1e5 s x 0.8^34 = 51 s
        wheel(1)
    start, end = strip.span
    assert start == 0.0 and 20.0 < end < 200.0
    xs = sorted(strip.key_position(r).x() for r in near if r.kind == "wind")     # wind keys 0, 8, 16 s
    assert min(b - a for a, b in zip(xs, xs[1:])) > 50
    for ref in near:                                          # each picked where it is drawn
        p = strip.key_position(ref)
        assert strip.key_at(p.x(), p.y()) == ref
    far = KeyRef("wind", -1, 3)
    p = strip.key_position(far)
    assert strip.key_at(p.x(), p.y()) is None                 # off the zoomed strip: not picked
    curve.show_key(near[0])
    assert curve.samples()[0][-1] == end                      # the curve view shows the same span
    for _ in range(60):
        wheel(-1)                                             # zoomed out: every key again
    assert strip.span == (0.0, 1e5)


def test_the_curve_view_shows_a_loop_repeating_past_its_duration(window):
    """Shortened to 6 s, figure 10's loop reads its tracks at t modulo 6 s, but the curve view drew
    the keys' curve on to 20 s as if the animation did not loop: not what the fog does there."""
    window.open_design(FIG10)
    window.timeline.duration.setValue(6.0)
    design = window.document.design
    curve = window.timeline.curve
    curve.show_key(KeyRef("track", 1, 0))                     # river mist weight, keys 0, 10, 20 s
    ts, values, _keys = curve.samples()
    assert ts[-1] == 20.0
    assert values[:, 0] == pytest.approx([design.at(t).terms[5].weight for t in ts])


def test_the_make_loop_dialog_takes_no_zero_duration(window, monkeypatch):
    """The dialog's duration went down to 0 s: the plan refused it (ValueError in the box's slot, a
    traceback on the terminal), the text kept the previous plan, and OK applied that plan, not the
    one for the duration shown. The box starts above 0 now."""
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QLabel

    window.open_design(FIG10)
    seen = {}

    def run(dialog):
        box = dialog.findChildren(QDoubleSpinBox)[0]
        box.setValue(0.0)
        seen["duration"] = box.value()
        seen["text"] = [label.text() for label in dialog.findChildren(QLabel) if "duration" in label.text()]
        return QDialog.Accepted

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.loop_dialog()
    assert 0.0 < seen["duration"] <= 0.01
    assert window.document.design.animation.duration == 1 / 24         # one frame at 24 fps, the least
    assert seen["text"] and seen["text"][0].startswith("duration 0.0416667 s (1 frame),")


def test_make_loop_makes_a_whole_number_of_frames_at_the_rate_then_recorded_at(window, monkeypatch):
    """A loop of 7.3 s is 182.5 frames at 25 fps: its recording (182 frames, frame k at k / 25 s) ran
    into its first frame from 7.28 s, not from the loop's 7.3 s, a seam in every GIF of it. The Make
    loop dialog asks the frame rate, makes the loop 7.28 s (182 frames, the wind scaled to fit), and
    the Record dialog starts at that rate."""
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox

    raw = fogcore.to_dict(window.document.design)             # the sample: wind (1.5, 0, 0.3)
    raw["terms"] = raw["terms"][2:4]                          # a cosine and a periodic polynomial
    raw["terms"][0].update(direction=[1, 0, 0], wavelength=5.0)     # both along x, a period of 5 m:
    raw["terms"][1]["half_width"] = 2.5                       # they loop together
    window.document.reset(fogcore.from_dict(raw), "")
    asked = []

    def make_loop(dialog):
        dialog.findChildren(QDoubleSpinBox)[0].setValue(7.3)
        dialog.findChild(QDoubleSpinBox, "fps").setValue(25)
        return QDialog.Accepted

    def record(dialog):
        asked.append([dialog.findChild(QDoubleSpinBox, "fps").value()])
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", make_loop)
    window.animation.loop_dialog()
    looped = window.document.design
    assert looped.animation.loop and looped.animation.duration == 182 / 25
    assert fogcore.loop.loop_mismatch(looped) < 1e-12
    monkeypatch.setattr(QDialog, "exec", record)
    window.animation.record_dialog()
    assert asked == [[25]]


@pytest.mark.parametrize("t", [0.0, 20.0])
def test_the_key_button_at_either_end_of_a_loop_removes_the_key_of_that_moment_at_both_ends(qtbot, window, t):
    """Figure 10 loops over 20 s and the river mist's weight has keys at 0, 10 and 20 s. A key set at
    0 s (or at the end, the same moment) changes both ends, but the button's removal took only the
    key at 0 s: the one at 20 s stayed, the button went on saying no key (the tracks read 0 s) and
    the loop now jumped from that key's value back to the one at 10 s. It removes both, as it sets
    both; undo brings both back."""
    window.open_design(FIG10)
    doc, view = window.document, window.view
    doc.select(5)
    button = _key_button(window.inspector.common.weight)
    window.show()
    view.set_time(t)
    assert button.text() == "◆"
    qtbot.mouseClick(button, Qt.LeftButton)
    track = doc.design.animation.tracks[1]
    assert [k.t for k in track.keys] == [10.0] and button.text() == "◇"
    assert doc.design.at(0.0).terms[5].weight == doc.design.at(19.999).terms[5].weight     # no jump at the loop
    qtbot.mouseClick(button, Qt.LeftButton)                    # the key again: at 0 s (20 s is read as 0 s)
    assert [k.t for k in doc.design.animation.tracks[1].keys] == [0.0, 10.0] and button.text() == "◆"
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == canonical(FIG10)


def _keyed_point(qtbot, window, wind_factor=None):
    """The sample with its point's centre keyed at 0 and 4 s (and the wind carrying it by
    ``wind_factor``, if given), shown at 2 s (no key there): the viewport, and the press position of
    the point's gizmo."""
    from app.terminfo import shown_design

    raw = fogcore.to_dict(window.document.design)
    if wind_factor is not None:
        raw["terms"][4]["wind"] = wind_factor
    raw["animation"] = {"duration": 4.0, "loop": False, "tracks": [
        {"target": "/terms/4/center", "keys": [{"t": 0.0, "value": [10, 2, -5]}, {"t": 4.0, "value": [30, 2, -5]}]}]}
    window.document.reset(fogcore.from_dict(raw), "")
    window.resize(1280, 800)
    with qtbot.waitExposed(window):
        window.show()
    vp = window.viewport
    qtbot.waitUntil(lambda: vp.frames > 0, timeout=10000)
    vp.camera.set_look((20, 40, 60), (20, 2, -5))
    window.view.set_time(2.0)
    at = vp.camera.project(np.array(shown_design(window.document.design, 2.0).terms[4].center), vp.width(), vp.height())
    return vp, QPoint(int(round(at[0])), int(round(at[1])))


def test_esc_during_a_drag_that_adds_a_key_takes_the_key_away_too(qtbot, window):
    """Dragging a keyed centre's gizmo at a time without a key adds one (auto-key); Esc put the
    centre back by an edit of its value, which the key filter made a key at 2 s with the old value:
    the key stayed, with an undo step, though the drag was cancelled. Esc leaves the design as it
    was before the drag (as Esc does in Blender's grab), and no undo step."""
    vp, a = _keyed_point(qtbot, window)
    doc = window.document
    before = fogcore.dumps(doc.design)
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)
    qtbot.mouseMove(vp, pos=a + QPoint(0, 20))
    qtbot.mouseMove(vp, pos=a + QPoint(0, 40))
    assert [k.t for k in doc.design.animation.tracks[0].keys] == [0.0, 2.0, 4.0]        # the drag keyed 2 s
    qtbot.keyClick(vp, Qt.Key_Escape)
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(0, 40))
    assert fogcore.dumps(doc.design) == before and not doc.undo_stack.canUndo()
    qtbot.mousePress(vp, Qt.LeftButton, pos=a)                 # a drag that is not cancelled still keys
    qtbot.mouseMove(vp, pos=a + QPoint(0, 40))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=a + QPoint(0, 40))
    assert [k.t for k in doc.design.animation.tracks[0].keys] == [0.0, 2.0, 4.0] and doc.undo_stack.count() == 1


def test_esc_during_a_key_drag_on_the_strip_puts_the_key_back(qtbot, window):
    """Esc did nothing while a key was dragged along the strip: the move could only be undone after.
    It cancels the drag, as Esc cancels a grab in Blender and After Effects: the key goes back, no
    undo step is left, and the rest of the drag moves nothing."""
    window.open_design(FIG10)
    doc, strip = window.document, window.timeline.strip
    window.show()
    strip.resize(900, strip.minimumHeight())
    ref = KeyRef("track", 1, 1)                                # the river mist's weight, its key at 10 s
    a = strip.key_position(ref).toPoint()
    qtbot.mousePress(strip, Qt.LeftButton, pos=a)
    qtbot.mouseMove(strip, pos=a + QPoint(60, 0))
    assert dict(all_keys(doc.design))[ref] > 10.5
    qtbot.keyClick(strip, Qt.Key_Escape)
    assert fogcore.dumps(doc.design) == canonical(FIG10) and not doc.undo_stack.canUndo()
    qtbot.mouseMove(strip, pos=a + QPoint(90, 0))
    qtbot.mouseRelease(strip, Qt.LeftButton, pos=a + QPoint(90, 0))
    assert fogcore.dumps(doc.design) == canonical(FIG10) and not doc.undo_stack.canUndo()


def test_the_record_dialog_starts_where_fogdesign_animate_can(window, tmp_path, monkeypatch):
    """``fogdesign animate --start`` takes any time within +-1e5 s, a negative one too (the wind
    blows before 0 s: a clip can lead into the animation); the Record dialog's start stopped at
    0 s. It takes what the command takes, and refuses past the format's times as it does."""
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QLineEdit

    from fogcore.format_fields import MAX_TIME

    window.open_scene(SCENES / "countryside.json")
    recorded, ranges = [], []

    def run(dialog):
        dialog.findChildren(QLineEdit)[0].setText(str(tmp_path / "clip.mp4"))
        start = dialog.findChildren(QDoubleSpinBox)[0]
        ranges.append((start.minimum(), start.maximum()))
        start.setValue(-5.0)
        return QDialog.Accepted

    def record(out, start, duration, fps, size):
        recorded.append(start)
        raise ValueError("recorded nothing: the test stops here")

    monkeypatch.setattr(QDialog, "exec", run)
    monkeypatch.setattr(window.animation, "record", record)
    window.animation.record_dialog()
    assert recorded == [-5.0] and ranges == [(-MAX_TIME, MAX_TIME)]


def test_the_record_dialog_warns_when_a_loop_is_not_a_whole_number_of_frames(window, monkeypatch):
    """Make loop plans a whole number of frames at the rate given then, but that rate is not saved: a
    7.3 s loop recorded at 24 fps is 175.2 frames, and the GIF jumps where it starts again. The Record
    dialog says so for the duration and rate in its boxes, and is silent where the recording plays
    round (73 frames at 10 fps) or does not span whole loops."""
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QLabel

    from app.animation_menu import loop_seam_warning
    from app.timeline import with_animation

    window.open_scene(SCENES / "countryside.json")
    window.open_design(FIG10)
    window.document.apply(with_animation(window.document.design, loop=True, duration=7.3), "loop 7.3 s")
    design = window.document.design
    assert "175.2 frames" in loop_seam_warning(design, 7.3, 24)
    assert "350.4 frames" in loop_seam_warning(design, 14.6, 24)        # two loops
    assert loop_seam_warning(design, 7.3, 10) == ""                      # 73 frames
    assert loop_seam_warning(design, 5.0, 24) == ""                      # not whole loops
    assert loop_seam_warning(with_animation(design, loop=False), 7.3, 24) == ""    # no loop
    shown = []

    def run(dialog):
        def warning():
            return [w.text() for w in dialog.findChildren(QLabel) if "frames: played round" in w.text()
                    and not w.isHidden()]
        shown.append(warning())
        dialog.findChild(QDoubleSpinBox, "fps").setValue(10)
        shown.append(warning())
        return QDialog.Rejected

    window.animation.fps = 24
    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.record_dialog()
    assert len(shown[0]) == 1 and shown[0][0].startswith("7.3 s at 24 fps is 175.2 frames") and shown[1] == []


def test_make_loop_says_what_it_made_and_what_does_not_loop(window):
    """OK in Make Loop changed the wind and the duration with no word: the status bar now says the
    loop's length, the wind's scale and, when it is not seamless, the first thing that does not loop."""
    raw = fogcore.to_dict(window.document.design)             # the sample: wind (1.5, 0, 0.3)
    raw["terms"] = raw["terms"][2:3]                          # a cosine alone, along x, a period of 5 m
    raw["terms"][0].update(direction=[1, 0, 0], wavelength=5.0)
    window.document.reset(fogcore.from_dict(raw), "")
    window.animation.apply_loop(window.animation.plan_loop(10.0, "speed"))
    message = window.statusBar().currentMessage()
    assert message.startswith("Made a loop of 10 s, the wind x ") and message.endswith("; seamless")
    raw["terms"].append({"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.0, "d": 0.05})
    window.document.reset(fogcore.from_dict(raw), "")
    window.animation.apply_loop(window.animation.plan_loop(10.0, "speed"))
    assert "; not seamless: point 2: it has no period" in window.statusBar().currentMessage()   # as the list says


def test_the_make_loop_dialog_does_not_read_seamless_beside_a_term_that_cannot_loop(window, monkeypatch):
    """With a point moved by the wind, the dialog said 'largest miss 0 of a period' (the cosine's
    phase is whole), which read as seamless above the line saying the point cannot loop."""
    from PySide6.QtWidgets import QDialog, QLabel

    from app.animation_menu import loop_verdict

    raw = fogcore.to_dict(window.document.design)
    raw["terms"] = raw["terms"][2:3]
    raw["terms"][0].update(direction=[1, 0, 0], wavelength=5.0)
    window.document.reset(fogcore.from_dict(raw), "")
    assert loop_verdict(window.animation.plan_loop(10.0, "speed")) == "seamless"
    raw["terms"].append({"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.0, "d": 0.05})
    window.document.reset(fogcore.from_dict(raw), "")
    plan = window.animation.plan_loop(10.0, "speed")
    assert loop_verdict(plan) == "not seamless: 1 part cannot loop (below); the periodic terms loop"
    shown = []

    def run(dialog):
        shown.extend(label.text() for label in dialog.findChildren(QLabel) if "seamless" in label.text()
                     or "miss" in label.text())
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.loop_dialog()
    assert len(shown) == 1 and "not seamless: 1 part cannot loop" in shown[0] and "largest miss" not in shown[0]


def test_the_make_loop_dialog_and_status_bar_say_the_same_of_periods_that_miss(window, monkeypatch):
    """Two cosines whose periods have no common loop near 10 s: nothing is a blocker, the phases
    miss. The dialog said 'largest miss 0.2 of a period' and the status bar 'not seamless: a phase
    misses by 0.2 of a period', two wordings of one verdict (now one function, loop_verdict)."""
    from PySide6.QtWidgets import QDialog, QLabel

    raw = fogcore.to_dict(window.document.design)
    cosine = raw["terms"][2]
    raw["terms"] = [dict(cosine, direction=[1, 0, 0], wavelength=5.0), dict(cosine, direction=[0, 0, 1], wavelength=7.3)]
    window.document.reset(fogcore.from_dict(raw), "")
    shown = []

    def run(dialog):
        shown.extend(label.text() for label in dialog.findChildren(QLabel) if "miss" in label.text())
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.loop_dialog()
    assert len(shown) == 1
    verdict = shown[0].splitlines()[1]
    assert verdict.startswith("not seamless: the periodic terms miss by 0.1") and verdict.endswith(" of a period")
    window.animation.apply_loop(window.animation.plan_loop(10.0, "speed", window.animation.fps))   # the dialog's plan
    assert window.statusBar().currentMessage().endswith("; " + verdict)


def test_the_selected_key_stays_the_key_clicked_when_the_keys_before_it_go(qtbot, window):
    """The strip kept its selection as indices: a term removed took its track, the next track took its
    index, and the selection (and the curve view) jumped to that track's key, which Delete then
    removed; a wind key removed before the selected one moved the selection onto the next key."""
    window.open_design(FIG10)
    doc, strip, curve = window.document, window.timeline.strip, window.timeline.curve
    window.show()
    strip.resize(900, strip.minimumHeight())
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(KeyRef("track", 0, 1)).toPoint())
    assert curve.label == "rolling wall control"
    doc.select(4)
    window.term_list.remove_button.click()                      # the rolling wall, its track with it
    assert strip.selected is None and curve.ref is None
    strip.setFocus()
    qtbot.keyClick(strip, Qt.Key_Delete)                        # removes nothing
    assert [k.t for k in doc.design.animation.tracks[0].keys] == [0.0, 10.0, 20.0]
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(KeyRef("wind", -1, 1)).toPoint())   # 8 s
    window.view.set_time(0.0)
    window.wind_panel.key_button.click()                        # the wind key at 0 s removed
    assert strip.selected == KeyRef("wind", -1, 0) and curve.ref == strip.selected
    strip.setFocus()
    qtbot.keyClick(strip, Qt.Key_Delete)
    assert [k.t for k in doc.design.wind.keys] == [16.0]         # the 8 s key went, the one selected
    p = strip.key_position(KeyRef("wind", -1, 0)).toPoint()
    qtbot.mousePress(strip, Qt.LeftButton, pos=p)                # a drag, and its undo, keep the key selected
    qtbot.mouseMove(strip, pos=p - QPoint(40, 0))
    qtbot.mouseRelease(strip, Qt.LeftButton, pos=p - QPoint(40, 0))
    doc.undo_stack.undo()
    assert strip.selected == KeyRef("wind", -1, 0) and doc.design.wind.keys[0].t == 16.0


def _record_dialog_into(window, monkeypatch, out, duration, fps, answer):
    """Run Record... into ``out`` (``duration`` s at ``fps``), the replace question answered ``answer``:
    (the questions asked, the recordings started as (out, duration, fps))."""
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QLineEdit, QMessageBox

    from app.fields import NumberBox

    asked, started = [], []

    def run(dialog):
        dialog.findChildren(QLineEdit)[0].setText(str(out))
        dialog.findChildren(NumberBox)[1].setValue(duration)
        dialog.findChild(QDoubleSpinBox, "fps").setValue(fps)
        return QDialog.Accepted

    def question(_parent, _title, text, *_args):
        asked.append(text)
        return answer

    def record(out, start, duration, fps, size):
        started.append((out, duration, fps))
        raise ValueError("recorded nothing: the test stops here")

    monkeypatch.setattr(QDialog, "exec", run)
    monkeypatch.setattr(QMessageBox, "question", question)
    monkeypatch.setattr(window.animation, "record", record)
    monkeypatch.setattr(window, "show_error", lambda *_args: None)
    window.animation.record_dialog()
    return asked, started


def test_recording_over_an_earlier_recording_asks_first(window, tmp_path, monkeypatch):
    """Record... wrote over an earlier fog.mp4 (the name it offers every time) without a word, and into a
    folder of a longer recording's frames it left that recording's later frames: a mix of two."""
    from PySide6.QtWidgets import QMessageBox

    window.open_scene(SCENES / "countryside.json")
    clip, folder = tmp_path / "fog.mp4", tmp_path / "frames"
    assert _record_dialog_into(window, monkeypatch, clip, 1.0, 5, QMessageBox.Cancel) == ([], [(str(clip), 1.0, 5)])
    clip.write_bytes(b"an earlier recording")
    asked, started = _record_dialog_into(window, monkeypatch, clip, 1.0, 5, QMessageBox.Cancel)
    assert asked == ["fog.mp4 exists. Replace it with the new recording?"] and started == []
    asked, started = _record_dialog_into(window, monkeypatch, clip, 1.0, 5, QMessageBox.Yes)
    assert len(asked) == 1 and started == [(str(clip), 1.0, 5)]
    folder.mkdir()
    for k in range(8):
        (folder / f"frame_{k:05d}.png").write_bytes(b"")
    asked, started = _record_dialog_into(window, monkeypatch, folder, 1.0, 5, QMessageBox.Cancel)
    assert asked == ["frames holds 8 PNG frames of an earlier recording. The new one writes frames 0 to 4 over "
                     "them, and the 3 after frame 4 stay: a mix of two recordings (give an empty folder to keep "
                     "them apart). Record into it?"] and started == []
    asked, _started = _record_dialog_into(window, monkeypatch, folder, 2.0, 5, QMessageBox.Cancel)
    assert asked == ["frames holds 8 PNG frames of an earlier recording. The new one writes frames 0 to 9 over "
                     "them. Record into it?"]


@pytest.mark.needs_renderer
def test_the_record_progress_says_where_which_frame_and_the_time_left(qtbot, fig10_window, tmp_path, monkeypatch):
    """The progress dialog said 'Recording...' and a percentage for minutes: not where to, nor how
    long it had left, which fogdesign animate's bar shows."""
    from PySide6.QtWidgets import QDialog, QLineEdit, QProgressDialog

    from app.animation_menu import progress_text

    def run(dialog):
        dialog.findChildren(QLineEdit)[0].setText(str(tmp_path / "clip.gif"))
        return QDialog.Accepted

    monkeypatch.setattr(QDialog, "exec", run)
    monkeypatch.setattr(fig10_window.viewport, "frame_size", lambda: (64, 48))
    fig10_window.document.apply(fogcore.loads(fogcore.dumps(fig10_window.document.design).replace(
        '"duration": 20.0', '"duration": 0.25')), "a short animation")
    fig10_window.animation.record_dialog()
    progress = fig10_window.findChild(QProgressDialog)
    assert progress.labelText() == "Recording clip.gif: 6 frames" and progress.windowTitle() == "Record"
    qtbot.waitUntil(lambda: progress.labelText() == "Recording clip.gif: frame 6 of 6, 0 s left", timeout=60000)
    qtbot.waitUntil(lambda: fig10_window.animation._job_ended and not fig10_window.animation.job.isRunning())
    assert progress_text("clip.gif", 0, 480, None) == "Recording clip.gif: 480 frames"
    assert progress_text("clip.gif", 120, 480, 240.0) == "Recording clip.gif: frame 120 of 480, 4 min 00 s left"
    assert progress_text("clip.gif", 1, 10001, 9999.0) == "Recording clip.gif: frame 1 of 10001, 2 h 46 min left"
    assert progress_text("clip.gif", 1, 10001, None) == "Recording clip.gif: frame 1 of 10001, estimating…"


def _drag_dial(qtbot, dial):
    qtbot.mousePress(dial, Qt.LeftButton, pos=QPoint(90, 48))
    for y in range(55, 95, 5):
        qtbot.mouseMove(dial, pos=QPoint(90, y))
    qtbot.mouseRelease(dial, Qt.LeftButton, pos=QPoint(90, 94))


@pytest.mark.parametrize("answer", ["no", "yes"])
def test_a_wind_dial_drag_is_one_undo_step_and_asks_for_a_key_once(qtbot, window, monkeypatch, answer):
    """QDial moves to the point pressed before it says the slider is down: that first move was an undo
    step of its own (a drag was two), and with auto-key off each step of the drag asked again whether
    to add a wind key (eleven questions in one turn of the dial, after the first 'No')."""
    from PySide6.QtWidgets import QMessageBox

    doc, dial = window.document, window.wind_panel.dial
    window.show()
    before = doc.design.wind.velocity
    _drag_dial(qtbot, dial)
    assert doc.undo_stack.count() == 1 and doc.undo_stack.text(0) == "Change wind" and doc.design.wind.velocity != before
    window.open_design(FIG10)
    window.timeline.auto_key.setChecked(False)
    window.view.set_time(4.0)                                  # no wind key here
    asked = []
    monkeypatch.setattr(QMessageBox, "question", lambda *args: asked.append(args[2]) or
                        (QMessageBox.Yes if answer == "yes" else QMessageBox.No))
    _drag_dial(qtbot, dial)
    assert asked == ["The wind has no key at 4 s. Add one?"]
    if answer == "yes":
        assert [k.t for k in doc.design.wind.keys] == [0.0, 4.0, 8.0, 16.0] and doc.undo_stack.count() == 1
    else:
        assert fogcore.dumps(doc.design) == canonical(FIG10) and doc.undo_stack.count() == 0


def test_many_tracks_scroll_in_the_timeline_instead_of_growing_the_window(qtbot, window, show_active):
    """Each track's row raised the key strip's minimum height, and with it the window's: with 17 to 20
    tracks the window of a 1366 x 768 screen grew past it (850 px), its status line and curve view
    below the screen, the viewport squeezed to 337 px. The rows scroll; the window keeps its size."""
    from PySide6.QtCore import QEvent
    from PySide6.QtWidgets import QApplication

    from fogcore.keyframes import set_key

    window.open_design(FIG10)
    vp = show_active(window, (1366, 768))
    design = window.document.design
    for i in range(len(design.terms)):
        for field in ("weight", "wind"):
            design = set_key(design, f"/terms/{i}/{field}", 5.0, 0.01)
    for field in ("max_distance", "sky_distance", "start_distance", "max_opacity", "inscattering/strength",
                  "inscattering/exponent", "fog_color"):
        design = set_key(design, f"/{field}", 5.0, [0.5] * 3 if field == "fog_color" else 1.0)
    window.document.apply(design, "many tracks")
    strip = window.timeline.strip
    assert len(strip.rows()) == 21
    for _nested in range(4):                                  # the layouts, from the strip out to the window
        QApplication.sendPostedEvents(None, QEvent.LayoutRequest)
    assert window.minimumSizeHint().height() <= 768           # (it grew to this, 962 px)
    qtbot.waitUntil(lambda: strip.height() >= strip.minimumHeight())     # every row is laid out
    assert window.height() == 768 and vp.height() > 400
    assert window.timeline.strip_area.verticalScrollBar().maximum() > 0  # and scrolled to


def test_the_record_and_make_loop_dialogs_take_a_video_frame_rate(window, tmp_path, monkeypatch):
    """The dialogs' frame rate was a whole number (a QSpinBox): 29.97 typed became 2997 or 30, so
    neither recorded at video's 29.97 or 23.976 fps, which fogdesign animate --fps takes."""
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QMessageBox

    window.open_scene(SCENES / "countryside.json")
    typed = []

    def run(dialog):
        box = dialog.findChild(QDoubleSpinBox, "fps")
        box.selectAll()
        QTest.keyClicks(box, "29.97")
        QTest.keyClick(box, Qt.Key_Return)
        typed.append(box.text())
        return QDialog.Accepted

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.loop_dialog()
    assert typed == ["29.97"] and window.animation.fps == 29.97
    assert round(window.document.design.animation.duration * 29.97, 9) % 1 == 0      # whole frames at 29.97
    asked, started = _record_dialog_into(window, monkeypatch, tmp_path / "clip.mp4", 1.0, 23.976, QMessageBox.Yes)
    assert started == [(str(tmp_path / "clip.mp4"), 1.0, 23.976)]


def test_a_time_or_wind_typed_while_playing_is_not_wiped_by_the_ticks(qtbot, window, show_active):
    """While playing, each tick (10 ms) set the time box to the running time: a time typed key by key
    was wiped between the keys ('1', then '0.650 s'), so no time could be typed while playing, and no
    wind speed either. The boxes keep what is typed until Enter, then follow the time again."""
    window.open_design(FIG10)
    show_active(window, (1100, 800))
    view, panel = window.view, window.timeline
    player, box = panel.player, panel.time
    player._clock = clock = _Clock()
    player.play()
    box.setFocus()
    box.selectAll()
    for ms, key in zip((100, 200, 300, 400), "12.5"):
        qtbot.keyClick(box, key)
        clock.ms = ms
        player._tick()                                        # a tick between two keys
    assert box.text() == "12.5 s" and view.t == pytest.approx(0.4)
    qtbot.keyClick(box, Qt.Key_Return)
    assert view.t == 12.5
    clock.ms = 500                                            # (the clock restarted at 12.5 s, at 0 ms)
    player._tick()
    player.pause()
    assert view.t == pytest.approx(13.0) and box.text() == "13.000 s"
    speed = window.wind_panel.speed                           # the wind panel follows the time the same way
    player.play()
    speed.setFocus()
    speed.selectAll()
    for ms, key in zip((600, 700, 800), "4.5"):
        qtbot.keyClick(speed, key)
        clock.ms = ms
        player._tick()
    assert speed.text().startswith("4.5")
    qtbot.keyClick(speed, Qt.Key_Return)
    player.pause()
    assert np.hypot(*window.document.design.wind.velocity_at(view.t)[::2]) == pytest.approx(4.5)
