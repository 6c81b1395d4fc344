"""RenderSettings: how one frame is rendered (method, fog texture size, view)."""
from __future__ import annotations

import re
from dataclasses import dataclass

METHODS = ("pixel", "adaptive", "texture", "vertex", "march-8", "march-32", "march-128")
"""Named methods; any ``march-N`` (1 <= N <= 4096) is accepted too."""
VIEWS = ("final", "transmittance", "optical_depth", "density_slice", "scene")
SLICE_AXES = ("x", "y", "z")
MAX_FOG_SIZE = 4096
MAX_MARCH_STEPS = 4096
ADAPTIVE_STEPS = (2, 4, 8)
ADAPTIVE_LATTICE = ("auto", "always")
_MARCH = re.compile(r"^march-(\d+)$")


@dataclass(frozen=True)
class RenderSettings:
    """How :meth:`fogcore.render.FogRenderer.render` draws a frame.

    method
        ``"texture"`` the paper's depth-texture method (section 4.2): f per texel
        of a fog texture of ``fog_size``, in closed form; ``"pixel"`` the closed
        form at every pixel (no texture); ``"vertex"`` the paper's buffer method
        (section 4.3): f per vertex, interpolated, into a buffer of ``fog_size``;
        ``"march-N"`` the texture method with a fixed N-step march of the density
        instead of the closed form (for comparison); ``"adaptive"`` the image of
        ``pixel`` at about the cost of a small fog texture: f exactly at every
        ``adaptive_step``-th pixel of each row and column (a lattice), bilinear
        between them, and the closed form again at every pixel whose lattice cell
        fails the test of :mod:`fogcore.adaptive` (``adaptive_tolerance``).
    fog_size
        ``(width, height)`` of the fog texture in texels, or ``"full"`` (the image size);
        the adaptive method ignores it (its lattice follows the image, see ``adaptive_step``).
    aa
        The paper's antialiasing: average the depth map (its world points) down to the
        fog size first (texture and march methods).
    bilateral
        Depth-aware upsampling of the fog texture (no halos at silhouettes); off: the
        paper's plain bilinear texture. Guided by the inverse view depth: one bilinear fetch
        of (f, f g, g, g^2), f fitted as a line in g = 1 / depth over the footprint and read
        at the pixel's g (the optical-depth view keeps a four-tap joint bilateral).
    view
        ``"final"`` the fogged image; ``"transmittance"`` f as grey (grey level = f);
        ``"optical_depth"`` tau in false colour (tau / (1 + tau) on a viridis ramp);
        ``"density_slice"`` the plane ``slice_axis = slice_value`` coloured by K(x)
        where the camera sees it; ``"scene"`` the scene without fog.
    density_scale
        Extinction (1/length) at the top of the density slice's ramp; None: chosen from
        the design (the 95th percentile of |K| over the visible slice of the scene's bounds).
    bilateral_sigma
        Relative view-depth difference below which texels count as one surface: the guided
        fit's slope fades out when the footprint's depths spread less than this (four-tap
        bilateral: the difference at which a texel's weight is halved).
    adaptive_step
        Pixels between two lattice samples of the adaptive method (2, 4 or 8).
    adaptive_tolerance
        The adaptive method's threshold on a lattice cell's curvature estimate (the bilinear
        interpolation's error bound), below which the cell is interpolated rather than computed per pixel
        (:mod:`fogcore.adaptive` states the bound).
    adaptive_lattice
        ``"auto"``: the adaptive method uses its lattice where that costs less than the closed form
        at every pixel, and is the pixel method elsewhere (:func:`fogcore.adaptive.lattice_pays`);
        ``"always"``: the lattice whatever the design.
    """

    method: str = "texture"
    fog_size: tuple[int, int] | str = (512, 512)
    aa: bool = False
    bilateral: bool = True
    view: str = "final"
    slice_axis: str = "y"
    slice_value: float = 0.0
    density_scale: float | None = None
    bilateral_sigma: float = 0.08
    adaptive_step: int = 4
    adaptive_tolerance: float = 1.0 / 1024.0
    adaptive_lattice: str = "auto"

    def __post_init__(self):
        if self.method not in METHODS:
            match = _MARCH.match(str(self.method))
            if not match or not 1 <= int(match.group(1)) <= MAX_MARCH_STEPS:
                raise ValueError(f"method {self.method!r}: use one of {', '.join(METHODS)} "
                                 f"(or march-N with 1 <= N <= {MAX_MARCH_STEPS})")
        if self.fog_size != "full":
            try:
                w, h = (int(v) for v in self.fog_size)
            except (TypeError, ValueError):
                raise ValueError(f"fog_size {self.fog_size!r}: give (width, height) or 'full'") from None
            if not (1 <= w <= MAX_FOG_SIZE and 1 <= h <= MAX_FOG_SIZE):
                raise ValueError(f"fog_size {self.fog_size!r}: each side in 1..{MAX_FOG_SIZE}")
            object.__setattr__(self, "fog_size", (w, h))
        if self.view not in VIEWS:
            raise ValueError(f"view {self.view!r}: use one of {', '.join(VIEWS)}")
        if self.slice_axis not in SLICE_AXES:
            raise ValueError(f"slice_axis {self.slice_axis!r}: use one of x, y, z")
        if self.density_scale is not None and not self.density_scale > 0:
            raise ValueError("density_scale must be > 0 (or None for automatic)")
        if not self.bilateral_sigma > 0:
            raise ValueError("bilateral_sigma must be > 0")
        if self.adaptive_step not in ADAPTIVE_STEPS:
            raise ValueError(f"adaptive_step {self.adaptive_step!r}: use one of {', '.join(map(str, ADAPTIVE_STEPS))}")
        if not 0 <= self.adaptive_tolerance <= 1:
            raise ValueError("adaptive_tolerance must be in [0, 1]")
        if self.adaptive_lattice not in ADAPTIVE_LATTICE:
            raise ValueError(f"adaptive_lattice {self.adaptive_lattice!r}: use one of {', '.join(ADAPTIVE_LATTICE)}")

    @property
    def march_steps(self) -> int | None:
        """N of ``march-N``, None for the closed-form methods."""
        match = _MARCH.match(self.method)
        return int(match.group(1)) if match else None

    def resolved_fog_size(self, image_size) -> tuple[int, int]:
        """The fog texture size for an image of ``image_size`` (w, h); the pixel method is always full,
        the adaptive method's is its lattice (:func:`fogcore.adaptive.lattice_size`)."""
        if self.method == "adaptive":
            from ..adaptive import lattice_size

            return lattice_size(image_size, self.adaptive_step)
        if self.fog_size == "full" or self.method == "pixel":
            return int(image_size[0]), int(image_size[1])
        return self.fog_size
