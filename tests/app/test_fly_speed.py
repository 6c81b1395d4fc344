"""The fly speed follows the scene's size: 10 m/s crossed a 20 cm tabletop 50 times a second and the box
stopped at 0.1 m/s; a 50 km terrain took an hour to cross."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from PySide6.QtCore import Qt

from app.camera import FLY_SPEED_RANGE, fly_speed_for
from fogcore.scene import load_scene


@pytest.mark.parametrize("size", [2e-3, 0.2, 3.0, 285.6, 5e4, 1e9])
def test_fly_speed_crosses_the_scene_in_about_half_a_minute(size):
    low, high = np.zeros(3), np.full(3, size / math.sqrt(3))       # diagonal = size
    speed = fly_speed_for(low, high)
    mantissa = speed / 10 ** math.floor(math.log10(speed) + 1e-9)
    assert min(abs(mantissa - m) for m in (1, 2, 5)) < 1e-9        # a round number
    if FLY_SPEED_RANGE[0] < speed < FLY_SPEED_RANGE[1]:
        assert 30 / 1.6 < size / speed < 30 * 1.6                 # about 30 s from corner to corner
    assert FLY_SPEED_RANGE[0] <= speed <= FLY_SPEED_RANGE[1]


def test_countryside_keeps_ten_metres_a_second():
    from pathlib import Path

    scene = load_scene(Path(__file__).resolve().parents[2] / "scenes" / "countryside.json")
    assert fly_speed_for(*scene.bounds) == 10.0


def test_a_tabletop_scene_sets_the_box_and_the_box_takes_small_speeds(window, tmp_path, qtbot):
    path = tmp_path / "table.glb"
    trimesh.creation.box(extents=(0.2, 0.02, 0.12)).export(path)
    scene = load_scene(path)
    window.view.set_scene(scene, str(path))
    viewport, box = window.viewport, window.speed
    expected = fly_speed_for(*scene.bounds)
    assert expected == pytest.approx(0.01)
    assert viewport.camera.speed == expected and box.value() == pytest.approx(expected)
    assert box.text() == "0.01 m/s"
    viewport.set_fly_speed(0.0125)                     # what Ctrl + wheel does
    assert box.value() == pytest.approx(0.0125) and box.text() == "0.0125 m/s"
    box.lineEdit().selectAll()
    qtbot.keyClicks(box, "5e-4")
    box.interpretText()
    assert viewport.camera.speed == pytest.approx(5e-4)


def _type(qtbot, box, text):
    """Select the box's text, type ``text`` key by key and press Enter, as a user does."""
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box.lineEdit(), text)
    qtbot.keyClick(box.lineEdit(), Qt.Key_Return)


@pytest.mark.parametrize("typed, speed", [(".5", 0.5), ("0.5", 0.5), ("1e-3", 1e-3), (".25e-2", 2.5e-3),
                                          ("1e-9", FLY_SPEED_RANGE[0]), ("5e9", FLY_SPEED_RANGE[1]),
                                          ("abc", 0.01)])
def test_the_speed_box_takes_what_is_typed_and_stops_at_its_range(window, qtbot, typed, speed):
    """'.5' was read as 5 m/s (the box refused the leading point and kept the 5), and a speed under the
    range as the box's value after the first key (1e-9: 1 m/s, with the camera flying at each digit)."""
    box, viewport = window.speed, window.viewport
    box.setValue(0.01)
    steps = []
    box.valueChanged.connect(steps.append)
    _type(qtbot, box, typed)
    assert box.value() == pytest.approx(speed) and viewport.camera.speed == pytest.approx(speed)
    assert len(steps) <= 1                             # set once, on Enter: not at each key
