"""The viewport's camera: orbit / pan / zoom around a target, and fly (WASD + mouse look).

One representation for both: a target, a distance and yaw/pitch (radians) of the
eye as seen from the target. Fly mode turns the view around the eye instead of
the target. Matrices are numpy row-major (OpenGL conventions, y up, looking down -z).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .json_number import finite_number


@dataclass(frozen=True)
class ViewCamera:
    """A stand-in with fogcore.scene.Camera's interface, used until (or when) that module is missing."""

    eye: tuple
    target: tuple
    up: tuple = (0.0, 1.0, 0.0)
    fov_y: float = 50.0
    near: float = 0.1
    far: float = 10000.0

    def view_matrix(self) -> np.ndarray:
        return look_at(self.eye, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        return perspective(self.fov_y, aspect, self.near, self.far)


def look_at(eye, target, up) -> np.ndarray:
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    if np.linalg.norm(s) < 1e-9:
        s = np.cross(f, [0.0, 0.0, 1.0])
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def make_camera(eye, target, up, fov_y, near, far):
    """A fogcore.scene.Camera when that module is there, else a :class:`ViewCamera`."""
    values = dict(eye=tuple(float(v) for v in eye), target=tuple(float(v) for v in target),
                  up=tuple(float(v) for v in up), fov_y=float(fov_y), near=float(near), far=float(far))
    try:
        from fogcore.scene import Camera
        return Camera(**values)
    except Exception:  # noqa: BLE001 - not written yet, or another signature
        return ViewCamera(**values)


FLY_SPEED_RANGE = (1e-4, 1e7)
"""The fly speeds the viewport takes, scene units per second (0.1 mm/s for a tabletop, 10,000 km/s)."""


def fly_speed_for(low, high) -> float:
    """A fly speed for the box ``low`` .. ``high``: one that crosses its diagonal in about 30 s,
    rounded to 1, 2 or 5 times a power of ten (10 m/s for the 290 m countryside, 0.005 m/s for a
    20 cm tabletop), within :data:`FLY_SPEED_RANGE`."""
    diagonal = _diagonal(low, high)
    if diagonal is None:
        return 10.0
    return float(min(max(_round_125(diagonal / 30.0), FLY_SPEED_RANGE[0]), FLY_SPEED_RANGE[1]))


def length_precision(low, high) -> tuple[int, float]:
    """(decimals, arrow step) for boxes that hold positions and lengths in a scene of box ``low`` ..
    ``high``: the decimals that show a thousandth of its diagonal (4 for a 20 cm tabletop, 0.1 mm; 1
    for the 290 m countryside; 0 to 8), and a step of about a two-hundredth of it, rounded to 1, 2 or 5
    times a power of ten and at most the 0.1 of a landscape's boxes. The boxes take these decimals
    where they are finer than their own (``UI.decimals``, 3 for a position). No scene: (0, 0.1)."""
    diagonal = _diagonal(low, high)
    if diagonal is None:
        return 0, 0.1
    decimals = int(min(max(math.ceil(-math.log10(diagonal * 1e-3)), 0), 8))
    return decimals, float(min(_round_125(diagonal / 200.0), 0.1))


def scene_length_precision(scene) -> tuple[int, float]:
    """:func:`length_precision` of ``scene``'s bounds (a fogcore.scene.Scene); with no scene open,
    what it gives a box of no size: (0, 0.1)."""
    return length_precision(*scene.bounds) if scene is not None else (0, 0.1)


def _diagonal(low, high) -> float | None:
    """The length of the box ``low`` .. ``high``'s diagonal (scene units); None if not finite and > 0."""
    diagonal = float(np.linalg.norm(np.asarray(high, float) - np.asarray(low, float)))
    return diagonal if math.isfinite(diagonal) and diagonal > 0 else None


def _round_125(value: float) -> float:
    """The nearest (in ratio) of 1, 2 or 5 times a power of ten to ``value`` > 0."""
    decade = 10.0 ** math.floor(math.log10(value))
    return min((1.0, 2.0, 5.0, 10.0), key=lambda m: abs(math.log(value / (m * decade)))) * decade


_STATE_KEYS = frozenset({"target", "distance", "yaw", "pitch", "fov_y", "near", "far", "reach", "speed"})


class CameraController:
    def __init__(self):
        self.target = np.zeros(3)
        self.distance = 60.0
        self.yaw = math.radians(30)
        self.pitch = math.radians(20)
        self.fov_y = 50.0
        self.near = 0.1
        self.far = 5000.0
        self.reach = self.far - self.distance  # how far past the target the far plane was set (scene units)
        self._fly_from = None  # in fly mode: (the eye, the far plane) when it began or last looked, else None
        self.speed = 10.0  # m/s in fly mode

    @property
    def fly(self) -> bool:
        """Fly mode: the mouse turns the view about the eye, the keys and the wheel move the eye."""
        return self._fly_from is not None

    @fly.setter
    def fly(self, on: bool) -> None:
        if on and self._fly_from is None:
            self._fly_from = (self.eye, self.far_plane)
        elif not on and self._fly_from is not None:
            self.reach = self.far_plane - self.distance   # what the flight kept in view stays in view
            self._fly_from = None

    # --- derived --------------------------------------------------------------

    @property
    def back(self) -> np.ndarray:
        """Unit vector from the target towards the eye."""
        cp = math.cos(self.pitch)
        return np.array([cp * math.sin(self.yaw), math.sin(self.pitch), cp * math.cos(self.yaw)])

    @property
    def eye(self) -> np.ndarray:
        return self.target + self.distance * self.back

    @property
    def far_plane(self) -> float:
        """The far clip distance (scene units): the far a look or Frame set, pushed out as a zoom
        takes the eye away, so that what lay within it round the target stays in view. In fly mode it
        is pushed out as far as the eye flew from where fly mode began (or the last look or Frame):
        what lay within the far plane there is within it still (a 2 km town seen from 12 km)."""
        far = max(self.far, self.distance + self.reach)
        if self._fly_from is not None:
            eye, start = self._fly_from
            far = max(far, start + float(np.linalg.norm(self.eye - eye)))
        return far

    def camera(self):
        near = max(self.near, self.distance * 1e-4)
        return make_camera(self.eye, self.target, (0, 1, 0), self.fov_y, near, self.far_plane)

    def view_matrix(self) -> np.ndarray:
        return look_at(self.eye, self.target, (0, 1, 0))

    def projection_matrix(self, aspect: float) -> np.ndarray:
        return perspective(self.fov_y, aspect, max(self.near, self.distance * 1e-4), self.far_plane)

    def ray(self, x: float, y: float, w: int, h: int):
        """(origin, unit direction) of the ray through widget pixel (x, y) (top-left origin)."""
        ndc_x, ndc_y = 2 * x / w - 1, 1 - 2 * y / h
        t = math.tan(math.radians(self.fov_y) / 2)
        forward = -self.back
        right = np.cross(forward, [0, 1, 0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        d = forward + ndc_x * t * (w / h) * right + ndc_y * t * up
        return self.eye, d / np.linalg.norm(d)

    def project(self, point, w: int, h: int):
        """Widget pixel (x, y) of a world point, or None behind the eye."""
        clip = self.projection_matrix(w / h) @ self.view_matrix() @ np.append(np.asarray(point, float), 1.0)
        if clip[3] <= 1e-9:
            return None
        ndc = clip[:3] / clip[3]
        return ((ndc[0] + 1) / 2 * w, (1 - ndc[1]) / 2 * h)

    # --- kept between sessions -------------------------------------------------

    def state(self) -> dict:
        """The view as the editor keeps it (its settings, for the design; the recovery file), JSON-ready:
        ``target`` (a point), ``distance``, ``near``, ``far`` and ``reach`` (scene units), ``yaw`` and
        ``pitch`` (radians), ``fov_y`` (degrees) and the fly ``speed`` (scene units per second).
        :meth:`restore` gives back this very view; in fly mode, ``reach`` keeps what the flight kept in
        view (a view kept in fly mode comes back out of it)."""
        reach = self.far_plane - self.distance if self.fly else self.reach
        return {"target": [float(v) for v in self.target], "distance": float(self.distance),
                "yaw": float(self.yaw), "pitch": float(self.pitch), "fov_y": float(self.fov_y),
                "near": float(self.near), "far": float(self.far), "reach": float(reach), "speed": float(self.speed)}

    def restore(self, state) -> bool:
        """Back to a view :meth:`state` gave; False, and the camera left as it is, for anything else: not
        a dict of those numbers (keys beyond them, a later editor's, are passed over), one not finite
        (NaN, an integer past a float's range), or one out of the camera's range (a distance under 1 mm,
        a pitch past straight up or down, a field of view outside 0 to 180 degrees, a near plane not > 0,
        a far plane not beyond it, a negative reach, a speed outside :data:`FLY_SPEED_RANGE`)."""
        if not isinstance(state, dict) or not _STATE_KEYS <= set(state):
            return False            # (a key it does not know, from a later editor, is passed over)
        target = state["target"]
        numbers = [state[k] for k in sorted(_STATE_KEYS - {"target"})]
        if not (isinstance(target, list) and len(target) == 3
                and all(finite_number(v) is not None for v in target + numbers)):
            return False
        s = {k: float(state[k]) for k in _STATE_KEYS - {"target"}}
        if not (s["distance"] >= 1e-3 and abs(s["pitch"]) <= math.pi / 2 and 0 < s["fov_y"] < 180
                and 0 < s["near"] < s["far"] and s["reach"] >= 0
                and FLY_SPEED_RANGE[0] <= s["speed"] <= FLY_SPEED_RANGE[1]):
            return False
        self.target = np.array(target, float)
        for name, value in s.items():
            setattr(self, name, value)
        self._fly_again()
        return True

    # --- moves ----------------------------------------------------------------

    def set_look(self, eye, target, fov_y=None, near=None, far=None) -> None:
        eye, target = np.asarray(eye, float), np.asarray(target, float)
        offset = eye - target
        self.distance = max(float(np.linalg.norm(offset)), 1e-3)
        b = offset / self.distance
        self.pitch = math.asin(max(-1.0, min(1.0, b[1])))
        self.yaw = math.atan2(b[0], b[2])
        self.target = target
        if fov_y is not None:
            self.fov_y = float(fov_y)
        if near is not None:
            self.near = float(near)
        if far is not None:  # a look without its own far keeps the reach past the target
            self.far = float(far)
            self.reach = max(self.far - self.distance, 0.0)
        self._fly_again()

    def orbit(self, dx: float, dy: float) -> None:
        """Turn around the target by mouse pixels (or around the eye in fly mode)."""
        eye = self.eye
        self.yaw -= dx * 0.008
        self.pitch = max(-1.55, min(1.55, self.pitch + dy * 0.008 * (-1 if self.fly else 1)))
        if self.fly:
            self.target = eye - self.distance * self.back

    def pan(self, dx: float, dy: float, height: int) -> None:
        scale = 2 * self.distance * math.tan(math.radians(self.fov_y) / 2) / max(height, 1)
        forward = -self.back
        right = np.cross(forward, [0, 1, 0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        self.target = self.target + scale * (-dx * right + dy * up)

    def zoom(self, steps: float) -> None:
        if self.fly:
            self.target = self.target - self.back * steps * self.speed * 0.5
        else:
            self.distance = max(1e-3, self.distance * 0.85 ** steps)

    def fly_move(self, forward: float, right: float, up: float, dt: float) -> None:
        f = -self.back
        r = np.cross(f, [0, 1, 0])
        r /= np.linalg.norm(r)
        self.target = self.target + self.speed * dt * (forward * f + right * r + up * np.array([0, 1.0, 0]))

    def frame(self, low, high, aspect: float = 1.0) -> None:
        """Look at the whole box low..high from the current direction, in a view of ``aspect``
        (width / height): its bounding sphere fits the narrower of the two fields of view."""
        low, high = np.asarray(low, float), np.asarray(high, float)
        self.target = (low + high) / 2
        radius = max(float(np.linalg.norm(high - low)) / 2, 1e-3)
        half_y = math.radians(self.fov_y) / 2
        half = min(half_y, math.atan(math.tan(half_y) * max(float(aspect), 1e-3)))
        self.distance = radius / math.sin(half) * 1.05
        self.far = max(self.far, self.distance + 4 * radius)
        self.reach = self.far - self.distance
        self._fly_again()

    def _fly_again(self) -> None:
        """A look or Frame in fly mode: the flight is counted from the new eye and far plane."""
        if self._fly_from is not None:
            self._fly_from = None
            self.fly = True
