"""Record what the loader says about a fixed corpus of documents, as test data.

Run once, on the code whose behaviour is to be kept (it was run on main at
cef3f27, before the loader was rebuilt on the family registry, from this tree:

    PYTHONPATH=/path/to/main/checkout python tests/core/data/make_loader_golden.py

It writes ``loader_golden.jsonl`` (the base documents on the first line, one case a line) beside itself: for every document (a base
document and a list of mutations ``[path, action, value]``), either the
loader's problems, word for word, or the canonical text it saves and the
validator's warnings. ``tests/core/test_loader_golden.py`` replays the corpus
and compares. Regenerating it on the new code would make that test check
nothing: regenerate only to record a deliberate change of a message.
"""
from __future__ import annotations

import copy
import hashlib
import json
import random
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import fogcore  # noqa: E402

from samples import FULL, paths  # noqa: E402

#: One small valid document per term type, and one with every design-level part.
BASES = {
    "constant": {"type": "constant", "weight": 0.01},
    "cosine": {"type": "cosine", "weight": 0.01, "direction": [1, 0, 0], "wavelength": 5.0, "phase": 0.1},
    "polynomial1": {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 3.0,
                    "offset": 0.5, "control": [1, 0.5, 1], "tiling": "periodic"},
    "polynomial2": {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 1, 0]], "half_width": [3.0, 2.0],
                    "offset": [0.5, 0.0], "control": [[1, 0.5], [0.2, 1]], "tiling": "none"},
    "point": {"type": "point", "weight": 0.01, "center": [1, 2, 3], "c": 1.0, "d": 0.1},
    "line": {"type": "line", "weight": 0.01, "point": [1, 2, 3], "direction": [0, 1, 0], "length": 4.0,
             "c": 1.0, "d": 0.1, "name": "l", "enabled": False, "wind": 0.5},
    "sphere": {"type": "sphere", "weight": 0.01, "center": [1, 2, 3], "radius": 2.0, "c": 1.0, "d": 0.1},
    "height": {"type": "height", "weight": 0.01, "base": 1.0, "falloff": 0.1},
    "gaussian": {"type": "gaussian", "weight": 0.01, "center": [1, 2, 3], "sigma": 2.0},
}

TOP = {
    "format": "fogdesign", "version": 1, "name": "top", "fog_color": [0.5, 0.5, 0.5], "max_distance": 100.0,
    "sky_distance": 50.0, "start_distance": 1.0, "max_opacity": 0.9,
    "inscattering": {"color": [1, 1, 1], "strength": 0.5, "exponent": 4.0},
    "wind": {"velocity": [1, 0, 0], "keys": [{"t": 0, "velocity": [1, 0, 0]}, {"t": 2, "velocity": [0, 0, 1]}]},
    "animation": {"duration": 4.0, "loop": True, "tracks": [
        {"target": "/terms/0/weight", "interpolation": "smooth", "keys": [{"t": 0, "value": 0.01}, {"t": 2, "value": 0.02}]},
        {"target": "/fog_color", "keys": [{"t": 0, "value": [0.1, 0.2, 0.3]}]},
        {"target": "/terms/1/center", "interpolation": "step", "keys": [{"t": 1, "value": [0, 0, 0]}]}]},
    "terms": [{"type": "constant", "weight": 0.01}, BASES["gaussian"]],
}

EDGE = [
    None, True, False, 0, 1, -1, 0.0, -0.0, 1e-300, -1e-300, 0.5, 1.0000001, 2, 1e308, -1e308, 10 ** 400,
    float("nan"), float("inf"), float("-inf"), "", "x", "periodic", "x" * 1001, [], [0], [0, 0, 0], [1, 2],
    [1, 2, 3], [1, 2, 3, 4], [[1, 0, 0]], [[0, 0, 0]], [[1]], [[1, 2], [3]], [1] * 18, {}, {"a": 1},
    [None, 1, 2], [0.5, 0.5, 0.5], [1.5, 0, 0], "/terms/0/weight", "/wind", "terms/0",
]


def mutate(document, mutations):
    """``document`` with each ``[path, action, i]`` applied: action replace / delete / add, value ``EDGE[i]``."""
    doc = copy.deepcopy(document)
    for path, action, index in mutations:
        value = EDGE[index]
        if not path:
            doc = copy.deepcopy(value) if action == "replace" else doc
            continue
        parent = doc
        try:
            for key in path[:-1]:
                parent = parent[key]
            last = path[-1]
            if action == "replace":
                parent[last] = copy.deepcopy(value)
            elif action == "delete":
                del parent[last]
            elif action == "add" and isinstance(parent[last], dict):
                parent[last]["zz_" + str(value)[:5]] = copy.deepcopy(value)
            elif action == "add" and isinstance(parent[last], list):
                parent[last].append(copy.deepcopy(value))
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed this path
    return doc


def outcome(document):
    """What the loader makes of ``document``: its problems, or the saved text and the warnings."""
    try:
        design = fogcore.from_dict(document, "g.json")
    except fogcore.DesignError as error:
        return {"problems": error.problems}
    try:
        warnings = [str(w) for w in fogcore.validate(design)]
    except (OverflowError, ValueError) as error:  # recorded as it is (e.g. a sphere of radius 1e308)
        warnings = [f"raises {type(error).__name__}"]
    try:
        saved = fogcore.dumps(design)
    except ValueError as error:  # recorded as it is (e.g. an unknown field holding NaN)
        saved = f"raises {type(error).__name__}"
    return {"saved": digest(saved), "warnings": warnings}


def digest(text: str) -> str:
    """A short fingerprint of a saved text (the corpus holds thousands)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def cases():
    out = []
    for name, term in BASES.items():
        out.append({"base": name, "mutations": []})
        for path in paths(term):
            full = ("terms", 0) + path
            for action in ("delete", "add"):
                if path:
                    out.append({"base": name, "mutations": [[list(full), action, 12]]})
            for i in range(len(EDGE)):
                out.append({"base": name, "mutations": [[list(full), "replace", i]]})
    for path in paths(TOP):
        if path[:1] == ("terms",) and len(path) > 2:
            continue
        for i in range(len(EDGE)):
            out.append({"base": "top", "mutations": [[list(path), "replace", i]]})
        if path:
            out.append({"base": "top", "mutations": [[list(path), "delete", 0]]})
            out.append({"base": "top", "mutations": [[list(path), "add", 5]]})
    bad = EDGE.index("x")
    for name, term in BASES.items():  # two bad fields at once: the problems' order
        keys = list(term)
        for i, first in enumerate(keys):
            for second in keys[i + 1:]:
                out.append({"base": name, "mutations": [[["terms", 0, first], "replace", bad],
                                                        [["terms", 0, second], "replace", bad]]})
    keys = [k for k in TOP if k != "terms"]
    for i, first in enumerate(keys):
        for second in keys[i + 1:]:
            out.append({"base": "top", "mutations": [[[first], "replace", bad], [[second], "replace", bad]]})
    rng = random.Random(20261215)
    full_paths = [list(p) for p in paths(FULL) if p]
    for _ in range(400):
        muts = [[rng.choice(full_paths), rng.choice(["replace", "delete", "add"]), rng.randrange(len(EDGE))]
                for _ in range(rng.randint(1, 3))]
        out.append({"base": "full", "mutations": muts})
    return out


def base_documents():
    docs = {name: {"format": "fogdesign", "version": 1, "terms": [term]} for name, term in BASES.items()}
    docs["top"] = TOP
    docs["full"] = FULL
    return docs


def main():
    docs = base_documents()
    records = []
    for case in cases():
        document = mutate(docs[case["base"]], case["mutations"])
        records.append({**case, **outcome(document)})
    lines = [json.dumps({"bases": docs})] + [json.dumps(r) for r in records]
    (HERE / "loader_golden.jsonl").write_text("\n".join(lines) + "\n")
    refused = sum("problems" in r for r in records)
    print(f"{len(records)} documents, {refused} refused, {len(records) - refused} loaded")


if __name__ == "__main__":
    main()
