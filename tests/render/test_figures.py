"""The four figure renders are the same as before the shader generator was split (issue 7).

``tests/data/figures/*.png`` were rendered by ``fogdesign render`` with the code before the
change (see the README there); this renders them again, the same way, and compares every
pixel: at most 1/255 per channel (one step of the 8-bit sRGB output).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fogcore.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
FIGURES = ROOT / "tests" / "data" / "figures"

CASES = {   # name: (design, scene, camera, time)
    "fig6": ("fig6-cosine-layers.json", "countryside.json", "valley", 0.0),
    "fig7": ("fig7-polynomials.json", "countryside.json", None, 0.0),
    "fig8": ("fig8-point-potentials.json", "countryside.json", None, 0.0),
    "fig10": ("fig10-bridge-wind.json", "bridge.json", "wind", 5.0),
}


def render(tmp_path: Path, name: str) -> np.ndarray:
    design, scene, camera, t = CASES[name]
    out = tmp_path / f"{name}.png"
    args = ["render", str(SCENES / design), "--scene", str(SCENES / scene), "--size", "320x240",
            "--fog-size", "256x256", "--time", str(t), "--out", str(out)]
    if camera:
        args += ["--camera", camera]
    assert main(args) == 0
    return np.asarray(Image.open(out).convert("RGB"), dtype=np.int16)


@pytest.mark.parametrize("name", sorted(CASES))
def test_figure_renders_as_before(tmp_path, name):
    before = np.asarray(Image.open(FIGURES / f"{name}.png").convert("RGB"), dtype=np.int16)
    now = render(tmp_path, name)
    assert now.shape == before.shape == (240, 320, 3)
    diff = np.abs(now - before)
    worst = np.unravel_index(int(np.argmax(diff)), diff.shape)
    assert diff.max() <= 1, f"{name}: {int((diff > 1).sum())} channels differ by more than 1/255, " \
                            f"worst {int(diff.max())} at (row, col, channel) {worst}"
