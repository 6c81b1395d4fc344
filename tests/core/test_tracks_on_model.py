"""FogDesign.at(t) writes track values into the dataclasses and gives what the JSON round trip gave.

The reference is the old way, kept here: write the design out whole, assign each
track's value at its JSON Pointer, read the document back.
"""
import json
from dataclasses import replace
from pathlib import Path

import pytest

import fogcore
from fogcore import io
from fogcore.animation import Animation, Key, Track, assign

from samples import FULL

ROOT = Path(__file__).resolve().parents[2]
TIMES = (-1.0, 0.0, 0.3, 1.0, 2.5, 3.999, 4.0, 6.2, 8.0, 11.7)


def at_through_json(design, t):
    """The design at ``t`` as ``FogDesign.at`` made it before: a JSON round trip."""
    if design.animation is None or not design.animation.tracks:
        return design
    document = io.to_dict(design, complete=True)
    del document["animation"]
    tt = design.animation.track_time(t)
    for track in design.animation.tracks:
        assign(document, track.target, track.value_at(tt))
    return io.from_dict(document, source="<animated design>")


def animated_designs():
    designs = {"samples.FULL": fogcore.from_dict(FULL)}
    for path in sorted((ROOT / "scenes").glob("*.json")):
        document = json.loads(path.read_text())
        if document.get("format") == "fogdesign" and document.get("animation"):
            designs[path.name] = fogcore.load(path)
    turning = fogcore.from_dict({"format": "fogdesign", "version": 1, "animation": {"duration": 3, "tracks": [
        {"target": "/terms/0/direction", "keys": [{"t": 0, "value": [1, 0, 0]}, {"t": 3, "value": [0, 0, 1]}]},
        {"target": "/terms/1/axes/1", "interpolation": "smooth",
         "keys": [{"t": 0, "value": [0, 1, 0]}, {"t": 2, "value": [0.6, 0.8, 0]}]},
        {"target": "/terms/1/half_width", "keys": [{"t": 0, "value": [2, 3]}, {"t": 2, "value": [4, 1]}]},
        {"target": "/terms/1/control", "interpolation": "step",
         "keys": [{"t": 0, "value": [[1, 2], [3, 4]]}, {"t": 1, "value": [[0, 1], [1, 0]]}]},
        {"target": "/terms/0/wind", "keys": [{"t": 0, "value": 1}, {"t": 3, "value": 0}]},
        {"target": "/inscattering/color/2", "keys": [{"t": 0, "value": 0.1}, {"t": 3, "value": 0.9}]},
        {"target": "/start_distance", "keys": [{"t": 0, "value": 0}, {"t": 3, "value": 5}]}]},
        "inscattering": {"color": [1, 1, 1], "strength": 1, "exponent": 2},
        "terms": [{"type": "cosine", "weight": 0.1, "direction": [1, 0, 0], "wavelength": 3},
                  {"type": "polynomial", "weight": 0.1, "axes": [[1, 0, 0], [0, 1, 0]], "half_width": [2, 3],
                   "control": [[1, 2], [3, 4]]}]})
    designs["turning directions"] = turning
    return designs


DESIGNS = animated_designs()


def test_the_bundled_animated_designs_are_among_them():
    assert "fig10-bridge-wind.json" in DESIGNS and len(DESIGNS) >= 3


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_at_equals_the_json_round_trip(name):
    design = DESIGNS[name]
    changed = 0
    for t in TIMES:
        still = design.at(t)
        assert still == at_through_json(design, t), t
        assert still.animation is None
        assert fogcore.dumps(still) == fogcore.dumps(at_through_json(design, t))
        changed += still != replace(design, animation=None)
    assert changed, "the tracks change something at some of the times"


def test_a_direction_through_zero_is_refused_as_before():
    """(Built on the model: the loader refuses such keys, tests/core/test_io.py.)"""
    still = fogcore.from_dict({"format": "fogdesign", "version": 1,
                               "terms": [{"type": "cosine", "weight": 0.1, "direction": [1, 0, 0], "wavelength": 3}]})
    design = replace(still, animation=Animation(duration=2.0, tracks=(Track(target="/terms/0/direction", keys=(
        Key(t=0.0, value=(1.0, 0.0, 0.0)), Key(t=2.0, value=(-1.0, 0.0, 0.0)))),)))
    with pytest.raises(fogcore.DesignError) as new:
        design.at(1.0)
    with pytest.raises(fogcore.DesignError) as old:
        at_through_json(design, 1.0)
    assert new.value.problems == old.value.problems
    assert design.at(0.5).terms[0].direction == pytest.approx((1.0, 0.0, 0.0))


def test_a_track_that_names_nothing_raises_key_error():
    design = replace(fogcore.from_dict(FULL), animation=Animation(duration=1.0, tracks=(
        Track(target="/terms/99/weight", keys=(Key(t=0.0, value=1.0),)),)))
    with pytest.raises(KeyError):
        design.at(0.0)
