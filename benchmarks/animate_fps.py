"""Frames per second of ``fogdesign animate``, with the split between render, readback and encoding.

    python benchmarks/animate_fps.py [--frames 48] [--sizes 800x600,1280x720] [--method texture]

Records figure 10 (scenes/fig10-bridge-wind.json over scenes/bridge.json, camera
"wind") into a temporary folder as an MP4 (H.264 yuv420p), a GIF and PNG frames,
through the same loop as ``fogdesign animate`` (:func:`fogcore.render.recording.record`),
and prints per output: frames per second over the wall clock (file finishing
included) and milliseconds per frame spent drawing (GPU work waited for),
reading the image back and encoding/writing it. One warm-up frame is drawn
first (shader compilation is not counted).
"""
from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from fogcore import io
from fogcore.render import FogRenderer
from fogcore.render.context import create_context, release_context, renderer_string
from fogcore.render.recording import frame_time, open_writer, record
from fogcore.render.settings import RenderSettings
from fogcore.scene import load_scene

SCENES = Path(__file__).resolve().parents[1] / "scenes"
OUTPUTS = ("out.mp4", "out.gif", "frames")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=48)
    parser.add_argument("--fps", type=float, default=24.0)
    parser.add_argument("--sizes", default="800x600,1280x720")
    parser.add_argument("--method", default="texture")
    args = parser.parse_args()
    design = io.load(SCENES / "fig10-bridge-wind.json")
    scene = load_scene(SCENES / "bridge.json")
    camera = scene.camera("wind")
    settings = RenderSettings(method=args.method)
    ctx = create_context()
    renderer = FogRenderer(ctx)
    renderer.set_scene(scene)
    renderer.set_design(design)
    print(f"animate benchmark: figure 10, {args.frames} frames at {args.fps:g} fps, method {args.method}, "
          f"fog texture {settings.fog_size}; {renderer_string(ctx)}")
    print(f"{'size':>10} {'output':>8} {'frames/s':>9} {'render ms':>10} {'readback ms':>12} {'encode ms':>10}")
    times = [(k, frame_time(0.0, args.fps, k)) for k in range(args.frames)]
    for text in args.sizes.split(","):
        size = tuple(int(v) for v in text.lower().split("x"))
        renderer.render(camera, size, settings, t=0.0)           # warm-up: programs and targets
        for name in OUTPUTS:
            with tempfile.TemporaryDirectory() as folder:
                stats = record(renderer, camera, size, settings, times, open_writer(Path(folder) / name, size,
                                                                                    args.fps))
            n = stats.frames
            print(f"{text:>10} {Path(name).suffix.lstrip('.') or 'png':>8} {stats.fps:9.1f} "
                  f"{1000 * stats.render_s / n:10.1f} {1000 * stats.readback_s / n:12.1f} "
                  f"{1000 * stats.encode_s / n:10.1f}")
    renderer.release()
    release_context(ctx)


if __name__ == "__main__":
    main()
