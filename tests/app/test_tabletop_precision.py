"""Positions and lengths in the inspector (and the fog settings' distances, the slice box) follow the
scene's size: on a 20 cm tabletop a centre stopped at 1 mm, its arrows moved it 10 cm a click, and
the sky distance was set in whole centimetres."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import trimesh

from app.camera import length_precision
from fogcore.scene import load_scene

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.mark.parametrize("diagonal, decimals, step", [(0.287, 4, 0.002), (285.6, 1, 0.1), (5e4, 0, 0.1),
                                                       (2.0, 3, 0.01), (1.1, 3, 0.005), (0.0, 0, 0.1)])
def test_length_precision_shows_a_thousandth_of_the_scene(diagonal, decimals, step):
    high = np.full(3, diagonal / np.sqrt(3))
    assert length_precision(np.zeros(3), high) == (decimals, pytest.approx(step))


def _tabletop(tmp_path):
    path = tmp_path / "table.glb"
    trimesh.creation.box(extents=(0.2, 0.02, 0.12)).export(path)
    return load_scene(path), str(path)


def test_a_tabletop_scene_gives_the_inspector_and_the_fog_settings_fine_boxes(window, tmp_path):
    doc, inspector, panel = window.document, window.inspector, window.global_panel
    steps = doc.undo_stack.count()
    window.view.set_scene(*_tabletop(tmp_path))
    assert doc.undo_stack.count() == steps                      # the boxes changed, not the design
    doc.select(4)                                                # the sample's point
    centre = inspector.current_editor().fields["center"]
    assert [s.decimals() for s in centre.spins] == [4, 4, 4]
    assert centre.spins[0].singleStep() == pytest.approx(0.001)            # (a 0.23 m diagonal)
    centre.spins[0].setValue(0.0123)                             # as typed: kept to the 0.1 mm
    assert doc.design.terms[4].center[0] == pytest.approx(0.0123, abs=1e-12)
    assert inspector.current_editor().derived[0][1].spin.decimals() == 4    # the half-density radius
    doc.select(2)                                                # the cosine
    assert inspector.current_editor().fields["wavelength"].spin.decimals() == 4
    doc.select(1)                                                # the height fog: its base is a height
    assert inspector.current_editor().fields["base"].spin.decimals() == 4
    assert inspector.current_editor().fields["falloff"].spin.decimals() == 5  # not a length: its own
    assert panel.sky_distance.spin.decimals() == 4 and window.slice_value.decimals() == 4

    window.view.set_scene(load_scene(SCENES / "countryside.json"), str(SCENES / "countryside.json"))
    assert [s.decimals() for s in inspector.editors["point"].fields["center"].spins] == [3, 3, 3]
    assert inspector.editors["height"].fields["base"].spin.decimals() == 2     # the registry's own
    assert panel.sky_distance.spin.decimals() == 2 and window.slice_value.decimals() == 2


def test_finer_boxes_show_the_design_s_own_values_not_the_coarse_boxes_rounding(window, tmp_path):
    """Opening a tabletop scene showed a 0.28713 m max distance as 0.2900 m and a 0.012345 m base as
    0.0100 m: the boxes took their own rounded text to the finer decimals, not the design's value."""
    doc, panel = window.document, window.global_panel
    doc.set_fields("max distance", max_distance=0.28713)
    doc.edit_term(1, base=0.012345)
    doc.select(1)                                                # the height fog
    window.view.set_render(view="density_slice", slice_value=0.01234)
    base = window.inspector.current_editor().fields["base"]
    assert panel.max_distance.spin.text() == "0.29 m" and base.spin.text() == "0.01 m"     # 2 decimals
    window.view.set_scene(*_tabletop(tmp_path))
    assert panel.max_distance.spin.text() == "0.2871 m" and base.spin.text() == "0.0123 m"
    assert window.slice_value.text() == "0.0123 m" and window.view.settings.slice_value == 0.01234
    assert doc.design.max_distance == 0.28713 and doc.design.terms[1].base == 0.012345


def test_the_visibility_and_wind_boxes_follow_the_scene_not_always_a_tabletop_s_decimals(window, tmp_path):
    """Over the valley the editor showed 'Set from visibility 2794.2857 m', 'Speed 1.2369 m/s' and the
    wind as 'x 1.2000': the 0.1 mm and mm/s a tabletop needs, on every scene. They follow the scene's
    size now (at least 1 decimal for a visibility, 2 for a speed) and keep the design's values."""
    doc, inspector, panel, wind = window.document, window.inspector, window.global_panel, window.wind_panel
    window.view.set_scene(load_scene(SCENES / "countryside.json"), str(SCENES / "countryside.json"))
    doc.set_fields("wind", wind=dataclasses.replace(doc.design.wind, velocity=(1.2345, 0.0, 0.5)))
    doc.select(2)
    visibility = inspector.common.visibility.spin
    assert visibility.decimals() == 1 and wind.speed.decimals() == 2 and wind.up.decimals() == 2
    assert [s.decimals() for s in panel.wind.spins] == [2, 2, 2]
    assert panel.wind.spins[0].text().startswith("x 1.23")
    steps = doc.undo_stack.count()
    window.view.set_scene(*_tabletop(tmp_path))
    assert doc.undo_stack.count() == steps                      # the boxes changed, not the design
    assert visibility.decimals() == 4 and wind.speed.decimals() == 4 and wind.up.decimals() == 4
    assert [s.decimals() for s in panel.wind.spins] == [4, 4, 4] and panel.wind.spins[0].singleStep() < 0.5
    assert panel.wind.spins[0].text().startswith("x 1.2345")    # the design's value, not 1.23's
    assert tuple(doc.design.wind.velocity) == (1.2345, 0.0, 0.5)
