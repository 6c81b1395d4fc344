"""Editor latency: time from a slider change to the new frame on screen.

Opens the editor at 1280x720 viewport size on a design (default scenes/mix16.json),
then sweeps the selected term's weight slider; each step is timed from the
slider's setValue to the QOpenGLWidget's frameSwapped signal (the frame handed
to the window system). Prints the median and p95 in milliseconds.
Run: ``xvfb-run -a fogdesign bench-editor`` or ``python -m app.bench_latency``.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def measure(design: str, scene: str, size=(1280, 720), steps: int = 60) -> dict:
    from PySide6.QtCore import QElapsedTimer
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from .mainwindow import MainWindow
    from .viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = MainWindow()
    if scene and Path(scene).exists():
        window.open_scene(scene)
    if not window.open_design(design):
        raise SystemExit(f"cannot open {design}")
    window.show()
    vp = window.viewport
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
    vp.frameSwapped.connect(lambda: swapped.append(time.perf_counter()))
    times, render_ms = [], []
    clock = QElapsedTimer()
    slider.setSliderDown(True)
    for i in range(steps):
        position = int(slider.maximum() * (0.2 + 0.6 * (i % 20) / 19))
        if position == slider.value():
            position += 1
        swapped.clear()
        clock.start()
        t0 = time.perf_counter()
        slider.setValue(position)
        while not swapped and clock.elapsed() < 10000:
            app.processEvents()
        if swapped:
            times.append((swapped[0] - t0) * 1000)
            render_ms.append(vp.last_frame_ms)
    slider.setSliderDown(False)
    info = {"renderer": vp.ctx.info.get("GL_RENDERER", "?") if vp.ctx else "?",
            "size": (vp.width(), vp.height()), "steps": len(times), "undo_steps": window.document.undo_stack.count(),
            "render_error": vp.renderer_error}
    window.document.undo_stack.setClean()
    window.close()
    times.sort()
    info["median_ms"] = statistics.median(times) if times else float("nan")
    info["p95_ms"] = times[min(len(times) - 1, int(round(0.95 * (len(times) - 1))))] if times else float("nan")
    info["paint_median_ms"] = statistics.median(render_ms) if render_ms else float("nan")
    return info


def main(args=None) -> int:
    if args is None or isinstance(args, list):
        parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
        parser.add_argument("--design", default=str(ROOT / "scenes" / "mix16.json"))
        parser.add_argument("--scene", default=str(ROOT / "scenes" / "countryside.json"))
        parser.add_argument("--size", default="1280x720")
        parser.add_argument("--steps", type=int, default=60)
        args = parser.parse_args(args)
    w, h = (int(v) for v in args.size.lower().split("x"))
    info = measure(args.design, args.scene, (w, h), args.steps)
    print(f"editor latency, slider change -> frame swapped, {Path(args.design).name} on "
          f"{Path(args.scene).name}, viewport {info['size'][0]}x{info['size'][1]}, {info['renderer']}")
    print(f"  {info['steps']} steps: median {info['median_ms']:.1f} ms, p95 {info['p95_ms']:.1f} ms "
          f"(paintGL median {info['paint_median_ms']:.1f} ms); the sweep made {info['undo_steps']} undo step(s)")
    if info["render_error"]:
        print(f"  render error: {info['render_error']}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
