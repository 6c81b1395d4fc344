"""fit_to_scene in the real renderer: the transmittance image over a scene and over a copy of it
scaled by 1000 (the design fitted, the camera mapped the same way) is the same within 1/255."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fogcore
from fogcore.fit import SceneFit, fit_to_scene
from fogcore.presets import PRESETS, instantiate
from fogcore.render import RenderSettings
from fogcore.scene import Camera, SceneMesh

SIZE = (160, 100)


def mapped_scene(scene, fit: SceneFit):
    """``scene`` with its meshes, cameras and bounds moved by ``fit`` (uniform here; an independent copy)."""
    meshes = [SceneMesh(name=m.name, positions=fit.point(m.positions).astype(np.float32),
                        normals=m.normals, indices=m.indices, colors=m.colors, base_color=m.base_color,
                        uv=m.uv, texture=m.texture) for m in scene.meshes]
    s = fit.horizontal
    cameras = {name: Camera(eye=fit.point(c.eye), target=fit.point(c.target), up=c.up,
                            fov_y=c.fov_y, near=c.near * s, far=c.far * s) for name, c in scene.cameras.items()}
    return dataclasses.replace(scene, meshes=meshes, cameras=cameras, bounds=fit.point(scene.bounds))


def transmittance_image(renderer, scene, design, camera, t=0.0, method="texture"):
    renderer.set_scene(scene)
    renderer.set_design(design)
    renderer.render(scene.camera(camera), SIZE, RenderSettings(method=method, view="transmittance",
                                                              fog_size=SIZE), t=t)
    return renderer.read_image().astype(int)


@pytest.mark.parametrize("design_name, camera, t", [("fig10-bridge-wind.json", "bridge", 7.5),
                                                    ("mix16.json", "default", 0.0),
                                                    ("preset:sea-fog-bank", "valley", 20.0),
                                                    ("preset:valley-morning-mist", "house", 3.0)])
def test_transmittance_image_is_unchanged_over_a_1000_times_larger_scene(renderer, countryside, design_name,
                                                                         camera, t):
    from conftest import SCENES

    design = (instantiate(design_name[7:]) if design_name.startswith("preset:")
              else fogcore.load(SCENES / design_name))
    big_bounds = (countryside.bounds - countryside.bounds[0]) * 1000.0 + (2.0e5, -50.0, -3.0e5)
    big = mapped_scene(countryside, SceneFit.between(countryside.bounds, big_bounds))
    before = transmittance_image(renderer, countryside, design, camera, t)
    after = transmittance_image(renderer, big, fit_to_scene(design, countryside.bounds, big.bounds), camera, t)
    assert before.std() > 10, "the fog must vary over the image for the comparison to mean something"
    assert np.abs(after - before).max() <= 1


def test_the_unfitted_design_over_the_large_scene_differs(renderer, countryside):
    """The comparison above can fail: without the fit the fog over the large scene is another image."""
    design = instantiate("valley-morning-mist")
    big = mapped_scene(countryside, SceneFit.between(countryside.bounds, countryside.bounds * 1000.0))
    before = transmittance_image(renderer, countryside, design, "default")
    after = transmittance_image(renderer, big, design, "default")
    assert np.abs(after - before).max() > 50


@pytest.mark.parametrize("name", list(PRESETS))
def test_every_preset_shows_fog_but_not_a_white_wall(renderer, countryside, name):
    """Over the scene it is authored for, from the default camera: some of the image well hidden,
    some of it well seen (grey level = transmittance * 255)."""
    f = transmittance_image(renderer, countryside, instantiate(name, countryside.bounds), "default")[..., 0]
    assert np.percentile(f, 90) > 0.45 * 255, "a white wall"
    assert np.percentile(f, 10) < 0.75 * 255, "hardly any fog"

