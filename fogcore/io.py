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
see the ``MAX_*`` constants below.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from .animation import INTERPOLATIONS, Animation, Key, Track, assign, pointer_tokens, resolve
from .design import DEFAULT_FOG_COLOR, FogDesign, Inscattering
from .errors import DesignError
from .terms import TERM_TYPES, Polynomial, Term
from .wind import Wind, WindKey

FORMAT = "fogdesign"
VERSION = 1

MAX_FILE_BYTES = 16 * 1024 * 1024
"""Largest design file read, in bytes."""
MAX_TERMS = 256
"""Most terms in one design."""
MAX_DEGREE = 16
"""Highest polynomial degree per axis (17 control values)."""
MAX_KEYS = 10_000
"""Most keys in the wind and in all animation tracks together."""
MAX_NAME = 1000
"""Longest name, in characters."""

TILINGS = ("periodic", "none")
COMMON_FIELDS = ("type", "weight", "enabled", "wind", "name")
TOP_FIELDS = (
    "format", "version", "name", "fog_color", "max_distance", "sky_distance", "start_distance",
    "max_opacity", "inscattering", "wind", "animation", "terms",
)

_MISSING = object()


class _Reader:
    """Walks a parsed JSON document, collecting problems instead of stopping at the first."""

    def __init__(self, source: str):
        self.source = source
        self.problems: list[str] = []

    def fail(self, path: str, what: str) -> None:
        self.problems.append(f"{self.source}: {path or '/'}: {what}")

    # --- scalars -------------------------------------------------------------

    def number(self, obj: dict, key: str, path: str, default=_MISSING, *, low=None, low_open=False,
               high=None, nullable=False):
        """A finite float from ``obj[key]`` within [low, high] (low exclusive if low_open)."""
        where = f"{path}/{key}"
        if key not in obj:
            if default is _MISSING:
                self.fail(where, "missing; a number is required")
                return None
            return default
        value = obj[key]
        if value is None and nullable:
            return None
        return self._finite(value, where, low, low_open, high, "null or a number" if nullable else "a number")

    def _finite(self, value, where, low=None, low_open=False, high=None, expected="a number"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"{_describe(value)} is not allowed; give {expected}")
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

    def boolean(self, obj, key, path, default):
        value = obj.get(key, default)
        if not isinstance(value, bool):
            self.fail(f"{path}/{key}", f"{_describe(value)} is not allowed; give true or false")
            return None
        return value

    def string(self, obj, key, path, default=_MISSING, choices=None, nullable=False):
        where = f"{path}/{key}"
        if key not in obj:
            if default is _MISSING:
                self.fail(where, "missing; a string is required" + (f" ({_choices(choices)})" if choices else ""))
                return None
            return default
        value = obj[key]
        if value is None and nullable:
            return None
        if not isinstance(value, str):
            self.fail(where, f"{_describe(value)} is not allowed; give a string")
            return None
        if len(value) > MAX_NAME:
            self.fail(where, f"the string has {len(value)} characters; at most {MAX_NAME} are allowed")
            return None
        if choices and value not in choices:
            self.fail(where, f"{value!r} is not allowed; use {_choices(choices)}")
            return None
        return value

    # --- vectors -------------------------------------------------------------

    def vector(self, value, where, size=3, *, low=None, high=None, what="numbers"):
        if not isinstance(value, list) or len(value) != size:
            self.fail(where, f"{_describe(value)} is not allowed; give a list of {size} {what}")
            return None
        items = [self._finite(v, f"{where}/{i}", low, False, high) for i, v in enumerate(value)]
        return None if any(v is None for v in items) else tuple(items)

    def vec3(self, obj, key, path, default=_MISSING, **bounds):
        if key not in obj:
            if default is _MISSING:
                self.fail(f"{path}/{key}", "missing; a list of 3 numbers [x, y, z] is required")
                return None
            return default
        return self.vector(obj[key], f"{path}/{key}", **bounds)

    def direction(self, value, where):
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

    def check_fields(self, obj: dict, path: str, known) -> None:
        """Refuse fields this version cannot keep (in places that have no ``extra``)."""
        for key in obj:
            if key not in known:
                self.fail(f"{path}/{_escape(key)}", f"unknown field; allowed here: {', '.join(known)}")


def _escape(token: str) -> str:
    return str(token).replace("~", "~0").replace("/", "~1")


def _choices(choices) -> str:
    return " or ".join(repr(c) for c in choices)


def _describe(value) -> str:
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


# --- terms ------------------------------------------------------------------

def _read_term(r: _Reader, raw, path: str) -> Term | None:
    if not isinstance(raw, dict):
        r.fail(path, f"{_describe(raw)} is not allowed; a term is an object with a \"type\"")
        return None
    kind = r.string(raw, "type", path, choices=tuple(TERM_TYPES))
    if kind is None:
        return None
    cls = TERM_TYPES[kind]
    before = len(r.problems)
    values = {
        "weight": r.number(raw, "weight", path),
        "enabled": r.boolean(raw, "enabled", path, True),
        "wind": r.number(raw, "wind", path, 1.0, low=0.0),
        "name": r.string(raw, "name", path, None, nullable=True),
    }
    values.update(_TERM_READERS[kind](r, raw, path))
    known = {"type", *cls.field_names()}
    extra = tuple((k, v) for k, v in raw.items() if k not in known)
    if len(r.problems) > before:
        return None
    return cls(**values, extra=extra)


def _read_cosine(r, raw, path):
    return {
        "direction": r.direction(raw["direction"], f"{path}/direction") if "direction" in raw
        else r.vec3(raw, "direction", path),
        "wavelength": r.number(raw, "wavelength", path, low=0.0, low_open=True),
        "phase": r.number(raw, "phase", path, 0.0),
    }


def _read_potential(r, raw, path):
    return {
        "c": r.number(raw, "c", path, low=0.0, low_open=True),
        "d": r.number(raw, "d", path, low=0.0),
    }


def _read_point(r, raw, path):
    return {"center": r.vec3(raw, "center", path), **_read_potential(r, raw, path)}


def _read_line(r, raw, path):
    direction = (r.direction(raw["direction"], f"{path}/direction") if "direction" in raw
                 else r.vec3(raw, "direction", path))
    return {
        "point": r.vec3(raw, "point", path),
        "direction": direction,
        "length": r.number(raw, "length", path, None, low=0.0, low_open=True, nullable=True),
        **_read_potential(r, raw, path),
    }


def _read_sphere(r, raw, path):
    return {
        "center": r.vec3(raw, "center", path),
        "radius": r.number(raw, "radius", path, low=0.0, low_open=True),
        **_read_potential(r, raw, path),
    }


def _read_height(r, raw, path):
    return {"base": r.number(raw, "base", path), "falloff": r.number(raw, "falloff", path, low=0.0)}


def _read_gaussian(r, raw, path):
    return {"center": r.vec3(raw, "center", path), "sigma": r.number(raw, "sigma", path, low=0.0, low_open=True)}


def _read_polynomial(r, raw, path):
    out = {"tiling": r.string(raw, "tiling", path, "periodic", choices=TILINGS)}
    axes_raw = raw.get("axes", _MISSING)
    if axes_raw is _MISSING:
        r.fail(f"{path}/axes", "missing; give a list of 1 to 3 directions, e.g. [[1, 0, 0]]")
        return out
    if not isinstance(axes_raw, list) or not 1 <= len(axes_raw) <= 3:
        r.fail(f"{path}/axes", f"{_describe(axes_raw)} is not allowed; give a list of 1 to 3 directions")
        return out
    axes = tuple(r.direction(a, f"{path}/axes/{i}") for i, a in enumerate(axes_raw))
    k = len(axes)
    out["axes"] = axes
    out["half_width"] = _per_axis(r, raw, "half_width", path, k, None, low_open=True)
    out["offset"] = _per_axis(r, raw, "offset", path, k, 0.0, low_open=False)
    out["control"] = _read_control(r, raw, path, k)
    return out


def _per_axis(r, raw, key, path, k, default, low_open):
    """One number for all axes or a list of one per axis (half_width > 0)."""
    where = f"{path}/{key}"
    if key not in raw:
        if default is None:
            r.fail(where, f"missing; give a number > 0 or a list of {k}")
            return None
        return (default,) * k
    value = raw[key]
    low = 0.0 if key == "half_width" else None
    if isinstance(value, list):
        if len(value) != k:
            r.fail(where, f"{_describe(value)} is not allowed; give one number per axis ({k})")
            return None
        items = [r._finite(v, f"{where}/{i}", low, low_open) for i, v in enumerate(value)]
        return None if any(v is None for v in items) else tuple(items)
    single = r._finite(value, where, low, low_open, expected=f"a number or a list of {k}")
    return None if single is None else (single,) * k


def _read_control(r, raw, path, k):
    where = f"{path}/control"
    if "control" not in raw:
        r.fail(where, f"missing; give Bernstein control values nested {k} level(s) deep")
        return None

    def walk(node, depth, here):
        if depth == k:
            return r._finite(node, here)
        if not isinstance(node, list) or not 1 <= len(node) <= MAX_DEGREE + 1:
            r.fail(here, f"{_describe(node)} is not allowed; give a list of 1 to {MAX_DEGREE + 1} "
                         f"values (degree at most {MAX_DEGREE}) nested {k} level(s) deep")
            return None
        items = [walk(child, depth + 1, f"{here}/{i}") for i, child in enumerate(node)]
        return None if any(v is None for v in items) else tuple(items)

    control = walk(raw["control"], 0, where)
    if control is None:
        return None
    try:
        arr = np.asarray(control, dtype=np.float64)
    except ValueError:
        arr = None
    if arr is None or arr.ndim != k:
        r.fail(where, "the grid is ragged; every row along an axis must have the same number of values")
        return None
    return control


_TERM_READERS = {
    "constant": lambda r, raw, path: {},
    "cosine": _read_cosine,
    "polynomial": _read_polynomial,
    "point": _read_point,
    "line": _read_line,
    "sphere": _read_sphere,
    "height": _read_height,
    "gaussian": _read_gaussian,
}


# --- the rest of the design --------------------------------------------------

def _read_inscattering(r, raw, path="/inscattering"):
    if raw is None:
        return None
    if not isinstance(raw, dict):
        r.fail(path, f"{_describe(raw)} is not allowed; give null or {{\"color\", \"strength\", \"exponent\"}}")
        return None
    r.check_fields(raw, path, ("color", "strength", "exponent"))
    default = Inscattering()
    color = r.vec3(raw, "color", path, default.color, low=0.0)
    strength = r.number(raw, "strength", path, default.strength, low=0.0)
    exponent = r.number(raw, "exponent", path, default.exponent, low=0.0, low_open=True)
    if None in (color, strength, exponent):
        return None
    return Inscattering(color=color, strength=strength, exponent=exponent)


def _read_keys(r, keys_raw, path, value_name, read_value):
    """``(t, value)`` pairs of a key list ``[{"t": seconds, value_name: ...}]``, strictly increasing in t.

    Keys with a problem are reported and left out.
    """
    pairs = []
    for i, key in enumerate(keys_raw):
        where = f"{path}/{i}"
        if not isinstance(key, dict):
            r.fail(where, f"{_describe(key)} is not allowed; give {{\"t\": seconds, \"{value_name}\": ...}}")
            continue
        r.check_fields(key, where, ("t", value_name))
        t = r.number(key, "t", where)
        value = read_value(key, where)
        if t is not None and pairs and t <= pairs[-1][0]:
            r.fail(f"{where}/t", f"{t:g} is not after the previous key ({pairs[-1][0]:g}); "
                                 "keys must be in increasing time")
            continue
        if t is not None and value is not None:
            pairs.append((t, value))
    return pairs


def _read_wind(r, raw, path="/wind"):
    if not isinstance(raw, dict):
        r.fail(path, f"{_describe(raw)} is not allowed; give {{\"velocity\": [x, y, z]}}")
        return Wind()
    r.check_fields(raw, path, ("velocity", "keys"))
    velocity = r.vec3(raw, "velocity", path, (0.0, 0.0, 0.0))
    keys_raw = raw.get("keys", [])
    if not isinstance(keys_raw, list) or len(keys_raw) > MAX_KEYS:
        r.fail(f"{path}/keys", f"{_describe(keys_raw)} is not allowed; give a list of at most {MAX_KEYS} "
                               "{\"t\", \"velocity\"} keys")
        return Wind()
    pairs = _read_keys(r, keys_raw, f"{path}/keys", "velocity",
                       lambda key, where: r.vec3(key, "velocity", where))
    keys = [WindKey(t=t, velocity=v) for t, v in pairs]
    return Wind(velocity=velocity or (0.0, 0.0, 0.0), keys=tuple(keys))


def _read_animation(r, raw, document, path="/animation"):
    if raw is None:
        return None
    if not isinstance(raw, dict):
        r.fail(path, f"{_describe(raw)} is not allowed; give {{\"duration\", \"loop\", \"tracks\"}}")
        return None
    r.check_fields(raw, path, ("duration", "loop", "tracks"))
    duration = r.number(raw, "duration", path, low=0.0, low_open=True)
    loop = r.boolean(raw, "loop", path, False)
    tracks_raw = raw.get("tracks", [])
    if not isinstance(tracks_raw, list):
        r.fail(f"{path}/tracks", f"{_describe(tracks_raw)} is not allowed; give a list of tracks")
        return None
    tracks = []
    total_keys = 0
    for i, tr in enumerate(tracks_raw):
        where = f"{path}/tracks/{i}"
        if not isinstance(tr, dict):
            r.fail(where, f"{_describe(tr)} is not allowed; a track is {{\"target\", \"interpolation\", \"keys\"}}")
            continue
        r.check_fields(tr, where, ("target", "interpolation", "keys"))
        target = r.string(tr, "target", where)
        interpolation = r.string(tr, "interpolation", where, "linear", choices=INTERPOLATIONS)
        current = _target_value(r, document, target, f"{where}/target") if target is not None else None
        keys_raw = tr.get("keys")
        if not isinstance(keys_raw, list) or not keys_raw:
            r.fail(f"{where}/keys", f"{_describe(keys_raw)} is not allowed; give a non-empty list of "
                                    "{\"t\": seconds, \"value\": ...}")
            continue
        total_keys += len(keys_raw)
        if total_keys > MAX_KEYS:
            r.fail(f"{where}/keys", f"too many keys; at most {MAX_KEYS} in all tracks together")
            break
        pairs = _read_keys(r, keys_raw, f"{where}/keys", "value",
                           lambda key, kw, current=current: _track_value(r, key, kw, current))
        keys = [Key(t=t, value=v) for t, v in pairs]
        if target is not None and current is not None and len(keys) == len(keys_raw):
            tracks.append(Track(target=target, keys=tuple(keys), interpolation=interpolation or "linear"))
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
    if arr is None or isinstance(value, bool) or arr.dtype == object or (arr.ndim and arr.size == 0):
        r.fail(where, f"{target!r} holds {_describe(value)}; only numbers and lists of numbers can be animated")
        return None
    return value


def _same_shape(r, value, current, where):
    try:
        arr = np.asarray(value, dtype=np.float64)
        ok = not isinstance(value, bool) and arr.shape == np.shape(current)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        r.fail(where, f"{_describe(value)} does not match the target's shape {list(np.shape(current)) or 'number'}")
        return None
    if not np.all(np.isfinite(arr)):
        r.fail(where, "NaN and infinities are not allowed; give finite numbers")
        return None
    return _freeze(arr.tolist())


def _freeze(value):
    return tuple(_freeze(v) for v in value) if isinstance(value, list) else float(value)


def from_dict(document, source: str = "<design>") -> FogDesign:
    """A validated :class:`FogDesign` from a parsed JSON document."""
    r = _Reader(source)
    if not isinstance(document, dict):
        raise DesignError(f"{source}: /: {_describe(document)} is not a fog design; the file must hold a JSON object")
    fmt = document.get("format")
    if fmt != FORMAT:
        if "format" not in document and "mesh" in document:
            raise DesignError(f"{source}: /format: missing; this is a scene (it names a mesh), not a fog design; "
                              "give it as the scene and a fog design file as the design")
        if "format" not in document:
            raise DesignError(f"{source}: /format: missing; this is not a fog design: the file must have "
                              f"\"format\": \"{FORMAT}\"")
        raise DesignError(f"{source}: /format: {_describe(fmt)} is not "
                          f"a fog design; the file must have \"format\": \"{FORMAT}\"")
    version = document.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise DesignError(f"{source}: /version: {_describe(version) if 'version' in document else 'missing'}; "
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
        r.fail("/terms", f"{_describe(terms_raw)} is not allowed; give a list of terms")
    elif len(terms_raw) > MAX_TERMS:
        r.fail("/terms", f"{len(terms_raw)} terms; at most {MAX_TERMS} are allowed")
    else:
        for i, raw in enumerate(terms_raw):
            term = _read_term(r, raw, f"/terms/{i}")
            if term is not None:
                terms.append(term)

    default = FogDesign()
    values = dict(
        name=r.string(document, "name", "", ""),
        fog_color=r.vec3(document, "fog_color", "", DEFAULT_FOG_COLOR, low=0.0, high=1.0,
                         what="numbers in [0, 1]"),
        max_distance=r.number(document, "max_distance", "", default.max_distance, low=0.0, low_open=True),
        sky_distance=r.number(document, "sky_distance", "", None, low=0.0, low_open=True, nullable=True),
        start_distance=r.number(document, "start_distance", "", 0.0, low=0.0),
        max_opacity=r.number(document, "max_opacity", "", 1.0, low=0.0, high=1.0),
        inscattering=_read_inscattering(r, document.get("inscattering")),
        wind=_read_wind(r, document.get("wind", {})),
    )
    if r.problems:
        raise DesignError(r.problems)
    extra = tuple((k, v) for k, v in document.items() if k not in TOP_FIELDS)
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
    if isinstance(text, bytes):
        if len(text) > MAX_FILE_BYTES:
            raise DesignError(f"{source}: /: the file is {len(text)} bytes; at most {MAX_FILE_BYTES} are read")
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as error:
            raise DesignError(f"{source}: /: not a fog design: binary data, not UTF-8 text ({error.reason} at "
                              f"byte {error.start}); a design is a UTF-8 JSON file") from None
    if len(text) > MAX_FILE_BYTES:
        raise DesignError(f"{source}: /: the text has {len(text)} characters; at most {MAX_FILE_BYTES} are read")
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        raise DesignError(f"{source}: line {error.lineno} column {error.colno}: not JSON ({error.msg}); "
                          "a design is a JSON object") from None
    except RecursionError:
        raise DesignError(f"{source}: /: the JSON is nested too deeply; a design is a flat JSON object") from None
    return from_dict(document, source)


def load(path) -> FogDesign:
    """Read and validate the design file at ``path``."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise DesignError(f"{path}: /: the file is {size} bytes; at most {MAX_FILE_BYTES} are read")
        data = path.read_bytes()
    except DesignError:
        raise
    except FileNotFoundError:
        raise DesignError(f"{path}: no such file; check the path") from None
    except IsADirectoryError:
        raise DesignError(f"{path}: is a folder; give a .json design file") from None
    except OSError as error:
        raise DesignError(f"{path}: cannot be read ({error.strerror}); check the path and permissions") from None
    return loads(data, str(path))


# --- writing -----------------------------------------------------------------

def _term_dict(term: Term, complete: bool) -> dict:
    out: dict = {"type": term.type}
    if term.name is not None:
        out["name"] = term.name
    out["weight"] = term.weight
    if complete or not term.enabled:
        out["enabled"] = term.enabled
    if complete or term.wind != 1.0:
        out["wind"] = term.wind
    for name in term.field_names():
        if name in COMMON_FIELDS:
            continue
        value = getattr(term, name)
        if name == "length" and value is None:
            continue
        if not complete and isinstance(term, Polynomial) and name in ("half_width", "offset") and len(set(value)) == 1:
            value = value[0]
        out[name] = _thaw(value)
    out.update({k: v for k, v in term.extra})
    return out


def _thaw(value):
    return [_thaw(v) for v in value] if isinstance(value, tuple) else value


def to_dict(design: FogDesign, complete: bool = False) -> dict:
    """The design as a JSON-ready document: the canonical form :func:`dumps` writes,
    or with ``complete`` every field spelt out, defaults included (what animation
    targets point into)."""
    out: dict = {"format": FORMAT, "version": VERSION}
    if design.name:
        out["name"] = design.name
    out["fog_color"] = list(design.fog_color)
    out["max_distance"] = design.max_distance
    out["sky_distance"] = design.sky_distance
    if complete or design.start_distance:
        out["start_distance"] = design.start_distance
    if complete or design.max_opacity != 1.0:
        out["max_opacity"] = design.max_opacity
    if design.inscattering is not None:
        ins = design.inscattering
        out["inscattering"] = {"color": list(ins.color), "strength": ins.strength, "exponent": ins.exponent}
    wind = design.wind
    if wind.keys or any(wind.velocity):
        out["wind"] = {"velocity": list(wind.velocity)}
        if wind.keys:
            out["wind"]["keys"] = [{"t": k.t, "velocity": list(k.velocity)} for k in wind.keys]
    if design.animation is not None:
        anim = design.animation
        out["animation"] = {
            "duration": anim.duration,
            "loop": anim.loop,
            "tracks": [
                {"target": tr.target, "interpolation": tr.interpolation,
                 "keys": [{"t": k.t, "value": _thaw(k.value)} for k in tr.keys]}
                for tr in anim.tracks
            ],
        }
    out.update({k: v for k, v in design.extra})
    out["terms"] = [_term_dict(t, complete) for t in design.terms]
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
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        if path.exists():
            os.chmod(tmp, path.stat().st_mode & 0o777)
        else:
            os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def schema() -> dict:
    """The JSON Schema (draft 2020-12) of format version 1, shipped with the package."""
    return json.loads((Path(__file__).parent / "schema" / "fog-design-v1.schema.json").read_text("utf-8"))
