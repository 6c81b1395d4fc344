"""The editor's keys as a user of an animation or graphics tool expects them: jumping from key to key,
typing in a keyed field while playing, the selected key through a term's move, the toolbar's camera, a
key's value copied and pasted; Space, Tab and Esc with the focus on each kind of widget, the menus'
letters and keys (pytest-qt under Xvfb)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QListWidget

import fogcore
from fogcore.keyframes import KeyRef
from test_time_editor import _Clock       # the player's clock, told how many ms passed
from when_shown import when_shown

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"


def test_alt_left_and_right_jump_to_the_keys_of_the_selected_track_or_of_all(qtbot, window, show_active):
    """Alt+Right / Alt+Left (Animation > Next Key, Previous Key, and the timeline's buttons) go to the
    next / previous key: of every track and the wind with no key selected, else of the selected key's
    track, the selection moving onto the key gone to. A jump is no edit: no undo step."""
    window.open_design(FIG10)             # wind keys at 0, 8, 16 s; the tracks' at 0, 10, 20 s
    vp = show_active(window, (1100, 800))
    view, panel, strip = window.view, window.timeline, window.timeline.strip
    steps = window.document.undo_stack.count()
    view.set_time(5.0)
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_Right, Qt.AltModifier)
    assert view.t == 8.0                                        # the wind's key, the nearest of all
    qtbot.keyClick(vp, Qt.Key_Left, Qt.AltModifier)
    assert view.t == 0.0
    strip.select(KeyRef("track", 0, 0))                         # the rolling wall's control values
    qtbot.keyClick(vp, Qt.Key_Right, Qt.AltModifier)
    assert view.t == 10.0 and strip.selected == KeyRef("track", 0, 1)
    panel.next_key_button.click()
    assert view.t == 20.0 and strip.selected == KeyRef("track", 0, 2)
    panel.previous_key_button.click()
    assert view.t == 10.0 and strip.selected == KeyRef("track", 0, 1)
    strip.select(KeyRef("wind", -1, 1))                         # 8 s
    panel.previous_key_button.click()
    assert view.t == 8.0 and strip.selected == KeyRef("wind", -1, 1)
    panel.previous_key_button.click()
    assert view.t == 0.0 and strip.selected == KeyRef("wind", -1, 0)
    assert not panel.jump_to_key(-1) and view.t == 0.0          # none before the first: the time stays
    assert window.document.undo_stack.count() == steps


def test_a_keyed_field_typed_in_while_playing_keeps_the_text_until_enter(qtbot, window, show_active):
    """While playing, the inspector's keyed fields follow the time every 100 ms: each refresh set the
    box to the value then, wiping the keys typed between two ('0.0', then '0.0042'). Every box set
    through app.fields.set_spin keeps what is typed until Enter, which keys it at that time (one undo
    step), and follows the time again after."""
    window.open_design(FIG10)
    show_active(window, (1100, 800))
    doc, view, player = window.document, window.view, window.timeline.player
    doc.select(5)                                              # river mist: its weight keyed at 0, 10, 20 s
    weight = window.inspector.common.weight.spin
    player._clock = clock = _Clock()
    player.play()
    weight.setFocus()
    weight.selectAll()
    for ms, key in zip(range(100, 700, 100), "0.0125"):
        qtbot.keyClick(weight, key)
        clock.ms = ms
        player._tick()
        window.key_buttons.refresh()                          # what the 100 ms follow timer does
    assert weight.text() == "0.0125" and view.t == pytest.approx(0.6)
    steps = doc.undo_stack.count()
    qtbot.keyClick(weight, Qt.Key_Return)
    assert doc.undo_stack.count() == steps + 1
    assert doc.design.at(0.6).terms[5].weight == pytest.approx(0.0125)   # a key where it was typed
    clock.ms = 3000
    player._tick()
    player.pause()                                            # following again: the value at 3 s shown
    assert weight.value() == pytest.approx(doc.design.at(view.t).terms[5].weight, abs=1e-4)
    assert weight.value() != pytest.approx(0.0125, abs=1e-5)
    window.timeline.auto_key.setChecked(False)                # a key declined (the question's answer: no)
    weight.setFocus()
    weight.selectAll()
    qtbot.keyClicks(weight, "0.03")
    qtbot.keyClick(weight, Qt.Key_Return)
    assert doc.undo_stack.count() == steps + 1                 # nothing keyed, and the box says so at once
    assert weight.value() == pytest.approx(doc.design.at(view.t).terms[5].weight, abs=1e-4)


def test_the_selected_key_stays_on_its_key_when_its_term_moves_up_or_down(qtbot, window):
    """The strip found its selected key again by the track's JSON Pointer (/terms/5/weight), which a
    move of the term changes: Up in the term list deselected the key (or, a track of the same field on
    the term moved into the old place, selected that other term's key). It follows the term now,
    through the move, its undo and its redo; Delete then removes that key."""
    window.open_design(FIG10)             # track 0 the rolling wall's control (term 4), 1 river mist's weight (5)
    doc, strip, curve = window.document, window.timeline.strip, window.timeline.curve
    window.show()
    strip.resize(900, strip.minimumHeight())
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())   # 10 s
    assert curve.label == "river mist weight"
    doc.select(5)
    window.term_list.up_button.click()                        # river mist to 4, the rolling wall to 5
    assert doc.design.animation.tracks[1].target == "/terms/4/weight"
    assert strip.selected == KeyRef("track", 1, 1) and curve.label == "river mist weight"
    doc.undo_stack.undo()
    assert strip.selected == KeyRef("track", 1, 1) and doc.design.animation.tracks[1].target == "/terms/5/weight"
    doc.undo_stack.redo()
    assert strip.selected == KeyRef("track", 1, 1) and curve.label == "river mist weight"
    strip.setFocus()
    qtbot.keyClick(strip, Qt.Key_Delete)
    assert [k.t for k in doc.design.animation.tracks[1].keys] == [0.0, 20.0]
    assert [k.t for k in doc.design.animation.tracks[0].keys] == [0.0, 10.0, 20.0]


def test_the_toolbar_camera_box_names_the_camera_shown_or_says_moved(qtbot, window, show_active, tmp_path):
    """The Camera box showed the scene's first camera whatever the view: a scene whose default camera is
    another opened at that one under 'default', and View > Cameras left the name before. It names the
    scene camera the view is at, and says '(moved)' once an orbit, zoom, fly or Frame took it off."""
    scene = json.loads((SCENES / "bridge.json").read_text(encoding="utf-8"))
    scene.update(mesh=str(SCENES / "bridge.glb"), default_camera="wind")
    (tmp_path / "scene.json").write_text(json.dumps(scene), encoding="utf-8")
    vp = show_active(window, (1100, 800))
    window.open_scene(tmp_path / "scene.json")
    box = window.camera_combo
    assert box.currentText() == "wind"                        # the scene's default, not its first
    next(a for a in window.cameras_menu.actions() if a.text().split("\t")[0] == "house").trigger()
    assert box.currentText() == "house"
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_F)                              # Frame: no camera's view any more
    assert box.currentIndex() == -1 and box.placeholderText() == "(moved)"
    qtbot.keyClick(vp, Qt.Key_3)
    assert box.currentText() == "bridge"
    vp.wheelEvent(QWheelEvent(QPointF(50, 50), QPointF(50, 50), QPoint(0, 0), QPoint(0, 120), Qt.NoButton,
                              Qt.NoModifier, Qt.NoScrollPhase, False))
    assert box.currentIndex() == -1
    box.activated.emit(box.findData("bridge"))                # picked in the box again: back at it
    assert box.currentText() == "bridge" and np.allclose(vp.camera.eye, window.view.scene.camera("bridge").eye)


def test_ctrl_c_and_ctrl_v_on_the_timeline_copy_a_key_to_the_current_time(qtbot, window, show_active):
    """With the strip focused, Ctrl+C copies the selected key's value (not the term, as Edit > Copy Term
    would) and Ctrl+V keys it at the current time in the same track, one undo step, the new key selected."""
    window.open_design(FIG10)
    show_active(window, (1100, 800))
    doc, view, strip = window.document, window.view, window.timeline.strip
    terms = len(doc.design.terms)
    strip.select(KeyRef("track", 1, 1))                       # river mist weight at 10 s
    strip.setFocus()
    qtbot.keyClick(strip, Qt.Key_C, Qt.ControlModifier)
    view.set_time(5.0)
    steps = doc.undo_stack.count()
    qtbot.keyClick(strip, Qt.Key_V, Qt.ControlModifier)
    track = doc.design.animation.tracks[1]
    assert [k.t for k in track.keys] == [0.0, 5.0, 10.0, 20.0] and track.keys[1].value == track.keys[2].value
    assert strip.selected == KeyRef("track", 1, 1) and doc.undo_stack.count() == steps + 1
    assert len(doc.design.terms) == terms                      # no term pasted
    doc.undo_stack.undo()
    assert [k.t for k in doc.design.animation.tracks[1].keys] == [0.0, 10.0, 20.0]
    strip.select(KeyRef("wind", -1, 1))                        # the wind's key at 8 s
    qtbot.keyClick(strip, Qt.Key_C, Qt.ControlModifier)
    view.set_time(12.0)
    qtbot.keyClick(strip, Qt.Key_V, Qt.ControlModifier)
    keys = doc.design.wind.keys
    assert [k.t for k in keys] == [0.0, 8.0, 12.0, 16.0] and keys[2].velocity == keys[1].velocity
    assert strip.selected == KeyRef("wind", -1, 2)


def _type_to_window(qtbot, window, widget, key):
    """``key`` typed with ``widget`` focused, through the window as a keyboard sends it (the window's
    shortcuts get their ShortcutOverride first); its window (a floating dock's) made the active one."""
    if not widget.window().isActiveWindow():
        with qtbot.waitActive(widget.window()):
            widget.window().activateWindow()
    widget.setFocus()
    qtbot.waitUntil(widget.hasFocus)
    qtbot.keyClick(widget.window().windowHandle(), key)


def test_space_ticks_a_focused_checkbox_presses_a_button_and_plays_elsewhere(qtbot, window, show_active):
    """Animation > Play / Pause (Space) took the key from every widget: tabbed to the timeline's 'loop'
    box, Space started playing and left the box as it was. A focused checkbox ticks, a button is
    pressed and a drop-down list opens, as everywhere in Qt; with the focus in the viewport, the key
    strip or the term list Space plays and pauses; in a text box it is a space."""
    vp = show_active(window, (1400, 900))
    doc, panel, player = window.document, window.timeline, window.timeline.player
    auto_key = panel.auto_key.isChecked()
    _type_to_window(qtbot, window, panel.auto_key, Qt.Key_Space)
    assert panel.auto_key.isChecked() != auto_key and not player.playing
    _type_to_window(qtbot, window, panel.loop, Qt.Key_Space)
    assert panel.loop.isChecked() and doc.undo_stack.undoText() == "Loop on" and not player.playing
    _type_to_window(qtbot, window, window.global_panel.ins_group, Qt.Key_Space)    # In-scattering's tick
    assert doc.design.inscattering is not None and not player.playing
    terms = len(doc.design.terms)
    _type_to_window(qtbot, window, window.term_list.duplicate_button, Qt.Key_Space)
    assert len(doc.design.terms) == terms + 1 and not player.playing
    _type_to_window(qtbot, window, panel.speed, Qt.Key_Space)
    qtbot.waitUntil(panel.speed.view().isVisible)                 # its list open, to pick a speed
    assert not player.playing
    qtbot.keyClick(panel.speed.view(), Qt.Key_Escape)
    qtbot.waitUntil(lambda: not panel.speed.view().isVisible())
    ticked = [window.term_list.list.item(i).checkState() for i in range(window.term_list.list.count())]
    for widget in (vp, panel.strip, window.term_list.list):
        _type_to_window(qtbot, window, widget, Qt.Key_Space)
        assert player.playing, widget
        _type_to_window(qtbot, window, widget, Qt.Key_Space)
        assert not player.playing, widget
    assert [window.term_list.list.item(i).checkState() for i in range(window.term_list.list.count())] == ticked
    name = window.inspector.common.name
    _type_to_window(qtbot, window, name, Qt.Key_End)
    qtbot.keyClicks(name, " b")
    assert name.text().endswith(" b") and not player.playing


def test_home_end_alt_arrows_and_f_move_a_focused_slider_or_list_and_are_the_window_s_elsewhere(
        qtbot, window, show_active):
    """Home, End, Alt+Left / Alt+Right and F went to Go to Start / End, Previous / Next Key and Frame
    Scene with the focus anywhere: Home on the weight's slider set the time to 0 and left the slider
    where it was; Home and End in the term list did not select its first or last row, nor F the next
    term starting with F. A focused slider takes them all, a focused list or drop-down list Home, End
    and F; Alt+Left / Alt+Right, which move neither (taken from the window, they did nothing at all),
    stay the window's there, as everything does in the viewport."""
    window.open_design(FIG10)                                   # keys at 0, 8, 10, 16, 20 s
    vp = show_active(window, (1400, 900))
    doc, view = window.document, window.view
    doc.edit_term(2, name="far haze")
    doc.select(0)
    camera = vp.camera
    vp.setFocus()
    camera.distance, camera.yaw = 12345.0, 0.5                  # no frame of the scene looks so
    view.set_time(5.0)
    slider = window.inspector.common.weight.slider
    slider.setValue((slider.minimum() + slider.maximum()) // 2)
    middle = slider.value()
    _type_to_window(qtbot, window, slider, Qt.Key_Home)
    assert slider.value() == slider.minimum() and view.t == 5.0
    _type_to_window(qtbot, window, slider, Qt.Key_End)
    assert slider.value() == slider.maximum() and view.t == 5.0
    slider.setValue(middle)
    qtbot.keyClick(window.windowHandle(), Qt.Key_Left, Qt.AltModifier)
    assert slider.value() == middle - slider.singleStep() and view.t == 5.0
    qtbot.keyClick(window.windowHandle(), Qt.Key_Right, Qt.AltModifier)
    assert slider.value() == middle and view.t == 5.0
    terms = window.term_list.list
    _type_to_window(qtbot, window, terms, Qt.Key_End)
    assert doc.selected == len(doc.design.terms) - 1 and view.t == 5.0
    _type_to_window(qtbot, window, terms, Qt.Key_Home)
    assert doc.selected == 0 and view.t == 5.0
    _type_to_window(qtbot, window, terms, Qt.Key_F)
    assert doc.selected == 2 and camera.distance == 12345.0     # the term named "far haze", not framed
    qtbot.keyClick(window.windowHandle(), Qt.Key_Right, Qt.AltModifier)
    assert view.t == 8.0 and doc.selected == 2      # a list has no use for Alt+arrows: the window's Next Key
    method = window.global_panel.method
    _type_to_window(qtbot, window, method, Qt.Key_End)
    assert method.currentIndex() == method.count() - 1 and view.t == 8.0
    qtbot.keyClick(window.windowHandle(), Qt.Key_Left, Qt.AltModifier)
    assert view.t == 0.0 and method.currentIndex() == method.count() - 1     # nor a drop-down list
    _type_to_window(qtbot, window, vp, Qt.Key_End)
    assert view.t == 20.0
    _type_to_window(qtbot, window, vp, Qt.Key_Home)
    assert view.t == 0.0
    qtbot.keyClick(window.windowHandle(), Qt.Key_Right, Qt.AltModifier)
    assert view.t > 0.0
    qtbot.keyClick(window.windowHandle(), Qt.Key_F)
    assert camera.distance != 12345.0                           # framed


def test_edit_remove_term_removes_the_selected_term_in_one_step_and_delete_is_its_key_in_the_list(
        qtbot, window, show_active):
    """There was no Edit menu item removing a term: the Delete key did it in the term list alone, which
    the menus did not tell. Edit > Remove Term (greyed out with no term selected, its key shown as Del)
    removes the selected term in one undo step; Delete in the list does it, in a text box it deletes a
    character and removes no term."""
    show_active(window, (1400, 900))
    doc = window.document
    edit = next(a.menu() for a in window.menuBar().actions() if a.text() == "&Edit")
    action = next(a for a in edit.actions() if a.text() == "Re&move Term")
    assert action.shortcut().toString() == "Del"
    doc.select(-1)
    assert not action.isEnabled()
    doc.select(1)
    assert action.isEnabled()
    before, steps = doc.design, doc.undo_stack.count()
    action.trigger()
    assert doc.design.terms == before.terms[:1] + before.terms[2:] and doc.undo_stack.count() == steps + 1
    doc.undo_stack.undo()
    assert doc.design == before
    name = window.inspector.common.name
    _type_to_window(qtbot, window, name, Qt.Key_Home)
    text = name.text()
    qtbot.keyClick(window.windowHandle(), Qt.Key_Delete)
    assert name.text() == text[1:] and doc.design == before
    _type_to_window(qtbot, window, window.term_list.list, Qt.Key_Delete)
    assert doc.design.terms == before.terms[:1] + before.terms[2:] and doc.undo_stack.count() == steps + 1


def test_in_a_floating_dock_the_focused_widget_keeps_its_space_and_tab(qtbot, window, show_active):
    """A floating dock is a window of its own whose keys still reach the main window's shortcuts: there
    Space on a checkbox played and Tab in a position's x box turned fly mode on, as in a docked panel
    before. The focused widget keeps them there too; the key strip's Space plays."""
    from PySide6.QtWidgets import QDockWidget

    vp = show_active(window, (1400, 900))
    panel, player = window.timeline, window.timeline.player
    for name in ("Timeline", "Inspector"):
        dock = window.findChild(QDockWidget, name)
        dock.setFloating(True)
        with qtbot.waitExposed(dock):
            dock.show()
    auto_key = panel.auto_key.isChecked()
    _type_to_window(qtbot, window, panel.auto_key, Qt.Key_Space)
    assert panel.auto_key.isChecked() != auto_key and not player.playing
    _type_to_window(qtbot, window, panel.strip, Qt.Key_Space)
    assert player.playing
    player.pause()
    window.document.select(4)                                       # the point: x, y and z boxes
    x, y, _z = window.inspector.editors["point"].fields["center"].spins
    _type_to_window(qtbot, window, x, Qt.Key_Tab)
    assert y.hasFocus() and not vp.camera.fly


def test_tab_goes_from_a_field_to_its_key_button_and_never_stops_on_a_scroll_area(qtbot, window, show_active):
    """Tab through the panels as a keyboard user does, from the term list round to the viewport. The
    key buttons ('+' beside a field) came after every panel, so Tab from the weight went on to the
    visibility and the '+' beside it came some 40 stops later; and the Fog settings' and Inspector's
    scroll areas and the timeline's were stops of their own, where the focus showed nowhere. Each
    key button follows its field's box (a position's: its z box), and every widget Tab stops at
    is one a user sees take the keys."""
    from PySide6.QtWidgets import QAbstractScrollArea

    vp = show_active(window, (1600, 1000))
    window.document.select(4)                                # the point: weight, wind, centre, c, d
    stops = [window.term_list.list]
    _type_to_window(qtbot, window, stops[0], Qt.Key_Tab)
    while QApplication.focusWidget() is not vp and len(stops) < 200:
        stops.append(QApplication.focusWidget())
        qtbot.keyClick(window.windowHandle(), Qt.Key_Tab)
    assert QApplication.focusWidget() is vp and not vp.camera.fly
    assert [w for w in stops if isinstance(w, QAbstractScrollArea) and not isinstance(w, QListWidget)] == []
    shown = {field: button for field, _target, button, _whole in window.key_buttons.entries
             if button.isVisible() and button.isEnabled()}
    assert len(shown) == 4 + 5             # the fog settings' (colour; sky distance off), the point's five
    for field, button in shown.items():
        assert field.isAncestorOf(stops[stops.index(button) - 1]), field
    common, center = window.inspector.common, window.inspector.editors["point"].fields["center"]
    at = stops.index(common.weight.spin)
    assert stops[at:at + 3] == [common.weight.spin, shown[common.weight], common.visibility.spin]
    at = stops.index(center.spins[0])
    assert stops[at:at + 4] == [*center.spins, shown[center]]


def _mnemonic(text: str) -> str | None:
    """The Alt letter of a menu text ('Open S&cene...': 'c'; '&&' is a plain '&'), lower case."""
    found = re.search(r"(?<!&)&([^&])", text.replace("&&", ""))
    return found.group(1).lower() if found else None


def test_each_menu_s_alt_letters_are_its_own_and_help_is_the_last_menu(window):
    """File's 'Open &Scene...' and '&Save' shared S: Alt+F then S went to the first and waited for a
    second S instead of opening the scene dialog. Within each menu, and along the menu bar, no two
    items share a letter; Help is the last menu (Animation came after it)."""
    def check(actions, where):
        letters = [_mnemonic(a.text()) for a in actions if not a.isSeparator()]
        letters = [letter for letter in letters if letter is not None]
        assert len(letters) == len(set(letters)), (where, [a.text() for a in actions])
        for action in actions:
            if action.menu() is not None:
                check(action.menu().actions(), action.text())

    bar = window.menuBar().actions()
    check(bar, "the menu bar")
    assert [a.text() for a in bar] == ["&File", "&Edit", "&Design", "&View", "&Animation", "&Help"]


def test_the_transport_buttons_name_the_keys_of_their_menu_items(window):
    """The timeline's Stop (what Animation > Go to Start does) did not say its key, Home, as Play says
    Space and the skip buttons Alt+Left and Alt+Right; the time box said Home and End jump to the ends,
    which they do not with the focus in it (they move its text cursor)."""
    menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&Animation")
    keys = {a.text().replace("&", ""): a.shortcut().toString() for a in menu.actions() if not a.isSeparator()}
    panel = window.timeline
    for button, item in ((panel.play_button, "Play / Pause"), (panel.stop_button, "Go to Start"),
                         (panel.previous_key_button, "Previous Key"), (panel.next_key_button, "Next Key")):
        assert f"({keys[item]})" in button.toolTip(), (item, button.toolTip())
    assert "outside a box" in panel.time.toolTip()


def test_esc_in_a_panel_box_drops_the_typing_and_in_a_dialog_closes_it(qtbot, window, show_active):
    """Esc in the inspector's weight or name box did nothing: the number or name typed was applied
    when the focus left (the term list's rename box dropped it, as a graphics tool's field does). Esc
    now shows the box's value again (a name: the one last set or committed), nothing applied; in a
    dialog's box one Esc still closes the dialog, with nothing done."""
    from app.fields import NumberBox

    show_active(window, (1400, 900))
    doc, common = window.document, window.inspector.common
    doc.select(4)
    steps, weight = doc.undo_stack.count(), doc.design.terms[4].weight
    box = common.weight.spin
    _type_to_window(qtbot, window, box, Qt.Key_End)
    box.lineEdit().selectAll()
    qtbot.keyClicks(box, "0.5")
    qtbot.keyClick(window.windowHandle(), Qt.Key_Escape)
    assert box.text() == "0.050000"
    qtbot.keyClick(window.windowHandle(), Qt.Key_Tab)                 # leaving the box applies nothing
    assert doc.design.terms[4].weight == weight and doc.undo_stack.count() == steps
    for name, term in ((common.name, lambda: doc.design.terms[4].name), (window.global_panel.name,
                                                                         lambda: doc.design.name)):
        _type_to_window(qtbot, window, name, Qt.Key_End)
        qtbot.keyClicks(name, "fog")
        qtbot.keyClick(window.windowHandle(), Qt.Key_Return)          # committed: one step
        committed = term()
        assert committed.endswith("fog") and doc.undo_stack.count() == steps + 1
        qtbot.keyClicks(name, " oops")
        qtbot.keyClick(window.windowHandle(), Qt.Key_Escape)
        assert name.text() == committed
        qtbot.keyClick(window.windowHandle(), Qt.Key_Tab)
        assert term() == committed and doc.undo_stack.count() == steps + 1
        steps += 1
    closed = []

    def escape_in_the_duration_box(dialog):
        try:
            duration = dialog.findChildren(NumberBox)[0]
            duration.lineEdit().selectAll()
            qtbot.keyClicks(duration, "3")
            QTest.keyClick(duration, Qt.Key_Escape)
            closed.append(not dialog.isVisible())
        finally:
            dialog.reject()                                      # never a test left hanging on it

    when_shown(QApplication.activeModalWidget, escape_in_the_duration_box)
    window.animation.loop_dialog()
    assert closed == [True] and doc.undo_stack.count() == steps


def test_esc_cancels_placing_right_after_the_place_button_is_clicked(qtbot, window, show_active):
    """'Place by clicking in the viewport' says '(Esc cancels)', but the button kept the focus, so
    Esc went to it and placing went on until the next click in the viewport placed the term. The
    viewport takes the focus when placing starts: Esc cancels there and then."""
    vp = show_active(window, (1400, 900))
    window.document.select(4)
    place = window.inspector.editors["point"].place
    qtbot.mouseClick(place, Qt.LeftButton)
    assert "(Esc cancels)" in window.statusBar().currentMessage()
    qtbot.keyClick(window.windowHandle(), Qt.Key_Escape)
    assert vp._place_index == -1 and window.statusBar().currentMessage() == "Placing cancelled"


def test_view_cameras_shows_each_camera_s_key_and_a_name_s_ampersand(qtbot, window, tmp_path):
    """View > Cameras listed the scene's cameras without the keys 1 to 9 that go to them in the
    viewport, and a name (or an Open Recent path) with an '&' lost it to an Alt letter: 'R&D' read
    'RD'. Each of the first nine shows its key in the shortcut column, and '&' shows as '&'."""
    scene = json.loads((SCENES / "bridge.json").read_text(encoding="utf-8"))
    names = list(scene["cameras"])
    scene["mesh"] = str(SCENES / "bridge.glb")
    scene["cameras"]["R&D"] = scene["cameras"][names[0]]
    (tmp_path / "scene.json").write_text(json.dumps(scene), encoding="utf-8")
    window.open_scene(tmp_path / "scene.json")
    texts = [a.text() for a in window.cameras_menu.actions()]
    assert texts == [f"{name}\t{i + 1}" for i, name in enumerate(names)] + [f"R&&D\t{len(names) + 1}"]
    design = tmp_path / "R&D fog.json"
    design.write_text(json.dumps(fogcore.to_dict(window.document.design)), encoding="utf-8")
    window.open_design(design)                                # Open Recent's first, now
    window._fill_recent()
    assert window.recent_menu.actions()[0].text() == str(design).replace("&", "&&")


def test_a_term_named_with_an_ampersand_keeps_it_in_the_inspector_title(window):
    """The inspector's title 'point: R&D' showed 'point: RD', the '&' taken for an Alt letter (Alt+D
    then went to the title's group box, not the Design menu). The title shows the name as written."""
    doc = window.document
    doc.edit_term(4, name="R&D")
    doc.select(4)
    assert window.inspector.common.title() == "point: R&&D"          # Qt's text for a shown '&'
    doc.select(0)
    assert window.inspector.common.title() == "constant: constant 1"


@pytest.mark.parametrize("name, history, item", [("R&D", "R&D", "R&&D"),
                                                 ("north\nbank", "north bank", "north bank")])
def test_undo_and_redo_show_a_term_name_as_written(window, name, history, item):
    """Edit > Undo read 'Undo Change weight of RD' for a term named 'R&D': the command's text went
    into the menu item as written, its '&' taken for an Alt letter. The items show the name as written
    (Qt's '&&'), and the command's own text (the undo history's) keeps the single '&'. A name on two
    lines (a design file may have one) read 'Change weight of north' in the history and 'Undo bank'
    and a second line in the menu: Qt takes a command text's first line break for the one between the
    two texts. Both read it on one line."""
    doc = window.document
    doc.edit_term(4, name=name)
    doc.edit_term(4, weight=0.5)
    command = doc.undo_stack.command(doc.undo_stack.index() - 1)
    assert command.text() == f"Change weight of {history}"
    assert window.undo_action.text() == f"&Undo Change weight of {item}"
    doc.undo_stack.undo()
    assert window.redo_action.text() == f"&Redo Change weight of {item}"


def test_a_key_s_context_menu_shows_delete_s_key(qtbot, window):
    """Right-clicking a key offered 'Delete key' without the key that does it on the strip (Delete),
    which a menu shows beside its items. It is in the menu's shortcut column."""
    window.open_design(FIG10)
    strip = window.timeline.strip
    window.show()
    strip.resize(900, strip.minimumHeight())
    shown = []

    def read_and_close(menu):
        shown.extend(action.text() for action in menu.actions())
        menu.close()

    when_shown(QApplication.activePopupWidget, read_and_close)
    qtbot.mouseClick(strip, Qt.RightButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())
    assert shown[-1] == "Delete key\tDel"
