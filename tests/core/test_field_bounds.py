"""Every number a term holds is bounded by its field description (``Field.low`` / ``high``).

A huge but finite value (1e308) used to get past the loader and overflow later: a sphere's
radius squared in ``fogdesign validate`` (an OverflowError), the float32 uniforms of the
shaders (inf), the volume bake's box. Now the loader refuses it with the usual one-line
problem, and a value *at* each bound goes through everything a design goes through:
validation, the uniforms (finite float32), the four shader exports and a volume bake.
The sweep reads the fields from the registry, so a new family's fields are checked too.
"""
import subprocess
import sys

import numpy as np
import pytest

from bounds_checks import (HUGE, TERM_FIELDS, TERM_IDS, assert_packs_exports_and_bakes, assert_validate_refuses,
                           term_document, write)
from fogcore.families import FAMILIES


def test_every_number_a_term_holds_has_finite_bounds():
    for kind, f in TERM_FIELDS:
        assert f.low is not None and f.high is not None, f"{kind}.{f.name}: give it low and high"
        assert np.isfinite([f.low, f.high]).all() and f.low < f.high, f"{kind}.{f.name}"


def test_validate_refuses_huge_values_in_one_line_each(tmp_path):
    """One ``fogdesign validate`` over a file per field and sign: one line per file (bounds_checks)."""
    files = {}
    for (kind, f), name in zip(TERM_FIELDS, TERM_IDS):
        for value in HUGE:
            doc = term_document(kind, f, value, everywhere=False)
            files[write(tmp_path, f"{name}{value:+g}", doc)] = f"/terms/0/{f.name}", f, value
    assert_validate_refuses(files)


def test_validate_refuses_the_reported_sphere_radius(tmp_path):
    """The report: a sphere of radius 1e308 crashed ``fogdesign validate`` with an OverflowError."""
    path = write(tmp_path, "sphere", term_document("sphere", FAMILIES["sphere"].field("radius"), 1e308))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "validate", str(path)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    assert result.stderr == f"{path}: /terms/0/radius: 1e+308 is out of range; it must be <= 1e+09\n"


def _at_bounds():
    for (kind, f), name in zip(TERM_FIELDS, TERM_IDS):
        yield pytest.param(kind, f, f.high, id=f"{name}=high")
        if not f.low_open:
            yield pytest.param(kind, f, f.low, id=f"{name}=low")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # a density may overflow to +inf (height fog far below its base)
@pytest.mark.parametrize("kind, field, value", list(_at_bounds()))
def test_a_value_at_its_bound_validates_packs_exports_and_bakes(tmp_path, capsys, kind, field, value):
    assert_packs_exports_and_bakes(write(tmp_path, "edge", term_document(kind, field, value)), tmp_path, capsys, (0.0, 3.0))
