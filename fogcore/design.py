"""FogDesign: a whole fog, its evaluation and its blend with the scene.

Everything is float64 numpy and vectorised over N points or N segments. The
extinction at point x and time t is

    K(x, t) = sum over enabled terms of rho_i(x - wind_i * D(t))

with D(t) the wind displacement; the tracks of ``animation`` are applied
first (:meth:`FogDesign.at`). Lengths are scene units, times seconds,
extinction 1/length, optical depth dimensionless.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .animation import Animation, assign_on_model, pointer_tokens
from .errors import DesignError
from .families.term import Term, Vec3
from .format_fields import INSCATTERING, TOP
from .reader import Reader
from .wind import Wind, check_time

DEFAULT_FOG_COLOR: Vec3 = TOP.field("fog_color").default


@dataclass(frozen=True)
class Inscattering:
    """``C_fog(u) = fog_color + strength * color * max(0, u . sun)^exponent``."""

    color: Vec3 = INSCATTERING.field("color").default
    strength: float = INSCATTERING.field("strength").default
    exponent: float = INSCATTERING.field("exponent").default


@dataclass(frozen=True)
class FogDesign:
    """An immutable fog design (edit with :func:`dataclasses.replace`).

    Field meanings are those of the fog design file, version 1.
    ``extra`` keeps top-level fields this version does not know.
    """

    terms: tuple[Term, ...] = ()
    name: str = TOP.field("name").default
    fog_color: Vec3 = DEFAULT_FOG_COLOR
    max_distance: float = TOP.field("max_distance").default
    sky_distance: float | None = TOP.field("sky_distance").default
    start_distance: float = TOP.field("start_distance").default
    max_opacity: float = TOP.field("max_opacity").default
    inscattering: Inscattering | None = None
    wind: Wind = field(default_factory=Wind)
    animation: Animation | None = None
    extra: tuple[tuple[str, object], ...] = field(default=(), repr=False)

    # --- time ----------------------------------------------------------------

    def at(self, t: float) -> "FogDesign":
        """The still design at time ``t`` (seconds): the tracks' values written in,
        ``animation`` None.

        The wind is not applied here: it is a translation that
        :meth:`density` and :meth:`optical_depth` apply per term.
        Raises ValueError for a time that is not finite.
        """
        check_time(t)
        if self.animation is None or not self.animation.tracks:
            return self
        tt = self.animation.track_time(t)
        still = replace(self, animation=None)
        for track in self.animation.tracks:
            still = assign_on_model(still, track.target, track.value_at(tt))
        return _unit_directions(still, [track.target for track in self.animation.tracks])

    def wind_displacement(self, t: float) -> np.ndarray:
        """D(t) (3,) in scene units (ValueError for a time that is not finite)."""
        return self.wind.displacement(t)

    def _still_and_shifted(self, t: float):
        """The design at time t (tracks applied) and its (term, shift) pairs: evaluate rho at x - shift."""
        still = self.at(t)
        displacement = still.wind.displacement(t)
        return still, [(term, term.wind * displacement) for term in still.terms if term.enabled]

    # --- evaluation ----------------------------------------------------------

    def density(self, points, t: float = 0.0) -> np.ndarray:
        """K(x, t) (N,) in 1/length at ``points`` (N, 3)."""
        from . import integrals

        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return integrals.design_density(self._still_and_shifted(t)[1], points)

    def optical_depth(self, origins, ends, t: float = 0.0) -> np.ndarray:
        """tau (N,): the exact integral of K along each segment origin -> end."""
        from . import integrals

        origins, ends = _segment_arrays(origins, ends)
        return integrals.design_optical_depth(self._still_and_shifted(t)[1], origins, ends)

    def transmittance(self, origins, ends, t: float = 0.0) -> np.ndarray:
        """f (N,) from each eye ``origins`` to each seen point ``ends``.

        The integral starts ``start_distance`` along the ray (nothing if the
        point is nearer), f = exp(-max(tau, 0)), f = 0 beyond ``max_distance``,
        and f >= 1 - ``max_opacity``; all three as animated at time ``t``.
        """
        from . import integrals

        origins, ends = _segment_arrays(origins, ends)
        still, pairs = self._still_and_shifted(t)
        prepared = integrals.kernels(pairs)
        block = integrals.segments.BLOCK
        n = len(origins)
        f = np.empty(n)
        for lo in range(0, n, block):          # blocks that stay in cache
            o, e = origins[lo:lo + block], ends[lo:lo + block]
            delta = e - o
            length = np.linalg.norm(delta, axis=1)
            start = np.minimum(still.start_distance, length)
            with np.errstate(invalid="ignore", divide="ignore"):
                u = np.where(length[:, None] > 0, delta / np.where(length > 0, length, 1.0)[:, None], 0.0)
            tau = integrals.block_optical_depth(prepared, o + start[:, None] * u, e)
            fb = np.exp(-np.maximum(tau, 0.0))
            fb = np.where(length > still.max_distance, 0.0, fb)
            f[lo:lo + block] = np.maximum(fb, 1.0 - still.max_opacity)
        return f

    def fog_color_along(self, directions, sun=None) -> np.ndarray:
        """C_fog(u) (N, 3) for unit view directions (N, 3); ``sun`` points towards the sun."""
        directions = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        color = np.broadcast_to(np.array(self.fog_color, dtype=np.float64), directions.shape).copy()
        if self.inscattering is not None and sun is not None:
            sun = np.asarray(sun, dtype=np.float64)
            sun = sun / np.linalg.norm(sun)
            cos = np.maximum(directions @ sun, 0.0)
            glow = self.inscattering.strength * cos ** self.inscattering.exponent
            color += glow[:, None] * np.array(self.inscattering.color)
        return color

    def blend(self, scene_colors, f, directions, sun=None) -> np.ndarray:
        """C = f C_in + (1 - f) C_fog(u), linear RGB (N, 3)."""
        scene_colors = np.asarray(scene_colors, dtype=np.float64).reshape(-1, 3)
        f = np.asarray(f, dtype=np.float64).reshape(-1, 1)
        return f * scene_colors + (1.0 - f) * self.fog_color_along(directions, sun)


def _unit_directions(design: FogDesign, targets) -> FogDesign:
    """``design`` with every animated direction (a term's direction or axes) normalised, as the loader does.

    Raises DesignError where an interpolated direction is zero (two keys pointing opposite ways).
    """
    r = Reader("<animated design>")
    terms = list(design.terms)
    for target in targets:
        tokens = pointer_tokens(target)
        if len(tokens) < 3 or tokens[0] != "terms":
            continue
        i, name = int(tokens[1]), tokens[2]
        term = terms[i]
        kind = term.family.field(name).kind
        where = f"/terms/{i}/{name}"
        value = getattr(term, name)
        if kind == "direction":
            unit = r.direction(None, list(value), where)
        elif kind == "axes":
            unit = tuple(r.direction(None, list(a), f"{where}/{j}") for j, a in enumerate(value))
        else:
            continue
        terms[i] = replace(term, **{name: unit})
    if r.problems:
        raise DesignError(r.problems)
    return replace(design, terms=tuple(terms))


def _segment_arrays(origins, ends):
    """(N, 3) float64 origins and ends, either one broadcast against the other."""
    origins = np.asarray(origins, dtype=np.float64).reshape(-1, 3)
    ends = np.asarray(ends, dtype=np.float64).reshape(-1, 3)
    return np.broadcast_arrays(origins, ends)
