"""The three.js export in headless Chromium (WebGL 2 on SwiftShader): its f per pixel against
`fogdesign render` of the same design, scene, camera and time, away from silhouette edges."""
from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image
from numpy.lib.stride_tricks import sliding_window_view

import browser
from browser import THREE
from designs import ROOT
from fogcore.export.threejs import CDN, THREE_VERSION

DESIGN = ROOT / "scenes" / "fig10-bridge-wind.json"
SCENE = ROOT / "scenes" / "countryside.json"
SIZE = (160, 120)
TIME = 3.0
#: f per pixel, page vs renderer, on pixels whose 3x3 neighbourhood is all geometry at depths within
#: 3 % (or all sky): measured max 1.3e-3 (99th percentile 1e-4), from depth-buffer precision.
F_TOLERANCE = 4e-3


def fogdesign(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    assert (THREE / "package.json").is_file(), "three.js is missing: `make test` installs it (scripts/npm-deps.sh)"
    assert json.loads((THREE / "package.json").read_text())["version"] == THREE_VERSION
    out = tmp_path_factory.mktemp("threejs") / "page"
    run = fogdesign("export", "threejs", str(DESIGN), "--scene", str(SCENE), "--camera", "bridge", "--out", str(out),
                    "--size", f"{SIZE[0]}x{SIZE[1]}", "--three", str(THREE))
    assert run.returncode == 0, run.stderr
    return out


def test_the_page_folder_holds_the_files_and_finds_three_locally(page):
    assert sorted(p.name for p in page.iterdir()) == ["fog.glsl", "index.html", "main.js", "scene.glb", "three"]
    html = (page / "index.html").read_text()
    assert '"three": "./three/build/three.module.js"' in html and 'id="play"' in html and 'id="time"' in html
    assert "OrbitControls" in (page / "main.js").read_text()


def test_without_three_the_page_imports_the_pinned_version_from_the_cdn(tmp_path):
    run = fogdesign("export", "threejs", str(DESIGN), "--scene", str(SCENE), "--out", str(tmp_path / "p"))
    assert run.returncode == 0, run.stderr
    assert f'"three": "{CDN}/build/three.module.js"' in (tmp_path / "p" / "index.html").read_text()
    assert not (tmp_path / "p" / "three").exists()


def _render(tmp_path, view: str):
    """``fogdesign render`` of the page's design, scene, camera and time, pixel method at full size: the
    image (H, W, 3) uint8 and the masks of pixels whose 3x3 neighbourhood is all geometry at depths
    within 3 % (interior) or all sky."""
    aux = tmp_path / f"aux-{view}"
    run = fogdesign("render", str(DESIGN), "--scene", str(SCENE), "--camera", "bridge", "--size", f"{SIZE[0]}x{SIZE[1]}",
                    "--method", "pixel", "--fog-size", "full", "--view", view, f"--time={TIME}",
                    "--out", str(tmp_path / f"{view}.png"), "--aux", str(aux))
    assert run.returncode == 0, run.stderr
    world = np.load(aux / "fog_world.npy")
    eye = np.load(aux / "eye.npy")
    hit = np.isfinite(world[..., 0])
    dist = np.where(hit, np.linalg.norm(np.where(hit[..., None], world, 0.0) - eye, axis=-1), np.nan)
    windows = sliding_window_view(np.pad(dist, 1, constant_values=np.nan), (3, 3))
    all_hit = np.all(np.isfinite(windows), axis=(-1, -2))
    filled = np.nan_to_num(windows, nan=0.0)
    spread = filled.max(axis=(-1, -2)) - filled.min(axis=(-1, -2))
    interior = all_hit & (spread < 0.03 * np.nan_to_num(dist, nan=1.0))
    sky = np.all(~np.isfinite(sliding_window_view(np.pad(dist, 1, constant_values=0.0), (3, 3))), axis=(-1, -2))
    assert interior.sum() > 1000 and sky.sum() > 1000
    image = np.asarray(Image.open(tmp_path / f"{view}.png").convert("RGB"))
    return image, aux, interior, sky


def test_page_f_matches_fogdesign_render_per_pixel_away_from_edges(page, tmp_path):
    _, aux, interior, sky = _render(tmp_path, "transmittance")
    reference = np.load(aux / "fog_transmittance.npy")
    f = browser.probe_f(page, TIME)
    assert f.shape == reference.shape
    error = np.abs(f - reference)
    assert error[interior].max() <= F_TOLERANCE, f"geometry: f error {error[interior].max():.2e}"
    assert error[sky].max() <= F_TOLERANCE, f"sky: f error {error[sky].max():.2e}"
    assert np.ptp(reference[interior]) > 0.2          # the fog varies over the picture


def test_page_colour_matches_fogdesign_render_away_from_edges(page, tmp_path):
    """The page lights the scene as the renderer does (Lambert, ambient + sun, lights times pi for
    three.js's physical units). It used the glTF's PBR materials and plain intensities: 27 levels darker
    and greyer on average. Measured now: mean 0.4, 99th percentile 0.5, at most 7.5 levels (8-bit) but
    for one pixel, 15.2 levels, (62, 46): a pinhole in the bridge's stonework through which the renderer
    sees the inside of a stone (a back face, which it lights on the side in view since it shades both
    sides) and the page, rasterising the same edges its own way, the stone's face."""
    reference, _, interior, sky = _render(tmp_path, "final")
    colour = browser.probe(page, TIME, "color") * 255.0
    assert colour.shape == reference.shape
    error = np.abs(colour - reference).max(axis=-1)
    assert error[interior].mean() <= 1.0 and np.percentile(error[interior], 99) <= 2.0, \
        f"geometry: colour error mean {error[interior].mean():.2f}, 99th percentile {np.percentile(error[interior], 99):.2f}"
    assert error[interior].max() <= 16.0, f"geometry: colour error {error[interior].max():.1f} levels"
    assert error[sky].max() <= 1.0, f"sky: colour error {error[sky].max():.2f} levels"


def test_a_bad_scene_or_out_is_one_line(tmp_path):
    run = fogdesign("export", "threejs", str(DESIGN), "--scene", str(tmp_path / "none.json"), "--out", str(tmp_path / "p"))
    assert run.returncode == 1 and run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    (tmp_path / "file").write_text("x")
    run = fogdesign("export", "threejs", str(DESIGN), "--scene", str(SCENE), "--out", str(tmp_path / "file"))
    assert run.returncode == 2 and "--out" in run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    run = fogdesign("export", "threejs", str(DESIGN), "--scene", str(SCENE), "--out", str(mine))
    assert run.returncode == 2 and "its notes.txt is not from an earlier fogdesign export of this kind" in run.stderr
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
    assert not re.search(r"^\.", " ".join(p.name for p in tmp_path.iterdir()))   # no temporary folder left


def _played(page, start: float) -> tuple[float, str]:
    """The page's time readout (s) and its play button's text after playing from ``start`` for the few
    frames headless Chromium draws before it dumps the page (none to five here), 0.25 s a frame."""
    with browser.served(page) as base:
        dom = browser.chromium(f"{base}/index.html?start={start}&step=0.25", "--dump-dom")
    readout = re.search(r'id="time">t = (-?[\d.]+) s<', dom)
    button = re.search(r'id="play">(\w+)<', dom)
    assert readout and button, dom[-500:]
    return float(readout.group(1)), button.group(1)


@pytest.mark.parametrize("loop", [True, False])
def test_the_page_stops_at_the_end_of_an_animation_that_does_not_loop(tmp_path, loop):
    """The page's clock ran on past the end of an animation that does not loop (its tracks held, the
    wind blew the fog away); it stops there now, as the editor's timeline does. A looping one plays
    on: its tracks wrap in the shader and the wind keeps blowing, as the format's loop says."""
    design = json.loads(DESIGN.read_text())
    design["animation"]["loop"] = loop
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    page = tmp_path / "page"
    run = fogdesign("export", "threejs", str(path), "--scene", str(SCENE), "--out", str(page), "--size", "64x48",
                    "--three", str(THREE))
    assert run.returncode == 0, run.stderr
    t, button = _played(page, 25.0)                          # (past the end: the rule holds from the start)
    if loop:
        assert 25.0 <= t < 30.0 and button == "pause"        # playing on, 0.25 s a frame
    else:
        assert t == 20.0 and button == "play"               # stopped at the end


def test_the_pages_title_is_the_design_name_as_text(tmp_path):
    """The name went into <title> raw: '</title><b>x' ended the title and put markup in the page."""
    from html.parser import HTMLParser

    design = json.loads(DESIGN.read_text())
    design["name"] = 'mist </title><b>x & "y"'
    path = tmp_path / "odd.json"
    path.write_text(json.dumps(design))
    run = fogdesign("export", "threejs", str(path), "--scene", str(SCENE), "--out", str(tmp_path / "p"))
    assert run.returncode == 0, run.stderr
    titles = []

    class Titles(HTMLParser):
        def handle_starttag(self, tag, attrs):
            self.inside = tag == "title"

        def handle_data(self, data):
            if getattr(self, "inside", False):
                titles.append(data)
                self.inside = False

    Titles(convert_charrefs=True).feed((tmp_path / "p" / "index.html").read_text())
    assert titles[0] == 'fog: mist </title><b>x & "y"'
