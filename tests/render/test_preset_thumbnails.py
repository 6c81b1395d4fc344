"""``scripts/preset_thumbnails.py`` run as the README says remakes the shipped gallery thumbnails
(``scenes/presets/*.png``): the scene's default camera, 320x200, at most 1/255 per channel.
Its default camera was ``valley`` while the shipped thumbnails are from the default one, so running
it replaced every thumbnail with another view."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]


def load_script():
    spec = importlib.util.spec_from_file_location("preset_thumbnails", ROOT / "scripts" / "preset_thumbnails.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)


def test_the_script_with_its_defaults_remakes_the_shipped_thumbnails(tmp_path):
    assert load_script().main(["--out", str(tmp_path)]) == 0
    shipped = sorted(p.name for p in (ROOT / "scenes" / "presets").glob("*.png"))
    assert sorted(p.name for p in tmp_path.glob("*.png")) == shipped
    for name in shipped:
        difference = np.abs(pixels(tmp_path / name) - pixels(ROOT / "scenes" / "presets" / name)).max()
        assert difference <= 1, f"{name}: {difference}/255 from scenes/presets/{name}"
