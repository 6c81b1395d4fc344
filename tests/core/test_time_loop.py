"""Tracks at and between their keys for each interpolation, with and without loop; D(t) of random
keyed winds against numerical integration of the velocity."""
import numpy as np
import pytest
from scipy.integrate import quad

import fogcore
from fogcore.wind import Wind, WindKey

KEYS = [(0.5, 1.0), (2.0, 4.0), (3.5, -2.0)]     # (t, weight): keys inside a loop of 5 s


def weight_design(interpolation, loop):
    return fogcore.from_dict({
        "format": "fogdesign", "version": 1,
        "animation": {"duration": 5.0, "loop": loop, "tracks": [
            {"target": "/terms/0/weight", "interpolation": interpolation,
             "keys": [{"t": t, "value": v} for t, v in KEYS]}]},
        "terms": [{"type": "constant", "weight": 0.0}]})


def by_hand(interpolation, t):
    """The format's rule, written out: first value before, last after, a + (b - a) s(u) between."""
    ts, vs = zip(*KEYS)
    if t <= ts[0]:
        return vs[0]
    if t >= ts[-1]:
        return vs[-1]
    i = max(j for j in range(len(ts)) if ts[j] <= t)
    u = (t - ts[i]) / (ts[i + 1] - ts[i])
    s = {"linear": u, "smooth": 3 * u * u - 2 * u ** 3, "step": 0.0}[interpolation]
    return vs[i] + (vs[i + 1] - vs[i]) * s


@pytest.mark.parametrize("interpolation", ["linear", "step", "smooth"])
@pytest.mark.parametrize("loop", [False, True])
def test_tracks_at_and_between_keys(interpolation, loop):
    design = weight_design(interpolation, loop)
    for t, v in KEYS:                                            # exactly the key's value at its time
        assert design.at(t).terms[0].weight == v
    for t in np.linspace(-1.0, 4.99, 37):                         # (a loop reads -1 s as 4 s)
        expected = by_hand(interpolation, t % 5.0 if loop else t)
        assert design.at(t).terms[0].weight == pytest.approx(expected, abs=1e-12), t
    for t in (0.7, 1.3, 2.9, 4.2):
        later = [design.at(t + n * 5.0).terms[0].weight for n in (1, 3)]
        if loop:                                                  # the tracks read t modulo the duration
            assert later == pytest.approx([by_hand(interpolation, t)] * 2, abs=1e-12)
        else:                                                     # after the last key the last value holds
            assert later == [KEYS[-1][1]] * 2


@pytest.mark.parametrize("seed", range(6))
def test_random_keyed_wind_displacement_is_the_integral_of_its_velocity(seed):
    rng = np.random.default_rng(seed)
    times = np.sort(rng.uniform(-5, 15, rng.integers(1, 6)))
    wind = Wind(keys=tuple(WindKey(float(t), tuple(rng.normal(0, 3, 3))) for t in times))
    velocity = lambda s: np.array([np.interp(s, times, [k.velocity[i] for k in wind.keys]) for i in range(3)])
    for t in rng.uniform(-12, 25, 5):
        expected = [quad(lambda s: velocity(s)[i], 0.0, t, points=list(times), limit=200, epsabs=1e-12)[0]
                    for i in range(3)]
        np.testing.assert_allclose(wind.displacement(t), expected, atol=1e-9)
    # and the design moves its terms by it: a gaussian's centre at wind * D(t)
    design = fogcore.from_dict({"format": "fogdesign", "version": 1,
                                "wind": {"velocity": [0, 0, 0], "keys": [{"t": k.t, "velocity": list(k.velocity)}
                                                                           for k in wind.keys]},
                                "terms": [{"type": "gaussian", "weight": 1.0, "center": [0, 0, 0], "sigma": 1.0,
                                           "wind": 0.5}]})
    centre = 0.5 * wind.displacement(7.0)
    assert design.density([centre], t=7.0)[0] == pytest.approx(1.0, abs=1e-12)
