"""The fly speed follows the scene's size: 10 m/s crossed a 20 cm tabletop 50 times a second and the box
stopped at 0.1 m/s; a 50 km terrain took an hour to cross."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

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
