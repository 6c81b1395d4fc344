"""Every number a design holds outside its terms is bounded by its field description too.

The terms' fields are swept by ``test_field_bounds.py``; this sweeps the design's own
(:mod:`fogcore.format_fields`): the distances, the fog colour and opacity, the glow, the wind's
velocity and its keys' times and velocities, the animation's duration and its keys' times. A finite
but huge value (1e308) used to load and make the float32 uniforms inf and the wind's displacement
overflow; now ``fogdesign validate`` refuses it in one line naming the file, the JSON Pointer and the
allowed range, and a design at the bounds validates, packs finite uniforms, exports in the four shader
formats, bakes a volume and renders. A track key's value is bounded by the field it animates.
"""
import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import fogcore
from bounds_checks import HUGE, assert_packs_exports_and_bakes, assert_validate_refuses, write
from fogcore.cli import main
from fogcore.format_fields import (ANIMATION, INSCATTERING, MAX_LENGTH, MAX_SPEED, MAX_TIME, TOP, TRACK_KEY, WIND,
                                   WIND_KEY)
from fogcore.wind import Wind, WindKey

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "countryside.json"
NUMERIC_KINDS = ("number", "vec3")

BASE = {
    "format": "fogdesign", "version": 1, "fog_color": [0.7, 0.72, 0.75], "max_distance": 400.0,
    "sky_distance": 300.0, "start_distance": 1.0, "max_opacity": 0.95,
    "inscattering": {"color": [1.0, 0.9, 0.7], "strength": 0.5, "exponent": 8.0},
    "wind": {"velocity": [1.0, 0.0, 0.5],
             "keys": [{"t": 0.0, "velocity": [1.0, 0.0, 0.0]}, {"t": 2.0, "velocity": [0.0, 0.0, 1.0]}]},
    "animation": {"duration": 4.0, "loop": False, "tracks": [
        {"target": "/fog_color", "keys": [{"t": 0.0, "value": [0.7, 0.72, 0.75]}, {"t": 2.0, "value": [0.5, 0.5, 0.5]}]}]},
    "terms": [{"type": "constant", "weight": 0.002},
              {"type": "sphere", "weight": 0.02, "center": [0.0, 2.0, -20.0], "radius": 15.0,
               "c": 1.0, "d": 0.02}],
}


def _places():
    """(JSON Pointer of the object, pointer of its last key, Field) for every numeric design-level field.

    Key lists: a key's time is set in the last key for an upper value and in the first for a lower one,
    so that the keys stay in increasing time."""
    for section, where in ((TOP, ""), (INSCATTERING, "/inscattering"), (WIND, "/wind"), (ANIMATION, "/animation"),
                           (WIND_KEY, "/wind/keys/{}"), (TRACK_KEY, "/animation/tracks/0/keys/{}")):
        for f in section.fields:
            if f.kind in NUMERIC_KINDS:
                yield where, f


PLACES = list(_places())
IDS = [f"{where.replace('/{}', '[]') or '/'}{f.name}" for where, f in PLACES]


def pointer(where: str, f, value: float) -> str:
    """The JSON Pointer of the field ``f`` set to ``value`` in the object ``where`` of :data:`BASE`."""
    return f"{where.format(1 if value > 0 else 0)}/{f.name}"


def document(where: str, f, value: float, everywhere: bool = True) -> dict:
    """:data:`BASE` with ``f`` (of the object at ``where``) set to ``value``: every component of a vec3,
    or only the first."""
    doc = json.loads(json.dumps(BASE))
    node = doc
    for token in pointer(where, f, value).split("/")[1:-1]:
        node = node[int(token) if token.isdigit() else token]
    node[f.name] = ([value] * 3 if everywhere else [value, 0.0, 0.0]) if f.kind == "vec3" else value
    return doc


def test_every_number_of_the_design_has_finite_bounds():
    for (where, f), name in zip(PLACES, IDS):
        assert f.low is not None and f.high is not None, f"{name}: give it low and high"
        assert np.isfinite([f.low, f.high]).all() and f.low < f.high, name


def test_the_wind_moves_a_term_at_most_a_length_within_the_bounds():
    assert MAX_SPEED * MAX_TIME <= MAX_LENGTH


def test_validate_refuses_huge_values_in_one_line_each(tmp_path):
    """One ``fogdesign validate`` over a file per field and sign: one line per file (bounds_checks)."""
    files = {}
    for (where, f), name in zip(PLACES, IDS):
        for value in HUGE:
            doc = document(where, f, value, everywhere=False)
            files[write(tmp_path, f"{name}{value:+g}", doc)] = pointer(where, f, value), f, value
    assert_validate_refuses(files)


@pytest.mark.parametrize("target, value, bound", [
    ("/max_distance", 1e308, "it must be <= 1e+09"),
    ("/fog_color", [0.5, 2.0, 0.5], "it must be <= 1"),
    ("/terms/1/radius", 1e10, "it must be <= 1e+09"),
    ("/inscattering/strength", -1.0, "it must be >= 0"),
])
def test_a_track_value_beyond_its_targets_bound_is_refused_in_one_line(tmp_path, target, value, bound):
    doc = json.loads(json.dumps(BASE))
    current = fogcore.io.to_dict(fogcore.io.from_dict(doc), complete=True)
    for token in target.split("/")[1:]:
        current = current[int(token) if token.isdigit() else token]
    doc["animation"]["tracks"].append({"target": target, "keys": [{"t": 0.0, "value": current},
                                                                  {"t": 1.0, "value": value}]})
    path = write(tmp_path, "track", doc)
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "validate", str(path)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"{path}: /animation/tracks/1/keys/1/value: gives {target} a value the design "
                               "refuses: "), lines[0]
    assert lines[0].endswith(f"is out of range; {bound}"), lines[0]


@pytest.mark.parametrize("v", [MAX_SPEED, -MAX_SPEED])
def test_the_wind_displacement_stays_finite_within_the_bounds(v):
    """D(t) for t within the keys' times and velocities within theirs: finite, no overflow warning."""
    steady = Wind(velocity=(v, -v, v))
    keyed = Wind(keys=(WindKey(-MAX_TIME, (v, v, -v)), WindKey(0.0, (-v, v, v)), WindKey(MAX_TIME, (v, -v, v))))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        for wind in (steady, keyed):
            for t in (-MAX_TIME, -1.0, 0.0, 0.5, MAX_TIME):
                d = wind.displacement(t)
                assert np.isfinite(d).all() and np.abs(d).max() <= MAX_LENGTH, (wind, t, d)


def _at_bounds():
    for (where, f), name in zip(PLACES, IDS):
        yield pytest.param(where, f, f.high, id=f"{name}=high")
        if not f.low_open:
            yield pytest.param(where, f, f.low, id=f"{name}=low")


@pytest.mark.parametrize("where, field, value", list(_at_bounds()))
def test_a_value_at_its_bound_validates_packs_exports_and_bakes(tmp_path, capsys, where, field, value):
    path = write(tmp_path, "edge", document(where, field, value))
    assert_packs_exports_and_bakes(path, tmp_path, capsys, (-MAX_TIME, 0.0, 3.0, MAX_TIME))


def _all_at(end: str) -> dict:
    """:data:`BASE` with every design-level number at its upper bound (``end="high"``) or its lower
    one where that is allowed, the wind's keys at the extreme times and speeds."""
    doc = json.loads(json.dumps(BASE))
    for where, f in PLACES:
        if "{}" in where:
            continue
        value = f.high if end == "high" or f.low_open else f.low
        node = doc
        for token in where.split("/")[1:]:
            node = node[token]
        node[f.name] = [value] * 3 if f.kind == "vec3" else value
    v = MAX_SPEED if end == "high" else -MAX_SPEED
    doc["wind"]["keys"] = [{"t": -MAX_TIME, "velocity": [v, -v, v]}, {"t": MAX_TIME, "velocity": [-v, v, v]}]
    doc["animation"]["tracks"][0]["keys"][0]["t"] = -MAX_TIME
    doc["animation"]["tracks"][0]["keys"][1]["t"] = MAX_TIME
    return doc


@pytest.mark.parametrize("end", ["high", "low"])
def test_a_design_at_all_its_bounds_renders_exports_and_bakes(tmp_path, capsys, end):
    """Everything at once at its bound: it exports and bakes, and ``fogdesign render`` (EGL) draws it at the
    extreme times with finite fog (the --aux arrays, within 1 - max_opacity .. 1) and an image."""
    path = write(tmp_path, f"all-{end}", _all_at(end))
    assert_packs_exports_and_bakes(path, tmp_path, capsys, (-MAX_TIME, 0.0, MAX_TIME))
    for t in (-MAX_TIME, MAX_TIME):
        out, aux = tmp_path / f"frame{t:+g}.png", tmp_path / f"aux{t:+g}"
        assert main(["render", str(path), "--scene", str(SCENE), "--size", "64x48", "--fog-size", "32x24",
                     f"--time={t:g}", "--out", str(out), "--aux", str(aux)]) == 0, capsys.readouterr().err
        assert out.stat().st_size > 0
        transmittance = np.load(aux / "fog_transmittance.npy")
        assert np.isfinite(np.load(aux / "eye.npy")).all() and np.isfinite(transmittance).all(), t
        # f never falls below 1 - max_opacity: 0 at the high end, 1 (no fog at all) at the low one.
        assert transmittance.min() >= 1.0 - _all_at(end)["max_opacity"] - 1e-3 and transmittance.max() <= 1.0 + 1e-3
        world = np.load(aux / "fog_world.npy")  # NaN where the ray hits nothing
        assert np.isfinite(world).any() and not np.isinf(world).any(), t
