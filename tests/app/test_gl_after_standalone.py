"""The editor's GL after a standalone EGL context on the same thread (a script that rendered with
fogcore.render, then opens the editor; a test session that ran render tests first).

With libglvnd a thread holding an EGL context cannot make a GLX one current: the viewport's
beginPaint failed and the next GL call crashed the process (SIGSEGV) until
``fogcore.render.release_context`` gave the thread back. Run in a child process: the crash, if it
comes back, must not take the test session with it.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = """
import sys
import fogcore
from fogcore.render import FogRenderer, create_context, release_context
from fogcore.scene import load_scene

ctx = create_context()
renderer = FogRenderer(ctx)
scene = load_scene(sys.argv[1] + "/scenes/countryside.json")
renderer.set_scene(scene)
renderer.set_design(fogcore.load(sys.argv[1] + "/scenes/fig7-polynomials.json"))
renderer.render(scene.camera(), (64, 48))
renderer.release()
release_context(ctx)

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication
from app import cli

window = cli.start_editor()
app = QApplication.instance()
swapped, frames = [], []
window.viewport.frameSwapped.connect(lambda: swapped.append(1))


def check():
    if swapped and not frames:
        frames.append(window.viewport.read_frame())    # (drawn again outside paintGL: the screen's frame)
        app.quit()


timer = QTimer()
timer.timeout.connect(check)
timer.start(100)
QTimer.singleShot(20000, app.quit)
app.exec()
print("frames", len(swapped), "drawn", int(bool(frames) and frames[0][..., :3].std() > 5.0), flush=True)
"""


def test_the_editor_draws_after_a_standalone_context_on_its_thread(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), FOGDESIGN_RECOVERY_DIR=str(tmp_path / "recovery"),
               FOGDESIGN_CONFIG_DIR=str(tmp_path / "config"))
    proc = subprocess.run([sys.executable, "-c", SCRIPT, str(ROOT)], capture_output=True, text=True,
                          timeout=120, env=env, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr[-2000:]}"
    assert "Failed to make context current" not in proc.stderr
    last = proc.stdout.strip().splitlines()[-1]
    frames = int(last.split()[1])
    assert frames >= 1 and last.endswith("drawn 1"), proc.stdout
