"""The Mitsuba 3 and Blender exports render a fogless lit ground as the editor shows it (``fogdesign render none``).

The editor shades ``albedo * (ambient + sun * max(0, n . sun))`` (:mod:`fogcore.render.scene_pass`), ``n`` on the
side of the face in view; the exports light it with a sun of irradiance pi * colour * intensity and a constant
sky whose luminance is the ambient (:mod:`fogcore.export.daylight`), on a two-sided Lambertian diffuse. Before:
Mitsuba drew a quad wound away from the camera black (its ``diffuse`` is one-sided), Cycles drew the ground at a
tenth of Mitsuba's (its colour attribute read as black, a glossy layer on top, a sun of 3 W/m^2 for pi), and
the editor lit a quad wound away from the camera (and the sun) by its ambient alone.

TOLERANCE, linear RGB, on the mean of a 64x48 image of a uniform plane: the editor's PNG is 8-bit sRGB, whose
step near 0.32 linear is 0.0046, so its mean is off by up to 0.0023 (a uniform plane rounds the same in every
pixel); Mitsuba's mean at 16 spp has a sigma of about 0.0005 (pixel sigma 0.028 over 3072 pixels) and Cycles'
less (a point sun, a uniform sky, no shadow in view); no tone mapping enters (the renderers' linear EXR or
film against the editor's sRGB decoded). 0.006 is twice that sum; the defects were 0.03 to 0.3 apart, and a
3 W/m^2 sun for pi alone moves the mean by 0.009.
"""
from __future__ import annotations

import json

import numpy as np
from PIL import Image

from fogcore.export.daylight import LUMINANCE
import browser
from volume_samples import CYCLES_RENDER, mitsuba_render, python

W, H, SPP = 64, 48, 16
TOLERANCE = 0.006
GREY_SKY = [0.5, 0.5, 0.5]
DESIGN = {"format": "fogdesign", "version": 1, "name": "puff", "fog_color": [0.8, 0.8, 0.8],
          "terms": [{"type": "gaussian", "weight": 1.0, "center": [0, 0.5, 0], "sigma": 0.3}]}


def _site(tmp_path, name: str, winding: str, sky=GREY_SKY):
    """A folder ``name``: a 40 x 40 grey plane at y = 0 (MTL Kd 0.5, read as sRGB: albedo 0.216 linear) whose two
    triangles are wound so that their normal is +y (``"up"``, towards the camera and the sun) or -y
    (``"down"``), and two 2 x 1 walls 30 units behind the camera (so that the scene's bounds, the fog's box, have
    a height); the folder. The camera looks down at 45 degrees and sees the plane only."""
    folder = tmp_path / name
    folder.mkdir()
    faces = "f 1 3 2\nf 1 4 3\n" if winding == "up" else "f 1 2 3\nf 1 3 4\n"
    box = "".join(f"v {x} {y} {z}\n" for x in (-0.5, 0.5) for y in (-1, 1) for z in (29.5, 30.5))
    (folder / "m.mtl").write_text("newmtl g\nKd 0.5 0.5 0.5\n")
    (folder / "site.obj").write_text("mtllib m.mtl\nusemtl g\nv -20 0 -20\nv 20 0 -20\nv 20 0 20\nv -20 0 20\n"
                                     + faces + box + "f 5 6 8\nf 5 8 7\nf 9 11 12\nf 9 12 10\n")
    (folder / "site.json").write_text(json.dumps({
        "mesh": "site.obj", "sky_color": sky, "ambient": 0.55,
        "cameras": {"c": {"eye": [0, 4, 4], "target": [0, 0, 0], "fov_y": 30, "near": 0.1, "far": 100}},
        "sun": {"direction": [0.3, 1, 0.2], "color": [1, 0.97, 0.9], "intensity": 1.0}}))
    (folder / "puff.json").write_text(json.dumps(DESIGN))
    return folder


def _editor(folder) -> np.ndarray:
    """The mean linear colour of ``fogdesign render none`` of the site (its sRGB PNG decoded)."""
    python("-m", "fogcore.cli", "render", "none", "--scene", folder / "site.json", "--size", f"{W}x{H}",
           "--out", folder / "editor.png")
    c = np.asarray(Image.open(folder / "editor.png").convert("RGB"), float) / 255
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4).reshape(-1, 3).mean(axis=0)


def _export(folder, fmt: str):
    out = folder / ("mitsuba" if fmt == "mitsuba" else "site.blend")
    python("-m", "fogcore.cli", "export", fmt, folder / "puff.json", "--scene", folder / "site.json",
           "--resolution", "8", "--out", out)
    return out


def _mitsuba(folder) -> np.ndarray:
    """The mean colour of the exported Mitsuba scene rendered without its fog (the medium's scale 0)."""
    image = mitsuba_render(_export(folder, "mitsuba") / "scene.xml", 30.0, (W, H), SPP, fog=False)
    return image.reshape(-1, 3).mean(axis=0)


RENDER_BLENDS = CYCLES_RENDER + f"""
found = {{}}
for path in sys.argv[1:]:
    image = cycles_render(path, {W}, {H}, {SPP}, fog=False)
    scene = bpy.context.scene
    found[path] = {{"mean": image.reshape(-1, 3).mean(axis=0).tolist(),
                   "view": [scene.view_settings.view_transform, scene.view_settings.look,
                            scene.view_settings.exposure, scene.view_settings.gamma]}}
print("fogdesign-means", json.dumps(found))
"""


def _cycles(tmp_path, folders) -> list[dict]:
    """Each site's .blend rendered in Cycles without its fog: its mean colour and its view settings."""
    blends = [_export(folder, "blender") for folder in folders]
    script = tmp_path / "render_blends.py"
    script.write_text(RENDER_BLENDS)
    line = next(line for line in python(script, *blends, timeout=600).stdout.splitlines()
                if line.startswith("fogdesign-means "))
    found = json.loads(line.split(" ", 1)[1])
    return [found[str(blend)] for blend in blends]


def _near(found, expected, what: str) -> None:
    error = np.abs(np.subtract(found, expected)).max()
    print(f"\n{what}: {np.round(found, 4)} against {np.round(expected, 4)}, off by {error:.4f}")
    assert error <= TOLERANCE, f"{what} renders {np.round(found, 4)}, not {np.round(expected, 4)}"


def test_mitsuba_lights_the_ground_as_the_editor_on_either_winding(tmp_path):
    """Either winding renders as the editor's plane, which is the same either way (the editor lit the plane
    wound away from the camera and the sun by its ambient alone: 0.1195 for 0.3231); and under the blue sky, the
    luminance is the editor's."""
    up, down, blue = (_site(tmp_path, name, winding, sky) for name, winding, sky in
                      (("up", "up", GREY_SKY), ("down", "down", GREY_SKY), ("blue", "up", [0.4, 0.58, 0.81])))
    editor = _editor(up)
    _near(_editor(down), editor, "the editor, the plane wound away from the camera")
    _near(_mitsuba(up), editor, "mitsuba, the plane wound towards the camera")
    _near(_mitsuba(down), _editor(down), "mitsuba, the plane wound away from the camera")
    _near(LUMINANCE @ _mitsuba(blue), LUMINANCE @ _editor(blue), "mitsuba's luminance under the blue sky")


def test_cycles_lights_the_ground_as_the_editor_and_as_mitsuba(tmp_path):
    up, down, blue = (_site(tmp_path, name, winding, sky) for name, winding, sky in
                      (("up", "up", GREY_SKY), ("down", "down", GREY_SKY), ("blue", "up", [0.4, 0.58, 0.81])))
    editor = _editor(up)
    cycles_up, cycles_down, cycles_blue = _cycles(tmp_path, [up, down, blue])
    assert cycles_up["view"] == ["Standard", "None", 0.0, 1.0], "a tone-mapping view changes the colours"
    _near(cycles_up["mean"], editor, "cycles, the plane wound towards the camera")
    _near(cycles_down["mean"], _editor(down), "cycles, the plane wound away from the camera")
    _near(LUMINANCE @ cycles_blue["mean"], LUMINANCE @ _editor(blue), "cycles' luminance under the blue sky")
    _near(cycles_blue["mean"], _mitsuba(blue), "cycles against mitsuba under the blue sky")


def test_the_threejs_page_draws_the_plane_wound_away_as_the_one_wound_towards(tmp_path):
    """The page (headless Chromium) draws both sides of a face, as the editor and the offline renderers do: the
    glTF's materials are single-sided (``doubleSided`` false), and three.js culled the plane wound away from
    the camera, leaving the sky where the editor shows the lit ground. Every pixel within 1 level (8-bit) of
    the page of the plane wound towards the camera, the puff of fog included."""
    images = {}
    for winding in ("up", "down"):
        folder = _site(tmp_path, winding, winding)
        python("-m", "fogcore.cli", "export", "threejs", folder / "puff.json", "--scene", folder / "site.json",
               "--camera", "c", "--size", f"{W}x{H}", "--out", folder / "page", "--three", browser.THREE)
        images[winding] = browser.probe(folder / "page", 0.0, "color") * 255.0
    sky = 255.0 * ((1.055 * 0.5 ** (1 / 2.4)) - 0.055)            # the grey sky, sRGB
    assert np.abs(images["up"] - sky).mean() > 10, "the page of the plane wound towards the camera shows no plane"
    error = np.abs(images["down"] - images["up"]).max()
    assert error <= 1.0, f"the plane wound away from the camera draws {error:.1f} levels off the one wound towards"
