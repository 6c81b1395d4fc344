"""Wind: a piecewise-linear velocity and its exact displacement D(t).

Units: velocity in scene units per second, time in seconds, displacement in
scene units. A term with wind factor ``s`` sees the field translated by
``s * D(t)``, i.e. ``rho(x - s D(t))`` (the paper's section 5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .families.term import Vec3


@dataclass(frozen=True)
class WindKey:
    """The velocity at time ``t`` (seconds)."""

    t: float
    velocity: Vec3


@dataclass(frozen=True)
class Wind:
    """``velocity`` when there are no ``keys``; with keys, the velocity is linear
    between them and constant (the nearest key's) outside them, and ``velocity``
    is kept only as written in the file."""

    velocity: Vec3 = (0.0, 0.0, 0.0)
    keys: tuple[WindKey, ...] = ()

    @property
    def is_calm(self) -> bool:
        """True when the wind never moves anything."""
        if self.keys:
            return all(not any(k.velocity) for k in self.keys)
        return not any(self.velocity)

    def velocity_at(self, t: float) -> np.ndarray:
        """Velocity (3,) at time ``t``."""
        if not self.keys:
            return np.array(self.velocity, dtype=np.float64)
        ts = np.array([k.t for k in self.keys])
        vs = np.array([k.velocity for k in self.keys], dtype=np.float64)
        return np.array([np.interp(t, ts, vs[:, i]) for i in range(3)])

    def displacement(self, t: float) -> np.ndarray:
        """D(t) (3,): the exact integral of the velocity from 0 to ``t`` (negative t allowed;
        ValueError for a time that is not finite)."""
        check_time(t)
        return self._antiderivative(float(t)) - self._antiderivative(0.0)

    def _antiderivative(self, t: float) -> np.ndarray:
        """An antiderivative F of the velocity, F(first key time) = 0."""
        if not self.keys:
            return np.array(self.velocity, dtype=np.float64) * t
        ts = np.array([k.t for k in self.keys])
        vs = np.array([k.velocity for k in self.keys], dtype=np.float64)
        if t <= ts[0]:
            return vs[0] * (t - ts[0])
        # Trapezoids between keys are exact for a linear velocity.
        cumulative = np.concatenate(
            [np.zeros((1, 3)), np.cumsum(0.5 * (vs[1:] + vs[:-1]) * np.diff(ts)[:, None], axis=0)]
        )
        if t >= ts[-1]:
            return cumulative[-1] + vs[-1] * (t - ts[-1])
        i = int(np.searchsorted(ts, t, side="right")) - 1
        dt = t - ts[i]
        v_t = vs[i] + (vs[i + 1] - vs[i]) * (dt / (ts[i + 1] - ts[i]))
        return cumulative[i] + 0.5 * (vs[i] + v_t) * dt


def check_time(t) -> float:
    """``t`` as a float; ValueError (one line) when it is not a finite number of seconds."""
    try:
        value = float(t)
    except (TypeError, ValueError):
        raise ValueError(f"time {t!r}: give a finite number of seconds") from None
    if not math.isfinite(value):
        raise ValueError(f"time {t!r}: give a finite number of seconds (not NaN or infinite)")
    return value
