"""Throughput of the closed-form optical depth per term type, and the ray march it replaces.

    python benchmarks/core_integrals.py [--segments 1000000] [--repeat 3]

Prints, for each term type, million segment-terms per second of
``term.optical_depth`` on N random segments (float64, numpy, one core), then
the same mixed design integrated by a fixed-step midpoint march of 8, 32 and
128 density samples per segment, with its time and its largest relative error
against the closed form. Figures are medians of ``--repeat`` runs.
"""
from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from fogcore import FogDesign, integrals
from fogcore.terms import Constant, Cosine, Gaussian, Height, Line, Point, Polynomial, Sphere

TERMS = {
    "constant": Constant(weight=0.01),
    "cosine": Cosine(weight=0.004, direction=(0.8, 0.0, 0.6), wavelength=60.0, phase=0.3),
    "polynomial 1 axis": Polynomial(weight=0.01, axes=((1.0, 0.0, 0.0),), half_width=(20.0,), offset=(0.0,),
                                    control=(0.8, -1.0, 0.0, 0.0, 1.0, 0.8)),
    "polynomial 2 axes": Polynomial(weight=0.01, axes=((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)), half_width=(40.0, 40.0),
                                    offset=(0.0, 0.0), control=((0.2, 0.8, 0.2), (0.5, 1.0, 0.5), (0.2, 0.8, 0.2))),
    "point": Point(weight=0.05, center=(10.0, 2.0, -5.0), c=1.0, d=0.05),
    "line": Line(weight=0.02, point=(0.0, 0.0, 30.0), direction=(0.0, 1.0, 0.0), c=1.0, d=0.1),
    "line segment": Line(weight=0.02, point=(-20.0, 3.0, 0.0), direction=(1.0, 0.0, 0.0), length=40.0, c=1.0, d=0.1),
    "sphere": Sphere(weight=0.03, center=(0.0, 5.0, 20.0), radius=8.0, c=1.0, d=0.2),
    "height": Height(weight=0.02, base=0.0, falloff=0.15),
    "gaussian": Gaussian(weight=0.04, center=(3.0, 1.0, 2.0), sigma=12.0),
}


def segments(n: int, seed: int = 1):
    """Eye-like origins near the ground and ends up to 200 units away."""
    rng = np.random.default_rng(seed)
    origins = rng.uniform([-50, 1, -50], [50, 10, 50], size=(n, 3))
    ends = origins + rng.normal(size=(n, 3)) * np.array([80.0, 10.0, 80.0])
    return origins, ends


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def march(design: FogDesign, origins, ends, steps: int, chunk: int = integrals.segments.BLOCK) -> np.ndarray:
    """Midpoint rule with ``steps`` density samples per segment (the engines' way).

    Segments are taken in the same blocks as the closed form's (``design.density``
    of one block of sample points stays in cache), so both sides get that benefit.
    """
    out = np.empty(len(origins))
    for lo in range(0, len(origins), chunk):
        o, e = origins[lo:lo + chunk], ends[lo:lo + chunk]
        delta = e - o
        length = np.linalg.norm(delta, axis=1)
        acc = np.zeros(len(o))
        for i in range(steps):
            acc += design.density(o + delta * ((i + 0.5) / steps))
        out[lo:lo + chunk] = acc * length / steps
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    n = args.segments
    origins, ends = segments(n)
    print(f"closed-form optical depth, {n:,} segments, float64 numpy on {platform.processor() or platform.machine()}")
    print(f"{'term':<20} {'ms':>9} {'M segment-terms/s':>18}")
    for name, term in TERMS.items():
        seconds = median_time(lambda: term.optical_depth(origins, ends), args.repeat)
        print(f"{name:<20} {seconds * 1e3:9.1f} {n / seconds / 1e6:18.2f}")

    design = FogDesign(terms=tuple(TERMS.values()))
    exact = design.optical_depth(origins, ends)
    closed = median_time(lambda: design.optical_depth(origins, ends), args.repeat)
    print(f"\nthe {len(TERMS)}-term design: closed form {closed * 1e3:.0f} ms "
          f"({n * len(TERMS) / closed / 1e6:.2f} M segment-terms/s)")
    print(f"{'method':<14} {'ms':>9} {'x closed form':>14} {'max rel err of tau':>19} {'max abs err of f':>17}")
    print(f"{'closed form':<14} {closed * 1e3:9.0f} {1.0:14.2f} {0.0:19.1e} {0.0:17.1e}")
    f_exact = np.exp(-np.maximum(exact, 0))
    for steps in (8, 32, 128):
        result = {}
        seconds = median_time(lambda: result.setdefault("tau", march(design, origins, ends, steps)), 1)
        tau = result["tau"]
        rel = np.max(np.abs(tau - exact) / np.maximum(np.abs(exact), 1e-12))
        ferr = np.max(np.abs(np.exp(-np.maximum(tau, 0)) - f_exact))
        print(f"{f'march-{steps}':<14} {seconds * 1e3:9.0f} {seconds / closed:14.2f} {rel:19.1e} {ferr:17.1e}")


if __name__ == "__main__":
    main()
