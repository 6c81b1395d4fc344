"""One viewport frame, drawn on a moderngl context (no Qt): the fog through fogcore.render, the
preview path, the gizmos; and every GL object that takes, released in :meth:`FramePainter.release`.

The widget (app/viewport.py) makes the context current and calls :meth:`FramePainter.paint`
with the framebuffer Qt gives it; the painter never asks Qt anything. Without a renderer (it
failed to start) or a scene, a frame is the ground grid and the gizmos on a plain background.

The fog image of the last frame is kept (a full frame's drawn into a texture of its own, then
copied to the window under its gizmos; a preview's in the preview buffer) with the key of what it
was drawn from (:meth:`FramePainter.fog_key`: size, quality, camera, render settings, time); a frame
of the same key, the design and scene not changed since, draws its gizmos over the kept image
without a fog pass (``fog_kept``): a term selected, a handle hovered, a frame read back or exported.
The image is never taken from the window: its back buffer is undefined after a swap, and in the
first frame after a resize it can still have the old size (the window's system has not resized it
yet), which a copy from it kept as a black band on every later frame of that key.
"""
from __future__ import annotations

import time
import traceback

import numpy as np

from .overlays import OverlayRenderer, ground_grid
from .preview import ColourTarget, PreviewBuffer, preview_settings, preview_size
from .terminfo import shown_design


class FramePainter:
    """The GL side of the viewport on ``ctx``: the renderer (or why it is missing), the gizmos,
    the preview buffer, the kept fog image; what the last frame did (``timings`` in ms,
    ``scene_reused``, ``fog_kept``: its fog image was the last one's, no fog pass drawn)."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.renderer = None
        self.renderer_error = ""   # why the renderer is missing, or why the last frame failed
        try:
            from fogcore.render import FogRenderer

            self.renderer = FogRenderer(ctx)
        except Exception as error:  # noqa: BLE001 - any failure must leave a usable editor
            self.renderer_error = f"{type(error).__name__}: {error}"
        self.overlays = OverlayRenderer(ctx)
        self.preview = PreviewBuffer(ctx)
        self.kept = ColourTarget(ctx)      # the last full frame's fog image, before its gizmos
        self._kept_key = None              # the fog_key of the image kept (None: nothing to reuse)
        self.design_dirty = self.scene_dirty = True
        self.scene_serial = 0
        self.scene_reused = False
        self.fog_kept = False
        self.fog_ms = 0.0
        self._fbo_key = self._fbo = None
        self._shown = (None, None, None)    # (design, t, shown_design of them): the gizmos' design, kept

    def framebuffer(self, glo: int, size):
        """The moderngl wrapper of framebuffer ``glo`` (Qt's; detected again when it or the size changes)."""
        key = (glo, tuple(size))
        if key != self._fbo_key:
            self._fbo = self.ctx.detect_framebuffer(glo)
            self._fbo_key = key
        return self._fbo

    def read_window(self, glo: int, size) -> bytes:
        """The pixels of framebuffer ``glo`` (the window's back buffer: 0), RGBA bytes, row 0 at the
        bottom. Through a blit into a framebuffer of our own: moderngl reads a framebuffer from its
        colour attachment 0, which the window's default framebuffer does not have."""
        ctx = self.ctx
        texture = ctx.texture(tuple(size), 4)
        target = ctx.framebuffer([texture])
        try:
            ctx.copy_framebuffer(target, self.framebuffer(glo, size))
            return target.read(components=4, alignment=1)
        finally:
            self.framebuffer(glo, size).use()   # never leave the framebuffer about to go bound
            target.release()
            texture.release()

    def paint(self, fbo, size, camera, design, selected, scene, settings, t, quality, scale=2,
              reuse_scene=True, constraint=None, overlays=True) -> tuple[str, dict]:
        """Draw a frame of ``design`` on ``scene`` seen by ``camera`` (a CameraController) into ``fbo``.

        ``quality``: "preview" (at 1/``scale`` of ``size`` each side, scaled up) or "full".
        ``overlays``: the gizmos over the fog (a frame without a scene always has its grid and gizmos).
        Returns (the quality drawn: "full" when there was no fog to draw, timings in ms).
        """
        timings = {}
        fbo.use()
        cam = camera.camera()
        rendered = self.fog_kept = False
        grid = None
        if self.renderer is not None and scene is not None:
            key = self.fog_key(size, cam, settings, t, quality, scale) if reuse_scene else None
            if key is not None and self.keeps_fog(key):
                self._restore(fbo, size, quality)
                rendered = self.fog_kept = True
            else:
                kept = key is not None and quality == "full"
                target = self.kept.target(size) if kept else fbo
                rendered = self._render(target, size, cam, design, scene, settings, t, quality, scale, reuse_scene,
                                        timings)
                self._kept_key = key if rendered else None
                if rendered and kept:
                    self._restore(fbo, size, quality, timings)
        start = time.perf_counter()
        self.scene_reused = rendered and (self.fog_kept or self.renderer.frame.scene_reused)
        if rendered:
            # the scene's depth for the gizmos: read again only when the camera, size or scene changed
            key = (self.renderer.frame.size, tuple(cam.eye), tuple(cam.target), cam.fov_y, cam.near, cam.far,
                   self.scene_serial)
            if key != self.overlays.depth_key():
                self.overlays.set_scene_depth(self.renderer.read_depth(), key)
        else:
            quality = "full"
            self.overlays.set_scene_depth(None)
            c = design.fog_color
            fbo.use()
            fbo.viewport = (0, 0, size[0], size[1])
            self.ctx.clear(c[0] * 0.5, c[1] * 0.5, c[2] * 0.55, 1.0, depth=1.0)
            grid = ground_grid(camera.target * np.array([1, 0, 1]), max(camera.distance * 2, 10))
        timings["depth"] = (time.perf_counter() - start) * 1000
        start = time.perf_counter()
        mvp = np.asarray(cam.projection_matrix(size[0] / size[1]), float) @ np.asarray(cam.view_matrix(), float)
        if overlays or not rendered:
            self.overlays.draw(fbo, mvp, self._gizmo_design(design, t), selected, grid, size=size,
                               near_far=(cam.near, cam.far), constraint=constraint,
                               origin=self.renderer.scene_pass.origin if rendered else None)
        timings["overlays"] = (time.perf_counter() - start) * 1000
        self.fog_ms = getattr(self.renderer, "last_frame_ms", 0.0) if rendered else 0.0
        return quality, timings

    @staticmethod
    def fog_key(size, cam, settings, t, quality, scale) -> tuple:
        """What a frame's fog image is drawn from, besides the design and the scene (their own dirty
        flags): the size (w, h) px, the quality ("full", or "preview" at 1/``scale``), the camera
        (``cam``, a fogcore Camera: eye, view and projection), the RenderSettings and the time t (s)."""
        size = (int(size[0]), int(size[1]))
        view = np.asarray(cam.view_matrix(), float)
        projection = np.asarray(cam.projection_matrix(size[0] / size[1]), float)
        return (size, quality, scale if quality == "preview" else 0, np.asarray(cam.eye, float).tobytes(),
                view.tobytes(), projection.tobytes(), settings, float(t))

    def keeps_fog(self, key) -> bool:
        """A frame of ``key`` (:meth:`fog_key`) would show the kept fog image: no fog pass."""
        return (key == self._kept_key and not self.design_dirty and not self.scene_dirty
                and not self.renderer_error)

    def _restore(self, fbo, size, quality, timings=None) -> None:
        """The kept fog image into ``fbo`` at ``size`` (w, h), as the frame it came from drew it (a full
        frame's copy timed in ``timings["keep"]``, ms, when given)."""
        if quality == "preview":
            self.preview.blit(fbo, size)
        else:
            start = time.perf_counter()
            self.ctx.copy_framebuffer(fbo, self.kept.framebuffer)
            fbo.use()
            fbo.viewport = (0, 0, size[0], size[1])
            if timings is not None:
                timings["keep"] = (time.perf_counter() - start) * 1000

    def _gizmo_design(self, design, t):
        """The design the gizmos show at time ``t``: its terms where their fog is then (tracks and wind,
        :func:`app.terminfo.shown_design`); the same object while neither changes, so frames that only
        move the camera reuse the gizmos' geometry."""
        if self._shown[0] is not design or self._shown[1] != t:
            self._shown = (design, t, shown_design(design, t))
        return self._shown[2]

    def _render(self, fbo, size, cam, design, scene, settings, t, quality, scale, reuse_scene, timings) -> bool:
        """The fog (and scene) pass; False (and ``renderer_error`` set) if it failed."""
        try:
            if self.scene_dirty:
                self.renderer.set_scene(scene)
                self.scene_serial += 1
            self.scene_dirty = False
            if self.design_dirty:
                start = time.perf_counter()
                self.renderer.set_design(design)
                self.design_dirty = False
                timings["design"] = (time.perf_counter() - start) * 1000
            start = time.perf_counter()
            if quality == "preview":
                small = preview_size(size, scale)
                self.renderer.render(cam, small, preview_settings(settings, scale), t=t,
                                     framebuffer=self.preview.target(small), reuse_scene=reuse_scene)
                timings["render"] = (time.perf_counter() - start) * 1000
                start = time.perf_counter()
                self.preview.blit(fbo, size)
                timings["blit"] = (time.perf_counter() - start) * 1000
            else:
                self.renderer.render(cam, size, settings, t=t, framebuffer=fbo, reuse_scene=reuse_scene)
                timings["render"] = (time.perf_counter() - start) * 1000
        except Exception as error:  # noqa: BLE001 - a failed frame is shown as a notice, not a crash
            message = f"{type(error).__name__}: {error}"
            if message != self.renderer_error:
                traceback.print_exc()  # once per new failure
            self.renderer_error = message
            return False
        self.renderer_error = ""
        return True

    def pick(self, px: int, py: int):
        """The world point under pixel (px, py) of the last rendered frame (its own size), or None."""
        if self.renderer is None or self.renderer_error or self.renderer.frame is None:
            return None
        return self.renderer.pick(px, py)

    def release(self) -> None:
        """Release every GL object the painter made (the context current); the painter is done."""
        for owner in (self.renderer, self.overlays, self.preview, self.kept):
            if owner is not None:
                owner.release()
        self.renderer = self.overlays = self.preview = self.kept = None
        self._kept_key = None
        self._fbo_key = self._fbo = None
