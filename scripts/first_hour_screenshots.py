"""Screenshots of a new user's first hour for the README: run under Xvfb.

    xvfb-run -a -s "-screen 0 1920x1080x24" python scripts/first_hour_screenshots.py

Writes docs/images/preset-gallery.png (File > New from Preset) and editor-preset-<preset>-<scene>.png:
two presets fitted to a 20 cm tabletop and to a 2 km town, both made here with trimesh (not shipped),
each the whole editor window with the design just made by New from Preset, seen from a low camera.
"""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import trimesh

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ["FOGDESIGN_CONFIG_DIR"] = tempfile.mkdtemp(prefix="fogdesign-screenshots-")

from screenshots import screen_grab, settle, settle_frame  # noqa: E402  (scripts/screenshots.py)

PRESETS_SHOWN = ("ground-fog", "sea-fog-bank")


def _coloured(mesh: trimesh.Trimesh, rgb) -> trimesh.Trimesh:
    mesh.visual.vertex_colors = np.tile([*rgb, 255], (len(mesh.vertices), 1)).astype(np.uint8)
    return mesh


def tabletop(path: Path) -> Path:
    """A 20 cm square board with a ball, a cube, a ring and a cylinder on it (metres, y up)."""
    up = trimesh.transformations.rotation_matrix(-np.pi / 2, (1, 0, 0))  # trimesh's z up -> y up
    parts = [_coloured(trimesh.creation.box(extents=(0.2, 0.006, 0.2)), (150, 110, 80))]
    parts[0].apply_translation((0, -0.003, 0))
    ball = _coloured(trimesh.creation.icosphere(subdivisions=3, radius=0.025), (200, 60, 50))
    ball.apply_translation((-0.045, 0.025, 0.03))
    cube = _coloured(trimesh.creation.box(extents=(0.04, 0.04, 0.04)), (70, 110, 190))
    cube.apply_transform(trimesh.transformations.rotation_matrix(0.5, (0, 1, 0)))
    cube.apply_translation((0.04, 0.02, -0.04))
    ring = _coloured(trimesh.creation.torus(0.03, 0.008), (220, 190, 70))
    ring.apply_transform(up)  # lying on the board
    ring.apply_translation((0.05, 0.008, 0.05))
    post = _coloured(trimesh.creation.cylinder(radius=0.012, height=0.07), (90, 160, 90))
    post.apply_transform(up)
    post.apply_translation((-0.05, 0.035, -0.05))
    trimesh.util.concatenate([*parts, ball, cube, ring, post]).export(path)
    return path


def ground_height(x, z):
    """A basin 2 km across: about 0 in the middle, hills of 60 to 70 m round it (metres)."""
    return 65 * (1 - np.exp(-(x * x + z * z) / 600.0 ** 2)) + 8 * np.sin(x / 150) * np.cos(z / 190)


def town(path: Path) -> Path:
    """2 km of ground rising to hills round a town of 80 blocks, 10 to 70 m high, in the middle."""
    rng = np.random.default_rng(7)
    n = 121
    x, z = np.meshgrid(np.linspace(-1000, 1000, n), np.linspace(-1000, 1000, n))
    y = ground_height(x, z)
    vertices = np.c_[x.ravel(), y.ravel(), z.ravel()]
    i = np.arange(n - 1)[:, None] * n + np.arange(n - 1)[None, :]
    faces = np.concatenate([np.c_[i.ravel(), i.ravel() + n, i.ravel() + 1],
                            np.c_[i.ravel() + 1, i.ravel() + n, i.ravel() + n + 1]])
    ground = _coloured(trimesh.Trimesh(vertices, faces, process=False), (95, 135, 70))
    blocks = []
    for _ in range(80):
        bx, bz = rng.normal(0, 180, 2)
        w, d, h = rng.uniform(20, 45), rng.uniform(20, 45), rng.uniform(10, 70)
        base = ground_height(bx, bz) - 3
        block = _coloured(trimesh.creation.box(extents=(w, h, d)), tuple(int(c) for c in rng.uniform(150, 210, 3)))
        block.apply_translation((bx, base + h / 2, bz))
        blocks.append(block)
    trimesh.util.concatenate([ground, *blocks]).export(path)
    return path


def main(out=ROOT / "docs" / "images") -> int:
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from app.mainwindow import MainWindow
    from app.preset_gallery import PresetGallery
    from app.viewport import default_format
    from fogcore.scene import Camera

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    folder = Path(tempfile.mkdtemp(prefix="fogdesign-first-hour-"))
    written = []
    gallery = PresetGallery("the open scene (countryside.json)")
    gallery.list.setCurrentRow(2)
    gallery.show()
    settle(app, 500)
    gallery.grab().save(str(out / "preset-gallery.png"))
    written.append("preset-gallery.png")
    gallery.close()
    window = MainWindow()
    window.resize(1600, 950)
    window.show()
    views = {  # a photographer's low views (ground fog is a thin layer, hard to see from above)
        "20cm": Camera(eye=(0.22, 0.085, 0.31), target=(0.0, 0.005, 0.0), fov_y=40.0, near=0.002, far=10.0),
        "2km": Camera(eye=(700.0, 140.0, 900.0), target=(0.0, 0.0, 0.0), fov_y=45.0, near=1.0, far=20000.0),
    }
    for label, mesh in (("20cm", tabletop(folder / "tabletop.ply")), ("2km", town(folder / "town.ply"))):
        window.open_scene(mesh)
        for name in PRESETS_SHOWN:
            window.new_from_preset(name)
            window.viewport.go_to_camera(views[label])
            settle_frame(app, window, 1200)
            file = f"editor-preset-{name}-{label}.png"
            screen_grab(window).save(str(out / file))   # the viewport is a native GL window: from the screen
            written.append(file)
    window.document.undo_stack.setClean()
    window.close()
    print("\n".join(str(out / n) for n in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
