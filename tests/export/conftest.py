"""Fixtures of the export tests: the designs of :mod:`volume_samples` as FogDesigns."""
from __future__ import annotations

import json

import pytest

import fogcore
from volume_samples import BLOB, SCENES


@pytest.fixture
def blob():
    return fogcore.from_dict(json.loads(json.dumps(BLOB)), source="<blob>")


@pytest.fixture
def fig10():
    return fogcore.load(SCENES / "fig10-bridge-wind.json")
