"""The JSON Schema (draft 2020-12) of format version 1, generated from the field descriptions.

:func:`generate` builds it from :data:`fogcore.format_fields.TOP` (and the
sections under it) and from every family's fields (:mod:`fogcore.families`);
``fog-design-v1.schema.json`` beside this module is its output, shipped for
other tools (``fogdesign schema`` prints it; a test keeps the two equal).

The loader is the judge of a valid design; the schema says everything it can,
and :data:`UNEXPRESSED` lists, by name, the rules it cannot (its description
repeats them). Each names the words of the loader's message that it gives.
"""
from __future__ import annotations

import json

from ..families import COMMON_FIELDS, FAMILIES, Family, Field
from ..format_fields import MAX_DEGREE, MAX_NAME, TOP, Section
from ..reader import AXIS_KINDS

ID = "https://fogdesign.invalid/schema/fog-design-v1.schema.json"

#: Rules the loader applies that JSON Schema cannot state: name -> (what it is, words of the loader's message).
UNEXPRESSED = {
    "zero direction": ("a direction (and each polynomial axis) must not be zero, nor so small or large that its "
                       "length underflows or overflows", "a zero direction is not allowed"),
    "ragged control grid": ("every row of a polynomial's control values along an axis has the same number of values",
                            "the grid is ragged"),
    "keys in increasing time": ("wind keys and track keys are in strictly increasing t",
                                "keys must be in increasing time"),
    "track target exists": ("a track's target is a JSON Pointer to a number or list of numbers of the design written "
                            "out whole (defaults included), not the format, version, wind or animation",
                            ("names nothing in this design", "cannot be animated",
                             "only numbers and lists of numbers can be animated")),
    "key value shape": ("a track key's value has its target's shape", "does not match the target's shape"),
    "key value valid": ("every track key's value, written into the design, makes a valid design",
                        "a value the design refuses"),
    "direction keys not opposite": ("neighbouring keys of a linear or smooth track on a direction or a polynomial's "
                                    "axes do not point opposite ways (between them the direction would be zero)",
                                    "points opposite to the key before it"),
    "keys in all tracks": ("at most 10000 keys in all tracks together", "in all tracks together"),
    "finite numbers": ("numbers fit a 64-bit float (an integer like 1e400 is refused)", "the number is too large"),
    "integer version": ("the version is written as an integer (1, not 1.0)", "give the integer"),
    "file size": ("a file is at most 16 MiB", "at most 16777216 are read"),
}


def generate() -> dict:
    """The schema, as a JSON-ready dict (stable: the same descriptions give the same dict)."""
    rules = "; ".join(f"{name}: {what}" for name, (what, _) in UNEXPRESSED.items())
    top = _object(TOP)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": ID,
        "title": "fogdesign fog design, format version 1",
        "description": "Structure of a fog design file, generated from fogcore's field descriptions. "
                       f"The loader (fogcore.load) also checks what this schema cannot say: {rules}.",
        **top,
        "$defs": {
            "direction": _vector(None, None) | {"description": "a non-zero [x, y, z], normalised by the loader"},
            "value": {"anyOf": [{"type": "number"}, {"type": "array", "items": {"$ref": "#/$defs/value"}}],
                      "description": "a number or nested lists of numbers"},
            "term": {
                "type": "object", "required": ["type"],
                "properties": {"type": {"enum": list(FAMILIES)}},
                "allOf": [{"if": {"properties": {"type": {"const": kind}}},
                           "then": {"$ref": f"#/$defs/{kind}"}} for kind in FAMILIES],
            },
            **{kind: _family(record) for kind, record in FAMILIES.items()},
        },
    }


def _family(record: Family) -> dict:
    """One family's term object: its common and own fields; unknown fields are kept, so allowed."""
    fields = COMMON_FIELDS + record.fields
    out = {
        "type": "object",
        "description": record.formula,
        "properties": {"type": {"const": record.type}, **{f.name: _field(f) for f in fields}},
        "required": ["type"] + [f.name for f in fields if f.required],
    }
    if any(f.kind == "axes" for f in fields):
        dependent = [f for f in fields if f.kind in AXIS_KINDS]
        axes = next(f.name for f in fields if f.kind == "axes")
        out["allOf"] = [{"if": {"properties": {axes: {"minItems": k, "maxItems": k}}, "required": [axes]},
                         "then": {"properties": {f.name: _field(f, k) for f in dependent}}} for k in (1, 2, 3)]
    return out


def _object(section: Section) -> dict:
    out = {"type": "object"}
    if not section.keep_unknown:
        out["additionalProperties"] = False
    required = [f.name for f in section.fields if f.required]
    if required:
        out["required"] = required
    out["properties"] = {f.name: _field(f) for f in section.fields}
    return out


def _number(f: Field) -> dict:
    out = {"type": "number"}
    if f.low is not None:
        out["exclusiveMinimum" if f.low_open else "minimum"] = f.low
    if f.high is not None:
        out["maximum"] = f.high
    return out


def _vector(low, high, size=3) -> dict:
    item = _number(Field("item", "number", "", low=low, high=high))
    return {"type": "array", "items": item, "minItems": size, "maxItems": size}


def _levels(f: Field, depth: int) -> dict:
    """Control values (numbers within ``f``'s bounds) nested ``depth`` levels, 1 to MAX_DEGREE + 1 a level."""
    node: dict = _number(f)
    for _ in range(depth):
        node = {"type": "array", "items": node, "minItems": 1, "maxItems": MAX_DEGREE + 1}
    return node


def _field(f: Field, axes: int | None = None) -> dict:
    """The schema of one field (``axes``: the term's number of axes, for per-axis kinds)."""
    if f.kind == "number":
        out = _number(f)
    elif f.kind == "bool":
        out = {"type": "boolean"}
    elif f.kind == "string":
        out = {"type": "string", "maxLength": MAX_NAME}
        if f.choices:
            out["enum"] = list(f.choices)
    elif f.kind == "vec3":
        out = _vector(f.low, f.high)
    elif f.kind == "direction":
        out = {"$ref": "#/$defs/direction"}
    elif f.kind == "axes":
        out = {"type": "array", "items": {"$ref": "#/$defs/direction"}, "minItems": 1, "maxItems": 3}
    elif f.kind == "per_axis":
        one = _number(f)
        sizes = {"minItems": axes, "maxItems": axes} if axes else {"minItems": 1, "maxItems": 3}
        out = {"oneOf": [one, {"type": "array", "items": one, **sizes}]}
    elif f.kind == "control":
        out = _levels(f, axes) if axes else {"anyOf": [_levels(f, k) for k in (1, 2, 3)]}
    elif f.kind == "const":
        out = {"const": f.choices[0]}
    elif f.kind == "object":
        out = _object(f.part)
    elif f.kind == "list":
        out = {"type": "array", "items": _object(f.part)}
        if f.min_items:
            out["minItems"] = f.min_items
        if f.max_items is not None:
            out["maxItems"] = f.max_items
    elif f.kind == "terms":
        out = {"type": "array", "maxItems": f.max_items, "items": {"$ref": "#/$defs/term"}}
    elif f.kind == "value":
        out = {"$ref": "#/$defs/value"}
    else:
        raise ValueError(f"field {f.name!r}: no schema for kind {f.kind!r}")
    if axes:
        return out
    if f.nullable:
        out = {"anyOf": [{"type": "null"}, out]}
    meaning = f.meaning + (f" ({f.unit})" if f.unit else "")
    described = {"description": meaning} if meaning else {}
    if not f.required and f.kind not in ("object", "list") and f.default is not None:
        described["default"] = list(f.default) if isinstance(f.default, tuple) else f.default
    return described | out


def text() -> str:
    """The schema as the shipped file holds it (and ``fogdesign schema`` prints it)."""
    return json.dumps(generate(), indent=1, ensure_ascii=False) + "\n"
