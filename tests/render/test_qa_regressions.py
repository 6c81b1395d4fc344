"""Regressions found by exercising the command line, the scene loader and the renderer at their edges."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fogcore import io
from fogcore.render import FogRenderer, RenderSettings
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


@pytest.fixture(scope="module")
def countryside():
    return load_scene(SCENES / "countryside.json")


@pytest.fixture
def renderer(ctx):
    r = FogRenderer(ctx)
    yield r
    r.release()


def test_vertex_method_optical_depth_view_shows_tau(renderer, countryside):
    """The buffer method's optical-depth view was one flat colour: it wrote tau = 0 per vertex and sky."""
    renderer.set_scene(countryside)
    renderer.set_design(io.load(SCENES / "fig7-polynomials.json"))
    cam = countryside.camera()
    images = {}
    for method in ("texture", "vertex"):
        renderer.render(cam, (80, 60), RenderSettings(method=method, fog_size=(80, 60), view="optical_depth"))
        images[method] = renderer.read_image().astype(float)
    assert images["vertex"].std() > 5
    # per-vertex tau interpolated is close to the per-texel one on this finely tessellated terrain
    assert np.abs(images["vertex"] - images["texture"]).mean() < 12


# --- the command line -------------------------------------------------------------------------

from fogcore.cli import main  # noqa: E402

SCENE = str(SCENES / "countryside.json")
FIG10 = str(SCENES / "fig10-bridge-wind.json")
DEFAULT = str(SCENES / "default.json")


def _one_line(capsys, argv, *needles, code=1):
    got = main(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert got == code and len(lines) == 1 and "Traceback" not in err, (got, err)
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("design", [FIG10, DEFAULT])
@pytest.mark.parametrize("t", ["nan", "inf", "-inf", "1e400"])
def test_non_finite_time_is_a_usage_error(tmp_path, capsys, design, t):
    """--time nan crashed in the animation (IndexError, 'internal error'); with a wind it rendered NaN uniforms."""
    _one_line(capsys, ["render", design, "--scene", SCENE, "--size", "8x6", f"--time={t}",
                       "--out", str(tmp_path / "o.png")], "--time", "finite")
    assert not (tmp_path / "o.png").exists()
