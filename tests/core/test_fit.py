"""fit_to_scene: a design refitted to a scaled and moved scene is the same fog relative to the scene.

The truth is the definition of the fit: with x' = anchor' + s (x - anchor), the fitted design's
extinction at x' is the original's at x divided by s, so every optical depth and transmittance
along mapped segments is the original's (start, max and sky distances, wind and tracks included).
"""
import copy
import math

import numpy as np
import pytest
from samples import FULL

import fogcore
from fogcore.fit import SceneFit, SceneFrame, fit_to_scene

FROM = np.array([[-100.0, -2.0, -100.0], [100.0, 30.0, 100.0]])

ANIMATED = copy.deepcopy(FULL)
ANIMATED["animation"]["tracks"] += [
    {"target": "/terms/5/center", "keys": [{"t": 0, "value": [10, 2, -5]}, {"t": 6, "value": [-20, 8, 15]}]},
    {"target": "/terms/10/center/1", "keys": [{"t": 0, "value": 1.0}, {"t": 5, "value": 9.0}]},
    {"target": "/terms/10/sigma", "keys": [{"t": 0, "value": 4.0}, {"t": 5, "value": 9.0}]},
    {"target": "/terms/1/phase", "keys": [{"t": 0, "value": 0.5}, {"t": 7, "value": 4.0}]},
    {"target": "/terms/4/offset/1", "keys": [{"t": 0, "value": -2.0}, {"t": 7, "value": 12.0}]},
    {"target": "/terms/9/base", "keys": [{"t": 0, "value": 0.0}, {"t": 7, "value": 6.0}]},
    {"target": "/terms/6/d", "keys": [{"t": 0, "value": 0.1}, {"t": 7, "value": 0.02}]},
    {"target": "/max_distance", "keys": [{"t": 0, "value": 400.0}, {"t": 7, "value": 90.0}]},
    {"target": "/start_distance", "keys": [{"t": 0, "value": 2.0}, {"t": 7, "value": 30.0}]},
]


@pytest.mark.parametrize("scale, shift", [(1000.0, (5000.0, -40.0, -7000.0)), (0.001, (0.3, 0.1, -0.2)), (1.0, (0, 0, 0))])
def test_fitted_design_keeps_every_optical_depth(scale, shift):
    design = fogcore.from_dict(ANIMATED)
    anchor = np.array([0.0, -2.0, 0.0])
    to = (FROM - anchor) * scale + anchor + shift
    fitted = fit_to_scene(design, FROM, to)
    mapped = SceneFit.between(FROM, to)
    assert mapped.scale == pytest.approx([scale] * 3)
    rng = np.random.default_rng(1)
    a, b = rng.uniform(FROM[0], FROM[1], (400, 3)), rng.uniform(FROM[0], FROM[1], (400, 3))
    a[0] = b[0]  # a zero-length segment
    for t in (0.0, 2.5, 6.3, 11.0):
        k = design.density(a, t)
        assert np.allclose(fitted.density(mapped.point(a), t) * scale, k, rtol=1e-9, atol=1e-12 * np.abs(k).max())
        tau = design.optical_depth(a, b, t)
        assert np.allclose(fitted.optical_depth(mapped.point(a), mapped.point(b), t), tau, rtol=1e-9, atol=1e-9)
        f = design.transmittance(a, b, t)
        assert np.allclose(fitted.transmittance(mapped.point(a), mapped.point(b), t), f, atol=1e-9)
        assert f[0] == 1.0  # the zero-length segment, inside start_distance
        if t == 6.3:  # max_distance animated down to about 121: the longer segments are cut to 1 - max_opacity
            far = np.linalg.norm(b - a, axis=1) > design.at(t).max_distance
            assert far.sum() > 10 and np.all(f[far] == 1.0 - 0.95)


def test_fit_by_hand_point_height_distances_wind():
    """One term of each kind of field, worked out by hand: anchor (0, -2, 0) -> (10, 0, 10), s = 10."""
    design = fogcore.from_dict({
        "format": "fogdesign", "version": 1, "max_distance": 300.0, "sky_distance": 200.0, "start_distance": 1.0,
        "wind": {"velocity": [1.0, 0.0, 2.0]},
        "terms": [{"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.5, "d": 0.2},
                  {"type": "height", "weight": 0.02, "base": 3.0, "falloff": 0.5},
                  {"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 20.0, "phase": 0.0}]})
    to = (FROM - [0, -2, 0]) * 10 + [10, 0, 10]
    fitted = fit_to_scene(design, FROM, to)
    point, height, cosine = fitted.terms
    assert point.center == pytest.approx((110.0, 40.0, -40.0)) and point.c == 1.5
    assert point.d == pytest.approx(0.002) and point.weight == pytest.approx(0.005)
    assert height.base == pytest.approx(50.0) and height.falloff == pytest.approx(0.05)
    assert cosine.wavelength == pytest.approx(200.0)
    # cos(2 pi x / 20) at x = 0 is 1: at the mapped x' = 10 it must be 1 too
    assert math.cos(2 * math.pi / 200.0 * 10.0 + cosine.phase) == pytest.approx(1.0)
    assert (fitted.max_distance, fitted.sky_distance, fitted.start_distance) == pytest.approx((3000.0, 2000.0, 10.0))
    assert fitted.wind.velocity == pytest.approx((10.0, 0.0, 20.0))


EXACT_FAMILIES = copy.deepcopy(ANIMATED)
EXACT_FAMILIES["terms"] = [t for t in FULL["terms"] if t["type"] in ("constant", "cosine", "polynomial", "height")]
EXACT_FAMILIES["animation"]["tracks"] = [
    {"target": "/terms/1/phase", "keys": [{"t": 0, "value": 0.5}, {"t": 7, "value": 4.0}]},
    {"target": "/terms/4/offset/1", "keys": [{"t": 0, "value": -2.0}, {"t": 7, "value": 12.0}]},
    {"target": "/terms/5/base", "keys": [{"t": 0, "value": 0.0}, {"t": 7, "value": 6.0}]},
    {"target": "/terms/5/falloff", "keys": [{"t": 0, "value": 0.15}, {"t": 7, "value": 0.5}]},
    {"target": "/terms/2/wavelength", "keys": [{"t": 0, "value": 20.0}, {"t": 7, "value": 8.0}]},
]


def test_a_flatter_scene_keeps_the_layered_families_exactly():
    """To a scene 50 times wider but only 5 times higher: x' = anchor' + diag(50, 5, 50)(x - anchor).
    Constant, cosine, polynomial and height densities are K(x) / 50 at the mapped points (tilted layers
    stay on the same features of the scene), so optical depths along mapped horizontal segments are
    unchanged (the visibility relative to the scene's width)."""
    design = fogcore.from_dict(EXACT_FAMILIES)
    anchor = np.array([0.0, -2.0, 0.0])
    to = (FROM - anchor) * [50.0, 5.0, 50.0] + [300.0, 10.0, -20.0]
    fit = SceneFit.between(FROM, to)
    assert fit.scale == pytest.approx([50.0, 5.0, 50.0])
    fitted = fit_to_scene(design, FROM, to)
    rng = np.random.default_rng(2)
    a, b = rng.uniform(FROM[0], FROM[1], (300, 3)), rng.uniform(FROM[0], FROM[1], (300, 3))
    for t in (0.0, 3.1, 6.3):
        k = design.density(a, t)
        assert np.allclose(fitted.density(fit.point(a), t) * 50.0, k, rtol=1e-9, atol=1e-12 * np.abs(k).max())
        horizontal = b.copy()
        horizontal[:, 1] = a[:, 1]
        assert np.allclose(fitted.optical_depth(fit.point(a), fit.point(horizontal), t),
                           design.optical_depth(a, horizontal, t), rtol=1e-9, atol=1e-9)


def test_radial_terms_stay_round_over_a_flatter_scene():
    design = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [
        {"type": "gaussian", "weight": 0.04, "center": [3, 1, 2], "sigma": 4.0},
        {"type": "line", "weight": 0.02, "point": [5, 0, 0], "direction": [1, 1, 0], "length": 10.0, "c": 1, "d": 0.1}]})
    to = (FROM - [0, -2, 0]) * [50.0, 5.0, 50.0]
    gaussian, line = fit_to_scene(design, FROM, to).terms
    assert gaussian.center == pytest.approx((150.0, 15.0, 100.0))  # (3, 1 + 2, 2) * (50, 5, 50): floor at 0
    assert gaussian.sigma == pytest.approx(200.0) and gaussian.weight == pytest.approx(0.04 / 50)
    end = np.array([5, 0, 0]) + 10 * np.array([1, 1, 0]) / math.sqrt(2)  # the segment's far end, mapped
    mapped_end = (end - [0, -2, 0]) * [50, 5, 50]
    assert np.allclose(np.array(line.point) + line.length * np.array(line.direction), mapped_end)
    assert line.d == pytest.approx(0.1 / 2500)


def test_fit_to_the_same_bounds_is_the_identity():
    design = fogcore.from_dict(ANIMATED)
    assert fogcore.dumps(fit_to_scene(design, FROM, FROM)) == fogcore.dumps(design)


def test_frame_refuses_a_box_without_size():
    with pytest.raises(ValueError, match="no size"):
        SceneFrame.of([[1, 2, 3], [1, 2, 3]])
    with pytest.raises(ValueError, match="not finite"):
        SceneFrame.of([[0, 0, 0], [np.inf, 1, 1]])
