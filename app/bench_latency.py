"""Editor latency: time from a slider change to the new frame on screen.

Opens the editor at 1280x720 viewport size on a design (default scenes/mix16.json),
then sweeps the selected term's weight slider (held down, as a drag); each step is
timed from the slider's setValue to the GL window's frameSwapped signal (the
frame handed to the window system). The sweep runs twice on the same window: with
the interactive preview off (every frame full quality) and on (frames while the
slider is held are previews, see app/preview.py). Then the time to the refined
(full-quality) frame: from the slider's release to its frame, and from the last
change of a slider that is held still (the idle wait plus a full frame).
Prints medians and 95th percentiles in milliseconds, paintGL's phases, and how many of
the frames kept their scene pass (a slider changes only the fog: the viewport reuses the
scene pass, see app/viewport.py; ``--no-reuse-scene`` redraws it every frame, as before).
Run: ``xvfb-run -a fogdesign bench-editor`` or ``python -m app.bench_latency``.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from fogcore.render import MAX_IMAGE_SIDE, parse_size

ROOT = Path(__file__).resolve().parent.parent


def _p95(values):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(0.95 * (len(values) - 1))))] if values else float("nan")


def _summary(times):
    return {"median_ms": statistics.median(times) if times else float("nan"), "p95_ms": _p95(times),
            "n": len(times)}


def measure(design: str, scene: str, size=(1280, 720), steps: int = 60, refines: int = 5,
            reuse_scene: bool = True, up: str | None = None) -> dict:
    from PySide6.QtCore import QElapsedTimer
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from .mainwindow import MainWindow
    from .viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = MainWindow()
    if scene and Path(scene).exists():
        window.open_scene(scene, up)              # up: the scene mesh's up axis (fogdesign bench-editor --up)
    if not window.open_design(design):
        raise SystemExit(f"cannot open {design}")
    window.show()
    vp = window.viewport
    vp.reuse_scene = reuse_scene
    # make the viewport itself size x height
    extra_w, extra_h = window.width() - vp.width(), window.height() - vp.height()
    window.resize(size[0] + extra_w, size[1] + extra_h)
    deadline = time.perf_counter() + 20
    while (vp.frames < 3 or (vp.width(), vp.height()) != tuple(size)) and time.perf_counter() < deadline:
        app.processEvents()
        window.resize(size[0] + window.width() - vp.width(), size[1] + window.height() - vp.height())
    window.document.select(0)
    app.processEvents()
    slider = window.inspector.common.weight.slider
    swapped = []
    # a swap of a window composition that carries no new frame (a label repaint) does not count
    vp.frameSwapped.connect(lambda: swapped.append((time.perf_counter(), vp.frames, vp.last_quality,
                                                    dict(vp.timings, scene_reused=vp.last_scene_reused))))
    clock = QElapsedTimer()

    def wait_frame(quality=None, timeout_ms=10000, after=None):
        """(time, quality, phases) of the first swap of a frame painted after this call (and ``after()``)."""
        frames = vp.frames
        if after is not None:
            after()
        clock.start()
        while clock.elapsed() < timeout_ms:
            app.processEvents()
            for when, count, q, timings in swapped:
                if count > frames and (quality is None or q == quality):
                    return when, q, timings
        return None

    def settle(ms):
        clock.start()
        while clock.elapsed() < ms:
            app.processEvents()

    def sweep():
        times, phases, qualities = [], [], []
        slider.setSliderDown(True)
        for i in range(steps):
            position = int(slider.maximum() * (0.2 + 0.6 * (i % 20) / 19))
            if position == slider.value():
                position += 1
            swapped.clear()
            t0 = time.perf_counter()
            got = wait_frame(after=lambda: slider.setValue(position))
            if got:
                times.append((got[0] - t0) * 1000)
                qualities.append(got[1])
                phases.append(got[2])
        slider.setSliderDown(False)
        settle(600)
        out = _summary(times)
        out["qualities"] = sorted(set(qualities))
        out["scales"] = sorted({int(p["scale"]) for p in phases if "scale" in p})
        out["scene_reused"] = sum(1 for p in phases if p.get("scene_reused"))
        out["phases"] = {k: statistics.median(p[k] for p in phases if k in p) for k in
                         ("design", "render", "blit", "keep", "depth", "overlays", "total")
                         if any(k in p for p in phases)}
        return out

    info = {"renderer": vp.ctx.info.get("GL_RENDERER", "?") if vp.ctx else "?", "size": (vp.width(), vp.height()),
            "reuse_scene": reuse_scene}
    window.view.set_progressive(False)
    settle(300)
    info["full"] = sweep()
    window.view.set_progressive(True)
    settle(300)
    info["preview"] = sweep()

    release, still = [], []
    for i in range(refines):
        slider.setSliderDown(True)
        slider.setValue(int(slider.maximum() * (0.3 + 0.1 * i)))
        wait_frame("preview")
        swapped.clear()
        t0 = time.perf_counter()
        got = wait_frame("full", after=lambda: slider.setSliderDown(False))  # the release: a full frame at once
        if got:
            release.append((got[0] - t0) * 1000)
        settle(400)
        slider.setSliderDown(True)
        swapped.clear()
        t0 = time.perf_counter()
        got = wait_frame("full", after=lambda: slider.setValue(int(slider.maximum() * (0.35 + 0.1 * i))))
        if got:
            still.append((got[0] - t0) * 1000)
        slider.setSliderDown(False)
        settle(400)
    info["refine_release"] = _summary(release)
    info["refine_still"] = _summary(still)
    info["undo_steps"] = window.document.undo_stack.count()
    info["render_error"] = vp.renderer_error
    window.document.undo_stack.setClean()
    window.close()
    return info


def main(args=None) -> int:
    from .preview import IDLE_MS

    if args is None or isinstance(args, list):
        parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
        parser.add_argument("--design", default=str(ROOT / "scenes" / "mix16.json"))
        parser.add_argument("--scene", default=str(ROOT / "scenes" / "countryside.json"))
        parser.add_argument("--size", default="1280x720")
        parser.add_argument("--steps", type=int, default=60)
        parser.add_argument("--no-reuse-scene", dest="reuse_scene", action="store_false",
                            help="redraw the scene pass every frame (the editor before it kept it)")
        args = parser.parse_args(args)
    w, h = parse_size(args.size, "--size", MAX_IMAGE_SIDE)
    reuse = getattr(args, "reuse_scene", True)
    info = measure(args.design, args.scene, (w, h), args.steps, reuse_scene=reuse, up=getattr(args, "up", None))
    print(f"editor latency, slider change -> frame swapped, {Path(args.design).name} on "
          f"{Path(args.scene).name}, viewport {info['size'][0]}x{info['size'][1]}, {info['renderer']}, "
          f"scene pass {'kept when only the fog changes' if reuse else 'redrawn every frame'}")

    def phases(p):
        return ", ".join(f"{k} {v:.1f}" for k, v in p.items() if v >= 0.05)

    for key, label in (("full", "interactive preview off (every frame full quality)"),
                       ("preview", "interactive preview on (frames while dragging)")):
        r = info[key]
        print(f"  {label}: {r['n']} steps, median {r['median_ms']:.1f} ms, p95 {r['p95_ms']:.1f} ms "
              f"[{'/'.join(r['qualities'])} frames"
              + (f" at 1/{', 1/'.join(str(v) for v in r['scales'])} each side" if r["scales"] else "")
              + f"; scene pass kept in {r['scene_reused']}; paintGL ms: {phases(r['phases'])}]")
    for key, label in (("refine_release", "slider released -> full frame"),
                       ("refine_still", f"slider held still -> full frame (idle {IDLE_MS} ms + a full frame)")):
        r = info[key]
        print(f"  {label}: median {r['median_ms']:.1f} ms, p95 {r['p95_ms']:.1f} ms ({r['n']} times)")
    print(f"  the sweeps made {info['undo_steps']} undo step(s)")
    if info["render_error"]:
        print(f"  render error: {info['render_error']}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
