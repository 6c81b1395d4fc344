"""pyproject.toml states its licence the way setuptools >= 77 wants (PEP 639), so an install warns of nothing.

The table form ``license = { text = "MIT" }`` made every ``pip install`` print setuptools'
"`project.license` as a TOML table is deprecated" (checked with ``pip install -e . --dry-run``
in a clean build environment, setuptools 84); the SPDX string needs setuptools 77 to build.
"""
import tomllib
from pathlib import Path

from packaging.licenses import canonicalize_license_expression
from packaging.requirements import Requirement

PYPROJECT = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text("utf-8"))


def test_the_license_is_an_spdx_expression_and_still_mit():
    license = PYPROJECT["project"]["license"]
    assert isinstance(license, str), "give project.license as an SPDX string, e.g. \"MIT\", not a table"
    assert canonicalize_license_expression(license) == license == "MIT"


def test_the_build_asks_for_a_setuptools_that_reads_it():
    setuptools = next(Requirement(r) for r in PYPROJECT["build-system"]["requires"]
                      if Requirement(r).name == "setuptools")
    assert "77.0" in setuptools.specifier and "76.9" not in setuptools.specifier
