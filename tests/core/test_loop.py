"""fogcore.loop: the wind (or duration) with which the fog at t = T is the fog at t = 0."""
from pathlib import Path

import numpy as np
import pytest

import fogcore
from fogcore.loop import loop_mismatch, plan_loop

SCENES = Path(__file__).resolve().parents[2] / "scenes"
FIG10 = SCENES / "fig10-bridge-wind.json"


def design(terms, wind):
    return fogcore.from_dict({"format": "fogdesign", "version": 1, "wind": wind, "terms": terms})


# periods along the wind: cosine x 6, cosine z 4, polynomial x 2*3 = 6; D(10) = (20, 0, 10):
# phases 10/3, 2.5, 10/3 -> whole at a speed factor of 1.2 (4, 3, 4) and at no factor nearer 1.
COMMENSURATE = [
    {"type": "constant", "weight": 0.002},
    {"type": "cosine", "weight": 0.004, "direction": [1, 0, 0], "wavelength": 6.0},
    {"type": "cosine", "weight": 0.003, "direction": [0, 0, 1], "wavelength": 4.0, "phase": 0.7},
    {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 3.0, "control": [0.1, 1.0, 0.3, 0.0]},
    {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.2},          # wind without y: loops
    {"type": "point", "weight": 0.5, "center": [3, 1, 2], "c": 1, "d": 0.1, "wind": 0.0},   # does not move
]
POINTS = np.random.default_rng(3).uniform((-60, -2, -60), (60, 20, 60), (400, 3))


def test_speed_mode_finds_the_nearest_exact_factor_and_the_density_loops():
    d = design(COMMENSURATE, {"velocity": [2.0, 0.0, 1.0]})
    assert loop_mismatch(d, POINTS, duration=10.0) > 1e-3           # as it is, the fog jumps
    plan = plan_loop(d, 10.0, "speed")
    assert plan.scale == pytest.approx(1.2, rel=1e-12) and plan.duration == 10.0
    assert plan.phase_error < 1e-9 and plan.seamless() and plan.blockers == ()
    looped = plan.apply(d)
    assert looped.animation.duration == 10.0 and looped.animation.loop
    np.testing.assert_allclose(looped.wind.velocity, [2.4, 0.0, 1.2])
    assert loop_mismatch(looped, POINTS) < 1e-14
    assert loop_mismatch(looped) < 1e-14           # the default random points


def test_duration_mode_keeps_the_wind():
    d = design(COMMENSURATE, {"velocity": [2.0, 0.0, 1.0]})
    plan = plan_loop(d, 10.0, "duration")
    assert plan.duration == pytest.approx(12.0, rel=1e-12) and plan.scale == 1.0 and plan.wind == d.wind
    assert loop_mismatch(plan.apply(d), POINTS) < 1e-14


def test_keyed_wind_plan_is_the_best_of_a_brute_force_scan():
    """Speed and duration searched through finely: nothing in the range misses whole periods by less."""
    wind = {"velocity": [1, 0, 0], "keys": [{"t": 0, "velocity": [1.0, 0.0, 0.5]}, {"t": 3, "velocity": [4.0, 0.0, 0.0]},
                                            {"t": 7, "velocity": [0.5, 0.0, 1.0]}]}
    d = design([{"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 7.0},
                {"type": "polynomial", "weight": 0.02, "axes": [[0, 0, 1]], "half_width": 2.5,
                 "control": [0.0, 1.0, 0.0], "wind": 0.5}], wind)
    w = fogcore.Wind(keys=d.wind.keys)

    def miss(displacement):
        phases = np.array([displacement[0] / 7.0, 0.5 * displacement[2] / 5.0])
        return np.max(np.abs(phases - np.round(phases)))

    speed, duration = plan_loop(d, 8.0, "speed"), plan_loop(d, 8.0, "duration")
    scan_speed = min(miss(c * w.displacement(8.0)) for c in np.linspace(0.5, 2.0, 60001))
    scan_duration = min(miss(w.displacement(t)) for t in np.linspace(4.0, 16.0, 60001))
    assert speed.phase_error == pytest.approx(miss(speed.wind.displacement(8.0)), abs=1e-12)
    assert duration.phase_error == pytest.approx(miss(w.displacement(duration.duration)), abs=1e-12)
    assert speed.phase_error <= scan_speed + 1e-12 and duration.phase_error <= scan_duration + 1e-12
    before = loop_mismatch(d, POINTS, duration=8.0)
    assert loop_mismatch(speed.apply(d), POINTS) < before and loop_mismatch(duration.apply(d), POINTS) < before


def test_single_cosine_with_keyed_wind_loops_exactly_by_duration():
    wind = {"velocity": [0, 0, 0], "keys": [{"t": 0, "velocity": [1.0, 0.0, 0.0]}, {"t": 5, "velocity": [3.0, 0.0, 0.0]}]}
    d = design([{"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 7.0, "phase": 0.3}], wind)
    plan = plan_loop(d, 6.0, "duration")
    # D(T) = 7 n: D(5) = 10, then 3/s: T = 5 + (14 - 10) / 3
    assert plan.duration == pytest.approx(5 + 4 / 3, rel=1e-12)
    assert loop_mismatch(plan.apply(d), POINTS) < 1e-14


def test_terms_that_cannot_loop_are_named():
    d = design([
        {"type": "point", "name": "lamp", "weight": 0.5, "center": [3, 1, 2], "c": 1, "d": 0.1},
        {"type": "gaussian", "weight": 0.5, "center": [3, 1, 2], "sigma": 3.0},
        {"type": "sphere", "weight": 0.5, "center": [3, 1, 2], "radius": 2.0, "c": 1, "d": 0.1},
        {"type": "line", "name": "along", "weight": 0.5, "point": [0, 1, 0], "direction": [4, 1, 0], "c": 1, "d": 1},
        {"type": "line", "name": "across", "weight": 0.5, "point": [0, 1, 0], "direction": [0, 0, 1], "c": 1, "d": 1},
        {"type": "line", "name": "segment", "weight": 0.5, "point": [0, 1, 0], "direction": [1, 0, 0], "length": 4,
         "c": 1, "d": 1},
        {"type": "height", "name": "mist", "weight": 0.02, "base": 0.0, "falloff": 0.2},
        {"type": "polynomial", "name": "box", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 3.0,
         "control": [0.0, 1.0, 0.0], "tiling": "none"},
        {"type": "polynomial", "name": "box across", "weight": 0.01, "axes": [[0, 0, 1]], "half_width": 3.0,
         "control": [0.0, 1.0, 0.0], "tiling": "none"},
        {"type": "gaussian", "name": "still", "weight": 0.5, "center": [3, 1, 2], "sigma": 3.0, "wind": 0.0},
    ], {"velocity": [2.0, 0.5, 0.0]})
    blockers = plan_loop(d, 10.0).blockers
    text = "\n".join(blockers)
    assert len(blockers) == 7, text
    for name in ("'lamp' (point)", "term 1 (gaussian)", "term 2 (sphere)", "'across' (line)", "'segment' (line)",
                 "'mist' (height)", "'box' (polynomial)"):
        assert name in text
    for kept in ("'along'", "'box across'", "'still'"):      # these do come back (or do not move)
        assert kept not in text
    assert not plan_loop(d, 10.0).seamless()


def test_fig10_nearest_loop_and_its_check():
    d = fogcore.load(SCENES / "fig10-bridge-wind.json")
    before = loop_mismatch(d, POINTS)
    for mode in ("speed", "duration"):
        plan = plan_loop(d, 20.0, mode)
        assert plan.blockers == ()
        # its periods are not commensurate (a direction of (4, 0, 1) / sqrt 17): no exact loop, a near one
        assert 0 < plan.phase_error < 0.03
        assert loop_mismatch(plan.apply(d), POINTS) < before / 5
    assert plan_loop(d, 20.0, "duration").jumps            # its tracks are keyed to return at 20 s, not at T


def test_calm_wind_loops_at_any_duration_and_bad_arguments_fail():
    d = design(COMMENSURATE, {"velocity": [0, 0, 0]})
    plan = plan_loop(d, 3.0)
    assert plan.scale == 1.0 and plan.phase_error == 0.0 and plan.seamless()
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError):
            plan_loop(d, bad)
    with pytest.raises(ValueError, match="mode"):
        plan_loop(d, 3.0, "vector")


def test_a_plan_stays_within_the_formats_speeds_and_times():
    """Figure 10 blown at 9,000 m/s: the nearest loop of 7.3 s by speed scaled the wind by 1.93, to
    17,342 m/s, past the format's 1e4 m/s, so the editor's Make loop made a design that could not be
    saved or opened again; by duration, the nearest loop to 99,999.5 s was 100,002 s, past 1e5 s."""
    from fogcore.format_fields import MAX_SPEED, MAX_TIME

    raw = fogcore.to_dict(fogcore.load(FIG10))
    raw["wind"] = {"velocity": [9000.0, 0.0, 0.0]}
    fast = fogcore.from_dict(raw)
    for duration in (1.0, 7.3, 20.0):
        plan = plan_loop(fast, duration, "speed")
        assert plan.scale <= MAX_SPEED / 9000.0 and abs(plan.wind.velocity[0]) <= MAX_SPEED
        fogcore.loads(fogcore.dumps(plan.apply(fast)))                # it saves and opens again
    waves = design([{"type": "cosine", "weight": 0.004, "direction": [1, 0, 0], "wavelength": 7.0}],
                   {"velocity": [1.0, 0.0, 0.0]})             # loops every 7 s: 99,995 s and 100,002 s
    plan = plan_loop(waves, 99999.5, "duration")
    assert plan.duration == pytest.approx(99995.0) and plan.seamless()
    fogcore.loads(fogcore.dumps(plan.apply(waves)))


# one design per family the wind moves and brings back, wind (2, 0, 1)
ALONG_WIND = list(np.array([2.0, 0.0, 1.0]) / np.sqrt(5.0))
LOOPING_FAMILIES = {
    "cosine": {"type": "cosine", "weight": 0.004, "direction": [1, 0, 0], "wavelength": 6.0, "phase": 0.4},
    "oblique cosine": {"type": "cosine", "weight": 0.004, "direction": [0.6, 0, 0.8], "wavelength": 5.0},
    "polynomial": {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 3.0,
                   "offset": 0.7, "control": [0.1, 1.0, 0.3, 0.0]},
    "polynomial 2 axes": {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0, 1]],
                          "half_width": [3.0, 2.0], "control": [[0.1, 1.0, 0.3], [0.5, 0.0, 0.9]]},
    "polynomial 3 axes": {"type": "polynomial", "weight": 0.01, "axes": [[0.6, 0, 0.8], [0, 1, 0], [-0.8, 0, 0.6]],
                          "half_width": [2.5, 4.0, 1.25], "control": [[[0.1, 1.0], [0.3, 0.2]], [[0.5, 0.0], [0.9, 0.4]]]},
    "height": {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.2},
    "line along the wind": {"type": "line", "weight": 0.5, "point": [0, 3, 1], "direction": ALONG_WIND, "c": 1, "d": 0.2},
}
SEGMENTS = np.random.default_rng(4).uniform((-60, -2, -60), (60, 20, 60), (2, 200, 3))


def _frames_differ(d, fps: float) -> float:
    """The largest difference of density and optical depth between frame 0 of a recording of ``d``'s
    animation at ``fps`` and the frame one past its last (frame N, at N / fps s): what a GIF shows
    where it starts again."""
    from fogcore.render.recording import frame_count, frame_time

    after = frame_time(0.0, fps, frame_count(d.animation.duration, fps))
    return max(float(np.max(np.abs(d.density(POINTS, after) - d.density(POINTS, 0.0)))),
               float(np.max(np.abs(d.optical_depth(*SEGMENTS, after) - d.optical_depth(*SEGMENTS, 0.0)))))


@pytest.mark.parametrize("fps", [24, 25, 30])
@pytest.mark.parametrize("family", sorted(LOOPING_FAMILIES))
def test_a_loop_made_for_a_frame_rate_records_with_its_last_frame_joining_its_first(family, fps):
    """A loop of 7.3 s is 175.2 frames at 24 fps: a recording has 175 (frame k at k / fps), the
    frame after the last is at 7.2917 s, not at the loop's 7.3 s, so the GIF jumped back by a fifth
    of a frame's motion where it started again. Made for a frame rate, the loop is a whole number of
    frames and frame N is frame 0 (density and optical depth, the truth the renderer draws)."""
    d = design([LOOPING_FAMILIES[family]], {"velocity": [2.0, 0.0, 1.0]})
    plan = plan_loop(d, 7.3, "speed", fps=fps)
    assert plan.seamless() and round(plan.duration * fps) == plan.duration * fps
    assert _frames_differ(plan.apply(d), fps) < 1e-12


@pytest.mark.parametrize("fps", [24, 25])
def test_by_duration_only_frame_times_are_loops(fps):
    d = design(COMMENSURATE, {"velocity": [2.0, 0.0, 1.0]})
    plan = plan_loop(d, 10.0, "duration", fps=fps)                # 12 s: a whole number of frames at both
    assert plan.duration == 12.0 and plan.seamless() and _frames_differ(plan.apply(d), fps) < 1e-12
    wind = {"velocity": [0, 0, 0], "keys": [{"t": 0, "velocity": [1.0, 0.0, 0.0]}, {"t": 5, "velocity": [3.0, 0.0, 0.0]}]}
    keyed = design([{"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 7.0}], wind)
    plan = plan_loop(keyed, 6.0, "duration", fps=fps)
    # D(T) = 14 at 5 + 4/3 s: 152 frames at 24 fps, 158.33 at 25; there the next loop, D = 28 at 11 s
    assert plan.duration == pytest.approx({24: 5 + 4 / 3, 25: 11.0}[fps], rel=1e-12)
    assert plan.duration * fps == round(plan.duration * fps) and plan.seamless()
    assert _frames_differ(plan.apply(keyed), fps) < 1e-12


def test_the_periods_are_those_the_tracks_give_where_the_loop_starts():
    """The plan read the file's wind factor and tile size while tracks keyed them (to 0.5 and 2.0, the
    values of the whole loop): it said 'seamless' for a loop whose fog jumped by 5e-3 where it began
    again. The periods are the terms' at 0 s, where the tracks are when the loop comes round."""
    raw = {"format": "fogdesign", "version": 1, "wind": {"velocity": [2.0, 0.0, 1.0]}, "terms": [
        {"type": "cosine", "weight": 0.004, "direction": [1, 0, 0], "wavelength": 5.0},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 3.0, "control": [0.1, 1.0, 0.3, 0.0]}],
        "animation": {"duration": 10.0, "loop": True, "tracks": [
            {"target": "/terms/0/wind", "keys": [{"t": 0, "value": 0.5}, {"t": 10, "value": 0.5}]},
            {"target": "/terms/1/half_width", "keys": [{"t": 0, "value": [2.0]}, {"t": 10, "value": [2.0]}]}]}}
    d = fogcore.from_dict(raw)
    for mode in ("speed", "duration"):
        plan = plan_loop(d, 10.0, mode)
        assert plan.seamless(), mode
        assert loop_mismatch(plan.apply(d), POINTS) < 1e-14, mode
    raw["terms"][1]["wind"] = 0.0                               # a point the tracks carry with the wind
    raw["terms"].append({"type": "point", "weight": 0.5, "center": [3, 1, 2], "c": 1, "d": 0.1, "wind": 0.0})
    raw["animation"]["tracks"].append({"target": "/terms/2/wind", "keys": [{"t": 0, "value": 1.0}]})
    assert any("(point)" in line for line in plan_loop(fogcore.from_dict(raw), 10.0).blockers)
