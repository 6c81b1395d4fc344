"""The view kept with a design: orbit to a good view, save, close, Open Recent (or crash and recover),
and the view comes back exactly, over the very scene file it was seen over; another scene, that file
changed (or a file its mesh loads: a .gltf's .bin exported again), or a stored value that is not a view
gives the scene's default camera, as a fresh open does.

The design file holds no camera (the format is a contract for other renderers): the editor's settings
keep the view per design, and the recovery file keeps the view of the session."""
from __future__ import annotations

import json
import math
import os
import shutil
import sys

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication, QMessageBox

import fogcore
from fogcore.scene import load_scene

from app import cli, design_scenes, recovery
from app.camera import CameraController
from app.mainwindow import MainWindow, settings
from conftest import SCENES


@pytest.fixture
def scene(tmp_path):
    """A copy of the bundled countryside (its five cameras, "default" the default one), for this test
    alone to touch."""
    folder = tmp_path / "scene"
    folder.mkdir()
    for name in ("countryside.json", "countryside.glb"):
        shutil.copy(SCENES / name, folder / name)
    return folder / "countryside.json"


@pytest.fixture
def errors(monkeypatch):
    """The error dialogs shown (none may be)."""
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda _p, title, text, *a, **k: shown.append(text)))
    return shown


@pytest.fixture
def recovery_folder(tmp_path, monkeypatch):
    folder = tmp_path / "recovery"
    folder.mkdir()
    monkeypatch.setenv("FOGDESIGN_RECOVERY_DIR", str(folder))
    return folder


@pytest.fixture
def views_table():
    """The settings' table of views, for a test to spoil: removed after it (the next test's is sound)."""
    yield
    settings().remove(design_scenes.VIEWS_KEY)


def _window(qtbot) -> MainWindow:
    window = MainWindow()
    qtbot.addWidget(window)
    return window


def _drag(viewport, button, dx: float, dy: float, modifiers=Qt.NoModifier) -> None:
    """A mouse drag of ``dx``, ``dy`` pixels with ``button`` held, as the user makes it (from a corner,
    away from the gizmos)."""
    start = QPointF(12, 12)
    end = start + QPointF(dx, dy)
    for kind, pos, pressed, held in ((QEvent.MouseButtonPress, start, button, button),
                                     (QEvent.MouseMove, end, Qt.NoButton, button),
                                     (QEvent.MouseButtonRelease, end, button, Qt.NoButton)):
        QApplication.sendEvent(viewport, QMouseEvent(kind, pos, viewport.mapToGlobal(pos), pressed, held, modifiers))


def _look_around(window) -> None:
    """Orbit, pan and zoom to a view of one's own, and a fly speed of one's own."""
    vp = window.viewport
    _drag(vp, Qt.LeftButton, 137, -41)
    _drag(vp, Qt.MiddleButton, 23, 17)
    _drag(vp, Qt.RightButton, 0, -53)
    vp.set_fly_speed(3.7)


def _seen(window):
    """What the viewport shows the scene through: its view and projection matrices, the fly speed and
    what the Camera box says (a camera's name, or "" for "(moved)")."""
    cam = window.view.camera
    return cam.view_matrix(), cam.projection_matrix(16 / 9), cam.speed, window.camera_combo.currentText()


def _same(a, b) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(a[:3], b[:3])) and a[3] == b[3]


def _default(qtbot, scene_path):
    """What a fresh window shows ``scene_path`` at: its default camera."""
    fresh = _window(qtbot)
    assert fresh.open_scene(scene_path)
    return _seen(fresh)


def _open_recent(window, path) -> None:
    window._fill_recent()
    next(a for a in window.recent_menu.actions() if a.text() == str(path.resolve())).trigger()


def test_open_recent_brings_back_the_view_it_was_left_at(qtbot, window, sample_path, scene, errors):
    """Saved at one view, looked around on, closed: Open Recent opens the scene and the view the window
    closed at, to the bit (not the scene's default camera), "(moved)" in the Camera box."""
    assert window.open_scene(scene)
    default = _seen(window)
    assert default[3] == "default"
    _look_around(window)
    assert window.save()
    _drag(window.viewport, Qt.LeftButton, -61, 12)       # after the save: the close keeps this one
    left = _seen(window)
    assert not _same(left, default) and left[3] == ""
    assert window.close()

    again = _window(qtbot)
    _open_recent(again, sample_path)
    assert again.view.scene_path == str(scene.resolve())
    assert _same(_seen(again), left) and again.speed.value() == 3.7
    assert again.statusBar().currentMessage().endswith(
        "the scene it was last saved with, at the view it was left at")
    assert errors == []
    plain = sample_path.parent / "plain.json"      # the design file holds the fog alone, as fogcore writes it
    fogcore.save(again.document.design, plain)
    assert sample_path.read_bytes() == plain.read_bytes()


def test_a_view_at_a_scene_camera_comes_back_named(qtbot, window, sample_path, scene):
    """At the scene's "valley" camera (key 5) when saved: back at it, the Camera box naming it."""
    assert window.open_scene(scene)
    assert window.viewport.go_to_camera_index(4)
    assert window.save()
    valley = _seen(window)
    assert valley[3] == "valley"

    again = _window(qtbot)
    assert again.open_design(sample_path)
    assert _same(_seen(again), valley) and again.viewport.shown_camera == "valley"


def test_over_another_scene_a_design_opens_at_its_default_camera(qtbot, window, sample_path, scene, tmp_path):
    """The view belongs to the scene file it was seen over: a design opened over another scene (here
    ``--scene`` naming it) shows that scene's default camera."""
    import trimesh

    assert window.open_scene(scene)
    _look_around(window)
    assert window.save()
    part = tmp_path / "part.stl"
    trimesh.creation.box(extents=(10, 20, 2)).export(part)
    other = _window(qtbot)
    assert other.open_scene(part)
    assert other.open_design(sample_path, with_scene=False)
    assert _same(_seen(other), _default(qtbot, part))
    assert "at the view" not in other.statusBar().currentMessage()


@pytest.mark.parametrize("written", ["countryside.json", "countryside.glb"])
def test_over_the_scene_file_written_since_a_design_opens_at_its_default_camera(qtbot, window, sample_path,
                                                                                 scene, written):
    """The scene file, or the mesh file a scene JSON names, written again since the view was kept (a mesh
    exported again, here the same bytes): the scene comes back with the design, at its default camera."""
    assert window.open_scene(scene)
    _look_around(window)
    assert window.save()
    stat = (scene.parent / written).stat()
    os.utime(scene.parent / written, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))
    changed = _window(qtbot)
    assert changed.open_design(sample_path)
    assert changed.view.scene_path == str(scene.resolve())
    assert _same(_seen(changed), _default(qtbot, scene)) and _seen(changed)[3] == "default"
    assert changed.statusBar().currentMessage().endswith("the scene it was last saved with")


def _box_gltf(extents) -> dict:
    """A box of ``extents`` as a .gltf and one .bin buffer beside it ({file name: bytes}), as trimesh writes
    it (as Blender's glTF Separate does)."""
    import trimesh

    return trimesh.exchange.gltf.export_gltf(trimesh.Scene(trimesh.creation.box(extents=extents)), merge_buffers=True)


def _gltf_scene(folder, through_json: bool = False):
    """A 40 x 6 x 30 box as ``folder``/model.gltf with its geometry in a .bin; the file to open: the .gltf,
    or (``through_json``) a scene JSON naming it."""
    folder.mkdir()
    for name, data in _box_gltf((40.0, 6.0, 30.0)).items():
        (folder / name).write_bytes(data)
    if not through_json:
        return folder / "model.gltf"
    (folder / "scene.json").write_text(json.dumps({"mesh": "model.gltf"}))
    return folder / "scene.json"


@pytest.fixture(params=["the .gltf", "a scene JSON naming the .gltf"])
def gltf_scene(tmp_path, request):
    """:func:`_gltf_scene`, opened as it is and through a scene JSON."""
    return _gltf_scene(tmp_path / "gltf", request.param != "the .gltf")


def _export_bin_again(gltf) -> None:
    """The .bin of :func:`_gltf_scene`'s ``gltf`` written again as a 20 x 9 x 50 box (other bytes, the same
    size, a modification time 1 s later), the .gltf left as it is, byte for byte and its time."""
    untouched = gltf.read_bytes(), gltf.stat().st_mtime_ns
    (bin_name,) = [b["uri"] for b in json.loads(gltf.read_text())["buffers"]]
    buffer, again = gltf.parent / bin_name, _box_gltf((20.0, 9.0, 50.0))[bin_name]
    assert again != buffer.read_bytes() and len(again) == buffer.stat().st_size
    stat = buffer.stat()
    buffer.write_bytes(again)
    os.utime(buffer, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))
    assert (gltf.read_bytes(), gltf.stat().st_mtime_ns) == untouched


@pytest.mark.parametrize("bin_file", ["unchanged", "exported again"])
def test_a_gltf_whose_bin_is_exported_again_opens_at_its_default_camera(qtbot, window, sample_path, gltf_scene,
                                                                        bin_file):
    """The geometry of a .gltf lives in its .bin: the .bin exported again (other vertices, the same size,
    a later time), the .gltf untouched, is another scene, opened at its default camera; the .bin as it
    was gives the view back."""
    assert window.open_scene(gltf_scene)
    _look_around(window)
    assert window.save()
    left, bounds = _seen(window), window.view.scene.bounds
    if bin_file == "exported again":
        _export_bin_again(gltf_scene.parent / "model.gltf")

    reopened = _window(qtbot)
    assert reopened.open_design(sample_path)
    assert reopened.view.scene_path == str(gltf_scene.resolve())
    if bin_file == "unchanged":
        assert _same(_seen(reopened), left)
        assert reopened.statusBar().currentMessage().endswith("at the view it was left at")
    else:
        assert not np.array_equal(reopened.view.scene.bounds, bounds)     # the new geometry is shown
        assert _same(_seen(reopened), _default(qtbot, gltf_scene)) and not _same(_seen(reopened), left)
        assert reopened.statusBar().currentMessage().endswith("the scene it was last saved with")


@pytest.mark.parametrize("case", ["its .bin gone", "an image named with a NUL", "the .gltf not JSON"])
def test_a_scene_file_missing_or_bad_is_another_scene_never_an_error(tmp_path, case):
    """What tells a scene (:func:`app.design_scenes.scene_file`) for a .gltf whose .bin is gone since, one
    naming a file no system can have, or one spoiled: another scene than the one kept (a view kept over it
    does not come back), as the settings' JSON keeps it, and never an exception."""
    gltf = _gltf_scene(tmp_path / "gltf")
    kept = design_scenes.scene_file(gltf, "y", gltf)
    doc = json.loads(gltf.read_text())
    if case == "its .bin gone":
        (gltf.parent / doc["buffers"][0]["uri"]).unlink()
    else:
        stat = gltf.stat()
        gltf.write_text(json.dumps({**doc, "images": [{"uri": "a\x00b.png"}]}) if case == "an image named with a NUL"
                        else "{not JSON")
        os.utime(gltf, ns=(stat.st_atime_ns, stat.st_mtime_ns))        # the .gltf's time as it was
    now = design_scenes.scene_file(gltf, "y", gltf)
    assert now != kept and json.loads(json.dumps(now)) == now
    assert design_scenes.view_over(json.loads(json.dumps({"scene": kept, "camera": {}})), now) is None


def _previous_identity(scene) -> list:
    """The scene as the editor before this one told it: the scene file's and the mesh file's resolved
    path, modification time and size (its up axis after the first), and no other file."""
    loaded = load_scene(scene)
    files = [scene.resolve(), loaded.mesh_source.resolve()]
    found = [str(files[0]), loaded.up, files[0].stat().st_mtime_ns, files[0].stat().st_size]
    if files[1] != files[0]:
        found += [str(files[1]), files[1].stat().st_mtime_ns, files[1].stat().st_size]
    return found


@pytest.mark.parametrize("kind", ["a scene JSON and its .glb", "a .gltf and its .bin"])
def test_a_view_the_previous_editor_kept(qtbot, window, sample_path, scene, views_table, kind):
    """A settings entry from the editor before this one, its scene told by the scene and mesh files alone:
    over a scene of no other files it is the same entry, the view comes back as it did; over a .gltf with
    a .bin it cannot tell whether the .bin changed since, so it is another scene, at the default camera."""
    path = scene if kind == "a scene JSON and its .glb" else _gltf_scene(scene.parent.parent / "gltf")
    assert window.open_scene(path)
    _look_around(window)
    assert window.save()
    left = _seen(window)
    store = settings()
    table = json.loads(store.value(design_scenes.VIEWS_KEY))
    table[str(sample_path.resolve())]["scene"] = _previous_identity(path)
    store.setValue(design_scenes.VIEWS_KEY, json.dumps(table))
    del store

    again = _window(qtbot)
    assert again.open_design(sample_path)
    assert again.view.scene_path == str(path.resolve())
    assert _same(_seen(again), left if path is scene else _default(qtbot, path))


def test_fogdesign_edit_naming_the_same_scene_brings_the_view_back(qtbot, monkeypatch, window, sample_path, scene,
                                                                  recovery_folder):
    """``fogdesign edit DESIGN --scene SCENE`` (a launcher's, a script's, the shell history's) asks for the
    very pairing the view was kept with: the view comes back, as Open Recent brings it."""
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)     # start_editor installs its own
    assert window.open_scene(scene)
    _look_around(window)
    assert window.save()
    left = _seen(window)
    started = cli.start_editor(str(sample_path), str(scene))
    qtbot.addWidget(started)
    assert _same(_seen(started), left)


def _crashed(window, recovery_folder):
    """The window's recovery file under the name a crashed editor leaves (a pid that is gone)."""
    dead = recovery_folder / "session-999999999.json"
    os.replace(window.autosaver.path, dead)
    window.document.undo_stack.setClean()
    return dead


def test_recovery_brings_back_the_view_the_session_was_at(qtbot, window, scene, recovery_folder):
    """An edit, autosaved; then the camera moves, no edit since: the view is autosaved too, and recovery
    opens the scene at it."""
    saver = window.autosaver
    saver.path = recovery_folder / "session-mine.json"
    saver.timer.setInterval(20)               # 3 s in the editor
    saver.watch.setInterval(20)
    assert window.open_scene(scene)
    window.document.edit_term(0, weight=0.5)
    qtbot.waitUntil(saver.path.exists, timeout=3000)
    assert recovery.read_session(saver.path).view == window._kept_view()
    _look_around(window)
    left = _seen(window)
    qtbot.waitUntil(lambda: recovery.read_session(saver.path).view == window._kept_view(), timeout=3000)
    dead = _crashed(window, recovery_folder)

    other = _window(qtbot)
    assert other.recover(dead)
    assert other.view.scene_path == str(scene.resolve())
    assert _same(_seen(other), left)
    assert other.document.design.terms[0].weight == 0.5
    other.document.undo_stack.setClean()


def test_recovery_over_a_gltf_whose_bin_is_exported_since_opens_at_its_default_camera(qtbot, window, tmp_path,
                                                                                       recovery_folder):
    """The session's view was autosaved over a .gltf whose .bin is exported again before the recovery:
    the work comes back over the new geometry at the scene's default camera."""
    gltf = _gltf_scene(tmp_path / "gltf")
    window.autosaver.path = recovery_folder / "session-mine.json"
    assert window.open_scene(gltf)
    window.document.edit_term(0, weight=0.5)
    _look_around(window)
    left = _seen(window)
    window.autosaver.write()
    dead = _crashed(window, recovery_folder)
    _export_bin_again(gltf)

    other = _window(qtbot)
    assert other.recover(dead)
    assert other.view.scene_path == str(gltf.resolve()) and other.document.design.terms[0].weight == 0.5
    assert _same(_seen(other), _default(qtbot, gltf)) and not _same(_seen(other), left)
    other.document.undo_stack.setClean()


def test_a_time_scrubbed_to_after_the_last_edit_is_autosaved_too(qtbot, window, scene, recovery_folder):
    """An edit, autosaved; then the timeline moved to 7.5 s, no edit since, the camera as it was: the time
    is autosaved too (recovery opens at the time the session was at, as at its view)."""
    saver = window.autosaver
    saver.path = recovery_folder / "session-mine.json"
    saver.timer.setInterval(20)
    saver.watch.setInterval(20)
    assert window.open_scene(scene)
    window.document.edit_term(0, weight=0.5)
    qtbot.waitUntil(saver.path.exists, timeout=3000)
    assert recovery.read_session(saver.path).t == 0.0
    window.view.set_time(7.5)
    qtbot.waitUntil(lambda: recovery.read_session(saver.path).t == 7.5, timeout=3000)
    window.document.undo_stack.setClean()


BAD_VIEWS = {
    "none (an earlier version's file)": None,
    "a NaN": lambda kept: kept["camera"]["target"].__setitem__(1, math.nan),
    "an infinity": lambda kept: kept["camera"].update(distance=math.inf),
    "a number past a float": lambda kept: kept["camera"].update(distance=10 ** 400),    # JSON's integers have no end
    "a pitch past straight up": lambda kept: kept["camera"].update(pitch=2.0),
    "no field of view": lambda kept: kept["camera"].update(fov_y=0.0),
    "the far plane inside the near": lambda kept: kept["camera"].update(far=kept["camera"]["near"] / 2),
    "a speed out of range": lambda kept: kept["camera"].update(speed=1e9),
    "a number missing": lambda kept: kept["camera"].pop("distance"),
    "a number as text": lambda kept: kept["camera"].update(yaw="0.5"),
    "a camera that is not one": lambda kept: kept.update(camera=[1, 2, 3]),
}


def _spoiled(kept, case):
    """``kept`` (a kept view) as ``BAD_VIEWS[case]`` spoils it."""
    if BAD_VIEWS[case] is None:
        return None
    kept = json.loads(json.dumps(kept))
    BAD_VIEWS[case](kept)
    return kept


@pytest.mark.parametrize("case", ["none (an earlier version's file)", "a NaN", "a number past a float",
                                  "a camera that is not one"])
def test_a_bad_view_in_a_recovery_file_recovers_at_the_default_camera(qtbot, window, scene, recovery_folder,
                                                                      errors, case):
    window.autosaver.path = recovery_folder / "session-mine.json"
    assert window.open_scene(scene)
    window.document.edit_term(0, weight=0.5)
    _look_around(window)
    window.autosaver.write()
    dead = _crashed(window, recovery_folder)
    data = json.loads(dead.read_text())
    data["view"] = _spoiled(data["view"], case)
    if data["view"] is None:
        del data["view"]
    dead.write_text(json.dumps(data))

    other = _window(qtbot)
    assert other.recover(dead)
    assert other.document.design.terms[0].weight == 0.5 and errors == []
    assert _same(_seen(other), _default(qtbot, scene))
    other.document.undo_stack.setClean()


@pytest.mark.parametrize("case", ["a NaN", "a pitch past straight up", "a number as text", "a number past a float",
                                  "the table not JSON", "the table a list", "the entry a list"])
def test_a_bad_view_in_the_settings_opens_at_the_default_camera(qtbot, window, sample_path, scene, errors,
                                                                views_table, case):
    """A settings file spoiled by hand, by a crash mid-write or by another version: the design and its
    scene open as ever, at the scene's default camera, without a word of error (every way a state can
    be bad: the last test)."""
    assert window.open_scene(scene)
    _look_around(window)
    assert window.save()
    store = settings()
    if case == "the table not JSON":
        store.setValue(design_scenes.VIEWS_KEY, "{not json")
    elif case == "the table a list":
        store.setValue(design_scenes.VIEWS_KEY, "[1, 2]")
    else:
        table = json.loads(store.value(design_scenes.VIEWS_KEY))
        key = str(sample_path.resolve())
        table[key] = [table[key]] if case == "the entry a list" else _spoiled(table[key], case)
        store.setValue(design_scenes.VIEWS_KEY, json.dumps(table))
    del store

    again = _window(qtbot)
    assert again.open_design(sample_path)
    assert again.view.scene_path == str(scene.resolve()) and errors == []
    assert _same(_seen(again), _default(qtbot, scene))


def test_the_camera_state_gives_back_the_very_view_and_refuses_what_is_not_one():
    """:meth:`CameraController.state` through JSON and back: the same matrices and fly speed to the bit;
    taken in fly mode, the far plane the flight had pushed out. A bad state leaves the camera as it is."""
    cam = CameraController()
    cam.set_look((310.5, 42.25, -17.0), (12.0, 3.5, 8.0), fov_y=38.0, near=0.2, far=900.0)
    cam.orbit(33, -12)
    cam.zoom(1.7)
    cam.speed = 2.5
    cam.fly = True
    cam.fly_move(1, 0.5, 0, 40.0)             # 100 m of flight: the far plane goes out with it
    seen = cam.view_matrix(), cam.projection_matrix(1.5), cam.far_plane
    back = CameraController()
    assert back.restore(json.loads(json.dumps(cam.state())))
    assert not back.fly and back.speed == 2.5
    assert all(np.array_equal(a, b) for a, b in zip((back.view_matrix(), back.projection_matrix(1.5),
                                                     back.far_plane), seen))
    before = back.state()
    for case in BAD_VIEWS:
        if BAD_VIEWS[case] is not None:
            assert not back.restore(_spoiled({"camera": cam.state()}, case)["camera"]), case
    assert not back.restore("a view")
    assert back.state() == before
    assert back.restore({**before, "roll": 0.0}) and back.state() == before    # a later editor's key
    fresh = CameraController()
    assert fresh.restore(before) and fresh.state() == before
