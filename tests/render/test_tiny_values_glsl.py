"""The generated GLSL (float32) at the edges of the format's values: no NaN, no inf, no RuntimeWarning
when the rows are cast to float32, and the numpy reference's optical depth (tests/core/test_tiny_values.py
holds the float64 side)."""
from __future__ import annotations

import numpy as np
import pytest

from fogcore.design import FogDesign
from fogcore.terms import Gaussian

from test_glsl import gpu_eval

pytestmark = pytest.mark.filterwarnings("error")

RNG = np.random.default_rng(7)
O = np.vstack([np.zeros((4, 3)), RNG.uniform(-30, 30, (60, 3))])
P = np.vstack([[[3.0, 0.0, 0.0], [0.0, 0.0, 0.0], [-2.0, 1.0, 0.5], [1e-3, 0.0, 0.0]], RNG.uniform(-30, 30, (60, 3))])


@pytest.mark.parametrize("sigma", [5e-324, 1e-300, 1e-150, 1e-38, 1e-30, 1e-20, 1e-9, 1e-3, 1e9])
@pytest.mark.parametrize("weight", [1e-9, 1.0, 1e9])
def test_a_gaussian_of_any_sigma_is_finite_on_the_gpu(ctx, sigma, weight):
    design = FogDesign(terms=(Gaussian(weight=weight, center=(0.0, 0.0, 0.0), sigma=sigma),))
    got = gpu_eval(ctx, design, O, P)
    want = design.optical_depth(got["o32"], got["p32"])
    assert np.all(np.isfinite(got["tau"])) and np.all(np.isfinite(got["rho"])), (got["tau"], got["rho"])
    # float32: 1e-5 of the term's largest tau (w sigma sqrt(2 pi)), or 1e-18 where that is all float32 shows
    allowed = 1e-5 * weight * sigma * np.sqrt(2 * np.pi) + 1e-18 + 2e-4 * np.abs(want)
    assert np.all(np.abs(got["tau"] - want) <= allowed), np.max(np.abs(got["tau"] - want) - allowed)


@pytest.mark.parametrize("sigma", [5e-324, 1e-300, 1e-150])
def test_render_of_a_tiny_gaussian_says_nothing(tmp_path, sigma):
    """``fogdesign render`` printed numpy's cast-overflow warning (1 / sigma into float32) and drew NaN."""
    import json
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    design = tmp_path / "blob.json"
    design.write_text(json.dumps({"format": "fogdesign", "version": 1, "terms": [
        {"type": "gaussian", "weight": 0.4, "center": [0, 5, 0], "sigma": sigma}]}))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "render", str(design), "--scene",
                             str(root / "scenes" / "countryside.json"), "--size", "64x48", "--fog-size", "32x32",
                             "--out", str(tmp_path / "out.png")], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stderr == "", result.stderr


@pytest.mark.parametrize("wavelength", [5e-324, 1e-300, 1e-150, 1e-30, 1e-21])
def test_layers_finer_than_float32_average_out_on_the_gpu(ctx, wavelength):
    """No NaN (k a overflowed float32); tau within the sinc bound w wavelength / (pi |u . a|) of numpy's."""
    from fogcore.terms import Cosine
    design = FogDesign(terms=(Cosine(weight=0.4, direction=(0.6, 0.0, 0.8), wavelength=wavelength, phase=0.3),))
    got = gpu_eval(ctx, design, O, P)
    assert np.all(np.isfinite(got["tau"])) and np.all(np.isfinite(got["rho"]))
    want = design.optical_depth(got["o32"], got["p32"])
    d = got["p32"] - got["o32"]
    b = np.abs(d @ np.array([0.6, 0.0, 0.8])) / np.maximum(np.linalg.norm(d, axis=1), 1e-300)
    live = b > 1e-3
    assert np.all(np.abs(got["tau"] - want)[live] <= 2 * 0.4 * wavelength / (np.pi * b[live]) + 1e-7)
