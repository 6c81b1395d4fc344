"""Animation tracks: keyed values written into a design at time t.

A track's ``target`` is a JSON Pointer (RFC 6901) into the design's JSON
document, e.g. ``/terms/2/weight`` or ``/terms/0/control``; its keys hold
values of the same shape as the target (a number or nested lists of numbers).
Between keys a and b, with s = (t - t_a) / (t_b - t_a):
``linear`` a + (b - a) s, ``smooth`` a + (b - a)(3 s^2 - 2 s^3), ``step`` a.
Before the first key the first value holds, after the last the last. With
``loop`` the tracks read t modulo ``duration`` (the wind keeps blowing).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace

import numpy as np

INTERPOLATIONS = ("linear", "step", "smooth")


@dataclass(frozen=True)
class Key:
    """A value (float or nested tuple of floats) at time ``t`` seconds."""

    t: float
    value: object


@dataclass(frozen=True)
class Track:
    target: str
    keys: tuple[Key, ...]
    interpolation: str = "linear"

    def value_at(self, t: float):
        """The track's value at time ``t`` as plain floats / nested lists."""
        ts = [k.t for k in self.keys]
        if t <= ts[0] or len(ts) == 1:
            return _plain(self.keys[0].value)
        if t >= ts[-1]:
            return _plain(self.keys[-1].value)
        i = int(np.searchsorted(ts, t, side="right")) - 1
        a, b = self.keys[i], self.keys[i + 1]
        if self.interpolation == "step":
            return _plain(a.value)
        s = (t - a.t) / (b.t - a.t)
        if self.interpolation == "smooth":
            s = s * s * (3.0 - 2.0 * s)
        va, vb = np.asarray(a.value, dtype=np.float64), np.asarray(b.value, dtype=np.float64)
        return _plain(va + (vb - va) * s)


def is_direction_target(target: str) -> bool:
    """A track on a term's direction or a polynomial's axes: its values are directions, made unit length."""
    return target.endswith("/direction") or target.endswith("/axes")


def opposite_directions(a, b) -> bool:
    """Directions ``a`` and ``b`` (3 values, or rows of 3: a polynomial's axes) of which some row points
    opposite to the other's: interpolated component by component they meet at zero, no direction."""
    for u, v in zip(np.reshape(np.asarray(a, dtype=np.float64), (-1, 3)),
                    np.reshape(np.asarray(b, dtype=np.float64), (-1, 3))):
        tolerance = 1e-12 * (np.linalg.norm(u) * np.linalg.norm(v) + 1e-300)
        if np.allclose(np.cross(u, v), 0.0, atol=tolerance) and u @ v < 0:
            return True
    return False


def opposite_key(track: Track) -> int | None:
    """The index of the first key of a direction track (:func:`is_direction_target`) that points
    opposite to the key before it, so that between them (linear or smooth; a step track jumps) the
    direction passes through zero; None when there is none."""
    if not is_direction_target(track.target) or track.interpolation == "step":
        return None
    return next((j for j in range(1, len(track.keys))
                 if opposite_directions(track.keys[j - 1].value, track.keys[j].value)), None)


@dataclass(frozen=True)
class Animation:
    duration: float
    loop: bool = False
    tracks: tuple[Track, ...] = ()

    def track_time(self, t: float) -> float:
        """The time the tracks read at preview time ``t``."""
        return float(t) % self.duration if self.loop else float(t)


def _plain(value):
    """Nested lists of Python floats from an array, tuple or float."""
    return np.asarray(value, dtype=np.float64).tolist()


# --- JSON Pointer (RFC 6901) on plain dict/list documents -------------------

def pointer_tokens(pointer: str) -> list[str]:
    """The reference tokens of ``pointer``; raises ValueError if it is malformed."""
    if pointer == "":
        return []
    if not pointer.startswith("/"):
        raise ValueError("a JSON Pointer starts with '/'")
    return [tok.replace("~1", "/").replace("~0", "~") for tok in pointer[1:].split("/")]


def _step(node, token: str, pointer: str):
    if isinstance(node, dict):
        if token not in node:
            raise KeyError(token)
        return token
    if isinstance(node, list):
        if not token.isdigit() or (len(token) > 1 and token[0] == "0") or int(token) >= len(node):
            raise KeyError(token)
        return int(token)
    raise KeyError(token)


def resolve(document, pointer: str):
    """The value ``pointer`` names in ``document``; KeyError if it does not exist."""
    node = document
    for token in pointer_tokens(pointer):
        node = node[_step(node, token, pointer)]
    return node


def assign(document, pointer: str, value) -> None:
    """Replace the value ``pointer`` names in ``document`` (which must exist)."""
    tokens = pointer_tokens(pointer)
    if not tokens:
        raise KeyError("")
    node = document
    for token in tokens[:-1]:
        node = node[_step(node, token, pointer)]
    node[_step(node, tokens[-1], pointer)] = value


# --- the same pointers on the model: frozen dataclasses and tuples -----------

def assign_on_model(node, pointer: str, value):
    """A copy of ``node`` (a frozen dataclass or tuple) with the value ``pointer`` names replaced.

    The pointer's tokens are field names (of dataclasses) and indices (of tuples),
    as in the file; ``value`` (a float or nested lists of floats) is stored as
    floats and nested tuples. KeyError if the pointer names nothing.
    """
    tokens = pointer_tokens(pointer)
    if not tokens:
        raise KeyError("")
    return _assign_tokens(node, tokens, _frozen(value), pointer)


def _assign_tokens(node, tokens, value, pointer):
    if not tokens:
        return value
    token, rest = tokens[0], tokens[1:]
    if isinstance(node, tuple):
        if not token.isdigit() or (len(token) > 1 and token[0] == "0") or int(token) >= len(node):
            raise KeyError(pointer)
        i = int(token)
        return node[:i] + (_assign_tokens(node[i], rest, value, pointer),) + node[i + 1:]
    if not is_dataclass(node) or token not in {f.name for f in fields(node)}:
        raise KeyError(pointer)
    return replace(node, **{token: _assign_tokens(getattr(node, token), rest, value, pointer)})


def _frozen(value):
    return tuple(_frozen(v) for v in value) if isinstance(value, (list, tuple)) else float(value)
