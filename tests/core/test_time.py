"""Wind displacement D(t) and animation tracks, against values worked by hand."""
import numpy as np
import pytest
from scipy.integrate import quad
from pathlib import Path

import fogcore
from fogcore.animation import assign, pointer_tokens, resolve
from fogcore.wind import Wind, WindKey


def test_constant_wind_moves_linearly():
    wind = Wind(velocity=(1.5, 0.0, -0.5))
    np.testing.assert_allclose(wind.displacement(4.0), [6.0, 0.0, -2.0])
    np.testing.assert_allclose(wind.displacement(-2.0), [-3.0, 0.0, 1.0])
    assert np.all(wind.displacement(0.0) == 0)


KEYED = Wind(keys=(WindKey(1.0, (2.0, 0.0, 0.0)), WindKey(3.0, (0.0, 0.0, 4.0)), WindKey(6.0, (1.0, 1.0, 1.0))))


@pytest.mark.parametrize("t", [-1.0, 0.0, 0.5, 1.0, 2.2, 3.0, 4.7, 6.0, 9.5])
def test_keyed_wind_displacement_is_the_integral_of_the_velocity(t):
    expected = [quad(lambda s: KEYED.velocity_at(s)[i], 0.0, t, points=[1.0, 3.0, 6.0], epsabs=1e-13)[0]
                for i in range(3)] if t else [0, 0, 0]
    np.testing.assert_allclose(KEYED.displacement(t), expected, atol=1e-11)


def test_keyed_velocity_is_constant_outside_the_keys():
    np.testing.assert_allclose(KEYED.velocity_at(-5), [2, 0, 0])
    np.testing.assert_allclose(KEYED.velocity_at(2.0), [1, 0, 2])
    np.testing.assert_allclose(KEYED.velocity_at(100), [1, 1, 1])


def anim_design(interpolation, loop=False):
    return fogcore.from_dict({
        "format": "fogdesign", "version": 1,
        "animation": {"duration": 4.0, "loop": loop, "tracks": [
            {"target": "/terms/0/weight", "interpolation": interpolation,
             "keys": [{"t": 1.0, "value": 0.0}, {"t": 3.0, "value": 2.0}]},
            {"target": "/terms/1/center", "interpolation": interpolation,
             "keys": [{"t": 1.0, "value": [0, 0, 0]}, {"t": 3.0, "value": [4, 2, 0]}]},
        ]},
        "terms": [{"type": "constant", "weight": 5.0},
                  {"type": "point", "weight": 1.0, "center": [9, 9, 9], "c": 1, "d": 1}],
    })


@pytest.mark.parametrize("interpolation, t, weight", [
    ("linear", 0.0, 0.0), ("linear", 1.5, 0.5), ("linear", 2.0, 1.0), ("linear", 3.0, 2.0), ("linear", 7.0, 2.0),
    ("step", 2.9, 0.0), ("step", 3.0, 2.0),
    ("smooth", 1.5, 2.0 * (3 * 0.25 ** 2 - 2 * 0.25 ** 3)), ("smooth", 2.0, 1.0),
])
def test_tracks_interpolate_as_the_format_says(interpolation, t, weight):
    still = anim_design(interpolation).at(t)
    assert still.animation is None
    assert still.terms[0].weight == pytest.approx(weight)
    s = weight / 2.0
    assert still.terms[1].center == pytest.approx((4 * s, 2 * s, 0))


def test_loop_wraps_track_time_but_not_the_wind():
    design = anim_design("linear", loop=True)
    assert design.at(6.0).terms[0].weight == pytest.approx(design.at(2.0).terms[0].weight)
    windy = fogcore.from_dict({**fogcore.to_dict(design), "wind": {"velocity": [1, 0, 0]}})
    assert windy.density([[10.0, 0, 0]], t=6.0) != pytest.approx(windy.density([[10.0, 0, 0]], t=2.0))


def test_density_at_time_applies_tracks_and_wind():
    design = fogcore.from_dict({
        "format": "fogdesign", "version": 1, "wind": {"velocity": [2.0, 0.0, 0.0]},
        "animation": {"duration": 10, "tracks": [
            {"target": "/terms/0/weight", "keys": [{"t": 0, "value": 1.0}, {"t": 10, "value": 3.0}]}]},
        "terms": [{"type": "gaussian", "weight": 1.0, "center": [0, 0, 0], "sigma": 1.0, "wind": 0.5}]})
    # at t=2: weight 1.4, centre moved by 0.5 * 2 * 2 = 2 along x
    assert design.density([[2.0, 0.0, 0.0]], t=2.0)[0] == pytest.approx(1.4)
    assert design.density([[0.0, 0.0, 0.0]], t=2.0)[0] == pytest.approx(1.4 * np.exp(-2.0))


def test_animated_default_fields_can_be_targets():
    design = fogcore.from_dict({
        "format": "fogdesign", "version": 1,
        "animation": {"duration": 1, "tracks": [
            {"target": "/terms/0/phase", "keys": [{"t": 0, "value": 0.0}, {"t": 1, "value": 3.0}]},
            {"target": "/start_distance", "keys": [{"t": 0, "value": 0.0}, {"t": 1, "value": 10.0}]}]},
        "terms": [{"type": "cosine", "weight": 1, "direction": [1, 0, 0], "wavelength": 2}]})
    still = design.at(0.5)
    assert still.terms[0].phase == pytest.approx(1.5) and still.start_distance == pytest.approx(5.0)


def test_json_pointer_follows_rfc6901():
    doc = {"a/b": {"m~n": [10, 20]}, "terms": [{"x": 1}]}
    assert pointer_tokens("/a~1b/m~0n/1") == ["a/b", "m~n", "1"]
    assert resolve(doc, "/a~1b/m~0n/1") == 20
    assign(doc, "/terms/0/x", 5)
    assert doc["terms"][0]["x"] == 5
    for bad in ("/terms/01/x", "/terms/1/x", "/nope", "/terms/-"):
        with pytest.raises(KeyError):
            resolve(doc, bad)
    with pytest.raises(ValueError):
        pointer_tokens("terms")


@pytest.mark.parametrize("t", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_time_is_refused_with_a_value_error(t):
    """A NaN time fell through the animation's key search to an IndexError (and NaN wind shifts)."""
    import fogcore

    design = fogcore.load(Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json")
    for call in (lambda: design.at(t), lambda: design.wind_displacement(t),
                 lambda: design.transmittance(np.zeros((1, 3)), np.ones((1, 3)), t)):
        with pytest.raises(ValueError, match="finite"):
            call()
