"""The JSON Schema comes from the field descriptions and agrees with the loader, bound by bound.

The hypothesis test draws documents near every bound the descriptions state (each
field just inside, on and just outside it), with wrong types, missing required and
extra fields, and nulls, and checks that the loader accepts exactly what
``jsonschema`` accepts, except where it applies a rule the schema cannot state:
those are listed by name in ``fogcore.schema.UNEXPRESSED`` (and in the schema's
description) and recognised here by the words of the loader's message.
"""
import copy
import json
import math
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fogcore
from fogcore import schema
from fogcore.families import COMMON_FIELDS, FAMILIES
from fogcore.format_fields import MAX_KEYS, MAX_NAME, MAX_TERMS, TOP

SHIPPED = Path(fogcore.__file__).parent / "schema" / "fog-design-v1.schema.json"
VALIDATOR = jsonschema.Draft202012Validator(schema.generate())

BASE = {
    "format": "fogdesign", "version": 1, "name": "near the bounds", "fog_color": [0.5, 0.5, 0.5],
    "max_distance": 100.0, "sky_distance": 50.0, "start_distance": 1.0, "max_opacity": 0.9,
    "inscattering": {"color": [1, 1, 1], "strength": 0.5, "exponent": 4.0},
    "wind": {"velocity": [1, 0, 0], "keys": [{"t": 0, "velocity": [1, 0, 0]}, {"t": 2, "velocity": [0, 0, 1]}]},
    "animation": {"duration": 4.0, "loop": True, "tracks": [
        {"target": "/terms/0/weight", "interpolation": "smooth", "keys": [{"t": 0, "value": 0.01}, {"t": 2, "value": 0.02}]},
        {"target": "/fog_color", "keys": [{"t": 0, "value": [0.1, 0.2, 0.3]}]}]},
    "terms": [
        {"type": "constant", "weight": 0.01},
        {"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 5.0, "phase": 0.1},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 1, 0]], "half_width": [3.0, 2.0],
         "offset": 0.5, "control": [[1, 0.5], [0.2, 1]], "tiling": "none"},
        {"type": "point", "weight": 0.01, "center": [1, 2, 3], "c": 1.0, "d": 0.1},
        {"type": "line", "weight": 0.01, "point": [1, 2, 3], "direction": [0, 1, 0], "length": 4.0, "c": 1.0,
         "d": 0.1, "name": "l", "enabled": False, "wind": 0.5},
        {"type": "sphere", "weight": 0.01, "center": [1, 2, 3], "radius": 2.0, "c": 1.0, "d": 0.1},
        {"type": "height", "weight": 0.01, "base": 1.0, "falloff": 0.1},
        {"type": "gaussian", "weight": 0.01, "center": [1, 2, 3], "sigma": 2.0},
    ],
}


def located_fields(document):
    """``(path to the object, Field)`` for every field the descriptions give, in ``document``."""
    out = []

    def section(fields, obj, path):
        for f in fields:
            out.append((path, f))
            value = obj.get(f.name) if isinstance(obj, dict) else None
            if f.kind == "object" and isinstance(value, dict):
                section(f.part.fields, value, path + (f.name,))
            elif f.kind == "list" and isinstance(value, list):
                for i, item in enumerate(value):
                    section(f.part.fields, item, path + (f.name, i))
            elif f.kind == "terms" and isinstance(value, list):
                for i, term in enumerate(value):
                    record = FAMILIES[term["type"]]
                    section(COMMON_FIELDS + record.fields, term, path + (f.name, i))

    section(TOP.fields, document, ())
    return out


LOCATIONS = located_fields(BASE)


def near(bound):
    """Numbers on a bound, just inside and just outside it, and one further off."""
    return [bound, math.nextafter(bound, -math.inf), math.nextafter(bound, math.inf), bound - 1, bound + 1,
            int(bound)]


def numbers(f):
    values = [0, 1, -1, 0.5, 1e300, -1e300, 10 ** 400]
    for bound in (f.low, f.high):
        if bound is not None:
            values += near(bound)
    return st.sampled_from(values)


WRONG = st.sampled_from([None, True, False, "1", [1], {}, {"x": 1}, [], 3])


def vectors(item, sizes=(3,)):
    return st.one_of(st.lists(item, min_size=sizes[0], max_size=sizes[-1]), st.lists(item, max_size=5))


DIRECTIONS = vectors(st.sampled_from([0, 0.0, 1, -1, 0.5, 1e-200, 1e200, 1e300, "x", None]))


def controls(depth):
    leaf = st.sampled_from([0, 1.5, -2, 1e300, "x", None, [1]])
    node = leaf
    for _ in range(depth):
        node = st.lists(node, min_size=0, max_size=18)
    return node


def values_for(f):
    """Values for one field, near its description's bounds and of every wrong type."""
    kind = f.kind
    if kind == "number":
        good = numbers(f)
    elif kind == "bool":
        good = st.booleans()
    elif kind == "string":
        good = st.sampled_from(["", "x", "x" * MAX_NAME, "x" * (MAX_NAME + 1), "/terms/0/weight", "/terms/9/c",
                                "/wind", "terms/0", *f.choices])
    elif kind == "vec3":
        good = vectors(numbers(f))
    elif kind == "direction":
        good = DIRECTIONS
    elif kind == "axes":
        good = st.lists(DIRECTIONS, max_size=4)
    elif kind == "per_axis":
        good = st.one_of(numbers(f), st.lists(numbers(f), max_size=4))
    elif kind == "control":
        good = st.integers(1, 3).flatmap(controls)
    elif kind == "const":
        good = st.sampled_from([f.choices[0], 1.0 if f.choices[0] == 1 else "fog", 2, 0, "1"])
    elif kind == "object":
        good = st.sampled_from([{}, {"zz_extra": 1}, [], None])
    elif kind == "list":
        good = st.sampled_from([[], [{}], [3], None, {}])
    elif kind == "terms":
        good = st.sampled_from([[], [3], [{}], [{"type": "blob"}], [{"type": "constant", "weight": 0.1}] * (MAX_TERMS + 1)])
    elif kind == "value":
        good = st.one_of(st.sampled_from([0, 2.0, -1, 1e300, 10 ** 400]), st.lists(st.floats(-2, 2), max_size=4))
    else:
        raise AssertionError(f"no values for kind {kind}")
    return st.one_of(good, WRONG)


@st.composite
def mutation(draw):
    path, f = draw(st.sampled_from(LOCATIONS))
    action = draw(st.sampled_from(["replace", "replace", "replace", "delete", "extra"]))
    return path, f.name, action, draw(values_for(f)) if action == "replace" else None


def apply(document, mutations):
    doc = copy.deepcopy(document)
    for path, name, action, value in mutations:
        parent = doc
        try:
            for key in path:
                parent = parent[key]
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed this place
        if not isinstance(parent, dict):
            continue
        if action == "replace":
            parent[name] = copy.deepcopy(value)
        elif action == "delete":
            parent.pop(name, None)
        else:
            parent["zz_extra"] = 1
    return doc


def unexpressed(problem):
    """The name of the rule the schema cannot state that ``problem`` reports, or None."""
    for name, (_, words) in schema.UNEXPRESSED.items():
        if any(w in problem for w in ([words] if isinstance(words, str) else words)):
            return name
    return None


def judge(document):
    """(loader's problems or [], schema accepts)."""
    try:
        fogcore.from_dict(document, "s.json")
        problems = []
    except fogcore.DesignError as error:
        problems = error.problems
    return problems, VALIDATOR.is_valid(document)


def test_the_shipped_schema_is_the_generated_one():
    assert SHIPPED.read_text("utf-8") == schema.text(), "regenerate it: fogdesign schema > " + str(SHIPPED)
    jsonschema.Draft202012Validator.check_schema(schema.generate())
    assert fogcore.io.schema() == schema.generate()


def test_fogdesign_schema_prints_it():
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "schema"], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0 and result.stderr == ""
    assert json.loads(result.stdout) == schema.generate()


def test_every_unexpressed_rule_is_in_the_description():
    description = schema.generate()["description"]
    for name, (what, _) in schema.UNEXPRESSED.items():
        assert f"{name}: {what}" in description


def test_base_document_is_valid_for_both():
    assert judge(BASE) == ([], True)
    assert len(LOCATIONS) > 80


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.lists(mutation(), min_size=1, max_size=3))
def test_loader_accepts_exactly_what_the_schema_accepts(mutations):
    document = apply(BASE, mutations)
    problems, schema_ok = judge(document)
    if not problems:
        assert schema_ok, f"the schema refuses what the loader accepts: {list(VALIDATOR.iter_errors(document))[:1]}"
    elif schema_ok:
        unnamed = [p for p in problems if unexpressed(p) is None]
        assert not unnamed, f"the schema accepts what the loader refuses: {unnamed}"


EXAMPLES = {
    "zero direction": ("/terms/1/direction", [1e-200, 0, 0]),
    "ragged control grid": ("/terms/2/control", [[1, 2], [3]]),
    "keys in increasing time": ("/wind/keys/1/t", 0),
    "track target exists": ("/animation/tracks/0/target", "/terms/99/weight"),
    "key value shape": ("/animation/tracks/1/keys/0/value", [0.1, 0.2]),
    "key value valid": ("/animation/tracks/1/keys/0/value", [0.1, 0.2, 3.0]),
    "direction keys not opposite": ("/animation/tracks/1", {"target": "/terms/1/direction", "keys": [
        {"t": 0, "value": [1, 0, 0]}, {"t": 2, "value": [-1, 0, 0]}]}),
    "keys in all tracks": ("/animation/tracks/0/keys", [{"t": i, "value": 0.01} for i in range(MAX_KEYS + 1)]),
    "finite numbers": ("/animation/tracks/0/keys/0/value", 10 ** 400),  # the one number the schema leaves unbounded
    "integer version": ("/version", 1.0),
}


@pytest.mark.parametrize("name", sorted(schema.UNEXPRESSED))
def test_each_unexpressed_rule_is_one_the_schema_cannot_state(name):
    """A document the schema accepts and the loader refuses for that rule (file size: through loads)."""
    if name == "file size":
        text = json.dumps(BASE) + " " * fogcore.io.MAX_FILE_BYTES
        assert VALIDATOR.is_valid(json.loads(text))
        with pytest.raises(fogcore.DesignError) as info:
            fogcore.loads(text.encode(), "s.json")
        assert unexpressed(str(info.value)) == name
        return
    pointer, value = EXAMPLES[name]
    document = copy.deepcopy(BASE)
    *parents, last = [int(t) if t.isdigit() else t for t in pointer.split("/")[1:]]
    node = document
    for key in parents:
        node = node[key]
    node[last] = value
    problems, schema_ok = judge(document)
    assert schema_ok and problems
    assert {unexpressed(p) for p in problems} == {name}, problems
