"""The term types, by name: each is declared in its family's module (:mod:`fogcore.families`).

``Term`` is the base every term extends (:mod:`fogcore.families.term`, which
states the conventions); ``TERM_TYPES[type]`` is the class of a file's
``"type"``. This module only gathers them, so that ``fogcore.terms.Cosine``
and friends keep working.
"""
from __future__ import annotations

from .families import FAMILIES
from .families.constant import Constant
from .families.cosine import Cosine
from .families.gaussian import Gaussian
from .families.height import Height
from .families.polynomial import Polynomial
from .families.potentials import Line, Point, Sphere
from .families.term import Term, Vec3

TERM_TYPES: dict[str, type[Term]] = {kind: record.term for kind, record in FAMILIES.items()}

__all__ = ["TERM_TYPES", "Term", "Vec3", "Constant", "Cosine", "Polynomial", "Point", "Line", "Sphere", "Height",
           "Gaussian"]
