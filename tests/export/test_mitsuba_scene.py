"""export mitsuba: the written scene.xml loads in Mitsuba 3, carries the baked grid, and renders visible fog."""
from __future__ import annotations

import json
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
    design = json.loads((out / "volume.json").read_text())["design"]
    assert design["file"] == str(SCENES / "fig10-bridge-wind.json"), design     # as export volume records it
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


def test_the_command_the_export_prints_renders_the_scene(tmp_path):
    """``export mitsuba`` said ``render it with: mitsuba DIR/scene.xml``; that picks Mitsuba's default
    variant, llvm_ad_rgb, whose JIT fails on Debian 12's LLVM ("LLVM ERROR: Cannot select: fminimum",
    exit 250). The printed command is run as printed (film and samples made small first) and renders."""
    from pathlib import Path

    out = tmp_path / "m"
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "mitsuba",
                             str(SCENES / "fig8-point-potentials.json"), "--scene", str(SCENES / "countryside.json"),
                             "--resolution", "8", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    command, note = result.stdout.strip().split("render it with: ")[1].split(" (", 1)
    command = command.split()
    assert command == ["mitsuba", "-m", "scalar_rgb", str(out / "scene.xml")], command
    assert note == "a -t of 1 or 2 threads hangs Mitsuba 3.9.1 as it writes the EXR: leave -t out or give 3 or " \
                   "more)", note
    xml = out / "scene.xml"
    text = xml.read_text()
    for old, new in (('name="width" value="800"', 'name="width" value="32"'),
                     ('name="height" value="600"', 'name="height" value="24"'),
                     ('name="sample_count" value="64"', 'name="sample_count" value="2"')):
        assert old in text
        text = text.replace(old, new)
    xml.write_text(text)
    run = subprocess.run([str(Path(sys.executable).parent / command[0]), *command[1:]], capture_output=True,
                         text=True, timeout=120, cwd=tmp_path)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert (out / "scene.exr").stat().st_size > 0


def test_a_design_name_with_dashes_keeps_scene_xml_well_formed(tmp_path):
    """The name goes into an XML comment, where '--' is not allowed: 'bridge -- draft' made a scene.xml that
    Python's and most XML readers refuse (Mitsuba's own parser is lenient)."""
    import json
    import xml.etree.ElementTree as ET

    design = json.loads((SCENES / "fig10-bridge-wind.json").read_text())
    design["name"] = "bridge -- <draft> & 'final' -"
    path = tmp_path / "odd.json"
    path.write_text(json.dumps(design))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "mitsuba", str(path), "--scene",
                             str(SCENES / "bridge.json"), "--resolution", "4", "--out", str(tmp_path / "m")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    comment = ET.parse(tmp_path / "m" / "scene.xml", ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
    texts = [c.text for c in comment.getroot().iter(ET.Comment)]
    assert texts and texts[0].startswith(" fogdesign: bridge - <draft> & 'final'")


def test_a_flat_ground_exports_and_loads_with_the_fog_above_it(tmp_path, flat_ground):
    """One quad at y = 0 (bounds 0 high), under a height fog: the export was refused; now it writes a scene whose
    fog box (Mitsuba's own bounding box of what it loaded) stands 25 (25% of the scene's 100) above the ground."""
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    out = tmp_path / "m"
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "export", "mitsuba", str(flat_ground.haze),
                             "--scene", str(flat_ground.scene), "--resolution", "4", "--out", str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "; box (-50, 0, -50) to (50, 25, 50): the scene is flat in y" in result.stdout
    scene = mi.load_file(str(out / "scene.xml"))
    box = scene.bbox()
    np.testing.assert_allclose([list(box.min), list(box.max)], [[-50, 0, -50], [50, 25, 50]], atol=1e-4)
    vol = np.frombuffer((out / "density.vol").read_bytes()[48:], "<f4")
    assert vol.size == 4 ** 3 and vol.max() > 0      # 4 along the box's longest side (100), at least 4 on each
