"""The editor's GL parts without Qt, on the render tests' EGL context (a standalone EGL context in
the Qt tests' process before their windows upsets Qt's own contexts, so they run here)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import moderngl
import numpy as np

import fogcore
from fogcore.render import RenderSettings

from app.camera import CameraController
from app.frame_painter import FramePainter

ROOT = Path(__file__).resolve().parents[2]


def _bench():
    """benchmarks/editor_windows.py, whose GLObjects counts the objects made through a context."""
    spec = importlib.util.spec_from_file_location("editor_windows", ROOT / "benchmarks" / "editor_windows.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_frame_painter_draws_and_releases_everything_without_a_window(ctx, countryside):
    """One FramePainter on the EGL context: a full frame and a preview of the bundled
    scene, then release(): every GL object it made is gone (counted as benchmarks/editor_windows.py does)."""
    bench = _bench()
    design = fogcore.load(ROOT / "scenes" / "default.json")
    cam = CameraController()
    cam.frame(*(np.asarray(b, float) for b in countryside.bounds))
    size = (160, 120)
    own = [ctx.texture(size, 4), ctx.depth_renderbuffer(size)]  # the test's target: not counted
    target = ctx.framebuffer([own[0]], own[1])
    with bench.GLObjects() as gl:
        painter = FramePainter(ctx)
        for quality in ("full", "preview"):
            drawn, timings = painter.paint(target, size, cam, design, 0, countryside,
                                           RenderSettings(fog_size=(64, 64)), 0.0, quality)
            assert drawn == quality and "render" in timings and not painter.renderer_error
        image = np.frombuffer(target.read(components=3), np.uint8)
        assert image.std() > 1.0  # a picture, not a cleared frame
        made = len(gl.alive())
        painter.release()
    ctx.detect_framebuffer(0).use()
    for obj in [target] + own:
        obj.release()
    assert made > 10 and gl.alive() == []


def test_the_count_sees_an_object_that_is_not_released(ctx):
    bench = _bench()
    with bench.GLObjects() as gl:
        kept = ctx.buffer(b"\0" * 64)
        freed = ctx.texture((4, 4), 4)
        freed.release()
    assert gl.alive() == [kept] and len(gl.made) == 2
    assert not isinstance(kept.mglo, moderngl.InvalidObject)
    kept.release()
    assert gl.alive() == []
