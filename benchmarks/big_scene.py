"""What a big scene (a photogrammetry scan, a city block) costs, stage by stage: seconds and memory.

    python benchmarks/big_scene.py [--triangles 500000] [--editor]

Builds a noisy heightfield of about ``--triangles`` triangles (a grid of n x n quads, two triangles
each) in a temporary folder, saved as a GLB (no normals: shaded flat, glTF 2.0 3.7.2.1), a binary
PLY and an OBJ (both without normals: smooth by angle), then times, in this process:

* ``load``: :func:`fogcore.scene.load_scene` of each file (trimesh's read, the normals, the bounds);
* ``new --preset``, ``render`` (800x600), ``export threejs`` and ``export mitsuba`` (a 64^3 bake) as
  the command line runs them (:func:`fogcore.cli.main`) over the GLB;
* ``upload``, the first ``frame`` and an ``orbit`` (three frames, each from a new camera), the scene
  pass alone (``scene pass``) and a ``pick`` (the depth under the image's centre) through
  :class:`fogcore.render.FogRenderer` over the GLB, as the editor draws it;
* with ``--editor`` (a display, and PySide6): the editor itself in a child process, the GLB opened
  (File > Open Scene), its first frame, an orbit of ten camera steps (previews), the refined frame,
  a pick, a term placed on the surface (Place) and Design > Fit to Scene.

Each line: the stage, its seconds, the process's peak resident memory during it (``VmHWM``, reset
before each stage through ``/proc/self/clear_refs``: numpy's arrays and the GL driver's, llvmpipe
keeping its buffers in it), how far that is above the memory it held as the stage began, and the
memory it holds after it. Stage times are wall clock, once each (the first frame includes compiling
the fog shader). Linux only (``/proc``).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PRESET = "valley-morning-mist"
SIZE = (800, 600)


def rss_mb() -> float:
    """This process's resident memory in MiB (Linux /proc)."""
    with open("/proc/self/statm") as handle:
        return int(handle.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def reset_peak() -> None:
    """Start this process's peak resident memory (VmHWM) again from what it holds now."""
    with open("/proc/self/clear_refs", "w") as handle:
        handle.write("5")


def peak_mb() -> float:
    """This process's peak resident memory (VmHWM) in MiB since :func:`reset_peak`."""
    with open("/proc/self/status") as handle:
        return next(int(line.split()[1]) for line in handle if line.startswith("VmHWM")) / 1024


def heightfield(triangles: int, folder: Path) -> dict[str, Path]:
    """A 500 m noisy, rolling heightfield of about ``triangles`` triangles written as terrain.glb,
    terrain.ply (binary) and terrain.obj in ``folder``, none with normals; name -> path."""
    import numpy as np
    import trimesh

    n = max(1, round(math.sqrt(triangles / 2)))
    rng = np.random.default_rng(1)
    x, z = np.meshgrid(np.linspace(0, 500, n + 1), np.linspace(0, 500, n + 1))
    y = 20 * np.sin(x / 40) * np.cos(z / 55) + rng.normal(0, 0.3, x.shape)
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    faces = np.r_[np.c_[i.ravel(), (i + n + 1).ravel(), (i + 1).ravel()],
                  np.c_[(i + 1).ravel(), (i + n + 1).ravel(), (i + n + 2).ravel()]]
    mesh = trimesh.Trimesh(np.c_[x.ravel(), y.ravel(), z.ravel()], faces, process=False)
    paths = {ext: folder / f"terrain.{ext}" for ext in ("glb", "ply", "obj")}
    mesh.export(paths["glb"])
    mesh.export(paths["ply"])
    mesh.export(paths["obj"], include_normals=False)
    return paths


class Stages:
    """Runs and prints the stages: ``with stages.time("name"):`` (or :meth:`add` for a figure timed elsewhere)."""

    def __init__(self):
        self.records = []

    def add(self, name: str, seconds: float, peak: float | None = None, note: str = "", rss: float | None = None,
            start: float | None = None) -> None:
        """One line: ``seconds``; the ``peak``, the resident memory at the ``start`` and after (``rss``) in MiB
        (None: not measured; ``rss``: this process's now); ``note``."""
        record = {"stage": name, "seconds": round(seconds, 3), "peak_mb": None if peak is None else round(peak),
                  "start_mb": None if start is None else round(start),
                  "rss_mb": round(rss_mb() if rss is None else rss),
                  "note": note}
        self.records.append(record)
        shown = "" if peak is None else f"{peak:6.0f} MB"
        rise = "" if peak is None or start is None else f"+{max(peak - start, 0):.0f}"
        print(f"{name:<36} {seconds:8.3f} s  {shown:>9} {rise:>6}  {record['rss_mb']:6.0f} MB  {note}", flush=True)

    def time(self, name: str) -> "Timed":
        return Timed(self, name)


class Timed:
    """One stage of :class:`Stages`, timed, with its peak memory; ``note`` is printed with it."""

    def __init__(self, stages: Stages, name: str):
        self.stages, self.name, self.note = stages, name, ""

    def __enter__(self) -> "Timed":
        self.rss = rss_mb()
        reset_peak()
        self.start = time.perf_counter()
        return self

    def __exit__(self, *exc) -> None:
        seconds = time.perf_counter() - self.start
        if exc[0] is None:
            self.stages.add(self.name, seconds, peak_mb(), self.note, start=self.rss)


def core_stages(paths: dict[str, Path], out: Path, stages: Stages) -> None:
    import numpy as np

    import fogcore
    from fogcore.cli import main as cli
    from fogcore.render import FogRenderer, create_context
    from fogcore.render.context import renderer_string
    from fogcore.scene import Camera, load_scene

    import scipy.sparse.csgraph  # noqa: F401 - imported before the clocks start, as a running editor has them
    import trimesh  # noqa: F401

    for ext, path in paths.items():
        with stages.time(f"load {path.name}") as timed:
            loaded = load_scene(path)
            timed.note = f"{loaded.triangle_count:,} triangles, {loaded.vertex_count:,} vertices"
        if ext == "glb":
            scene = loaded        # the one the later stages draw
        del loaded
    mesh_mb = sum(a.nbytes for m in scene.meshes for a in (m.positions, m.normals, m.indices, m.colors)) / 2 ** 20
    positions_mb = sum(m.positions.nbytes for m in scene.meshes) / 2 ** 20
    print(f"{'':<36} the GLB's arrays: {mesh_mb:.0f} MB, of which float64 positions {positions_mb:.0f} MB "
          f"(float32 would be {positions_mb / 2:.0f})", flush=True)
    design = out / "design.json"
    glb = str(paths["glb"])
    for name, argv in (("fogdesign new --preset", ["new", "--preset", PRESET, "--scene", glb, "--out", str(design)]),
                       ("fogdesign render 800x600", ["render", str(design), "--scene", glb,
                                                     "--out", str(out / "r.png")]),
                       ("fogdesign export threejs", ["export", "threejs", str(design), "--scene", glb,
                                                     "--out", str(out / "page")]),
                       ("fogdesign export mitsuba (64^3)", ["export", "mitsuba", str(design), "--scene", glb,
                                                            "--resolution", "64,64,64",      # 64 on every axis
                                                            "--out", str(out / "mitsuba")])):
        with stages.time(name):
            code = cli(argv)
        if code:
            raise SystemExit(f"{' '.join(argv)}: exit {code}")

    ctx = create_context()
    print(f"{'':<36} OpenGL: {renderer_string(ctx)}", flush=True)
    renderer = FogRenderer(ctx)
    renderer.set_design(fogcore.load(design))
    with stages.time("upload (set_scene)"):
        renderer.set_scene(scene)
        ctx.finish()
    cam = scene.camera()
    with stages.time(f"first frame {SIZE[0]}x{SIZE[1]}"):
        renderer.render(cam, SIZE)
        ctx.finish()
    renderer.profile_passes = True
    scene_ms = []
    with stages.time("orbit: 3 frames, new cameras"):
        for turn in (0.2, 0.4, 0.6):
            offset = cam.eye - cam.target
            c, s = math.cos(turn), math.sin(turn)
            eye = cam.target + np.array([c * offset[0] + s * offset[2], offset[1], -s * offset[0] + c * offset[2]])
            renderer.render(Camera(eye=eye, target=cam.target, fov_y=cam.fov_y, near=cam.near, far=cam.far), SIZE)
            ctx.finish()
            scene_ms.append(renderer.last_pass_ms["scene"])
    seconds = sorted(scene_ms)[1] / 1000
    stages.add("  the scene pass of one", seconds, note=f"{scene.triangle_count / seconds / 1e6:.1f} M triangles/s")
    with stages.time("pick (depth under the centre)") as timed:
        point = renderer.pick(SIZE[0] // 2, SIZE[1] // 2)
        timed.note = "" if point is None else "hit " + ", ".join(f"{v:.1f}" for v in point)
    renderer.release()
    ctx.release()


def editor_child(glb: str) -> None:
    """The editor on ``glb`` (in a process of its own): one JSON record a stage on stdout."""
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from app.mainwindow import MainWindow
    from app.terminfo import handle_field
    from app.viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication(sys.argv[:1])
    window = MainWindow()
    window.resize(1280, 800)
    window.show()
    vp = window.viewport

    def wait(condition, seconds=300.0):
        deadline = time.perf_counter() + seconds
        while not condition() and time.perf_counter() < deadline:
            app.processEvents()

    at = [rss_mb()]                 # the resident memory as the stage began

    def say(stage, seconds, note=""):
        """One stage's record, its peak memory since the last :func:`reset_peak` (which starts the next)."""
        print(json.dumps({"stage": stage, "seconds": seconds, "peak_mb": peak_mb(), "start_mb": at[0],
                          "rss_mb": rss_mb(), "note": note}), flush=True)
        at[0] = rss_mb()
        reset_peak()

    wait(lambda: vp.frames >= 2)
    at[0] = rss_mb()
    reset_peak()
    start = time.perf_counter()
    frames = vp.frames
    window.open_scene(glb)
    say("editor: File > Open Scene", time.perf_counter() - start)
    wait(lambda: vp.frames > frames)
    say("editor: first frame (from the open)", time.perf_counter() - start, vp.last_quality)
    times = []
    for _ in range(10):
        frames, step = vp.frames, time.perf_counter()
        vp.camera.orbit(8, 0)
        vp.note_input()
        vp.request_frame()
        wait(lambda: vp.frames > frames)
        times.append(time.perf_counter() - step)
    say("editor: orbit frame", sorted(times)[5], f"median of 10 previews, scale 1/{vp.preview_scale.value}")
    step = time.perf_counter()
    vp.end_input()
    wait(lambda: vp.last_quality == "full" and vp.refined)
    say("editor: refined frame after orbit", time.perf_counter() - step)
    step = time.perf_counter()
    point = vp.pick(vp.width() / 2, vp.height() / 2)
    say("editor: pick", time.perf_counter() - step, "" if point is None else "hit")
    window.open_design(str(ROOT / "scenes" / "fig8-point-potentials.json"), with_scene=False)
    at[0] = rss_mb()
    reset_peak()
    index = next(i for i, term in enumerate(window.document.design.terms) if handle_field(term) is not None)
    step = time.perf_counter()
    vp.begin_place(index)
    vp._place(vp.width() / 2, vp.height() / 2)
    say("editor: Place on the surface", time.perf_counter() - step)
    step = time.perf_counter()
    window.fit_to_scene()
    say("editor: Design > Fit to Scene", time.perf_counter() - step, window.statusBar().currentMessage()[:60])
    window.document.undo_stack.setClean()     # closes without asking to save the placed term
    window.close()


def editor_stages(glb: Path, stages: Stages) -> None:
    result = subprocess.run([sys.executable, __file__, "--editor-child", str(glb)], capture_output=True, text=True,
                            timeout=900)
    for line in result.stdout.splitlines():
        if line.startswith("{"):
            record = json.loads(line)
            stages.add(record["stage"], record["seconds"], record["peak_mb"], record["note"], record["rss_mb"],
                       record["start_mb"])
    if result.returncode:
        print(f"the editor stopped (exit {result.returncode}): {result.stderr.strip().splitlines()[-1:]}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--triangles", type=int, default=500_000, help="about how many (default 500000)")
    p.add_argument("--editor", action="store_true", help="also the editor (needs a display: xvfb-run -a)")
    p.add_argument("--json", metavar="FILE", help="also write the records here")
    p.add_argument("--editor-child", metavar="GLB", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.editor_child:
        editor_child(args.editor_child)
        return
    stages = Stages()
    with tempfile.TemporaryDirectory(prefix="big-scene-") as folder:
        folder = Path(folder)
        start = time.perf_counter()
        paths = heightfield(args.triangles, folder)
        sizes = ", ".join(f"{p.suffix[1:]} {p.stat().st_size / 2 ** 20:.0f} MB" for p in paths.values())
        print(f"heightfield of ~{args.triangles:,} triangles written in {time.perf_counter() - start:.1f} s ({sizes}); "
              f"{os.cpu_count()} cores", flush=True)
        print(f"{'stage':<36} {'time':>10}  {'peak RSS, rise':>16}  {'after':>9}", flush=True)
        core_stages(paths, folder, stages)
        if args.editor:
            editor_stages(paths["glb"], stages)
    if args.json:
        Path(args.json).write_text(json.dumps(stages.records, indent=2) + "\n")


if __name__ == "__main__":
    main()
