"""Time in the editor, from an animator's QA pass (After Effects and Blender habits): what the status line
and the Edit menu say about keys, stepping a frame, the key strip's menu."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt

from fogcore.keyframes import KeyRef, all_keys

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"


@pytest.fixture
def fig10(window):
    window.open_design(FIG10)
    window.show()
    window.timeline.strip.resize(900, window.timeline.strip.minimumHeight())
    return window


def test_esc_during_a_key_drag_says_where_the_key_is_back(qtbot, fig10):
    """Esc put the dragged key back at 10 s, and the status line went on saying 'key at 12.75 s (frame
    306 ...)', the time it had been dragged to."""
    strip, document = fig10.timeline.strip, fig10.document
    ref = KeyRef("track", 1, 1)                                   # the river mist's weight, its key at 10 s
    start = strip.key_position(ref).toPoint()
    qtbot.mousePress(strip, Qt.LeftButton, pos=start)
    for dx in range(10, 81, 10):
        qtbot.mouseMove(strip, pos=start + QPoint(dx, 0))
    assert dict(all_keys(document.design))[ref] > 11.0
    qtbot.keyClick(strip, Qt.Key_Escape)
    qtbot.mouseRelease(strip, Qt.LeftButton, pos=start + QPoint(80, 0))
    assert dict(all_keys(document.design))[ref] == 10.0
    assert fig10.statusBar().currentMessage() == "river mist weight: key back at 10 s"


def test_the_key_buttons_undo_steps_name_the_track_as_the_strip_does(fig10):
    """Edit > Undo said 'Undo Key /terms/1/weight at 2 s': the JSON Pointer, where the strip's row and
    every other message say 'long banks weight'."""
    fig10.document.select(1)
    fig10.view.set_time(2.0)
    fig10.key_buttons.toggle("/terms/1/weight")
    assert fig10.undo_action.text() == "&Undo Key long banks weight at 2 s"
    fig10.key_buttons.toggle("/terms/1/weight")
    assert fig10.undo_action.text() == "&Undo Remove key of long banks weight at 2 s"


def test_ctrl_left_and_right_step_a_frame_at_the_recording_rate_and_the_menu_shows_them(qtbot, fig10):
    """There was no way to step one frame (After Effects: Ctrl+Left / Ctrl+Right or Page Up / Down;
    Blender: the arrows): only scrubbing, or typing times in the box. The Animation menu's Previous Frame
    and Next Frame step at the rate last given to Make loop or Record (24 fps until then)."""
    from PySide6.QtWidgets import QApplication

    view, strip, box = fig10.view, fig10.timeline.strip, fig10.timeline.time
    menu = {action.text(): action.shortcut().toString() for action in fig10.animation.play_action.parent()
            .findChildren(type(fig10.animation.play_action)) if action.text()}
    assert menu["Previous &Frame"] == "Ctrl+Left" and menu["Next Fr&ame"] == "Ctrl+Right"
    with qtbot.waitActive(fig10):
        fig10.activateWindow()
    strip.setFocus()
    seen = []
    for key in (Qt.Key_Right, Qt.Key_Right, Qt.Key_Left, Qt.Key_Left, Qt.Key_Left):
        qtbot.keyClick(strip, key, Qt.ControlModifier)
        seen.append(view.t)
    assert seen == pytest.approx([1 / 24, 2 / 24, 1 / 24, 0.0, 0.0])      # never before 0 s
    fig10.animation.fps = 10                                   # as Record leaves it
    view.set_time(0.25)                                        # between frames: that side's whole frame first
    qtbot.keyClick(strip, Qt.Key_Right, Qt.ControlModifier)
    assert view.t == pytest.approx(0.3)
    view.set_time(0.25)
    qtbot.keyClick(strip, Qt.Key_Left, Qt.ControlModifier)
    assert view.t == pytest.approx(0.2)
    box.setFocus()                                             # in a box Ctrl+Left moves the text cursor a word
    assert QApplication.focusWidget() is box.lineEdit() or QApplication.focusWidget() is box
    qtbot.keyClick(QApplication.focusWidget(), Qt.Key_Left, Qt.ControlModifier)
    assert view.t == pytest.approx(0.2)
    assert fig10.document.undo_stack.count() == 0              # a step is no edit


def test_the_key_menu_opens_without_a_warning_on_stderr(qtbot, fig10, qtlog):
    """A right click on a key printed 'QWidgetWindow(..., name="TimelineWindow") must be a top level
    window.' on stderr each time: the menu's parent was the strip, inside a dock made native by the
    viewport's native windows, so Qt gave the menu a window that is not top level to stay above."""
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    strip = fig10.timeline.strip
    shown = []

    def close():
        menu = QApplication.activePopupWidget()
        shown.append([action.text() for action in menu.actions()])
        menu.close()

    QTimer.singleShot(200, close)              # (the menu's exec returns when it closes)
    qtbot.mouseClick(strip, Qt.RightButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())
    assert shown[0][:3] == ["linear", "step", "smooth"]
    assert [record.message for record in qtlog.records if "top level" in record.message] == []


def test_record_offers_a_file_named_after_the_design_as_the_exports_do(window, monkeypatch):
    """Record... offered fog.mp4 beside figure 10's file, where every export names its files after the
    design (fig10-bridge-wind.png, .glsl, .vdb): two designs recorded from one folder asked to replace
    each other's clip."""
    from PySide6.QtWidgets import QDialog, QLineEdit

    window.open_design(FIG10)
    offered = []

    def run(dialog):
        offered.append(dialog.findChild(QLineEdit).text())
        return QDialog.Rejected

    monkeypatch.setattr(QDialog, "exec", run)
    window.animation.record_dialog()
    assert offered == [str(SCENES / "fig10-bridge-wind.mp4")]


def test_undo_while_dragging_a_key_ends_the_drag_as_it_ends_a_gizmos(qtbot, fig10):
    """Ctrl+Z with the button held undid the move, and the next moves of the mouse moved the key again
    as a new step: the redo was lost, and the status line went on saying the undone time. As with a
    gizmo's drag (app/CONTROLS.md), the undo ends the drag: the moves until the button is let go do
    nothing, Esc does not undo the undo, and the status line says so."""
    strip, document = fig10.timeline.strip, fig10.document
    ref = KeyRef("track", 1, 1)                                   # the river mist's weight, its key at 10 s
    start = strip.key_position(ref).toPoint()
    strip.setFocus()
    qtbot.mousePress(strip, Qt.LeftButton, pos=start)
    for dx in range(10, 61, 10):
        qtbot.mouseMove(strip, pos=start + QPoint(dx, 0))
    moved = dict(all_keys(document.design))[ref]
    assert moved > 11.0
    document.undo_stack.undo()                                    # Edit > Undo's shortcut, the button held
    for dx in range(70, 121, 10):
        qtbot.mouseMove(strip, pos=start + QPoint(dx, 0))
    assert dict(all_keys(document.design))[ref] == 10.0
    assert fig10.statusBar().currentMessage() == "Drag ended: an undo or redo changed the keys"
    qtbot.keyClick(strip, Qt.Key_Escape)
    qtbot.mouseRelease(strip, Qt.LeftButton, pos=start + QPoint(120, 0))
    assert dict(all_keys(document.design))[ref] == 10.0
    assert (document.undo_stack.count(), document.undo_stack.index()) == (1, 0)
    document.undo_stack.redo()                                    # the drag's step, as it was
    assert dict(all_keys(document.design))[ref] == moved


def test_a_click_on_an_empty_spot_of_the_rows_deselects_the_key(qtbot, fig10):
    """Once a key was clicked nothing deselected it (a click beside the keys scrubbed and kept it), so
    Alt+Left and Alt+Right stayed on its track for good: 'of every track and the wind when no key is
    selected' could not be had again. A click on an empty spot of the rows deselects, as in After Effects
    and Blender, and still scrubs; a click on the ruler scrubs and keeps the selection."""
    from app.timeline import RULER, ROW

    strip, view = fig10.timeline.strip, fig10.view
    qtbot.mouseClick(strip, Qt.LeftButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())
    assert strip.selected == KeyRef("track", 1, 1)
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(int(strip.x_of(5.0)), RULER // 2))      # the ruler
    assert strip.selected == KeyRef("track", 1, 1) and view.t == pytest.approx(5.0, abs=0.05)
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(int(strip.x_of(3.0)), RULER + 2 * ROW + ROW // 2))
    assert strip.selected is None and view.t == pytest.approx(3.0, abs=0.05)
    assert fig10.timeline.curve.ref is None
    assert fig10.timeline.jump_to_key(1) and view.t == 8.0      # the wind's key: every track and the wind


def test_the_key_menu_shows_the_strips_copy_and_paste_and_does_them(qtbot, fig10):
    """Ctrl+C and Ctrl+V on the strip (copy a key's value, key it at the current time) were said nowhere
    in the editor: not in a menu, not in the strip's status tip. The key's right-click menu has them,
    with their keys in its shortcut column, as it has Delete."""
    from PySide6.QtCore import QTimer
    from PySide6.QtGui import QKeySequence
    from PySide6.QtWidgets import QApplication

    strip, document = fig10.timeline.strip, fig10.document
    copy, paste = (f"{text}\t{QKeySequence(key).toString(QKeySequence.NativeText)}" for text, key in
                   (("Copy value", QKeySequence.Copy), ("Paste at the current time", QKeySequence.Paste)))
    seen = []

    def pick(text):
        def run():
            menu = QApplication.activePopupWidget()
            actions = {action.text(): action for action in menu.actions()}
            seen.append({name: action.isEnabled() for name, action in actions.items() if name in (copy, paste)})
            menu.close()
            actions[text].trigger()
        QTimer.singleShot(200, run)
        qtbot.mouseClick(strip, Qt.RightButton, pos=strip.key_position(KeyRef("track", 1, 1)).toPoint())

    pick(copy)                                                    # the river mist's weight at 10 s: 0.035
    fig10.view.set_time(4.0)
    pick(paste)
    assert seen == [{copy: True, paste: False}, {copy: True, paste: True}]
    assert [(k.t, k.value) for k in document.design.animation.tracks[1].keys][1] == (4.0, 0.035)
    assert document.undo_stack.undoText() == "Paste key of river mist weight at 4 s"
