"""Regressions found by exercising the command line, the scene loader and the renderer at their edges."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fogcore import io
from fogcore.render import RenderSettings
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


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
                       "--out", str(tmp_path / "o.png")], "--time", "finite", code=2)
    assert not (tmp_path / "o.png").exists()


# --- far from the origin ----------------------------------------------------------------------

def _pillar_scene(tmp_path, offset):
    """A 20 x 20 plate with a 2 x 4 x 2 pillar, every vertex exactly representable in float32 at offset."""
    import trimesh
    plate = trimesh.creation.box((20, 0.5, 20))
    pillar = trimesh.creation.box((2, 4, 2))
    pillar.apply_translation([3, 2, 0])
    mesh = trimesh.util.concatenate([plate, pillar])
    mesh.apply_translation([offset, 0, -offset])
    path = tmp_path / f"pillar{offset:g}.ply"
    mesh.export(path)
    return load_scene(path)


def test_a_scene_at_1e7_renders_as_at_the_origin(renderer, tmp_path):
    """The scene pass multiplied world positions of 1e7 by a float32 view-projection whose translation
    is 1e7 too: ~1 m of cancellation error, the pillar drawn visibly thinner and the edges jagged."""
    images, depths = {}, {}
    for offset in (0.0, 1e7):
        scene = _pillar_scene(tmp_path, offset)
        renderer.set_scene(scene)
        renderer.set_design(io.from_dict({"format": "fogdesign", "version": 1,
                                          "terms": [{"type": "constant", "weight": 0.02}]}))
        for method in ("texture", "vertex"):
            renderer.render(scene.camera(), (160, 120), RenderSettings(method=method, fog_size=(160, 120)))
            images[offset, method] = renderer.read_image().astype(float)
            depths[offset, method] = renderer.read_aux()["fog_transmittance"]
    for method in ("texture", "vertex"):
        differ = np.abs(images[0.0, method] - images[1e7, method]).max(axis=2) > 8
        assert differ.mean() < 0.002, (method, differ.mean())
        assert np.abs(depths[0.0, method] - depths[1e7, method]).max() < 2e-3, method


def test_bench_quick_prints_no_empty_table(capsys):
    """--quick measures no larger images, yet printed that table's heading over nothing."""
    assert main(["bench", "--quick"]) == 0
    printed = capsys.readouterr().out
    assert "pixel method at larger images" not in printed and "goals:" in printed


def test_an_empty_mesh_file_says_it_is_empty(tmp_path, capsys):
    """A 0-byte .glb gave trimesh's 'index 0 is out of bounds for axis 0 with size 0'."""
    empty = tmp_path / "empty.glb"
    empty.write_bytes(b"")
    line = _one_line(capsys, ["render", DEFAULT, "--scene", str(empty), "--out", str(tmp_path / "o.png")],
                     "empty.glb", "empty")
    assert "out of bounds" not in line


def test_render_without_a_design_says_no_fog(tmp_path, capsys):
    """'render none' reported 'texture fog 512x512' for a frame that drew no fog."""
    assert main(["render", "none", "--scene", SCENE, "--size", "16x12", "--out", str(tmp_path / "o.png")]) == 0
    out = capsys.readouterr().out
    assert "no fog" in out and "512x512" not in out


# --- cameras the depth buffer cannot resolve ---------------------------------------------------

def test_a_far_to_near_ratio_beyond_the_depth_buffer_is_refused(tmp_path, capsys):
    """near 1e-9, far 1e12: the projection's (f + n) / (n - f) rounds to -1, every fragment lands on
    the far plane and the image showed no geometry at all (plus a divide-by-zero RuntimeWarning)."""
    import trimesh
    trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]).export(tmp_path / "tri.ply")
    scene = tmp_path / "wide.json"
    scene.write_text('{"mesh": "tri.ply", "cameras": {"a": {"eye": [0, 0, 5], "target": [0, 0, 0], '
                     '"near": 1e-9, "far": 1e12}}}')
    line = _one_line(capsys, ["render", DEFAULT, "--scene", str(scene), "--size", "8x6",
                              "--out", str(tmp_path / "o.png")], "wide.json", "/cameras/a/far", "near")
    assert not (tmp_path / "o.png").exists(), line


def test_the_renderer_refuses_a_projection_without_a_finite_depth_range(renderer, countryside):
    from fogcore.render.context import RenderError
    from fogcore.scene import Camera

    renderer.set_scene(countryside)
    cam = Camera(eye=[0, 10, 50], target=[0, 0, 0], near=1e-9, far=1e12)
    with pytest.raises(RenderError, match="near"):
        renderer.render(cam, (8, 6))


def test_out_naming_a_folder_is_refused_before_rendering(tmp_path, capsys):
    """--out dir.png (a folder) rendered the frame, then failed with '[Errno 21] Is a directory' naming no flag."""
    folder = tmp_path / "dir.png"
    folder.mkdir()
    _one_line(capsys, ["render", DEFAULT, "--scene", SCENE, "--size", "8x6", "--out", str(folder)],
              "--out", "dir.png", "folder", code=2)


def test_an_unwritable_out_names_the_flag(tmp_path, capsys, monkeypatch):
    from PIL import Image

    def refuse(self, fp, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(fp))

    monkeypatch.setattr(Image.Image, "save", refuse)
    _one_line(capsys, ["render", DEFAULT, "--scene", SCENE, "--size", "8x6", "--out", str(tmp_path / "o.png")],
              "--out", "o.png", "Permission denied")


def test_release_context_gives_the_thread_back_even_when_the_context_fails_to_release(monkeypatch):
    """The thread held EGL on when ``ctx.release()`` raised, and the editor's next GL call crashed."""
    from fogcore.render import context

    calls = []
    monkeypatch.setattr(context, "release_thread", lambda: calls.append("thread"))

    class Failing:
        def release(self):
            raise RuntimeError("context lost")

    with pytest.raises(RuntimeError):
        context.release_context(Failing())
    assert calls == ["thread"]
