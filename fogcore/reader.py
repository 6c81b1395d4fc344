"""Reading one field of a parsed JSON document from its :class:`~fogcore.families.base.Field` description.

:class:`Reader` has one reader per field kind (number, bool, string, vec3,
direction, axes, per_axis, control); :meth:`Reader.field` picks it. A reader
returns the value (the field's default where the file omits an optional field)
or None after recording a problem, ``FILE: /json/pointer: what is wrong; what
is allowed``, so that a whole document is read and every problem reported.
"""
from __future__ import annotations

import math

import numpy as np

from .families.base import Field
from .json_strict import pointer_token as escape   # (a message's JSON Pointer token; io and validation take it here)
from .format_fields import MAX_DEGREE, MAX_NAME

#: The order a term's own fields are read in, by kind (then in file order): directions
#: first, the fields that need the number of axes last, after the axes.
READ_ORDER = {"direction": 0, "axes": 2, "per_axis": 2, "control": 2}
AXIS_KINDS = ("per_axis", "control")
"""Kinds whose shape depends on the term's ``axes`` field (read after it; skipped if it is unreadable)."""


_MISSING_TEXT = {
    "number": "missing; a number is required",
    "string": "missing; a string is required",
    "vec3": "missing; a list of 3 numbers [x, y, z] is required",
    "direction": "missing; a list of 3 numbers [x, y, z] is required",
    "axes": "missing; give a list of 1 to 3 directions, e.g. [[1, 0, 0]]",
}
"""What a required field of each kind says when the file omits it (per-axis kinds say it themselves)."""


class Reader:
    """Walks a parsed JSON document, collecting problems instead of stopping at the first."""

    def __init__(self, source: str):
        self.source = source
        self.problems: list[str] = []

    def fail(self, path: str, what: str) -> None:
        self.problems.append(f"{self.source}: {path or '/'}: {what}")

    def field(self, f: Field, obj: dict, path: str, axes: int | None = None):
        """``obj[f.name]`` read as its kind says (``axes``: the term's number of axes, for per-axis kinds)."""
        where = f"{path}/{f.name}"
        if f.name not in obj and f.kind not in ("bool", "per_axis", "control"):
            return self.missing(f, where)
        if f.kind in AXIS_KINDS:
            return getattr(self, f.kind)(f, obj, where, axes)
        if f.kind == "bool":
            return self.boolean(obj.get(f.name, f.default), where)
        return getattr(self, f.kind)(f, obj[f.name], where)

    def missing(self, f: Field, where: str):
        """The default of an optional field; a problem for a required one."""
        if not f.required:
            return f.default
        if f.kind == "string" and f.choices:
            self.fail(where, f"missing; a string is required ({_choices(f.choices)})")
        else:
            self.fail(where, _MISSING_TEXT[f.kind])
        return None

    # --- scalars -------------------------------------------------------------

    def number(self, f: Field, value, where: str):
        """A finite float within [low, high] (low exclusive if low_open), or null where nullable."""
        if value is None and f.nullable:
            return None
        return self.finite(value, where, f.low, f.low_open, f.high, "null or a number" if f.nullable else "a number")

    def finite(self, value, where, low=None, low_open=False, high=None, expected="a number"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"{describe(value)} is not allowed; give {expected}")
            return None
        try:
            value = float(value)
        except OverflowError:
            self.fail(where, "the number is too large; give a finite number")
            return None
        if not math.isfinite(value):
            self.fail(where, f"{value} is not allowed; give a finite number")
            return None
        if low is not None and (value <= low if low_open else value < low):
            self.fail(where, f"{value:g} is out of range; it must be {'>' if low_open else '>='} {low:g}")
            return None
        if high is not None and value > high:
            self.fail(where, f"{value:g} is out of range; it must be <= {high:g}")
            return None
        return value

    def boolean(self, value, where: str):
        if not isinstance(value, bool):
            self.fail(where, f"{describe(value)} is not allowed; give true or false")
            return None
        return value

    def string(self, f: Field, value, where: str):
        """A string of at most :data:`MAX_NAME` characters, one of ``f.choices`` if it has them."""
        if value is None and f.nullable:
            return None
        if not isinstance(value, str):
            self.fail(where, f"{describe(value)} is not allowed; give a string")
            return None
        if len(value) > MAX_NAME:
            self.fail(where, f"the string has {len(value)} characters; at most {MAX_NAME} are allowed")
            return None
        if f.choices and value not in f.choices:
            self.fail(where, f"{value!r} is not allowed; use {_choices(f.choices)}")
            return None
        return value

    # --- vectors -------------------------------------------------------------

    def vec3(self, f: Field, value, where: str):
        """[x, y, z], each within the field's bounds."""
        both = f.low is not None and f.high is not None
        return self.vector(value, where, low=f.low, high=f.high,
                           what=f"numbers in [{f.low:g}, {f.high:g}]" if both else "numbers")

    def vector(self, value, where, size=3, *, low=None, high=None, what="numbers"):
        if not isinstance(value, list) or len(value) != size:
            self.fail(where, f"{describe(value)} is not allowed; give a list of {size} {what}")
            return None
        items = [self.finite(v, f"{where}/{i}", low, False, high) for i, v in enumerate(value)]
        return None if any(v is None for v in items) else tuple(items)

    def direction(self, f: Field | None, value, where: str):
        """A unit vector from a non-zero 3-vector."""
        vec = self.vector(value, where)
        if vec is None:
            return None
        norm = math.sqrt(sum(v * v for v in vec))
        if not norm > 0 or not math.isfinite(norm):
            self.fail(where, "a zero direction is not allowed; give a non-zero [x, y, z]")
            return None
        if abs(norm - 1.0) <= 1e-12:
            return vec  # already unit: keep it bit for bit, so load -> save -> load is the identity
        return tuple(v / norm for v in vec)

    # --- the polynomial's axes and what depends on their number ---------------

    def axes(self, f: Field, value, where: str):
        """1 to 3 directions; None (the dependent fields are then not read) if not a list of 1 to 3."""
        if not isinstance(value, list) or not 1 <= len(value) <= 3:
            self.fail(where, f"{describe(value)} is not allowed; give a list of 1 to 3 directions")
            return None
        return tuple(self.direction(None, a, f"{where}/{i}") for i, a in enumerate(value))

    def per_axis(self, f: Field, obj: dict, where: str, k: int):
        """One number for all ``k`` axes or a list of one per axis, each within the field's bounds."""
        if f.name not in obj:
            if f.required:
                self.fail(where, f"missing; give a number {f.bounds_text()} or a list of {k}")
                return None
            return (f.default,) * k
        value = obj[f.name]
        if isinstance(value, list):
            if len(value) != k:
                self.fail(where, f"{describe(value)} is not allowed; give one number per axis ({k})")
                return None
            items = [self.finite(v, f"{where}/{i}", f.low, f.low_open, f.high) for i, v in enumerate(value)]
            return None if any(v is None for v in items) else tuple(items)
        single = self.finite(value, where, f.low, f.low_open, f.high, expected=f"a number or a list of {k}")
        return None if single is None else (single,) * k

    def control(self, f: Field, obj: dict, where: str, k: int):
        """Bernstein control values nested ``k`` levels deep, 1 to MAX_DEGREE + 1 a level, not ragged."""
        if f.name not in obj:
            self.fail(where, f"missing; give Bernstein control values nested {k} level(s) deep")
            return None

        def walk(node, depth, here):
            if depth == k:
                return self.finite(node, here, f.low, f.low_open, f.high)
            if not isinstance(node, list) or not 1 <= len(node) <= MAX_DEGREE + 1:
                self.fail(here, f"{describe(node)} is not allowed; give a list of 1 to {MAX_DEGREE + 1} "
                                f"values (degree at most {MAX_DEGREE}) nested {k} level(s) deep")
                return None
            items = [walk(child, depth + 1, f"{here}/{i}") for i, child in enumerate(node)]
            return None if any(v is None for v in items) else tuple(items)

        control = walk(obj[f.name], 0, where)
        if control is None:
            return None
        try:
            arr = np.asarray(control, dtype=np.float64)
        except ValueError:
            arr = None
        if arr is None or arr.ndim != k:
            self.fail(where, "the grid is ragged; every row along an axis must have the same number of values")
            return None
        return control

    def section_object(self, raw, path: str, section) -> bool:
        """Whether ``raw`` is an object, so its fields can be read: False for anything else, reported with
        ``section``'s hint; True for an object, each field ``section`` does not know reported by name (the
        others are still read)."""
        if not isinstance(raw, dict):
            self.fail(path, f"{describe(raw)} is not allowed; {section.hint}")
            return False
        self.check_fields(raw, path, section.names)
        return True

    def check_fields(self, obj: dict, path: str, known) -> None:
        """Refuse fields this version cannot keep (in places that have no ``extra``)."""
        for key in obj:
            if key not in known:
                self.fail(f"{path}/{escape(key)}", f"unknown field; allowed here: {', '.join(known)}")


def _choices(choices) -> str:
    return " or ".join(repr(c) for c in choices)


def describe(value) -> str:
    """A value as a message names it: null, true, 3, the string 'x', a list of 2, an object."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return f"the string {value[:40]!r}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__
