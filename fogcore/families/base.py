"""What a term family is: its fields (with units, bounds, defaults and meanings) and its behaviour.

One :class:`Family` record per term type (``fogcore.families.FAMILIES``). Everything
that differs between families reads it: the loader and the JSON Schema (the
:class:`Field` descriptions), the numpy model (``density`` / ``kernel``), the
validator (``minimum``), the shader generator (``shader``), the editor's
inspector fields and limits (``Field.ui``), its new-term defaults (``new_term``)
and its gizmos (``handle`` / ``half_radius``).

Units: lengths in scene units (written "m": the bundled scenes are in metres),
extinction in 1/scene unit, angles in radians in the file, times in seconds.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from .shader import FamilyShader

REQUIRED = object()
"""``Field.default`` of a field the file must give."""

#: The bounds of a term's numbers. Without them a finite but huge value (1e308) overflowed:
#: r^2 in the closed forms (float64), the float32 uniforms a shader gets (at most 3.4e38), the
#: volume bake's box. Within them every sum, square and product the model and the shaders form
#: stays finite: a span of 2 MAX_LENGTH squared times MAX_PER_AREA is 4e36.
MAX_LENGTH = 1e9
"""Largest length, and largest |coordinate|, a term's field holds (scene units; in metres a million km)."""
MAX_FACTOR = 1e9
"""Largest |value| of a term's weight (1/scene unit), control value, wind factor, phase (rad), constant c."""
MAX_PER_AREA = 1e18
"""Largest potential ``d`` (1/scene unit^2): half density at 1e-9 units from the centre (c = 1)."""
MAX_PER_LENGTH = 1e9
"""Largest height ``falloff`` (1/scene unit): a scale height of 1e-9 units."""

#: The kinds of value a field holds, as the file writes them.
FIELD_KINDS = (
    "number",      # a finite float within [low, high] (low exclusive if low_open); null if nullable
    "bool",        # true / false
    "string",      # a string of at most MAX_NAME characters (choices: one of them); null if nullable
    "vec3",        # [x, y, z], each within [low, high]
    "direction",   # a non-zero [x, y, z], normalised by the loader
    "axes",        # a list of 1 to 3 directions (polynomial)
    "per_axis",    # one number for every axis, or a list of one per axis (polynomial)
    "control",     # Bernstein control values nested one level per axis (polynomial)
    # design-level parts (fogcore.format_fields):
    "const",       # exactly choices[0] (the format's name, its version)
    "object",      # an object holding the fields of ``part`` (a Section); null if nullable
    "list",        # a list of ``min_items`` to ``max_items`` objects, each holding the fields of ``part``
    "terms",       # the list of terms, each read through its family's record
    "value",       # a track key's value: a number or nested lists of numbers, of its target's shape
)


@dataclass(frozen=True)
class UI:
    """How the editor shows a number field: the range its box accepts, its slider, its format.

    ``low`` / ``high`` are what the box accepts (within the field's own bounds); the
    slider spans ``slider_low`` .. ``slider_high`` (log-scaled if ``log``).
    """

    label: str
    low: float = -1e7
    high: float = 1e7
    slider_low: float | None = None
    slider_high: float | None = None
    log: bool = False
    decimals: int = 3
    suffix: str = ""
    slider: bool = True


@dataclass(frozen=True)
class Field:
    """One field of the file: its name, kind, unit, bounds, default and one-line meaning.

    ``omit_default``: the canonical file leaves the field out while it holds its
    default (written ``complete``, it is always there). ``part``, ``min_items``
    and ``max_items`` describe what an ``object`` or ``list`` field holds.

    ``fit``: how the value changes when a design is fitted to a scene of another size
    (:meth:`fogcore.fit.SceneFit.value`: ``length``, ``extinction``, ``position``, ...); None:
    it stays (a factor, a count, a colour).
    """

    name: str
    kind: str
    meaning: str
    unit: str = ""
    default: object = REQUIRED
    low: float | None = None
    low_open: bool = False
    high: float | None = None
    nullable: bool = False
    choices: tuple = ()
    ui: UI | None = None
    omit_default: bool = False
    part: object = None
    min_items: int = 0
    max_items: int | None = None
    fit: str | None = None

    def __post_init__(self):
        if self.kind not in FIELD_KINDS:
            raise ValueError(f"field {self.name!r}: unknown kind {self.kind!r}; use one of {FIELD_KINDS}")

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def bounds_text(self) -> str:
        """The allowed range in words, e.g. '> 0' or 'in [0, 1]' ('' when unbounded)."""
        if self.low is not None and self.high is not None:
            return f"in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}]"
        if self.low is not None:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.high is not None:
            return f"<= {self.high:g}"
        return ""


@dataclass(frozen=True)
class Family:
    """Everything fogcore and the editor know about one term type.

    * ``type``: the file's ``"type"`` string; ``term``: its frozen dataclass;
    * ``formula``: rho(x) in one line; ``fields``: its own fields in file order
      (the common ``weight``, ``enabled``, ``wind``, ``name`` are :data:`COMMON_FIELDS`);
    * ``density(term, points (N, 3)) -> (N,)``, weight included, wind not applied;
    * ``kernel(term) -> (segments -> tau)``: the closed-form optical depth
      (see :mod:`fogcore.integrals`);
    * ``minimum(term) -> float``: a lower bound (maybe -inf) of its density over all space;
    * ``new_term(centre (3,), size) -> Term``: a sensible new term for a scene of that
      centre and size (scene units);
    * ``handle``: the vec3 field a viewport gizmo drags (None: no handle);
    * ``half_radius(term) -> float | None``: where the density is half its peak, for gizmos;
    * ``shader``: its :class:`~fogcore.families.shader.FamilyShader` (code families, vec4 rows,
      packing, how the rows follow the wind; read by :mod:`fogcore.shader` and the exports).
    """

    type: str
    term: type
    formula: str
    fields: tuple[Field, ...]
    density: Callable
    kernel: Callable
    minimum: Callable
    new_term: Callable
    handle: str | None = None
    half_radius: Callable | None = None
    shader: "FamilyShader | None" = None

    def __post_init__(self):
        # The term class dispatches its density and optical depth through its record.
        self.term.family = self

    def field(self, name: str) -> Field:
        """The description of field ``name`` (common or own); KeyError if it has none."""
        for f in COMMON_FIELDS + self.fields:
            if f.name == name:
                return f
        raise KeyError(f"{self.type} has no field {name!r}")


COMMON_FIELDS: tuple[Field, ...] = (
    Field("weight", "number", "scales the term's density; the density's unit is 1/m", "1/m", fit="extinction",
          low=-MAX_FACTOR, high=MAX_FACTOR, ui=UI("Weight", -1e4, 1e4, 0.0, 0.1, decimals=6)),
    Field("enabled", "bool", "a disabled term is kept in the file but adds nothing", default=True,
          omit_default=True),
    Field("wind", "number", "how far the design's wind moves the term (0: fixed, 1: with the wind)", "",
          default=1.0, low=0.0, high=MAX_FACTOR, omit_default=True, ui=UI("Wind factor", 0.0, 100.0, None, 2.0)),
    Field("name", "string", "a label shown in the editor", default=None, nullable=True, omit_default=True),
)
