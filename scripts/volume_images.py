"""Remake the README's figure 10 bridge pair: ``fogdesign render`` beside the exported Mitsuba 3 scene.

    PYTHONPATH=. .venv/bin/python scripts/volume_images.py [--spp 64] [--out docs/images]

Writes ``volume-bridge-fogdesign.png`` (the renderer, 800x600, the figure's default method) and
``volume-bridge-mitsuba.png`` (``fogdesign export mitsuba`` on a 128^3 grid, path-traced with
``scalar_rgb`` at ``--spp`` samples a pixel, sRGB-encoded as Mitsuba writes an 8-bit PNG). The
Mitsuba render took 9 minutes at 64 spp on the 2-core development VM.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "scenes" / "fig10-bridge-wind.json"
SCENE = ROOT / "scenes" / "bridge.json"


def fogdesign(*args: str) -> None:
    """Run the command line as a user would (``python -m fogcore.cli``), stopping on a failure."""
    subprocess.run([sys.executable, "-m", "fogcore.cli", *args], check=True, cwd=ROOT)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spp", type=int, default=64, help="Mitsuba samples per pixel (default 64)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "images", help="folder for the two PNGs")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    fogdesign("render", str(DESIGN), "--scene", str(SCENE), "--out", str(args.out / "volume-bridge-fogdesign.png"))

    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    with tempfile.TemporaryDirectory() as folder:
        fogdesign("export", "mitsuba", str(DESIGN), "--scene", str(SCENE), "--resolution", "128,128,128",
                  "--out", folder)
        scene = mi.load_file(str(Path(folder) / "scene.xml"))
        start = time.perf_counter()
        image = mi.render(scene, spp=args.spp)
        seconds = time.perf_counter() - start
        bitmap = mi.Bitmap(image).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
        bitmap.write(str(args.out / "volume-bridge-mitsuba.png"))
    print(f"wrote {args.out / 'volume-bridge-fogdesign.png'} and {args.out / 'volume-bridge-mitsuba.png'} "
          f"(Mitsuba {args.spp} spp in {seconds / 60:.1f} min)")


if __name__ == "__main__":
    main()
