"""Reading and writing fog design files (format ``fogdesign``, version 1).

* :func:`load` / :func:`loads` parse and validate, raising :class:`DesignError`
  with every problem found, each naming the file and the JSON Pointer of the
  bad value, what is wrong and what is allowed;
* :func:`dumps` / :func:`save` write the canonical form; ``save`` is atomic
  (a temporary file in the same folder, then a rename), so a failed save
  leaves the previous file as it was;
* fields this version does not know, at the top level and in terms, are kept
  and written back (and reported as warnings by :func:`fogcore.validate`).

Limits, so that a hostile or broken file cannot exhaust memory or the GPU:
see the ``MAX_*`` constants of :mod:`fogcore.format_fields`, which
describes every design-level field; each term's fields are its family's
(:mod:`fogcore.families`), read by the generic readers of :mod:`fogcore.reader`.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import json_strict
from .animation import Animation, Key, Track, assign, opposite_key, pointer_tokens, resolve
from .atomic import write_whole
from .design import FogDesign, Inscattering
from .errors import DesignError, cannot_read
from .families import COMMON_FIELDS, FAMILIES, Field
from .families.term import Term
from .format_fields import (ANIMATION, FORMAT, INSCATTERING, MAX_DEGREE, MAX_FILE_BYTES, MAX_KEYS, MAX_NAME,
                            MAX_TERMS, TOP, TOP_FIELD_NAMES, TRACK, TRACK_KEY, VERSION, WIND, WIND_KEY, Section)
from .reader import AXIS_KINDS, READ_ORDER, Reader, describe, escape
from .wind import Wind, WindKey

__all__ = ["load", "loads", "from_dict", "save", "dumps", "to_dict", "format_json", "schema", "terms_dumps",
           "terms_loads", "TermsText", "FORMAT", "VERSION", "MAX_FILE_BYTES", "MAX_TERMS", "MAX_DEGREE", "MAX_KEYS",
           "MAX_NAME", "TOP_FIELD_NAMES"]

_MISSING = object()

# --- terms ------------------------------------------------------------------

_TYPE = Field("type", "string", "the term's family", choices=tuple(FAMILIES))
"""A term's ``type``: one of the registered families."""


def _read_term(r: Reader, raw, path: str) -> Term | None:
    """A term through its family's field descriptions; None (with problems) if anything is wrong."""
    if not isinstance(raw, dict):
        r.fail(path, f"{describe(raw)} is not allowed; a term is an object with a \"type\"")
        return None
    kind = r.field(_TYPE, raw, path)
    if kind is None:
        return None
    record = FAMILIES[kind]
    before = len(r.problems)
    values = {f.name: r.field(f, raw, path) for f in COMMON_FIELDS}
    axes = None
    for f in sorted(record.fields, key=lambda f: READ_ORDER.get(f.kind, 1)):
        if f.kind in AXIS_KINDS:
            if axes is None:
                continue  # the axes are unreadable: their number is unknown
            values[f.name] = r.field(f, raw, path, axes=len(axes))
        else:
            values[f.name] = r.field(f, raw, path)
            if f.kind == "axes":
                axes = values[f.name]
    known = {"type", *record.term.field_names()}
    extra = _kept(r, raw, known, path)
    if len(r.problems) > before:
        return None
    return record.term(**values, extra=extra)


def _kept(r: Reader, obj: dict, known, path: str) -> tuple:
    """The ``(name, value)`` pairs of the fields this version does not know, kept to be written back.

    Their numbers must be finite too: the file could not be saved again otherwise
    (Python's JSON reader takes NaN and Infinity, JSON has neither).
    """
    extra = tuple((k, v) for k, v in obj.items() if k not in known)
    for key, value in extra:
        if not _finite_everywhere(value):
            r.fail(f"{path}/{escape(key)}", "NaN and infinities are not allowed, even in a field this version "
                                            "does not know (it is kept and written back); give finite numbers")
    return extra


def _finite_everywhere(value) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite_everywhere(v) for v in value)
    if isinstance(value, dict):
        return all(_finite_everywhere(v) for v in value.values())
    return True


# --- the rest of the design --------------------------------------------------

def _read_fields(r: Reader, section: Section, raw: dict, path: str, names) -> dict:
    """``{name: value}`` of the section's fields ``names`` (each None where it has a problem)."""
    return {name: r.field(section.field(name), raw, path) for name in names}


def _read_inscattering(r, raw, path="/inscattering"):
    if raw is None:
        return None
    if not r.section_object(raw, path, INSCATTERING):
        return None
    values = _read_fields(r, INSCATTERING, raw, path, INSCATTERING.names)
    if None in values.values():
        return None
    return Inscattering(**values)


def _read_keys(r, keys_raw, path, section: Section, read_value):
    """``(t, value)`` pairs of a key list ``[{"t": seconds, value_name: ...}]``, strictly increasing in t.

    Keys with a problem are reported and left out.
    """
    pairs = []
    for i, key in enumerate(keys_raw):
        where = f"{path}/{i}"
        if not r.section_object(key, where, section):
            continue
        t = r.field(section.field("t"), key, where)
        value = read_value(key, where)
        if t is not None and pairs and t <= pairs[-1][0]:
            r.fail(f"{where}/t", f"{t:g} is not after the previous key ({pairs[-1][0]:g}); "
                                 "keys must be in increasing time")
            continue
        if t is not None and value is not None:
            pairs.append((t, value))
    return pairs


def _read_wind(r, raw, path="/wind"):
    if not r.section_object(raw, path, WIND):
        return Wind()
    velocity = r.field(WIND.field("velocity"), raw, path)
    keys_raw = raw.get("keys", [])
    if not isinstance(keys_raw, list) or len(keys_raw) > MAX_KEYS:
        r.fail(f"{path}/keys", f"{describe(keys_raw)} is not allowed; give a list of at most {MAX_KEYS} "
                               f"{{{', '.join(map(json.dumps, WIND_KEY.names))}}} keys")
        return Wind()
    pairs = _read_keys(r, keys_raw, f"{path}/keys", WIND_KEY,
                       lambda key, where: r.field(WIND_KEY.field("velocity"), key, where))
    keys = [WindKey(t=t, velocity=v) for t, v in pairs]
    return Wind(velocity=velocity or (0.0, 0.0, 0.0), keys=tuple(keys))


def _read_animation(r, raw, document, path="/animation"):
    if raw is None:
        return None
    if not r.section_object(raw, path, ANIMATION):
        return None
    duration, loop = _read_fields(r, ANIMATION, raw, path, ("duration", "loop")).values()
    tracks_raw = raw.get("tracks", [])
    if not isinstance(tracks_raw, list):
        r.fail(f"{path}/tracks", f"{describe(tracks_raw)} is not allowed; give a list of tracks")
        return None
    tracks = []
    total_keys = 0
    for i, tr in enumerate(tracks_raw):
        where = f"{path}/tracks/{i}"
        if not r.section_object(tr, where, TRACK):
            continue
        target, interpolation = _read_fields(r, TRACK, tr, where, ("target", "interpolation")).values()
        current = _target_value(r, document, target, f"{where}/target") if target is not None else None
        keys_raw = tr.get("keys")
        if not isinstance(keys_raw, list) or not keys_raw:
            r.fail(f"{where}/keys", f"{describe(keys_raw)} is not allowed; give a non-empty list of "
                                    "{\"t\": seconds, \"value\": ...}")
            continue
        total_keys += len(keys_raw)
        if total_keys > MAX_KEYS:
            r.fail(f"{where}/keys", f"too many keys; at most {MAX_KEYS} in all tracks together")
            break
        pairs = _read_keys(r, keys_raw, f"{where}/keys", TRACK_KEY,
                           lambda key, kw, current=current: _track_value(r, key, kw, current))
        keys = [Key(t=t, value=v) for t, v in pairs]
        if target is not None and current is not None and len(keys) == len(keys_raw):
            track = Track(target=target, keys=tuple(keys), interpolation=interpolation or "linear")
            j = opposite_key(track)
            if j is not None:       # (design.at refused the times between them; validate said valid)
                a, b = keys[j - 1].t, keys[j].t
                r.fail(f"{where}/keys/{j}/value", f"points opposite to the key before it (at {a:g} s), so from "
                       f"{a:g} to {b:g} s the direction passes through zero; turn one a little, or give the "
                       "track \"interpolation\": \"step\"")
                continue
            tracks.append(track)
    if duration is None or loop is None:
        return None
    return Animation(duration=duration, loop=loop, tracks=tuple(tracks))


def _track_value(r, key, where, current):
    """A key's value, checked against the shape of the target's ``current`` value."""
    if "value" not in key:
        r.fail(f"{where}/value", "missing; give a value of the target's shape")
        return None
    return _same_shape(r, key["value"], current, f"{where}/value") if current is not None else None


def _target_value(r, document, target, where):
    """The numeric value a track targets, or None (with a problem) if it cannot be animated."""
    try:
        tokens = pointer_tokens(target)
        value = resolve(document, target)
    except (ValueError, KeyError, TypeError, IndexError):
        r.fail(where, f"{target!r} names nothing in this design; give a JSON Pointer such as /terms/0/weight")
        return None
    if not tokens or tokens[0] in ("format", "version", "wind", "animation"):
        r.fail(where, f"{target!r} cannot be animated; animate term fields or fog settings "
                      "(the wind moves by its own keys)")
        return None
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        arr = None
    if value is None or arr is None or isinstance(value, bool) or arr.dtype == object or (arr.ndim and arr.size == 0):
        r.fail(where, f"{target!r} holds {describe(value)}; only numbers and lists of numbers can be animated")
        return None
    return value


def _same_shape(r, value, current, where):
    try:
        arr = np.asarray(value, dtype=np.float64)
        ok = not isinstance(value, bool) and arr.shape == np.shape(current)
    except OverflowError:  # an integer beyond any float (10**400)
        r.fail(where, "the number is too large; give a finite number in the target's shape")
        return None
    except (TypeError, ValueError):
        ok = False
    if not ok:
        r.fail(where, f"{describe(value)} does not match the target's shape {list(np.shape(current)) or 'number'}")
        return None
    if not np.all(np.isfinite(arr)):
        r.fail(where, "NaN and infinities are not allowed; give finite numbers")
        return None
    leaf = _not_a_number(value)
    if leaf is not _MISSING:
        r.fail(where, f"{describe(leaf)} is not a number; give numbers in the target's shape "
                      f"{list(np.shape(current)) or 'number'}")
        return None
    return _freeze(arr.tolist())


def _not_a_number(value):
    """The first leaf of ``value`` that is not a number (numpy would take "1" and true for
    numbers), or _MISSING if it is a number or nested lists of numbers."""
    if isinstance(value, list):
        for v in value:
            leaf = _not_a_number(v)
            if leaf is not _MISSING:
                return leaf
        return _MISSING
    return _MISSING if isinstance(value, (int, float)) and not isinstance(value, bool) else value


def _freeze(value):
    return tuple(_freeze(v) for v in value) if isinstance(value, list) else float(value)


def from_dict(document, source: str = "<design>") -> FogDesign:
    """A validated :class:`FogDesign` from a parsed JSON document."""
    r = Reader(source)
    if not isinstance(document, dict):
        raise DesignError(f"{source}: /: {describe(document)} is not a fog design; {TOP.hint}")
    fmt = document.get("format")
    if fmt != FORMAT:
        if "format" not in document and "mesh" in document:
            raise DesignError(f"{source}: /format: missing; this is a scene (it names a mesh), not a fog design; "
                              "give it as the scene and a fog design file as the design")
        if "format" not in document:
            raise DesignError(f"{source}: /format: missing; this is not a fog design: the file must have "
                              f"\"format\": \"{FORMAT}\"")
        raise DesignError(f"{source}: /format: {describe(fmt)} is not "
                          f"a fog design; the file must have \"format\": \"{FORMAT}\"")
    version = document.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise DesignError(f"{source}: /version: {describe(version) if 'version' in document else 'missing'}; "
                          f"give the integer {VERSION}")
    if version > VERSION:
        raise DesignError(f"{source}: /version: the file comes from a newer fogdesign (format version {version}); "
                          f"this one reads version {VERSION}: update fogdesign")
    if version < 1:
        raise DesignError(f"{source}: /version: {version} is not a version; give {VERSION}")

    terms_raw = document.get("terms", _MISSING)
    terms: list[Term] = []
    if terms_raw is _MISSING:
        r.fail("/terms", "missing; give a list of terms (it may be empty)")
    elif not isinstance(terms_raw, list):
        r.fail("/terms", f"{describe(terms_raw)} is not allowed; give a list of terms")
    elif len(terms_raw) > MAX_TERMS:
        r.fail("/terms", f"{len(terms_raw)} terms; at most {MAX_TERMS} are allowed")
    else:
        for i, raw in enumerate(terms_raw):
            term = _read_term(r, raw, f"/terms/{i}")
            if term is not None:
                terms.append(term)

    values = {}
    for f in TOP.fields:
        if f.kind in ("number", "string", "vec3"):
            values[f.name] = r.field(f, document, "")
    values["inscattering"] = _read_inscattering(r, document.get("inscattering"))
    values["wind"] = _read_wind(r, document.get("wind", {}))
    extra = _kept(r, document, TOP_FIELD_NAMES, "")
    if r.problems:
        raise DesignError(r.problems)
    design = FogDesign(terms=tuple(terms), extra=extra, **values)
    if document.get("animation") is None:
        return design
    # Tracks name values of the design as written out whole (defaults included),
    # so /terms/1/phase or /start_distance can be animated even where the file omits them.
    complete = to_dict(design, complete=True)
    animation = _read_animation(r, document["animation"], complete)
    if r.problems:
        raise DesignError(r.problems)
    _check_keyed_designs(animation, complete, source)
    return replace(design, animation=animation)


def _check_keyed_designs(animation: Animation, complete: dict, source: str) -> None:
    """Every key value must make a valid design (e.g. no key sets wavelength to 0)."""
    problems = []
    for i, track in enumerate(animation.tracks):
        for j, key in enumerate(track.keys):
            trial = json.loads(json.dumps(complete))
            assign(trial, track.target, np.asarray(key.value).tolist())
            try:
                from_dict(trial, source)
            except DesignError as error:
                inner = error.problems[0].split(": ", 2)[-1]
                problems.append(f"{source}: /animation/tracks/{i}/keys/{j}/value: gives {track.target} "
                                f"a value the design refuses: {inner}")
    if problems:
        raise DesignError(problems)


def loads(text: str | bytes, source: str = "<string>") -> FogDesign:
    """Parse a design from JSON text; ``source`` names it in error messages."""
    return from_dict(_parsed(text, source), source)


class _NotJSONText(DesignError):
    """The text is binary data or not JSON at all (:func:`load` then looks at the file's name)."""


def _parsed(text: str | bytes, source: str):
    """The JSON value of ``text`` (UTF-8 bytes or str), or DesignError naming ``source``: too large, or
    :func:`json_strict.parse`'s line (binary data or not JSON: :class:`_NotJSONText`)."""
    if len(text) > MAX_FILE_BYTES:
        what = f"the file is {len(text)} bytes" if isinstance(text, bytes) else f"the text has {len(text)} characters"
        raise DesignError(f"{source}: /: {what}; at most {MAX_FILE_BYTES} are read")
    try:
        return json_strict.parse(text, source, "design")
    except json_strict.Unreadable as error:
        raise (_NotJSONText if error.not_json else DesignError)(str(error)) from None


def terms_dumps(terms) -> str:
    """The JSON text of ``terms`` as a design file writes them: one term an object, several a list (what
    the editor's Copy puts on the clipboard; :func:`terms_loads` reads it back)."""
    objects = [_term_dict(term, complete=False) for term in terms]
    return format_json(objects[0] if len(objects) == 1 else objects)


class TermsText(NamedTuple):
    """What :func:`terms_loads` read: the terms, and the design they came in (None for a term or a
    list of them; its tracks and top-level fields are not taken, but a paste can say how many stay)."""
    terms: list[Term]
    design: FogDesign | None


def terms_loads(text: str | bytes, source: str = "<terms>") -> TermsText:
    """The terms in JSON text: a term object, a list of them, or a whole design (its terms), each
    checked as a design file's term is; the text is parsed once. DesignError names ``source`` and the
    place (``/weight`` in a lone term, ``/2/weight`` in a list)."""
    document = _parsed(text, source)
    if isinstance(document, dict) and "format" in document:
        design = from_dict(document, source)
        if not design.terms:
            raise DesignError(f"{source}: /terms: a design with no terms holds no fog term to paste; "
                              "copy a design that has some")
        return TermsText(list(design.terms), design)
    r = Reader(source)
    if isinstance(document, dict):
        raws = [(document, "")]
    elif isinstance(document, list) and document:
        if len(document) > MAX_TERMS:
            raise DesignError(f"{source}: /: {len(document)} terms; at most {MAX_TERMS} are allowed")
        raws = [(raw, f"/{i}") for i, raw in enumerate(document)]
    else:
        what = "an empty list" if document == [] else describe(document)
        raise DesignError(f"{source}: /: {what} holds no fog term; give a term object (with a \"type\"), "
                          "a list of them or a fog design")
    terms = [_read_term(r, raw, path) for raw, path in raws]
    if r.problems:
        raise DesignError(r.problems)
    return TermsText(terms, None)


MESH_SUFFIXES = (".glb", ".gltf", ".obj", ".ply", ".stl", ".off", ".dae", ".3mf", ".fbx", ".blend")
"""Names of mesh files: one given where a design is wanted is told to go to --scene."""


def load(path) -> FogDesign:
    """Read and validate the design file at ``path``."""
    path = Path(path)
    try:
        return _load(path)
    except _NotJSONText:
        if path.suffix.lower() not in MESH_SUFFIXES:
            raise
        raise DesignError(f"{path}: is a mesh ({path.suffix.lower()}), not a fog design; give meshes as --scene, "
                          f"with a design made for them: fogdesign new --preset ground-fog --scene {path} "
                          "--out fog.json") from None


def _load(path: Path) -> FogDesign:
    try:
        with path.open("rb") as file:
            data = file.read(MAX_FILE_BYTES + 1)    # no more: a device (/dev/zero) or a pipe has no size to stat
    except FileNotFoundError:
        raise DesignError(f"{path}: no such file; check the path") from None
    except IsADirectoryError:
        raise DesignError(f"{path}: is a folder; give a .json design file") from None
    except OSError as error:
        raise DesignError(cannot_read(path, error)) from None
    if len(data) > MAX_FILE_BYTES:
        raise DesignError(f"{path}: /: the file is larger than {MAX_FILE_BYTES} bytes; at most {MAX_FILE_BYTES} are read")
    return loads(data, str(path))


# --- writing -----------------------------------------------------------------
#
# The canonical form writes every field in the order of its description, except that a
# field with ``omit_default`` is left out while it holds its default. ``complete`` (the
# document animation targets point into) spells those out too where the default is a
# number or a flag, so that /terms/0/wind or /start_distance can be animated.

def _written(f, value, complete: bool) -> bool:
    if not f.omit_default or value != f.default:
        return True
    return complete and isinstance(f.default, (bool, int, float))


def _value(f, value, complete: bool):
    """The JSON form of one field's value."""
    if f.kind == "const":
        return f.choices[0]
    if f.kind == "object":
        return None if value is None else _section_dict(f.part, value, complete)
    if f.kind == "list":
        return [_section_dict(f.part, item, complete) for item in value]
    if f.kind == "per_axis" and not complete and len(set(value)) == 1:
        return value[0]  # one number for every axis, as people write it
    return _thaw(value)


def _section_dict(section: Section, obj, complete: bool) -> dict:
    out = {}
    for f in section.fields:
        value = getattr(obj, f.name)
        if _written(f, value, complete):
            out[f.name] = _value(f, value, complete)
    return out


_TERM_HEAD = ("name",)
"""Common fields written right after ``type``, where a reader of the file looks for them."""


def _term_dict(term: Term, complete: bool) -> dict:
    out: dict = {"type": term.type}
    fields = COMMON_FIELDS + term.family.fields
    for f in sorted(fields, key=lambda f: f.name not in _TERM_HEAD):
        value = getattr(term, f.name)
        if _written(f, value, complete):
            out[f.name] = _value(f, value, complete)
    out.update({k: v for k, v in term.extra})
    return out


def _thaw(value):
    return [_thaw(v) for v in value] if isinstance(value, tuple) else value


def to_dict(design: FogDesign, complete: bool = False) -> dict:
    """The design as a JSON-ready document: the canonical form :func:`dumps` writes,
    or with ``complete`` every number and flag spelt out, defaults included (what
    animation targets point into). Unknown top-level fields are kept, before the terms."""
    out: dict = {}
    for f in TOP.fields:
        if f.kind == "terms":
            out.update({k: v for k, v in design.extra})
            out[f.name] = [_term_dict(t, complete) for t in design.terms]
            continue
        value = getattr(design, f.name, None)
        if f.kind == "object" and not f.nullable and value == type(value)():
            value = f.default  # all defaults (a calm wind): the file's {}
        if _written(f, value, complete):
            out[f.name] = _value(f, value, complete)
    return out


def dumps(design: FogDesign) -> str:
    """The design as JSON text: 2-space indent, lists of numbers on one line."""
    return format_json(to_dict(design))


def format_json(document) -> str:
    """Any JSON document as fogdesign writes files: 2-space indent, lists of numbers
    on one line (as people write vectors), a final newline."""
    return _format(document, "") + "\n"


def _format(value, indent: str) -> str:
    inner = indent + "  "
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f"{inner}{json.dumps(k)}: {_format(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(value, list):
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            return "[" + ", ".join(json.dumps(v, allow_nan=False) for v in value) + "]"
        return "[\n" + ",\n".join(inner + _format(v, inner) for v in value) + "\n" + indent + "]"
    return json.dumps(value, allow_nan=False)


def save(design: FogDesign, path) -> None:
    """Write ``design`` to ``path`` atomically: a temp file beside it, fsync, rename.

    On any failure the previous file is left as it was and the temp file removed. A design
    the loader would refuse raises :class:`DesignError` (naming ``path`` and the bad value)
    before anything is written.
    """
    path = Path(path)
    text = dumps(design)
    # The loader is the one judge of a valid design: never write a file it would refuse
    # (a design built in code can hold, say, a zero wavelength the loader does not allow).
    loads(text, str(path))
    write_whole(path, lambda stream: stream.write(text.encode("utf-8")), durable=True)


def schema() -> dict:
    """The JSON Schema (draft 2020-12) of format version 1, shipped with the package."""
    return json.loads((Path(__file__).parent / "schema" / "fog-design-v1.schema.json").read_text("utf-8"))
