"""Designs and random segments for the shader-export tests: every term family, wind keys, every kind of track."""
from __future__ import annotations

import copy
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np

from fogcore import io

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "core"))
from samples import FULL  # noqa: E402  (the core tests' design with every family, wind keys and tracks)

#: Every family, the walking (2- and 3-axis periodic) and clipped polynomials, wind keys, and tracks on
#: fields the packing is not linear in (wavelength, radius, sigma, a direction) besides linear ones.
EVERY_FAMILY = {
    "format": "fogdesign", "version": 1, "name": "every family, tracks on nonlinear fields",
    "fog_color": [0.7, 0.72, 0.75], "max_distance": 150.0, "start_distance": 1.5, "max_opacity": 0.9,
    "inscattering": {"color": [1.0, 0.8, 0.6], "strength": 0.4, "exponent": 6.0},
    "wind": {"keys": [{"t": -2, "velocity": [0.5, 0.1, -1]}, {"t": 3, "velocity": [2, 0, 1]},
                      {"t": 9, "velocity": [-1, 0.2, 0]}]},
    "animation": {"duration": 12.0, "loop": False, "tracks": [
        {"target": "/terms/1/wavelength", "interpolation": "smooth",
         "keys": [{"t": 0, "value": 15.0}, {"t": 6, "value": 40.0}, {"t": 10, "value": 22.0}]},
        {"target": "/terms/2/direction", "interpolation": "linear",
         "keys": [{"t": 0, "value": [1, 0, 0]}, {"t": 8, "value": [0, 0.3, 1]}]},
        {"target": "/terms/3/radius", "interpolation": "step",
         "keys": [{"t": 1, "value": 2.0}, {"t": 4, "value": 5.0}, {"t": 7, "value": 3.0}]},
        {"target": "/terms/4/sigma", "interpolation": "linear", "keys": [{"t": 0, "value": 3.0}, {"t": 5, "value": 6.0}]},
        {"target": "/terms/5/center/1", "interpolation": "smooth", "keys": [{"t": 0, "value": 2.0}, {"t": 9, "value": 8.0}]},
        {"target": "/terms/7/control", "interpolation": "linear",
         "keys": [{"t": 0, "value": [[0.1, 0.9], [0.5, 0.2], [0.8, 0.3]]},
                  {"t": 6, "value": [[0.6, 0.1], [0.2, 0.9], [0.1, 0.4]]}]},
        {"target": "/start_distance", "interpolation": "linear", "keys": [{"t": 0, "value": 0.5}, {"t": 10, "value": 4.0}]},
    ]},
    "terms": [
        {"type": "constant", "weight": 0.004},
        {"type": "cosine", "weight": 0.003, "direction": [1, 0.2, 0.5], "wavelength": 20.0, "phase": 2.0},
        {"type": "line", "weight": 0.01, "point": [3, 1, -2], "direction": [1, 0, 0], "length": 12.0, "c": 1.0,
         "d": 0.2, "wind": 0.5},
        {"type": "sphere", "weight": 0.02, "center": [-4, 3, 6], "radius": 3.0, "c": 1.5, "d": 0.3},
        {"type": "gaussian", "weight": 0.03, "center": [5, 2, 8], "sigma": 4.0, "wind": 1.5},
        {"type": "point", "weight": 0.02, "center": [0, 4, -9], "c": 1.0, "d": 0.1},
        {"type": "line", "weight": 0.01, "point": [-6, 0, 0], "direction": [0.3, 1, 0.1], "c": 2.0, "d": 0.5},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": [7.0, 5.0],
         "offset": [1.0, -2.0], "control": [[0.1, 0.9], [0.5, 0.2], [0.8, 0.3]], "tiling": "periodic"},
        {"type": "polynomial", "weight": 0.008, "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "half_width": [9.0, 6.0, 8.0],
         "control": [[[0.2, 0.8], [0.5, 0.1]], [[0.9, 0.3], [0.4, 0.6]]], "tiling": "periodic"},
        {"type": "polynomial", "weight": 0.012, "axes": [[0.6, 0, 0.8], [0, 1, 0], [1, 0, 0]], "half_width": [15.0, 9.0, 12.0],
         "control": [[[0.2, 0.8], [0.5, 0.1]], [[0.9, 0.3], [0.4, 0.6]]], "tiling": "none"},
        {"type": "polynomial", "weight": 0.006, "axes": [[0, 0.5, 1]], "half_width": 10.0,
         "control": [0.3, 1.0, 0.2, 0.7], "tiling": "none"},
        {"type": "height", "weight": 0.02, "base": 1.0, "falloff": 0.12, "wind": 0.3},
    ],
}


def designs() -> dict:
    """name -> loaded design, the bundled scenes' designs among them."""
    out = {"full": io.from_dict(copy.deepcopy(FULL)), "every_family": io.from_dict(copy.deepcopy(EVERY_FAMILY))}
    for name in ("fig10-bridge-wind", "mix16"):
        out[name] = io.load(ROOT / "scenes" / f"{name}.json")
    return out


DESIGNS = designs()


def segments(n: int, seed: int, centre=(0.0, 0.0, 0.0)):
    """(eyes, ends, times), float32-exact float64: eyes within 40 of ``centre``, rays of 0 to 120
    (some of length 0, some along an axis), 24 random times in [-4, 30] s. y stays above -15 (height fog's
    float32 exponent cap lies far below)."""
    rng = np.random.default_rng(seed)
    eyes = np.asarray(centre) + rng.uniform(-40, 40, (n, 3))
    eyes[:, 1] = np.asarray(centre)[1] + rng.uniform(-5, 30, n)
    directions = rng.normal(size=(n, 3))
    directions[: n // 8] = np.eye(3)[rng.integers(0, 3, n // 8)] * rng.choice([-1, 1], (n // 8, 1))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    lengths = rng.uniform(0, 120, n)
    lengths[-4:] = 0.0
    ends = eyes + directions * lengths[:, None]
    ends[:, 1] = np.maximum(ends[:, 1], np.asarray(centre)[1] - 15.0)
    times = rng.choice(rng.uniform(-4, 30, 24), n)        # 24 distinct times: the numpy side batches by time
    f32 = lambda a: a.astype(np.float32).astype(np.float64)  # noqa: E731
    return f32(eyes), f32(ends), f32(times)


@lru_cache(maxsize=None)
def reference(name: str, n: int = 192, seed: int = 7):
    """(eyes, ends, times, tau, f, K at ends) by the numpy model (float64), one time per segment."""
    design = DESIGNS[name]
    eyes, ends, times = segments(n, seed)
    # some eyes exactly on a term's centre or line point (at t = 0, before the wind moves it)
    centres = [getattr(t, "center", None) if hasattr(t, "center") else getattr(t, "point", None) for t in design.terms]
    for j, centre in enumerate(c for c in centres if c is not None):
        eyes[n // 8 + j] = np.asarray(centre, dtype=np.float32)
        times[n // 8 + j] = 0.0
    tau, f, k = np.empty(n), np.empty(n), np.empty(n)
    for t in np.unique(times):
        at = times == t
        tau[at] = design.optical_depth(eyes[at], ends[at], t)
        f[at] = design.transmittance(eyes[at], ends[at], t)
        k[at] = design.density(ends[at], t)
    return eyes, ends, times, tau, f, k
