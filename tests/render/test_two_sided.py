"""The scene pass shades both sides of a face, as the Mitsuba 3 (``twosided`` diffuse) and Cycles exports do.

A face is lit as the side the eye sees: ``albedo * (ambient + sun * max(0, n . sun))`` with ``n`` the mesh's
normal turned to the eye's side of the triangle. Before, a face seen from behind its normal (a plane from
below, the inside of an open shell, a face wound the other way) was lit by the ambient alone, while the
offline renders lit it. The colours here are the scene pass's linear target (half floats: a step of 4.9e-4
at 0.5 to 1, so TOLERANCE is twice that).
"""
from __future__ import annotations

import numpy as np
import pytest
import trimesh

from fogcore.render import RenderSettings
from fogcore.render.synthetic import quad_mesh, scene_from_meshes
from fogcore.scene import Camera, SceneMesh, Sun, load_scene

TOLERANCE = 1e-3
ALBEDO = np.array([0.6, 0.4, 0.2])
AMBIENT = 0.55
SUN_COLOR, INTENSITY = np.array([1.0, 0.97, 0.9]), 1.2
SIZE = (64, 48)


def lit(renderer, meshes, camera, sun_direction, size=SIZE):
    """The scene pass's linear colour (h, w, 3), row 0 at the top, NaN where no mesh is drawn."""
    scene = scene_from_meshes(meshes, {"c": camera}, ambient=AMBIENT)
    scene.sun = Sun(direction=sun_direction, color=SUN_COLOR, intensity=INTENSITY)
    renderer.set_scene(scene)
    renderer.set_design(None)
    renderer.render(camera, size, RenderSettings(view="scene"))
    w, h = size
    rgba = np.frombuffer(renderer.frame.targets.color.read(), np.float16).reshape(h, w, 4)[::-1].astype(float)
    return np.where(rgba[..., 3:] > 0, rgba[..., :3], np.nan)   # alpha: 1 / depth, 0 where the sky is


def by_hand(sun_direction, normal) -> np.ndarray:
    """``albedo * (ambient + sun * max(0, n . sun))``, computed here."""
    s = np.asarray(sun_direction, float) / np.linalg.norm(sun_direction)
    return ALBEDO * (AMBIENT + SUN_COLOR * INTENSITY * max(0.0, float(np.dot(normal, s))))


def ground(winding: str, scale: float = 1.0, offset=(0.0, 0.0, 0.0)) -> SceneMesh:
    """A 20 x 20 quad in the plane y = 0 (times ``scale``, plus ``offset``) wound, with its normals, towards
    +y (``"up"``) or -y (``"down"``)."""
    corners = np.array([(-10, 0, 10), (10, 0, 10), (10, 0, -10), (-10, 0, -10)], float)
    corners = corners if winding == "up" else corners[::-1]
    return quad_mesh(winding, corners * scale + offset, (*ALBEDO, 1.0))


SUN_UP, SUN_DOWN = (0.3, 1.0, 0.2), (0.3, -1.0, 0.2)
ABOVE = Camera(eye=(0, 4, 4), target=(0, 0, 0), fov_y=40.0, near=0.1, far=100.0)
BELOW = Camera(eye=(0, -4, 4), target=(0, 0, 0), fov_y=40.0, near=0.1, far=100.0)


@pytest.mark.parametrize("winding", ["up", "down"])
@pytest.mark.parametrize("camera, sun, side_in_view", [
    (ABOVE, SUN_UP, (0, 1, 0)),        # the sun on the side in view: lit by it
    (BELOW, SUN_DOWN, (0, -1, 0)),
    (ABOVE, SUN_DOWN, (0, 1, 0)),      # the sun behind the face: the ambient alone, from either side
    (BELOW, SUN_UP, (0, -1, 0)),
], ids=["above-sun-above", "below-sun-below", "above-sun-below", "below-sun-above"])
def test_a_quad_is_lit_on_the_side_in_view_whichever_way_it_is_wound(renderer, winding, camera, sun, side_in_view):
    image = lit(renderer, [ground(winding)], camera, sun)
    drawn = ~np.isnan(image[..., 0])
    assert drawn.mean() > 0.9, "the quad fills the view"
    expected = by_hand(sun, side_in_view)
    error = np.abs(image[drawn] - expected).max()
    assert error <= TOLERANCE, f"{winding}: {np.round(image[drawn].mean(axis=0), 4)}, by hand {np.round(expected, 4)}"


def _speck(at) -> SceneMesh:
    """A triangle 1e-3 across at ``at``: it widens the scene's box, which decides the scene pass's origin."""
    return quad_mesh("speck", np.asarray(at) + [(0, 0, 0), (1e-3, 0, 0), (1e-3, 0, -1e-3), (0, 0, -1e-3)])


def _camera(eye, target, near):
    return Camera(eye=eye, target=target, fov_y=40.0, near=near, far=1e3 * near)


FAR = np.array([5e6, 300.0, -4e6])
PRECISION_CASES = {   # name: (meshes, camera), the quad's underside in view, the sun below it
    # 2e-9 across: the triangle's normal from the derivatives, about 1e-22 long, would square to nothing
    "2e-9 across": ([ground("up", 1e-10)],
                    _camera(np.array([0, -4, 4]) * 1e-10, (0, 0, 0), 2e-12)),
    # 3000 units from the scene pass's origin (the box, with the speck, holds the world origin), seen from
    # 1 cm: a pixel is 2e-4 across there, and so is a float32 step at 3000 (eye-relative, 1e-9)
    "3000 from the origin, from 1 cm": ([ground("up", 0.1, (3000, 0, 3000)), _speck((-3000, 0, -3000))],
                                        _camera((3000, -0.01, 3000.01), (3000, 0, 3000), 1e-3)),
    # 5e6 east: the scene pass uploads it relative to its centre
    "5e6 east": ([ground("up", 1.0, FAR)], _camera(FAR + (0, -4, 4), FAR, 0.02)),
}


@pytest.mark.parametrize("case", sorted(PRECISION_CASES))
def test_the_side_in_view_is_found_at_any_scale_and_far_from_the_origin(renderer, case):
    """The side is judged by the triangle's plane in eye-relative coordinates, scaled before it is made unit."""
    meshes, camera = PRECISION_CASES[case]
    image = lit(renderer, meshes, camera, SUN_DOWN)
    drawn = ~np.isnan(image[..., 0])
    assert drawn.mean() > 0.5
    error = np.abs(image[drawn] - by_hand(SUN_DOWN, (0, -1, 0))).max()
    assert error <= TOLERANCE, f"{case}: off by {error:.4f}"


def _sphere_obj(path, flip=(), normals=False):
    """An icosphere (radius 1, 320 faces) as an OBJ, the faces ``flip`` wound the other way; with
    ``normals``, the sphere's own outward normals as ``vn`` (a file whose winding and normals disagree)."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    faces = sphere.faces.copy()
    faces[list(flip)] = faces[list(flip)][:, ::-1]
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in sphere.vertices]
    if normals:
        lines += [f"vn {x!r} {y!r} {z!r}" for x, y, z in sphere.vertex_normals]
        lines += [f"f {a}//{a} {b}//{b} {c}//{c}" for a, b, c in faces + 1]
    else:
        lines += [f"f {a} {b} {c}" for a, b, c in faces + 1]
    path.write_text("\n".join(lines) + "\n")
    return load_scene(path).meshes


SPHERE_VIEW = Camera(eye=(0, 1.2, 3.2), target=(0, 0, 0), fov_y=45.0, near=0.05, far=100.0)
SPHERE_SUN = (0.5, 0.6, 0.6)


def test_faces_wound_against_the_files_normals_are_shaded_by_the_normals(renderer, tmp_path):
    """A sphere whose file gives outward normals but some faces wound inwards renders as the sphere wound
    outwards (the face's side is its plane's, not its winding's: by winding they would turn inwards)."""
    flip = range(0, 320, 3)
    outward = lit(renderer, _sphere_obj(tmp_path / "out.obj", normals=True), SPHERE_VIEW, SPHERE_SUN, (96, 72))
    mixed = lit(renderer, _sphere_obj(tmp_path / "mixed.obj", flip, normals=True), SPHERE_VIEW, SPHERE_SUN, (96, 72))
    both = ~np.isnan(outward[..., 0]) & ~np.isnan(mixed[..., 0])
    assert both.mean() > 0.3
    assert np.abs(mixed[both] - outward[both]).max() <= TOLERANCE


def test_a_face_flipped_on_a_smooth_mesh_is_lit_as_if_wound_outwards(renderer, tmp_path):
    """An OBJ without normals is shaded smooth by angle: a face wound the other way meets its neighbours at
    a sharp edge and keeps its own (inward, flat) normal, which the scene pass turns to the eye. Truth: the
    same mesh with those faces wound back and their normals negated, every face and normal outwards. Before,
    the flipped faces showed as dark triangles (the ambient alone where the sun lights the sphere)."""
    flip = list(range(0, 320, 7))
    (mesh,) = _sphere_obj(tmp_path / "flipped.obj", flip)
    outward = SceneMesh(name="outward", positions=mesh.positions, normals=mesh.normals.copy(),
                        indices=mesh.indices.copy(), colors=mesh.colors, base_color=mesh.base_color)
    corners = np.unique(mesh.indices[flip])   # each flipped face is a fan of its own: no other face uses its corners
    assert not np.isin(corners, np.delete(mesh.indices, flip, axis=0)).any()
    outward.normals[corners] *= -1
    outward.indices[flip] = outward.indices[flip][:, ::-1]
    truth = lit(renderer, [outward], SPHERE_VIEW, SPHERE_SUN, (96, 72))
    flipped = lit(renderer, [mesh], SPHERE_VIEW, SPHERE_SUN, (96, 72))
    drawn = ~np.isnan(truth[..., 0])
    assert drawn.mean() > 0.3
    np.testing.assert_array_equal(np.isnan(flipped[..., 0]), ~drawn)
    assert np.abs(flipped[drawn] - truth[drawn]).max() <= TOLERANCE


def test_normals_along_the_face_are_kept_on_both_sides(renderer):
    """A vertical card whose normals point up (as a foliage card's are bent) lies within FACING_SLACK of
    neither side: it is lit by its normal as given, seen from the front or from behind, without a pixel of
    it turned (a normal exactly in the face's plane would flip at random with the derivatives' rounding)."""
    card = quad_mesh("card", [(-5, -3, 0), (5, -3, 0), (5, 3, 0), (-5, 3, 0)], (*ALBEDO, 1.0))
    card.normals[:] = (0.0, 1.0, 0.0)
    sun = (0.2, 0.8, 0.5)
    for eye in ((0.5, 0.3, 6.0), (0.5, 0.3, -6.0)):
        image = lit(renderer, [card], Camera(eye=eye, target=(0, 0, 0), fov_y=40.0, near=0.1, far=100.0), sun)
        drawn = ~np.isnan(image[..., 0])
        assert drawn.mean() > 0.5
        assert np.abs(image[drawn] - by_hand(sun, (0, 1, 0))).max() <= TOLERANCE, eye
