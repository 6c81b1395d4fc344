"""Editor playback: frames per second while the timeline plays figure 10 at the window's default size.

Opens the editor as ``fogdesign edit`` does (first-run window size: 90 % of the screen),
figure 10 (scenes/fig10-bridge-wind.json) on the bridge from its "wind" camera, presses
play at 1x and counts, for ``seconds`` of wall-clock time, the frames handed to the window
system (the GL window's frameSwapped carrying a new frame) and the preview scales the viewport
chose to keep up, then pauses and times the full-quality frame that follows.
Run: ``xvfb-run -a fogdesign bench-editor`` (after the latency figures) or ``python -m app.bench_playback``.
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def measure(design=ROOT / "scenes" / "fig10-bridge-wind.json", scene=ROOT / "scenes" / "bridge.json",
            camera="wind", seconds: float = 8.0) -> dict:
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from .mainwindow import MainWindow
    from .viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = MainWindow()
    window.open_scene(scene)
    if not window.open_design(design):
        raise SystemExit(f"cannot open {design}")
    window.show()
    vp = window.viewport
    vp.go_to_camera(window.view.scene.camera(camera))
    deadline = time.perf_counter() + 30
    while vp.frames < 3 and time.perf_counter() < deadline:
        app.processEvents()
    swaps = []
    vp.frameSwapped.connect(lambda: swaps.append((time.perf_counter(), vp.frames, vp.last_quality,
                                                  vp.timings.get("scale"), window.view.t)))
    player = window.timeline.player
    start = time.perf_counter()
    player.play()
    while time.perf_counter() - start < seconds:
        app.processEvents()
    player.pause()
    paused = time.perf_counter()
    while time.perf_counter() - paused < 10 and not (swaps and swaps[-1][2] == "full" and swaps[-1][0] > paused):
        app.processEvents()
    playing = [s for s in swaps if s[0] <= paused]
    frames = sorted({s[1] for s in playing})
    steps = [b[4] - a[4] for a, b in zip(playing, playing[1:]) if b[1] != a[1]]
    full = [s for s in swaps if s[0] > paused and s[2] == "full"]
    info = {"size": (vp.width(), vp.height()), "renderer": vp.ctx.info.get("GL_RENDERER", "?") if vp.ctx else "?",
            "fps": len(frames) / (paused - start), "frames": len(frames), "seconds": paused - start,
            "scales": sorted({int(s[3]) for s in playing if s[3]}),
            "qualities": sorted({s[2] for s in playing}),
            "median_step_s": statistics.median(steps) if steps else float("nan"),
            "played_s": window.view.t, "full_after_pause_ms": (full[0][0] - paused) * 1000 if full else float("nan")}
    window.document.undo_stack.setClean()
    window.close()
    window.deleteLater()          # its GL objects go while the application still runs
    app.processEvents()
    return info


def main() -> int:
    info = measure()
    print(f"editor playback, fig10-bridge-wind.json on bridge.json (camera wind), viewport "
          f"{info['size'][0]}x{info['size'][1]}, {info['renderer']}: {info['fps']:.1f} frames/s over "
          f"{info['seconds']:.1f} s ({info['frames']} frames, {'/'.join(info['qualities'])}"
          + (f" at 1/{', 1/'.join(str(v) for v in info['scales'])} each side" if info["scales"] else "")
          + f"; median time step {1000 * info['median_step_s']:.0f} ms of animation per frame); "
          f"full frame {info['full_after_pause_ms']:.0f} ms after pause")
    return 0


if __name__ == "__main__":
    sys.exit(main())
