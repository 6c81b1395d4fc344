"""Random mutations of valid designs either load or raise DesignError, never anything else."""
import copy
import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fogcore

from samples import FULL, paths

WEIRD = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8), st.lists(st.floats(-1e3, 1e3), max_size=5),
    st.lists(st.lists(st.integers(-3, 3), max_size=3), max_size=3), st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
    st.just(10 ** 400), st.just([0, 0, 0]), st.just(-1.0), st.just(0.0),
)


ALL_PATHS = [p for p in paths(FULL) if p]


def mutate(document, path, action, value):
    doc = copy.deepcopy(document)
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    last = path[-1]
    if action == "replace":
        parent[last] = value
    elif action == "delete":
        del parent[last]
    elif action == "add" and isinstance(parent[last], dict):
        parent[last]["zz_" + str(value)[:5]] = value
    elif action == "add" and isinstance(parent[last], list):
        parent[last].append(value)
    return doc


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(ALL_PATHS), st.sampled_from(["replace", "delete", "add"]), WEIRD),
                min_size=1, max_size=3))
def test_mutated_designs_load_or_raise_design_error(mutations):
    doc = FULL
    for path, action, value in mutations:
        try:
            doc = mutate(doc, path, action, value)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed this path
    try:
        design = fogcore.from_dict(doc, "fuzz.json")
    except fogcore.DesignError as error:
        assert error.problems and all(p.startswith("fuzz.json: ") and "\n" not in p for p in error.problems)
        return
    # Whatever loads must save, reload to the same design, and evaluate without NaN
    # (tau may be +inf where the density itself overflows, e.g. height fog 4 km above its base).
    assert fogcore.loads(fogcore.dumps(design)) == design
    tau = design.optical_depth([[0.0, 1.0, 0.0]], [[30.0, 2.0, 40.0]])
    assert not any(math.isnan(v) for v in tau)
    f = design.transmittance([[0.0, 1.0, 0.0]], [[30.0, 2.0, 40.0]])
    assert all(0.0 <= v <= 1.0 for v in f)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_loads_or_raises_design_error(text):
    try:
        fogcore.loads(text, "fuzz.json")
    except fogcore.DesignError:
        pass


@settings(max_examples=200, deadline=None)
@given(st.integers(0, len(json.dumps(FULL)) - 1), st.integers(1, 20))
def test_truncated_and_spliced_files_raise_design_error(cut, width):
    """A file cut short is never a design; a spliced one that is no longer JSON says so (one that
    still is JSON may even load: the loader judges it)."""
    text = json.dumps(FULL)
    with pytest.raises(fogcore.DesignError) as info:
        fogcore.loads(text[:cut], "fuzz.json")
    assert str(info.value).startswith("fuzz.json: ")
    spliced = text[:cut] + text[cut + width:]
    try:
        json.loads(spliced)
    except json.JSONDecodeError:
        with pytest.raises(fogcore.DesignError, match=r"^fuzz\.json: line \d+ column \d+: not JSON"):
            fogcore.loads(spliced, "fuzz.json")
        return
    try:
        fogcore.loads(spliced, "fuzz.json")
    except fogcore.DesignError as error:
        assert str(error).startswith("fuzz.json: ")
