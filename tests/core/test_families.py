"""The family registry is complete: a family cannot be half added."""
import numpy as np
import pytest

import fogcore
from fogcore.families import COMMON_FIELDS, FAMILIES, Family
from fogcore.terms import TERM_TYPES


def test_every_term_type_is_registered_and_nothing_else():
    assert set(FAMILIES) == set(TERM_TYPES)


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_record_describes_exactly_the_term_fields(kind):
    record: Family = FAMILIES[kind]
    described = [f.name for f in COMMON_FIELDS] + [f.name for f in record.fields]
    assert record.term is TERM_TYPES[kind]
    assert sorted(described) == sorted(record.term.field_names())
    for attr in ("density", "kernel", "minimum", "new_term"):
        assert callable(getattr(record, attr)), f"{kind} lacks {attr}"
    if record.handle is not None:
        assert record.field(record.handle).kind == "vec3"


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_new_term_loads_and_its_minimum_bounds_the_density(kind):
    record = FAMILIES[kind]
    term = record.new_term(np.array([5.0, 2.0, -3.0]), 200.0)
    assert isinstance(term, record.term)
    design = fogcore.FogDesign(terms=(term,))
    assert fogcore.loads(fogcore.dumps(design)) == design
    points = np.random.default_rng(7).uniform(-300, 300, size=(4000, 3))
    assert np.all(record.density(term, points) >= record.minimum(term) - 1e-15)
