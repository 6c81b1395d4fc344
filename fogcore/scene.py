"""Scenes the fog is rendered over: triangle meshes, cameras, a sun, landmarks.

No Qt and no GL here: :func:`load_scene` turns a file into plain numpy arrays
that a renderer uploads as they are.

Conventions
-----------
* World coordinates, **y up**, x and z horizontal, lengths in scene units
  ("metres"), as in glTF and the fog design format.
* Matrices are 4x4 ``float64`` numpy arrays in the OpenGL convention:
  right-handed, column vectors (``clip = P @ V @ [x, y, z, 1]``), the camera
  looks down its -z axis, NDC depth in [-1, 1]. numpy is row-major, so a
  renderer uploads ``M.T`` (or passes ``transpose=True``) to get GLSL's
  column-major ``mat4``; moderngl: ``prog["m"].write(M.T.astype("f4").tobytes())``.
* Colours are **linear** RGB(A) in [0, 1]. glTF's ``baseColorFactor`` and
  ``COLOR_0`` are linear by specification and taken as they are; colours from
  formats without a colour space (PLY/OBJ/OFF vertex colours, MTL ``Kd``) are
  taken as sRGB-encoded, as 8-bit colours almost always are, and decoded.
  A renderer shades in linear and encodes to sRGB on output.
* Textures are kept as ``(H, W, 4) uint8`` **sRGB-encoded** images (decode
  them in the sampler, e.g. ``GL_SRGB8_ALPHA8``), stored **bottom row first**
  so that ``uv`` (origin lower-left, v up) samples them directly once uploaded
  as they are: texel row ``floor(v * H)``, column ``floor(u * W)``.
* Normals are the file's where it gives them. Without: a glTF primitive is shaded flat (its
  specification, 3.7.2.1); an OBJ, PLY or OFF is smooth across edges under :data:`CREASE_ANGLE`
  (30 degrees) and hard across sharper ones (Blender's *Smooth by Angle*); an STL's triangles
  share no vertices, so it is flat.
* A mesh's albedo is ``colors * texture(uv)`` where it has a texture and
  ``colors`` alone otherwise; ``colors`` already includes the material's base
  colour factor (kept apart in ``base_color`` for information). glTF multiplies
  its texture by ``baseColorFactor``; for other formats a diffuse map replaces
  the material colour (MTL ``map_Kd`` over ``Kd``), so the factor is white.

Scene JSON (schema)
-------------------
A scene file ties a mesh to how it is looked at and lit. Paths are relative
to the JSON file; every field but ``mesh`` is optional::

    {
      "mesh": "countryside.glb",             # any mesh file trimesh reads
      "cameras": {                           # name -> camera; default: one framing the bounds
        "default": {"eye": [x, y, z], "target": [x, y, z], "up": [0, 1, 0],
                    "fov_y": 50.0,           # vertical field of view, degrees, in (0, 180)
                    "near": 0.5, "far": 2000.0}   # 0 < near < far, far / near <= 1e6
      },
      "default_camera": "default",           # a key of "cameras" (default: the first)
      "sun": {"direction": [x, y, z],        # towards the sun, normalised on load
              "color": [1.0, 0.97, 0.9],     # linear RGB
              "intensity": 1.0},
      "ambient": 0.55,                       # ambient term (the paper's "high ambient"), >= 0
      "sky_color": [r, g, b],                # linear RGB, the background
      "landmarks": {"trees": [[x, y, z], ...], "house": [x, y, z], "bridge": [x, y, z]},
      "up": "y"                              # the mesh file's up axis, "y" or "z" (default "y")
    }

``up`` names the axis the *mesh file* calls up. ``"z"`` is for files whose ground is the xy
plane (CAD tools, most STL and PLY exporters, Blender's own axes): the mesh, and the cameras and sun
a glTF file carries, are turned to y up at load by :data:`Z_UP_TO_Y_UP` (x stays, z becomes y,
y becomes -z, as Blender's glTF exporter does), a rotation, so shapes and windings stay. Everything
else in the scene JSON (cameras, sun, landmarks), and every fog design, is in the y-up world the
scene is turned into. ``load_scene(path, up="z")`` (``--up z`` on the command line) says the same
for a bare mesh file and overrides a scene JSON's ``up``.

``landmarks`` maps a name to a point ``[x, y, z]`` or a list of points; they
are where designs are placed (figure 8's point potentials on the trees). The
bundled scenes give ``trees`` (trunk bases on the ground), ``tree_canopies``
(canopy centres), ``house`` (centre of the footprint, ground level),
``bridge`` (centre of the deck), ``bridge_ends`` and ``stream`` (points on
the water surface along the stream).

A bare mesh file (glTF/glb, OBJ, PLY, STL, OFF, anything trimesh loads) gives
a scene with one camera, ``"default"``, framing its bounds from a 3/4
elevated view, and the default sun, ambient and sky. A glTF file's own
perspective cameras and its first ``KHR_lights_punctual`` directional light
are read instead where it has them (:mod:`fogcore.gltf_views`: named as in the
file, the first camera the default). In a scene JSON, ``cameras`` and ``sun``
override the glTF's (given ``cameras`` replace all of the file's).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import json_strict
from .errors import UsageError, cannot_read

__all__ = [
    "Camera",
    "Scene",
    "SceneError",
    "SceneMesh",
    "Sun",
    "load_scene",
    "mesh_files",
    "points_box",
    "far_centre",
    "DEFAULT_AMBIENT",
    "DEFAULT_SKY_COLOR",
    "DEFAULT_GREY",
]

DEFAULT_AMBIENT = 0.55
DEFAULT_SKY_COLOR = (0.40, 0.58, 0.81)  # linear (sRGB about 0.68, 0.79, 0.91)
DEFAULT_GREY = (0.5, 0.5, 0.5, 1.0)  # linear base colour of a mesh without colours
DEFAULT_SUN_DIRECTION = (0.55, 0.62, 0.42)  # towards the sun, normalised on use
GLTF_SUFFIXES = (".glb", ".gltf")
UP_AXES = ("y", "z")
"""The values of a scene's ``up`` (the mesh file's up axis)."""
Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 1.0, 0.0],
                         [0.0, -1.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 1.0]])
"""Turns a z-up file's points to y up: (x, y, z) -> (x, z, -y), a rotation of -90 degrees about x
(4x4, column vectors)."""
MAX_DEPTH_RATIO = 1e6
"""The largest far / near a scene camera may have: beyond it a 24-bit depth buffer has no steps left
(at 1e21 the projection's depth terms round to those of an infinite far plane and nothing is drawn)."""


class SceneError(ValueError):
    """A scene or mesh file that cannot be loaded; the message is one line
    naming the file, what is wrong and how to fix it."""


# --------------------------------------------------------------------------
# camera and sun
# --------------------------------------------------------------------------
def _vec3(v, dtype=np.float64) -> np.ndarray:
    a = np.asarray(v, dtype=dtype).reshape(3)
    return a


@dataclass
class Camera:
    """A perspective camera.

    ``eye``, ``target`` and ``up`` are world points/directions (float64, 3);
    ``fov_y`` is the vertical field of view in degrees, ``near`` and ``far``
    the clip distances in scene units.
    """

    eye: np.ndarray
    target: np.ndarray
    up: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    fov_y: float = 50.0
    near: float = 0.5
    far: float = 2000.0

    def __post_init__(self):
        self.eye = _vec3(self.eye)
        self.target = _vec3(self.target)
        self.up = _vec3(self.up)
        self.fov_y = float(self.fov_y)
        self.near = float(self.near)
        self.far = float(self.far)

    # -- basis -------------------------------------------------------------
    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(right, true_up, forward) unit vectors in world space.

        If ``up`` is parallel to the view direction another up is chosen
        (world z, then x), so the matrices stay finite.
        """
        f = self.target - self.eye
        n = np.linalg.norm(f)
        f = f / n if n > 0 else np.array([0.0, 0.0, -1.0])
        for up in (self.up, np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0])):
            r = np.cross(f, up)
            rn = np.linalg.norm(r)
            if rn > 1e-9 * max(np.linalg.norm(up), 1e-300):
                r = r / rn
                break
        u = np.cross(r, f)
        return r, u, f

    def view_matrix(self) -> np.ndarray:
        """World -> camera (eye at the origin, looking down -z, y up), 4x4 float64."""
        r, u, f = self.basis()
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = r, u, -f
        m[:3, 3] = -m[:3, :3] @ self.eye
        return m

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Camera -> clip (gluPerspective), 4x4 float64; ``aspect`` = width / height."""
        t = 1.0 / math.tan(math.radians(self.fov_y) / 2.0)
        n, f = self.near, self.far
        m = np.zeros((4, 4))
        m[0, 0] = t / float(aspect)
        m[1, 1] = t
        m[2, 2] = (f + n) / (n - f)
        m[2, 3] = 2.0 * f * n / (n - f)
        m[3, 2] = -1.0
        return m

    def view_projection(self, aspect: float) -> np.ndarray:
        """``projection_matrix(aspect) @ view_matrix()``."""
        return self.projection_matrix(aspect) @ self.view_matrix()

    @property
    def forward(self) -> np.ndarray:
        return self.basis()[2]

    # -- construction ------------------------------------------------------
    @classmethod
    def frame_bounds(
        cls,
        bounds,
        fov_y: float = 50.0,
        aspect: float = 1.0,
        direction=(0.6124, 0.5, 0.6124),
        up=(0.0, 1.0, 0.0),
    ) -> "Camera":
        """A camera that sees the whole box ``bounds`` ((2, 3): min, max).

        It looks at the box centre from ``direction`` (from the centre towards
        the eye; the default is a 3/4 view, 45 degrees round and 30 degrees up)
        far enough that the bounding sphere fits inside the narrower of the
        vertical and horizontal fields of view at ``aspect`` (so the default
        aspect 1 frames it for any landscape viewport). ``near`` and ``far``
        follow from the bounds: far just past the sphere, near small enough to
        fly in (radius / 500, a depth range of about 1:2000).
        """
        b = np.asarray(bounds, dtype=np.float64).reshape(2, 3)
        centre = b.mean(axis=0)
        radius = 0.5 * float(np.linalg.norm(b[1] - b[0]))
        if not np.isfinite(radius) or radius <= 0:
            radius = 1.0
        d = _vec3(direction)
        d = d / np.linalg.norm(d)
        half_v = math.radians(fov_y) / 2
        half_h = math.atan(math.tan(half_v) * float(aspect))
        half = min(half_v, half_h)
        dist = radius / math.sin(half) * 1.02
        eye = centre + d * dist
        far = (dist + radius) * 1.1
        near = max(radius / 500.0, far * 1e-6)
        return cls(eye=eye, target=centre, up=_vec3(up), fov_y=fov_y, near=near, far=far)

    def to_dict(self) -> dict:
        return {"eye": self.eye.tolist(), "target": self.target.tolist(), "up": self.up.tolist(),
                "fov_y": self.fov_y, "near": self.near, "far": self.far}


@dataclass
class Sun:
    """A directional light: ``direction`` points towards the sun (unit, world)."""

    direction: np.ndarray = field(default_factory=lambda: _unit(DEFAULT_SUN_DIRECTION))
    color: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.97, 0.9]))
    intensity: float = 1.0

    def __post_init__(self):
        self.direction = _unit(self.direction)
        self.color = _vec3(self.color)
        self.intensity = float(self.intensity)


def _unit(v) -> np.ndarray:
    a = _vec3(v)
    n = np.linalg.norm(a)
    return a / n if n > 0 else np.array([0.0, 1.0, 0.0])


# --------------------------------------------------------------------------
# meshes and scene
# --------------------------------------------------------------------------
@dataclass
class SceneMesh:
    """One drawable: world-space triangles with per-vertex attributes.

    positions (N, 3) float64 world (a renderer uploads them relative to a nearby origin: in float32
    a model at 5e6, georeferenced, moves in steps of 0.5); normals (N, 3) float32 unit;
    indices (M, 3) uint32 counter-clockwise seen from outside;
    colors (N, 4) float32 linear RGBA (base colour factor included);
    base_color (4,) float32 linear; uv (N, 2) float32 or None (origin
    lower-left); texture (H, W, 4) uint8 sRGB, bottom row first, or None.
    """

    name: str
    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray
    colors: np.ndarray
    base_color: np.ndarray = field(default_factory=lambda: np.array(DEFAULT_GREY, np.float32))
    uv: np.ndarray | None = None
    texture: np.ndarray | None = None

    @property
    def triangle_count(self) -> int:
        return int(len(self.indices))

    @property
    def vertex_count(self) -> int:
        return int(len(self.positions))

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float64: the box of :attr:`positions` (:func:`points_box`)."""
        return points_box(self.positions)


def points_box(points) -> np.ndarray:
    """The box (2, 3) float64, min then max, of the points (N >= 1, 3), taken column by column: numpy's
    ``min(axis=0)`` of an (N, 3) array walks it three numbers at a time, 8 times slower (0.2 s for the
    6 million vertices of a 2-million-triangle glTF)."""
    p = np.asarray(points)
    return np.array([[p[:, k].min() for k in range(3)], [p[:, k].max() for k in range(3)]], np.float64)


def far_centre(box) -> np.ndarray:
    """The centre of ``box`` ((2, 3) float64, min then max, scene units) when it lies farther from the world
    origin than the box's half-diagonal (a scene placed at 1e5, or georeferenced at 5e6), else the world
    origin (0, 0, 0): a point that positions relative to it stay small about, for a renderer that works in
    float32. Rebasing a scene that surrounds the origin gains nothing and only changes the float32 rounding."""
    lo, hi = np.asarray(box, np.float64)
    centre = 0.5 * (lo + hi)
    radius = 0.5 * float(np.linalg.norm(hi - lo))
    return centre if np.all(np.isfinite(centre)) and np.linalg.norm(centre) > radius else np.zeros(3)


@dataclass
class Scene:
    """What :func:`load_scene` returns.

    bounds (2, 3) float64 world box of all meshes; landmarks name -> (3,) or
    (K, 3) float64; source: the file loaded (the JSON for a scene file);
    mesh_source: the mesh file; up: the mesh file's up axis ("y" or "z"; the meshes
    here are turned to y up already, a writer that copies ``mesh_source`` turns it too);
    notes: one line each (the file, what it lacks, the fix) for a file the mesh names that is not
    there (a glTF's image, an OBJ's material library or its texture): the scene loads without it,
    and a command line or the editor shows the lines so the grey is not a mystery;
    up_hint: :func:`up_hint`'s line for a mesh read y up that nothing said the up axis of (None
    where ``up`` was given, or the format is not one CAD tools write z up); the command line and
    the editor each add their own fix (``--up z``, the dialog's Up axis).
    """

    meshes: list[SceneMesh]
    cameras: dict[str, Camera]
    default_camera: str
    sun: Sun
    ambient: float
    sky_color: np.ndarray
    bounds: np.ndarray
    landmarks: dict[str, np.ndarray]
    source: Path
    mesh_source: Path | None = None
    up: str = "y"
    notes: tuple[str, ...] = ()
    up_hint: str | None = None

    @property
    def triangle_count(self) -> int:
        return sum(m.triangle_count for m in self.meshes)

    @property
    def vertex_count(self) -> int:
        return sum(m.vertex_count for m in self.meshes)

    @property
    def center(self) -> np.ndarray:
        return self.bounds.mean(axis=0)

    @property
    def radius(self) -> float:
        return 0.5 * float(np.linalg.norm(self.bounds[1] - self.bounds[0]))

    def camera(self, name: "str | Camera | None" = None) -> Camera:
        """The named camera (the default one if ``name`` is None); a :class:`Camera` given instead of a
        name is returned as it is (the editor exports the view it shows, which may be no scene camera)."""
        if isinstance(name, Camera):
            return name
        key = self.default_camera if name is None else name
        try:
            return self.cameras[key]
        except KeyError:
            raise SceneError(f"{self.source}: no camera {key!r}; choose one of "
                             f"{', '.join(sorted(self.cameras))}") from None

    def camera_flag(self, name: str | None, flag: str = "--camera") -> Camera:
        """:meth:`camera` for a command-line flag: a name the scene does not have is a bad flag value
        (:class:`~fogcore.errors.UsageError`, exit 2), its one line listing the scene's cameras."""
        if name is not None and name not in self.cameras:
            raise UsageError(f"{flag} {name!r}: the scene {self.source} has no such camera; choose one of "
                             f"{', '.join(sorted(self.cameras))}")
        return self.camera(name)


# --------------------------------------------------------------------------
# loading
# --------------------------------------------------------------------------
def load_scene(path, up: str | None = None) -> Scene:
    """Load a scene JSON file or a bare mesh file into a :class:`Scene`.

    ``up`` is the mesh file's up axis, one of :data:`UP_AXES` (None: the scene JSON's
    ``up``, else ``"y"``); a z-up mesh is turned to y up (see the module docstring).

    Raises :class:`SceneError` (one line: the file, what is wrong, the fix)
    for a missing or unreadable file, a mesh without triangles, or a scene
    JSON that does not follow the schema in this module's docstring.
    """
    if up is not None and up not in UP_AXES:
        raise ValueError(f"up {up!r}: give one of {', '.join(UP_AXES)}")
    path = Path(path)
    if not path.exists():
        raise SceneError(f"{path}: no such file; give the path of a scene JSON or a mesh file")
    if path.is_dir():
        raise SceneError(f"{path}: is a folder, not a file; give a scene JSON or a mesh file inside it")
    if path.suffix.lower() == ".json":
        try:
            doc = json_strict.parse(path.read_bytes(), str(path), "scene")
        except OSError as e:
            raise SceneError(cannot_read(path, e)) from None
        except json_strict.Unreadable as e:
            raise SceneError(str(e)) from None
        if isinstance(doc, dict) and "asset" in doc and "mesh" not in doc:
            return _scene_from_mesh(path, up)  # a glTF saved with a .json name
        if isinstance(doc, dict) and doc.get("format") == "fogdesign":
            raise SceneError(f"{path}: is a fog design, not a scene; give it as the design and a scene JSON "
                             "or a mesh file as the scene")
        return _scene_from_json(path, doc, up)
    return _scene_from_mesh(path, up)


UP_UNSAID_SUFFIXES = (".stl", ".ply")
"""The mesh formats that say nothing of their up axis and that CAD tools and most exporters write z up
(the ground the xy plane). glTF is y up by its specification; OBJ says nothing either, but Blender,
Maya and 3ds Max write it y up by default; OFF is rare enough that a hint there would mostly be noise."""


def up_hint(mesh_path: Path, up: str | None) -> str | None:
    """The line that says the mesh file ``mesh_path`` was read y up where nothing chose its up axis
    (``up`` None: no ``--up``, no scene JSON ``"up"``, the editor's dialog on "the file's own") and its
    format is one CAD tools write z up (:data:`UP_UNSAID_SUFFIXES`); None otherwise.

    It does not look at the mesh: a z-up tower read y up is long in z, as an upright street or bridge
    is, and a low z-up site read y up is tall in y, as an upright tower is, so no extent test tells a
    model on its side from an upright one; the line says "if", and any ``up`` given silences it."""
    if up is not None or mesh_path.suffix.lower() not in UP_UNSAID_SUFFIXES:
        return None
    return f"{mesh_path}: read y up; STL and PLY files from CAD tools are often z up"


def _file_views(path: Path, bounds, up: str) -> tuple[dict[str, Camera], Sun | None]:
    """The cameras and sun a glTF mesh file carries (none for other formats), turned to y up
    where the file is z up (``bounds`` are the turned mesh's)."""
    if path.suffix.lower() not in (*GLTF_SUFFIXES, ".json"):
        return {}, None
    from .gltf_views import cameras_and_sun

    def fail(where, what, fix):
        raise SceneError(f"{path}: {where}: {what}; {fix}")

    turn = _up_transform(up)[:3, :3]
    file_bounds = _bounds_turned(bounds, turn.T)                 # the glTF's own frame: turned back
    cameras, sun = cameras_and_sun(path, file_bounds, fail, MAX_DEPTH_RATIO)
    for fields in cameras.values():
        for key in ("eye", "target", "up"):
            fields[key] = turn @ np.asarray(fields[key], np.float64)
    if sun:
        sun["direction"] = turn @ np.asarray(sun["direction"], np.float64)
    return {name: Camera(**fields) for name, fields in cameras.items()}, (Sun(**sun) if sun else None)


def _up_transform(up: str) -> np.ndarray:
    """The 4x4 that turns a mesh file whose up axis is ``up`` to y up."""
    return Z_UP_TO_Y_UP if up == "z" else np.eye(4)


def _bounds_turned(bounds, rotation: np.ndarray) -> np.ndarray:
    """The box (2, 3) round ``bounds`` turned by the axis permutation ``rotation`` (3x3)."""
    corners = np.asarray(bounds, np.float64) @ np.asarray(rotation).T
    return np.array([corners.min(axis=0), corners.max(axis=0)])


def _scene_from_mesh(path: Path, given_up: str | None) -> Scene:
    up = given_up or "y"
    meshes = _load_meshes(path, up)
    bounds = _bounds(meshes)
    cameras, sun = _file_views(path, bounds, up)
    cameras = cameras or {"default": Camera.frame_bounds(bounds)}
    return Scene(meshes=meshes, cameras=cameras, default_camera=next(iter(cameras)), sun=sun or Sun(),
                 ambient=DEFAULT_AMBIENT, sky_color=np.array(DEFAULT_SKY_COLOR), bounds=bounds,
                 landmarks={}, source=path, mesh_source=path, up=up, notes=_missing_files(path),
                 up_hint=up_hint(path, given_up))


class _Checker:
    """Small schema checker producing one-line errors with a JSON path."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, what: str, fix: str):
        raise SceneError(f"{self.path}: {where or '/'}: {what}; {fix}")

    def obj(self, v, where):
        if not isinstance(v, dict):
            self.fail(where, f"expected an object, got {_short(v)}", "write it as {...}")
        return v

    def number(self, v, where, lo=None, hi=None, lo_open=False, hi_open=False):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(where, f"expected a number, got {_short(v)}", "write a finite number")
        bad = ((lo is not None and (v < lo or (lo_open and v == lo)))
               or (hi is not None and (v > hi or (hi_open and v == hi))))
        if bad:
            rng = f"{'(' if lo_open else '['}{'-inf' if lo is None else lo}, " \
                  f"{'inf' if hi is None else hi}{')' if hi_open else ']'}"
            self.fail(where, f"{v} is out of range {rng}", f"give a value in {rng}")
        return float(v)

    def vec3(self, v, where, nonzero=False):
        if (not isinstance(v, list) or len(v) != 3
                or not all(isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c)
                           for c in v)):
            self.fail(where, f"expected 3 numbers, got {_short(v)}", "write [x, y, z]")
        a = np.array(v, dtype=np.float64)
        if nonzero and not np.any(a):
            self.fail(where, "is a zero vector", "give a non-zero direction")
        return a

    def color(self, v, where):
        a = self.vec3(v, where)
        if np.any(a < 0):
            self.fail(where, f"colour {_short(v)} has a negative component", "use values >= 0")
        return a

    def known(self, d, allowed, where):
        for k in d:
            if k not in allowed:
                self.fail(f"{where}/{k}", "unknown field", f"use only {', '.join(allowed)}")


def _short(v, n=40) -> str:
    s = json.dumps(v) if not isinstance(v, str) else repr(v)
    return s if len(s) <= n else s[: n - 3] + "..."


SCENE_FIELDS = ("mesh", "cameras", "default_camera", "sun", "ambient", "sky_color", "landmarks", "up", "name",
                "description")
CAMERA_FIELDS = ("eye", "target", "up", "fov_y", "near", "far")
SUN_FIELDS = ("direction", "color", "intensity")


def _scene_from_json(path: Path, doc, up: str | None) -> Scene:
    ck = _Checker(path)
    ck.obj(doc, "")
    ck.known(doc, SCENE_FIELDS, "")
    if doc.get("up", "y") not in UP_AXES:
        ck.fail("/up", f"expected \"y\" or \"z\", got {_short(doc['up'])}",
                'write "z" for a mesh whose ground is its xy plane (CAD, STL and PLY exporters), else "y"')
    said_up = up or doc.get("up")        # None: nothing chose the axis (for up_hint)
    mesh_up = said_up or "y"
    if "mesh" not in doc:
        ck.fail("/mesh", "missing", 'name the mesh file, e.g. "mesh": "countryside.glb"')
    if not isinstance(doc["mesh"], str) or not doc["mesh"]:
        ck.fail("/mesh", f"expected a file name, got {_short(doc['mesh'])}", "give a path relative to this file")
    mesh_path = (path.parent / doc["mesh"])
    cams_doc = doc.get("cameras", {})
    ck.obj(cams_doc, "/cameras")
    cameras: dict[str, Camera] = {}
    for name, c in cams_doc.items():
        w = f"/cameras/{name}"
        ck.obj(c, w)
        ck.known(c, CAMERA_FIELDS, w)
        for req in ("eye", "target"):
            if req not in c:
                ck.fail(f"{w}/{req}", "missing", "give a point [x, y, z]")
        eye = ck.vec3(c["eye"], f"{w}/eye")
        target = ck.vec3(c["target"], f"{w}/target")
        if np.allclose(eye, target):
            ck.fail(f"{w}/target", "equals the eye", "put the target somewhere the camera looks at")
        up = ck.vec3(c.get("up", [0, 1, 0]), f"{w}/up", nonzero=True)
        fov = ck.number(c.get("fov_y", 50.0), f"{w}/fov_y", 0, 180, lo_open=True, hi_open=True)
        near = ck.number(c.get("near", 0.5), f"{w}/near", 0, None, lo_open=True)
        far = ck.number(c.get("far", 2000.0), f"{w}/far", 0, None, lo_open=True)
        if far <= near:
            ck.fail(f"{w}/far", f"far {far} is not beyond near {near}", "make far > near")
        if far / near > MAX_DEPTH_RATIO:
            ck.fail(f"{w}/far", f"far / near = {far / near:.3g} is more than the depth buffer resolves "
                    f"({MAX_DEPTH_RATIO:.0e})", "raise near or lower far")
        cameras[str(name)] = Camera(eye=eye, target=target, up=up, fov_y=fov, near=near, far=far)
    default_camera = doc.get("default_camera")
    if default_camera is not None:
        if not isinstance(default_camera, str):
            ck.fail("/default_camera", f"expected a camera name, got {_short(default_camera)}",
                    "give a key of /cameras")
        if cameras and default_camera not in cameras:
            ck.fail("/default_camera", f"no camera {default_camera!r}",
                    f"choose one of {', '.join(cameras)}")
    sun = Sun()
    if "sun" in doc:
        s = ck.obj(doc["sun"], "/sun")
        ck.known(s, SUN_FIELDS, "/sun")
        sun = Sun(direction=ck.vec3(s.get("direction", list(DEFAULT_SUN_DIRECTION)), "/sun/direction",
                                    nonzero=True),
                  color=ck.color(s.get("color", [1.0, 0.97, 0.9]), "/sun/color"),
                  intensity=ck.number(s.get("intensity", 1.0), "/sun/intensity", 0))
    ambient = ck.number(doc.get("ambient", DEFAULT_AMBIENT), "/ambient", 0)
    sky = ck.color(doc.get("sky_color", list(DEFAULT_SKY_COLOR)), "/sky_color")
    landmarks: dict[str, np.ndarray] = {}
    lm = ck.obj(doc.get("landmarks", {}), "/landmarks")
    for k, v in lm.items():
        w = f"/landmarks/{k}"
        if isinstance(v, list) and v and all(isinstance(p, list) for p in v):
            landmarks[str(k)] = np.array([ck.vec3(p, f"{w}/{i}") for i, p in enumerate(v)])
        elif isinstance(v, list) and not v:
            landmarks[str(k)] = np.zeros((0, 3))
        else:
            landmarks[str(k)] = ck.vec3(v, w)
    # the mesh last: JSON mistakes are reported before a slow load
    if not mesh_path.exists():
        ck.fail("/mesh", f"{doc['mesh']!r} not found (looked for {mesh_path})",
                "give a mesh path relative to this file")
    if mesh_path.is_dir():
        ck.fail("/mesh", f"{doc['mesh']!r} is a folder ({mesh_path})", "name a mesh file in it")
    if mesh_path.suffix.lower() == ".json" and not _is_gltf_json(mesh_path):
        ck.fail("/mesh", f"{doc['mesh']!r} is JSON but not a glTF (it has no \"asset\")",
                f"name the mesh file itself ({MESH_SUFFIXES})")
    meshes = _load_meshes(mesh_path, mesh_up)
    bounds = _bounds(meshes)
    file_cameras, file_sun = _file_views(mesh_path, bounds, mesh_up)
    if "sun" not in doc and file_sun is not None:
        sun = file_sun
    if not cameras:
        cameras = file_cameras or {"default": Camera.frame_bounds(bounds)}
        if default_camera is not None and default_camera not in cameras:
            ck.fail("/default_camera", f"no camera {default_camera!r} in the mesh file",
                    f"choose one of {', '.join(cameras)}")
    if default_camera is None:
        default_camera = next(iter(cameras))
    return Scene(meshes=meshes, cameras=cameras, default_camera=default_camera, sun=sun, ambient=ambient,
                 sky_color=sky, bounds=bounds, landmarks=landmarks, source=path, mesh_source=mesh_path,
                 up=mesh_up, notes=_missing_files(mesh_path), up_hint=up_hint(mesh_path, said_up))


def trimesh_type(path) -> str | None:
    """The ``file_type`` to give ``trimesh.load`` for the mesh file ``path``: ``"gltf"`` for a glTF
    saved with a .json name (the scene loader sends only those on; trimesh goes by the extension and
    knows .gltf alone), else None (trimesh's own choice)."""
    return "gltf" if Path(path).suffix.lower() == ".json" else None


OBJ_HEAD_BYTES = 1 << 16
"""How much of an OBJ is searched for its ``mtllib`` lines (exporters write them first)."""


def _found_file(folder: Path, name: str, uri: bool = False) -> Path:
    """The file a mesh file in ``folder`` names ``name`` (relative to it), as :func:`_file_resolver` finds it:
    trimesh's candidates, the name, without a leading ``/`` and its last part alone (a glTF's
    ``textures/a.png`` that sits beside it), then for a glTF's ``uri`` the same with its percent-escapes
    decoded (``my%20tex.png``: ``my tex.png``); the first that exists, else the name (decoded) where it
    was looked for."""
    import os
    from urllib.parse import unquote

    names = [name, unquote(name)] if uri else [name]
    for candidate in (c for n in names for c in (n.strip(), n.strip().lstrip("/"), os.path.split(n)[-1])):
        if candidate and (folder / candidate).exists():
            return folder / candidate
    return folder / names[-1]


def _named_files(path: Path):
    """The other files the mesh file ``path`` names, as trimesh reads them with it, without loading the
    mesh: (kind, name as written, where it is looked for), named whether it is there or not. A glTF's
    (its JSON, a .glb's JSON chunk alone) ``buffers`` and ``images`` by a ``uri`` that is not a data:
    URI (kinds "buffer", "texture"; percent-escapes decoded, relative to it); an OBJ's first ``mtllib``
    (found in its first :data:`OBJ_HEAD_BYTES`; kind "material file", the rest of its line) and, once
    that is yielded and is a file, its ``map_Kd`` textures (kind "texture", relative to the OBJ's folder, not the
    .mtl's: trimesh reads them through the OBJ's resolver). A generator:
    OSError (``path`` or the material file unreadable) comes where it is read."""
    suffix = path.suffix.lower()
    if suffix in (*GLTF_SUFFIXES, ".json"):
        from .gltf_views import read_document

        doc = read_document(path) or {}
        for kind, key in (("buffer", "buffers"), ("texture", "images")):
            items = doc.get(key)
            for item in items if isinstance(items, list) else []:
                uri = item.get("uri") if isinstance(item, dict) else None
                if isinstance(uri, str) and not uri.startswith("data:"):
                    yield kind, uri, _found_file(path.parent, uri, uri=True)
    elif suffix == ".obj":
        with path.open("rb") as file:
            head = file.read(OBJ_HEAD_BYTES).decode("utf-8", "replace")
        first = [line[6:].strip() for line in head.splitlines() if line.startswith("mtllib")][:1]
        for name in filter(None, first):
            library = _found_file(path.parent, name)
            yield "material file", name, library
            if library.is_file():
                for row in (row.strip() for row in library.read_text("utf-8", "replace").splitlines()):
                    image = row[6:].strip() if row[:6].lower() == "map_kd" else ""
                    if image:
                        yield "texture", image, _found_file(path.parent, image)


def mesh_files(path) -> list[Path]:
    """Every file trimesh reads to load the mesh file ``path``: ``path`` itself, then the files it
    names (a glTF's buffers and images by relative ``uri``, an OBJ's material file and its textures;
    see :func:`_named_files`), a missing one at the place it is looked for. Reads the glTF's JSON or the
    OBJ's first lines and its .mtl, never the geometry (nor a .glb's binary chunk); a file that
    cannot be read names nothing further (no OSError)."""
    path = Path(path)
    files = [path]
    try:
        for _kind, _name, where in _named_files(path):
            files.append(where)
    except OSError:          # the ones named before it stay
        pass
    return files


def _missing_files(path: Path) -> tuple[str, ...]:
    """:attr:`Scene.notes` for the mesh file ``path``: the images a glTF names (by ``uri``, relative to
    it) and the material libraries an OBJ names (``mtllib``) with their ``map_Kd`` textures, that are
    not there (:func:`_named_files`). trimesh loads the mesh without them, in its base colour (grey
    without a material)."""
    suffix = path.suffix.lower()
    drawn = {"texture": "without it" if suffix != ".obj" else "in its material colour", "material file": "grey"}
    fix = ("or export the scene as one .glb (glTF Binary), which holds its images" if suffix != ".obj"
           else "or export the model again with its materials")
    notes = []
    try:
        for kind, name, where in _named_files(path):
            if kind in drawn and not where.exists():
                notes.append(f"{path}: its {kind} {name!r} is missing (looked for {where}); the mesh is drawn "
                             f"{drawn[kind]}: put it there, {fix}")
    except OSError as e:      # the material file, there but unreadable
        notes.append(f"{cannot_read(e.filename or path, e)}; until then {path} is drawn grey")
    return tuple(notes)


def _is_gltf_json(path: Path) -> bool:
    """Whether the .json file ``path`` is a glTF (an object with ``asset``), not a scene or a design."""
    from .gltf_views import read_document

    try:
        doc = read_document(path)
    except OSError as e:
        raise SceneError(cannot_read(path, e)) from None
    return doc is not None and "asset" in doc


def _bounds(meshes: list[SceneMesh]) -> np.ndarray:
    boxes = np.array([m.bounds for m in meshes])
    return np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])


def _srgb_to_linear(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _file_resolver(path: Path, uris: bool):
    """trimesh's resolver of the files the mesh file ``path`` names (a glTF's buffers and images, an OBJ's
    .mtl and textures), from its folder, wherever they are: ``../textures/rock.png`` too, as Blender and the
    engines read them (trimesh 5 keeps to the mesh's folder by default, so such an OBJ texture was dropped
    without a note and such a glTF failed with a line telling the user to pass ``allow_anywhere=True``).
    ``uris`` (a glTF): each name is the URI it is (glTF 2.0, RFC 3986), percent-escapes decoded,
    ``my%20scene.bin`` the file ``my scene.bin`` (Blender writes a name with a space so); the name as
    written first (a file whose name holds a literal ``%``), as :func:`_found_file` finds them. trimesh 5.2
    reads the name as written only: such a glTF did not load ("'my%20scene.bin' is missing")."""
    from urllib.parse import unquote

    from trimesh.resolvers import FilePathResolver

    class Resolver(FilePathResolver):
        def get(self, name: str):
            try:
                return super().get(name)
            except FileNotFoundError:
                if not uris or unquote(name) == name:
                    raise
                return super().get(unquote(name))

    return Resolver(path, allow_anywhere=True)


def _load_meshes(path: Path, up: str = "y") -> list[SceneMesh]:
    """The triangle meshes of ``path`` in world coordinates, turned to y up from the file's ``up``."""
    try:
        import trimesh
    except ImportError as e:  # pragma: no cover - trimesh is a dependency
        raise SceneError(f"{path}: cannot load meshes without trimesh ({e}); pip install trimesh") from None
    if not path.exists():
        raise SceneError(f"{path}: no such file; give the path of a mesh file")
    try:
        with path.open("rb") as file:
            head = file.read(HEAD_BYTES)
    except OSError as e:
        raise SceneError(cannot_read(path, e)) from None
    if not head:
        raise SceneError(f"{path}: is empty (0 bytes); give a mesh file with triangles")
    is_gltf = path.suffix.lower() in (*GLTF_SUFFIXES, ".json")
    if is_gltf:
        _check_compression(path)
    try:
        loaded = trimesh.load(str(path), file_type=trimesh_type(path), force="scene", process=False,
                              resolver=_file_resolver(path, uris=is_gltf))
    except Exception as e:  # trimesh raises many kinds
        raise SceneError(_not_a_mesh(path, e, head)) from None
    meshes: list[SceneMesh] = []
    graph = loaded.graph
    turn = _up_transform(up)
    for node in graph.nodes_geometry:
        transform, geom_name = graph[node]
        geom = loaded.geometry.get(geom_name)
        if not isinstance(geom, trimesh.Trimesh) or len(geom.faces) == 0:
            continue  # paths, point clouds, empty meshes
        with np.errstate(over="ignore", invalid="ignore"):   # checked here, in one line
            mesh = _scene_mesh(str(node), geom, turn @ np.asarray(transform, np.float64), is_gltf)
        _check_finite(path, mesh.name, geom.vertices, mesh.positions)
        meshes.append(mesh)
    if not meshes:
        raise SceneError(_stl_cut_short(path, head) or f"{path}: holds no triangles (points, lines or an "
                         "empty file); give a mesh with faces")
    lo, hi = _bounds(meshes)
    if np.array_equal(lo, hi):
        at = ", ".join(f"{c:g}" for c in lo)
        raise SceneError(f"{path}: all its vertices are at one point ({at}), so it has no size to frame or "
                         "fit fog to; export the mesh again with its geometry (check the export's scale)")
    return meshes


HEAD_BYTES = 84
"""The first bytes of a mesh file that tell what it is: a GLB's 12-byte header (magic ``glTF``,
version, total length; glTF 2.0, section 4.4), a binary STL's 80-byte header and its triangle count
(uint32), an ASCII STL's ``solid``."""
MESH_SUFFIXES = ".glb, .gltf, .obj, .ply, .stl or .off"
"""The mesh formats trimesh reads that a scene is made of, as a message names them."""


def _not_a_mesh(path: Path, error: Exception, head: bytes) -> str:
    """The one line for a file trimesh refuses: what is wrong with it (a GLB cut short or misnamed, a
    file a glTF refers to missing, a format trimesh does not know), judged from its first bytes
    ``head`` and trimesh's ``error``, and the fix."""
    import trimesh

    suffix = path.suffix.lower()
    is_glb = head[:4] == b"glTF"
    if suffix == ".gltf" and is_glb:
        return f"{path}: is a binary glTF, not JSON text; rename it to {path.stem}.glb"
    if isinstance(error, FileNotFoundError) and error.args:
        name = str(error.args[-1])
        return (f"{path}: the file {name!r} it refers to is missing (looked for {path.parent / name}); put "
                f"it beside {path.name}, or export the scene as one .glb (glTF Binary), which holds its data")
    if suffix.lstrip(".") not in trimesh.available_formats():
        kind = f"the extension {suffix!r}" if suffix else "no extension"
        if is_glb:
            return f"{path}: is a binary glTF with {kind}; rename it to {path.stem}.glb"
        if not suffix:
            return f"{path}: has no extension, so its format is unknown; name it for its format ({MESH_SUFFIXES})"
        return (f"{path}: is a {suffix!r} file, a format trimesh does not read; export it as glTF Binary (.glb) "
                "from the tool that made it (Blender: File > Export > glTF 2.0), or give a "
                f"{MESH_SUFFIXES} file")
    if suffix == ".glb" and not is_glb:
        if head.lstrip()[:1] == b"{":
            return f"{path}: is a glTF in JSON text, not binary; rename it to {path.stem}.gltf"
        return (f"{path}: not a binary glTF: a .glb begins with 'glTF', this one with {head[:4]!r}; "
                "export it again as glTF Binary (.glb)")
    if is_glb and len(head) >= 12:
        declared = int.from_bytes(head[8:12], "little")
        size = path.stat().st_size
        if size < declared:
            return (f"{path}: is cut short: its header gives {declared} bytes, the file has {size}; "
                    "copy or download it again whole, or export it again")
    msg = " ".join(str(error).split())[:160] or type(error).__name__
    return (f"{path}: trimesh cannot read it as {suffix.lstrip('.').upper()} ({msg}); export it again "
            f"from the modelling tool, or give a {MESH_SUFFIXES} file")


def _check_compression(path: Path) -> None:
    """A :class:`SceneError` for a glTF whose meshes are compressed in a way trimesh cannot decode here:
    ``EXT_meshopt_compression`` (not at all), ``KHR_draco_mesh_compression`` without the DracoPy package
    (trimesh warns and gives every vertex as (0, 0, 0))."""
    import importlib.util

    from .gltf_views import read_document

    required = (read_document(path) or {}).get("extensionsRequired", [])
    required = required if isinstance(required, list) else []
    again = "export it again without compression (Blender: File > Export > glTF 2.0, Data > Compression off)"
    if "EXT_meshopt_compression" in required:
        raise SceneError(f"{path}: its meshes are compressed (EXT_meshopt_compression), which trimesh cannot "
                         "decode; export it again without it (gltfpack: without -c or -cc)")
    if "KHR_draco_mesh_compression" in required and importlib.util.find_spec("DracoPy") is None:
        raise SceneError(f"{path}: its meshes are Draco-compressed (KHR_draco_mesh_compression), which trimesh "
                         f"decodes with DracoPy, not installed; pip install DracoPy, or {again}")


def _stl_cut_short(path: Path, head: bytes) -> str:
    """The one line for an STL in which trimesh found no triangles because it is not whole: a binary
    one shorter than its triangle count says (84 + 50 bytes a triangle), an ASCII one (``solid``) without
    its closing ``endsolid``; "" for any other file."""
    if path.suffix.lower() != ".stl" or len(head) < HEAD_BYTES:
        return ""
    size = path.stat().st_size
    count = int.from_bytes(head[80:84], "little")
    if count and size < 84 + 50 * count:
        if not head.startswith(b"solid"):
            return (f"{path}: is not a whole binary STL: its header gives {count} triangles ({84 + 50 * count} "
                    f"bytes), the file has {size}; copy it again whole or export it again")
        with path.open("rb") as file:
            file.seek(max(0, size - 1024))
            if b"endsolid" not in file.read():
                return (f"{path}: is cut short: an ASCII STL ends with 'endsolid', this one does not; copy it "
                        "again whole or export it again")
    return ""


def _check_finite(path: Path, name: str, file_vertices, positions: np.ndarray) -> None:
    """A :class:`SceneError` for vertices the file gives as NaN or infinity, or that are beyond a
    float32 in world coordinates (a huge transform), each with its own fix."""
    unusable = ~np.isfinite(np.asarray(file_vertices, np.float64)).all(axis=1)
    if unusable.any():
        raise SceneError(f"{path}: mesh {name!r}: {int(unusable.sum())} of its {len(unusable)} vertices are "
                         "not numbers (NaN or infinity); delete them in the modelling tool or export the "
                         "mesh again")
    if not (np.abs(positions) <= np.finfo(np.float32).max).all():     # NaN too: an inf times a zero scale
        raise SceneError(f"{path}: mesh {name!r}: vertex coordinates beyond a float32's range (3.4e38); "
                         "scale the mesh down")


def _scene_mesh(name: str, geom, transform: np.ndarray, is_gltf: bool) -> SceneMesh:
    import trimesh

    V = np.asarray(geom.vertices, np.float64)
    F = np.asarray(geom.faces, np.int64)
    visual = geom.visual
    kind = getattr(visual, "kind", None)

    # face colours cannot live on shared vertices: give each face its own three
    if kind == "face":
        fc = np.asarray(visual.face_colors)
        V = V[F].reshape(-1, 3)
        vcol = np.repeat(fc, 3, axis=0)
        normals = None
        F = np.arange(len(V), dtype=np.int64).reshape(-1, 3)
        uv = None
        texture = None
        base = np.array([1.0, 1.0, 1.0, 1.0])
    else:
        normals = _cached_normals(geom)
        vcol = None
        uv = None
        texture = None
        base = np.array(DEFAULT_GREY, np.float64)
        if kind == "vertex":
            vcol = np.asarray(visual.vertex_colors)
            base = np.array([1.0, 1.0, 1.0, 1.0])
        elif isinstance(visual, trimesh.visual.TextureVisuals):
            attrs = getattr(visual, "vertex_attributes", {}) or {}
            if "color" in attrs and len(attrs["color"]) == len(V):
                vcol = np.asarray(attrs["color"])
            mat = visual.material
            if mat is not None:
                base, image = _material(mat, is_gltf)
                if visual.uv is not None and len(visual.uv) == len(V) and image is not None:
                    uv = np.asarray(visual.uv, np.float32)[:, :2]
                    texture = image
    # colours: (N, 4) linear float32 (in float64 until then), before any vertex is unshared or split
    if vcol is not None:
        c = np.asarray(vcol)
        c = c.astype(np.float64) / 255.0 if c.dtype.kind in "ui" else c.astype(np.float64)
        if c.shape[1] == 3:
            c = np.c_[c, np.ones(len(c))]
        if not is_gltf:
            c[:, :3] = _srgb_to_linear(c[:, :3])
        colors = np.clip(c * base[None, :], 0.0, None).astype(np.float32)
    else:
        colors = np.tile(np.clip(base, 0.0, None).astype(np.float32), (len(V), 1))
    if normals is None and is_gltf and kind != "face":   # face colours: unshared above
        # glTF 2.0 (3.7.2.1): a primitive without NORMAL is shaded flat, as three.js and Blender draw it;
        # each face gets its own three vertices, whose normals below are then the face's
        corners = F.reshape(-1)
        V, colors = V[corners], colors[corners]
        uv = None if uv is None else uv[corners]
        F = np.arange(len(V), dtype=np.int64).reshape(-1, 3)

    if normals is None and len(V) == F.size and np.array_equal(F.reshape(-1), np.arange(F.size)):
        # unshared (face colours, a flat glTF, an STL): every corner its own vertex, the normal its face's, as a
        # crease would give them, without finding the edges of millions of faces no two of which share one
        normals = np.repeat(_face_vectors(V, F), 3, axis=0)
    elif normals is None or len(normals) != len(V):
        keep, F, normals = _creased_normals(V, F, CREASE_ANGLE)
        V, colors = V[keep], colors[keep]
        uv = None if uv is None else uv[keep]

    # transform to world (float64 throughout; mirrored transforms flip the winding); most files place
    # their mesh with none, and multiplying millions of vertices by the identity takes half a second
    M = transform[:3, :3]
    moved = not np.array_equal(transform, np.eye(4))
    P = V @ M.T + transform[:3, 3] if moved else V
    try:
        Nm = np.linalg.inv(M).T
    except np.linalg.LinAlgError:
        Nm = M
    N = normals @ Nm.T if moved else normals
    if np.linalg.det(M) < 0:
        F = F[:, ::-1]
    N = _normalize(N)
    return SceneMesh(
        name=name,
        positions=P,
        normals=N.astype(np.float32),
        indices=F.astype(np.uint32),
        colors=colors,
        base_color=base.astype(np.float32),
        uv=uv,
        texture=texture,
    )


def _cached_normals(geom):
    """Normals the file gave (trimesh keeps them in its cache), else None."""
    n = geom._cache.cache.get("vertex_normals") if hasattr(geom, "_cache") else None
    if n is None:
        return None
    n = np.asarray(n, np.float64)
    if n.shape != (len(geom.vertices), 3) or not np.all(np.isfinite(n)):
        return None
    return n


CREASE_ANGLE = 30.0
"""Degrees. A mesh file without normals (OBJ without ``vn``, PLY, OFF) is shaded smoothly across an
edge whose two faces meet at less than this angle and hard across a sharper one (Blender's
*Smooth by Angle* default), so a scan or a sphere stays round and a box or a CAD part keeps its edges."""


def _face_vectors(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """(M, 3) float64: each triangle's normal times twice its area (the cross product of two of its
    edges, counter-clockwise seen from outside), from ``V`` taken relative to the centre of its box so
    that a mesh placed at 1e5 or 1e7 keeps its small faces' directions."""
    Vc = V - points_box(V).mean(axis=0)
    a = Vc[F[:, 0]]
    return _cross(Vc[F[:, 1]] - a, Vc[F[:, 2]] - a)


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Row by row cross products of (M, 3) arrays, as ``np.cross`` gives them, five times faster for
    millions of rows (it works through a copy per component)."""
    return np.stack([u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1],
                     u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2],
                     u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]], axis=1)


def _row_norms(a: np.ndarray) -> np.ndarray:
    """The length of each row of an (M, 3) array, as ``np.linalg.norm(a, axis=1)`` sums it (x, y, then z),
    three times faster: numpy reduces along a short axis three numbers at a time."""
    return np.sqrt(a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1] + a[:, 2] * a[:, 2])


def _creased_normals(V: np.ndarray, F: np.ndarray, crease_degrees: float):
    """Vertex normals of the triangles ``F`` over ``V`` with hard edges sharper than ``crease_degrees``.

    As Blender's *Smooth by Angle*: an edge whose two faces turn from each other by more than the
    crease angle is sharp (a zero-area face joins any). Around a vertex the faces joined by edges that
    are not sharp form a smooth fan; each fan becomes a vertex of its own, whose normal is the
    area-weighted sum of its faces' (a vertex with no sharp edge keeps one normal, the plain
    area-weighted one). Linear in the faces: the fans are the connected components of the corners.
    Returns ``(keep, F', N)``: the old vertex of each new vertex (attributes follow as ``a[keep]``;
    vertices no face uses are kept), the faces over the new vertices and their normals
    (unnormalised; :func:`_face_vectors`, precise at 1e5 offsets)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n, m = len(V), len(F)
    if m == 0:
        return np.arange(n), F, np.zeros((n, 3))
    face = _face_vectors(V, F)
    area = _row_norms(face)
    unit = face / np.where(area > 0, area, 1.0)[:, None]
    index = np.int32 if max(n, 3 * m) < 2 ** 31 else np.int64  # half the memory of int64 for the edge arrays
    corner = np.arange(3 * m, dtype=index).reshape(m, 3)        # corner 3 f + k: vertex F[f, k] of face f
    # every face's three edges as (low vertex, high vertex) with the face's corners at those vertices
    start = F.astype(index)
    stop, c_stop = np.roll(start, -1, axis=1), np.roll(corner, -1, axis=1)
    forward = start <= stop
    edges = [np.where(forward, start, stop).ravel(), np.where(forward, stop, start).ravel(),
             np.where(forward, corner, c_stop).ravel(), np.where(forward, c_stop, corner).ravel(),
             np.repeat(np.arange(m, dtype=index), 3)]              # low, high, c_low, c_high, edge_face
    del start, stop, c_stop, forward, corner
    real = edges[0] != edges[1]                                  # a face with a repeated vertex has no edge there
    if not real.all():
        for i in range(len(edges)):                               # one array at a time: one copy alive, not five
            edges[i] = edges[i][real]
    order = np.lexsort((edges[1], edges[0]))                     # the faces of each edge next to each other
    for i in range(len(edges)):
        edges[i] = edges[i][order]
    low, high, c_low, c_high, edge_face = edges
    del edges, order, real
    same = (low[1:] == low[:-1]) & (high[1:] == high[:-1])       # neighbours along an edge (pairs in turn)
    f, g = edge_face[:-1][same], edge_face[1:][same]
    smooth = (np.einsum("ij,ij->i", unit[f], unit[g]) >= math.cos(math.radians(crease_degrees))) \
        | (area[f] == 0) | (area[g] == 0)
    a = np.r_[c_low[:-1][same][smooth], c_high[:-1][same][smooth]]
    b = np.r_[c_low[1:][same][smooth], c_high[1:][same][smooth]]
    graph = coo_matrix((np.ones(len(a), np.int8), (a, b)), shape=(3 * m, 3 * m))
    count, fan = connected_components(graph, directed=False)
    # each fan's faces summed in corner order (bincount adds as np.add.at does, many times faster)
    N = np.stack([np.bincount(fan, np.repeat(face[:, k], 3), count) for k in range(3)], axis=1)
    keep = np.zeros(count, np.int64)
    keep[fan] = F.ravel()
    used = np.zeros(n, bool)
    used[F.ravel()] = True
    unused = np.flatnonzero(~used)
    return np.r_[keep, unused], fan.reshape(m, 3), np.r_[N, np.zeros((len(unused), 3))]


def _normalize(N: np.ndarray) -> np.ndarray:
    n = _row_norms(N)
    bad = ~np.isfinite(n) | (n < 1e-30)
    N = N / np.where(bad, 1.0, n)[:, None]
    N[bad] = (0.0, 1.0, 0.0)
    return N


def _material(mat, is_gltf: bool) -> tuple[np.ndarray, np.ndarray | None]:
    """(base colour factor (4,) linear float64, texture (H, W, 4) uint8 bottom row first or None)."""
    factor = None
    image = None
    try:
        pbr = mat if hasattr(mat, "baseColorFactor") else mat.to_pbr()
    except Exception:
        pbr = None
    if pbr is not None:
        factor = getattr(pbr, "baseColorFactor", None)
        image = getattr(pbr, "baseColorTexture", None)
    if image is None:
        image = getattr(mat, "image", None)
    if factor is None:
        base = np.array([1.0, 1.0, 1.0, 1.0]) if image is not None else np.array(DEFAULT_GREY, np.float64)
    else:
        f = np.asarray(factor)
        base = f.astype(np.float64) / 255.0 if f.dtype.kind in "ui" else f.astype(np.float64)
        if base.shape[0] == 3:
            base = np.r_[base, 1.0]
        if not is_gltf:
            base[:3] = _srgb_to_linear(base[:3])
    if image is not None and not is_gltf:
        # MTL and friends: a diffuse map replaces Kd (as Blender and most viewers read it);
        # only glTF defines the factor as a multiplier of the texture
        base = np.array([1.0, 1.0, 1.0, base[3]])
    tex = None
    if image is not None:
        try:
            tex = np.asarray(image.convert("RGBA"), dtype=np.uint8)[::-1].copy()
        except Exception:
            tex = None
    return base, tex
