"""The cameras and the sun a glTF file carries (what :mod:`fogcore.scene` reads besides its meshes).

glTF 2.0 conventions: y up, a camera looks down its node's local -z with local +y up, a
``KHR_lights_punctual`` directional light shines down its node's local -z. A node's world
transform is the product of its ancestors' (``matrix``, or translation * rotation * scale).
Perspective ``yfov`` is the vertical field of view in radians; ``zfar`` may be absent
(an infinite projection), ``aspectRatio`` is not kept: the viewport's or the image's aspect rules.

* Every perspective camera of the default scene becomes a :class:`~fogcore.scene.Camera`, in
  node order (the first is the scene's default), named after its node (else its camera entry,
  else ``camera N``); names are made unique with `` 2``, `` 3``... Orthographic cameras are
  skipped (the renderer draws perspective only).
* The first directional light becomes the :class:`~fogcore.scene.Sun`: its direction is the
  node's local +z (towards the light), its colour the light's linear ``color``; ``intensity``
  (lux) is not a relative scale and is not used.
"""
from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np

GLB_MAGIC = 0x46546C67  # "glTF"
JSON_CHUNK = 0x4E4F534A  # "JSON"


def read_document(path: Path) -> dict | None:
    """The glTF JSON of a .gltf or .glb file, or None when it has none to read (not glTF). Of a .glb
    only the 20-byte header and the JSON chunk are read, not the binary chunk after it."""
    with path.open("rb") as file:
        data = file.read(20)
        if len(data) == 20 and struct.unpack_from("<I", data, 0)[0] == GLB_MAGIC:
            length, kind = struct.unpack_from("<II", data, 12)
            if kind != JSON_CHUNK:
                return None
            data = file.read(length)
        else:
            data += file.read()
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    return doc if isinstance(doc, dict) else None


def node_matrix(node: dict) -> np.ndarray:
    """A node's local 4x4 transform (column vectors)."""
    if "matrix" in node:
        return np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T  # glTF stores column-major
    t = np.asarray(node.get("translation", (0.0, 0.0, 0.0)), dtype=np.float64)
    x, y, z, w = (float(v) for v in node.get("rotation", (0.0, 0.0, 0.0, 1.0)))
    s = np.asarray(node.get("scale", (1.0, 1.0, 1.0)), dtype=np.float64)
    rotation = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    m = np.eye(4)
    m[:3, :3] = rotation * s[None, :]
    m[:3, 3] = t
    return m


def world_nodes(doc: dict) -> list[tuple[int, np.ndarray]]:
    """(node index, world matrix) of every node of the default scene, depth first in file order."""
    nodes = doc.get("nodes", [])
    scenes = doc.get("scenes", [])
    if scenes:
        roots = scenes[doc.get("scene", 0)].get("nodes", [])
    else:
        children = {c for n in nodes for c in n.get("children", [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    out: list[tuple[int, np.ndarray]] = []
    stack = [(i, np.eye(4)) for i in reversed(roots)]
    seen: set[int] = set()
    while stack:
        index, parent = stack.pop()
        if index in seen:  # a cycle or a shared child: glTF forbids both; do not loop
            continue
        seen.add(index)
        world = parent @ node_matrix(nodes[index])
        out.append((index, world))
        stack.extend((c, world) for c in reversed(nodes[index].get("children", [])))
    return out


def cameras_and_sun(path: Path, bounds, where_fail, max_depth_ratio: float) -> tuple[dict, dict | None]:
    """({name: camera fields}, sun fields or None) of the glTF file ``path`` for a scene of ``bounds``.

    The fields are the keyword arguments of :class:`fogcore.scene.Camera` (eye, target, up, fov_y in
    degrees, near, far; near at least far / ``max_depth_ratio``) and :class:`fogcore.scene.Sun`
    (direction towards the sun, color), which the scene loader builds: this module knows the glTF,
    not the scene's classes. ``where_fail(where, what, fix)`` raises the scene loader's one-line
    error for bad camera or light data (``where`` a JSON Pointer into the glTF).
    """
    doc = read_document(path)
    if doc is None:
        return {}, None
    nodes = doc.get("nodes", [])
    cameras: dict[str, dict] = {}
    sun = None
    lights = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    b = np.asarray(bounds, dtype=np.float64)
    specs = doc.get("cameras", [])
    for index, world in world_nodes(doc):
        node = nodes[index]
        axes = world[:3, :3]
        if "camera" in node:
            ref = node["camera"]
            if isinstance(ref, bool) or not isinstance(ref, int) or not 0 <= ref < len(specs):
                where_fail(f"/nodes/{index}/camera", f"{ref!r} is not one of the file's {len(specs)} cameras",
                           "export the camera again")
            spec = specs[ref]
            if spec.get("type") != "perspective":
                continue
            where = f"/cameras/{ref}/perspective"
            _check_axes(axes, index, "camera", where_fail)
            p = spec.get("perspective", {})
            yfov, znear = p.get("yfov"), p.get("znear")
            if not isinstance(yfov, (int, float)) or not 0 < yfov < math.pi:
                where_fail(f"{where}/yfov", f"{yfov!r} is not a field of view in (0, pi) radians",
                           "export the camera again")
            if not isinstance(znear, (int, float)) or not znear > 0:
                where_fail(f"{where}/znear", f"{znear!r} is not a distance > 0", "export the camera again")
            eye = world[:3, 3].copy()
            forward = -axes[:, 2] / np.linalg.norm(axes[:, 2])
            up = axes[:, 1] / np.linalg.norm(axes[:, 1])
            farthest = float(np.max(np.linalg.norm(_corners(b) - eye, axis=1)))
            far = float(p["zfar"]) if isinstance(p.get("zfar"), (int, float)) else farthest * 1.1
            near = max(float(znear), far / max_depth_ratio)
            if not far > near:
                where_fail(f"{where}/zfar", f"zfar {far} is not beyond znear {znear}", "export the camera again")
            reach = max(float(np.linalg.norm(b.mean(axis=0) - eye)), near * 10.0)
            name = _unique(node.get("name") or spec.get("name") or f"camera {len(cameras) + 1}", cameras)
            cameras[name] = dict(eye=eye, target=eye + forward * reach, up=up, fov_y=math.degrees(yfov),
                                 near=near, far=far)
        light_ref = node.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
        if sun is None and isinstance(light_ref, int) and 0 <= light_ref < len(lights):
            light = lights[light_ref]
            if light.get("type") == "directional":
                _check_axes(axes, index, "light", where_fail)
                color = light.get("color", [1.0, 1.0, 1.0])
                if not (isinstance(color, list) and len(color) == 3 and all(
                        isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) and c >= 0
                        for c in color)):
                    where_fail(f"/extensions/KHR_lights_punctual/lights/{light_ref}/color",
                               f"{color!r} is not a linear RGB colour (3 numbers >= 0)", "export the light again")
                towards = axes[:, 2] / np.linalg.norm(axes[:, 2])
                sun = dict(direction=towards, color=np.asarray(color, dtype=float))
    return cameras, sun


def _check_axes(axes: np.ndarray, index: int, what: str, where_fail) -> None:
    """``where_fail`` unless the node's world axes (3x3, its columns) give a direction: a zero scale
    on it or a parent leaves a camera or light pointing nowhere."""
    lengths = np.linalg.norm(axes, axis=0)
    if not np.all(np.isfinite(lengths)) or not np.all(lengths[1:] > 0):
        where_fail(f"/nodes/{index}", f"the {what}'s node (or a parent) scales it to nothing",
                   "give its nodes a non-zero scale")


def _corners(b: np.ndarray) -> np.ndarray:
    return np.array([[b[i, 0], b[j, 1], b[k, 2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])


def _unique(name: str, taken: dict) -> str:
    if name not in taken:
        return name
    n = 2
    while f"{name} {n}" in taken:
        n += 1
    return f"{name} {n}"
