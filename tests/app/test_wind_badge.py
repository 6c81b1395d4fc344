"""The wind arrow's label is whole: over a small scene the speed takes more figures ("wind 0.0125 m/s",
a room's sea fog bank) than the 92 px square held, and the text was cut at both sides."""
from __future__ import annotations

from dataclasses import replace

import pytest

from fogcore.wind import Wind

BACKGROUND = (48, 52, 58)


@pytest.mark.parametrize("velocity", [(0.0125, 0.0, 0.0), (1234.0, 0.0, 0.0), (1.0, 0.0, 0.0)])
def test_the_label_is_drawn_whole_inside_the_badge(window, velocity):
    doc = window.document
    doc.reset(replace(doc.design, wind=Wind(velocity=velocity)), "")
    badge = window.wind_overlay
    badge._follow_camera()
    image = badge.grab().toImage()
    band = range(badge.height() - 16, badge.height())          # the label's row, under the square
    edges = [0, 1, image.width() - 2, image.width() - 1]
    ink = [(x, y) for x in edges for y in band
           if (image.pixelColor(x, y).red(), image.pixelColor(x, y).green(), image.pixelColor(x, y).blue()) != BACKGROUND]
    assert not ink, f"{badge.label_text()!r} reaches the badge's edge at {ink[:3]}"
    inside = any((image.pixelColor(x, y).red(), image.pixelColor(x, y).green(), image.pixelColor(x, y).blue())
                 != BACKGROUND for x in range(image.width()) for y in band)
    assert inside                                                # and there is a label
    viewport = window.viewport
    assert 0 <= badge.x() and badge.x() + badge.width() <= viewport.width()    # still in the viewport's corner
