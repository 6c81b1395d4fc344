"""The family registry is complete: a family cannot be half added."""
from dataclasses import replace

import numpy as np
import pytest

import fogcore
from fogcore.families import COMMON_FIELDS, FAMILIES, Family
from fogcore.families.shader import FamilyShader
from fogcore.shader import glsl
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


def _variants(record, term):
    """The new term and, for a family with several codes, a term for each (a line with a length)."""
    if record.type == "line":
        return [term, replace(term, length=12.0)]
    return [term]


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_record_has_its_shader_description_and_glsl(kind):
    """Every family says how a shader gets it: its code families (with GLSL templates that exist),
    rows of the size its code declares, and the shifts that move them; or that it is summed."""
    record = FAMILIES[kind]
    shader = record.shader
    assert isinstance(shader, FamilyShader), f"{kind} has no shader description"
    term = record.new_term(np.array([5.0, 2.0, -3.0]), 200.0)
    if shader.summed:
        assert shader.codes == () and shader.code(term) is None
        return
    assert shader.codes and callable(shader.rows)
    used = set()
    for variant in _variants(record, term):
        code = shader.code(variant)
        assert code in shader.codes
        used.add(code.name)
        sig = code.signature(variant) if code.per_term else None
        rows = shader.pack(variant, np.array([1.0, 2.0, 3.0]), np.array([-4.0, 0.5, 7.0]))
        assert rows.shape == (code.rows_of(sig), 4) and np.isfinite(rows).all()
        for shift in shader.shifts_of(variant):
            assert 0 <= shift.row < rows.shape[0]
        for name in code.templates_of(sig):
            assert glsl.template(f"{name}.glsl"), name           # FileNotFoundError if missing
    assert used == {c.name for c in shader.codes}, f"{kind}: a declared code is never chosen"


def test_code_family_names_and_orders_are_unique():
    codes = [c for record in FAMILIES.values() if record.shader is not None for c in record.shader.codes]
    assert len({c.name for c in codes}) == len(codes) == len({c.order for c in codes})
    assert len({c.array_name for c in codes}) == len(codes)


FIT_KINDS = {"length", "extinction", "per_area", "per_height", "height", "position", "wave_direction",
             "wavelength", "phase", "half_width", "offset", "line_direction", "line_length"}


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_every_field_with_a_length_in_its_unit_says_how_a_scene_fit_changes_it(kind):
    """Design > Fit to Scene reads ``Field.fit``: a new family's lengths cannot be left unscaled."""
    for field in COMMON_FIELDS + FAMILIES[kind].fields:
        if "m" in field.unit:
            assert field.fit is not None, f"{kind}.{field.name} ({field.unit}) has no fit kind"
        assert field.fit is None or field.fit in FIT_KINDS, f"{kind}.{field.name}: unknown fit {field.fit!r}"
