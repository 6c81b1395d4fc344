"""Open and close 20 editor windows in one process: every GL object a window made is released
when its context goes away, no closed window stays alive, and the memory stays flat.

The GL objects are counted for real (benchmarks/editor_windows.py records each object made
through a moderngl context and counts it until its release()); the figures are printed.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _bench():
    spec = importlib.util.spec_from_file_location("editor_windows", ROOT / "benchmarks" / "editor_windows.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.needs_renderer
def test_twenty_windows_release_their_gl_objects_and_memory(qapp, capsys):
    bench = _bench()
    rows = bench.open_and_close(20)
    with capsys.disabled():
        print("\n" + bench.report(rows))
    assert all(r["made"] >= 20 for r in rows)      # the count saw the renderer's, gizmos' and preview's objects
    assert [r["alive"] for r in rows] == [0] * 20   # none left behind by any window
    assert [r["windows"] for r in rows] == [0] * 20
    # a window's fog targets, scene meshes and widgets are MiBs: kept, 15 windows would add tens of MiB
    assert bench.rss_growth(rows) < 15.0
