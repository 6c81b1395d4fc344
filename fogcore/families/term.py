"""What every term is: the frozen dataclass each family's term type extends.

Conventions (see ``docs/format.md``):

* world coordinates, y up, lengths in scene units ("metres");
* a term's ``weight`` scales its density; extinction is optical depth per unit
  length, so a constant of weight ``k`` gives ``tau = k * L`` over length ``L``;
* vectors are tuples of three floats, directions are unit length (the loader
  normalises them);
* ``wind`` is the factor by which the design's wind displacement moves the term.

Terms are frozen: an edit makes a new term with :func:`dataclasses.replace`,
which is what lets the editor's undo stack keep old and new values cheaply.
Each term type is declared in its family's module (:mod:`fogcore.families`);
its :class:`~fogcore.families.base.Family` record binds itself to the class as
``family``, and :meth:`Term.density` / :meth:`Term.optical_depth` dispatch
through it.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np

from ..integrals.segments import _check_segments, _run_blocks

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Term:
    """Fields every term has.

    ``extra`` holds fields of the file this version does not know, so that a
    newer editor's additions survive a load/save round trip.
    """

    type: ClassVar[str] = ""
    family: ClassVar[object] = None  # the term type's Family record, bound by Family itself
    weight: float = 0.0
    enabled: bool = True
    wind: float = 1.0
    name: str | None = None
    extra: tuple[tuple[str, object], ...] = field(default=(), compare=True, repr=False)

    def density(self, points: np.ndarray) -> np.ndarray:
        """Extinction (1/length) of this term at ``points`` (N, 3), wind not applied."""
        return self.family.density(self, np.asarray(points, dtype=np.float64))

    def optical_depth(self, origins: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Exact line integral of :meth:`density` from each origin to each end (N,)."""
        return _run_blocks(self.family.kernel(self), *_check_segments(origins, ends))

    @classmethod
    def field_names(cls) -> list[str]:
        """The file's field names for this type, in the order they are written."""
        return [f.name for f in fields(cls) if f.name != "extra"]
