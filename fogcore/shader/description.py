"""The language-neutral description of a design's shader: which code, which uniforms, which values.

:class:`ShaderDescription` is built from a design's *structure* (:func:`structure_key`: which
code families and how many terms of each, the signatures of per-term codes such as the
polynomials' degrees and tiling; never a value) and gives:

* ``codes``: the code families used, in the order of the generated sum, each with its
  :class:`Slot` per term (where the term's rows live in its array);
* ``arrays``: the uniform layout, array name -> vec4 rows (plus the :data:`GLOBALS`);
* ``loop_bounds``: the loops a GPU runs (tile walk, ray march);
* :meth:`ShaderDescription.frame`: the values at time t relative to an origin, float64
  (:class:`FrameValues`: the globals and every array's packed rows);
* :meth:`ShaderDescription.terms`: per term its slot, its wind factor and its rows *unmoved*
  with the :class:`~fogcore.families.shader.Shift` rules that move them: what an emitter that
  bakes values and evaluates the wind's D(t) inside its shader needs.

What each family packs and which templates it uses is its record's ``shader``
(:mod:`fogcore.families.shader`); this module only groups and lays out.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..families import FAMILIES
from ..families.polynomial import walks

#: Tile boundaries (all axes together) a segment may cross and still be integrated exactly by a 2- or
#: 3-axis periodic polynomial term; beyond, the part after crossing GPU_MAX_TILE_STEPS + 1 is
#: integrated as length * tile mean and the shader's truncation flag is set.
GPU_MAX_TILE_STEPS = 64

#: Most steps a ray march takes (its step count is clamped to [1, this]).
GPU_MAX_MARCH_STEPS = 1024

#: The values every shader has besides the family arrays (each one vec4 at most): the summed
#: constant extinction (1/length), the view rules (start_distance, max_distance, 1 - max_opacity,
#: sky_distance or -1), the fog colour (linear RGB), the in-scattering (strength * colour,
#: exponent; zero strength without a glow or a sun), the unit direction towards the sun.
GLOBALS = ("constant", "view", "color_rgb", "inscatter", "sun")


@lru_cache(maxsize=None)
def code_families() -> tuple:
    """Every code family of the registry, in the order of the generated sum."""
    codes = {c.name: c for record in FAMILIES.values() if record.shader is not None for c in record.shader.codes}
    return tuple(sorted(codes.values(), key=lambda c: c.order))


def _shader_of(term):
    record = FAMILIES[term.type].shader
    if record is None:
        raise ValueError(f"no shader for term type {term.type!r}")
    return record


def _grouped(design):
    """(summed terms, {code name: [(term, record)]}) of the enabled terms; design order within a
    code, per-term codes stably sorted by signature."""
    summed, groups = [], {}
    for term in design.terms:
        if not term.enabled:
            continue
        record = _shader_of(term)
        code = record.code(term)
        if code is None:
            summed.append(term)
        else:
            groups.setdefault(code.name, []).append((term, record))
    for code in code_families():
        if code.per_term and code.name in groups:
            groups[code.name].sort(key=lambda item: code.signature(item[0]))
    return summed, groups


def _key_entries(groups) -> tuple:
    entries = []
    for code in code_families():
        members = groups.get(code.name, ())
        entries.append((code.name, tuple(code.signature(t) for t, _ in members) if code.per_term else len(members)))
    return tuple(entries)


def structure_key(design, max_tile_steps: int = GPU_MAX_TILE_STEPS) -> tuple:
    """What the generated code depends on: hashable, free of every value.

    Equal for two designs whose enabled terms have the same code families and counts and the same
    signatures (polynomial control shapes and tilings; finite or infinite lines are two codes);
    the order of terms and the number of constant terms do not matter (constants are one summed
    value, code families are summed in a fixed order).
    """
    return ("fogcore.shader", int(max_tile_steps), GPU_MAX_MARCH_STEPS, _key_entries(_grouped(design)[1]))


@dataclass(frozen=True)
class Slot:
    """Where one term lives: its code family, its index among that code's terms (the id of its
    code block for a per-term code), its signature (None for a shared code), its first row in the
    code's array and its number of rows."""

    code: object
    index: int
    signature: object
    base: int
    rows: int


@dataclass(frozen=True)
class CodeUse:
    """A code family as one design uses it: its slots (at least one)."""

    code: object
    slots: tuple[Slot, ...]

    @property
    def count(self) -> int:
        return len(self.slots)


@dataclass
class FrameValues:
    """Every value of a shader at one time, relative to its origin (float64, scene units).

    ``constant``, ``view``, ``color_rgb``, ``inscatter``, ``sun``: see :data:`GLOBALS`;
    ``arrays``: array name -> (rows, 4) float64, the packed rows of its terms.
    """

    constant: float
    view: tuple
    color_rgb: tuple
    inscatter: tuple
    sun: tuple
    arrays: dict


@dataclass(frozen=True)
class TermInput:
    """One enabled term for an emitter that bakes values: its slot, the term (at the time asked),
    its wind factor, its rows unmoved (world origin, no wind) and the shifts that move them by
    d = wind * D(t) - origin (see :mod:`fogcore.families.shader`)."""

    slot: Slot
    term: object
    wind: float
    rows: np.ndarray
    shifts: tuple


class ShaderDescription:
    """The description of one design structure (see the module docstring).

    Build with :meth:`from_design` (cached per structure key) or :meth:`for_key`.
    """

    def __init__(self, key: tuple):
        self.key = key
        _, max_tile_steps, max_march_steps, entries = key
        self.max_tile_steps = max_tile_steps
        self.max_march_steps = max_march_steps
        by_name = {c.name: c for c in code_families()}
        uses, arrays = [], {}
        for name, members in entries:
            code = by_name[name]
            signatures = members if code.per_term else (None,) * members
            base, slots = 0, []
            for i, sig in enumerate(signatures):
                n = code.rows_of(sig)
                slots.append(Slot(code, i, sig, base, n))
                base += n
            if slots:
                uses.append(CodeUse(code, tuple(slots)))
                arrays[code.array_name] = base     # (one array per code family)
        self.codes: tuple[CodeUse, ...] = tuple(uses)
        self.arrays: dict = arrays
        self.counts: dict = {name: (len(m) if by_name[name].per_term else m) for name, m in entries}
        self.uniform_vec4_count = len(GLOBALS) + sum(arrays.values())
        self.loop_bounds = {
            "polynomial_tile_crossings": max_tile_steps,
            "polynomial_tile_pieces": max_tile_steps + 1,
            "walking_polynomials": sum(1 for use in uses if use.code.per_term
                                       for s in use.slots if walks(s.signature)),
            "march_steps": max_march_steps,
        }

    @classmethod
    def from_design(cls, design, max_tile_steps: int = GPU_MAX_TILE_STEPS) -> "ShaderDescription":
        """The description of ``design``'s structure (one instance per structure key)."""
        return cls.for_key(structure_key(design, max_tile_steps))

    @staticmethod
    @lru_cache(maxsize=64)
    def for_key(key: tuple) -> "ShaderDescription":
        return ShaderDescription(key)

    # ----------------------------------------------------------------- values

    def _frame_groups(self, frame):
        summed, groups = _grouped(frame)
        if ("fogcore.shader", self.max_tile_steps, self.max_march_steps, _key_entries(groups)) != self.key:
            raise ValueError("the design's structure differs from this shader's (a term added, removed, "
                             "disabled, or a degree / tiling / line length changed): describe the design again")
        return summed, groups

    def terms(self, design, t: float = 0.0) -> tuple[TermInput, ...]:
        """Every enabled non-summed term of ``design`` at time ``t`` with its slot and unmoved rows,
        in the order of the generated sum (ValueError if the design has another structure)."""
        frame = design.at(t)
        _, groups = self._frame_groups(frame)
        out = []
        for use in self.codes:
            for slot, (term, record) in zip(use.slots, groups[use.code.name]):
                out.append(TermInput(slot, term, float(term.wind), np.array(record.rows(term), dtype=np.float64),
                                     record.shifts_of(term)))
        return tuple(out)

    def frame(self, design, t: float = 0.0, sun_direction=None, origin=None) -> FrameValues:
        """The values of ``design`` at time ``t`` (seconds), positions relative to ``origin`` (3,)
        (default the world origin); ``sun_direction`` points towards the sun (normalised here; None
        or zero: no in-scattering glow). ValueError if the design at ``t`` has another structure."""
        frame = design.at(t)
        summed, groups = self._frame_groups(frame)
        origin = np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64).reshape(3)
        displacement = frame.wind.displacement(t)
        arrays = {}
        for use in self.codes:
            data = arrays.get(use.code.array_name)
            if data is None:
                data = arrays[use.code.array_name] = np.zeros((self.arrays[use.code.array_name], 4))
            for slot, (term, record) in zip(use.slots, groups[use.code.name]):
                data[slot.base:slot.base + slot.rows] = record.pack(term, term.wind * displacement, origin)
        sky = frame.sky_distance
        sun = None if sun_direction is None else np.asarray(sun_direction, dtype=np.float64).reshape(3)
        if sun is not None and np.linalg.norm(sun) > 0:
            sun = sun / np.linalg.norm(sun)
        else:
            sun = None
        glow = frame.inscattering
        if glow is not None and sun is not None:
            inscatter = tuple(float(glow.strength * c) for c in glow.color) + (float(glow.exponent),)
        else:
            inscatter = (0.0, 0.0, 0.0, 1.0)
        return FrameValues(
            constant=float(sum(float(term.weight) for term in summed)),
            view=(float(frame.start_distance), float(frame.max_distance), float(1.0 - frame.max_opacity),
                  float(sky) if sky is not None else -1.0),
            color_rgb=tuple(float(c) for c in frame.fog_color),
            inscatter=inscatter,
            sun=tuple(float(c) for c in sun) if sun is not None else (0.0, 1.0, 0.0),
            arrays=arrays)

    def __repr__(self) -> str:
        return f"ShaderDescription({self.counts})"
