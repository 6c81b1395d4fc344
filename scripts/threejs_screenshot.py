"""docs/images/threejs-export.png: the three.js export of figure 10's design in headless Chromium.

    PYTHONPATH=. python scripts/threejs_screenshot.py     (needs chromium and .cache/npm: make test installs both)
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "export"))

import browser  # noqa: E402

SIZE = (960, 540)


def main() -> None:
    out = ROOT / "docs" / "images" / "threejs-export.png"
    with tempfile.TemporaryDirectory() as folder:
        page = Path(folder) / "page"
        subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "threejs", str(ROOT / "scenes" / "fig10-bridge-wind.json"),
                        "--scene", str(ROOT / "scenes" / "countryside.json"), "--camera", "bridge", "--out", str(page),
                        "--size", f"{SIZE[0]}x{SIZE[1]}", "--three", str(ROOT / ".cache" / "npm" / "node_modules" / "three")],
                       check=True)
        browser.screenshot(page, 6.0, out, (SIZE[0] + 16, SIZE[1] + 16))
    print(out)


if __name__ == "__main__":
    main()
