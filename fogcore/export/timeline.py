"""Time inside the exported functions: the wind's D(t), the animation tracks, and the packed term
values at time t relative to the eye, all written as shader code (the GLSL subset of :mod:`.dialect`).

Values are :class:`Val`: a float64 constant, folded at export time, or shader code. A design
without tracks packs into constants except where the eye and D(t) enter; a track turns the
values it reaches into code. The packing is that of the family records (``Family.shader.pack``, the renderer's uniforms),
written again here as shader code so that a track on any field (a wavelength, a radius, a
control value) stays exact between keys, and done in float32 inside the shader:

* positions are differences taken first, ``(centre - eye) + wind * D(t)``, so a far eye and
  a far centre cancel before anything small is added;
* a cosine's ``a . (eye - shift)`` is reduced modulo the wavelength before it is multiplied by
  k = 2 pi / wavelength, and the phase then modulo 2 pi;
* a periodic polynomial's offset is reduced modulo its period 2 C.

D(t) of piecewise-linear wind keys is the exact integral (a sum of clamped trapezoids, no
branch); a track's keys become a position x(t) in [0, keys - 1] (linear, smooth or step
between keys, looped by the animation's duration when it loops) and each value a sum of ramps
of x. Time is in seconds, lengths in scene units.
"""
from __future__ import annotations

import math

import numpy as np

from .. import bernstein
from ..animation import pointer_tokens

TWO_PI = 2.0 * math.pi


class ExportError(ValueError):
    """A design feature the export cannot carry (one line naming it and what to do)."""


# --------------------------------------------------------------------------- values


def literal(x: float) -> str:
    """A float64 as a shader float literal (round-trip digits, always with a '.' or exponent)."""
    x = float(x)
    if not math.isfinite(x):
        raise ExportError(f"value {x!r} is not finite")
    text = repr(x)
    return text if any(c in text for c in ".e") else text + ".0"


class Val:
    """A scalar: a float64 constant (``const``) or a GLSL-subset expression (``code``)."""

    __slots__ = ("const", "code")

    def __init__(self, const: float | None = None, code: str | None = None):
        self.const = None if const is None else float(const)
        self.code = code

    @classmethod
    def of(cls, x) -> "Val":
        return x if isinstance(x, Val) else cls(const=float(x))

    @property
    def is_const(self) -> bool:
        return self.const is not None

    def __str__(self) -> str:
        return literal(self.const) if self.is_const else self.code

    def _op(self, other, op, fold):
        other = Val.of(other)
        if self.is_const and other.is_const:
            return Val(fold(self.const, other.const))
        if op == "*" and ((self.is_const and self.const == 0.0) or (other.is_const and other.const == 0.0)):
            return Val(0.0)
        if op == "*" and self.is_const and self.const == 1.0:
            return other
        if op in "*/" and other.is_const and other.const == 1.0:
            return self
        if op in "+-" and other.is_const and other.const == 0.0:
            return self
        if op == "+" and self.is_const and self.const == 0.0:
            return other
        return Val(code=f"({self} {op} {other})")

    def __add__(self, o): return self._op(o, "+", lambda a, b: a + b)
    def __radd__(self, o): return Val.of(o)._op(self, "+", lambda a, b: a + b)
    def __sub__(self, o): return self._op(o, "-", lambda a, b: a - b)
    def __rsub__(self, o): return Val.of(o)._op(self, "-", lambda a, b: a - b)
    def __mul__(self, o): return self._op(o, "*", lambda a, b: a * b)
    def __rmul__(self, o): return Val.of(o)._op(self, "*", lambda a, b: a * b)
    def __truediv__(self, o): return self._op(o, "/", lambda a, b: a / b)
    def __rtruediv__(self, o): return Val.of(o)._op(self, "/", lambda a, b: a / b)
    def __neg__(self): return Val(0.0) - self


def call(fn: str, *args, fold=None) -> Val:
    """``fn(args)``, folded with ``fold`` when every argument is constant."""
    vals = [Val.of(a) for a in args]
    if fold is not None and all(v.is_const for v in vals):
        return Val(fold(*(v.const for v in vals)))
    return Val(code=f"{fn}({', '.join(str(v) for v in vals)})")


def floor(x) -> Val:
    return call("floor", x, fold=math.floor)


def sqrt(x) -> Val:
    return call("sqrt", x, fold=math.sqrt)


def reduce(x, period: Val) -> Val:
    """``x`` modulo ``period`` into [-period / 2, period / 2)."""
    return x - period * floor(x / period + 0.5)


def dot(a, b) -> Val:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normalize(v) -> list[Val]:
    n = sqrt(dot(v, v))
    return [c / n for c in v]


def vec4(row) -> str:
    return f"vec4({', '.join(str(Val.of(c)) for c in row)})"


def as_vals(value):
    """Nested lists of :class:`Val` from a JSON value (numbers; lists of numbers; None stays None)."""
    if isinstance(value, (list, tuple)):
        return [as_vals(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, dict):
        return {k: as_vals(v) for k, v in value.items()}
    return Val(float(value))


# --------------------------------------------------------------------------- the wind


def wind_function(wind) -> str:
    """``vec3 fog_wind(float t)``: D(t) in scene units, the exact integral of the velocity from 0."""
    lines = ["// D(t): the wind's displacement since t = 0 (scene units), exact for its piecewise-linear velocity",
             "vec3 fog_wind(float t) {"]
    if not wind.keys:
        v = ", ".join(literal(c) for c in wind.velocity)
        lines += [f"    return vec3({v}) * t;", "}"]
        return "\n".join(lines)
    ts = [float(k.t) for k in wind.keys]
    vs = [np.asarray(k.velocity, dtype=np.float64) for k in wind.keys]
    F0 = -wind._antiderivative(0.0)          # F(t) - F(0): F(first key) = 0
    lines.append(f"    vec3 D = vec3({', '.join(literal(c) for c in F0)});")
    lines.append(f"    D += vec3({', '.join(literal(c) for c in vs[0])}) * min(t - {literal(ts[0])}, 0.0);")
    for i in range(len(ts) - 1):
        dt = ts[i + 1] - ts[i]
        if dt <= 0.0:
            continue
        accel = (vs[i + 1] - vs[i]) / dt
        lines.append(f"    float s{i} = clamp(t - {literal(ts[i])}, 0.0, {literal(dt)});")
        lines.append(f"    D += (vec3({', '.join(literal(c) for c in vs[i])}) "
                     f"+ (0.5 * s{i}) * vec3({', '.join(literal(c) for c in accel)})) * s{i};")
    lines.append(f"    D += vec3({', '.join(literal(c) for c in vs[-1])}) * max(t - {literal(ts[-1])}, 0.0);")
    lines += ["    return D;", "}"]
    return "\n".join(lines)


# --------------------------------------------------------------------------- tracks


def track_position(index: int, track) -> list[str]:
    """Statements setting ``float fog_x{index}``: i + s for a time between keys i and i + 1."""
    name = f"fog_x{index}"
    lines = [f"    float {name} = 0.0;   // track {track.target} ({track.interpolation})"]
    ts = [float(k.t) for k in track.keys]
    for i in range(len(ts) - 1):
        dt = ts[i + 1] - ts[i]
        if track.interpolation == "step" or dt <= 0.0:
            lines.append(f"    {name} += tt >= {literal(ts[i + 1])} ? 1.0 : 0.0;")
            continue
        ramp = f"clamp((tt - {literal(ts[i])}) * {literal(1.0 / dt)}, 0.0, 1.0)"
        if track.interpolation == "smooth":
            lines.append(f"    float fog_s{index}_{i} = {ramp};")
            lines.append(f"    {name} += fog_s{index}_{i} * fog_s{index}_{i} * (3.0 - 2.0 * fog_s{index}_{i});")
        else:
            lines.append(f"    {name} += {ramp};")
    return lines


def track_values(index: int, track) -> tuple[list[str], object]:
    """Statements declaring the track's values at x (one float each) and their nested :class:`Val` list."""
    values = np.array([np.asarray(k.value, dtype=np.float64) for k in track.keys])
    shape = values.shape[1:]
    flat = values.reshape(len(values), -1)
    lines, out = [], []
    for j in range(flat.shape[1]):
        column = flat[:, j]
        if np.all(column == column[0]):
            out.append(Val(column[0]))
            continue
        expr = literal(column[0])
        for i in range(1, len(column)):
            step = column[i] - column[i - 1]
            if step != 0.0:
                expr += f" + {literal(step)} * clamp(fog_x{index} - {literal(i - 1)}, 0.0, 1.0)"
        lines.append(f"    float fog_v{index}_{j} = {expr};")
        out.append(Val(code=f"fog_v{index}_{j}"))
    nested = np.array(out, dtype=object).reshape(shape).tolist() if shape else out[0]
    return lines, nested


def assign(document, pointer: str, value, carried: tuple) -> None:
    """Put ``value`` at ``pointer`` in the :class:`Val` document; ExportError where it cannot go."""
    tokens = pointer_tokens(pointer)
    if not tokens or tokens[0] not in carried:
        raise ExportError(f"track {pointer}: the export carries tracks on {', '.join('/' + c for c in carried)} "
                          "only (remove the track; the field then keeps the value the design file gives it)")
    node = document
    for token in tokens[:-1]:
        node = node[int(token) if isinstance(node, list) else token]
    last = int(tokens[-1]) if isinstance(node, list) else tokens[-1]
    old = node[last]
    if old is None or isinstance(old, (bool, str)):
        raise ExportError(f"track {pointer}: its target is not a number (the export keeps the design's "
                          "structure fixed: remove the track)")
    node[last] = value


# --------------------------------------------------------------------------- packing


def pack_term(family: str, term: dict, shift, eye) -> list[list]:
    """The vec4 rows of one term at time t, as :class:`Val` (layout of its family record's ``pack``)."""
    w = term["weight"]
    if family == "cosine":
        lam = term["wavelength"]
        a = normalize(term["direction"])
        proj = dot(a, [e - s for e, s in zip(eye, shift)])
        proj = proj - lam * floor(proj / lam)
        k = TWO_PI / lam
        # the phase reduced first on its own (folded at export time when constant): a phase of 1e9 rad
        # added to k * proj in float32 kept no digit of it
        phase = reduce(reduce(Val.of(term["phase"]), Val(TWO_PI)) + k * proj, Val(TWO_PI))
        return [[*(k * c for c in a), phase], [w, 0.0, 0.0, 0.0]]
    if family == "height":
        return [[term["falloff"], (term["base"] - eye[1]) + shift[1], w, 0.0]]
    key = "point" if family in ("line", "segment") else "center"
    centre = [(c - e) + s for c, e, s in zip(term[key], eye, shift)]
    if family == "gaussian":
        sigma = term["sigma"]
        return [[*centre, w], [1.0 / (sigma * math.sqrt(2.0)), sigma * math.sqrt(2.0), 0.0, 0.0]]
    # the potentials: w, c and d divided by s = max(c, d) (fogcore.families.potentials, _scaled)
    s = call("max", term["c"], term["d"], fold=max)
    c, d = term["c"] / s, term["d"] / s
    if family == "point":
        return [[*centre, w / s], [c, d, 0.0, 0.0]]
    if family == "sphere":
        r = term["radius"]
        return [[*centre, w / s], [c, d, r * r, 1.0 / c]]
    if family in ("line", "segment"):
        length = term["length"] if term.get("length") is not None else 0.0
        return [[*centre, w / s], [*normalize(term["direction"]), c], [d, length, 0.0, 0.0]]
    raise AssertionError(family)


def _per_axis(value, k: int) -> list:
    value = value if isinstance(value, list) else [value]
    if len(value) == 0:
        value = [Val(0.0)]
    return value * k if len(value) == 1 else value


def pack_polynomial(tiling: str, size: int, term: dict, shift, eye) -> list[list]:
    """The ``size`` rows of one polynomial (``fogcore.families.polynomial``): axes, mean,
    w * power coefficients (and their antiderivative's for one axis)."""
    axes = term["axes"]
    axes = [normalize(a) for a in ([axes] if not isinstance(axes[0], list) else axes)]
    k = len(axes)
    half = _per_axis(term["half_width"], k)
    offset = _per_axis(term["offset"], k)
    w = term["weight"]
    rows = []
    for j in range(k):
        off = dot(axes[j], [s - e for s, e in zip(shift, eye)])
        if tiling == "periodic":      # the offset reduced first on its own, as a cosine's phase
            off = reduce(reduce(Val.of(offset[j]), 2.0 * half[j]) + off, 2.0 * half[j])
        else:
            off = offset[j] + off
        rows.append([*(c / half[j] for c in axes[j]), off / half[j]])
    control = np.array(term["control"], dtype=object)
    flat = list(control.ravel())
    # to_power is linear: column i of the map is to_power of the i-th unit control array
    basis = np.eye(len(flat)).reshape((len(flat),) + control.shape)
    columns = np.array([bernstein.to_power(b).ravel() for b in basis]).T
    power = [w * _linear(columns[r], flat) for r in range(len(flat))]
    mean = w * _linear(np.full(len(flat), 1.0 / len(flat)), flat)
    rows.append([mean, 0.0, 0.0, 0.0])
    floats = power + ([p / (j + 1) for j, p in enumerate(power)] if k == 1 else [])
    floats += [Val(0.0)] * (4 * (size - k - 1) - len(floats))
    rows += [floats[i:i + 4] for i in range(0, len(floats), 4)]
    return rows


def _linear(weights, values) -> Val:
    """sum_i weights_i values_i, constants summed in float64 first."""
    const = sum(float(wt) * v.const for wt, v in zip(weights, values) if v.is_const)
    total = Val(const)
    for wt, v in zip(weights, values):
        if not v.is_const and wt != 0.0:
            total = total + float(wt) * v
    return total
