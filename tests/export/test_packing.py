"""The export's in-shader packing (fogcore.export.timeline, written as shader code so that tracks on any
field stay exact) against the family records' own packing (ShaderDescription.frame, the renderer's
uniforms): evaluated with constants, every row agrees (phases and tile offsets modulo their period)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from designs import DESIGNS
from fogcore.export.library import packed_rows, value_document
from fogcore.export.timeline import Val
from fogcore.shader.description import ShaderDescription


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_the_exports_packing_is_the_family_records_packing(name):
    design = DESIGNS[name]
    description = ShaderDescription.from_design(design.at(0.0))
    rng = np.random.default_rng(11)
    for t in rng.uniform(-3, 20, 3):
        eye = rng.uniform(-300, 300, 3)
        still = design.at(t)
        frame = description.frame(design, t, origin=eye)
        periods = {(term.slot.code.array_name, term.slot.base + s.row): s.period
                   for term in description.terms(design, t) for s in term.shifts if s.period is not None}
        wind = [Val(c) for c in still.wind.displacement(t)]
        checked = 0
        for array, row, packed in packed_rows(still, value_document(still), wind, [Val(c) for c in eye]):
            if array == "constant":
                assert packed.const == pytest.approx(frame.constant, rel=1e-12, abs=1e-15)
            if row is None:
                continue
            mine = np.array([Val.of(v).const for v in packed])
            theirs = frame.arrays[array][row]
            period = periods.get((array, row))
            if period is not None:
                mine[3] = theirs[3] + math.remainder(mine[3] - theirs[3], period)
            assert np.allclose(mine, theirs, rtol=1e-9, atol=1e-9), (name, t, array, row, mine, theirs)
            checked += 1
        assert checked == sum(description.arrays.values())
