"""The adaptive method (fogcore.adaptive) against the pixel method, on the CPU and on the GPU.

Stated bound: wherever the adaptive method interpolates, |f - f_pixel| <= ADAPTIVE_F_TOL = 1/255
(the tolerance 1/1024 of the cell test, plus what f's derivatives change over a few cells; see
fogcore.adaptive's bound), and it is exact (f_pixel) on every refined cell. Checked

* in float64 on the CPU (``fogcore.reference.adaptive_from_depth`` over the GPU's depth map) for
  every term family of the reference tests and the figure designs, on the default and on random
  cameras, at image sizes that are and are not multiples of the step, and for steps 2, 4 and 8
  (at sizes where the lattice resolves the fog: see fogcore.adaptive on aliasing);
* on the GPU: the adaptive method's images (final and transmittance views, 8-bit) against the pixel
  method's within one level more than rounding allows (ADAPTIVE_LEVELS), and its refined cells against
  the CPU's (the same rule in float32: they may differ only in cells at the threshold).
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest

from fogcore import adaptive
from fogcore.reference import adaptive_from_depth
from fogcore.render import RenderSettings
from fogcore.render.renderer import refined_runs

from test_reference import DESIGNS, random_camera

ADAPTIVE_F_TOL = 1.0 / 255.0
ADAPTIVE_LEVELS = 2      # 8-bit levels between adaptive and pixel images (1 for f, 1 for rounding)
SIZES = [(320, 240), (301, 229)]


def cpu_adaptive(renderer, camera, size, d, step=4, t=0.0):
    renderer.render(camera, size, RenderSettings(adaptive_lattice="always", method="adaptive", adaptive_step=step), t=t)
    frame = renderer.frame
    return adaptive_from_depth(d, renderer.read_depth(), frame.inv_view_proj, frame.eye, t=t, step=step)


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_adaptive_is_within_its_bound_of_the_pixel_method_on_the_cpu(renderer, countryside, name):
    d = DESIGNS[name]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    for k, size in enumerate(SIZES):
        cam = random_camera(countryside, rng) if k else countryside.camera()
        ref = cpu_adaptive(renderer, cam, size, d, t=1.5 * k)
        err = np.abs(ref["transmittance"] - ref["exact"])
        assert err.max() <= ADAPTIVE_F_TOL, f"{name} {size}: max |f - f_pixel| = {err.max() * 255:.2f} / 255"
        assert (err[~ref["keep"]] == 0).all()


@pytest.mark.parametrize("step", [2, 8])
def test_every_step_keeps_the_bound(renderer, countryside, step):
    renderer.set_scene(countryside)
    for name in ("fig6-cosine-layers", "mix16"):
        renderer.set_design(DESIGNS[name])
        ref = cpu_adaptive(renderer, countryside.camera(), (320, 240), DESIGNS[name], step=step)
        err = np.abs(ref["transmittance"] - ref["exact"])
        assert err.max() <= ADAPTIVE_F_TOL, f"{name} step {step}: {err.max() * 255:.2f} / 255"


def test_the_cell_test_is_what_keeps_the_bound(renderer, countryside):
    """Without refinement (every cell interpolated) the same frames are far off: the test matters."""
    d = DESIGNS["fig8-point-potentials"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    ref = cpu_adaptive(renderer, countryside.camera(), (160, 120), d)
    exact = ref["exact"][::-1]
    xs, ys = adaptive.lattice_pixels(160, 4), adaptive.lattice_pixels(120, 4)
    plain = adaptive.interpolate(exact[np.ix_(ys, xs)], (160, 120), 4)
    assert np.abs(plain - exact).max() > 5 * ADAPTIVE_F_TOL
    assert 0.0 < ref["refined"].mean() < 0.5


@pytest.mark.parametrize("name", ["all-terms-windy", "fig6-cosine-layers", "fig7-polynomials",
                                  "fig8-point-potentials", "mix16", "limits"])
def test_gpu_adaptive_images_match_the_pixel_method(renderer, countryside, name):
    d = DESIGNS[name]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    rng = np.random.default_rng(zlib.crc32(name.encode()) + 1)
    for k, size in enumerate([(200, 150), (133, 101)]):
        cam = random_camera(countryside, rng) if k else countryside.camera()
        for view in ("final", "transmittance"):
            images = {}
            for method in ("pixel", "adaptive"):
                renderer.render(cam, size, RenderSettings(adaptive_lattice="always", method=method, view=view), t=k)
                images[method] = renderer.read_image().astype(int)
            diff = np.abs(images["pixel"] - images["adaptive"]).max()
            assert diff <= ADAPTIVE_LEVELS, f"{name} {size} {view}: {diff} levels"


def test_gpu_refines_the_cells_the_cpu_rule_refines(renderer, countryside):
    d = DESIGNS["mix16"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    size = (160, 120)
    ref = cpu_adaptive(renderer, countryside.camera(), size, d)
    gpu = np.frombuffer(renderer._cells[0].read(alignment=1), dtype=np.uint8).reshape(ref["refined"].shape)[::-1] > 127
    assert gpu.mean() == pytest.approx(renderer.last_refined)
    agree = (gpu == ref["refined"]).mean()
    assert agree >= 0.98, f"GPU and CPU refine different cells ({1 - agree:.1%})"
    assert 0.0 < gpu.mean() < 0.6


def test_a_sharp_glow_towards_the_sun_is_refined_not_interpolated(renderer, countryside):
    """A sun disc in the fog (in-scattering exponent 10000, strength 2, the camera looking at the
    sun): f is smooth there, so a cell test on f alone kept the cells across the glow's peak, and the
    interpolated C_fog was 7 levels of 255 off the pixel method. The test covers C_fog's curvature,
    on the GPU and in the CPU rule alike."""
    import fogcore
    from fogcore.scene import Camera

    raw = fogcore.to_dict(DESIGNS["mix16"])
    raw["inscattering"] = {"color": [1.0, 0.9, 0.7], "strength": 2.0, "exponent": 10000.0}
    d = fogcore.from_dict(raw)
    sun = np.asarray(countryside.sun.direction, dtype=np.float64)
    sun /= np.linalg.norm(sun)
    base = countryside.camera()
    cam = Camera(eye=base.eye, target=base.eye + 100.0 * sun, fov_y=base.fov_y, near=base.near, far=base.far)
    renderer.set_scene(countryside)
    renderer.set_design(d)
    size = (320, 240)
    images = {}
    for method in ("pixel", "adaptive"):
        renderer.render(cam, size, RenderSettings(adaptive_lattice="always", method=method))
        images[method] = renderer.read_image().astype(int)
    diff = np.abs(images["pixel"] - images["adaptive"]).max()
    assert diff <= ADAPTIVE_LEVELS, f"{diff} levels off the pixel method around the glow"
    gpu = np.frombuffer(renderer._cells[0].read(alignment=1), dtype=np.uint8) > 127
    frame = renderer.frame
    ref = adaptive_from_depth(d, renderer.read_depth(), frame.inv_view_proj, frame.eye, sun=sun)
    gpu = gpu.reshape(ref["refined"].shape)[::-1]
    assert ref["refined"].any() and (gpu == ref["refined"]).mean() >= 0.98
    without_glow = adaptive_from_depth(d, renderer.read_depth(), frame.inv_view_proj, frame.eye)
    assert ref["refined"].sum() > without_glow["refined"].sum()      # the glow's cells


@pytest.mark.parametrize("step, size", [(4, (301, 229)), (2, (160, 121)), (8, (203, 150))])
def test_the_cell_pass_reads_the_depths_by_gathers_as_by_single_fetches(ctx, renderer, countryside, monkeypatch,
                                                                       step, size):
    """The cell pass reads 2 x 2 pixels' 1 / depth a fetch (textureGather, GL_ARB_gpu_shader5: a
    quarter of the fetches, 27 % of the pass at 1280x720 on llvmpipe). It refines exactly the cells the
    one-pixel-a-fetch loop (FOG_CELLS_FETCH) refines, at the image's edges too (sizes that are not
    multiples of the step: the colour texture's clamp to edge stands in for min(.., edge))."""
    assert "GL_ARB_gpu_shader5" in ctx.extensions        # else the pass falls back to the loop
    d = DESIGNS["mix16"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    flags = {}
    program = renderer.fog.program
    for fetch in (False, True):
        monkeypatch.setattr(renderer.fog, "program", lambda kind, defines, fetch=fetch: program(
            kind, dict(defines, FOG_CELLS_FETCH=True) if fetch and kind == "cells" else defines))
        renderer.render(random_camera(countryside, np.random.default_rng(7)), size,
                        RenderSettings(adaptive_lattice="always", method="adaptive", adaptive_step=step))
        flags[fetch] = np.frombuffer(renderer._cells[0].read(alignment=1), dtype=np.uint8).copy()
    assert 0 < (flags[False] > 127).mean() < 1
    assert np.array_equal(flags[False], flags[True])


def test_the_lattice_pass_is_the_exact_f_at_its_nodes(renderer, countryside):
    """Nodes inside the image hold the pixel method's f; the last one (beyond the edge here) its own ray's."""
    d = DESIGNS["all-terms-windy"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    ref = cpu_adaptive(renderer, countryside.camera(), (61, 47), d, t=2.0)
    lattice = renderer.read_aux()["fog_transmittance"].astype(np.float64)
    assert lattice.shape == ref["lattice"].shape == (13, 17)
    assert np.abs(lattice - ref["lattice"]).max() <= 2e-4
    inside = ref["exact"][::-1][np.ix_(4 * np.arange(12), 4 * np.arange(16))]   # nodes at pixels <= (60, 46)
    assert np.array_equal(ref["lattice"][::-1][:12, :16], inside)


@pytest.mark.parametrize("size", [(1, 1), (2, 3), (5, 4), (9, 17)])
def test_tiny_images(renderer, countryside, size):
    d = DESIGNS["mix16"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    images = {}
    for method in ("pixel", "adaptive"):
        renderer.render(countryside.camera(), size, RenderSettings(adaptive_lattice="always", method=method, view="transmittance"))
        images[method] = renderer.read_image().astype(int)
    assert np.abs(images["pixel"] - images["adaptive"]).max() <= ADAPTIVE_LEVELS


def test_the_framebuffer_argument_gets_the_adaptive_image(ctx, renderer, countryside):
    renderer.set_scene(countryside)
    renderer.set_design(DESIGNS["fig8-point-potentials"])
    settings = RenderSettings(adaptive_lattice="always", method="adaptive")
    renderer.render(countryside.camera(), (64, 48), settings)
    own = renderer.read_image()
    colour = ctx.renderbuffer((64, 48), 4)
    fbo = ctx.framebuffer([colour])
    try:
        renderer.render(countryside.camera(), (64, 48), settings, framebuffer=fbo)
        theirs = np.frombuffer(fbo.read(components=3, alignment=1), dtype=np.uint8).reshape(48, 64, 3)[::-1]
        assert (theirs == own).all()
    finally:
        renderer.ctx.detect_framebuffer(0).use()
        fbo.release()
        colour.release()


def test_lattice_geometry():
    assert adaptive.lattice_size((800, 600), 4) == (201, 151)
    assert adaptive.lattice_size((1, 1), 4) == (2, 2)
    assert adaptive.lattice_size((9, 8), 4) == (4, 3)        # (the last node always beyond the last pixel)
    assert list(adaptive.lattice_pixels(10, 4)) == [0, 4, 8, 9]
    i0, i1, t = adaptive.cells(10, 4)
    assert list(i0) == [0, 0, 0, 0, 1, 1, 1, 1, 2, 2]
    assert list(i1) == [1, 1, 1, 1, 2, 2, 2, 2, 3, 3]
    assert list(adaptive.lattice_pixels(9, 4)) == [0, 4, 8, 8]
    assert t[9] == 0.25 and t[8] == 0.0 and t[5] == 0.25      # (the last node, 12, lies beyond the image)
    # bilinear interpolation between the nodes' positions reproduces an affine function exactly
    xs, ys = 4 * np.arange(4), 4 * np.arange(3)
    affine = lambda x, y: 0.3 + 0.01 * x - 0.02 * y
    lattice = affine(xs[None, :], ys[:, None])
    px, py = np.meshgrid(np.arange(10), np.arange(7))
    assert np.allclose(adaptive.interpolate(lattice, (10, 7), 4), affine(px, py))


def test_cell_test_refines_edges_and_curvature():
    f = np.full((4, 5), 0.5)
    g = np.full((4, 5), 0.1)
    assert adaptive.cell_test(f, g, 1e-3).all()      # True: smooth
    g[1, 2] = 0.0                                    # a sky sample: its four cells are refined
    assert adaptive.cell_test(f, g, 1e-3).sum() == 12 - 4
    g[1, 2] = 0.1
    f[2, 2] = 0.6                                    # a bump: curvature at it and its neighbours
    smooth = adaptive.cell_test(f, g, 1e-3)
    assert not smooth[1:3, 1:3].any() and smooth[0, 3]
    ramp = np.add.outer(np.zeros(4), 0.1 * np.arange(5))   # steep but linear: the curvature test keeps it
    assert adaptive.cell_test(ramp, g, 1e-3)[:, 1:3].all()


def test_refined_runs():
    flags = np.array([[0, 1, 1, 0, 1], [1, 1, 1, 1, 1], [0, 0, 0, 0, 0]], dtype=bool)
    runs = refined_runs(flags)
    assert runs.tolist() == [[1, 0, 2], [4, 0, 1], [0, 1, 5]]
    assert refined_runs(np.zeros((2, 3), dtype=bool)).shape == (0, 3)


@pytest.mark.parametrize("kwargs", [{"adaptive_step": 3}, {"adaptive_step": 16}, {"adaptive_tolerance": -0.1}])
def test_adaptive_settings_reject_bad_values(kwargs):
    with pytest.raises(ValueError):
        RenderSettings(adaptive_lattice="always", method="adaptive", **kwargs)


def _lattice_pays(design) -> bool:
    from fogcore import adaptive
    from fogcore.shader.glsl import FogShader

    return adaptive.lattice_pays(FogShader.from_design(design).description.key)


def test_the_cost_rule_puts_the_threshold_between_figure_7_and_figure_6():
    """The measured order (fogcore.adaptive's docstring): figure 7's polynomials are cheaper per
    pixel, figure 6's cosines and everything dearer take the lattice."""
    assert not _lattice_pays(DESIGNS["fig7-polynomials"]) and not _lattice_pays(DESIGNS["constant"])
    assert _lattice_pays(DESIGNS["fig6-cosine-layers"]) and _lattice_pays(DESIGNS["mix16"])


@pytest.mark.parametrize("name", ["fig7-polynomials", "poly2-periodic", "point"])
def test_adaptive_on_a_cheap_design_is_the_pixel_method(renderer, countryside, name):
    renderer.set_scene(countryside)
    renderer.set_design(DESIGNS[name])
    images = {}
    for method in ("pixel", "adaptive"):
        renderer.render(countryside.camera(), (160, 120), RenderSettings(method=method))
        images[method] = renderer.read_image()
    assert renderer.last_refined == 1.0                     # every pixel exact
    assert np.array_equal(images["pixel"], images["adaptive"])
    renderer.render(countryside.camera(), (160, 120), RenderSettings(method="adaptive", adaptive_lattice="always"))
    assert renderer.last_refined < 1.0                      # forced: the lattice, some cells kept


def test_adaptive_on_a_dear_design_takes_its_lattice(renderer, countryside):
    renderer.set_scene(countryside)
    renderer.set_design(DESIGNS["mix16"])
    renderer.render(countryside.camera(), (160, 120), RenderSettings(method="adaptive"))
    assert renderer.last_refined < 1.0                      # some cells kept: the lattice ran


def test_adaptive_lattice_setting_rejects_a_bad_value():
    with pytest.raises(ValueError, match="adaptive_lattice"):
        RenderSettings(method="adaptive", adaptive_lattice="sometimes")
