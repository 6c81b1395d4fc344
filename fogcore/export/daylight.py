"""The editor's daylight as a path tracer's lights: what the Mitsuba 3 and Blender exports both emit.

The editor shades (:mod:`fogcore.render.scene_pass`, linear RGB)
``albedo * (ambient + sun.color * sun.intensity * max(0, n . sun))``, ``n`` on the side of the face in view
(both sides shaded, as the exports' meshes are: Mitsuba's ``twosided`` diffuse, Cycles' BSDFs), and draws
``sky_color`` behind. A Lambertian surface of albedo ``albedo`` under a directional light of irradiance ``E``
(normal incidence) leaves radiance ``albedo * E * cos / pi``, and under a uniform sky of radiance ``S`` that it
sees whole leaves ``albedo * S``: so the sun's irradiance is ``pi * color * intensity`` and the sky's radiance
one whose luminance is the ambient term. A path tracer's sky both lights the scene and is seen behind it, so it
keeps the sky's hue at the ambient's brightness (:func:`sky_radiance`); an open ground then renders as the
editor's within the hue.
"""
from __future__ import annotations

import numpy as np

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])
"""Rec. 709 weights of linear sRGB (the editor's colours)."""


def sun_irradiance(sun) -> np.ndarray:
    """The sun's irradiance on a surface facing it, linear RGB, W/m^2 in the renderers' units: ``pi * color *
    intensity`` (a Lambertian surface then shows ``albedo * color * intensity * cos``, as the editor)."""
    return np.pi * np.asarray(sun.color, float) * float(sun.intensity)


def sky_radiance(scene) -> np.ndarray:
    """The constant sky's radiance, linear RGB: ``sky_color`` scaled so that its luminance is ``scene.ambient``
    (an unoccluded Lambertian surface then gets the editor's ambient light); a black sky gives grey ambient."""
    sky = np.asarray(scene.sky_color, float)
    ambient = float(scene.ambient)
    luminance = float(LUMINANCE @ sky)
    return sky * (ambient / luminance) if luminance > 0 else np.full(3, ambient)
