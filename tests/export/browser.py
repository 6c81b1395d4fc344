"""Headless Chromium on an exported three.js page: serve the folder on 127.0.0.1, read what the page writes.

Flags from the platform notes: WebGL 2 on ANGLE over SwiftShader (CPU); ``--no-sandbox`` for root.
Module scripts and ``fetch`` need http, so the folder is served by Python's http.server in a thread.
"""
from __future__ import annotations

import base64
import contextlib
import functools
import re
import subprocess
import tempfile
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

from harness import tool

FLAGS = ("--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-gpu-sandbox", "--no-first-run", "--virtual-time-budget=30000")


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@contextlib.contextmanager
def served(folder: Path):
    """``http://127.0.0.1:PORT`` serving ``folder`` while the block runs."""
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(folder)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def chromium(url: str, *extra: str, size=(400, 300)) -> str:
    """Chromium's stdout for ``url`` (with ``--dump-dom``: the page's DOM once it settled)."""
    with tempfile.TemporaryDirectory() as profile:
        run = subprocess.run([tool("chromium"), *FLAGS, f"--user-data-dir={profile}",
                              f"--window-size={size[0]},{size[1]}", *extra, url],
                             capture_output=True, text=True, timeout=180)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout


def probe_f(folder: Path, time: float) -> np.ndarray:
    """f per pixel (H, W), rows top to bottom, as the page computes it at ``time``."""
    with served(folder) as base:
        dom = chromium(f"{base}/index.html?probe=f&time={time}", "--dump-dom")
    match = re.search(r'id="fog-probe">(\d+) (\d+) ([A-Za-z0-9+/=]+)<', dom)
    assert match, "the page wrote no probe: " + (re.search(r'id="fog-probe">([^<]*)<', dom) or [None, dom[-500:]])[1]
    w, h = int(match.group(1)), int(match.group(2))
    return np.frombuffer(base64.b64decode(match.group(3)), dtype=np.float32).reshape(h, w)


def screenshot(folder: Path, time: float, out: Path, size) -> None:
    with served(folder) as base:
        chromium(f"{base}/index.html?time={time}", f"--screenshot={out}", size=size)
