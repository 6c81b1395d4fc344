"""fit_design (Design > Fit to Scene): a fit read from the design's own extent, so fitting twice is fitting once.

The truth: the definition in fogcore/fit.py. A design fits a scene when its positioned parts lie in
the scene's frame box (within a quarter of its size) and span between a twentieth of it and the box
plus those margins; fit_design returns such a design itself, and maps any other by the similarity
that makes its extent fill the box on its tighter group (horizontal centre to centre, lowest height
to the floor). Tolerances: fitting twice is exact (the very object comes back); maps composed from
float arithmetic agree with a direct map to 1e-9 relative.
"""
import math
from pathlib import Path

import numpy as np
import pytest
from samples import FULL

import fogcore
from fogcore.fit import SceneFrame, design_fit, fit_design
from fogcore.fit_extent import FogExtent
from fogcore.presets import PRESETS, instantiate
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
BUNDLED_DESIGNS = sorted(p for p in (ROOT / "scenes").glob("*.json") if "format" in p.read_text(encoding="utf-8"))
SCENES = {
    **{p.stem: load_scene(p).bounds for p in (ROOT / "scenes" / "countryside.json", ROOT / "scenes" / "bridge.json")},
    "tabletop": np.array([[-0.1, -0.006, -0.1], [0.1, 0.07, 0.1]]),         # 20 cm board, things 7 cm high
    "far town": np.array([[48000.0, 10.0, -1000.0], [52000.0, 80.0, 3000.0]]),  # 4 km, far from the origin
    "tower": np.array([[2.0, 0.0, 2.0], [12.0, 150.0, 12.0]]),              # taller than wide
}


def designs():
    found = {p.name: fogcore.load(p) for p in BUNDLED_DESIGNS}
    found.update({f"preset {name}": p.design() for name, p in PRESETS.items()})
    found["samples.FULL (tracks, wind keys)"] = fogcore.from_dict(FULL)
    return found


DESIGNS = designs()


def close(a: fogcore.FogDesign, b: fogcore.FogDesign, rtol=1e-9) -> bool:
    """Every number of the two complete documents equal to ``rtol`` of the larger (``rtol`` 1e-3 times the
    largest magnitude of the document as an absolute floor, for values that cancel to about 0); a cosine's
    phase modulo 2 pi (the fit keeps it in one turn's remainder of the shift, a turn apart by path)."""
    da, db = fogcore.to_dict(a, complete=True), fogcore.to_dict(b, complete=True)
    numbers = []

    def walk(x, y, key=None):
        if isinstance(x, dict):
            return x.keys() == y.keys() and all(walk(x[k], y[k], k) for k in x)
        if isinstance(x, list):
            return len(x) == len(y) and all(walk(u, v, key) for u, v in zip(x, y))
        if key == "phase":
            return abs(math.remainder(x - y, 2.0 * math.pi)) < 1e-9
        if isinstance(x, float) or isinstance(y, float):
            numbers.append((float(x), float(y)))
            return True
        return x == y

    if not walk(da, db):
        return False
    scale = max((abs(v) for pair in numbers for v in pair), default=1.0)
    return all(math.isclose(x, y, rel_tol=rtol, abs_tol=rtol * 1e-3 * scale) for x, y in numbers)


def test_the_bundled_designs_are_found():
    assert {p.name for p in BUNDLED_DESIGNS} >= {"default.json", "fig10-bridge-wind.json", "mix16.json"}


@pytest.mark.parametrize("scene", SCENES)
@pytest.mark.parametrize("name", DESIGNS)
def test_fitting_twice_is_fitting_once(name, scene):
    once = fit_design(DESIGNS[name], SCENES[scene])
    assert design_fit(once, SCENES[scene]) is None
    assert fit_design(once, SCENES[scene]) is once


@pytest.mark.parametrize("name", DESIGNS)
def test_a_fitted_design_fills_the_scene_on_its_tighter_side(name):
    """Over the tabletop every bundled design (metres) is far too large: after the fit its extent is the
    scene's width or height exactly, centred on the scene and standing on its floor."""
    bounds = SCENES["tabletop"]
    frame = SceneFrame.of(bounds)
    assert design_fit(DESIGNS[name], bounds) is not None
    extent = FogExtent.of(fit_design(DESIGNS[name], bounds))
    (width, _), (height, _) = extent.horizontal_size(), extent.vertical_size()
    ratios = [size / scene for size, scene in ((width, frame.width), (height, frame.height)) if size]
    assert max(ratios) == pytest.approx(1.0, rel=1e-12)
    x, y, z = extent.intervals
    if x is not None:
        assert (x[0] + x[1]) / 2 == pytest.approx(frame.anchor[0], abs=1e-12)
    if y is not None:
        assert y[0] == pytest.approx(frame.anchor[1], abs=1e-12)


@pytest.mark.parametrize("scene", ["countryside", "bridge"])
@pytest.mark.parametrize("name", [p.name for p in BUNDLED_DESIGNS] + [f"preset {n}" for n in PRESETS])
def test_a_design_made_for_the_bundled_scenes_already_fits_them(name, scene):
    assert fit_design(DESIGNS[name], SCENES[scene]) is DESIGNS[name]


@pytest.mark.parametrize("scene", SCENES)
def test_a_preset_made_for_a_scene_already_fits_it(scene):
    """``fogdesign new --preset P --scene S`` then Design > Fit to Scene over S changes nothing."""
    for name in PRESETS:
        made = instantiate(name, SCENES[scene])
        assert fit_design(made, SCENES[scene]) is made, name


MOVED_BY_BOTH = [name for name, d in DESIGNS.items()
                 if design_fit(d, SCENES["far town"]) and design_fit(fit_design(d, SCENES["tabletop"]), SCENES["far town"])]


def test_most_designs_are_moved_by_both_fits():
    """The designs with a horizontal place: all but those holding only patterns, haze and layers
    across (fig6, fig7, sea-fog-bank's slab is diagonal, city-haze), which fit any scene horizontally."""
    assert len(MOVED_BY_BOTH) == len(DESIGNS) - 4


@pytest.mark.parametrize("name", MOVED_BY_BOTH)
def test_fitting_to_one_scene_then_another_is_fitting_to_the_other(name):
    """Where both fits move the design (it fits neither the tabletop nor the far town as it is, nor the far
    town once on the tabletop), similarities compose: the two steps are the one."""
    a, b = SCENES["tabletop"], SCENES["far town"]
    assert close(fit_design(fit_design(DESIGNS[name], a), b), fit_design(DESIGNS[name], b))


@pytest.mark.parametrize("second", SCENES)
@pytest.mark.parametrize("first", SCENES)
def test_whatever_came_first_the_last_fit_fits(first, second):
    """What holds for any two scenes: the design fitted to A then B fits B (it may differ from the design
    fitted to B directly when the A-fitted one already fits B, and is then left alone)."""
    for design in DESIGNS.values():
        assert design_fit(fit_design(fit_design(design, SCENES[first]), SCENES[second]), SCENES[second]) is None


def test_extent_by_hand():
    design = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [
        {"type": "gaussian", "weight": 0.04, "center": [3, 1, 2], "sigma": 4.0},
        {"type": "line", "weight": 0.02, "point": [5, 0, 0], "direction": [1, 0, 0], "length": 10.0, "c": 1, "d": 0.25},
        {"type": "line", "weight": 0.02, "point": [0, 7, 40], "direction": [1, 0, 0], "c": 1, "d": 0.25},
        {"type": "polynomial", "weight": 0.1, "axes": [[0, 1, 0]], "half_width": 3.0, "offset": 1.0, "tiling": "none",
         "control": [1, 0]},
        {"type": "polynomial", "weight": 0.1, "axes": [[1, 0, -1]], "half_width": 80.0, "offset": 65.0,
         "tiling": "none", "control": [1, 0]},
        {"type": "height", "weight": 0.02, "base": -4.0, "falloff": 0.1},
        {"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 55.0, "phase": 0.0},
        {"type": "point", "weight": 0.5, "center": [900, 900, 900], "c": 1, "d": 1, "enabled": False},
    ]})
    extent = FogExtent.of(design)
    r = 4.0 * math.sqrt(2.0 * math.log(2.0))  # the gaussian's half-density radius
    x, y, z = extent.intervals
    assert x == pytest.approx((min(3 - r, 5 - 2.0), 15 + 2.0))   # the segment's ends +- sqrt(c / d) = 2
    assert z == pytest.approx((min(2 - r, -2.0), 40 + 2.0))      # the infinite line along x bounds z only
    assert y == pytest.approx((-4.0, 7.0))  # the slab -2..4, the height fog -4..6, centres 1 and 7; disabled: out
    assert extent.horizontal_period == 55.0 and extent.vertical_period is None
    assert extent.horizontal_size() == (pytest.approx(40.0 + r), True)  # z: 2 - r .. 42


def test_a_three_axis_tile_is_its_box_and_a_pattern_its_period():
    tile = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [
        {"type": "polynomial", "weight": 0.1, "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "half_width": [2, 3, 4],
         "offset": [10, 20, 30], "tiling": "none", "control": [[[1, 0], [0, 0]], [[0, 0], [0, 1]]]}]})
    assert FogExtent.of(tile).intervals == ((8, 12), (17, 23), (26, 34))
    pattern = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [
        {"type": "polynomial", "weight": 0.1, "axes": [[0, 1, 0]], "half_width": 5.0, "control": [1, 0, 1]},
        {"type": "cosine", "weight": 0.01, "direction": [0.2, 1, 0], "wavelength": 4.0, "phase": 0.0}]})
    extent = FogExtent.of(pattern)
    assert extent.intervals == (None, None, None) and extent.vertical_size() == (10.0, False)
    # a pattern far finer than the scene still fits (it is a texture, not something to blow up) ...
    assert fit_design(pattern, SCENES["countryside"]) is pattern
    # ... one far coarser is scaled down until its period spans the scene, about the origin
    fitted = fit_design(pattern, [[0, 0, 0], [0.2, 0.001, 0.2]])
    assert fitted.terms[0].half_width == (pytest.approx(0.001),)  # H = max(0.001, W / 100) = 0.002


def test_a_design_with_nothing_to_fit_is_left_alone():
    haze = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 0.01}]})
    assert fit_design(haze, SCENES["tabletop"]) is haze


def test_a_tiny_design_is_scaled_up_and_a_far_one_moved_over():
    small = fit_design(DESIGNS["default.json"], SCENES["tabletop"])
    back = fit_design(small, SCENES["countryside"])   # 20 cm of fog over a 200 m valley: under a twentieth
    assert back is not small and design_fit(back, SCENES["countryside"]) is None
    moved = fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [
        {"type": "gaussian", "weight": 0.04, "center": [3000, 5, 0], "sigma": 30.0}]})
    on = fit_design(moved, SCENES["countryside"]).terms[0]
    assert on.center[0] == pytest.approx(0.0, abs=1e-9) and on.center[1] == pytest.approx(-1.848, abs=1e-6)


def test_a_max_distance_under_the_scenes_width_is_noted():
    """The note is for a view shorter than the scene is wide (W, the frame's width), not as wide."""
    from fogcore.fit import short_view_note

    design = fogcore.load(ROOT / "scenes" / "fig8-point-potentials.json")     # max distance 1000
    wide = np.array([[0.0, 0.0, 0.0], [1000.0, 10.0, 400.0]])
    assert short_view_note(design, wide) is None                     # exactly as wide: the far side is seen
    wider = wide * [1.0, 1.0, 1.0] + [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    assert short_view_note(design, wider) == (
        "its max distance (1000) is under the scene's width (1001), so everything farther is fully fogged: "
        "raise Max distance in the Fog settings if that is not meant")
