"""The timeline's keys as a user of an animation tool expects them: jumping from key to key, typing in
a keyed field while playing, the selected key through a term's move, the toolbar's camera, a key's
value copied and pasted (pytest-qt under Xvfb)."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt

from fogcore.keyframes import KeyRef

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
