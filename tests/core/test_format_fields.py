"""The dataclasses' defaults are the file's defaults, as the field descriptions state them.

(``FogDesign`` and ``Inscattering`` take theirs from the descriptions, so only the
others are compared.)"""
import dataclasses

import pytest

from fogcore.animation import Animation, Key, Track
from fogcore.design import FogDesign, Inscattering
from fogcore.families import COMMON_FIELDS, FAMILIES
from fogcore.format_fields import ANIMATION, INSCATTERING, TOP, TRACK, TRACK_KEY, WIND, WIND_KEY
from fogcore.wind import Wind, WindKey


def dataclass_default(cls, name):
    field = {f.name: f for f in dataclasses.fields(cls)}[name]
    if field.default is not dataclasses.MISSING:
        return field.default
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    return dataclasses.MISSING


@pytest.mark.parametrize("section, cls", [(WIND, Wind), (WIND_KEY, WindKey), (ANIMATION, Animation),
                                          (TRACK, Track), (TRACK_KEY, Key)], ids=lambda v: getattr(v, "name", ""))
def test_design_level_defaults(section, cls):
    for f in section.fields:
        if f.kind == "const":
            continue
        assert f.name in {x.name for x in dataclasses.fields(cls)}, f"{cls.__name__} lacks {f.name}"
        if f.required:
            continue
        default = dataclass_default(cls, f.name)
        assert default == f.default, (cls.__name__, f.name)


def test_every_top_level_field_is_a_design_attribute():
    names = {f.name for f in dataclasses.fields(FogDesign)}
    assert [f.name for f in TOP.fields if f.kind != "const" and f.name not in names] == []
    assert [f.name for f in INSCATTERING.fields if f.name not in {x.name for x in dataclasses.fields(Inscattering)}] == []


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_term_defaults(kind):
    record = FAMILIES[kind]
    for f in COMMON_FIELDS + record.fields:
        if f.required:
            continue
        expected = (f.default,) if f.kind == "per_axis" else f.default
        assert dataclass_default(record.term, f.name) == expected, (kind, f.name)
