"""fogcore.retarget: tracks stay on the term they animate when terms move, go or are copied."""
from pathlib import Path

import pytest

import fogcore
from fogcore.retarget import follow_terms

FIG10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"


def targets(design):
    return [t.target for t in design.animation.tracks]


def values_at(design, t, index, field):
    return getattr(design.at(t).terms[index], field)


def test_move_remove_duplicate_insert_keep_each_track_on_its_term():
    d = fogcore.load(FIG10)                        # tracks on /terms/4/control and /terms/5/weight
    terms = list(d.terms)
    moved = follow_terms(d, [terms[4]] + terms[:4] + terms[5:], [4, 0, 1, 2, 3, 5])
    assert targets(moved) == ["/terms/0/control", "/terms/5/weight"]
    assert values_at(moved, 7.0, 0, "control") == values_at(d, 7.0, 4, "control")
    removed = follow_terms(d, terms[:4] + terms[5:], [0, 1, 2, 3, 5])
    assert targets(removed) == ["/terms/4/weight"]
    assert values_at(removed, 3.0, 4, "weight") == values_at(d, 3.0, 5, "weight")
    copied = follow_terms(d, terms[:5] + [terms[4]] + terms[5:], [0, 1, 2, 3, 4, 4, 5])
    assert targets(copied) == ["/terms/4/control", "/terms/5/control", "/terms/6/weight"]
    inserted = follow_terms(d, [fogcore.Constant(weight=0.001)] + terms, [None, 0, 1, 2, 3, 4, 5])
    assert targets(inserted) == ["/terms/5/control", "/terms/6/weight"]
    for design in (moved, removed, copied, inserted):       # still a design the loader takes
        assert fogcore.loads(fogcore.dumps(design)) == design


def test_fog_setting_tracks_stay_and_a_bad_origin_is_refused():
    d = fogcore.from_dict({"format": "fogdesign", "version": 1, "animation": {"duration": 2, "tracks": [
        {"target": "/fog_color", "keys": [{"t": 0, "value": [0.1, 0.2, 0.3]}]}]},
        "terms": [{"type": "constant", "weight": 1}]})
    assert targets(follow_terms(d, (), [])) == ["/fog_color"]
    with pytest.raises(ValueError):
        follow_terms(d, (), [0])
