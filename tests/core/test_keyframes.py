"""fogcore.keyframes: adding, moving, deleting keys and their interpolation, as designs the loader takes."""
from dataclasses import replace
from pathlib import Path

import pytest

import fogcore
from fogcore.keyframes import (KeyRef, adjacent_key_time, all_keys, delete_key, key_at, move_key, remove_key_at,
                               set_interpolation, set_key, set_wind_key, wind_key_at, zero_direction)

FIG10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"


def reloaded(design):
    again = fogcore.loads(fogcore.dumps(design))
    assert again == design
    return again


def test_set_key_adds_changes_and_removes():
    d = fogcore.load(FIG10)
    a = reloaded(set_key(d, "/terms/1/weight", 5.0, 0.004))
    assert a.animation.tracks[-1].target == "/terms/1/weight" and a.at(5.0).terms[1].weight == 0.004
    b = reloaded(set_key(a, "/terms/1/weight", 12.0, 0.001))
    assert [k.t for k in b.animation.tracks[-1].keys] == [5.0, 12.0]
    assert b.at(8.5).terms[1].weight == pytest.approx(0.0025)
    c = set_key(b, "/terms/1/weight", 5.0, 0.003)                 # the key at 5 s changed, not a third
    assert [k.value for k in c.animation.tracks[-1].keys] == [0.003, 0.001]
    assert key_at(c, "/terms/1/weight", 12.0) == KeyRef("track", 2, 1)
    assert remove_key_at(remove_key_at(c, "/terms/1/weight", 5.0), "/terms/1/weight", 12.0) == d
    vector = reloaded(set_key(d, "/fog_color", 30.0, [0.1, 0.2, 0.3]))
    assert vector.animation.duration == 30.0          # lengthened to hold the key


def test_in_a_loop_the_keys_at_0_and_at_the_duration_change_together():
    """Figure 10's tracks loop over 20 s with equal keys at 0 s and 20 s (one moment of the loop): a key
    set at 0 s left the one at 20 s as it was, so the loop jumped where it starts again."""
    d = fogcore.load(FIG10)
    for t in (0.0, 20.0):
        keyed = reloaded(set_key(d, "/terms/5/weight", t, 0.05))
        assert [(k.t, k.value) for k in keyed.animation.tracks[1].keys] == [(0.0, 0.05), (10.0, 0.035), (20.0, 0.05)]
        assert keyed.at(19.999999).terms[5].weight == pytest.approx(keyed.at(0.0).terms[5].weight, abs=1e-7)
    once = set_key(fogcore.from_dict({**fogcore.to_dict(d), "animation": {**fogcore.to_dict(d)["animation"],
                                                                          "loop": False}}), "/terms/5/weight", 0.0, 0.05)
    assert [k.value for k in once.animation.tracks[1].keys] == [0.05, 0.035, 0.02]     # no loop: the key alone


def test_first_key_makes_an_animation():
    d = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 1}]})
    keyed = reloaded(set_key(d, "/terms/0/weight", 2.0, 3.0))
    assert keyed.animation.duration == 10.0 and not keyed.animation.loop


def test_move_keeps_keys_in_order_and_interpolation_changes():
    d = fogcore.load(FIG10)
    ref = KeyRef("track", 0, 1)                        # control at 10 s, between 0 and 20
    assert move_key(d, ref, 14.0).animation.tracks[0].keys[1].t == 14.0
    assert move_key(d, ref, 99.0).animation.tracks[0].keys[1].t == pytest.approx(20.0 - 1e-3)
    assert move_key(d, KeyRef("track", 0, 0), -5.0).animation.tracks[0].keys[0].t == 0.0
    reloaded(move_key(fogcore.load(FIG10), KeyRef("wind", -1, 2), 1e9))     # within the format's times
    reloaded(move_key(d, ref, 99.0))
    stepped = reloaded(set_interpolation(d, 1, "step"))
    assert stepped.at(9.9).terms[5].weight == 0.02
    with pytest.raises(ValueError):
        set_interpolation(d, 1, "cubic")


def test_a_key_before_0_moves_from_where_it_is():
    """A track's key at -4 s (the format takes it, the strip shows it) jumped to 0 s as soon as it was
    dragged, since a track's key stopped at 0: a key already before 0 moves freely now, one after 0
    still stops at 0."""
    raw = fogcore.to_dict(fogcore.load(FIG10))
    raw["animation"]["tracks"][1]["keys"][0]["t"] = -4.0
    d = fogcore.from_dict(raw)
    first = KeyRef("track", 1, 0)
    assert move_key(d, first, -3.9).animation.tracks[1].keys[0].t == -3.9
    assert move_key(d, first, -6.0).animation.tracks[1].keys[0].t == -6.0
    assert reloaded(move_key(d, first, -1e9)).animation.tracks[1].keys[0].t == -1e5
    assert move_key(d, KeyRef("track", 0, 0), -1.0).animation.tracks[0].keys[0].t == 0.0


def test_wind_keys():
    d = fogcore.load(FIG10)
    assert [r for r, _t in all_keys(d)][:3] == [KeyRef("wind", -1, j) for j in range(3)]
    a = reloaded(set_wind_key(d, 4.0, (1.0, 0.0, 0.0)))
    assert [k.t for k in a.wind.keys] == [0.0, 4.0, 8.0, 16.0]
    assert list(a.wind.velocity_at(4.0)) == [1.0, 0.0, 0.0]
    assert wind_key_at(a, 4.0) == KeyRef("wind", -1, 1)
    assert reloaded(move_key(a, KeyRef("wind", -1, 1), 6.0)).wind.keys[1].t == 6.0
    only = fogcore.Wind(keys=(fogcore.WindKey(0.0, (2.0, 0.0, 1.0)),))
    calm = delete_key(fogcore.FogDesign(wind=only), KeyRef("wind", -1, 0))
    assert calm.wind.keys == () and calm.wind.velocity == (2.0, 0.0, 1.0)   # it keeps blowing
    assert delete_key(d, KeyRef("track", 1, 0)).animation.tracks[1].keys[0].t == 10.0


def test_adjacent_key_time_goes_to_the_keys_where_the_fog_reads_them():
    """Previous / next key: of one track, of the wind, or of every key; in a loop a track's keys repeat
    every duration (never before 0 s), the wind's do not."""
    design = fogcore.load(FIG10)
    wall = design.animation.tracks[0].target          # keys at 0, 10, 20 s of a 20 s loop; wind at 0, 8, 16 s
    assert [adjacent_key_time(design, 5.0, s) for s in (1, -1)] == [8.0, 0.0]
    assert [adjacent_key_time(design, 5.0, s, wall) for s in (1, -1)] == [10.0, 0.0]
    assert [adjacent_key_time(design, 5.0, s, "wind") for s in (1, -1)] == [8.0, 0.0]
    assert adjacent_key_time(design, 0.0, -1) is None                     # the first key: nothing before
    assert [adjacent_key_time(design, 25.0, s, wall) for s in (1, -1)] == [30.0, 20.0]   # the second loop
    assert [adjacent_key_time(design, 20.0, s, wall) for s in (1, -1)] == [30.0, 10.0]
    assert adjacent_key_time(design, 25.0, 1, "wind") is None             # the wind does not loop
    still = replace(design, animation=replace(design.animation, loop=False))
    assert adjacent_key_time(still, 20.0, 1, wall) is None and adjacent_key_time(still, 25.0, -1, wall) == 20.0


def test_zero_direction_finds_neighbouring_keys_that_point_opposite_ways():
    """Keyed (1, 0, 0) at 0 s and (-1, 0, 0) at 10 s, the cosine's direction is (0, 0, 0) at 5 s and
    ``at(5)`` refuses the time: found, with the two keys' times; a step track jumps, and is fine."""
    d = fogcore.load(FIG10)                                    # term 1: a cosine
    assert zero_direction(d) is None
    a = set_key(d, "/terms/1/direction", 0.0, (1.0, 0.0, 0.0))
    assert zero_direction(set_key(a, "/terms/1/direction", 10.0, (-1.0, 0.2, 0.0))) is None   # turned a little
    b = set_key(a, "/terms/1/direction", 10.0, (-2.0, 0.0, 0.0))                               # opposite, longer
    assert zero_direction(b) == ("/terms/1/direction", 0.0, 10.0)
    with pytest.raises(fogcore.DesignError, match="zero direction"):
        b.at(10.0 / 3)                                        # 1 - 3 s: zero at a third of the way
    i = next(i for i, tr in enumerate(b.animation.tracks) if tr.target == "/terms/1/direction")
    assert zero_direction(set_interpolation(b, i, "step")) is None


def test_a_key_moved_at_a_frame_rate_lands_on_a_whole_frame_between_its_neighbours():
    """Dragged on the strip a key landed at any time (11.9608 s). At ``fps`` it lands on the nearest
    whole frame, k / fps s, still before its neighbours, at or after 0 s and within +-1e5 s."""
    d = fogcore.load(FIG10)
    ref = KeyRef("track", 0, 1)                        # control at 10 s, between 0 and 20
    assert move_key(d, ref, 11.9608, fps=24).animation.tracks[0].keys[1].t == 287 / 24       # 11.9583 s
    assert move_key(d, ref, 11.9608, fps=29.97).animation.tracks[0].keys[1].t == 358 / 29.97
    assert move_key(d, ref, 11.9608).animation.tracks[0].keys[1].t == 11.9608                 # no rate: free
    assert move_key(d, ref, 99.0, fps=24).animation.tracks[0].keys[1].t == 479 / 24           # the frame before 20 s
    assert move_key(d, ref, -3.0, fps=24).animation.tracks[0].keys[1].t == 1 / 24             # the frame after 0 s
    assert move_key(d, KeyRef("track", 0, 0), -0.4, fps=24).animation.tracks[0].keys[0].t == 0.0
    assert reloaded(move_key(d, KeyRef("wind", -1, 2), 1e9, fps=24)).wind.keys[2].t == 1e5
    raw = fogcore.to_dict(d)
    raw["animation"]["tracks"][0]["keys"][0]["t"] = 19.98                 # no whole frame between 19.98 and 20 s
    raw["animation"]["tracks"][0]["keys"][1]["t"] = 19.99
    close = fogcore.from_dict(raw)
    assert move_key(close, ref, 5.0, fps=24).animation.tracks[0].keys[1].t == 19.98 + 1e-3    # held as without
    assert move_key(close, ref, 30.0, fps=24).animation.tracks[0].keys[1].t == 20.0 - 1e-3
