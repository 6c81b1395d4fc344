"""Interactive degradation: what a preview frame is, and the buffer it is drawn into.

While a slider, a gizmo or the camera moves, the viewport renders *preview* frames:
the image at half the viewport's resolution on each side and the fog texture at
half its size on each side (a quarter of the pixels and of the fog texels), scaled
up to the widget; coarser (down to a quarter each side) while previews take longer
than their budget, as on a loaded machine. When input stops (:data:`IDLE_MS` without a change, or at once
when a drag is released) one *full* frame is rendered, the same call with the same
settings as without previews, straight into the widget's framebuffer.
No Qt here: this is moderngl and arithmetic, usable with any current context; the blit's GLSL is app/shaders/blit.*.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .gl_programs import program

IDLE_MS = 200
"""Input idle this long: render the full-quality frame."""
PREVIEW_SCALE = 2
"""The preview divides the image size and the fog texture size by this, on each side (at least)."""
MAX_PREVIEW_SCALE = 4
PREVIEW_BUDGET_MS = 12.0
"""What a preview frame's paintGL may take; over 1.5 times this the preview gets coarser."""


class PreviewScale:
    """The preview's divisor, adapted to how long previews take (as dynamic resolution does):
    one step coarser after a preview over 1.5 budgets, one step finer after one under half a
    budget, between :data:`PREVIEW_SCALE` and :data:`MAX_PREVIEW_SCALE`. Pure arithmetic."""

    def __init__(self, budget_ms: float = PREVIEW_BUDGET_MS, low: int = PREVIEW_SCALE,
                 high: int = MAX_PREVIEW_SCALE):
        self.budget_ms, self.low, self.high = budget_ms, low, high
        self.value = low

    def update(self, frame_ms: float) -> int:
        """Record a preview frame's time; returns the scale for the next preview."""
        if frame_ms > 1.5 * self.budget_ms and self.value < self.high:
            self.value += 1
        elif frame_ms < 0.5 * self.budget_ms and self.value > self.low:
            self.value -= 1
        return self.value


def preview_size(size, scale: int = PREVIEW_SCALE) -> tuple[int, int]:
    """Image size of a preview frame for a full frame of ``size`` (w, h)."""
    return max(1, -(-int(size[0]) // scale)), max(1, -(-int(size[1]) // scale))


def preview_settings(settings, scale: int = PREVIEW_SCALE):
    """The RenderSettings of a preview frame: the fog texture ``scale`` times smaller on each side.

    ``"full"`` (and the pixel method) already follow the image, which is smaller itself.
    """
    if settings.fog_size == "full":
        return settings
    w, h = settings.fog_size
    return dataclasses.replace(settings, fog_size=(max(1, w // scale), max(1, h // scale)))


class ColourTarget:
    """An offscreen RGBA8 colour texture (bilinear, clamped) and its framebuffer, of one size."""

    def __init__(self, ctx):
        import moderngl

        self.ctx = ctx
        self.moderngl = moderngl
        self.size = None
        self.texture = self.framebuffer = None

    def target(self, size):
        """The framebuffer of ``size`` (w, h) (made, or remade on a new size)."""
        size = (int(size[0]), int(size[1]))
        if size != self.size:
            old = (self.framebuffer, self.texture)
            self.texture = self.ctx.texture(size, 4)
            self.texture.filter = (self.moderngl.LINEAR, self.moderngl.LINEAR)
            self.texture.repeat_x = self.texture.repeat_y = False
            self.framebuffer = self.ctx.framebuffer([self.texture])
            self.size = size
            self.framebuffer.use()  # never leave a framebuffer about to be deleted bound
            for obj in old:
                if obj is not None:
                    obj.release()
        return self.framebuffer

    def read(self) -> np.ndarray:
        """The image (h, w, 4) uint8, row 0 = top (for tests)."""
        w, h = self.size
        data = np.frombuffer(self.texture.read(), np.uint8).reshape(h, w, 4)
        return data[::-1].copy()

    def release(self) -> None:
        for obj in (self.framebuffer, self.texture):
            if obj is not None:
                obj.release()
        self.framebuffer = self.texture = None
        self.size = None


class PreviewBuffer(ColourTarget):
    """The colour target of preview frames and the bilinear blit that scales it up."""

    def __init__(self, ctx):
        super().__init__(ctx)
        self.program = program(ctx, "blit")
        self.vao = ctx.vertex_array(self.program, [])

    def blit(self, framebuffer, size) -> None:
        """Draw the preview scaled to ``size`` (w, h) over all of ``framebuffer`` (alpha 1)."""
        ctx = self.ctx
        framebuffer.use()
        framebuffer.viewport = (0, 0, int(size[0]), int(size[1]))
        ctx.disable(self.moderngl.DEPTH_TEST | self.moderngl.BLEND | self.moderngl.CULL_FACE)
        self.texture.use(0)
        self.program["u_image"].value = 0
        self.vao.render(self.moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        for obj in (self.vao, self.program):
            if obj is not None:
                obj.release()
        self.vao = self.program = None
        super().release()
