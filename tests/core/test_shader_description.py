"""fogcore.shader.description: the language-neutral layer (layout, packed values, shift rules).

The GLSL it feeds is checked on the GPU against numpy in tests/render/test_glsl.py; here, without
a GPU: the layout is contiguous and complete, the baked path (unmoved rows + shifts, what an
exporter with D(t) inside applies) gives the same rows as the per-frame values, and each
family's shift rules mean what moving its term's fields means.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import fogcore
from fogcore.families import FAMILIES
from fogcore.families.shader import apply_shifts
from fogcore.shader.description import GLOBALS, ShaderDescription, structure_key

from samples import FULL

ORIGIN = np.array([1.0e5, -30.0, 2.5e4])


def full_design():
    return fogcore.from_dict(FULL)


def test_layout_is_contiguous_and_counts_every_enabled_term():
    design = full_design()
    d = ShaderDescription.from_design(design)
    enabled = [t for t in design.terms if t.enabled and t.type != "constant"]
    assert sum(use.count for use in d.codes) == len(enabled)
    for use in d.codes:
        base = 0
        for i, slot in enumerate(use.slots):
            assert (slot.index, slot.base) == (i, base)
            base += slot.rows
        assert d.arrays[use.code.array_name] == base
    assert d.uniform_vec4_count == len(GLOBALS) + sum(d.arrays.values())
    assert [use.code.order for use in d.codes] == sorted(use.code.order for use in d.codes)
    assert {use.code.name for use in d.codes} == {"cosine", "polynomial", "point", "line", "segment", "sphere",
                                                  "height", "gaussian"}
    assert ShaderDescription.from_design(design) is d            # one per structure


@pytest.mark.parametrize("t", [1.7, 6.3, 11.0])
def test_baked_rows_plus_shifts_equal_the_frame_values(t):
    """terms(): unmoved rows, wind factor and shifts; with d = wind D(t) - origin they give the
    packed values of frame() (the tracks at t included)."""
    design = full_design()
    d = ShaderDescription.from_design(design)
    values = d.frame(design, t, (0.3, 0.5, -0.8), origin=ORIGIN)
    displacement = design.wind_displacement(t)
    assert displacement.any()
    seen = 0
    for item in d.terms(design, t):
        moved = apply_shifts(item.rows.copy(), item.shifts, item.wind * displacement - ORIGIN)
        packed = values.arrays[item.slot.code.array_name][item.slot.base:item.slot.base + item.slot.rows]
        np.testing.assert_allclose(moved, packed, rtol=1e-12, atol=1e-9)
        seen += 1
    assert seen == sum(use.count for use in d.codes)
    assert values.constant == pytest.approx(design.at(t).terms[0].weight)


def _moved(term, d):
    """``term`` carried by ``d`` (3,): what a wind shift d means for each family's fields."""
    if hasattr(term, "center"):
        return replace(term, center=tuple(np.asarray(term.center) + d))
    if hasattr(term, "point"):
        return replace(term, point=tuple(np.asarray(term.point) + d))
    if term.type == "height":
        return replace(term, base=term.base + d[1])
    if term.type == "cosine":      # rho(x - d): phase - k a . d
        return replace(term, phase=term.phase - 2 * math.pi / term.wavelength * float(np.dot(term.direction, d)))
    if term.type == "polynomial":  # q(x - d): offset + a . d
        axes = np.atleast_2d(term.axes)
        return replace(term, offset=tuple(np.broadcast_to(term.offset, (len(axes),)) + axes @ d))
    raise AssertionError(term.type)


def _periodic(rows, shifts):
    """Rows with every reduced plane offset brought to [-period/2, period/2] (for comparison)."""
    rows = rows.copy()
    for s in shifts:
        if s.period is not None:
            rows[s.row, 3] = math.remainder(rows[s.row, 3], s.period)
    return rows


@pytest.mark.parametrize("kind", sorted(k for k in FAMILIES if not FAMILIES[k].shader.summed))
def test_shift_rules_mean_moving_the_term(kind):
    record = FAMILIES[kind]
    rng = np.random.default_rng(17)
    for _ in range(5):
        term = record.new_term(rng.uniform(-50, 50, 3), 200.0)
        if kind == "polynomial":
            term = replace(term, axes=((0.6, 0.8, 0.0), (0.0, 0.0, 1.0)), half_width=(7.0, 3.0), offset=(1.0, -2.0),
                           control=((0.1, 0.5), (0.9, 0.2)), tiling=str(rng.choice(["periodic", "none"])))
        shift = rng.uniform(-300, 300, 3)
        origin = rng.uniform(-300, 300, 3)
        packed = record.shader.pack(term, shift, origin)
        expected = _periodic(np.array(record.shader.rows(_moved(term, shift - origin)), dtype=np.float64),
                             record.shader.shifts_of(term))
        np.testing.assert_allclose(packed, expected, rtol=1e-10, atol=1e-9)


def test_values_refuse_another_structure_and_the_key_ignores_values():
    design = full_design()
    d = ShaderDescription.from_design(design)
    terms = list(design.terms)
    terms[5] = replace(terms[5], enabled=False)
    with pytest.raises(ValueError, match="structure"):
        d.frame(replace(design, terms=tuple(terms)), 0.0)
    terms = list(design.terms)
    terms[1] = replace(terms[1], weight=-3.0, wavelength=2.0)
    assert structure_key(replace(design, terms=tuple(terms))) == d.key
