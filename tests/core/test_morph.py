"""fogcore.morph: the tracks that carry design a into design b (the paper's shape interpolation)."""
import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import fogcore
from fogcore.morph import StructureError, morph, with_morph

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def still(path):
    design = fogcore.load(SCENES / path)
    return replace(design, animation=None)


def changed(design, edit):
    document = fogcore.to_dict(design)
    edit(document)
    return fogcore.from_dict(document)


def fig10_pair():
    a = still("fig10-bridge-wind.json")

    def edit(doc):
        doc["fog_color"] = [0.5, 0.55, 0.6]
        doc["sky_distance"] = 300.0
        doc["inscattering"]["strength"] = 0.2
        doc["terms"][1]["direction"] = [0.0, 0.0, 1.0]
        doc["terms"][1]["wavelength"] = 45.0
        doc["terms"][2]["phase"] = 2.5
        doc["terms"][4]["control"] = [0.3, 1.0, 0.1, 0.8, 0.0]
        doc["terms"][4]["offset"] = 10.0
        doc["terms"][5]["falloff"] = 0.2
        doc["terms"][3]["name"] = "renamed layers"   # names are not morphed
    return a, changed(a, edit)


def complete(design):
    return fogcore.to_dict(replace(design, animation=None), complete=True)


def test_morph_endpoints_are_the_two_designs_exactly():
    a, b = fig10_pair()
    m = with_morph(a, b, 2.0, 6.0)
    assert {t.target for t in m.animation.tracks} == {
        "/fog_color", "/sky_distance", "/inscattering/strength", "/terms/1/direction", "/terms/1/wavelength",
        "/terms/2/phase", "/terms/4/offset", "/terms/4/control", "/terms/5/falloff"}
    expected_b = complete(b)
    expected_b["terms"][3]["name"] = a.terms[3].name
    for t in (-3.0, 0.0, 2.0):
        assert complete(m.at(t)) == complete(a)
    for t in (6.0, 9.0):
        assert complete(m.at(t)) == expected_b


@pytest.mark.parametrize("interpolation, s", [("linear", 0.25), ("smooth", 0.25 ** 2 * (3 - 2 * 0.25)), ("step", 0.0)])
def test_morph_between_the_keys_follows_the_interpolation(interpolation, s):
    a, b = fig10_pair()
    m = with_morph(a, b, 2.0, 6.0, interpolation)
    mid = m.at(3.0)
    np.testing.assert_allclose(mid.terms[4].control, np.add(a.terms[4].control, s * np.subtract(
        b.terms[4].control, a.terms[4].control)), rtol=1e-15)
    np.testing.assert_allclose(mid.fog_color, np.add(a.fog_color, s * np.subtract(b.fog_color, a.fog_color)))
    assert mid.terms[2].phase == pytest.approx(1.0 + s * 1.5)
    # the direction is interpolated then made unit again by the design
    d = np.add(a.terms[1].direction, s * np.subtract(b.terms[1].direction, a.terms[1].direction))
    np.testing.assert_allclose(mid.terms[1].direction, d / np.linalg.norm(d), atol=1e-15)
    # the density follows: halfway weights of a field that only the morph changes
    x = np.random.default_rng(1).uniform(-50, 50, (20, 3))
    assert np.all(np.isfinite(m.density(x, t=3.0)))


def test_morph_replaces_a_track_on_the_same_field_and_keeps_the_others():
    a = fogcore.load(SCENES / "fig10-bridge-wind.json")
    b = changed(a, lambda doc: doc["terms"][4].__setitem__("control", [1.0, 0.0, 0.0, 0.0, 1.0]))
    m = with_morph(a, b, 0.0, 30.0)
    targets = [t.target for t in m.animation.tracks]
    assert targets.count("/terms/4/control") == 1 and "/terms/5/weight" in targets
    assert m.animation.duration == 30.0 and m.animation.loop is True
    assert m.at(29.9999).terms[4].control != a.terms[4].control
    assert fogcore.loads(fogcore.dumps(m)) == m          # the morph is saved in the format as it stands


def test_identical_designs_need_no_tracks():
    a = still("fig10-bridge-wind.json")
    assert morph(a, a, 0, 1) == ()


@pytest.mark.parametrize("edit, place", [
    (lambda doc: doc["terms"].pop(), "/terms: 6 terms in a, 5 in b"),
    (lambda doc: doc["terms"][2].update(type="point", center=[0, 0, 0], c=1, d=1), "/terms/2"),
    (lambda doc: doc["terms"][4].__setitem__("control", [0, 1, 0]), "/terms/4/control: 5 values in a, 3 values in b"),
    (lambda doc: doc["terms"][4].__setitem__("tiling", "none"), "/terms/4/tiling: 'periodic' in a, 'none' in b"),
    (lambda doc: doc["terms"][0].__setitem__("enabled", False), "/terms/0/enabled"),
    (lambda doc: doc.pop("inscattering"), "a has 'inscattering' and b does not"),
    (lambda doc: doc.__setitem__("sky_distance", None), "/sky_distance"),
])
def test_structural_differences_are_named(edit, place):
    a = still("fig10-bridge-wind.json")
    with pytest.raises(StructureError) as error:
        morph(a, changed(a, edit), 0, 1)
    assert place in str(error.value)
    assert "\n" not in str(error.value)


def test_opposite_directions_and_bad_spans_are_refused():
    a = still("fig10-bridge-wind.json")
    b = changed(a, lambda doc: doc["terms"][2].__setitem__("direction", [-0.6, 0.0, 0.8]))
    with pytest.raises(ValueError, match="/terms/2/direction.*opposite"):
        morph(a, b, 0, 1)
    for t0, t1 in ((1, 1), (2, 1), (0, float("nan"))):
        with pytest.raises(ValueError):
            morph(a, a, t0, t1)
    with pytest.raises(ValueError, match="interpolation"):
        morph(a, a, 0, 1, "cubic")
