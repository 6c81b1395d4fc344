"""World-point reconstruction against an independent renderer (pyrender).

pyrender renders the same scene and camera into a linear depth map; its depth gives world points
(eye + ray * z in float64). Our renderer's ``fog_world`` at full fog size must agree, except in a
thin band at silhouettes where two rasterisers may pick different triangles.

pyrender draws into a 4x multisampled framebuffer and blits depth to a plain one, which keeps
one sample per pixel (sample 0, not the pixel centre: up to 0.6 % of the depth apart at grazing
terrain). The subprocess asks GL where that sample lies, and our camera is rendered with its
projection jittered by the same sub-pixel offset, so both renderers look along the same rays.

pyrender (PyOpenGL, EGL) runs in a subprocess: ``PYOPENGL_PLATFORM`` must be set before PyOpenGL
is first imported, which another test of the session (Qt) may already have done differently.

Tolerance along the ray: 3 steps of a 24-bit depth buffer (both renderers quantise depth) plus
1e-5 of the distance: |dp| <= 3 * 2^-24 * z^2 (far - near) / (near far) * dist / z + 1e-5 dist.
"""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from fogcore import io
from fogcore.render import FogRenderer, RenderSettings
from fogcore.scene import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "countryside.json"
SIZE = (160, 120)

PYRENDER_SCRIPT = textwrap.dedent("""
    import os, sys, json
    os.environ["PYOPENGL_PLATFORM"] = "egl"
    import numpy as np
    import pyrender, trimesh
    from fogcore.scene import load_scene
    args = json.loads(sys.argv[1])
    scene = load_scene(args["scene"])
    cam = scene.camera(args["camera"])
    w, h = args["size"]
    pr = pyrender.Scene(bg_color=[0, 0, 0, 0], ambient_light=[1, 1, 1])
    for m in scene.meshes:
        tm = trimesh.Trimesh(vertices=m.positions.astype(np.float64), faces=m.indices, process=False)
        pr.add(pyrender.Mesh.from_trimesh(tm, smooth=False))
    camera = pyrender.PerspectiveCamera(yfov=np.radians(cam.fov_y), aspectRatio=w / h, znear=cam.near, zfar=cam.far)
    pr.add(camera, pose=np.linalg.inv(cam.view_matrix()))
    r = pyrender.OffscreenRenderer(w, h)
    depth = r.render(pr, flags=pyrender.RenderFlags.DEPTH_ONLY)
    sample = [0.5, 0.5]
    try:  # where the multisampled depth's kept sample lies in its pixel (GL: from the lower left)
        from OpenGL import GL
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, r._renderer._main_fb_ms)
        if GL.glGetIntegerv(GL.GL_SAMPLES) > 1:
            pos = (GL.GLfloat * 2)()
            GL.glGetMultisamplefv(GL.GL_SAMPLE_POSITION, 0, pos)
            sample = [float(pos[0]), float(pos[1])]
    except Exception as error:
        print("sample position unknown:", error, file=sys.stderr)
    r.delete()
    np.save(args["out"], np.asarray(depth, dtype=np.float32))
    json.dump(sample, open(args["out"] + ".json", "w"))
""")


class JitteredCamera:
    """``camera`` with its projection shifted so pixel centres fall on sub-pixel ``sample`` (GL, 0..1)."""

    def __init__(self, camera, sample, size):
        self.camera = camera
        self.eye = camera.eye
        self.offset = (-2.0 * (sample[0] - 0.5) / size[0], -2.0 * (sample[1] - 0.5) / size[1])

    def view_matrix(self):
        return self.camera.view_matrix()

    def projection_matrix(self, aspect):
        P = self.camera.projection_matrix(aspect).copy()
        P[0] += self.offset[0] * P[3]
        P[1] += self.offset[1] * P[3]
        return P


def pyrender_depth(tmp_path, camera_name):
    out = tmp_path / f"depth_{camera_name}.npy"
    args = json.dumps({"scene": str(SCENE), "camera": camera_name, "size": list(SIZE), "out": str(out)})
    proc = subprocess.run([sys.executable, "-c", PYRENDER_SCRIPT, args], capture_output=True, text=True,
                          timeout=240, cwd=ROOT)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        pytest.fail(f"pyrender failed: {last}")
    return np.load(out), json.loads(Path(str(out) + ".json").read_text())


@pytest.mark.parametrize("camera_name", ["default", "house", "overview"])
def test_world_points_match_pyrender(ctx, tmp_path, camera_name):
    scene = load_scene(SCENE)
    cam = scene.camera(camera_name)
    z, sample = pyrender_depth(tmp_path, camera_name)  # (h, w) view depth, row 0 top, 0 = no hit
    z = z.astype(np.float64)
    jittered = JitteredCamera(cam, sample, SIZE)
    renderer = FogRenderer(ctx)
    try:
        renderer.set_scene(scene)
        renderer.set_design(io.load(ROOT / "scenes" / "fig6-cosine-layers.json"))
        renderer.render(jittered, SIZE, RenderSettings(method="texture", fog_size="full"))
        ours = renderer.read_aux()["fog_world"].astype(np.float64)
    finally:
        renderer.release()
    w, h = SIZE
    assert z.shape == (h, w)
    # pyrender's world points: eye + ray * z, ray (through the kept sample) with unit view-axis component
    px, py = np.meshgrid(np.arange(w), np.arange(h))
    P = jittered.projection_matrix(w / h)
    ndc_x = (px + 0.5) / w * 2 - 1
    ndc_y = 1 - (py + 0.5) / h * 2
    ray_view = np.stack([(ndc_x + P[0, 2]) / P[0, 0], (ndc_y + P[1, 2]) / P[1, 1], -np.ones_like(ndc_x)], axis=-1)
    ray = ray_view @ np.linalg.inv(cam.view_matrix())[:3, :3].T
    theirs = cam.eye + ray * z[..., None]
    their_hit = z > 0
    our_hit = np.isfinite(ours[..., 0])
    # silhouettes: pixels whose 3x3 neighbourhood is not all hit / all sky or jumps in depth
    zz = np.where(their_hit, z, np.inf)
    pad = np.pad(zz, 1, mode="edge")
    neigh = np.stack([pad[1 + dy:1 + dy + h, 1 + dx:1 + dx + w] for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    with np.errstate(invalid="ignore"):
        smooth = np.all(np.isfinite(neigh) == np.isfinite(zz)[None], axis=0) & (
            np.nan_to_num(np.ptp(np.where(np.isfinite(neigh), neigh, 0), axis=0)) < 0.05 * np.where(their_hit, z, 1))
    assert (our_hit == their_hit)[smooth].mean() > 0.999, "hit / sky masks agree away from silhouettes"
    both = our_hit & their_hit & smooth
    assert both.mean() > 0.15
    dist = np.linalg.norm(theirs[both] - cam.eye, axis=1)
    zb = z[both]
    step = 2.0 ** -24 * zb ** 2 * (cam.far - cam.near) / (cam.near * cam.far)
    bound = 3 * step * dist / zb + 1e-5 * dist
    err = np.linalg.norm(ours[both] - theirs[both], axis=1)
    frac = (err <= bound).mean()
    assert frac > 0.995, f"{camera_name}: {100 * (1 - frac):.2f}% of pixels beyond the bound (max {np.max(err / bound):.1f}x)"
