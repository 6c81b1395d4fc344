"""The checks both bounds sweeps run (``test_field_bounds.py`` over the terms' fields,
``test_design_field_bounds.py`` over the design's own): a huge value is one line of
``fogdesign validate``, a value at its bound goes through everything a design goes through."""
import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np

import fogcore
from fogcore import io, validation
from fogcore.cli import main
from fogcore.design import FogDesign
from fogcore.families import COMMON_FIELDS, FAMILIES
from fogcore.shader.glsl import FogShader
from fogcore.wind import Wind

HUGE = (1e308, -1e308)

NUMERIC_KINDS = ("number", "vec3", "per_axis", "control")
#: (family, Field) of every number a term holds, and their test ids
TERM_FIELDS = [(kind, f) for kind, record in FAMILIES.items() for f in COMMON_FIELDS + record.fields
               if f.kind in NUMERIC_KINDS]
TERM_IDS = [f"{kind}.{f.name}" for kind, f in TERM_FIELDS]


def term_document(kind: str, field, value: float, everywhere: bool = True) -> dict:
    """A one-term design of ``kind`` (its new-term defaults, a steady wind) with ``field`` set to ``value``
    everywhere it holds a number (each component, each control value), or only in its first one."""
    term = FAMILIES[kind].new_term(np.zeros(3), 100.0)
    doc = io.to_dict(FogDesign(terms=(term,), wind=Wind(velocity=(1.0, 0.0, 0.5))))
    raw = doc["terms"][0]
    if field.kind == "vec3":
        raw[field.name] = [value] * 3 if everywhere else [value, 0.0, 0.0]
    elif field.kind == "control":
        control = np.array(raw["control"], dtype=np.float64)
        control.flat[:control.size if everywhere else 1] = value
        raw[field.name] = control.tolist()
    else:
        raw[field.name] = value
    return doc


def write(tmp_path, name: str, doc: dict) -> Path:
    """``doc`` as ``tmp_path/<name>.json`` (a name's '/' and '[]' made file-safe)."""
    path = tmp_path / f"{name.replace('/', '_').replace('[]', '')}.json"
    path.write_text(json.dumps(doc), "utf-8")
    return path


def assert_validate_refuses(files: dict) -> None:
    """One ``fogdesign validate`` over ``files`` (path -> (JSON Pointer, Field, value)): exit 1, exactly
    one line per file, naming the file, the pointer of the value (its first component for a list) and
    the bound it crosses; no traceback."""
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "validate", *map(str, files)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 1 and result.stdout == "", result.stdout
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == len(files), result.stderr
    for path, line in zip(files, lines):
        pointer, f, value = files[path]
        first = {"vec3": "/0", "control": "/0"}.get(f.kind, "")
        assert line.startswith(f"{path}: {pointer}{first}: "), line
        low = f"it must be {'>' if f.low_open else '>='} {f.low:g}"
        bound = f"it must be <= {f.high:g}" if value > 0 else low
        assert line.endswith(f"is out of range; {bound}"), line


def assert_packs_exports_and_bakes(path, tmp_path, capsys, times) -> None:
    """The design at ``path`` validates, packs finite float32 uniforms at each of ``times`` (no overflow
    warning), exports in the four shader formats and bakes a volume at those times."""
    design = fogcore.load(path)
    validation.validate(design)
    assert main(["validate", str(path)]) == 0
    shader = FogShader.from_design(design)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        for t in times:
            uniforms = shader.uniforms(design, t, sun_direction=(0.0, 1.0, 0.0), origin=(5.0, 2.0, -3.0))
            for name, uniform in uniforms.items():
                assert np.isfinite(np.asarray(uniform, dtype=np.float32)).all(), (name, t, uniform)
    for fmt in ("glsl", "hlsl", "wgsl", "godot"):
        assert main(["export", fmt, str(path), "--out", str(tmp_path / f"fog.{fmt}")]) == 0, capsys.readouterr().err
    assert main(["export", "volume", str(path), "--out", str(tmp_path / "volume"), "--resolution", "4",
                 "--time=" + ",".join(f"{t:g}" for t in times), "--bounds=-20,-20,-20,20,20,20"]) == 0, \
        capsys.readouterr().err
    assert "Traceback" not in capsys.readouterr().err
