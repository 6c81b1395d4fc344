"""Open and close editor windows in one process: the GL objects still alive and the memory (RSS)
after each close, printed. A window's viewport must release every GL object it made when its
context goes away (app/viewport.py), so both stay flat.

GL objects are counted for real: every object made through a moderngl context (buffers,
textures, framebuffers, renderbuffers, programs, vertex arrays, samplers, queries) is recorded
at creation and counts as alive until its ``release()`` (moderngl's own ``ctx.objects`` is empty
unless a garbage-collection mode is set, whatever is released).

Run: ``xvfb-run -a python benchmarks/editor_windows.py [--windows 20] [--size 640x480]``.
"""
from __future__ import annotations

import argparse
import gc
import os
import shutil
import sys
import tempfile
import time
import weakref
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MADE_BY = ("buffer", "texture", "texture_array", "texture3d", "texture_cube", "depth_texture", "renderbuffer",
           "depth_renderbuffer", "framebuffer", "program", "vertex_array", "simple_vertex_array", "sampler",
           "query", "compute_shader")
"""The moderngl.Context methods that make a GL object (``detect_framebuffer`` wraps Qt's own: not ours)."""


class GLObjects:
    """Records every GL object made through any moderngl context while active (a context manager)."""

    def __init__(self):
        self.made = []
        self._saved = {}

    def __enter__(self):
        import moderngl

        for name in MADE_BY:
            original = getattr(moderngl.Context, name, None)
            if original is None:
                continue
            self._saved[name] = original

            def make(ctx, *args, _original=original, **kwargs):
                obj = _original(ctx, *args, **kwargs)
                self.made.append(obj)
                return obj
            setattr(moderngl.Context, name, make)
        return self

    def __exit__(self, *exc):
        import moderngl

        for name, original in self._saved.items():
            setattr(moderngl.Context, name, original)
        self._saved.clear()

    def alive(self) -> list:
        """The objects made and not released (by kind: ``type(obj).__name__``)."""
        from moderngl import InvalidObject

        return [obj for obj in self.made if not isinstance(obj.mglo, InvalidObject)]


def rss_mb() -> float:
    """This process's resident memory in MiB (Linux /proc)."""
    with open("/proc/self/statm") as handle:
        pages = int(handle.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def _wait(app, condition, seconds=20.0) -> bool:
    deadline = time.perf_counter() + seconds
    while not condition():
        if time.perf_counter() > deadline:
            return False
        app.processEvents()
        time.sleep(0.002)
    return True


def open_and_close(windows: int = 20, design=ROOT / "scenes" / "default.json",
                   scene=ROOT / "scenes" / "countryside.json", size=(640, 480)) -> list[dict]:
    """Open, draw (a full frame and a preview) and close ``windows`` editor windows one after the other.

    Returns one dict per window: ``made`` (GL objects it made), ``alive`` (made by any window and
    not released, after its close), ``windows`` (closed windows whose Python object is still alive),
    ``rss_mb``. Needs a QApplication-capable display (Xvfb).
    """
    from PySide6.QtCore import QCoreApplication, QEvent
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from app.mainwindow import MainWindow
    from app.viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(sys.argv[:1])
    rows = []
    closed = []
    with GLObjects() as gl:
        for i in range(windows):
            before = len(gl.made)
            window = MainWindow()
            window.open_scene(scene)
            window.open_design(design)
            window.resize(size[0] + 700, size[1] + 200)
            window.show()
            vp = window.viewport
            if not _wait(app, lambda: vp.frames >= 1 and vp.renderer is not None):
                raise RuntimeError(f"window {i + 1}: the viewport drew no frame")
            frames = vp.frames
            vp.note_input()  # a preview frame too: the preview buffer's objects
            vp.request_frame()
            _wait(app, lambda: vp.frames > frames)
            window.document.undo_stack.setClean()
            closed.append(weakref.ref(window))
            window.close()
            window.deleteLater()
            QCoreApplication.sendPostedEvents(None, QEvent.DeferredDelete)
            app.processEvents()
            del window, vp
            gc.collect()
            rows.append({"window": i + 1, "made": len(gl.made) - before, "alive": len(gl.alive()),
                         "windows": sum(ref() is not None for ref in closed), "rss_mb": rss_mb()})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--windows", type=int, default=20)
    parser.add_argument("--size", default="640x480", help="viewport size WxH (about)")
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    folder = tempfile.mkdtemp(prefix="fogdesign-windows-")  # never the user's own settings and recovery
    sys.path.insert(0, str(ROOT))
    from app import environment

    os.environ[environment.CONFIG_DIR] = str(Path(folder) / "config")
    os.environ[environment.RECOVERY_DIR] = str(Path(folder) / "recovery")
    try:
        rows = open_and_close(args.windows, size=(w, h))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print(report(rows))
    return 0


def report(rows) -> str:
    """The figures as a table, and the RSS change from the fifth window (after warm-up) to the last."""
    lines = [f"{'window':>6} {'GL made':>8} {'GL alive':>9} {'windows alive':>14} {'RSS MiB':>8}"]
    lines += [f"{r['window']:>6} {r['made']:>8} {r['alive']:>9} {r['windows']:>14} {r['rss_mb']:>8.1f}" for r in rows]
    lines.append(f"RSS from window 5 to {len(rows)}: {rss_growth(rows):+.1f} MiB")
    return "\n".join(lines)


def rss_growth(rows) -> float:
    """MiB of RSS gained from the fifth window's close (or the first's, for fewer) to the last."""
    return rows[-1]["rss_mb"] - rows[min(4, len(rows) - 1)]["rss_mb"]


if __name__ == "__main__":
    sys.exit(main())
