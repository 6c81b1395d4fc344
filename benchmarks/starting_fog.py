"""How heavy the starting fogs are over a user's own scene: the starter (``fogdesign new`` without
``--preset``, the editor's File > New) and every preset, fitted to each scene exactly as ``fogdesign
new --scene`` fits them (the scene's bounds and its default camera's eye), seen from the default camera.

For each scene (the bundled ``scenes/*.json`` meshes and four meshes made here with trimesh into
``/tmp/artistqa/meshes``: a closed 10 x 3 x 8 m room, a 200 x 60 x 200 m city block of boxes, a 0.3 m
tabletop object and a 500 m terrain written z up as an STL, loaded with ``--up z``) it renders the
default view with the project's renderer (standalone EGL, the exact per-pixel method) and prints the mean,
10th and 90th percentile of the fog's transmittance f over the pixels that hit the scene (the sky left
out), and writes the final image and the transmittance view as PNGs into ``/tmp/artistqa/``. Run:

    PYTHONPATH=. python benchmarks/starting_fog.py [--size 480x360] [--out /tmp/artistqa]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fogcore.presets import PRESETS, instantiate, starter  # noqa: E402
from fogcore.render import FogRenderer, RenderSettings  # noqa: E402
from fogcore.render.context import create_context, release_context  # noqa: E402
from fogcore.render.recording import write_png  # noqa: E402
from fogcore.scene import load_scene  # noqa: E402

BUNDLED = ("countryside.json", "bridge.json")


def synthetic_meshes(folder: Path) -> dict[str, tuple[Path, str]]:
    """Write the four test meshes into ``folder``; name -> (file, up axis). Sizes in metres."""
    import trimesh

    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(7)

    def box(extents, centre, rgb):
        m = trimesh.creation.box(extents=extents)
        m.apply_translation(centre)
        m.visual.vertex_colors = np.tile([*rgb, 255], (len(m.vertices), 1)).astype(np.uint8)
        return m

    room = box((10.0, 3.0, 8.0), (0.0, 1.5, 0.0), (200, 190, 170))             # a closed box, seen from outside
    blocks = [box((200.0, 0.4, 200.0), (0.0, 0.2, 0.0), (110, 110, 105))]       # the street level
    for i in range(5):
        for j in range(5):
            height = float(rng.uniform(8.0, 60.0)) if (i, j) != (2, 2) else 60.0
            blocks.append(box((28.0, height, 28.0), (-80.0 + 40.0 * i, height / 2, -80.0 + 40.0 * j),
                              tuple(int(c) for c in rng.integers(120, 220, 3))))
    city = trimesh.util.concatenate(blocks)
    table = trimesh.util.concatenate([box((0.3, 0.01, 0.2), (0.0, 0.005, 0.0), (150, 110, 80)),
                                      box((0.06, 0.08, 0.06), (0.05, 0.05, 0.02), (70, 110, 190)),
                                      box((0.03, 0.15, 0.03), (-0.08, 0.085, -0.04), (200, 60, 50))])
    n = 64
    x, y = np.meshgrid(np.linspace(-250.0, 250.0, n), np.linspace(-250.0, 250.0, n), indexing="ij")
    z = 20.0 * np.sin(x / 70.0) * np.cos(y / 90.0) + 15.0 * np.exp(-((x - 80) ** 2 + (y + 60) ** 2) / 8000.0)
    vertices = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    k = np.arange(n * n).reshape(n, n)
    a, b, c, d = k[:-1, :-1].ravel(), k[1:, :-1].ravel(), k[1:, 1:].ravel(), k[:-1, 1:].ravel()
    terrain = trimesh.Trimesh(vertices, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]))
    files = {"room 10x3x8 m": (room, "room.glb", "y"), "city block 200x60x200 m": (city, "city.glb", "y"),
             "tabletop 0.3 m": (table, "tabletop.glb", "y"), "terrain 500 m (STL, z up)": (terrain, "terrain.stl", "z")}
    out = {}
    for name, (mesh, file, up) in files.items():
        mesh.export(folder / file)
        out[name] = (folder / file, up)
    return out


def designs(scene) -> dict[str, object]:
    """The starter and every preset, fitted as ``fogdesign new --scene`` fits them."""
    bounds, eye = scene.bounds, scene.camera().eye
    return {"starter": starter(bounds, eye), **{name: instantiate(name, bounds, eye) for name in PRESETS}}


def measure(renderer, scene, design, size) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(final sRGB image, f image (h, w) in [0, 1], mask of the pixels that hit the scene)."""
    camera = scene.camera()
    renderer.set_scene(scene)
    renderer.set_design(design)
    renderer.render(camera, size, RenderSettings(method="pixel", view="transmittance"))
    f = renderer.read_image()[..., 0].astype(np.float64) / 255.0
    hit = renderer.read_depth() < 1.0
    renderer.render(camera, size, RenderSettings(method="pixel", view="final"))
    return renderer.read_image(), f, hit


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", default="480x360", help="image size WxH (default 480x360)")
    parser.add_argument("--out", default="/tmp/artistqa", help="folder for the PNGs (default /tmp/artistqa)")
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scenes = {name[:-5]: (ROOT / "scenes" / name, None) for name in BUNDLED}
    scenes.update(synthetic_meshes(out / "meshes"))
    ctx = create_context()
    renderer = FogRenderer(ctx)
    print(f"{'scene':28s} {'design':22s} {'mean f':>7s} {'p10':>6s} {'p90':>6s}  (over the scene's pixels)")
    try:
        for scene_name, (path, up) in scenes.items():
            scene = load_scene(path, up=up)
            stem = scene_name.split()[0]
            for design_name, design in designs(scene).items():
                image, f, hit = measure(renderer, scene, design, size)
                v = f[hit]
                print(f"{scene_name:28s} {design_name:22s} {v.mean():7.3f} {np.percentile(v, 10):6.3f} "
                      f"{np.percentile(v, 90):6.3f}")
                write_png(out / f"{stem}-{design_name}.png", image)
                write_png(out / f"{stem}-{design_name}-f.png",
                          np.repeat((f * 255).round().astype(np.uint8)[..., None], 3, axis=2))
    finally:
        renderer.release()
        release_context(ctx)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
