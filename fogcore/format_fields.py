"""The format's rules, once: its limits and every design-level field, as :class:`Field` descriptions.

A term's fields are described by its family (:mod:`fogcore.families`); what a
design holds around them is described here, in the same :class:`Field` form:
the top level (:data:`TOP`), ``inscattering``, ``wind`` and its keys,
``animation``, its tracks and their keys. The loader (:mod:`fogcore.io`), the
writer, the JSON Schema (:mod:`fogcore.schema`), the validator's hints and the
format's documentation all read these. Units as in :mod:`fogcore.families.base`.
"""
from __future__ import annotations

from dataclasses import dataclass

from .animation import INTERPOLATIONS
from .families.base import MAX_LENGTH, Field
from .families.polynomial import MAX_DEGREE

FORMAT = "fogdesign"
VERSION = 1

MAX_FILE_BYTES = 16 * 1024 * 1024
"""Largest design file read, in bytes."""
MAX_TERMS = 256
"""Most terms in one design."""
MAX_KEYS = 10_000
"""Most keys in the wind and in all animation tracks together."""
MAX_NAME = 1000
"""Longest string (a name, a target), in characters."""

#: The bounds of the design's own numbers (a term's are its family's, fogcore.families.base). Without
#: them a finite but huge value (1e308) made the float32 uniforms inf and the wind's displacement
#: overflow. Within them the wind moves a term at most MAX_SPEED * MAX_TIME = MAX_LENGTH from where it
#: stands at t = 0, and every distance is a length a term may hold.
MAX_TIME = 1e5
"""Largest |time| of a wind or track key and longest animation, in seconds (about 28 hours: a day's fog)."""
MAX_SPEED = 1e4
"""Largest |component| of a wind velocity, in scene units per second (10 km/s in metres, 10 m/s in mm)."""
MAX_GLOW = 1e3
"""Largest in-scattering colour component and strength (no unit)."""
MAX_EXPONENT = 1e4
"""Largest in-scattering exponent (no unit; the editor's box's range)."""
__all__ = ["FORMAT", "VERSION", "MAX_FILE_BYTES", "MAX_TERMS", "MAX_DEGREE", "MAX_KEYS", "MAX_NAME", "MAX_TIME",
           "MAX_SPEED", "MAX_GLOW", "MAX_EXPONENT", "Section",
           "TOP", "INSCATTERING", "WIND", "WIND_KEY", "ANIMATION", "TRACK", "TRACK_KEY", "TOP_FIELD_NAMES"]
# MAX_DEGREE (highest polynomial degree per axis) is the polynomial family's own rule, kept in its module.


@dataclass(frozen=True)
class Section:
    """An object of the file: its fields in file order.

    ``hint`` says what the object looks like, for the message when something else
    stands in its place; ``keep_unknown``: fields this version does not know are
    kept (the top level, terms) rather than refused.
    """

    name: str
    fields: tuple[Field, ...]
    hint: str
    keep_unknown: bool = False

    def field(self, name: str) -> Field:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(f"{self.name} has no field {name!r}")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)


INSCATTERING = Section("inscattering", (
    Field("color", "vec3", "linear RGB of the glow towards the sun", default=(1.0, 0.9, 0.7), low=0.0,
          high=MAX_GLOW),
    Field("strength", "number", "how bright the glow is, added to the fog colour", default=0.5, low=0.0,
          high=MAX_GLOW),
    Field("exponent", "number", "how tight the glow is around the sun", default=8.0, low=0.0, low_open=True,
          high=MAX_EXPONENT),
), 'give null or {"color", "strength", "exponent"}')

WIND_KEY = Section("wind key", (
    Field("t", "number", "the time of the key", "s", low=-MAX_TIME, high=MAX_TIME),
    Field("velocity", "vec3", "the wind's velocity at that time", "m/s", low=-MAX_SPEED, high=MAX_SPEED),
), 'give {"t": seconds, "velocity": ...}')

WIND = Section("wind", (
    Field("velocity", "vec3", "the constant velocity (kept only as written when there are keys)", "m/s",
          default=(0.0, 0.0, 0.0), low=-MAX_SPEED, high=MAX_SPEED),
    Field("keys", "list", "velocities in strictly increasing time, linear between them", default=(),
          omit_default=True, part=WIND_KEY, max_items=MAX_KEYS),
), 'give {"velocity": [x, y, z]}')

TRACK_KEY = Section("track key", (
    Field("t", "number", "the time of the key", "s", low=-MAX_TIME, high=MAX_TIME),
    Field("value", "value", "the target's value at that time, of the target's shape, within the target's "
          "bounds"),
), 'give {"t": seconds, "value": ...}')

TRACK = Section("track", (
    Field("target", "string", "a JSON Pointer to a number or list of numbers of the design, e.g. /terms/0/weight"),
    Field("interpolation", "string", "how values go from one key to the next", default="linear",
          choices=INTERPOLATIONS),
    Field("keys", "list", "the keyed values, in strictly increasing time", part=TRACK_KEY, min_items=1),
), 'a track is {"target", "interpolation", "keys"}')

ANIMATION = Section("animation", (
    Field("duration", "number", "the length of the animation", "s", low=0.0, low_open=True,
          high=MAX_TIME),
    Field("loop", "bool", "tracks read t modulo duration", default=False),
    Field("tracks", "list", "the animated values", default=(), part=TRACK),
), 'give {"duration", "loop", "tracks"}')

TOP = Section("design", (
    Field("format", "const", "anything else is refused as \"not a fog design\"", choices=(FORMAT,)),
    Field("version", "const", "the format version, an integer; a larger one is refused as coming from a newer "
          "fogdesign",
          choices=(VERSION,)),
    Field("name", "string", "a label", default="", omit_default=True),
    Field("fog_color", "vec3", "linear RGB of the veil, C_fog", default=(0.75, 0.77, 0.8), low=0.0, high=1.0),
    Field("max_distance", "number", "a point farther than this from the eye is fully fogged (f = 0)", "m",
          default=1000.0, low=0.0, low_open=True, high=MAX_LENGTH),
    Field("sky_distance", "number", "where a pixel that hits nothing lies along its ray; null: fully fogged", "m",
          default=None, low=0.0, low_open=True, high=MAX_LENGTH, nullable=True),
    Field("start_distance", "number", "the integral starts this far along the ray", "m", default=0.0, low=0.0,
          high=MAX_LENGTH, omit_default=True),
    Field("max_opacity", "number", "1 - f never exceeds it", default=1.0, low=0.0, high=1.0, omit_default=True),
    Field("inscattering", "object", "a glow towards the sun added to the fog colour", default=None, nullable=True,
          omit_default=True, part=INSCATTERING),
    Field("wind", "object", "the wind that moves the terms", default={}, omit_default=True, part=WIND),
    Field("animation", "object", "keyed values of the design", default=None, nullable=True, omit_default=True,
          part=ANIMATION),
    Field("terms", "terms", "K(x) is the sum of the enabled ones; may be empty", max_items=MAX_TERMS),
), "the file must hold a JSON object", keep_unknown=True)

TOP_FIELD_NAMES = TOP.names
"""The top-level fields this version knows, in the order they are written."""
