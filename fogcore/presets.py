"""Ready-made fogs: starting points a user instantiates to their own scene.

Each preset is built only from the term families of :mod:`fogcore.terms` and
the wind (no image textures), authored in metres over :data:`REFERENCE_BOUNDS`
(the bundled 200 m countryside valley, on which the gallery's thumbnails are
rendered). :func:`instantiate` fits it to another scene's bounds with
:func:`fogcore.fit.fit_to_scene`: the floor centre of the box is the anchor,
horizontal lengths scale with its width and heights with its height range, and
extinctions keep the visibility relative to the width, so the fog keeps its place
and look relative to the scene, over a 20 cm object as over a 5 km city. Seen from a
camera outside the scene (a mesh's framing camera, :meth:`fogcore.scene.Camera.frame_bounds`)
each term is made no heavier along that view than it is along the valley's default
view (:data:`REFERENCE_EYE`), so a user's own model is seen through the fog, not walled off.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from . import io
from .design import FogDesign, Inscattering
from .fit import SceneFit, SceneFrame, fit_to_scene
from .new_terms import view_rays
from .terms import Constant, Cosine, Gaussian, Height, Line, Polynomial
from .wind import Wind

REFERENCE_BOUNDS = ((-100.0, -1.848, -101.242), (100.0, 27.292, 100.562))
"""The box (min, max; metres) the presets are authored for: ``scenes/countryside.json``'s bounds."""
REFERENCE_EYE = (-55.0, 23.567, 88.0)
"""Where the presets are authored to be seen from (metres): ``scenes/countryside.json``'s default camera."""


@dataclass(frozen=True)
class Preset:
    """``name`` (what ``fogdesign new --preset`` takes), ``title`` and ``summary`` (what the gallery
    shows) and ``build`` (makes the design over :data:`REFERENCE_BOUNDS`)."""

    name: str
    title: str
    summary: str
    build: Callable[[], FogDesign]

    def design(self) -> FogDesign:
        """The design over :data:`REFERENCE_BOUNDS` as the loader reads it back (directions unit length)."""
        return io.from_dict(io.to_dict(self.build()), source=f"<preset {self.name}>")


def _valley_morning_mist() -> FogDesign:
    return FogDesign(
        name="valley morning mist",
        fog_color=(0.80, 0.80, 0.82), max_distance=1000.0, sky_distance=260.0,
        inscattering=Inscattering(color=(1.0, 0.78, 0.52), strength=0.9, exponent=6.0),
        wind=Wind(velocity=(0.4, 0.0, 0.15)),
        terms=(
            Constant(weight=0.002, name="morning haze"),
            Height(weight=0.06, base=0.0, falloff=0.3, name="mist on the valley floor", wind=0.0),
            Gaussian(weight=0.025, center=(25.0, 0.0, -10.0), sigma=30.0, name="thicker along the stream",
                     wind=0.0),
            Cosine(weight=0.0008, direction=(0.8, 0.0, 0.6), wavelength=55.0, phase=0.0, name="thicker banks"),
        ))


def _ground_fog() -> FogDesign:
    # A slab on the scene's floor (a polynomial across y, zero outside it: nothing below the floor, so
    # an object over a void is not seen through a wall), densest at the bottom, gone 6 m up;
    # half-buried gaussians make the cover uneven (a cosine would stripe the sky: it does not fade).
    return FogDesign(
        name="ground fog",
        fog_color=(0.72, 0.74, 0.77), max_distance=1000.0, sky_distance=320.0,
        inscattering=Inscattering(color=(1.0, 0.92, 0.8), strength=0.35, exponent=10.0),
        terms=(
            Constant(weight=0.0012, name="clear air"),
            Polynomial(weight=0.5, axes=((0.0, 1.0, 0.0),), half_width=(3.0,), offset=(1.152,), tiling="none",
                       control=(1.0, 1.0, 0.45, 0.12, 0.0), name="ground layer", wind=0.0),
            Gaussian(weight=0.08, center=(-40.0, 0.0, 40.0), sigma=9.0, name="deeper patch", wind=0.0),
            Gaussian(weight=0.08, center=(30.0, -1.0, -20.0), sigma=12.0, name="deeper patch 2", wind=0.0),
        ))


def _sea_fog_bank() -> FogDesign:
    # A bank over the far corner of the valley (along q = (x - z) / sqrt 2), its front soft, its top
    # below the hill tops, its billows the bumps of the control values; the wind blows it in.
    return FogDesign(
        name="sea fog bank rolling in",
        fog_color=(0.78, 0.80, 0.83), max_distance=1000.0, sky_distance=300.0,
        inscattering=Inscattering(color=(1.0, 0.95, 0.85), strength=0.3, exponent=8.0),
        wind=Wind(velocity=(-1.6, 0.0, 1.6)),
        terms=(
            Constant(weight=0.0015, name="damp air", wind=0.0),
            Polynomial(weight=0.1, axes=((0.7071, 0.0, -0.7071), (0.0, 1.0, 0.0)), half_width=(80.0, 10.0),
                       offset=(65.0, 8.2), tiling="none", name="fog bank",
                       control=((0.0, 0.0, 0.0, 0.0), (0.8, 0.6, 0.2, 0.0), (1.0, 1.0, 0.5, 0.0),
                                (1.0, 0.7, 0.2, 0.0), (1.0, 1.0, 0.6, 0.0), (1.0, 0.8, 0.3, 0.0),
                                (1.0, 1.0, 0.4, 0.0))),
        ))


def _city_haze() -> FogDesign:
    return FogDesign(
        name="city haze",
        fog_color=(0.66, 0.62, 0.55), max_distance=1000.0, sky_distance=180.0, max_opacity=0.92,
        inscattering=Inscattering(color=(1.0, 0.8, 0.55), strength=0.45, exponent=4.0),
        wind=Wind(velocity=(0.6, 0.0, 0.0)),
        terms=(
            Constant(weight=0.0045, name="smog"),
            Height(weight=0.01, base=0.0, falloff=0.035, name="inversion layer", wind=0.0),
            Cosine(weight=0.0015, direction=(0.7, 0.0, -0.7), wavelength=90.0, phase=0.0, name="plumes"),
        ))


def _fog_in_hollows() -> FogDesign:
    # A slab of fog from the floor to a flat top (about 3.5 m up) fills every dip below it, a lake
    # of fog; gaussians thicken it where the countryside's stream runs.
    return FogDesign(
        name="fog pooled in hollows",
        fog_color=(0.74, 0.77, 0.82), max_distance=1000.0, sky_distance=400.0,
        inscattering=Inscattering(color=(1.0, 0.9, 0.75), strength=0.4, exponent=8.0),
        terms=(
            Constant(weight=0.001, name="clear air"),
            Polynomial(weight=0.3, axes=((0.0, 1.0, 0.0),), half_width=(2.7,), offset=(0.852,), tiling="none",
                       control=(1.0, 1.0, 1.0, 1.0, 0.8, 0.0), name="pooled fog", wind=0.0),
            Gaussian(weight=0.12, center=(20.0, -1.0, 10.0), sigma=14.0, name="thicker in the stream bed",
                     wind=0.0),
        ))


def _drifting_wisps() -> FogDesign:
    # Wisps are line segments (a line potential falls off over 1 / sqrt(d), about 4 m) at different
    # heights, drifting with the wind at different speeds (wind factors) for depth.
    wisps = [((-70.0, 6.0, 30.0), (0.95, 0.05, -0.3), 70.0, 1.0), ((-30.0, 10.0, -40.0), (0.9, 0.0, 0.44), 60.0, 0.8),
             ((-10.0, 4.0, 50.0), (0.98, -0.02, -0.2), 50.0, 1.2), ((20.0, 14.0, -70.0), (0.85, 0.08, 0.52), 80.0, 0.6),
             ((-60.0, 9.0, -10.0), (0.99, 0.0, 0.1), 45.0, 1.0), ((10.0, 5.0, 10.0), (0.8, 0.05, -0.6), 40.0, 0.9)]
    return FogDesign(
        name="light drifting wisps",
        fog_color=(0.84, 0.86, 0.89), max_distance=1000.0, sky_distance=500.0,
        inscattering=Inscattering(color=(1.0, 0.9, 0.7), strength=0.35, exponent=8.0),
        wind=Wind(velocity=(1.5, 0.0, 0.4)),
        terms=(Constant(weight=0.0008, name="thin veil"),
               *(Line(weight=0.12, point=p, direction=d, length=n, c=1.0, d=0.3, wind=w, name=f"wisp {i + 1}")
                 for i, (p, d, n, w) in enumerate(wisps))),
    )


PRESETS: dict[str, Preset] = {p.name: p for p in (
    Preset("valley-morning-mist", "Valley morning mist",
           "Mist on the valley floor, thicker along the stream, lit warm by a low sun", _valley_morning_mist),
    Preset("ground-fog", "Ground fog", "A dense knee-high layer over the whole ground, clear above", _ground_fog),
    Preset("sea-fog-bank", "Sea fog bank", "A thick bank rolling in with the wind from one side", _sea_fog_bank),
    Preset("city-haze", "City haze", "Brownish smog under an inversion, the distance fades", _city_haze),
    Preset("fog-in-hollows", "Fog pooled in hollows", "Flat-topped fog filling every dip, hills above it",
           _fog_in_hollows),
    Preset("drifting-wisps", "Light drifting wisps", "A thin, uneven veil drifting through the scene",
           _drifting_wisps),
)}
"""The presets by name, in the gallery's order."""


def preset(name: str) -> Preset:
    """The preset called ``name``; ValueError naming the choices for an unknown one."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"no preset {name!r}; choose one of {', '.join(PRESETS)}") from None


def _starter() -> FogDesign:
    return FogDesign(name="new fog", terms=(Constant(weight=0.002, name="haze"),
                                            Height(weight=0.02, base=0.0, falloff=0.15, name="ground fog")))


def starter(bounds=REFERENCE_BOUNDS, eye=None) -> FogDesign:
    """What File > New opens over a scene of ``bounds`` ((2, 3): min, max, scene units) seen from
    ``eye``: a light haze and some ground fog, authored over :data:`REFERENCE_BOUNDS` and fitted as
    the presets are (a 50 m model gets a max distance of 250 m, not the valley's 1000 m), and seen
    from an ``eye`` outside ``bounds`` made no heavier than as authored (:func:`instantiate`). Over the
    reference box itself (the bundled countryside, whose float32 bounds differ from it in the fifth
    figure) it is fitted from that box to itself, the identity: exactly as authored, seen from an eye
    inside it (the countryside's cameras); from outside (``countryside.glb`` opened as a mesh) made
    lighter as over any other mesh."""
    low, high = (np.asarray(b, dtype=np.float64) for b in bounds)
    reference = np.asarray(REFERENCE_BOUNDS, dtype=np.float64)
    if np.allclose((low, high), reference, rtol=0, atol=1e-4 * float(np.max(reference[1] - reference[0]))):
        low, high = reference
    return _fitted(_starter(), (low, high), eye)


def instantiate(name: str, bounds=REFERENCE_BOUNDS, eye=None) -> FogDesign:
    """Preset ``name`` fitted to a scene of ``bounds`` ((2, 3): min, max, scene units).

    ``eye``: where the scene is seen from (its default camera). The presets are authored with the
    eye inside the valley, and their sky distance (the fog a sky pixel sees) scales with the scene;
    from an eye outside the bounds, as a mesh's framing camera is, that distance could end before
    the scene does (a 50 m model seen from 83 m got 64 m), so the sky showed none of the fog in front
    of it. It then reaches the bounds' farthest corner from the eye, within the max distance. From such an
    eye each term is also made no heavier along the view than as authored along the valley's
    (:func:`_seen_as_authored`): the fog between a framing camera and the model had walled it off."""
    return _fitted(preset(name).design(), bounds, eye)


def _fitted(design: FogDesign, bounds, eye) -> FogDesign:
    """``design`` (authored over :data:`REFERENCE_BOUNDS`) fitted to ``bounds``, seen from ``eye`` (or None)."""
    fitted = fit_to_scene(design, REFERENCE_BOUNDS, bounds)
    low, high = (np.asarray(b, dtype=np.float64) for b in bounds)
    if eye is None or np.all((low <= eye) & (eye <= high)):   # a camera in the scene (the bundled ones)
        return fitted
    eye = np.asarray(eye, dtype=np.float64)
    return _sky_past_the_scene(_seen_as_authored(design, fitted, (low, high), eye), (low, high), eye)


def _fills_space(term) -> bool:
    """True for a term with no place, the same everywhere on average: a haze (constant), its ripples
    (cosine, periodic polynomial)."""
    return term.type in ("constant", "cosine") or (term.type == "polynomial" and term.tiling != "none")


def _stretched(term) -> bool:
    """True for a term the fit maps by ``A = diag(h, v, h)`` as a whole (a height fog, a polynomial's
    layers); the radial families stay round (:mod:`fogcore.fit`)."""
    return term.type in ("height", "polynomial")


def _mean_view_depth(term, rays) -> float:
    """The mean optical depth of ``term`` over ``rays`` ((origins, ends), :func:`fogcore.new_terms.view_rays`)."""
    return float(np.mean(term.optical_depth(*rays)))


def _mean_view_length(rays, bounds) -> float:
    """The mean length of ``rays`` ((origins, ends) over ``bounds``), in widths ``W`` of the bounds' frame."""
    origins, ends = rays
    return float(np.mean(np.linalg.norm(ends - origins, axis=1))) / SceneFrame.of(bounds).width


def _seen_as_authored(authored: FogDesign, fitted: FogDesign, bounds, eye) -> FogDesign:
    """``fitted`` (``authored`` fitted to ``bounds``) seen from ``eye`` outside ``bounds``, as a mesh's
    framing camera is: the weight of each term that is heavier over that view than as authored over
    the valley's (:data:`REFERENCE_EYE`) divided down to it (a lighter one keeps its weight).
    ``bounds``: (min, max) arrays; ``eye``: (3,) array, scene units.

    The fit keeps the optical depth along mapped *horizontal* paths. Two things make the view of a
    user's own mesh heavier than the authored view of the valley: (1) a mesh's framing camera stands
    outside the scene, its rays to the scene's box 2.6 to 2.8 times as long for the scene's width as the
    valley camera's (it sees a mesh's surfaces 1.3 to 1.6 widths away, the valley's at a third of one),
    most of that through the haze between the camera and the model; so a term that fills space is
    divided by the ratio of the mean view ray lengths (in widths); a placed term by the ratio of its mean
    optical depth over the two views' rays. (2) Over a scene taller for its width than the valley
    (``v > h``) a height fog or polynomial, stretched up by ``v`` but divided by ``h``, is ``v / h``
    times heavier along a vertical path (a 0.3 m object on a table: 3.7 times), so it is divided by
    ``v / h`` too: then no path through it is heavier than its authored counterpart."""
    fit = SceneFit.between(REFERENCE_BOUNDS, bounds)
    stretch = float(fit.scale[1] / fit.scale[0])
    view, authored_view = view_rays(bounds, eye), view_rays(REFERENCE_BOUNDS, REFERENCE_EYE)
    longer = _mean_view_length(view, bounds) / _mean_view_length(authored_view, REFERENCE_BOUNDS)
    terms = []
    for before, after in zip(authored.terms, fitted.terms):
        if _fills_space(after):
            ratio = longer
        else:
            was = _mean_view_depth(before, authored_view)
            ratio = _mean_view_depth(after, view) / was if was > 0 else 1.0
            if _stretched(after):
                ratio = max(ratio, stretch)
        terms.append(replace(after, weight=float(f"{after.weight / ratio:.4g}")) if ratio > 1 + 1e-6 else after)
    return replace(fitted, terms=tuple(terms))


def _sky_past_the_scene(design: FogDesign, bounds, eye) -> FogDesign:
    """``design`` with its sky distance reaching the farthest corner of ``bounds`` from ``eye`` (outside
    them; arrays, scene units), within its max distance (:func:`instantiate`)."""
    low, high = bounds
    if design.sky_distance is None:
        return design
    far = float(np.linalg.norm(np.maximum(np.abs(eye - low), np.abs(high - eye))))
    sky = min(max(design.sky_distance, far), design.max_distance)
    return replace(design, sky_distance=sky) if sky != design.sky_distance else design
