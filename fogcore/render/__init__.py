"""fogcore.render: the real-time fog renderer (moderngl, GLSL 3.30), the paper's section 4.

One renderer for both hosts::

    from fogcore.render import FogRenderer, RenderSettings, create_context, release_context
    ctx = create_context()            # standalone EGL (CLI, tests, benchmark)
    r = FogRenderer(ctx)              # or moderngl.create_context() inside a QOpenGLWidget
    r.set_scene(scene)                # fogcore.scene.Scene: uploads the meshes
    r.set_design(design)              # rebuilds programs only when the design's structure changes
    r.render(camera, (w, h), RenderSettings(method="texture", fog_size=(512, 512)), t=0.0,
             framebuffer=None,        # the widget's detected framebuffer, or an internal one
             reuse_scene=False)       # True: keep the last scene pass if camera, size, scene are unchanged
                                      # (an editor's fog-only edits; never for timings; r.frame.scene_reused)
    img = r.read_image()              # (h, w, 3) uint8 sRGB, row 0 = top
    aux = r.read_aux()                # fog_world, fog_transmittance, eye (float32)
    p = r.pick(x, y)                  # world point under a pixel of the last frame, or None
    r.last_frame_ms                   # GPU-synchronised frame time
    r.release()
    release_context(ctx)              # and the thread's hold on EGL (Qt's GL can then run on it)

Recording (what ``fogdesign animate`` runs, :mod:`fogcore.render.recording`)::

    writer = open_writer("out.mp4", (w, h), fps)      # a folder of PNGs, a .gif or an .mp4
    stats = record(r, camera, (w, h), settings, [(k, frame_time(start, fps, k)) for k in ...], writer,
                   progress=None, should_stop=None)

``parse_size("800x600", "--size", MAX_IMAGE_SIDE)`` reads a WIDTHxHEIGHT flag the commands share
(:class:`fogcore.errors.UsageError` naming the flag when it is bad).

Imports moderngl; nothing below :mod:`fogcore`'s model imports this package.
"""
from .cli import MAX_IMAGE_SIDE, parse_size
from .context import RenderError, create_context, release_context, release_thread, renderer_string
from .recording import (FRAME_NAME, MAX_FPS, RecordStats, check_output, check_span, frame_count, frame_time,
                        open_writer, output_kind, record, write_png)
from .renderer import FogRenderer, Frame
from .settings import METHODS, VIEWS, RenderSettings

__all__ = ["FogRenderer", "Frame", "RenderSettings", "RenderError", "create_context", "release_context",
           "release_thread", "renderer_string",
           "METHODS", "VIEWS", "RecordStats", "check_output", "check_span", "frame_count", "frame_time", "open_writer", "record",
           "output_kind", "write_png",
           "FRAME_NAME", "MAX_FPS", "MAX_IMAGE_SIDE", "parse_size"]
