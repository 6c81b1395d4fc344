"""The GPU's fog against the CPU reference (fogcore.reference, float64 numpy closed forms).

For every method, every term type and random cameras, the f the GPU writes to its fog texture
must match ``fog_texture_from_depth`` (given the GPU's own depth map) within a float32 tolerance:

* texture / pixel / aa (closed form on the GPU): |f_gpu - f_cpu| <= F_TOL = 2e-4 everywhere;
* vertex (the paper's buffer method): f is interpolated, so the reference is the CPU's f at the
  triangle's vertices, interpolated linearly over the triangle at the GPU's world point (exact on
  flat geometry): |diff| <= VERTEX_TOL = 5e-4;
* march-N: against a CPU mid-point march with the same N: <= F_TOL; and against the closed form
  its error falls as N grows.

World points (``fog_world``) must match the reference's unprojection of the same depth within
WORLD_TOL_REL = 4e-6 of the distance to the eye plus two steps of the 24-bit depth buffer along
the ray (2 * 2^-24 * dz/dd, dz/dd = z^2 (far - near) / (near far)): the GPU reconstructs
eye + ray * view depth in float32 from the depth it samples, which llvmpipe converts from 24 bits
with a rounding one step away from the value read back for the CPU.
"""
from __future__ import annotations

import zlib

from pathlib import Path

import numpy as np
import pytest

from fogcore import io
from fogcore.reference import fog_texture_from_depth
from fogcore.render import RenderSettings
from fogcore.render.synthetic import flat_world_scene
from fogcore.scene import Camera

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
F_TOL = 2e-4
VERTEX_TOL = 5e-4
WORLD_TOL_REL = 4e-6
SIZE = (96, 72)


def design(*terms, **top):
    return io.from_dict({"format": "fogdesign", "version": 1, "max_distance": 1000.0, **top, "terms": list(terms)})


TERMS = {
    "constant": {"type": "constant", "weight": 0.012},
    "cosine": {"type": "cosine", "weight": 0.006, "direction": [0.3, 1.0, 0.2], "wavelength": 9.0, "phase": 0.7},
    "poly1-periodic": {"type": "polynomial", "weight": 0.02, "axes": [[1, 0, 0.3]], "half_width": 12.0,
                       "offset": [3.0], "control": [0.8, 0.1, 0.0, 0.6, 0.8], "tiling": "periodic"},
    "poly1-none": {"type": "polynomial", "weight": 0.03, "axes": [[0, 1, 0]], "half_width": 6.0, "offset": [4.0],
                   "control": [0.2, 1.0, 0.3], "tiling": "none"},
    "poly2-periodic": {"type": "polynomial", "weight": 0.02, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": [25.0, 18.0],
                       "offset": [1.0, -2.0], "control": [[0.1, 0.6, 0.1], [0.7, 0.2, 0.7], [0.1, 0.6, 0.1]]},
    "poly3-none": {"type": "polynomial", "weight": 0.03, "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                   "half_width": [40.0, 10.0, 40.0], "offset": [0.0, 5.0, 0.0],
                   "control": [[[0.2, 0.5], [0.9, 0.1]], [[0.4, 0.8], [0.3, 0.6]]], "tiling": "none"},
    "point": {"type": "point", "weight": 0.08, "center": [5.0, 4.0, -10.0], "c": 1.0, "d": 0.05},
    "line": {"type": "line", "weight": 0.03, "point": [0.0, 3.0, 0.0], "direction": [1, 0, 0.4], "c": 1.0, "d": 0.1},
    "segment": {"type": "line", "weight": 0.05, "point": [-10.0, 2.0, -5.0], "direction": [1, 0.1, 0], "length": 25.0,
                "c": 1.0, "d": 0.2},
    "sphere": {"type": "sphere", "weight": 0.04, "center": [0.0, 5.0, -20.0], "radius": 8.0, "c": 1.0, "d": 0.1},
    "height": {"type": "height", "weight": 0.03, "base": 0.0, "falloff": 0.12},
    "gaussian": {"type": "gaussian", "weight": 0.05, "center": [-8.0, 3.0, -15.0], "sigma": 9.0},
    "subtracted-point": {"type": "point", "weight": -0.004, "center": [0.0, 2.0, 0.0], "c": 1.0, "d": 0.02},
}

DESIGNS = {name: design(TERMS["constant"] if name != "constant" else TERMS["constant"], term)
           if name != "constant" else design(term) for name, term in TERMS.items()}
DESIGNS["all-terms-windy"] = design(*TERMS.values(), wind={"velocity": [2.0, 0.0, 1.0]},
                                    inscattering={"color": [1, 0.9, 0.7], "strength": 0.5, "exponent": 8})
DESIGNS["limits"] = design(TERMS["constant"], TERMS["cosine"], start_distance=6.0, max_distance=120.0,
                           max_opacity=0.9, sky_distance=300.0)
for figure in ("fig6-cosine-layers", "fig7-polynomials", "fig8-point-potentials", "mix16", "default"):
    DESIGNS[figure] = io.load(SCENES / f"{figure}.json")


@pytest.fixture(scope="module")
def flat():
    return flat_world_scene()


def random_camera(scene, rng) -> Camera:
    lo, hi = scene.bounds
    centre = scene.bounds.mean(axis=0)
    eye = np.array([rng.uniform(lo[0], hi[0]) * 0.6, rng.uniform(lo[1] + 3, hi[1] + 10), rng.uniform(lo[2], hi[2]) * 0.6])
    target = centre + rng.normal(size=3) * np.array([40.0, 3.0, 40.0])
    target[1] = min(target[1], eye[1] - 1.0)
    return Camera(eye=eye, target=target, fov_y=rng.uniform(35, 70), near=rng.choice([0.1, 0.5, 1.0]), far=2000.0)


def gpu_and_cpu(renderer, camera, settings, d, t=0.0):
    renderer.render(camera, SIZE, settings, t=t)
    aux = renderer.read_aux()
    frame = renderer.frame
    ref = fog_texture_from_depth(d, renderer.read_depth(), frame.inv_view_proj, frame.eye, t=t, aa=settings.aa,
                                 fog_size=frame.fog_size)
    return aux, ref


def check_world(aux, ref, camera):
    gw, cw = aux["fog_world"].astype(np.float64), ref["world"]
    assert (np.isnan(gw[..., 0]) == np.isnan(cw[..., 0])).all(), "hit masks differ"
    hit = np.isfinite(cw[..., 0])
    dist = np.linalg.norm(cw[hit] - camera.eye, axis=1)
    z = (cw[hit] - camera.eye) @ camera.forward
    depth_step = 2.0 ** -24 * z ** 2 * (camera.far - camera.near) / (camera.near * camera.far)
    err = np.linalg.norm(gw[hit] - cw[hit], axis=1)
    bound = WORLD_TOL_REL * dist + 2.0 * depth_step * dist / z + 1e-5
    assert (err <= bound).all(), f"world error {np.max(err / bound):.2f} x the bound"


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_closed_form_matches_reference_for_every_term(renderer, countryside, name):
    d = DESIGNS[name]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    rng = np.random.default_rng(zlib.crc32(name.encode()))     # fixed per name (hash(str) changes per run)
    for k in range(2):
        cam = random_camera(countryside, rng) if k else countryside.camera()
        fog_size = [(96, 72), (37, 23)][k]
        aux, ref = gpu_and_cpu(renderer, cam, RenderSettings(method="texture", fog_size=fog_size), d, t=1.5 * k)
        err = np.abs(aux["fog_transmittance"] - ref["transmittance"])
        assert err.max() <= F_TOL, f"{name}: max |f_gpu - f_cpu| = {err.max():.2e}"
        check_world(aux, ref, cam)


@pytest.mark.parametrize("method,aa,fog_size", [("texture", False, "full"), ("texture", False, (40, 30)),
                                                ("texture", True, (40, 30)), ("texture", True, (23, 17)),
                                                ("texture", True, (128, 100)), ("pixel", False, "full"),
                                                ("march-32", False, (48, 36))])
def test_methods_match_reference_on_random_cameras(renderer, countryside, method, aa, fog_size):
    d = DESIGNS["all-terms-windy"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    rng = np.random.default_rng(7)
    for _ in range(3):
        cam = random_camera(countryside, rng)
        settings = RenderSettings(method=method, fog_size=fog_size, aa=aa)
        aux, ref = gpu_and_cpu(renderer, cam, settings, d, t=2.0)
        if settings.march_steps:
            ref_f = cpu_march(d, ref["world"], renderer.frame, settings.march_steps, t=2.0)
        else:
            ref_f = ref["transmittance"]
        err = np.abs(aux["fog_transmittance"] - ref_f)
        assert err.max() <= F_TOL, f"{method} aa={aa} {fog_size}: {err.max():.2e}"
        check_world(aux, ref, cam)


def cpu_march(d, world, frame, steps, t=0.0):
    """Mid-point march of design.density from eye + start u to each hit point (sky: its rule)."""
    eye = frame.eye
    f = np.full(world.shape[:2], np.nan)
    hit = np.isfinite(world[..., 0])
    p = world[hit]
    delta = p - eye
    L = np.linalg.norm(delta, axis=1)
    u = delta / L[:, None]
    start = np.minimum(d.start_distance, L)
    h = (L - start) / steps
    tau = np.zeros(len(p))
    for i in range(steps):
        tau += d.density(eye + (start + (i + 0.5) * h)[:, None] * u, t)
    fh = np.exp(-np.maximum(tau * h, 0.0))
    fh = np.where(L > d.max_distance, 0.0, fh)
    f[hit] = np.maximum(fh, 1.0 - d.max_opacity)
    f[~hit] = 1.0 - d.max_opacity if d.sky_distance is None else np.nan
    return np.where(np.isnan(f), 0.0, f)


def test_march_converges_to_the_closed_form(renderer, countryside):
    d = DESIGNS["fig8-point-potentials"]
    renderer.set_scene(countryside)
    renderer.set_design(d)
    cam = countryside.camera()
    renderer.render(cam, SIZE, RenderSettings(method="texture", fog_size=(48, 36)))
    closed = renderer.read_aux()["fog_transmittance"]
    errors = []
    for n in (4, 16, 64):
        renderer.render(cam, SIZE, RenderSettings(method=f"march-{n}", fog_size=(48, 36)))
        errors.append(np.abs(renderer.read_aux()["fog_transmittance"] - closed).max())
    assert errors[0] > errors[1] > errors[2], errors


@pytest.mark.parametrize("name", ["constant", "cosine", "point", "all-terms-windy", "limits"])
def test_vertex_method_interpolates_per_vertex_reference(renderer, flat, name):
    """Buffer method: the GPU's f is the CPU's per-vertex f interpolated over the (flat) triangle."""
    d = DESIGNS[name]
    renderer.set_scene(flat)
    renderer.set_design(d)
    tris = np.concatenate([m.positions[m.indices].astype(np.float64) for m in flat.meshes])  # (T, 3, 3)
    for cam_name in ("default", "low", "posts"):
        cam = flat.camera(cam_name)
        renderer.render(cam, SIZE, RenderSettings(method="vertex", fog_size=(64, 48)), t=0.5)
        aux = renderer.read_aux()
        world = aux["fog_world"].astype(np.float64)
        hit = np.isfinite(world[..., 0])
        pts = world[hit]
        tri, bary = locate(tris, pts)
        assert (tri >= 0).all(), "every world point of the buffer lies on a triangle of the scene"
        fv = d.transmittance(cam.eye[None, :], tris[tri].reshape(-1, 3), t=0.5).reshape(-1, 3)
        expected = (fv * bary).sum(axis=1)
        err = np.abs(aux["fog_transmittance"][hit] - expected)
        assert err.max() <= VERTEX_TOL, f"{name}/{cam_name}: {err.max():.2e}"
        sky = ~hit
        if sky.any() and d.sky_distance is None:
            assert np.allclose(aux["fog_transmittance"][sky], 1.0 - d.max_opacity, atol=1e-6)


def locate(tris, pts, tol=1e-3):
    """Index of the triangle each point lies on (-1: none) and its barycentric coordinates."""
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    n = np.cross(b - a, c - a)
    area2 = np.einsum("ij,ij->i", n, n)
    best = np.full(len(pts), -1)
    bary = np.zeros((len(pts), 3))
    best_score = np.full(len(pts), np.inf)
    for k in range(len(tris)):
        rel = pts - a[k]
        dist = np.abs(rel @ n[k]) / np.sqrt(area2[k])
        v0, v1 = b[k] - a[k], c[k] - a[k]
        l1 = np.cross(rel, v1) @ n[k] / area2[k] * -1
        l2 = np.cross(v0, rel) @ n[k] / area2[k]
        l1 = (np.cross(v1, rel) @ n[k]) / area2[k] * -1
        # solve rel = l1 v0 + l2 v1 exactly
        l1 = np.einsum("ij,j->i", np.cross(rel, v1), n[k]) / area2[k]
        l2 = np.einsum("ij,j->i", np.cross(v0, rel), n[k]) / area2[k]
        l0 = 1.0 - l1 - l2
        outside = np.maximum(0, -np.minimum(np.minimum(l0, l1), l2))
        score = dist + outside * np.sqrt(np.sqrt(area2[k]))
        better = (score < best_score) & (dist < tol * (1 + np.linalg.norm(rel, axis=1))) & (outside < 1e-3)
        best[better] = k
        best_score[better] = score[better]
        bary[better] = np.stack([l0, l1, l2], axis=1)[better]
    return best, bary
