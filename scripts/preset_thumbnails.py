"""Render the preset gallery's thumbnails: every preset over the bundled countryside (headless EGL).

    python scripts/preset_thumbnails.py [--out scenes/presets] [--size 320x200] [--camera NAME]

Writes ``<out>/<preset name>.png`` (what File > New from preset shows); rerun it after changing a
preset in ``fogcore/presets.py``.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from PIL import Image  # noqa: E402

from fogcore.presets import PRESETS, instantiate  # noqa: E402
from fogcore.render import FogRenderer, RenderSettings, create_context  # noqa: E402
from fogcore.scene import load_scene  # noqa: E402


def render_presets(scene, out: Path, size, camera=None, names=None, prefix="") -> list[Path]:
    """Each preset (or those in ``names``) fitted to ``scene``, rendered from ``camera`` into
    ``out/<prefix><name>.png``; returns the paths written."""
    out.mkdir(parents=True, exist_ok=True)
    ctx = create_context()
    renderer = FogRenderer(ctx)
    renderer.set_scene(scene)
    written = []
    try:
        for name in names or PRESETS:
            renderer.set_design(instantiate(name, scene.bounds))
            renderer.render(scene.camera(camera), size, RenderSettings(method="pixel"))
            path = out / f"{prefix}{name}.png"
            Image.fromarray(renderer.read_image()).save(path)
            written.append(path)
    finally:
        renderer.release()
        ctx.release()
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "scenes" / "presets"))
    parser.add_argument("--scene", default=str(ROOT / "scenes" / "countryside.json"))
    parser.add_argument("--camera", default=None, help="a camera of the scene (default: the scene's default)")
    parser.add_argument("--size", default="320x200")
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    for path in render_presets(load_scene(args.scene), Path(args.out), (w, h), args.camera):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
