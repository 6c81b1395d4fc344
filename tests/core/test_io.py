"""The design file: round trips, every refusal with its JSON path, atomic save, the schema."""
import json
import os
from pathlib import Path

import jsonschema
import pytest

import fogcore
from fogcore import atomic, io

from samples import FULL

ROOT = Path(__file__).resolve().parents[2]

def bundled_designs():
    found = []
    for path in sorted((ROOT / "scenes").glob("*.json")):
        try:
            if json.loads(path.read_text()).get("format") == "fogdesign":
                found.append(path)
        except json.JSONDecodeError:
            found.append(path)  # a broken bundled file must fail the tests below
    return found


def problems_of(document, source="t.json"):
    with pytest.raises(fogcore.DesignError) as info:
        fogcore.from_dict(document, source)
    assert isinstance(info.value, ValueError)
    return info.value.problems


def with_term(term, **top):
    return {"format": "fogdesign", "version": 1, "terms": [term], **top}


def test_full_design_round_trips_exactly():
    design = fogcore.from_dict(FULL)
    text = fogcore.dumps(design)
    again = fogcore.loads(text)
    assert again == design
    assert fogcore.dumps(again) == text


def test_fields_read_as_written():
    design = fogcore.from_dict(FULL)
    assert design.sky_distance == 350.0 and design.max_opacity == 0.95
    cosine = design.terms[1]
    assert cosine.name == "wave" and cosine.phase == 0.5
    assert cosine.direction == pytest.approx((2 ** -0.5, 0.0, 2 ** -0.5))
    poly2 = design.terms[4]
    assert poly2.half_width == (30.0, 20.0) and poly2.offset == (1.0, -2.0) and poly2.tiling == "none"
    assert poly2.control_array.shape == (3, 2)
    assert design.terms[7].length == 10.0 and design.terms[6].length is None
    assert design.terms[2].enabled is False and design.terms[9].wind == 0.5


def test_defaults_follow_the_format():
    design = fogcore.loads('{"format": "fogdesign", "version": 1, "terms": []}')
    assert design.fog_color == (0.75, 0.77, 0.8)
    assert design.max_distance == 1000 and design.sky_distance is None
    assert design.start_distance == 0 and design.max_opacity == 1 and design.inscattering is None
    assert design.wind.is_calm and design.animation is None


def test_unknown_fields_survive_a_round_trip():
    doc = json.loads(json.dumps(FULL))
    doc["x_studio"] = {"owner": "ana", "tags": [1, 2]}
    doc["terms"][0]["x_note"] = "keep me"
    design = fogcore.from_dict(doc)
    saved = json.loads(fogcore.dumps(design))
    assert saved["x_studio"] == {"owner": "ana", "tags": [1, 2]}
    assert saved["terms"][0]["x_note"] == "keep me"
    warnings = [str(w) for w in fogcore.validate(design)]
    assert any("/x_studio" in w for w in warnings) and any("/terms/0/x_note" in w for w in warnings)


def test_an_unknown_field_holding_nan_is_refused_as_it_could_not_be_saved():
    with pytest.raises(fogcore.DesignError, match=r"^x.json: /terms/0/x_a~1b: NaN and infinities are not allowed"):
        fogcore.loads('{"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 1, '
                      '"x_a/b": {"k": [1, NaN]}}]}', "x.json")
    with pytest.raises(fogcore.DesignError, match=r"^x.json: /x_note: NaN and infinities"):
        fogcore.loads('{"format": "fogdesign", "version": 1, "x_note": Infinity, "terms": []}', "x.json")


def test_misspelt_field_gets_a_hint():
    design = fogcore.from_dict(with_term({"type": "cosine", "weight": 0.1, "direction": [1, 0, 0],
                                          "wavelength": 5.0, "phse": 1.0}))
    assert any("did you mean 'phase'" in str(w) for w in fogcore.validate(design))


@pytest.mark.parametrize("text, fragment", [
    ("not json", "not JSON"),
    ("[1, 2]", "must hold a JSON object"),
    ('{"format": "fog", "version": 1, "terms": []}', "/format"),
    ('{"version": 1, "terms": []}', "/format"),
    ('{"format": "fogdesign", "version": 2, "terms": []}', "newer"),
    ('{"format": "fogdesign", "version": "1", "terms": []}', "/version"),
    ('{"format": "fogdesign", "version": 1}', "/terms: missing"),
    ('{"format": "fogdesign", "version": 1, "terms": {}}', "/terms"),
    ("[" * 100000 + "]" * 100000, "nested too deeply"),
    # a key given twice: the standard library would keep the last one without a word
    ('{"format": "fogdesign", "version": 1, "terms": [], "format": "fogdesign"}',
     '/: the key "format" is given twice in one object; keep one'),
    ('{"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 0.01}, '
     '{"type": "cosine", "weight": 0.003, "wavelength": 60.0, "weight": 0.3}]}', '/terms/1: the key "weight"'),
    ('{"format": "fogdesign", "version": 1, "terms": [], "x/y~": {"a": 1, "a": 2}}', '/x~1y~0: the key "a"'),
    ('{"format": "fogdesign", "version": 1, "terms": [], "w\\u0065ight": 1, "weight": 2}', '/: the key "weight"'),
    # the object that repeats a key is itself dropped by a repeated key above it: that one is named
    ('{"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 1, "weight": 2}], '
     '"terms": []}', '/: the key "terms" is given twice'),
])
def test_refusals_of_the_whole_file(text, fragment):
    with pytest.raises(fogcore.DesignError) as info:
        fogcore.loads(text, "bad.json")
    message = str(info.value)
    assert message.startswith("bad.json") and fragment in message and "\n" not in message


CASES = {
    "unknown type": ({"type": "blob", "weight": 1}, "/terms/0/type"),
    "missing weight": ({"type": "constant"}, "/terms/0/weight: missing"),
    "string weight": ({"type": "constant", "weight": "1"}, "/terms/0/weight"),
    "bool weight": ({"type": "constant", "weight": True}, "/terms/0/weight"),
    "nan": ({"type": "constant", "weight": float("nan")}, "/terms/0/weight: nan"),
    "inf": ({"type": "constant", "weight": float("inf")}, "/terms/0/weight: inf"),
    "huge int": ({"type": "constant", "weight": 10 ** 400}, "/terms/0/weight: the number is too large"),
    "negative wind": ({"type": "constant", "weight": 1, "wind": -1}, "/terms/0/wind"),
    "enabled not bool": ({"type": "constant", "weight": 1, "enabled": 1}, "/terms/0/enabled"),
    "zero wavelength": ({"type": "cosine", "weight": 1, "direction": [1, 0, 0], "wavelength": 0}, "/terms/0/wavelength"),
    "zero direction": ({"type": "cosine", "weight": 1, "direction": [0, 0, 0], "wavelength": 1}, "/terms/0/direction"),
    "short direction": ({"type": "cosine", "weight": 1, "direction": [0, 1], "wavelength": 1}, "/terms/0/direction"),
    "zero c": ({"type": "point", "weight": 1, "center": [0, 0, 0], "c": 0, "d": 1}, "/terms/0/c"),
    "negative d": ({"type": "point", "weight": 1, "center": [0, 0, 0], "c": 1, "d": -1}, "/terms/0/d"),
    "missing center": ({"type": "point", "weight": 1, "c": 1, "d": 1}, "/terms/0/center: missing"),
    "zero radius": ({"type": "sphere", "weight": 1, "center": [0, 0, 0], "radius": 0, "c": 1, "d": 1}, "/terms/0/radius"),
    "zero sigma": ({"type": "gaussian", "weight": 1, "center": [0, 0, 0], "sigma": 0}, "/terms/0/sigma"),
    "zero length": ({"type": "line", "weight": 1, "point": [0, 0, 0], "direction": [1, 0, 0], "length": 0,
                     "c": 1, "d": 1}, "/terms/0/length"),
    "negative falloff": ({"type": "height", "weight": 1, "base": 0, "falloff": -1}, "/terms/0/falloff"),
    "zero half width": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0]], "half_width": 0,
                         "control": [1, 1]}, "/terms/0/half_width"),
    "half width per axis": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0]], "half_width": [1, 2],
                             "control": [1, 1]}, "/terms/0/half_width"),
    "four axes": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0]] * 4, "half_width": 1,
                   "control": [1]}, "/terms/0/axes"),
    "ragged grid": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": 1,
                     "control": [[1, 2], [3]]}, "ragged"),
    "wrong depth": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": 1,
                     "control": [1, 2]}, "/terms/0/control/0"),
    "oversized grid": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0]], "half_width": 1,
                        "control": [1] * 18}, "degree at most 16"),
    "bad tiling": ({"type": "polynomial", "weight": 1, "axes": [[1, 0, 0]], "half_width": 1, "control": [1],
                    "tiling": "mirror"}, "/terms/0/tiling"),
    "term not object": (3, "/terms/0"),
}


@pytest.mark.parametrize("term, fragment", CASES.values(), ids=CASES.keys())
def test_term_refusals_name_the_place(term, fragment):
    problems = problems_of(with_term(term))
    assert any(p.startswith("t.json: ") and fragment in p for p in problems), problems
    assert all("\n" not in p for p in problems)


TOP_CASES = {
    "fog colour out of range": ({"fog_color": [1.2, 0, 0]}, "/fog_color/0"),
    "max distance zero": ({"max_distance": 0}, "/max_distance"),
    "sky distance negative": ({"sky_distance": -1}, "/sky_distance"),
    "opacity above one": ({"max_opacity": 1.5}, "/max_opacity"),
    "inscattering exponent": ({"inscattering": {"color": [1, 1, 1], "strength": 1, "exponent": 0}},
                              "/inscattering/exponent"),
    "inscattering unknown": ({"inscattering": {"colour": [1, 1, 1]}}, "/inscattering/colour"),
    "wind velocity": ({"wind": {"velocity": [1, 0]}}, "/wind/velocity"),
    "wind keys order": ({"wind": {"keys": [{"t": 1, "velocity": [0, 0, 0]}, {"t": 1, "velocity": [1, 0, 0]}]}},
                        "/wind/keys/1/t"),
    "animation target missing": ({"animation": {"duration": 1, "tracks": [
        {"target": "/terms/5/weight", "keys": [{"t": 0, "value": 1}]}]}}, "/animation/tracks/0/target"),
    "animation target not a pointer": ({"animation": {"duration": 1, "tracks": [
        {"target": "terms/0/weight", "keys": [{"t": 0, "value": 1}]}]}}, "/animation/tracks/0/target"),
    "animation of the wind": ({"animation": {"duration": 1, "tracks": [
        {"target": "/wind", "keys": [{"t": 0, "value": 1}]}]}, "wind": {"velocity": [1, 0, 0]}}, "cannot be animated"),
    "animation value shape": ({"animation": {"duration": 1, "tracks": [
        {"target": "/fog_color", "keys": [{"t": 0, "value": [1, 1]}]}]}}, "/animation/tracks/0/keys/0/value"),
    "animation value refused": ({"animation": {"duration": 1, "tracks": [
        {"target": "/terms/0/weight", "keys": [{"t": 0, "value": 1}]},
        {"target": "/max_opacity", "keys": [{"t": 0, "value": 1}, {"t": 1, "value": 3}]}]}},
        "/animation/tracks/1/keys/1/value"),
    "animation duration": ({"animation": {"duration": 0, "tracks": []}}, "/animation/duration"),
    "animation interpolation": ({"animation": {"duration": 1, "tracks": [
        {"target": "/terms/0/weight", "interpolation": "cubic", "keys": [{"t": 0, "value": 1}]}]}},
        "/animation/tracks/0/interpolation"),
    "name too long": ({"name": "x" * 2000}, "/name"),
    "animation value of flags": ({"animation": {"duration": 1, "tracks": [
        {"target": "/fog_color", "keys": [{"t": 0, "value": [1, True, 0]}]}]}},
        "/animation/tracks/0/keys/0/value: true is not a number"),
    "animation value of strings": ({"animation": {"duration": 1, "tracks": [
        {"target": "/max_distance", "keys": [{"t": 0, "value": "1"}]}]}},
        "/animation/tracks/0/keys/0/value: the string '1' is not a number"),
    "animation of a field turned off": ({"sky_distance": None, "animation": {"duration": 1, "tracks": [
        {"target": "/sky_distance", "keys": [{"t": 0, "value": 50.0}]}]}},
        "/animation/tracks/0/target: '/sky_distance' holds null"),   # was dropped without a word
}


@pytest.mark.parametrize("top, fragment", TOP_CASES.values(), ids=TOP_CASES.keys())
def test_design_refusals_name_the_place(top, fragment):
    problems = problems_of(with_term({"type": "constant", "weight": 0.01}, **top))
    assert any(fragment in p for p in problems), problems


@pytest.mark.parametrize("axes", [False, True])
def test_direction_keys_that_point_opposite_ways_are_refused_and_a_step_between_them_is_not(axes):
    """Keyed (1, 0, 0) at 0 s and (-1, 0, 0) at 10 s, a direction is zero at 5 s: `fogdesign validate` said
    valid and `render --time 5` failed with '<animated design>: ... give a non-zero [x, y, z]' (no file,
    no time, and both keys were non-zero). A polynomial's axes the same, axis by axis."""
    if axes:
        term = {"type": "polynomial", "weight": 1, "axes": [[0, 1, 0], [1, 0, 0]], "half_width": [1, 1],
                "control": [[1, 1], [1, 1]]}
        target, keys = "/terms/0/axes", [[[0, 1, 0], [1, 0, 0]], [[0, 1, 0], [-3, 0, 0]]]
    else:
        term = {"type": "cosine", "weight": 1, "direction": [1, 0, 0], "wavelength": 5}
        target, keys = "/terms/0/direction", [[1, 0, 0], [-1, 0, 0]]
    track = {"target": target, "keys": [{"t": 0, "value": keys[0]}, {"t": 10, "value": keys[1]}]}
    problems = problems_of(with_term(term, animation={"duration": 10, "tracks": [track]}))
    assert problems == ["t.json: /animation/tracks/0/keys/1/value: points opposite to the key before it (at 0 s), "
                        "so from 0 to 10 s the direction passes through zero; turn one a little, or give the "
                        "track \"interpolation\": \"step\""]
    step = {**track, "interpolation": "step"}
    stepped = fogcore.from_dict(with_term(term, animation={"duration": 10, "tracks": [step]}))
    assert stepped.at(5.0).terms[0] == fogcore.from_dict(with_term(term)).terms[0]        # the first key's, held


def test_every_problem_is_reported_not_only_the_first():
    doc = with_term({"type": "cosine", "weight": "x", "direction": [0, 0, 0], "wavelength": -1})
    problems = problems_of(doc)
    assert len(problems) == 3
    assert "(and 2 more problems)" in str(fogcore.DesignError(problems))


def test_size_limits():
    terms = [{"type": "constant", "weight": 0.001}] * (io.MAX_TERMS + 1)
    assert any("at most 256" in p for p in problems_of({"format": "fogdesign", "version": 1, "terms": terms}))
    with pytest.raises(fogcore.DesignError, match="at most"):
        fogcore.loads(b" " * (io.MAX_FILE_BYTES + 1), "big.json")


def test_load_errors_name_the_file(tmp_path):
    with pytest.raises(fogcore.DesignError, match="no such file"):
        fogcore.load(tmp_path / "missing.json")
    with pytest.raises(fogcore.DesignError, match="is a folder"):
        fogcore.load(tmp_path)
    bad = tmp_path / "latin1.json"
    bad.write_bytes(b'{"name": "\xe9"}')
    with pytest.raises(fogcore.DesignError, match="latin1.json: /: binary data, not UTF-8 text"):
        fogcore.load(bad)


#: one mistake each, as the bytes of a file; a design and a scene must say the same about it
BROKEN_JSON = {
    "a trailing comma": b'{"format": "fogdesign", "mesh": "a.glb",}',
    "binary data": b'{"mesh": "\xe9"}',
    "a key given twice": b'{"mesh": "a.glb", "sun": {"direction": [0, 1, 0], "direction": [1, 1, 0]}}',
    "a cut-off file": b'{"mesh": "a.glb", "cameras": [',
    "nesting beyond Python's limit": b"[" * 100_000 + b"]" * 100_000,
    "a 5000-digit number": b'{"ambient": ' + b"9" * 5000 + b"}",
}


@pytest.mark.parametrize("mistake", BROKEN_JSON)
def test_a_design_and_a_scene_report_the_same_json_mistake_alike(tmp_path, mistake):
    """The scene loader had its own parse errors: "not valid JSON (...); fix the syntax" for what a
    design called "line 1 column 41: not JSON (...)", and no JSON pointer for a binary file or nesting."""
    from fogcore.scene import SceneError, load_scene

    messages = {}
    for kind, load, error in (("design", fogcore.load, fogcore.DesignError), ("scene", load_scene, SceneError)):
        path = tmp_path / f"{kind}.json"
        path.write_bytes(BROKEN_JSON[mistake])
        with pytest.raises(error) as info:
            load(path)
        message = str(info.value)
        assert message.startswith(f"{path}: ") and "\n" not in message, message
        messages[kind] = message.replace(str(path), "FILE").replace(kind, "KIND")
    assert messages["design"] == messages["scene"]
    assert messages["scene"].split(": ")[1].startswith("/") or " column " in messages["scene"]


def test_save_then_load_is_identity(tmp_path):
    design = fogcore.from_dict(FULL)
    path = tmp_path / "d.json"
    fogcore.save(design, path)
    assert fogcore.load(path) == design
    assert path.read_text() == fogcore.dumps(design)
    assert [p.name for p in tmp_path.iterdir()] == ["d.json"]


class _FailingFile:
    """A file object whose ``write`` or ``flush`` fails as a full disk does."""

    def __init__(self, handle, fail_at):
        self._handle, self._fail_at = handle, fail_at

    def __getattr__(self, name):
        if name == self._fail_at:
            def broken(*args, **kwargs):
                raise OSError(28, "No space left on device")
            return broken
        return getattr(self._handle, name)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return self._handle.__exit__(*exc)


@pytest.mark.parametrize("fail_at", ["write", "flush", "fsync", "rename"])
def test_failed_save_leaves_the_old_file(tmp_path, monkeypatch, fail_at):
    """A failure at any step leaves the old file whole and no temp file; the new text arrives only by rename."""
    path = tmp_path / "d.json"
    old = fogcore.from_dict(with_term({"type": "constant", "weight": 0.01}))
    fogcore.save(old, path)
    before = path.read_bytes()

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    if fail_at in ("write", "flush"):
        monkeypatch.setattr(atomic, "open", lambda *a, **k: _FailingFile(open(*a, **k), fail_at), raising=False)
    elif fail_at == "fsync":
        monkeypatch.setattr(os, "fsync", broken)
    else:
        monkeypatch.setattr(os, "replace", broken)
        monkeypatch.setattr(os, "rename", broken)
    with pytest.raises(OSError):
        fogcore.save(fogcore.from_dict(FULL), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["d.json"]  # no temp file left behind


def test_save_keeps_the_file_mode(tmp_path):
    path = tmp_path / "d.json"
    path.write_text("{}")
    os.chmod(path, 0o600)
    fogcore.save(fogcore.from_dict(FULL), path)
    assert path.stat().st_mode & 0o777 == 0o600


def test_schema_is_valid_and_accepts_what_the_loader_accepts():
    schema = io.schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(FULL, schema)
    jsonschema.validate(json.loads(fogcore.dumps(fogcore.from_dict(FULL))), schema)


@pytest.mark.parametrize("term", [CASES[k][0] for k in ("unknown type", "zero wavelength", "zero c", "four axes")])
def test_schema_refuses_what_the_loader_refuses(term):
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(with_term(term), io.schema())


def test_bundled_designs_exist_and_match_the_schema():
    paths = bundled_designs()
    assert len(paths) >= 4, "the paper-figure designs and the default design ship in scenes/"
    schema = io.schema()
    for path in paths:
        document = json.loads(path.read_text())
        jsonschema.validate(document, schema)
        design = fogcore.load(path)
        assert fogcore.loads(fogcore.dumps(design)) == design


def test_save_refuses_a_design_the_loader_would_refuse(tmp_path):
    from dataclasses import replace

    path = tmp_path / "d.json"
    good = fogcore.from_dict(FULL)
    fogcore.save(good, path)
    before = path.read_bytes()
    bad = replace(good, terms=(replace(good.terms[1], wavelength=0.0),) + good.terms[2:])
    with pytest.raises(fogcore.DesignError, match=r"d.json: /terms/0/wavelength"):
        fogcore.save(bad, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["d.json"]


def test_a_scene_json_given_as_the_design_says_so():
    """A scene JSON given as the design read '/format: missing is not a fog design'."""
    with pytest.raises(fogcore.DesignError) as info:
        fogcore.loads('{"mesh": "countryside.glb", "cameras": {}}', source="countryside.json")
    text = str(info.value)
    assert text.startswith("countryside.json: /format: missing") and "is a scene" in text
    with pytest.raises(fogcore.DesignError, match=r"/format: missing; this is not a fog design"):
        fogcore.loads('{"version": 1, "terms": []}', source="x.json")


def test_terms_text_round_trips_every_family_alone_and_as_a_list():
    """What the editor's Copy writes: each term as the design file holds it, read back equal."""
    design = fogcore.from_dict(FULL)
    for term in design.terms:
        text = io.terms_dumps([term])
        assert json.loads(text) == io.to_dict(design)["terms"][design.terms.index(term)]
        assert io.terms_loads(text).terms == [term]
    assert io.terms_loads(io.terms_dumps(design.terms)).terms == list(design.terms)
    assert io.terms_loads(io.dumps(design)) == (list(design.terms), design)   # a whole design: its terms
    assert io.terms_loads(io.terms_dumps(design.terms)).design is None


@pytest.mark.parametrize("text, fragment", [
    ('{"type": "point", "weight": 1, "c": 1, "d": 1}', "the clipboard: /center: missing"),
    ('[{"type": "constant", "weight": 1}, {"type": "cosine", "weight": "x"}]', "the clipboard: /1/weight"),
    ('{"format": "fogdesign", "version": 1, "terms": [{"type": "blob"}]}', "the clipboard: /terms/0/type"),
    ("3", "the clipboard: /: 3 holds no fog term"),
    ("[]", "the clipboard: /: an empty list holds no fog term"),
    ('{"format": "fogdesign", "version": 1, "terms": []}', "the clipboard: /terms: a design with no terms"),
    ("weight = 2", "the clipboard: line 1 column 1: not JSON"),
    ('{"type": "constant", "weight": 1, "weight": 2}', 'the clipboard: /: the key "weight" is given twice'),
])
def test_terms_text_refusals_name_the_place(text, fragment):
    with pytest.raises(fogcore.DesignError) as info:
        io.terms_loads(text, "the clipboard")
    assert str(info.value).startswith(fragment) and "\n" not in str(info.value)
