"""What a term family gives the shader generator: its ``Family.shader`` record.

A term reaches a shader as *rows*: float64 arrays of shape (n, 4), one vec4 (float4) uniform
per row, in scene units. A family describes them in two parts:

* ``rows(term)``: the rows of the term where it stands, unmoved, relative to the world origin;
* ``shifts(term)``: how those rows follow d = wind factor * D(t) - origin, the wind's
  displacement of the term minus the frame origin the shader's positions are relative to
  (:class:`Shift`: a row's xyz, its y, or the offset of a plane).

``pack(term, shift, origin)`` applies the shifts in float64, so a shader only ever sees
numbers relative to the origin (the eye); an emitter that bakes values and evaluates D(t)
itself (fogcore.shader's docstring) applies the same shifts in its own language.

Every term of a family uses one :class:`CodeFamily` (``code(term)``): the code that evaluates
it, e.g. ``line`` for an infinite line and ``segment`` for a line with a length. A code family
with a ``signature`` generates one code block per term (the polynomials: their degrees and
tiling change the code); one without it shares one block among its terms, indexed by term.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

SHIFT_KINDS = ("point", "y", "plane")


@dataclass(frozen=True)
class Shift:
    """How row ``row`` follows d = wind shift - origin (scene units).

    * ``point``: the row's xyz is a position: ``xyz += d``;
    * ``y``: its y is a height: ``y += d.y``;
    * ``plane``: xyz is a plane's normal (scaled) and w its offset: ``w += sign * dot(xyz, d)``,
      then, with a ``period``, w is reduced to [-period / 2, period / 2] (a cosine's phase,
      modulo 2 pi; a tiled polynomial's offset, modulo its tile).
    """

    row: int
    kind: str
    sign: float = 1.0
    period: float | None = None

    def __post_init__(self):
        if self.kind not in SHIFT_KINDS:
            raise ValueError(f"shift kind {self.kind!r}: use one of {SHIFT_KINDS}")


def apply_shifts(rows: np.ndarray, shifts, d: np.ndarray) -> np.ndarray:
    """``rows`` (n, 4) float64 moved by ``d`` (3,) as ``shifts`` say, in place; returns ``rows``."""
    for s in shifts:
        row = rows[s.row]
        if s.kind == "point":
            row[:3] += d
        elif s.kind == "y":
            row[1] += d[1]
        else:
            w = float(row[3]) + s.sign * float(row[:3] @ d)
            row[3] = math.remainder(w, s.period) if s.period is not None else w
    return rows


@dataclass(frozen=True)
class CodeFamily:
    """One kind of generated code: terms that share a template and a row layout.

    * ``name``: the code's name (GLSL: ``fog_tau_<name>``); ``array``: the uniform array its
      rows live in (default ``name``; GLSL: ``fog_<array>``);
    * ``order``: its place in the generated sum (code families are summed in increasing order;
      the order is part of what the code computes in float32);
    * ``rows``: vec4 rows per term, or ``rows(signature)`` for a code with a signature;
    * ``templates``: the template names (no extension) an emitter renders for it, or
      ``templates(signature)``;
    * ``signature(term)``: None for a code shared by all its terms; otherwise what about a term
      changes its code (hashable), and every term gets a code block of its own.
    """

    name: str
    order: int
    rows: int | Callable
    templates: tuple[str, ...] | Callable
    signature: Callable | None = None
    array: str = ""

    @property
    def array_name(self) -> str:
        return self.array or self.name

    @property
    def per_term(self) -> bool:
        return self.signature is not None

    def rows_of(self, signature=None) -> int:
        return self.rows(signature) if callable(self.rows) else int(self.rows)

    def templates_of(self, signature=None) -> tuple[str, ...]:
        return tuple(self.templates(signature)) if callable(self.templates) else tuple(self.templates)


@dataclass(frozen=True)
class FamilyShader:
    """A family's shader description (``Family.shader``).

    * ``codes``: the code families its terms use; ``code(term)`` picks one (default: the only one);
    * ``rows(term)``: the unmoved rows; ``shifts``: how they move (module docstring), a tuple of
      :class:`Shift` or ``shifts(term)`` when it depends on the term (:meth:`shifts_of`);
    * ``summed``: the family generates no code: its weights add up into the design's constant
      extinction (the ``constant`` family; ``codes`` empty).
    """

    codes: tuple[CodeFamily, ...] = ()
    rows: Callable | None = None
    shifts: tuple | Callable = ()
    choose: Callable | None = None
    summed: bool = False

    def code(self, term) -> CodeFamily | None:
        """The code family of ``term`` (None for a summed family)."""
        if self.summed:
            return None
        return self.choose(term) if self.choose is not None else self.codes[0]

    def shifts_of(self, term) -> tuple:
        """The :class:`Shift` rules of ``term``'s rows."""
        return tuple(self.shifts(term)) if callable(self.shifts) else self.shifts

    def pack(self, term, shift, origin) -> np.ndarray:
        """The rows of ``term`` moved by the wind ``shift`` (3,) relative to ``origin`` (3,), float64."""
        d = np.asarray(shift, dtype=np.float64).reshape(3) - np.asarray(origin, dtype=np.float64).reshape(3)
        return apply_shifts(np.array(self.rows(term), dtype=np.float64), self.shifts_of(term), d)


SUMMED = FamilyShader(summed=True)
"""The record of a family summed into the constant extinction (no code, no rows)."""

