"""fogcore.render.FogRenderer on EGL: orientation, picking, views, figure designs, programs, lifetime.

Small images throughout (the suite runs on llvmpipe with 2 cores).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fogcore import io
from fogcore.render import FogRenderer, RenderSettings
from fogcore.render.synthetic import flat_world_scene, top_band_scene
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
FIGURES = ["fig6-cosine-layers.json", "fig7-polynomials.json", "fig8-point-potentials.json",
           "default.json", "mix16.json"]


def constant(weight=0.02, **top):
    return io.from_dict({"format": "fogdesign", "version": 1, **top,
                         "terms": [{"type": "constant", "weight": weight}]})


# --- settings ---------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs", [dict(method="splat"), dict(method="march-0"), dict(fog_size=(0, 4)),
                                    dict(fog_size="half"), dict(view="x-ray"), dict(slice_axis="w"),
                                    dict(density_scale=0.0)])
def test_settings_reject_bad_values(kwargs):
    with pytest.raises(ValueError):
        RenderSettings(**kwargs)


def test_settings_resolve_sizes():
    assert RenderSettings(fog_size="full").resolved_fog_size((80, 60)) == (80, 60)
    assert RenderSettings(method="pixel", fog_size=(16, 16)).resolved_fog_size((80, 60)) == (80, 60)
    assert RenderSettings(fog_size=[32, 16]).resolved_fog_size((80, 60)) == (32, 16)
    assert RenderSettings(method="march-32").march_steps == 32
    assert RenderSettings().march_steps is None


# --- orientation and picking ------------------------------------------------------------

def test_readback_orientation_and_pick(renderer):
    scene = top_band_scene()
    renderer.set_scene(scene)
    renderer.set_design(None)
    w, h = 64, 48
    renderer.render(scene.camera(), (w, h), RenderSettings(view="scene"))
    raw = renderer.read_image()
    assert raw.shape == (h, w, 3) and raw.dtype == np.uint8
    img = raw.astype(int)
    top, bottom = img[2, w // 2], img[h - 3, w // 2]
    assert top[0] > 150 and top[1] < 80, f"row 0 must be the top of the image (the red wall), got {top}"
    assert bottom[2] > bottom[0], f"the bottom of the image is sky, got {bottom}"
    p = renderer.pick(w // 2, 2)
    assert p is not None and abs(p[2] + 10.0) < 0.05 and p[1] > 2.0
    assert renderer.pick(w // 2, h - 3) is None
    depth = renderer.read_depth()
    assert depth.shape == (h, w) and depth[2, w // 2] < 1.0 and depth[h - 3, w // 2] == 1.0
    aux = renderer.read_aux()
    assert np.isfinite(aux["fog_world"][0]).all() and np.isnan(aux["fog_world"][-1]).all()


def test_pick_is_the_point_under_the_pixel(renderer):
    scene = flat_world_scene()
    renderer.set_scene(scene)
    renderer.set_design(None)
    cam = scene.camera()
    w, h = 96, 72
    renderer.render(cam, (w, h), RenderSettings(view="scene"))
    p = renderer.pick(40, 60)
    assert p is not None and abs(p[1]) < 0.05  # on the ground
    clip = cam.view_projection(w / h) @ np.r_[p, 1.0]
    ndc = clip[:3] / clip[3]
    x = (ndc[0] + 1) / 2 * w - 0.5
    y = (1 - ndc[1]) / 2 * h - 0.5
    assert abs(x - 40) < 0.05 and abs(y - 60) < 0.05


# --- figure designs -----------------------------------------------------------------------

@pytest.mark.parametrize("name", FIGURES)
def test_figure_designs_render_visible_fog(renderer, countryside, name):
    design = io.load(SCENES / name)
    renderer.set_scene(countryside)
    cam = countryside.camera()
    size = (160, 120)
    renderer.set_design(None)
    renderer.render(cam, size)
    clear = renderer.read_image().astype(np.float64)
    renderer.set_design(design)
    renderer.render(cam, size, RenderSettings(fog_size=(128, 128)))
    foggy = renderer.read_image().astype(np.float64)
    aux = renderer.read_aux()
    f = aux["fog_transmittance"]
    assert np.isfinite(f).all() and np.isfinite(foggy).all()
    assert 0.0 <= f.min() and f.max() <= 1.0
    hit = np.isfinite(aux["fog_world"][..., 0])
    # visible fog over the geometry: a real veil but not a wall (neither fogless nor a grey wash)
    assert 0.05 < 1 - np.median(f[hit]) < 0.97, f"median fog {1 - np.median(f[hit]):.3f}"
    assert np.abs(foggy - clear).mean() > 8.0
    # not black, and contrast is reduced by fog, not destroyed
    assert foggy.mean() > 60
    assert 1.0 < foggy.std() < clear.std()
    # towards the fog colour: the fogged pixels are closer to it than the clear ones
    fog_srgb = 255 * _srgb(np.asarray(design.fog_color))
    assert np.abs(foggy - fog_srgb).mean() < np.abs(clear - fog_srgb).mean()


def _srgb(c):
    c = np.clip(c, 0, 1)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def test_fig10_renders_on_the_bridge_at_several_times(renderer):
    scene = load_scene(SCENES / "bridge.json")
    design = io.load(SCENES / "fig10-bridge-wind.json")
    renderer.set_scene(scene)
    renderer.set_design(design)
    frames = []
    for t in (0.0, 4.0):
        renderer.render(scene.camera(), (128, 96), RenderSettings(fog_size=(128, 96)), t=t)
        f = renderer.read_aux()["fog_transmittance"]
        assert np.isfinite(f).all()
        frames.append(f)
    assert np.abs(frames[0] - frames[1]).max() > 1e-3, "the wind moves the fog"


# --- methods agree ------------------------------------------------------------------------

def test_pixel_method_equals_full_texture(renderer, countryside):
    """The pixel method (closed form in the composite) and a full-size fog texture give one image."""
    design = io.load(SCENES / "fig6-cosine-layers.json")
    renderer.set_scene(countryside)
    renderer.set_design(design)
    cam = countryside.camera()
    renderer.render(cam, (120, 90), RenderSettings(method="pixel"))
    a = renderer.read_image().astype(int)
    renderer.render(cam, (120, 90), RenderSettings(method="texture", fog_size="full"))
    b = renderer.read_image().astype(int)
    assert np.abs(a - b).max() <= 1


def test_bilateral_upsampling_reduces_silhouette_error(renderer):
    """Against the exact per-pixel fog, depth-aware upsampling of a coarse texture halos less than bilinear."""
    scene = flat_world_scene()
    renderer.set_scene(scene)
    renderer.set_design(constant(0.03))
    cam = scene.camera("posts")
    size = (160, 120)
    renderer.render(cam, size, RenderSettings(method="pixel"))
    exact = renderer.read_image().astype(float)
    errors = {}
    for bilateral in (False, True):
        renderer.render(cam, size, RenderSettings(fog_size=(40, 30), bilateral=bilateral))
        errors[bilateral] = np.abs(renderer.read_image().astype(float) - exact)
    assert errors[True].mean() < 0.5 * errors[False].mean()
    assert np.percentile(errors[True], 99.5) < np.percentile(errors[False], 99.5)


# --- views ---------------------------------------------------------------------------------

def test_diagnostic_views(renderer, countryside):
    design = io.load(SCENES / "fig8-point-potentials.json")
    renderer.set_scene(countryside)
    renderer.set_design(design)
    cam = countryside.camera()
    size = (120, 90)
    images = {}
    for view in ("final", "transmittance", "optical_depth", "density_slice", "scene"):
        for method in ("texture", "pixel"):
            renderer.render(cam, size, RenderSettings(method=method, fog_size=(64, 64), view=view,
                                                      slice_axis="y", slice_value=8.0))
            images[view, method] = renderer.read_image().astype(int)
            assert images[view, method].std() > 2, (view, method)
    grey = images["transmittance", "pixel"]
    assert (grey[..., 0] == grey[..., 1]).all() and (grey[..., 1] == grey[..., 2]).all()
    renderer.render(cam, size, RenderSettings(method="pixel"))
    f = renderer.read_aux()["fog_transmittance"]
    assert np.abs(grey[..., 0] / 255.0 - f).max() < 1.5 / 255
    renderer.set_design(None)
    renderer.render(cam, size)
    assert (renderer.read_image().astype(int) == images["scene", "pixel"]).all()
    # the slice colours where the plane y = 8 is seen in front of the scene (the upper part, at the horizon)
    changed = np.abs(images["density_slice", "pixel"] - images["scene", "pixel"]).sum(axis=2) > 30
    assert 0.05 < changed.mean() < 0.95
    # optical depth grows with distance: the far rows are higher on the ramp (viridis: its green
    # rises from 0 at tau = 0 to 0.9 at infinite tau) than the near ones, row after row down the ground
    od = images["optical_depth", "pixel"]
    green = od[size[1] // 2 - 5:, :, 1].mean(axis=1)
    assert green[0] > green[-1] + 40, green
    assert (np.diff(green[::8]) < 0).all(), green


# --- programs and lifetime ------------------------------------------------------------------

def test_new_values_do_not_recompile(renderer, countryside):
    design = io.load(SCENES / "fig6-cosine-layers.json")
    renderer.set_scene(countryside)
    renderer.set_design(design)
    cam = countryside.camera()
    renderer.render(cam, (64, 48), RenderSettings(fog_size=(32, 32)))
    f0 = renderer.read_aux()["fog_transmittance"]
    builds = renderer.fog.builds
    stronger = replace(design, terms=tuple(replace(t, weight=2 * t.weight) for t in design.terms))
    renderer.set_design(stronger)
    renderer.render(cam, (64, 48), RenderSettings(fog_size=(32, 32)))
    f1 = renderer.read_aux()["fog_transmittance"]
    assert renderer.fog.builds == builds, "a change of values only must not compile programs"
    assert (f1 <= f0 + 1e-6).all() and (f1 < f0 - 1e-3).any()


def test_release_frees_everything(ctx, gl_objects):
    scene = top_band_scene()
    r = FogRenderer(ctx)
    r.set_scene(scene)
    r.set_design(constant())
    for method in ("texture", "pixel", "vertex", "march-8"):
        r.render(scene.camera(), (32, 24), RenderSettings(method=method, fog_size=(16, 16)))
    r.read_aux()
    made = len(gl_objects.made)
    assert made > 10 and gl_objects.live(), "the tracker sees the renderer's objects"
    r.release()
    assert ctx.error == "GL_NO_ERROR"
    assert gl_objects.live() == [], f"{len(gl_objects.live())} of {made} GL objects not released"


def test_live_objects_stay_flat_across_sizes_and_structures(ctx, renderer, gl_objects):
    """Frames at ever new sizes and fog sizes, with designs of ever new structures: what is kept
    (KEEP_SCENE_TARGETS sizes, FogPasses.KEEP_LIBRARIES structures) stays bounded."""
    scene = top_band_scene()
    renderer.set_scene(scene)
    def design(n):     # n point terms: a structure of its own
        return io.from_dict({"format": "fogdesign", "version": 1, "terms": [
            {"type": "constant", "weight": 0.01}] + [{"type": "point", "weight": 0.1, "center": [0, 1, -5],
                                                      "c": 1.0, "d": 0.5}] * n})

    counts = []
    for cycle in range(2):
        for i in range(6):
            renderer.set_design(design(6 * cycle + i))
            size = (24 + 2 * i + 20 * cycle, 18 + i)
            renderer.render(scene.camera(), size, RenderSettings(fog_size=(8 + i, 8)), reuse_scene=True)
        counts.append(len(gl_objects.live()))
    assert counts[1] == counts[0], counts


def test_framebuffer_argument_is_drawn_into(ctx, renderer):
    """The editor passes its widget's framebuffer; the frame lands there and read_image reads it."""
    scene = top_band_scene()
    renderer.set_scene(scene)
    renderer.set_design(constant(0.05))
    target = ctx.simple_framebuffer((48, 32))
    try:
        renderer.render(scene.camera(), (48, 32), RenderSettings(method="pixel"), framebuffer=target)
        img = renderer.read_image()
        raw = np.frombuffer(target.read(components=3), np.uint8).reshape(32, 48, 3)[::-1]
        assert (img == raw).all() and img.std() > 5
    finally:
        target.release()


def test_div_exact_is_integer_division(ctx):
    """common.glsl's div_exact (the fog pass's texel -> pixel map without a vector integer divide)
    equals floor division for the products (2 i + 1) W over 2 fw the fog pass forms, boundaries included."""
    from fogcore.render import programs

    fragment = programs.GLSL_VERSION + programs.template("common.glsl") + """
uniform isampler2D nm;
out ivec4 result;
void main() {
    ivec4 v = texelFetch(nm, ivec2(gl_FragCoord.xy), 0);
    result = ivec4(div_exact(v.xy, v.zw, 1.0 / vec2(v.zw)), 0, 0);
}
"""
    rng = np.random.default_rng(3)
    image = rng.integers(1, 8193, 4096)
    fog = rng.integers(1, 4097, 4096)
    fog[:512] = image[:512] // 2 + 1                      # many exact quotients
    i = rng.integers(0, fog)
    n = (2 * i + 1) * image
    m = 2 * fog
    data = np.stack([n, n[::-1] // 3, m, m[::-1]], axis=1).astype(np.int32)
    side = 64
    tex = ctx.texture((side, side), 4, data.tobytes(), dtype="i4")
    out = ctx.texture((side, side), 4, dtype="i4")
    fbo = ctx.framebuffer([out])
    prog = ctx.program(vertex_shader=programs.assemble("fullscreen.vert"), fragment_shader=fragment)
    vao = ctx.vertex_array(prog, [])
    try:
        tex.use(0)
        prog["nm"].value = 0
        fbo.use()
        fbo.viewport = (0, 0, side, side)
        vao.render(vertices=3)
        got = np.frombuffer(fbo.read(components=4, dtype="i4"), dtype=np.int32).reshape(-1, 4)
    finally:
        ctx.detect_framebuffer(0).use()
        for obj in (vao, prog, fbo, out, tex):
            obj.release()
    assert (got[:, 0] == data[:, 0] // data[:, 2]).all()
    assert (got[:, 1] == data[:, 1] // data[:, 3]).all()


# --- reusing the scene pass (opt-in) -----------------------------------------------------------

def _readback(renderer, size):
    w, h = size
    return {"image": renderer.read_image(), "depth": renderer.read_depth(),
            "picks": [renderer.pick(x, y) for x, y in ((w // 2, h // 4), (w // 3, 3 * h // 4), (w - 1, 0))],
            "aux": renderer.read_aux()}


def _assert_same_readback(a, b):
    assert (a["image"] == b["image"]).all()
    assert (a["depth"] == b["depth"]).all()
    for p, q in zip(a["picks"], b["picks"]):
        assert (p is None and q is None) or (p == q).all()
    for key in ("fog_world", "fog_transmittance", "eye"):
        assert np.array_equal(a["aux"][key], b["aux"][key], equal_nan=True), key


@pytest.mark.parametrize("settings", [RenderSettings(fog_size=(64, 48)), RenderSettings(method="pixel"),
                                      RenderSettings(method="vertex", fog_size=(64, 48)),
                                      RenderSettings(fog_size=(40, 30), aa=True),
                                      RenderSettings(view="optical_depth", fog_size=(64, 48)),
                                      RenderSettings(view="density_slice", slice_value=8.0)],
                         ids=["texture", "pixel", "vertex", "aa", "optical_depth", "density_slice"])
def test_a_reused_scene_pass_gives_the_fresh_frame_after_a_design_change(renderer, countryside, settings):
    """Only the design changes (its values, then its structure): the scene pass is kept, and the frame,
    its depth, picks and aux buffers are those of a frame that draws the scene pass again."""
    renderer.set_scene(countryside)
    cam = countryside.camera()
    size = (120, 90)
    renderer.set_design(io.load(SCENES / "fig8-point-potentials.json"))
    renderer.render(cam, size, settings, reuse_scene=True)
    assert not renderer.frame.scene_reused
    first = renderer.read_image()
    for design in (constant(0.03, fog_color=[0.9, 0.6, 0.5]), io.load(SCENES / "fig6-cosine-layers.json")):
        renderer.set_design(design)
        passes = renderer.scene_passes
        renderer.render(cam, size, settings, t=2.0, reuse_scene=True)
        assert renderer.frame.scene_reused and renderer.scene_passes == passes
        reused = _readback(renderer, size)
        renderer.render(cam, size, settings, t=2.0)
        assert not renderer.frame.scene_reused and renderer.scene_passes == passes + 1
        _assert_same_readback(reused, _readback(renderer, size))
    assert (reused["image"] != first).any(), "the new design shows"


def test_the_scene_pass_is_redone_after_a_camera_move_a_resize_or_set_scene(renderer, countryside):
    renderer.set_scene(countryside)
    renderer.set_design(constant(0.01))
    cam = countryside.camera()
    settings = RenderSettings(fog_size=(32, 32))

    def frame(camera=cam, size=(80, 60)):
        before = renderer.scene_passes
        renderer.render(camera, size, settings, reuse_scene=True)
        drawn = renderer.scene_passes - before
        assert drawn == (0 if renderer.frame.scene_reused else 1)
        return drawn, renderer.read_image()

    assert frame()[0] == 1
    drawn, still = frame()
    assert drawn == 0
    moved = replace(cam, eye=tuple(np.asarray(cam.eye) + (0.5, 0.0, 0.0)))
    drawn, image = frame(moved)
    assert drawn == 1 and (image != still).any()
    turned = replace(moved, fov_y=moved.fov_y * 0.8)
    assert frame(turned)[0] == 1 and frame(turned)[0] == 0
    assert frame(turned, (64, 60))[0] == 1, "a new size (a new aspect) draws the pass"
    renderer.set_scene(countryside)        # the same scene again: uploaded again, drawn again
    assert frame(turned, (64, 60))[0] == 1
    renderer.set_scene(flat_world_scene())
    drawn, other = frame(turned, (64, 60))
    assert drawn == 1


def test_each_size_keeps_its_scene_pass_while_frames_reuse(renderer, countryside):
    """An editor's full-size frames and its previews (at several scales) alternate: each size keeps
    its targets and its pass (the last KEEP_SCENE_TARGETS sizes); a frame without reuse keeps one
    size, as before."""
    renderer.set_scene(countryside)
    renderer.set_design(constant(0.02))
    cam = countryside.camera()
    settings = RenderSettings(fog_size=(32, 32))
    keep = renderer.KEEP_SCENE_TARGETS
    assert keep >= 4, "the full size and previews at 1/2, 1/3, 1/4"
    sizes = [(96 // k, 72 // k) for k in range(1, keep + 1)]
    for size in sizes:
        renderer.render(cam, size, settings, reuse_scene=True)
        assert not renderer.frame.scene_reused
    fresh = {}
    for size in sizes[::-1] + sizes[:1]:
        renderer.render(cam, size, settings, reuse_scene=True)
        assert renderer.frame.scene_reused and renderer.frame.size == size
        fresh[size] = _readback(renderer, size)
    assert len(renderer._scene_targets) == keep
    # one size more: the least recently used (sizes[-1]) goes, the others stay
    renderer.render(cam, (40, 30), settings, reuse_scene=True)
    assert not renderer.frame.scene_reused and sizes[-1] not in renderer._scene_targets
    for size in sizes[:-1]:
        renderer.render(cam, size, settings, reuse_scene=True)
        assert renderer.frame.scene_reused
    renderer.render(cam, sizes[-1], settings, reuse_scene=True)
    assert not renderer.frame.scene_reused
    for size in sizes[:2]:
        renderer.render(cam, size, settings)
        assert not renderer.frame.scene_reused and list(renderer._scene_targets) == [size]
        _assert_same_readback(fresh[size], _readback(renderer, size))


def test_without_reuse_every_frame_draws_the_scene_pass(renderer, countryside):
    renderer.set_scene(countryside)
    renderer.set_design(constant(0.02))
    cam = countryside.camera()
    start = renderer.scene_passes
    images = []
    for i in range(3):
        renderer.render(cam, (64, 48), RenderSettings(fog_size=(32, 32)))
        assert not renderer.frame.scene_reused and renderer.scene_passes == start + i + 1
        images.append(renderer.read_image())
    renderer.profile_passes = True
    renderer.render(cam, (64, 48), RenderSettings(fog_size=(32, 32)))
    assert "scene" in renderer.last_pass_ms
    renderer.render(cam, (64, 48), RenderSettings(fog_size=(32, 32)), reuse_scene=True)
    assert renderer.frame.scene_reused and "scene" not in renderer.last_pass_ms
    renderer.profile_passes = False
    assert all((image == images[0]).all() for image in images)
    assert (renderer.read_image() == images[0]).all()


def test_the_benchmark_never_reuses_the_scene_pass(renderer, countryside, monkeypatch):
    """``fogdesign bench``'s frames all include the scene pass: its timing loops never ask for reuse."""
    from fogcore.render import bench

    calls = []
    render = renderer.render

    def spy(*args, **kwargs):
        calls.append(kwargs.get("reuse_scene", False))
        return render(*args, **kwargs)

    monkeypatch.setattr(renderer, "render", spy)
    renderer.set_scene(countryside)
    cam = countryside.camera()
    design = constant(0.02)
    renderer.set_design(design)
    start = renderer.scene_passes
    bench.time_frames(renderer, cam, (64, 48), RenderSettings(fog_size=(32, 32)), runs=3, warmup=1)
    cases = {"none": (None, cam, (64, 48), RenderSettings(method="pixel", view="scene")),
             "constant": (design, cam, (64, 48), RenderSettings(fog_size=(32, 32))),
             "big": (design, cam, (80, 60), RenderSettings(method="pixel"))}
    bench._interleaved(renderer, cases, rounds=2, warmup=1)
    bench.march_steps_for(renderer, cam, (64, 48), (16, 16), limit=4)
    assert calls and not any(calls)
    assert renderer.scene_passes - start == len(calls), "every benchmark frame draws the scene pass"
    source = (Path(bench.__file__).read_text() + Path(bench.__file__).with_name("cli.py").read_text())
    assert "reuse_scene" not in source


def test_the_density_slice_is_placed_as_well_far_from_the_origin(renderer):
    """The shader took the plane's offset from the eye as u_slice_value - u_eye, two float32s: at
    x = 1e8 (float32 steps of 8 m there) a plane 2 m from the eye fell on the eye and vanished. The
    offset is now taken in float64 before it reaches the GPU, so the slice is where it is at x = 0."""
    from fogcore.scene import Camera

    renderer.set_scene(top_band_scene())
    renderer.set_design(constant())
    size = (64, 48)
    drawn = {}
    for x in (0.0, 1e8, 9.9e8):                    # 9.9e8: near the largest coordinate a design holds
        cam = Camera(eye=(x, 1.0, 500.0), target=(x, 1.0, 490.0), far=1e4)
        slices = []
        for view in ("density_slice", "scene"):
            renderer.render(cam, size, RenderSettings(method="pixel", view=view, slice_axis="x", slice_value=x - 2.0))
            slices.append(renderer.read_image().astype(int))
        drawn[x] = np.abs(slices[0] - slices[1]).sum(axis=2) > 30
    assert 0.3 < drawn[0.0].mean() < 0.6 and drawn[0.0][:, : size[0] // 3].all()    # the left of the image
    assert (drawn[1e8] == drawn[0.0]).all() and (drawn[9.9e8] == drawn[0.0]).all()
