"""A big scene in the editor is read, given its normals and uploaded once, when it is opened: orbiting,
picking, placing a term on it and Design > Fit to Scene work from what is there (the depth the
frame drew, the scene's bounds), never the mesh's millions of triangles again."""
from __future__ import annotations

import numpy as np
import trimesh
from PySide6.QtCore import QPoint, Qt

from fogcore.terms import Sphere
from call_counts import counted


def _terrain(path, n=30):
    """A rolling 100 m heightfield PLY without normals (smooth by angle on load)."""
    x, z = np.meshgrid(np.linspace(-50, 50, n + 1), np.linspace(-50, 50, n + 1))
    y = 3 * np.sin(x / 9) * np.cos(z / 11)
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    faces = np.r_[np.c_[i.ravel(), (i + n + 1).ravel(), (i + 1).ravel()],
                  np.c_[(i + 1).ravel(), (i + n + 1).ravel(), (i + n + 2).ravel()]]
    trimesh.Trimesh(np.c_[x.ravel(), y.ravel(), z.ravel()], faces, process=False).export(path)
    return path


def test_orbit_pick_place_and_fit_do_not_process_the_mesh_again(qtbot, window, show_active, tmp_path, monkeypatch):
    import fogcore.render.scene_pass as scene_pass
    import fogcore.scene as scene_module

    calls = {"read": 0, "normals": 0, "upload": 0}
    monkeypatch.setattr(scene_module, "_load_meshes", counted(calls, "read", scene_module._load_meshes))
    monkeypatch.setattr(scene_module, "_creased_normals", counted(calls, "normals", scene_module._creased_normals))
    monkeypatch.setattr(scene_pass.ScenePass, "upload", counted(calls, "upload", scene_pass.ScenePass.upload))
    doc = window.document
    doc.add_term(Sphere(weight=0.05, center=(0.0, 20.0, 0.0), radius=5.0))
    assert window.open_scene(_terrain(tmp_path / "terrain.ply"))
    vp = show_active(window, (640, 480))
    qtbot.waitUntil(lambda: vp.frames > 0 and vp.refined, timeout=20000)
    assert calls == {"read": 1, "normals": 1, "upload": 1}

    corner, centre = QPoint(30, 30), QPoint(vp.width() // 2, vp.height() // 2)
    for step in range(3):                                            # an orbit: drags from a corner, no gizmo
        frames, eye = vp.frames, vp.camera.camera().eye
        qtbot.mousePress(vp, Qt.LeftButton, pos=corner)
        qtbot.mouseMove(vp, corner + QPoint(40, 0))
        qtbot.mouseRelease(vp, Qt.LeftButton, pos=corner + QPoint(40, 0))
        qtbot.waitUntil(lambda: vp.frames > frames and vp.refined, timeout=20000)
        assert not np.allclose(vp.camera.camera().eye, eye)
    ground = vp.pick(centre.x(), centre.y())
    assert ground is not None and abs(ground[1]) <= 3.01             # on the terrain, within its hills
    doc.select(len(doc.design.terms) - 1)
    window.inspector.editors["sphere"].place.click()
    qtbot.mouseClick(vp, Qt.LeftButton, pos=centre)
    np.testing.assert_allclose(doc.design.terms[-1].center, ground, atol=1e-3)
    window.fit_to_scene()
    frames = vp.frames
    vp.request_frame()
    qtbot.waitUntil(lambda: vp.frames > frames and vp.refined, timeout=20000)
    assert calls == {"read": 1, "normals": 1, "upload": 1}
