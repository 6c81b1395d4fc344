"""The registry of term families: one :class:`~fogcore.families.base.Family` record per term type.

``FAMILIES[type]`` is the record of a file's ``"type"``; :func:`family` looks one up
with a clear error. To add a family, write one module here (its fields, density,
closed form, minimum, new-term defaults, gizmo handle and shader description) and
add it to :data:`FAMILIES`; ``tests/core/test_families.py`` fails while any part is
missing. See ``docs/architecture.md``.
"""
from __future__ import annotations

from .base import COMMON_FIELDS, FIELD_KINDS, REQUIRED, UI, Family, Field
from .constant import FAMILY as CONSTANT
from .cosine import FAMILY as COSINE
from .gaussian import FAMILY as GAUSSIAN
from .height import FAMILY as HEIGHT
from .polynomial import FAMILY as POLYNOMIAL
from .potentials import LINE, POINT, SPHERE

FAMILIES: dict[str, Family] = {
    f.type: f for f in (CONSTANT, COSINE, POLYNOMIAL, POINT, LINE, SPHERE, HEIGHT, GAUSSIAN)
}

__all__ = ["FAMILIES", "family", "Family", "Field", "UI", "COMMON_FIELDS", "FIELD_KINDS", "REQUIRED"]


def family(kind: str) -> Family:
    """The record of term type ``kind``; KeyError naming the known types."""
    try:
        return FAMILIES[kind]
    except KeyError:
        raise KeyError(f"unknown term type {kind!r}; known: {', '.join(FAMILIES)}") from None
