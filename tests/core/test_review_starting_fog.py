"""The starter (File > New, ``fogdesign new`` without ``--preset``) seen from a camera outside the scene is
made no heavier than its authored view, over the valley's own mesh too: ``scenes/countryside.glb`` opened as a
mesh (its bounds the presets' reference box, its default camera the one framing it from outside) got the
starter exactly as authored, a haze 2.8 times heavier along that view than over a mesh 0.1 % larger, while
every preset over the same mesh was lightened. The truth: a scene 0.1 % larger is given nearly the same fog."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fogcore.presets import PRESETS, REFERENCE_BOUNDS, instantiate, starter
from fogcore.scene import load_scene

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def test_the_starter_over_the_valleys_own_mesh_framed_from_outside_is_lightened_as_over_a_slightly_larger_one():
    scene = load_scene(SCENES / "countryside.glb")
    bounds, eye = scene.bounds, scene.camera().eye
    assert np.allclose(bounds, REFERENCE_BOUNDS, atol=1e-3), "the reference box"
    assert not np.all((bounds[0] <= eye) & (eye <= bounds[1])), "framed from outside"
    here, larger = starter(bounds, eye), starter(bounds * 1.001, eye * 1.001)
    for a, b in zip(here.terms, larger.terms):
        assert a.weight == pytest.approx(b.weight, rel=0.01), a.name
    assert here.terms[0].weight < starter().terms[0].weight / 2                 # lighter than authored
    preset = instantiate("valley-morning-mist", bounds, eye)                   # as the presets over it are
    assert here.terms[0].weight == pytest.approx(preset.terms[0].weight, rel=0.01)   # both hazes authored 0.002


def test_the_starter_over_the_reference_box_seen_from_inside_is_as_authored():
    countryside = load_scene(SCENES / "countryside.json")
    assert starter(countryside.bounds, countryside.camera().eye) == starter()
    assert starter(countryside.bounds) == starter()


@pytest.mark.parametrize("scale, offset", [(1e-7, 0.0), (1e5, 0.0), (1.0, 1e6)])
def test_how_much_lighter_a_view_is_made_depends_on_the_scenes_shape_not_its_size_or_place(scale, offset):
    """A 10 x 3 x 8 room framed from outside, and the same room 1e-7 or 1e5 times the size, or 1e6 units from
    the origin: each term of the starter and every preset is lightened by the same factor (to the 4 figures
    the weights keep). The fit is a similarity there and the framing camera moves with the room, so any
    difference would be the lightening measuring in absolute units instead of the scene's width."""
    from fogcore.scene import Camera

    room = np.array(((-5.0, 0.0, -4.0), (5.0, 3.0, 4.0)))
    other = room * scale + offset

    def factors(bounds):
        eye = Camera.frame_bounds(bounds).eye
        assert not np.all((bounds[0] <= eye) & (eye <= bounds[1]))
        pairs = [(starter(bounds, eye), starter(bounds))]
        pairs += [(instantiate(name, bounds, eye), instantiate(name, bounds)) for name in PRESETS]
        return [seen.weight / fitted.weight for a, b in pairs for seen, fitted in zip(a.terms, b.terms)]

    here, there = factors(room), factors(other)
    assert min(here) < 0.5                                                    # lightened, by a real factor
    np.testing.assert_allclose(there, here, rtol=2e-3)
