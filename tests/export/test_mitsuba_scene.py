"""export mitsuba: the written scene.xml loads in Mitsuba 3, carries the baked grid, and renders visible fog."""
from __future__ import annotations

import subprocess
import sys

import numpy as np

from volume_samples import SCENES


def test_exported_scene_loads_and_renders_fog(tmp_path):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    out = tmp_path / "mitsuba"
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "mitsuba",
                             str(SCENES / "fig10-bridge-wind.json"), "--scene", str(SCENES / "countryside.json"),
                             "--resolution", "16", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["density.vol", "meshes", "scene.xml", "volume.json"]
    assert "cannot carry: one time step" in (out / "scene.xml").read_text()
    scene = mi.load_file(str(out / "scene.xml"))
    assert len(scene.shapes()) == 1 + len(list((out / "meshes").iterdir()))     # the fog box and each mesh
    params = mi.traverse(scene)
    data_key = next(k for k in params.keys() if k.endswith("sigma_t.data"))
    vol = np.frombuffer((out / "density.vol").read_bytes()[48:], "<f4")
    np.testing.assert_array_equal(np.array(params[data_key]).ravel(), vol)
    sensor = mi.load_dict({"type": "perspective", "fov": 50.0, "fov_axis": "y",
                           "to_world": scene.sensors()[0].world_transform(),
                           "film": {"type": "hdrfilm", "width": 40, "height": 30}})
    foggy = np.array(mi.render(scene, sensor=sensor, spp=8))
    scale_key = next(k for k in params.keys() if k.endswith("scale"))
    params[scale_key] = 0.0
    params.update()
    clear = np.array(mi.render(scene, sensor=sensor, spp=8))
    assert np.all(np.isfinite(foggy)) and foggy.std() > 0.01
    assert np.abs(foggy - clear)[15:].mean() > 0.02, "the medium changes nothing on the ground"
