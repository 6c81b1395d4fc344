"""Build the bundled scenes (``countryside`` and ``bridge``) and their JSON files.

Run from the repository root::

    .venv/bin/python scenes/build_scenes.py

Everything is procedural and seeded, so a rerun writes the same geometry.
Conventions: y is up, x and z are horizontal, units are metres. Colours are
authored in sRGB (as an artist picks them) and stored *linear* in the glTF
(``baseColorFactor`` and ``COLOR_0`` are linear by the glTF specification).

Each output ``.glb`` holds one mesh per material group (terrain, water,
house walls, roof, trim, trunks, canopies, bridge stone, ...). Every
primitive has a material (``metallicFactor`` 0, so that glTF's metallic
default does not darken it), flat normals on hard-surface objects, smooth
normals on terrain and canopies, and ``COLOR_0`` where colour varies per
vertex. The house hangs under a parent node with its own transform, so the
bundled scenes also exercise node-transform flattening.

The paper-figure fog designs (``fig*.json``, ``default.json``,
``mix16.json``) are written here too, since their placements (trees, house,
bridge) come from the generated layout.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
from trimesh.visual.material import PBRMaterial

import fogcore
from fogcore.io import format_json  # the formatter behind fogcore.dumps

HERE = Path(__file__).resolve().parent
UP_FROM_Z = trimesh.transformations.rotation_matrix(-math.pi / 2, [1, 0, 0])  # maps +z to +y


# --------------------------------------------------------------------------
# colour helpers
# --------------------------------------------------------------------------
def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def lin(r, g, b, a=1.0):
    """sRGB triple as an artist picks it -> linear RGBA."""
    return np.concatenate([srgb_to_linear([r, g, b]), [a]])


GRASS = lin(0.38, 0.53, 0.21)
GRASS_DRY = lin(0.50, 0.56, 0.27)
GRASS_DARK = lin(0.27, 0.43, 0.16)
MUD = lin(0.40, 0.34, 0.25)
GRAVEL = lin(0.55, 0.51, 0.44)
PATH = lin(0.58, 0.50, 0.37)
WATER = lin(0.22, 0.42, 0.58)
PLASTER = lin(0.88, 0.84, 0.74)
STONE_HOUSE = lin(0.62, 0.58, 0.52)
ROOF = lin(0.58, 0.24, 0.16)
ROOF_DARK = lin(0.45, 0.18, 0.12)
DOOR = lin(0.33, 0.20, 0.11)
WINDOW = lin(0.16, 0.19, 0.24)
FRAME = lin(0.92, 0.91, 0.88)
SHUTTER = lin(0.26, 0.38, 0.30)
TRUNK = lin(0.36, 0.26, 0.17)
# canopies a step lighter and warmer than a photo would give: under fog a dark green turns to a
# grey-blue blob, a sunlit mid green stays green (and reads as a tree) through a light veil
LEAF = lin(0.30, 0.50, 0.15)
LEAF_DARK = lin(0.19, 0.37, 0.11)
CONIFER = lin(0.18, 0.40, 0.20)
BRIDGE = lin(0.60, 0.58, 0.54)
BRIDGE_DARK = lin(0.48, 0.46, 0.43)
DECK = lin(0.54, 0.50, 0.43)
CHIMNEY = lin(0.50, 0.36, 0.30)
FENCE = lin(0.45, 0.36, 0.26)
METAL = lin(0.20, 0.20, 0.21)


def smoothstep(e0, e1, x):
    t = np.clip((np.asarray(x, dtype=np.float64) - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


# --------------------------------------------------------------------------
# noise
# --------------------------------------------------------------------------
class ValueNoise:
    """Seeded 2-D value noise with smooth interpolation, fbm by octaves."""

    def __init__(self, seed: int, size: int = 256):
        rng = np.random.default_rng(seed)
        self.size = size
        self.table = rng.uniform(-1.0, 1.0, (size, size))

    def _noise(self, x, y):
        x0 = np.floor(x).astype(np.int64)
        y0 = np.floor(y).astype(np.int64)
        fx = x - x0
        fy = y - y0
        sx = fx * fx * (3 - 2 * fx)
        sy = fy * fy * (3 - 2 * fy)
        s = self.size
        t = self.table
        a = t[x0 % s, y0 % s]
        b = t[(x0 + 1) % s, y0 % s]
        c = t[x0 % s, (y0 + 1) % s]
        d = t[(x0 + 1) % s, (y0 + 1) % s]
        return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy

    def fbm(self, x, y, scale, octaves=4):
        total = np.zeros_like(np.asarray(x, dtype=np.float64))
        amp, freq, norm = 1.0, 1.0 / scale, 0.0
        for i in range(octaves):
            total += amp * self._noise(x * freq + 17.3 * i, y * freq - 9.1 * i)
            norm += amp
            amp *= 0.5
            freq *= 2.0
        return total / norm


# --------------------------------------------------------------------------
# mesh collection
# --------------------------------------------------------------------------
@dataclass
class Group:
    material: np.ndarray  # linear RGBA base colour factor
    vertex_colors: bool
    parent: str | None = None
    parts: list = field(default_factory=list)  # (V, F, N, C)


class Builder:
    """Collects primitives per material group and writes a glTF binary."""

    def __init__(self):
        self.groups: dict[str, Group] = {}
        self.parents: dict[str, np.ndarray] = {}

    def group(self, name, material, vertex_colors=False, parent=None):
        if name not in self.groups:
            self.groups[name] = Group(np.asarray(material, float), vertex_colors, parent)
        return name

    def add(self, group, mesh: trimesh.Trimesh, color=None, smooth=False, transform=None):
        """Add ``mesh`` to ``group``; flat-shaded unless ``smooth``.

        ``color``: None (white, the group factor alone), an RGBA, or (N, 4) per vertex.
        """
        m = mesh.copy()
        if transform is not None:
            m.apply_transform(transform)
        if not smooth:
            m.unmerge_vertices()
        V = np.asarray(m.vertices, float)
        F = np.asarray(m.faces, np.int64)
        N = np.asarray(m.vertex_normals, float)
        if color is None:
            C = np.ones((len(V), 4))
        else:
            C = np.asarray(color, float)
            if C.ndim == 1:
                C = np.tile(C, (len(V), 1))
            elif len(C) != len(V):
                raise ValueError("per-vertex colours must match the (unmerged) vertices")
        self.groups[group].parts.append((V, F, N, C))

    def add_raw(self, group, V, F, N, C):
        self.groups[group].parts.append((np.asarray(V, float), np.asarray(F, np.int64),
                                         np.asarray(N, float), np.asarray(C, float)))

    def triangle_count(self):
        return sum(len(p[1]) for g in self.groups.values() for p in g.parts)

    def scene(self) -> trimesh.Scene:
        scene = trimesh.Scene()
        for pname, T in self.parents.items():
            scene.graph.update(frame_from=scene.graph.base_frame, frame_to=pname, matrix=T)
        for name, g in self.groups.items():
            if not g.parts:
                continue
            offs = np.cumsum([0] + [len(p[0]) for p in g.parts])[:-1]
            V = np.vstack([p[0] for p in g.parts])
            F = np.vstack([p[1] + o for p, o in zip(g.parts, offs)])
            N = np.vstack([p[2] for p in g.parts])
            C = np.vstack([p[3] for p in g.parts])
            mesh = trimesh.Trimesh(vertices=V, faces=F, vertex_normals=N, process=False)
            factor = np.ones(4) if g.vertex_colors else g.material.copy()
            mat = PBRMaterial(name=name, baseColorFactor=factor, metallicFactor=0.0,
                              roughnessFactor=0.9)
            mesh.visual = trimesh.visual.TextureVisuals(material=mat)
            if g.vertex_colors:
                mesh.visual.vertex_attributes["color"] = np.clip(
                    np.round(C * 255.0), 0, 255).astype(np.uint8)
            mesh.vertex_normals  # noqa: B018  (keep them in the cache for export)
            scene.add_geometry(mesh, geom_name=name, node_name=name,
                               parent_node_name=g.parent)
        return scene


# --------------------------------------------------------------------------
# primitives
# --------------------------------------------------------------------------
def box(extents, center, rot_y=0.0):
    T = trimesh.transformations.rotation_matrix(rot_y, [0, 1, 0])
    T[:3, 3] = center
    return trimesh.creation.box(extents=extents, transform=T)


def prism_y(profile_zy, x0, x1):
    """Extrude a convex polygon given in the (z, y) plane along x from x0 to x1."""
    P = np.asarray(profile_zy, float)
    n = len(P)
    V = np.vstack([np.c_[np.full(n, x0), P[:, 1], P[:, 0]],
                   np.c_[np.full(n, x1), P[:, 1], P[:, 0]]])
    F = []
    for i in range(1, n - 1):
        F.append([0, i + 1, i])
        F.append([n, n + i, n + i + 1])
    for i in range(n):
        j = (i + 1) % n
        F.append([i, j, n + j])
        F.append([i, n + j, n + i])
    m = trimesh.Trimesh(V, np.array(F), process=False)
    if m.volume < 0:
        m.invert()
    return m


def slab(us, bottom, top, w0, w1):
    """Solid between y = bottom(u) and y = top(u), u along x, across z in [w0, w1].

    ``us`` is sorted (repeats allowed, for vertical steps); it is a closed,
    consistently wound solid whatever the two curves are, as long as
    bottom <= top.
    """
    us = np.asarray(us, float)
    b = np.asarray(bottom, float)
    t = np.asarray(top, float)
    n = len(us)
    # vertex layout: 4 rings per sample: (b, w0), (t, w0), (t, w1), (b, w1)
    V = np.zeros((n, 4, 3))
    V[:, 0] = np.c_[us, b, np.full(n, w0)]
    V[:, 1] = np.c_[us, t, np.full(n, w0)]
    V[:, 2] = np.c_[us, t, np.full(n, w1)]
    V[:, 3] = np.c_[us, b, np.full(n, w1)]
    V = V.reshape(-1, 3)
    F = []
    for i in range(n - 1):
        for k in range(4):
            a, c = 4 * i + k, 4 * i + (k + 1) % 4
            a2, c2 = a + 4, c + 4
            F.append([a, c, c2])
            F.append([a, c2, a2])
    F.append([0, 2, 1])
    F.append([0, 3, 2])
    e = 4 * (n - 1)
    F.append([e, e + 1, e + 2])
    F.append([e, e + 2, e + 3])
    m = trimesh.Trimesh(V, np.array(F), process=False)
    if m.volume < 0:
        m.invert()
    return m


def lumpy_sphere(radius, center, rng, subdivisions=2, lump=0.18, squash=0.85):
    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    v = s.vertices.copy()
    k = rng.normal(size=(3, 3))
    ph = rng.uniform(0, 2 * np.pi, 3)
    bump = sum(np.sin(v @ k[i] * 2.2 + ph[i]) for i in range(3)) / 3.0
    v *= (1.0 + lump * bump)[:, None] * radius
    v[:, 1] *= squash
    s = trimesh.Trimesh(v + center, s.faces, process=False)
    return s


# --------------------------------------------------------------------------
# terrain
# --------------------------------------------------------------------------
@dataclass
class Layout:
    seed: int
    half: float  # terrain half extent (m)
    cells: int  # grid cells per side
    stream_x0: float
    stream_waves: tuple  # ((amp, wavelength, phase), ...)
    bed_w: float  # channel bed half width
    bank_w: float  # channel top half width
    valley_w: tuple  # (inner, outer): floodplain half width and where the hills resume
    bed0: float  # bed height at z = 0
    bed_slope: float  # bed dy/dz (negative: flows towards +z)
    plain_h: float  # floodplain above the bed
    water_h: float  # water surface above the bed
    relief: float  # rolling hills amplitude
    back_hills: float
    house: tuple  # (x, z, yaw)
    house_size: tuple  # (length x, depth z, wall height)
    bridge_z: float
    n_trees: int
    tree_keep_out: float


class Terrain:
    def __init__(self, L: Layout):
        self.L = L
        self.noise = ValueNoise(L.seed)
        hx, hz, _ = L.house
        self.house_xz = np.array([hx, hz])
        self.pad_y = None
        self.pad_y = float(self.raw_height(np.array([hx]), np.array([hz]))[0])

    # stream centre line x = s(z), its slope, and the perpendicular distance
    def stream_x(self, z):
        L = self.L
        x = np.full_like(np.asarray(z, float), L.stream_x0)
        for a, wl, ph in L.stream_waves:
            x = x + a * np.sin(2 * np.pi * z / wl + ph)
        return x

    def stream_dxdz(self, z):
        d = np.zeros_like(np.asarray(z, float))
        for a, wl, ph in self.L.stream_waves:
            d = d + a * 2 * np.pi / wl * np.cos(2 * np.pi * z / wl + ph)
        return d

    def stream_dist(self, x, z):
        return np.abs(x - self.stream_x(z)) / np.sqrt(1.0 + self.stream_dxdz(z) ** 2)

    def bed(self, z):
        return self.L.bed0 + self.L.bed_slope * z

    def raw_height(self, x, z):
        L = self.L
        h = (L.relief * (0.55 * np.sin(x / 37.0 + 0.3) * np.cos(z / 29.0 - 0.5)
                         + 0.35 * np.sin((x + 0.6 * z) / 53.0 + 1.1))
             + 1.4 * self.noise.fbm(x, z, 45.0, 4) + 2.0)
        h = h + L.back_hills * smoothstep(0.25 * L.half, L.half, -z) ** 1.5
        h = h + 0.45 * L.back_hills * smoothstep(0.55 * L.half, 1.05 * L.half, np.abs(x))
        # the valley: a floodplain along the stream, hills resume beyond it
        plain = self.bed(z) + L.plain_h
        v = smoothstep(L.valley_w[0], L.valley_w[1], self.stream_dist(x, z))
        h = plain + v * (h - plain)
        return h

    def height(self, x, z):
        L = self.L
        h = self.raw_height(x, z)
        # house pad
        if self.pad_y is not None:
            hx, hz = self.house_xz
            lx, lz, _ = L.house_size
            r = np.maximum(np.abs(x - hx) - lx / 2, 0) ** 2 + np.maximum(np.abs(z - hz) - lz / 2, 0) ** 2
            w = smoothstep(3.0, 12.0, np.sqrt(r))
            h = self.pad_y + w * (h - self.pad_y)
        # channel
        d = self.stream_dist(x, z)
        c = smoothstep(L.bed_w, L.bank_w, d)
        bed = self.bed(z) - 0.25 * (1 - d / L.bed_w).clip(0, 1)
        h = bed + c * (h - bed)
        return h

    def water_level(self, z):
        return self.bed(z) + self.L.water_h


def build_terrain(b: Builder, T: Terrain, path_pts):
    L = T.L
    n = L.cells
    xs = np.linspace(-L.half, L.half, n + 1)
    X, Z = np.meshgrid(xs, xs, indexing="xy")
    Y = T.height(X, Z)
    V = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    idx = np.arange((n + 1) * (n + 1)).reshape(n + 1, n + 1)  # [row z][col x]
    a = idx[:-1, :-1].ravel()
    bx = idx[:-1, 1:].ravel()
    cz = idx[1:, :-1].ravel()
    d = idx[1:, 1:].ravel()
    F = np.vstack([np.c_[a, cz, bx], np.c_[bx, cz, d]])
    mesh = trimesh.Trimesh(V, F, process=False)
    N = mesh.vertex_normals
    # colours
    x, y, z = V.T
    nz = T.noise.fbm(x + 300.0, z - 200.0, 14.0, 3)
    nz2 = T.noise.fbm(x - 100.0, z + 50.0, 60.0, 2)
    C = GRASS + (GRASS_DRY - GRASS) * smoothstep(-0.1, 0.6, nz2)[:, None]
    C = C + (GRASS_DARK - C) * smoothstep(0.0, 0.7, nz)[:, None] * 0.8
    slope = 1.0 - N[:, 1]
    C = C + (MUD - C) * smoothstep(0.08, 0.3, slope)[:, None] * 0.6
    wl = T.water_level(z)
    near = smoothstep(L.bank_w + 3.0, L.bank_w, T.stream_dist(x, z))[:, None]
    C = C + (MUD - C) * smoothstep(wl + 1.2, wl + 0.3, y)[:, None] * near
    C = C + (GRAVEL - C) * smoothstep(wl + 0.1, wl - 0.3, y)[:, None] * near
    if path_pts is not None and len(path_pts) > 1:
        dist = polyline_distance(np.c_[x, z], np.asarray(path_pts))
        C = C + (PATH - C) * smoothstep(2.2, 1.0, dist)[:, None]
    C[:, 3] = 1.0
    b.add_raw(b.group("terrain", [1, 1, 1, 1], vertex_colors=True), V, F, N, C)
    return V


def polyline_distance(p, pts):
    best = np.full(len(p), np.inf)
    for a, c in zip(pts[:-1], pts[1:]):
        ab = c - a
        t = np.clip(((p - a) @ ab) / (ab @ ab), 0, 1)
        q = a + t[:, None] * ab
        best = np.minimum(best, np.linalg.norm(p - q, axis=1))
    return best


def build_water(b: Builder, T: Terrain, samples, half_w):
    L = T.L
    zs = np.linspace(-L.half, L.half, samples + 1)
    xc = T.stream_x(zs)
    sl = T.stream_dxdz(zs)
    nrm = np.c_[np.ones_like(zs), -sl] / np.sqrt(1 + sl**2)[:, None]  # perpendicular in (x, z)
    y = T.water_level(zs)
    left = np.c_[xc - half_w * nrm[:, 0], y, zs - half_w * nrm[:, 1]]
    right = np.c_[xc + half_w * nrm[:, 0], y, zs + half_w * nrm[:, 1]]
    V = np.vstack([left, right])
    m = samples + 1
    F = []
    for i in range(samples):
        F.append([i, i + 1, m + i])
        F.append([m + i, i + 1, m + i + 1])
    F = np.array(F)
    mesh = trimesh.Trimesh(V, F, process=False)
    if mesh.face_normals[:, 1].mean() < 0:
        mesh.invert()
    b.add(b.group("water", WATER), mesh, smooth=True)


# --------------------------------------------------------------------------
# house
# --------------------------------------------------------------------------
def build_house(b: Builder, T: Terrain, detail: bool):
    L = T.L
    hx, hz, yaw = L.house
    lx, lz, wh = L.house_size
    parent = "house"
    Tm = trimesh.transformations.rotation_matrix(yaw, [0, 1, 0])
    Tm[:3, 3] = [hx, T.pad_y, hz]
    b.parents[parent] = Tm
    walls = b.group("house_walls", PLASTER, parent=parent)
    roofg = b.group("house_roof", ROOF, vertex_colors=detail, parent=parent)
    trim = b.group("house_trim", [1, 1, 1, 1], vertex_colors=True, parent=parent)

    pitch = math.radians(38.0)
    rise = (lz / 2) * math.tan(pitch)
    # walls with gables: pentagon in (z, y), extruded along x; sunk 0.4 m into the pad
    prof = [(-lz / 2, -0.4), (lz / 2, -0.4), (lz / 2, wh), (0.0, wh + rise), (-lz / 2, wh)]
    b.add(walls, prism_y(prof, -lx / 2, lx / 2))
    # stone plinth
    b.add(trim, box([lx + 0.16, 0.7, lz + 0.16], [0, -0.05, 0]), STONE_HOUSE)
    # roof slabs with overhang
    ov = 0.45
    th = 0.22
    slope_len = (lz / 2) / math.cos(pitch) + ov
    dirs = {}
    for side in (-1, 1):
        R = trimesh.transformations.rotation_matrix(side * pitch, [1, 0, 0])
        dirv = np.array([0.0, -math.sin(pitch), side * math.cos(pitch)])  # down the slope
        up = np.array([0.0, math.cos(pitch), side * math.sin(pitch)])  # roof normal
        ridge = np.array([0.0, wh + rise, 0.0])
        dirs[side] = (dirv, up)
        if detail:
            # tile courses: overlapping slabs, colour varied per course
            rows = 14
            rng = np.random.default_rng(7 + side)
            for r in range(rows):
                s0 = slope_len * r / rows
                c = ridge + dirv * (s0 + slope_len / rows / 2) + up * (th / 2 + 0.02 + 0.03 * (r % 2))
                col = ROOF + (ROOF_DARK - ROOF) * rng.uniform(0, 0.8)
                col[3] = 1
                b.add(roofg, trimesh.creation.box([lx + 2 * ov, th, slope_len / rows + 0.12],
                                                  transform=_at(R, c)), col)
        else:
            centre = ridge + dirv * (slope_len / 2) + up * (th / 2 + 0.02)
            b.add(roofg, trimesh.creation.box([lx + 2 * ov, th, slope_len], transform=_at(R, centre)))
    # ridge cap
    b.add(trim, box([lx + 2 * ov + 0.1, 0.3, 0.4], [0, wh + rise + 0.2, 0]), ROOF_DARK)
    # chimney
    b.add(trim, box([0.9, 2.6, 0.9], [lx * 0.3, wh + rise * 0.75 + 0.8, -lz * 0.18]), CHIMNEY)
    b.add(trim, box([1.1, 0.18, 1.1], [lx * 0.3, wh + rise * 0.75 + 2.15, -lz * 0.18]), STONE_HOUSE)

    # openings: door and windows on the front (+z), windows on back and gables
    def opening(cx, cy, w, h, face, color, frame=False):
        # face: '+z', '-z', '+x', '-x'
        d = 0.12
        if face in ("+z", "-z"):
            s = 1 if face == "+z" else -1
            b.add(trim, box([w, h, d], [cx, cy, s * lz / 2]), color)
            if frame:
                b.add(trim, box([w + 0.3, 0.12, 0.28], [cx, cy - h / 2 - 0.06, s * lz / 2]), FRAME)
                b.add(trim, box([w + 0.16, 0.1, 0.16], [cx, cy + h / 2 + 0.05, s * lz / 2]), FRAME)
                for sx in (-1, 1):
                    b.add(trim, box([0.08, h, 0.16], [cx + sx * (w / 2 + 0.04), cy, s * lz / 2]), FRAME)
                    if detail:
                        b.add(trim, box([w * 0.45, h + 0.1, 0.06],
                                        [cx + sx * (w / 2 + w * 0.25 + 0.1), cy, s * (lz / 2 + 0.04)]),
                              SHUTTER)
                if detail:  # glazing bars
                    b.add(trim, box([0.05, h, 0.15], [cx, cy, s * lz / 2]), FRAME)
                    b.add(trim, box([w, 0.05, 0.15], [cx, cy, s * lz / 2]), FRAME)
        else:
            s = 1 if face == "+x" else -1
            b.add(trim, box([d, h, w], [s * lx / 2, cy, cx]), color)
            if frame:
                b.add(trim, box([0.28, 0.12, w + 0.3], [s * lx / 2, cy - h / 2 - 0.06, cx]), FRAME)

    b.add(trim, box([1.1, 2.1, 0.14], [-lx * 0.12, 1.05, lz / 2]), DOOR)
    b.add(trim, box([1.5, 0.12, 0.3], [-lx * 0.12, 2.2, lz / 2 + 0.08]), FRAME)
    b.add(trim, box([1.6, 0.16, 0.8], [-lx * 0.12, 0.0, lz / 2 + 0.35]), STONE_HOUSE)  # step
    for cx in (-lx * 0.36, lx * 0.14, lx * 0.36):
        opening(cx, 1.45, 1.0, 1.2, "+z", WINDOW, frame=True)
    for cx in (-lx * 0.36, -lx * 0.12, lx * 0.14, lx * 0.36):
        opening(cx, 3.75, 0.9, 1.1, "+z", WINDOW, frame=True)
        opening(cx, 3.75, 0.9, 1.1, "-z", WINDOW, frame=True)
    for cx in (-lx * 0.25, lx * 0.25):
        opening(cx, 1.45, 1.0, 1.2, "-z", WINDOW, frame=True)
    for s in ("+x", "-x"):
        opening(0.0, 3.7, 0.8, 1.0, s, WINDOW, frame=True)
        opening(0.0, wh + rise * 0.45, 0.6, 0.6, s, WINDOW, frame=False)
    return np.array([hx, T.pad_y, hz])


# --------------------------------------------------------------------------
# trees
# --------------------------------------------------------------------------
def build_tree(b: Builder, base, rng, kind, scale, detail):
    trunks = b.group("tree_trunks", TRUNK)
    leaves = b.group("tree_canopies", [1, 1, 1, 1], vertex_colors=True)
    x, y, z = base
    if kind == "conifer":
        h = 9.0 * scale
        b.add(trunks, trimesh.creation.cylinder(0.22 * scale, h * 0.5, sections=10,
                                                transform=_at(UP_FROM_Z, [x, y + h * 0.2, z])))
        tiers = 4 if detail else 3
        for i in range(tiers):
            r = (2.3 - 0.45 * i) * scale
            hh = (3.6 - 0.35 * i) * scale
            y0 = y + (1.4 + i * 1.75) * scale
            cone = trimesh.creation.cone(r, hh, sections=14 if detail else 12,
                                         transform=_at(UP_FROM_Z, [x, y0, z]))
            col = CONIFER * rng.uniform(0.85, 1.15)
            col[3] = 1
            b.add(leaves, cone, col)
        top = y + (1.4 + (tiers - 1) * 1.75) * scale + (3.6 - 0.35 * (tiers - 1)) * scale * 0.5
        return np.array([x, y + 4.5 * scale, z]), top
    # broadleaf
    h = 4.2 * scale
    b.add(trunks, trimesh.creation.cylinder(0.32 * scale, h, sections=10,
                                            transform=_at(UP_FROM_Z, [x, y + h / 2 - 0.3, z])))
    if detail:
        for k in range(3):  # branches
            ang = rng.uniform(0, 2 * np.pi)
            tilt = 0.6
            d = np.array([math.cos(ang) * math.sin(tilt), math.cos(tilt), math.sin(ang) * math.sin(tilt)])
            p0 = np.array([x, y + h * 0.7, z])
            b.add(trunks, trimesh.creation.cylinder(0.14 * scale, segment=[p0, p0 + d * 2.2 * scale],
                                                    sections=6))
    centre = np.array([x, y + h + 1.6 * scale, z])
    blobs = [(2.9, [0, 0, 0], 2)]
    for _ in range(3 if detail else 2):
        off = rng.normal(size=3) * np.array([1.4, 0.7, 1.4])
        blobs.append((rng.uniform(1.6, 2.2), off, 2 if detail else 1))
    top = centre[1]
    for r, off, sub in blobs:
        c = centre + np.asarray(off) * scale
        s = lumpy_sphere(r * scale, c, rng, subdivisions=sub)
        # colour: darker underneath, lighter on top, varied per tree
        base_col = LEAF + (LEAF_DARK - LEAF) * rng.uniform(0, 0.7)
        t = smoothstep(c[1] - r * scale, c[1] + r * scale, s.vertices[:, 1])[:, None]
        col = LEAF_DARK * 0.75 + (base_col * 1.1 - LEAF_DARK * 0.75) * t
        col[:, 3] = 1
        b.add(leaves, s, col, smooth=True)
        top = max(top, c[1] + r * scale * 0.85)
    return centre, top


def _at(R, p):
    T = R.copy()
    T[:3, 3] = p
    return T


def place_trees(T: Terrain, rng, n, avoid, keep_out, clusters=None):
    L = T.L
    pts = []
    tries = 0
    while len(pts) < n and tries < 20000:
        tries += 1
        if clusters is not None and rng.uniform() < 0.75:
            c = clusters[rng.integers(len(clusters))]
            p = np.asarray(c[:2]) + rng.normal(size=2) * c[2]
        else:
            p = rng.uniform(-L.half * 0.9, L.half * 0.9, 2)
        x, z = p
        if T.stream_dist(np.array([x]), np.array([z]))[0] < L.bank_w + 3.0:
            continue
        if any(np.hypot(x - a, z - c) < r for a, c, r in avoid):
            continue
        if any(np.hypot(x - q[0], z - q[2]) < keep_out for q in pts):
            continue
        y = float(T.height(np.array([x]), np.array([z]))[0])
        pts.append(np.array([x, y, z]))
    return pts


# --------------------------------------------------------------------------
# bridge
# --------------------------------------------------------------------------
def build_bridge(b: Builder, T: Terrain, spans, pier_w, width, hump, detail):
    """Stone arch bridge across the stream at ``L.bridge_z``.

    ``spans``: arch spans (m), laid out symmetrically with piers of ``pier_w``
    between them. Built in a local frame (u along the bridge, y up, w across),
    then turned so that u is perpendicular to the stream.
    """
    L = T.L
    zb = L.bridge_z
    xb = float(T.stream_x(np.array([zb]))[0])
    sl = float(T.stream_dxdz(np.array([zb]))[0])
    bed = float(T.bed(zb))
    plain = bed + L.plain_h
    total = sum(spans) + pier_w * (len(spans) - 1)
    half_len = max(total / 2 + 3.0, L.bank_w + 4.0)
    y_end = plain + 0.25
    springing = bed - 0.3

    def deck(u):
        return y_end + hump * (1 - (u / half_len) ** 2)

    # arches: (centre u, half span, radius, centre y)
    arches = []
    u = -total / 2
    for s in spans:
        cu = u + s / 2
        apex = deck(cu) - (0.9 if detail else 0.75)
        rise = apex - springing
        R = ((s / 2) ** 2 + rise**2) / (2 * rise)
        arches.append((cu, s / 2, R, apex - R))
        u += s + pier_w

    n = 160 if detail else 40
    us = list(np.linspace(-half_len, half_len, n))
    for cu, hs, R, cy in arches:
        us += list(cu + hs * np.cos(np.linspace(0, np.pi, 24 if detail else 14)))
        us += [cu - hs, cu + hs]
    us = np.array(sorted(us))
    buried = bed - 1.2

    def intrados(u):
        y = np.full_like(u, buried)
        for cu, hs, R, cy in arches:
            inside = np.abs(u - cu) < hs - 1e-9
            y = np.where(inside, cy + np.sqrt(np.maximum(R**2 - (u - cu) ** 2, 0)), y)
        return y

    # duplicate samples at springings so the bottom steps down vertically
    uu, bb = [], []
    for u in us:
        on_spring = any(abs(abs(u - cu) - hs) < 1e-9 for cu, hs, _, _ in arches)
        if on_spring:
            cu, hs, R, cy = min(arches, key=lambda a: abs(abs(u - a[0]) - a[1]))
            ys = cy + math.sqrt(max(R**2 - hs**2, 0))
            if u < cu:  # left springing: buried first, then arch
                uu += [u, u]
                bb += [buried, ys]
            else:
                uu += [u, u]
                bb += [ys, buried]
        else:
            uu.append(u)
            bb.append(float(intrados(np.array([u]))[0]))
    uu = np.array(uu)
    bb = np.array(bb)
    tt = deck(uu)

    yaw = math.atan2(sl, 1.0)  # u axis perpendicular to the stream tangent (sl, 1)
    Tm = trimesh.transformations.rotation_matrix(yaw, [0, 1, 0])
    Tm[:3, 3] = [xb, 0.0, zb]
    stone = b.group("bridge_stone", BRIDGE, vertex_colors=True)
    deckg = b.group("bridge_deck", DECK)
    W = width / 2
    body = slab(uu, bb, tt, -W + 0.01, W - 0.01)
    b.add(stone, body, BRIDGE, transform=Tm)
    # road surface, slightly above the body
    b.add(deckg, slab(np.linspace(-half_len, half_len, n), deck(np.linspace(-half_len, half_len, n)),
                      deck(np.linspace(-half_len, half_len, n)) + 0.06, -W + 0.35, W - 0.35), transform=Tm)
    rng = np.random.default_rng(L.seed + 99)
    # parapets and coping
    pu = np.linspace(-half_len, half_len, n)
    for s in (-1, 1):
        w0, w1 = sorted([s * W, s * (W - 0.4)])
        b.add(stone, slab(pu, deck(pu) - 0.2, deck(pu) + 0.85, w0, w1), BRIDGE, transform=Tm)
        c0, c1 = sorted([s * (W + 0.06), s * (W - 0.46)])
        b.add(stone, slab(pu, deck(pu) + 0.85, deck(pu) + 1.0, c0, c1), BRIDGE_DARK, transform=Tm)
        if detail:
            # string course below the parapet
            k0, k1 = sorted([s * (W + 0.12), s * (W - 0.1)])
            b.add(stone, slab(pu, deck(pu) - 0.45, deck(pu) - 0.25, k0, k1), BRIDGE_DARK, transform=Tm)
    # voussoirs: a ring of blocks round each arch, proud of the faces
    ring = 0.7 if detail else 0.55
    for cu, hs, R, cy in arches:
        angs_from = math.atan2(springing - cy, hs)  # right springing
        angs_to = math.atan2(springing - cy, -hs)  # left springing, counter-clockwise over the top
        arc = (angs_to - angs_from) * (R + ring / 2)
        nb = max(9, int(arc / (0.55 if detail else 0.9)) | 1)
        edges = np.linspace(angs_from, angs_to, nb + 1)
        for i in range(nb):
            am = 0.5 * (edges[i] + edges[i + 1])
            tl = (edges[i + 1] - edges[i]) * (R + ring / 2) - 0.04
            rr = R + ring / 2 - 0.03
            c = np.array([cu + rr * math.cos(am), cy + rr * math.sin(am), 0.0])
            Rm = trimesh.transformations.rotation_matrix(am, [0, 0, 1])
            Rm[:3, 3] = c
            col = BRIDGE_DARK * rng.uniform(0.85, 1.1)
            col[3] = 1
            blk = trimesh.creation.box([ring, tl, width + 0.12], transform=Rm)
            b.add(stone, blk, col, transform=Tm)
    # piers: cutwaters up- and downstream
    u = -total / 2
    for s in spans[:-1]:
        u += s
        pc = u + pier_w / 2
        ytop = springing + 1.8
        for side in (-1, 1):
            wedge = trimesh.creation.box([pier_w, ytop - buried, pier_w * 0.9],
                                         transform=_at(trimesh.transformations.rotation_matrix(
                                             math.pi / 4, [0, 1, 0]),
                                             [pc, (ytop + buried) / 2, side * W]))
            b.add(stone, wedge, BRIDGE_DARK, transform=Tm)
            cap = trimesh.creation.cone(pier_w * 0.68, 1.2, sections=4,
                                        transform=_at(UP_FROM_Z @ trimesh.transformations.rotation_matrix(
                                            math.pi / 4, [0, 0, 1]), [pc, ytop, side * W]))
            b.add(stone, cap, BRIDGE, transform=Tm)
        u += pier_w
    if detail:
        # masonry blocks on the spandrel faces, only where they fit between arch ring and deck
        bh = 0.5
        for s in (-1, 1):
            y = buried + 1.0
            row = 0
            while y + bh < deck(0.0) - 0.5:
                u0 = -half_len + (0.5 if row % 2 else 0.0)
                while u0 < half_len:
                    ln = rng.uniform(0.8, 1.4)
                    u1 = min(u0 + ln, half_len)
                    uq = np.array([u0, u1, 0.5 * (u0 + u1)])
                    top_ok = np.all(y + bh <= deck(uq) - 0.5)
                    ext = np.full(3, -np.inf)
                    for cu, hs, R, cy in arches:
                        du = np.abs(uq - cu)
                        inside = du < hs + ring
                        ext = np.where(inside, np.maximum(ext, cy + np.sqrt(np.maximum((R + ring) ** 2 - du**2, 0))), ext)
                    bot_ok = np.all(y >= ext)
                    ground = T.height(xb + np.cos(yaw) * uq, zb - np.sin(yaw) * uq)
                    vis = np.all(y + bh > ground - 0.3)
                    if top_ok and bot_ok and vis and u1 - u0 > 0.3:
                        col = BRIDGE * rng.uniform(0.82, 1.12)
                        col[3] = 1
                        blk = trimesh.creation.box([u1 - u0 - 0.05, bh - 0.05, 0.08],
                                                   transform=_at(np.eye(4), [0.5 * (u0 + u1), y + bh / 2, s * (W + 0.02)]))
                        b.add(stone, blk, col, transform=Tm)
                    u0 = u1
                y += bh
                row += 1
        # lamp posts at the ends
        for eu in (-half_len + 0.6, half_len - 0.6):
            for s in (-1, 1):
                p = np.array([eu, deck(eu) + 1.0, s * (W - 0.2)])
                post = trimesh.creation.cylinder(0.07, 2.6, sections=8, transform=_at(UP_FROM_Z, p + [0, 1.3, 0]))
                b.add(b.group("bridge_metal", METAL), post, transform=Tm)
                lamp = trimesh.creation.box([0.35, 0.45, 0.35], transform=_at(np.eye(4), p + [0, 2.8, 0]))
                b.add(b.group("bridge_metal", METAL), lamp, transform=Tm)
    world = lambda uu_, y_: (Tm @ np.array([uu_, y_, 0.0, 1.0]))[:3]  # noqa: E731
    centre = world(0.0, deck(0.0) + 0.06)
    ends = [world(-half_len, deck(-half_len)), world(half_len, deck(half_len))]
    return centre, ends, yaw


def build_fence(b: Builder, T: Terrain, pts, spacing=2.5):
    g = b.group("fences", FENCE)
    pts = np.asarray(pts, float)
    for a, c in zip(pts[:-1], pts[1:]):
        seg = np.linalg.norm(c - a)
        k = max(1, int(seg / spacing))
        for i in range(k + 1):
            p = a + (c - a) * i / k
            y = float(T.height(np.array([p[0]]), np.array([p[1]]))[0])
            b.add(g, box([0.14, 1.2, 0.14], [p[0], y + 0.45, p[1]]))
        for hgt in (0.55, 0.95):
            ya = float(T.height(np.array([a[0]]), np.array([a[1]]))[0]) + hgt
            yc = float(T.height(np.array([c[0]]), np.array([c[1]]))[0]) + hgt
            b.add(g, trimesh.creation.box([seg, 0.09, 0.05], transform=_at(
                trimesh.transformations.rotation_matrix(-math.atan2(c[1] - a[1], c[0] - a[0]), [0, 1, 0])
                @ trimesh.transformations.rotation_matrix(math.atan2(yc - ya, seg), [0, 0, 1]),
                [(a[0] + c[0]) / 2, (ya + yc) / 2, (a[1] + c[1]) / 2])))


# --------------------------------------------------------------------------
# scenes
# --------------------------------------------------------------------------
def look(eye, target, fov=50.0, near=0.5, far=2000.0):
    return {"eye": [round(float(v), 3) for v in eye], "target": [round(float(v), 3) for v in target],
            "up": [0.0, 1.0, 0.0], "fov_y": fov, "near": near, "far": far}


def write_scene_json(path: Path, desc: dict) -> None:
    """The scene document in the layout fogcore writes designs in (2-space indent, number lists on
    one line): one formatter for every JSON file in ``scenes/``."""
    path.write_text(format_json(desc))


def r3(p):
    return [round(float(v), 3) for v in p]


def make_scene(name, L: Layout, detail: bool, spans, pier_w, bridge_width, hump):
    rng = np.random.default_rng(L.seed)
    T = Terrain(L)
    b = Builder()
    hx, hz, yaw = L.house
    lx, lz, _ = L.house_size
    # front door position in world (door is on the local +z face)
    door_local = np.array([-lx * 0.12, 0.0, lz / 2 + 1.2])
    c, s = math.cos(yaw), math.sin(yaw)
    door = np.array([hx + c * door_local[0] + s * door_local[2], hz - s * door_local[0] + c * door_local[2]])
    zb = L.bridge_z
    xb = float(T.stream_x(np.array([zb]))[0])
    bridge_half = max((sum(spans) + pier_w * (len(spans) - 1)) / 2 + 3.0, L.bank_w + 4.0)
    byaw = math.atan2(float(T.stream_dxdz(np.array([zb]))[0]), 1.0)
    axis = np.array([math.cos(byaw), -math.sin(byaw)])
    west = np.array([xb, zb]) - axis * bridge_half
    east = np.array([xb, zb]) + axis * bridge_half
    path = [door, door + [6.0, 8.0], west - axis * 5 + [0, 1.5], west, east, east + axis * 6,
            east + axis * 30 + [0, -18.0], [L.half + 10, zb - 40.0]]
    build_terrain(b, T, path)
    build_water(b, T, L.cells, L.bank_w * 0.72)
    house = build_house(b, T, detail)
    bridge, bridge_ends, _ = build_bridge(b, T, spans, pier_w, bridge_width, hump, detail)
    default_eye = (-55.0, 88.0) if not detail else (-95.0, 130.0)
    avoid = [(hx, hz, 13.0), (xb, zb, bridge_half + 5), (default_eye[0], default_eye[1], 40.0)]
    wind_eye = (-52.0, 48.0)  # the bridge scene's "wind" camera (figure 10): a clear view of house and bridge
    if detail:
        avoid += [(wind_eye[0], wind_eye[1], 30.0), (0.5 * (wind_eye[0] + xb), 0.5 * (wind_eye[1] + zb), 18.0)]
    path_np = np.asarray(path)
    trees, canopies, kinds = [], [], []
    clusters = [(hx - 16, hz - 14, 7.0), (hx + 22, hz - 22, 9.0), (xb + 20, zb - 28, 9.0),
                (-55, 30, 9.0), (xb - 16, zb + 34, 7.0)]
    if detail:
        clusters = [(hx - 30, hz - 25, 14.0), (xb + 40, zb - 50, 18.0), (-80, 60, 20.0),
                    (60, 70, 15.0), (-100, -90, 22.0), (110, -100, 20.0), (xb - 30, zb + 60, 12.0)]
    cand = place_trees(T, rng, L.n_trees * 3, avoid, L.tree_keep_out, clusters)
    for p in cand:
        if polyline_distance(np.array([[p[0], p[2]]]), path_np)[0] < 4.0:
            continue
        trees.append(p)
        if len(trees) == L.n_trees:
            break
    for i, p in enumerate(trees):
        kind = "conifer" if (i % 3 == 2) else "broadleaf"
        scale = rng.uniform(0.85, 1.25)
        ctr, _ = build_tree(b, p - [0, 0.2, 0], rng, kind, scale, detail)
        canopies.append(ctr)
        kinds.append(kind)
    if detail:
        # field fences along the far side of the house
        build_fence(b, T, [[hx - 40, hz - 18], [hx + 10, hz - 22], [hx + 18, hz + 30]])
        build_fence(b, T, [[xb + 25, zb + 20], [xb + 70, zb + 10], [xb + 95, zb + 60]])
    scene = b.scene()
    glb = HERE / f"{name}.glb"
    scene.export(glb, include_normals=True)
    ntri = b.triangle_count()

    # cameras
    house_front = np.array([hx + s * 22.0 + c * 14.0, T.pad_y + 5.5, hz + c * 22.0 - s * 14.0])
    cams = {}
    half = L.half
    if not detail:
        eye = np.array([default_eye[0], 0.0, default_eye[1]])
        eye[1] = float(T.height(eye[[0]], eye[[2]])[0]) + 18.0
        cams["default"] = look(eye, [10.0, 2.0, -25.0])
    else:
        eye = np.array([default_eye[0], 0.0, default_eye[1]])
        eye[1] = float(T.height(eye[[0]], eye[[2]])[0]) + 26.0
        cams["default"] = look(eye, [15.0, 3.0, -20.0])
    cams["house"] = look(house_front, house + [0, 3.5, 0])
    be = bridge + (np.array([-18.0, 0.0, 26.0]) if not detail else np.array([-22.0, 0.0, 30.0]))
    be[1] = max(float(T.height(be[[0]], be[[2]])[0]), float(T.water_level(be[[2]])[0])) + 2.5
    cams["bridge"] = look(be, bridge + [0, -1.0, 0])
    over = np.array([0.0, half * 0.9, half * 1.25])
    cams["overview"] = look(over, [0.0, 0.0, -half * 0.1])
    if not detail:
        # figure 6: low across the valley, the house in the middle and the back hills behind, so that
        # layers of mist lying at a height are seen edge on (bands across the hills)
        eye = np.array([-80.0, 0.0, 30.0])
        eye[1] = float(T.height(eye[[0]], eye[[2]])[0]) + 5.0
        cams["valley"] = look(eye, [60.0, 8.0, -80.0])
    else:
        # figure 10: the house in front, the bridge behind on the right, the sun beyond the bridge,
        # close enough that the banks of fog are seen passing through both
        eye = np.array([wind_eye[0], 0.0, wind_eye[1]])
        eye[1] = float(T.height(eye[[0]], eye[[2]])[0]) + 7.0
        cams["wind"] = look(eye, [2.0, 4.0, -4.0], fov=46.0)
    # a low morning sun ahead and to the right of the default views: the fog's in-scattering glows
    # in the upper right, the house fronts and the canopies facing the camera are side lit
    sun = np.array([0.85, 0.45, -0.31])
    sun /= np.linalg.norm(sun)
    stream = [[float(T.stream_x(np.array([zz]))[0]), float(T.water_level(np.array([zz]))[0]), float(zz)]
              for zz in np.linspace(-L.half, L.half, 9)]
    desc = {
        "mesh": glb.name,
        "cameras": cams,
        "default_camera": "default",
        "sun": {"direction": r3(sun), "color": [1.0, 0.93, 0.8], "intensity": 1.2},
        "ambient": 0.5,
        "sky_color": r3(srgb_to_linear([0.56, 0.72, 0.92])),
        "landmarks": {
            "trees": [r3(p) for p in trees],
            "tree_canopies": [r3(p) for p in canopies],
            "house": r3(house),
            "bridge": r3(bridge),
            "bridge_ends": [r3(p) for p in bridge_ends],
            "stream": [r3(p) for p in stream],
        },
    }
    write_scene_json(HERE / f"{name}.json", desc)
    return desc, ntri, T, kinds


COUNTRYSIDE = Layout(
    seed=2002, half=100.0, cells=82, stream_x0=28.0,
    stream_waves=((6.0, 110.0, 0.4), (2.5, 41.0, 1.3)),
    bed_w=2.6, bank_w=7.5, valley_w=(12.0, 45.0), bed0=-0.6, bed_slope=-0.008,
    plain_h=2.0, water_h=0.85, relief=6.0, back_hills=16.0,
    house=(-24.0, -8.0, math.radians(18.0)), house_size=(12.0, 7.0, 5.2), bridge_z=6.0,
    n_trees=8, tree_keep_out=9.0,
)

BRIDGE_LAYOUT = Layout(
    seed=1010, half=160.0, cells=300, stream_x0=30.0,
    stream_waves=((9.0, 170.0, 0.2), (3.0, 61.0, 2.0)),
    bed_w=8.0, bank_w=16.0, valley_w=(24.0, 70.0), bed0=-1.0, bed_slope=-0.006,
    plain_h=3.0, water_h=1.2, relief=8.0, back_hills=24.0,
    house=(-22.0, -12.0, math.radians(-12.0)), house_size=(13.0, 7.5, 5.4), bridge_z=10.0,
    n_trees=54, tree_keep_out=7.0,
)


# --------------------------------------------------------------------------
# designs
# --------------------------------------------------------------------------
def design(name, terms, **kw):
    d = {"format": "fogdesign", "version": 1, "name": name}
    d.update(kw)
    d["terms"] = terms
    return d


def visible_trees(scene_doc, k):
    """Canopy centres of the ``k`` trees nearest the default camera that it sees."""
    cam = scene_doc["cameras"][scene_doc["default_camera"]]
    eye, target = np.array(cam["eye"]), np.array(cam["target"])
    f = (target - eye) / np.linalg.norm(target - eye)
    r = np.cross(f, [0, 1, 0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    th = math.tan(math.radians(cam["fov_y"]) / 2)
    seen = []
    for p in scene_doc["landmarks"]["tree_canopies"]:
        d = np.array(p) - eye
        z = d @ f
        if z > 0 and abs(d @ u) < th * z * 0.9 and abs(d @ r) < th * 4 / 3 * z * 0.9:
            seen.append((z, p))
    seen.sort(key=lambda a: a[0])
    return [p for _, p in seen[:k]]


def write_designs(country, bridge):
    lm = country["landmarks"]
    house = lm["house"]
    canopies = lm["tree_canopies"]
    # Art direction shared by the figures. A cool, slightly blue veil (linear RGB; about sRGB 0.85,
    # 0.86, 0.89) a little darker than white, so that it reads as mist in the air and not as an
    # overexposed wash; a warm in-scattering glow towards the low morning sun (ahead and to the right
    # of the default views); and a sky that is not fully fogged: a pixel that hits nothing lies
    # ``sky_distance`` along its ray, so the blue of the sky shows through where the air above the
    # horizon is thin and the horizon itself stays in the mist.
    fog = [0.66, 0.70, 0.76]
    glow = {"color": [1.0, 0.85, 0.6], "strength": 0.5, "exponent": 8.0}
    sky = 220.0

    def peak_at(y0, wavelength):
        """The phase that puts a vertical cosine's crest at height ``y0``."""
        return round(-2.0 * math.pi * y0 / wavelength, 4)

    # fig 6: four cosines plus a constant (constant >= sum |weights|, so the density is >= 0 everywhere).
    # Two vertical ones stack into a sharp crest at the valley floor (y = 3 m) and again 20 m higher:
    # layers of mist lying at a height, with clearer air between them, seen edge on across the valley
    # from the "valley" camera (the back hills rise out of the lower layer into the upper one); two
    # long horizontal ones break the layers into banks.
    cos_terms = [
        {"type": "cosine", "weight": 0.003, "direction": [0.0, 1.0, 0.0], "wavelength": 20.0,
         "phase": peak_at(3.0, 20.0), "name": "layers"},
        {"type": "cosine", "weight": 0.0015, "direction": [0.03, 1.0, 0.02], "wavelength": 10.0,
         "phase": peak_at(3.0, 10.0), "name": "fine layers"},
        {"type": "cosine", "weight": 0.0008, "direction": [1.0, 0.0, 0.35], "wavelength": 90.0, "phase": 0.5,
         "name": "banks along x"},
        {"type": "cosine", "weight": 0.0005, "direction": [-0.4, 0.0, 1.0], "wavelength": 55.0, "phase": 2.0,
         "name": "banks along z"},
    ]
    total = sum(abs(t["weight"]) for t in cos_terms)
    fig6 = design("fig 6: layered mist (four cosines plus a constant)",
                  [{"type": "constant", "weight": round(total + 0.0001, 6), "name": "base"}] + [
                      dict(t, wind=0.0) for t in cos_terms],
                  fog_color=fog, max_distance=1000.0, sky_distance=sky, inscattering=glow)
    # fig 7: the paper's curve 0.8 - t + t^4 on t in [0, 1] (coefficients {0.8, -1, 0, 0, 1}),
    # as Bernstein control values: ends equal (continuous tiling), all >= 0 (non-negative).
    # Light enough (mean density 0.0065) that the tiles read as walls of mist standing left and right
    # of the house (seen from the default camera) rather than as one uniform veil.
    control = [0.8, 0.55, 0.3, 0.05, 0.8]
    C = 8.0
    qmin = 2 * (0.25 ** (1 / 3)) - 1  # t = 4^(-1/3) is the curve's minimum
    fig7 = design("fig 7: two polynomials on x and z, clear at the middle of the house",
                  [{"type": "polynomial", "weight": 0.0065, "axes": [[1.0, 0.0, 0.0]], "half_width": C,
                    "offset": [round(house[0] - qmin * C, 3)], "control": control, "tiling": "periodic",
                    "wind": 0.0, "name": "waves along x"},
                   {"type": "polynomial", "weight": 0.0065, "axes": [[0.0, 0.0, 1.0]], "half_width": C,
                    "offset": [round(house[2] - qmin * C, 3)], "control": control, "tiling": "periodic",
                    "wind": 0.0, "name": "waves along z"}],
                  fog_color=fog, max_distance=1000.0, sky_distance=200.0, inscattering=glow)
    # fig 8: a thin constant haze plus four point potentials centred on the canopies of the four
    # trees nearest the default camera that it sees: the fog gathers on the trees (half density
    # 5.3 m from a canopy centre), the house and the open ground stay clear
    fig8 = design("fig 8: constant fog with point potentials on four trees",
                  [{"type": "constant", "weight": 0.003, "name": "haze"}] + [
                      {"type": "point", "weight": 0.045, "center": p, "c": 1.0, "d": 0.035, "wind": 0.0,
                       "name": f"tree {i}"} for i, p in enumerate(visible_trees(country, 4))],
                  # the sky through max_opacity, not sky_distance: the ray-march methods do not follow
                  # sky_distance (they give the sky one value), and test_reference compares them on this
                  # design; capped at 80 % the sky keeps a hint of blue under the glow
                  fog_color=fog, max_distance=1000.0, max_opacity=0.8, inscattering=glow)
    # fig 10: the bridge animation (the "wind" camera of bridge.json), banks of fog carried by a keyed
    # wind through the house and the bridge over a base just heavy enough to keep the density >= 0, so that clear air passes too
    bl = bridge["landmarks"]
    fig10 = design(
        "fig 10: wind through the bridge",
        [{"type": "constant", "weight": 0.00351, "wind": 0.0, "name": "base"},  # >= the cosines: density >= 0
         {"type": "cosine", "weight": 0.0022, "direction": [1.0, 0.0, 0.25], "wavelength": 60.0, "phase": 0.0,
          "name": "long banks"},
         {"type": "cosine", "weight": 0.0009, "direction": [0.6, 0.0, -0.8], "wavelength": 30.0, "phase": 1.0,
          "name": "cross banks"},
         {"type": "cosine", "weight": 0.0004, "direction": [0.0, 1.0, 0.0], "wavelength": 9.0, "phase": 0.0,
          "wind": 0.0, "name": "layers"},
         {"type": "polynomial", "weight": 0.012, "axes": [[1.0, 0.0, 0.0]], "half_width": 30.0,
          "offset": [round(bl["bridge"][0], 3)], "control": [0.0, 0.2, 1.0, 0.2, 0.0], "tiling": "periodic",
          "name": "rolling wall"},
         {"type": "height", "weight": 0.02, "base": round(bl["stream"][4][1], 3), "falloff": 0.35, "wind": 0.0,
          "name": "river mist"}],
        fog_color=fog, max_distance=1000.0, sky_distance=sky, inscattering=dict(glow, strength=0.6),
        wind={"velocity": [3.0, 0.0, 0.6],
              "keys": [{"t": 0.0, "velocity": [2.0, 0.0, 0.4]}, {"t": 8.0, "velocity": [5.0, 0.0, 1.2]},
                       {"t": 16.0, "velocity": [2.5, 0.0, -0.6]}]},
        animation={"duration": 20.0, "loop": True, "tracks": [
            {"target": "/terms/4/control", "interpolation": "smooth",
             "keys": [{"t": 0.0, "value": [0.0, 0.2, 1.0, 0.2, 0.0]}, {"t": 10.0, "value": [0.0, 1.0, 0.1, 0.8, 0.0]},
                      {"t": 20.0, "value": [0.0, 0.2, 1.0, 0.2, 0.0]}]},
            {"target": "/terms/5/weight", "interpolation": "linear",
             "keys": [{"t": 0.0, "value": 0.02}, {"t": 10.0, "value": 0.035}, {"t": 20.0, "value": 0.02}]}]},
    )
    # default: valley mist on the countryside, what `make run` opens: ground mist thinning with height
    # (the sky clears above the horizon), drifting banks, mist along the stream and on two trees
    wl = lm["stream"][4][1]
    default = design(
        "valley morning mist",
        [{"type": "constant", "weight": 0.0023, "wind": 0.0, "name": "haze"},  # >= the cosines: density >= 0
         {"type": "height", "weight": 0.032, "base": round(wl, 3), "falloff": 0.3, "wind": 0.0,
          "name": "ground mist"},
         {"type": "cosine", "weight": 0.0014, "direction": [0.5, 0.0, -0.85], "wavelength": 60.0, "phase": 0.0,
          "name": "drifting banks"},  # along the default view: crossed by its rays, no stripe in its sky
         {"type": "cosine", "weight": 0.0008, "direction": [0.0, 1.0, 0.0], "wavelength": 10.0, "phase": 0.0,
          "wind": 0.0, "name": "layers"},
         {"type": "line", "weight": 0.024, "point": lm["stream"][0], "direction":
             [lm["stream"][-1][i] - lm["stream"][0][i] for i in range(3)], "c": 1.0, "d": 0.02, "wind": 0.0,
          "name": "river mist"}] + [
            {"type": "point", "weight": 0.02, "center": p, "c": 1.0, "d": 0.05, "wind": 0.0,
             "name": f"tree mist {i}"} for i, p in enumerate(visible_trees(country, 2))],
        fog_color=[0.68, 0.72, 0.78], max_distance=1000.0, sky_distance=200.0,
        inscattering={"color": [1.0, 0.84, 0.6], "strength": 0.6, "exponent": 6.0},
        wind={"velocity": [1.2, 0.0, 0.3]},
    )
    # mix16: every term type, for benchmarks
    b0 = lm["bridge"]
    mix = design(
        "mix16: every term type",
        [{"type": "constant", "weight": 0.005},
         {"type": "cosine", "weight": 0.0015, "direction": [1, 0, 0], "wavelength": 50.0, "phase": 0.0},
         {"type": "cosine", "weight": 0.0012, "direction": [0, 0, 1], "wavelength": 37.0, "phase": 0.7},
         {"type": "cosine", "weight": 0.001, "direction": [0, 1, 0], "wavelength": 12.0, "phase": 1.4},
         {"type": "cosine", "weight": 0.0008, "direction": [0.7, 0.2, -0.7], "wavelength": 23.0, "phase": 2.1},
         {"type": "polynomial", "weight": 0.006, "axes": [[1, 0, 0]], "half_width": 20.0, "offset": [0.0],
          "control": [0.8, 0.55, 0.3, 0.05, 0.8], "tiling": "periodic"},
         {"type": "polynomial", "weight": 0.004, "axes": [[0, 0, 1]], "half_width": 35.0, "offset": [-10.0],
          "control": [0.2, 1.0, 0.0, 0.6, 0.2], "tiling": "none"},
         {"type": "polynomial", "weight": 0.005, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": [25.0, 25.0],
          "offset": [house[0], house[2]], "tiling": "periodic",
          "control": [[0.5, 0.3, 0.5], [0.3, 0.0, 0.3], [0.5, 0.3, 0.5]]},
         {"type": "point", "weight": 0.04, "center": canopies[0], "c": 1.0, "d": 0.04, "wind": 0.0},
         {"type": "point", "weight": 0.04, "center": canopies[1], "c": 1.0, "d": 0.04, "wind": 0.0},
         {"type": "line", "weight": 0.02, "point": lm["stream"][0],
          "direction": [lm["stream"][-1][i] - lm["stream"][0][i] for i in range(3)], "c": 1.0, "d": 0.03,
          "wind": 0.0, "name": "infinite line along the stream"},
         {"type": "line", "weight": 0.03, "point": lm["bridge_ends"][0],
          "direction": [lm["bridge_ends"][1][i] - lm["bridge_ends"][0][i] for i in range(3)],
          "length": round(float(np.linalg.norm(np.subtract(lm["bridge_ends"][1], lm["bridge_ends"][0]))), 3),
          "c": 1.0, "d": 0.1, "wind": 0.0, "name": "finite line along the bridge"},
         {"type": "sphere", "weight": 0.03, "center": [house[0], house[1] + 4.0, house[2]], "radius": 6.0,
          "c": 1.0, "d": 0.05, "wind": 0.0},
         {"type": "sphere", "weight": 0.02, "center": [b0[0], b0[1], b0[2]], "radius": 4.0, "c": 1.0, "d": 0.08},
         {"type": "height", "weight": 0.02, "base": round(wl, 3), "falloff": 0.4, "wind": 0.0},
         {"type": "gaussian", "weight": 0.03, "center": canopies[2], "sigma": 5.0}],
        fog_color=fog, max_distance=1000.0, wind={"velocity": [1.0, 0.0, 0.5]},
    )
    assert len(mix["terms"]) == 16
    for fname, d in [("fig6-cosine-layers.json", fig6), ("fig7-polynomials.json", fig7),
                     ("fig8-point-potentials.json", fig8), ("fig10-bridge-wind.json", fig10),
                     ("default.json", default), ("mix16.json", mix)]:
        # through fogcore's own loader and writer: the file is checked as it is written and comes out
        # in the canonical form the editor saves (directions normalised, defaults as fogcore spells them)
        fogcore.save(fogcore.from_dict(d, fname), HERE / fname)


def main():
    country, n1, _, _ = make_scene("countryside", COUNTRYSIDE, False, spans=[9.0], pier_w=0.0,
                                   bridge_width=3.6, hump=1.2)
    print(f"countryside: {n1} triangles")
    bridge, n2, _, _ = make_scene("bridge", BRIDGE_LAYOUT, True, spans=[9.0, 12.0, 9.0], pier_w=2.6,
                                  bridge_width=5.0, hump=1.6)
    print(f"bridge: {n2} triangles")
    write_designs(country, bridge)
    return n1, n2


if __name__ == "__main__":
    main()
