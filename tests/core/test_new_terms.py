"""A new term added to a design with fog keeps its look; added to an empty design it is a clear fog.

A user trial added a term (Terms > Add...) to a preset fitted to the scene and the viewport went
white: each family's default weight gives the term alone a visibility about the scene's width,
whatever fog was there. ``fogcore.new_terms.new_term`` scales it to a share of the design's fog
along the default view's rays."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh

from fogcore.design import FogDesign
from fogcore.terms import Constant, Height
from fogcore.validation import density_lower_bound
from fogcore.families import FAMILIES, family
from fogcore.new_terms import SHARE, new_term, view_rays
from fogcore.presets import PRESETS, instantiate
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]

FLOOR = 0.7
"""The default view's mean transmittance with the new term, at least this share of it without."""


@pytest.fixture(scope="module", params=["countryside", "50 m mesh"])
def scene(request, tmp_path_factory):
    if request.param == "countryside":
        return load_scene(ROOT / "scenes" / "countryside.json")
    mesh = tmp_path_factory.mktemp("site") / "site.glb"
    trimesh.util.concatenate([trimesh.creation.box(extents=(50, 0.2, 50)),
                              trimesh.creation.box(extents=(4, 12, 4))]).export(mesh)
    return load_scene(mesh)


def _family_default(kind, bounds):
    low, high = (np.asarray(b, dtype=np.float64) for b in bounds)
    return family(kind).new_term((low + high) / 2, float(np.max(high - low)))


@pytest.mark.parametrize("kind", FAMILIES)
def test_a_new_term_over_each_preset_keeps_the_default_view_from_washing_out(scene, kind):
    eye = scene.camera().eye
    origins, ends = view_rays(scene.bounds, eye)
    for name in PRESETS:
        design = instantiate(name, scene.bounds, eye)
        before = design.transmittance(origins, ends)
        typical = np.median(design.optical_depth(origins, ends))
        added = replace(design, terms=design.terms + (new_term(kind, scene.bounds, design, eye),))
        after = added.transmittance(origins, ends)
        assert after.mean() >= FLOOR * before.mean(), name
        assert np.all(after >= before * np.exp(-SHARE * typical) * (1 - 1e-3)), name   # no ray loses more
        assert density_lower_bound(added) >= 0, name     # no new term makes the density negative anywhere
        shown = np.max(added.optical_depth(origins, ends) - design.optical_depth(origins, ends))
        floor = density_lower_bound(design)
        if kind == "cosine" and added.terms[-1].weight >= floor * (1 - 1e-3):
            continue                         # a ripple as deep as the haze allows: its optical depth cancels
        assert shown > 0.03, name            # and it shows: 3 % less light along some ray (max_opacity aside)


GROUND = Height(weight=0.02, base=0.0, falloff=0.15)


@pytest.mark.parametrize("terms, weight", [
    ((Constant(weight=1e-5), GROUND), 1e-5),                  # a faint haze under ground fog: as deep as the haze
    ((Constant(weight=1.23456e-5), GROUND), 1.234e-5),        # rounded down, never past it
    ((GROUND,), None),                                        # no floor: any ripple dips below 0
])
def test_a_new_cosine_keeps_a_hazes_density_non_negative(scene, terms, weight):
    """A cosine added to a fitted preset was 5 to 10 times its haze (its optical depth cancels along long
    rays, so the share rule did not scale it down): the editor at once said the density may go negative. Over
    a design with a floor above 0 it dips at most to 0; over one with no floor it keeps the share rule."""
    eye = scene.camera().eye
    design = FogDesign(terms=terms)
    term = new_term("cosine", scene.bounds, design, eye)
    if weight is None:
        assert term.weight > 0 and density_lower_bound(replace(design, terms=terms + (term,))) < 0
    else:
        assert term.weight == weight
        assert density_lower_bound(replace(design, terms=terms + (term,))) >= 0


@pytest.mark.parametrize("kind", FAMILIES)
def test_a_new_term_in_an_empty_design_is_the_familys_clear_fog(scene, kind):
    eye = scene.camera().eye
    term = new_term(kind, scene.bounds, FogDesign(), eye)
    assert term == _family_default(kind, scene.bounds)
    if kind != "cosine":          # a cosine alone is half negative: no fog of its own, a ripple of others'
        origins, ends = view_rays(scene.bounds, eye)
        assert FogDesign(terms=(term,)).transmittance(origins, ends).min() < 0.5


def test_a_term_already_fainter_than_the_share_keeps_its_weight(scene):
    eye = scene.camera().eye
    dense = instantiate("city-haze", scene.bounds, eye)
    dense = replace(dense, terms=tuple(replace(t, weight=t.weight * 100) for t in dense.terms))
    assert new_term("gaussian", scene.bounds, dense, eye) == _family_default("gaussian", scene.bounds)
