"""The float32 error of the exported f far from the origin: prints the figures the export headers state.

For each eye distance R (10, 1,000, 100,000 scene units) the design is moved by R (0.8, 0, 0.6)
(every centre, point, polynomial offset; cosines are everywhere anyway), 2,048 random segments
near the moved design are evaluated by the WGSL export on wgpu (lavapipe) and by the numpy model
in float64 at the same float32 inputs, and the largest |f_shader - f_numpy| is printed. Run:

    PYTHONPATH=. python benchmarks/export_accuracy.py
"""
from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "export")]

import harness  # noqa: E402
from designs import EVERY_FAMILY, segments  # noqa: E402
from fogcore import io  # noqa: E402
from fogcore.export import shader_source  # noqa: E402

DISTANCES = (10.0, 1_000.0, 100_000.0)
DIRECTION = np.array([0.8, 0.0, 0.6])


def moved(document: dict, offset: np.ndarray) -> dict:
    """The design document with its fog moved by ``offset`` (y unchanged)."""
    doc = copy.deepcopy(document)
    for term in doc["terms"]:
        for key in ("center", "point"):
            if key in term:
                term[key] = list(np.asarray(term[key], dtype=float) + offset)
        if term["type"] == "polynomial":
            axes = np.atleast_2d(np.asarray(term["axes"], dtype=float))
            axes /= np.linalg.norm(axes, axis=1, keepdims=True)
            offsets = np.broadcast_to(np.asarray(term.get("offset", 0.0), dtype=float), (len(axes),))
            term["offset"] = list(offsets + axes @ offset)
    for track in doc.get("animation", {}).get("tracks", []):
        parts = track["target"].split("/")
        if parts[-1] in ("center", "point"):
            for key in track["keys"]:
                key["value"] = list(np.asarray(key["value"], dtype=float) + offset)
    return doc


def max_f_error(document: dict, distance: float, n: int = 2048) -> float:
    offset = distance * DIRECTION
    design = io.from_dict(moved(document, offset))
    eyes, ends, times = segments(n, seed=3, centre=offset)
    result = harness.run_wgsl(shader_source.emit(design, "wgsl"), eyes, ends, times)
    f = np.array([design.transmittance(eyes[i], ends[i], times[i])[0] for i in range(n)])
    return float(np.abs(result[:, 1] - f).max())


def main() -> None:
    mix16 = io.to_dict(io.load(ROOT / "scenes" / "mix16.json"))
    for name, document in (("mix16", mix16), ("every_family", EVERY_FAMILY)):
        figures = ", ".join(f"{distance:,.0f}: {max_f_error(document, distance):.1e}" for distance in DISTANCES)
        print(f"{name}: max |f error| at eye distance {figures}")


if __name__ == "__main__":
    main()
